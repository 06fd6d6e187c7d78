#!/usr/bin/env bash
# Two processes over udpm (ttl=0), run alone and then twice at the same time on
# this host: each `detune sim` gets a transport of its own (run.lcm_url = auto),
# so the concurrent runs never hear each other, and all three logs are
# byte-identical (the log is the run's, not the host's). Needs a multicast
# route on loopback; as root it adds one, otherwise it fails.
set -euo pipefail
detune=$1 scenario=$2 out=$3
source "$(dirname "${BASH_SOURCE[0]}")/multicast_route.sh"
rm -rf "$out"
mkdir -p "$out"
"$detune" sim "$scenario" --out "$out/solo" > "$out/solo.txt" 2>&1 || { cat "$out/solo.txt"; exit 1; }
"$detune" sim "$scenario" --out "$out/a" > "$out/a.txt" 2>&1 & a=$!
"$detune" sim "$scenario" --out "$out/b" > "$out/b.txt" 2>&1 & b=$!
rc=0
wait $a || { echo "concurrent run a failed:"; cat "$out/a.txt"; rc=1; }
wait $b || { echo "concurrent run b failed:"; cat "$out/b.txt"; rc=1; }
[ $rc -eq 0 ] || exit 1
cmp "$out/solo/run.lcmlog" "$out/a/run.lcmlog"
cmp "$out/solo/run.lcmlog" "$out/b/run.lcmlog"
python3 - "$out/solo/summary.json" "$out/a/summary.json" "$out/b/summary.json" <<'PY'
import json, sys
for path in sys.argv[1:]:
    s = json.load(open(path))
    assert s["complete"] is True, (path, s)
    assert s["missed_commands"] == 0, (path, s)
    assert s["rejected_messages"]["plant"]["total"] == 0, (path, s["rejected_messages"])
    assert s["rejected_messages"]["bridge"]["total"] == 0, (path, s["rejected_messages"])
    assert s["foreign_messages"] == 0, (path, s)
    assert s["messages_logged"] > 100000, (path, s)   # 20001 steps x (MRU + truth + tick) at least
    assert s["final_roll_amplitude_deg"] < 1.0, (path, s)
print("solo and two concurrent runs over udpm: byte-identical logs, %d messages, 0 missed, 0 refused"
      % json.load(open(sys.argv[1]))["messages_logged"])
PY
