#!/usr/bin/env bash
# sensors.interface = nmea450 through the real command line, two processes over
# udpm and the sensors as 61162-450 datagrams on loopback multicast (TTL 0): a run
# alone and two at once on this host, each with ports of its own
# (sensors.nmea450.ports = auto), give byte-identical logs with nothing refused,
# and `detune replay --compare` reproduces the log's every status and command.
# Needs a multicast route on loopback; as root it adds one, otherwise it fails.
set -euo pipefail
detune=$1 scenario=$2 out=$3
source "$(dirname "${BASH_SOURCE[0]}")/multicast_route.sh"
rm -rf "$out"
mkdir -p "$out"
run() {
    "$detune" sim "$scenario" --set sensors.interface=nmea450 --set sensors.nmea450.ports=auto \
        --set run.duration=200 --out "$out/$1" > "$out/$1.txt" 2>&1
}
run solo || { cat "$out/solo.txt"; exit 1; }
run a & a=$!
run b & b=$!
rc=0
wait $a || { echo "concurrent run a failed:"; cat "$out/a.txt"; rc=1; }
wait $b || { echo "concurrent run b failed:"; cat "$out/b.txt"; rc=1; }
[ $rc -eq 0 ] || exit 1
cmp "$out/solo/run.lcmlog" "$out/a/run.lcmlog"
cmp "$out/solo/run.lcmlog" "$out/b/run.lcmlog"
"$detune" replay "$out/solo/run.lcmlog" --compare > "$out/replay.txt" 2>&1 || { cat "$out/replay.txt"; exit 1; }
python3 - "$out/solo/summary.json" "$out/a/summary.json" "$out/b/summary.json" <<'PY'
import json, sys
for path in sys.argv[1:]:
    s = json.load(open(path))
    assert s["complete"] is True, (path, s)
    assert s["missed_commands"] == 0, (path, s)
    assert s["rejected_messages"]["plant"]["total"] == 0, (path, s["rejected_messages"])
    assert s["rejected_messages"]["bridge"]["total"] == 0, (path, s["rejected_messages"])
    assert s["foreign_messages"] == 0, (path, s)
    # 4001 steps x (truth + tick) + 200 s of sensor datagrams and samples, 2001 cycles of TCK markers
    assert s["messages_logged"] > 40000, (path, s)
print("nmea450, solo and two concurrent runs: byte-identical logs, %d messages, 0 missed, 0 refused; replay identical"
      % json.load(open(sys.argv[1]))["messages_logged"])
PY
