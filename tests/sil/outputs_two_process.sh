#!/usr/bin/env bash
# Outputs that are complete or say they are not (issue 12), through the real
# command line over udpm:
#  1. --summary /dev/full and a log on a full file system: non-zero exit naming the file;
#  2. outputs that coincide with each other or with an input: refused before anything runs;
#  3. SIGINT / SIGTERM to detune sim: both nodes stop, the log is closed (it verifies),
#     summary.json says "complete": false with the reason, exit 128 + signal;
#  4. the bridge child killed: the plant ends the run incomplete, with its summary (exit 3);
#  5. detune sim killed (-9): its bridge, orphaned, leaves the summary, incomplete.
# Runs as root (CI does): the full file system is a 64 KiB tmpfs; without root it fails.
set -euo pipefail
detune=$1 out=$2
source "$(dirname "${BASH_SOURCE[0]}")/multicast_route.sh"
rm -rf "$out"; mkdir -p "$out"
scenario=sil/scenarios/ch6-s1.toml
fail() { echo "FAIL: $*"; exit 1; }
expect_exit() {  # expect_exit STATUS TEXT_IN_STDERR -- command...
  local want=$1 text=$2; shift 3
  local rc=0; "$@" > "$out/cmd.out" 2> "$out/cmd.err" || rc=$?
  [ "$rc" = "$want" ] || { cat "$out/cmd.out" "$out/cmd.err"; fail "$* exited $rc, expected $want"; }
  grep -qF -- "$text" "$out/cmd.err" || { cat "$out/cmd.err"; fail "$*: stderr lacks '$text'"; }
}
summary_field() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1" "$2"; }
short=(--set run.duration=50)

# 1. Write failures.
expect_exit 1 "/dev/full: " -- "$detune" sim "$scenario" "${short[@]}" --out "$out/devfull" --summary /dev/full
[ "$(id -u)" = 0 ] || fail "the full-disk case needs root to mount a tmpfs (CI runs as root)"
mkdir -p "$out/small"
mount -t tmpfs -o size=64k tmpfs "$out/small"
trap 'umount "$out/small" 2>/dev/null || true' EXIT
expect_exit 1 "$out/small/run.lcmlog" -- "$detune" sim "$scenario" "${short[@]}" --log "$out/small/run.lcmlog" \
  --summary "$out/small-summary.json"
[ ! -e "$out/small/run.lcmlog" ] || fail "a log that could not be written whole is under its real name"
umount "$out/small"; trap - EXIT
echo "1. --summary /dev/full and a full tmpfs: exit 1 naming the file, nothing under the log's real name"

# 2. Colliding paths, refused before the run.
cp "$scenario" "$out/mine.toml"
before=$(sha256sum < "$out/mine.toml")
expect_exit 1 "is the same file as the log" -- "$detune" sim "$out/mine.toml" "${short[@]}" \
  --log "$out/x.json" --summary "$out/x.json"
expect_exit 1 "is the same file as the scenario file" -- "$detune" sim "$out/mine.toml" "${short[@]}" \
  --log "$out/mine.toml" --summary "$out/s.json"
ln -f "$out/mine.toml" "$out/hardlink.lcmlog"
expect_exit 1 "is the same file as the scenario file" -- "$detune" sim "$out/mine.toml" "${short[@]}" \
  --log "$out/hardlink.lcmlog" --summary "$out/s.json"
[ "$(sha256sum < "$out/mine.toml")" = "$before" ] || fail "the scenario file was changed"
[ ! -e "$out/x.json" ] && [ ! -e "$out/s.json" ] || fail "a refused run wrote an output"
# The bridge's checkpoint (the log's name with .checkpoint) is an output too.
mkdir -p "$out/y"
expect_exit 1 "the bridge checkpoint ($out/y/run.checkpoint) is the same file as the summary ($out/y/run.checkpoint): it would replace it; choose another path" \
  -- "$detune" sim "$out/mine.toml" "${short[@]}" --log "$out/y/run.lcmlog" --summary "$out/y/run.checkpoint"
[ ! -e "$out/y/run.lcmlog" ] || fail "a run refused for its checkpoint path wrote its log"
"$detune" keygen "$out/run.key" > /dev/null
expect_exit 1 "the checkpoint (--checkpoint) ($out/mine.toml) is the same file as the scenario file ($out/mine.toml): it would overwrite it; choose another path" \
  -- "$detune" bridge "$out/mine.toml" --key-file "$out/run.key" --checkpoint "$out/mine.toml"
