#!/usr/bin/env bash
# `detune nmea listen` (issue 15) hears a live nmea450 run: started on the standard
# 61162-450 ports, it prints each line the plant's sensors send on SATD (the heading
# group) with the firmware parser's checks, as one JSON object per line.
#   tests/sil/nmea_listen.sh DETUNE OUT_DIR   (from the project root; ctest runs it serially:
#   the standard ports are the host's)
set -euo pipefail
detune=$1 out=$2
rm -rf "$out"; mkdir -p "$out"
source "$(dirname "$0")/multicast_route.sh"
"$detune" nmea listen --group SATD --count 40 --timeout 20 > "$out/heard.jsonl" &
listener=$!
sleep 0.5  # the listener's sockets joined before the first datagram
"$detune" sim sil/scenarios/ch6-s3.toml --set sensors.interface=nmea450 --set sensors.nmea450.ports=standard \
  --set run.duration=30 --out "$out/run" > "$out/sim.txt"
wait "$listener"
python3 - "$out/heard.jsonl" <<'PY'
import json, math, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
assert len(lines) == 40, f"{len(lines)} lines heard, want the 40 asked for"
assert all(l["group"] == "SATD" for l in lines), lines[0]
# The SIL's own lockstep marker $PDTN,TCK comes from DT0001: well-formed, but no sensor's
# sentence, so the decoder calls it unknown_sentence; every other line is the gyro's and valid.
ticks = [l for l in lines if l["source"] == "DT0001"]
assert all(l["formatter"] == "DTN" and l["error"] == "unknown_sentence" for l in ticks), ticks[:2]
sensor = [l for l in lines if l["source"] != "DT0001"]
bad = [l for l in sensor if not l["valid"]]
assert not bad, f"refused: {bad[:3]}"
assert all(l["source"] == "HE0001" for l in sensor), sensor[0]
hdt = [l for l in sensor if l["formatter"] == "HDT"]
assert len(hdt) >= 10, f"only {len(hdt)} HDT of {len(lines)}: {sorted({l['formatter'] for l in lines})}"
assert all(l["talker"] == "HE" for l in hdt), hdt[0]
# ch6-s3 steers 0 deg in head seas: HDT says 0.0 deg within its 0.1 deg digit, in radians.
for l in hdt:
    h = l["heading_rad"]
    assert abs(math.remainder(h, 2 * math.pi)) < math.radians(1.0), l
print(f"ok: {len(lines)} lines on SATD: {len(hdt)} HDT from HE0001, all valid, {len(ticks)} tick markers")
PY
