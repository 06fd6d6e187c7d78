#!/usr/bin/env bash
# Runs `detune sim` (plant and bridge as two processes over udpm, ttl=0) twice
# and demands byte-identical logs and no missed command. Needs a multicast
# route on loopback; as root it adds one, otherwise it skips (exit 77).
set -euo pipefail
detune=$1 scenario=$2 out=$3
source "$(dirname "${BASH_SOURCE[0]}")/multicast_route.sh"
# A port of our own so that a parallel ctest run of another SIL test cannot cross-talk.
url="udpm://239.255.76.67:7711?ttl=0"
rm -rf "$out"
for i in 1 2; do
  "$detune" sim "$scenario" --set "run.lcm_url=\"$url\"" --out "$out/run$i" > "$out.log$i" 2>&1 || { cat "$out.log$i"; exit 1; }
done
cmp "$out/run1/run.lcmlog" "$out/run2/run.lcmlog"
python3 - "$out/run1/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["missed_commands"] == 0, s
assert s["rejected_messages"] == 0, s
assert s["messages_logged"] > 100000, s   # 20001 steps x (MRU + truth + tick) at least
assert s["final_roll_amplitude_deg"] < 1.0, s
print("two runs over udpm: byte-identical logs, %d messages, 0 missed" % s["messages_logged"])
PY
