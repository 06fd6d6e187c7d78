#!/usr/bin/env bash
# The attack suite (issue 12, docs/faults.md "Bus and disk"): a rogue process on
# the run's own multicast transport (tests/sil/attack/rogue_publisher.cpp) tries
# each attack that steered or fooled the unauthenticated bus, one run per
# attack, over the real two-process transport. Every attacked run must equal
# the unattacked one -- max and final roll, activation time, every command and
# every truth sample bit for bit, every status but its refusal counters -- with
# the refusals counted on the side attacked, and exit 6 (refused traffic) unless
# run.tolerate_foreign.
set -euo pipefail
detune=$1 rogue=$2 scenario=$3 out=$4
source "$(dirname "${BASH_SOURCE[0]}")/../multicast_route.sh"
# The attacker must find the bus: the run's transport is given here instead of auto.
url="udpm://239.255.76.67:7731?ttl=0"
rm -rf "$out"; mkdir -p "$out"
# A shorter ch6-s3: activation (55 s) and most of the ramp (to 199 s) inside it.
common=(--set "run.lcm_url=\"$url\"" --set run.duration=300)

"$detune" sim "$scenario" "${common[@]}" --out "$out/clean" > "$out/clean.txt" 2>&1 || { cat "$out/clean.txt"; exit 1; }

attack() {  # attack MODE EXPECTED_STATUS [extra sim args...]
  local mode=$1 expected=$2; shift 2
  "$rogue" "$url" "$mode" 120 > "$out/$mode.rogue.txt" 2>&1 & local rogue_pid=$!
  sleep 0.5   # the rogue is on the bus first (run_config: before the handshake)
  local rc=0
  "$detune" sim "$scenario" "${common[@]}" "$@" --out "$out/$mode" > "$out/$mode.txt" 2>&1 || rc=$?
  kill "$rogue_pid" 2>/dev/null || true; wait "$rogue_pid" 2>/dev/null || true
  if [ "$rc" != "$expected" ]; then echo "attack $mode: exit $rc, expected $expected"; cat "$out/$mode.txt"; exit 1; fi
  # The attacked run's log replays bit for bit (its statuses but for the foreign counts, which
  # count traffic that is in no log).
  "$detune" replay "$out/$mode/run.lcmlog" --compare > "$out/$mode.replay.txt" 2>&1 ||
    { echo "attack $mode: the log does not replay"; cat "$out/$mode.replay.txt"; exit 1; }
}
for mode in command mru tick status run_config replay flood; do attack "$mode" 6; done
"$rogue" "$url" flood 120 > /dev/null 2>&1 & rogue_pid=$!
sleep 0.5
rc=0; "$detune" sim "$scenario" "${common[@]}" --set run.tolerate_foreign=true --out "$out/tolerated" \
  > "$out/tolerated.txt" 2>&1 || rc=$?
kill "$rogue_pid" 2>/dev/null || true; wait "$rogue_pid" 2>/dev/null || true
[ "$rc" = 0 ] || { echo "flood with run.tolerate_foreign: exit $rc, expected 0"; cat "$out/tolerated.txt"; exit 1; }

python3 - "$out" <<'PY'
import json, struct, sys
out = sys.argv[1]

def events(path):
    """(channel, data) of every event of an LCM log (format: sync, eventnum, utime, lengths)."""
    b = open(path, "rb").read()
    i, ev = 0, []
    while i < len(b):
        sync, _, _, clen, dlen = struct.unpack(">IqqII", b[i:i + 28])
        assert sync == 0xEDA1DA01, (path, i)
        ch = b[i + 28:i + 28 + clen].decode()
        ev.append((ch, b[i + 28 + clen:i + 28 + clen + dlen]))
        i += 28 + clen + dlen
    return ev

STATUS_COUNTERS = 8 + 8 * 8  # status_t ends with rejected_messages and rejected_by_reason[8]

def comparable(ev):
    keep = []
    for ch, data in ev:
        if ch.startswith("LOG_"):
            continue  # the log's own integrity records hash what differs below
        keep.append((ch, data[:-STATUS_COUNTERS] if ch == "BRIDGE_STATUS" else data))
    return keep

clean = json.load(open(out + "/clean/summary.json"))
clean_events = comparable(events(out + "/clean/run.lcmlog"))
assert clean["complete"] and clean["foreign_messages"] == 0, clean
# Where each attack must be refused: (node, reasons of which at least one counts).
expected = {
    "command": ("plant", ["unauthenticated", "bad_mac"]),
    "mru": ("bridge", ["unauthenticated", "bad_mac"]),
    "tick": ("bridge", ["unauthenticated", "bad_mac"]),
    "status": ("plant", ["unauthenticated", "bad_mac"]),
    "run_config": ("plant", ["unauthenticated", "bad_mac"]),
    "replay": ("plant", ["replayed"]),
    "flood": ("bridge", ["unauthenticated"]),
    "tolerated": ("bridge", ["unauthenticated"]),
}
print("%-11s %10s %10s %9s %9s  %s" % ("attack", "max roll", "final", "activ.", "foreign", "refused (plant / bridge)"))
print("%-11s %10.4f %10.4f %9s %9d" % ("none", clean["max_abs_roll_deg"], clean["final_roll_amplitude_deg"],
                                        clean["activation_time_s"], 0))
for mode, (node, reasons) in expected.items():
    s = json.load(open("%s/%s/summary.json" % (out, mode)))
    for key in ("complete", "max_abs_roll_deg", "final_roll_amplitude_deg", "activation_time_s",
                "final_freq_ratio", "estimator_mse", "steps", "missed_commands", "messages_logged"):
        assert s[key] == clean[key], (mode, key, s[key], clean[key])
    r = s["rejected_messages"]
    assert sum(r[node][x] for x in reasons) > 0, (mode, r)
    assert s["foreign_messages"] == sum(r[n][x] for n in ("plant", "bridge")
                                        for x in ("unauthenticated", "bad_mac", "replayed")), (mode, s)
    # Nothing of the attack reached a decoder or a sequence check: no genuine message refused.
    for n in ("plant", "bridge"):
        for x in ("malformed", "foreign_source", "sequence", "wrong_step", "invalid_value"):
            assert r[n][x] == 0, (mode, n, x, r)
    ev = comparable(events("%s/%s/run.lcmlog" % (out, mode)))
    reference = clean_events
    if mode == "tolerated":  # its RUN_CONFIG says run.tolerate_foreign = true: all else is equal
        ev = [e for e in ev if e[0] != "RUN_CONFIG"]
        reference = [e for e in clean_events if e[0] != "RUN_CONFIG"]
    assert ev == reference, (mode, "the log differs from the unattacked run's",
                             next(i for i, (a, b) in enumerate(zip(ev, reference)) if a != b))
    print("%-11s %10.4f %10.4f %9s %9d  %s / %s" % (
        mode, s["max_abs_roll_deg"], s["final_roll_amplitude_deg"], s["activation_time_s"], s["foreign_messages"],
        {k: v for k, v in r["plant"].items() if v}, {k: v for k, v in r["bridge"].items() if v}))
print("attack suite: %d attacks, every run equal to the unattacked one, every attack refused and counted"
      % len(expected))
PY