keybefore=$(sha256sum < "$out/run.key")
expect_exit 1 "the checkpoint (--checkpoint) ($out/run.key) is the same file as the key file (--key-file) ($out/run.key): it would overwrite it; choose another path" \
  -- "$detune" bridge "$out/mine.toml" --key-file "$out/run.key" --checkpoint "$out/run.key"
[ "$(sha256sum < "$out/run.key")" = "$keybefore" ] || fail "the key file was changed"
[ "$(sha256sum < "$out/mine.toml")" = "$before" ] || fail "the scenario file was changed by detune bridge"
echo "2. log = summary, log = scenario (also through a hard link), summary = the bridge's checkpoint," \
     "bridge --checkpoint = scenario or key file: refused, the inputs untouched"

# 3. Interrupted: the run ends in order.
long=(--set run.duration=20000 --set run.command_timeout=2.0)
for sig in INT TERM; do
  d="$out/interrupted-$sig"
  "$detune" sim "$scenario" "${long[@]}" --out "$d" > "$d.txt" 2>&1 & sim=$!
  sleep 2
  bridge=$(pgrep -P "$sim" || true)
  [ -n "$bridge" ] || fail "no bridge child of detune sim ($sim)"
  kill -s "$sig" "$sim"
  rc=0; wait "$sim" || rc=$?
  want=$((128 + $(kill -l "$sig")))
  [ "$rc" = "$want" ] || { cat "$d.txt"; fail "SIG$sig: exit $rc, expected $want"; }
  ! kill -0 "$bridge" 2>/dev/null || fail "SIG$sig: the bridge child $bridge is still running"
  [ "$(summary_field "$d/summary.json" complete)" = False ] || fail "SIG$sig: summary says complete"
  summary_field "$d/summary.json" incomplete_reason | grep -q "interrupted by SIG$sig at t = " \
    || fail "SIG$sig: reason: $(summary_field "$d/summary.json" incomplete_reason)"
  [ -f "$d/run.lcmlog" ] && [ ! -e "$d/run.lcmlog.partial" ] || fail "SIG$sig: the log was not closed"
  "$detune" replay "$d/run.lcmlog" --compare > "$d.replay.txt" 2>&1 || { cat "$d.replay.txt"; fail "SIG$sig: the closed log does not verify and replay"; }
  echo "3. SIG$sig: exit $rc, bridge stopped, log closed and replayed identical," \
       "$(summary_field "$d/summary.json" steps) steps, summary: $(summary_field "$d/summary.json" incomplete_reason)"
done

# 4. The bridge child dies: the plant's summary says so.
d="$out/bridge-killed"
"$detune" sim "$scenario" "${long[@]}" --out "$d" > "$d.txt" 2>&1 & sim=$!
sleep 2
bridge=$(pgrep -P "$sim")
kill -9 "$bridge"
rc=0; wait "$sim" || rc=$?
[ "$rc" = 3 ] || { cat "$d.txt"; fail "bridge killed: exit $rc, expected 3"; }
[ "$(summary_field "$d/summary.json" complete)" = False ] || fail "bridge killed: summary says complete"
summary_field "$d/summary.json" incomplete_reason | grep -q "the bridge stopped answering" || fail "bridge killed: reason"
[ -f "$d/run.lcmlog" ] || fail "bridge killed: no closed log"
echo "4. bridge child killed: exit 3, $(summary_field "$d/summary.json" incomplete_reason)"

# 5. detune sim killed outright: the orphaned bridge gives up after run.command_timeout and leaves its summary.
d="$out/sim-killed"
"$detune" sim "$scenario" "${long[@]}" --out "$d" > "$d.txt" 2>&1 & sim=$!
sleep 2
bridge=$(pgrep -P "$sim")
kill -9 "$sim"; wait "$sim" 2>/dev/null || true
for _ in $(seq 50); do kill -0 "$bridge" 2>/dev/null || break; sleep 0.1; done
! kill -0 "$bridge" 2>/dev/null || fail "sim killed: the orphaned bridge $bridge still runs 5 s later"
[ -f "$d/summary.json" ] || fail "sim killed: no summary"
[ "$(summary_field "$d/summary.json" complete)" = False ] || fail "sim killed: summary says complete"
summary_field "$d/summary.json" incomplete_reason | grep -q "the plant went silent" || fail "sim killed: reason"
[ -f "$d/run.lcmlog.partial" ] && [ ! -e "$d/run.lcmlog" ] || fail "sim killed: the unclosed log is not marked partial"
expect_exit 5 "" -- "$detune" replay "$d/run.lcmlog.partial" --compare
echo "5. detune sim killed: the bridge left summary.json (complete: false), the log stays run.lcmlog.partial, replay --compare exit 5"
