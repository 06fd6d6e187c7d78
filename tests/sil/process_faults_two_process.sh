#!/usr/bin/env bash
# Process faults with real processes over udpm (docs/faults.md):
#  1. `detune sim` kills its bridge child (SIGKILL) mid-run and spawns a new one:
#     the plant runs on, the new bridge rejoins the lockstep without a set-point jump;
#  2. a plant process killed with SIGKILL: the bridge prints PLANT_SILENT within 1 s
#     of wall time and gives up (exit 3) after run.command_timeout;
#  3. a [[faults]] plant_process outage through `detune sim`: summary.json has the
#     bridge's detection, under 1 s;
#  4. the same outage in real time (the bridge cycles on its own timer): detected too.
# Needs a multicast route on loopback; as root it adds one, otherwise it fails.
set -euo pipefail
detune=$1 out=$2
source "$(dirname "${BASH_SOURCE[0]}")/multicast_route.sh"
# `detune sim` gives each run a port of its own (run.lcm_url = auto); the nodes started
# by hand in 2. get one here, so that a parallel ctest run cannot cross-talk.
url2="udpm://239.255.76.67:7722?ttl=0"
rm -rf "$out"; mkdir -p "$out"
# detune sim on $out/NAME.toml into $out/NAME; its output shown only if it fails.
sim() { "$detune" sim "$out/$1.toml" --out "$out/$1" > "$out/$1.log" 2>&1 || { cat "$out/$1.log"; exit 1; }; }

# 1. Bridge killed at 150 s for 20 s of plant time (1 s of wall time at speed_factor 20).
cat > "$out/bridge-kill.toml" <<EOF
[run]
duration = 300.0
command_timeout = 1.0
speed_factor = 20.0
[bridge]
detuning = "ramp"
[[faults]]
channel = "bridge_process"
kind = "kill"
start = 150.0
duration = 20.0
EOF
sim bridge-kill
python3 - "$out/bridge-kill/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
f = s["faults"][0]
assert s["steps"] == 6000, s                      # the plant ran to the end
assert f["detected"] and 0.998 <= f["detection_delay_s"] <= 1.5, f  # run.command_timeout (ms), + slack
assert abs(f["safe_state_at_s"] - 154.95) < 1e-6, f # last command 149.9 s + plant.command_hold_s 5 s
assert f["rejoined_after_s"] is not None and f["rejoined_after_s"] < 1.0, f  # inside the restart grace
# The new bridge's commands move at the firmware's rate limits at most (0.1 s cycle):
assert f["max_shaft_step"] <= 0.05 * 0.1 * (1 + 1e-9), f         # 0.05 rev/s^2
assert f["max_rudder_step_deg"] <= 2.3 * 0.1 * (1 + 1e-9), f     # 2.3 deg/s
# ... starting where the actuators are: tachometer 3 sigma (0.015) + one step; indicator
# half quantum (0.05 deg) + one step.
assert f["first_shaft_offset"] <= 0.015 + 0.005, f
assert f["first_rudder_offset_deg"] <= 0.05 + 0.23, f
# 200 cycles dead (150.0-169.9 s); a spawned process needs up to ~1 s of wall time (20 s of
# plant time at speed_factor 20, 200 more cycles) to come up.
assert 200 <= s["missed_commands"] <= 400, s
print("bridge killed and respawned: detected after %.3f s, rejoined %.3f s after the restart, "
      "largest steps %.4f rev/s and %.3f deg" % (f["detection_delay_s"], f["rejoined_after_s"],
                                               f["max_shaft_step"], f["max_rudder_step_deg"]))
PY

# 2. The plant process killed outright: the bridge's watchdog on the wall clock.
"$detune" keygen "$out/run.key" > /dev/null
plant_args=(--set "run.lcm_url=\"$url2\"" --set run.duration=20000 --set run.command_timeout=2.0
            --key-file "$out/run.key")
"$detune" bridge sil/scenarios/ch6-s1.toml "${plant_args[@]}" 2> "$out/bridge.err" & bridge=$!
"$detune" plant sil/scenarios/ch6-s1.toml "${plant_args[@]}" --out "$out/plant" > /dev/null 2>&1 & plant=$!
sleep 1.5
if grep -q PLANT_SILENT "$out/bridge.err"; then echo "PLANT_SILENT before the kill"; cat "$out/bridge.err"; exit 1; fi
# Poll with bash builtins only ($EPOCHREALTIME, read): a process per poll would add its own
# delay. The 5 ms pause is a read with a timeout on a pipe nobody writes to, opened once.
exec {pause_fd}<> <(:)
t0=$EPOCHREALTIME
kill -9 "$plant"
until read -r -d '' bridge_err < "$out/bridge.err"; [[ "$bridge_err" == *PLANT_SILENT* ]]; do
  read -rt 0.005 -u "$pause_fd" || true
  if (( ${EPOCHREALTIME/./} - ${t0/./} > 3000000 )); then
    echo "no PLANT_SILENT 3 s after the plant was killed"; cat "$out/bridge.err"; kill "$bridge"; exit 1
  fi
done
t1=$EPOCHREALTIME
rc=0; wait "$bridge" || rc=$?
t2=$EPOCHREALTIME
cat "$out/bridge.err"
python3 - "$t0" "$t1" "$t2" "$rc" <<'PY'
import sys
t0, t1, t2, rc = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
assert t1 - t0 < 1.0, t1 - t0            # the requirement: an alarm within one second
assert rc == 3, rc                       # and the bridge gives up with status 3 ...
assert 2.0 <= t2 - t0 < 3.0, t2 - t0     # ... after run.command_timeout = 2 s of silence (+1 s slack)
print("plant killed: PLANT_SILENT after %.3f s, bridge exit 3 after %.3f s" % (t1 - t0, t2 - t0))
PY

# 3. A declared plant outage, measured by the SIL itself.
cat > "$out/plant-kill.toml" <<EOF
[run]
duration = 100.0
command_timeout = 5.0
[[faults]]
channel = "plant_process"
kind = "kill"
start = 50.0
duration = 2.0
EOF
sim plant-kill
python3 - "$out/plant-kill/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
f = s["faults"][0]
assert s["steps"] == 2000 and s["missed_commands"] == 0, s
assert f["detected"] and 0.5 <= f["detection_delay_s"] < 1.0, f   # bridge.plant_timeout 0.5 s
print("plant outage declared: PLANT_SILENT after %.3f s" % f["detection_delay_s"])
PY

# 4. The outage in real time: the bridge's own cycles must not count as the plant's voice.
cat > "$out/plant-kill-realtime.toml" <<EOF
[run]
mode = "realtime"
duration = 6.0
command_timeout = 5.0
[[faults]]
channel = "plant_process"
kind = "kill"
start = 2.0
duration = 2.0
EOF
sim plant-kill-realtime
python3 - "$out/plant-kill-realtime/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
f = s["faults"][0]
assert f["detected"] and 0.5 <= f["detection_delay_s"] < 1.0, f   # bridge.plant_timeout 0.5 s (+0.5 s slack)
print("plant outage in real time: PLANT_SILENT after %.3f s" % f["detection_delay_s"])
PY
