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
source "$(dirname "${BASH_SOURCE[0]}")/solo_and_concurrent.sh"
# 20001 steps x (MRU + truth + tick) at least.
solo_and_concurrent "$detune" "$scenario" "$out" 100000
python3 - "$out/solo/summary.json" "$out/a/summary.json" "$out/b/summary.json" <<'PY'
import json, sys
for path in sys.argv[1:]:
    s = json.load(open(path))
    assert s["final_roll_amplitude_deg"] < 1.0, (path, s)   # ch6-s2 detuned: the roll has died out
PY
