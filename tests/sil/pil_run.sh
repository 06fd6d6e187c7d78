#!/usr/bin/env bash
# Processor in the loop through the real command line (docs/pil.md): ch6-s3 for
# 250 s with the bridge on the emulated Cortex-M7 (bridge.target = qemu, the
# image of the arm build, two processes over udpm, qemu a child of the bridge).
# It completes with no command missed; the ramp has detuned (frequency ratio down
# by more than 0.1) and its end is the host twin's (host_link, the same lines
# on the host) within stated bounds; every cycle's instruction counts are in the
# log (PIL_SERIAL, read by tools/detune_log.py); `detune replay --compare`
# passes in tolerance mode with the lines to the target equal byte for byte.
# An image that is not a link image (the boot check) is refused, its first line quoted.
# Usage: pil_run.sh DETUNE SCENARIO_DIR ARM_BUILD_DIR OUT PYTHON BUILD_DIR
set -euo pipefail
detune=$1 scenarios=$2 arm=$3 out=$4 python=$5 build=$6
image="$arm/detune_pil_link_mps2_an500.elf"
[ -f "$image" ] || { echo "pil_run: $image missing (the firmware-arm build makes it: make pil)" >&2; exit 1; }
command -v qemu-system-arm >/dev/null || { echo "pil_run: qemu-system-arm missing: run tools/setup.sh" >&2; exit 1; }
source "$(dirname "${BASH_SOURCE[0]}")/multicast_route.sh"
rm -rf "$out"
mkdir -p "$out"
scenario="$scenarios/ch6-s3.toml"
start=$(date +%s.%N)
"$detune" sim "$scenario" --set run.duration=250 --set bridge.target=qemu --set bridge.qemu.image="$image" \
  --out "$out/qemu" > "$out/qemu.txt" 2>&1 || { cat "$out/qemu.txt"; echo "pil_run: the PIL run failed" >&2; exit 1; }
echo "pil_run: 250 s of ch6-s3 on qemu in $(echo "$(date +%s.%N) - $start" | bc) s wall"
"$detune" sim "$scenario" --set run.duration=250 --set bridge.target=host_link --set run.transport=memq \
  --out "$out/host_link" > "$out/host_link.txt" 2>&1 || { cat "$out/host_link.txt"; exit 1; }
"$python" - "$out" "$build" <<'PY'
import json, sys
from detune_tools import detune_log
out, build = sys.argv[1], sys.argv[2]
q = json.load(open(f"{out}/qemu/summary.json"))
h = json.load(open(f"{out}/host_link/summary.json"))
problems = []
if not q["complete"] or q["missed_commands"] != 0 or q["steps"] != 5000:
    problems.append(f"incomplete or missed commands: {q['complete']}, {q['missed_commands']}, {q['steps']} steps")
# The ramp detunes: 1.88 -> 1.73 on the host at 250 s; more than 0.1 is the ramp at work.
if not q["initial_freq_ratio"] - q["final_freq_ratio"] > 0.1:
    problems.append(f"freq ratio {q['initial_freq_ratio']} -> {q['final_freq_ratio']}: the ramp did not detune")
# Measured: equal to every printed digit (the commands are equal: docs/pil.md); 1e-6 leaves room for a
# last-bit command difference carried by the plant, not for a different run.
for key, bound in (("final_roll_amplitude_deg", 1e-6), ("final_speed_mps", 1e-6), ("max_abs_roll_deg", 1e-6)):
    d = abs(q[key] - h[key])
    print(f"pil_run: {key}: qemu {q[key]}, host_link {h[key]}, difference {d:.3g} (bound {bound})")
    if not d <= bound:
        problems.append(f"{key} differs from the host twin's by {d} (> {bound})")
run = detune_log.read_log(f"{out}/qemu/run.lcmlog", build)
t = run.table("PIL_SERIAL")
cycles = [c for c in t["cycle"] if c >= 0]
steps, whole = t["step_instructions"][1:], t["cycle_instructions"][1:]
if len(cycles) != 2501:
    problems.append(f"{len(cycles)} PIL_SERIAL cycles in the log, expected 2501 (10 Hz over 250 s, both ends)")
elif not (steps.min() > 0 and (whole >= steps).all()):
    problems.append("instruction counts: a step of 0 instructions, or a cycle cheaper than its step")
else:
    print(f"pil_run: instructions per dtn_bridge_step: median {sorted(steps)[len(steps)//2]:.0f}, max {steps.max():.0f}; "
          f"per cycle max {whole.max():.0f}")
if problems:
    print("pil_run: " + "\npil_run: ".join(problems), file=sys.stderr)
    sys.exit(1)
PY
"$detune" replay "$out/qemu/run.lcmlog" --compare > "$out/replay.txt" 2>&1 || { cat "$out/replay.txt"; echo "pil_run: the replay failed" >&2; exit 1; }
cat "$out/replay.txt"
grep -q "equal byte for byte" "$out/replay.txt" && grep -q "within tolerance" "$out/replay.txt" ||
  { echo "pil_run: the replay did not compare the lines and the outputs" >&2; exit 1; }
# The boot-check image speaks, but not the link: refused, its first line quoted.
set +e
"$detune" sim "$scenario" --set run.duration=5 --set run.transport=memq --set bridge.target=qemu \
  --set run.command_timeout=5 --set bridge.qemu.image="$arm/detune_pil_mps2_an500.elf" --out "$out/not-pil" > "$out/not-pil.txt" 2>&1
rc=$?
set -e
[ "$rc" -ne 0 ] && grep -q 'not a Detune PIL image' "$out/not-pil.txt" ||
  { cat "$out/not-pil.txt"; echo "pil_run: the boot-check image was not refused as not a link image (exit $rc)" >&2; exit 1; }
echo "pil_run: a non-link image refused: $(tail -1 "$out/not-pil.txt")"
