#!/usr/bin/env bash
# The nmea450 attack suite (issue 15): a rogue sender on the 61162-450 groups
# (tests/sil/attack/nmea_rogue.cpp) during a run with sensors.interface =
# nmea450, one run per attack: foreign SFIs (sensor and command sentences),
# replayed datagrams (n: again), bad checksums and headers, a flood. Every
# attacked run must command what the unattacked one does -- every BRIDGE_CMD and
# every PLANT_TRUTH bit for bit, the same max and final roll -- and its
# summary.json must count the refusals by reason on both sides (the bridge's
# listener, the plant's actuators). The rogue must find the groups: these runs
# use the standard ports (RUN_SERIAL in ctest; nothing else here uses them).
set -euo pipefail
detune=$1 rogue=$2 scenario=$3 out=$4
source "$(dirname "${BASH_SOURCE[0]}")/../multicast_route.sh"
rm -rf "$out"; mkdir -p "$out"
common=(--set sensors.interface=nmea450 --set sensors.nmea450.ports=standard --set run.duration=300)

"$detune" sim "$scenario" "${common[@]}" --out "$out/clean" > "$out/clean.txt" 2>&1 || { cat "$out/clean.txt"; exit 1; }
for mode in sfi replay checksum flood; do
  "$rogue" "$mode" 120 > "$out/$mode.rogue.txt" 2>&1 & rogue_pid=$!
  sleep 0.5
  rc=0
  "$detune" sim "$scenario" "${common[@]}" --out "$out/$mode" > "$out/$mode.txt" 2>&1 || rc=$?
  kill "$rogue_pid" 2>/dev/null || true; wait "$rogue_pid" 2>/dev/null || true
  [ "$rc" = 0 ] || { echo "attack $mode: exit $rc, expected 0"; cat "$out/$mode.txt"; exit 1; }
done

python3 - "$out" <<'PY'
import json, struct, sys
out = sys.argv[1]

def events(path, channels):
    """The data of every event on `channels` of an LCM log, in order."""
    b = open(path, "rb").read()
    i, ev = 0, []
    while i < len(b):
        sync, _, _, clen, dlen = struct.unpack(">IqqII", b[i:i + 28])
        assert sync == 0xEDA1DA01, (path, i)
        ch = b[i + 28:i + 28 + clen].decode()
        if ch in channels:
            ev.append((ch, b[i + 28 + clen:i + 28 + clen + dlen]))
        i += 28 + clen + dlen
    return ev

commanded = ("BRIDGE_CMD", "PLANT_TRUTH")
clean = json.load(open(out + "/clean/summary.json"))
clean_events = events(out + "/clean/run.lcmlog", commanded)
assert clean["complete"] and clean["rejected_messages"]["bridge"]["total"] == 0, clean
assert clean["rejected_messages"]["plant"]["total"] == 0, clean
# Where each attack must be refused: reason -> the nodes that count it.
expected = {
    "sfi": {"foreign_source": ("bridge", "plant")},
    "replay": {"sequence": ("bridge", "plant")},
    "checksum": {"malformed": ("bridge", "plant"), "foreign_source": ("plant",)},
    "flood": {"foreign_source": ("bridge", "plant")},
}
print("%-9s %10s %10s %9s  %s" % ("attack", "max roll", "final", "activ.", "refused (plant / bridge)"))
print("%-9s %10.4f %10.4f %9s" % ("none", clean["max_abs_roll_deg"], clean["final_roll_amplitude_deg"],
                                   clean["activation_time_s"]))
for mode, reasons in expected.items():
    s = json.load(open("%s/%s/summary.json" % (out, mode)))
    for key in ("complete", "max_abs_roll_deg", "final_roll_amplitude_deg", "activation_time_s",
                "final_freq_ratio", "steps", "missed_commands"):
        assert s[key] == clean[key], (mode, key, s[key], clean[key])
    r = s["rejected_messages"]
    for reason, nodes in reasons.items():
        for node in nodes:
            assert r[node][reason] > 0, (mode, node, reason, r)
    ev = events("%s/%s/run.lcmlog" % (out, mode), commanded)
    assert len(ev) == len(clean_events), (mode, len(ev), len(clean_events))
    assert ev == clean_events, (mode, "commands or truth differ from the unattacked run's",
                                next(i for i, (a, b) in enumerate(zip(ev, clean_events)) if a != b))
    print("%-9s %10.4f %10.4f %9s  %s / %s" % (
        mode, s["max_abs_roll_deg"], s["final_roll_amplitude_deg"], s["activation_time_s"],
        {k: v for k, v in r["plant"].items() if v}, {k: v for k, v in r["bridge"].items() if v}))
print("nmea450 attack suite: %d attacks, every BRIDGE_CMD and PLANT_TRUTH equal to the unattacked run's, "
      "every attack refused and counted" % len(expected))
PY
