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
source "$(dirname "${BASH_SOURCE[0]}")/solo_and_concurrent.sh"
# 4001 steps x (truth + tick) + 200 s of sensor datagrams and samples, 2001 cycles of TCK markers.
solo_and_concurrent "$detune" "$scenario" "$out" 40000 \
    --set sensors.interface=nmea450 --set sensors.nmea450.ports=auto --set run.duration=200
"$detune" replay "$out/solo/run.lcmlog" --compare > "$out/replay.txt" 2>&1 || { cat "$out/replay.txt"; exit 1; }
echo "nmea450: replay of the solo log identical"
