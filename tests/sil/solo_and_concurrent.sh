# Sourced by the determinism tests (two_process_determinism.sh, nmea450_determinism.sh):
#   solo_and_concurrent DETUNE SCENARIO OUT MIN_MESSAGES [--set ...]
# runs `detune sim SCENARIO ARGS` once alone and then twice at the same time on this
# host, and fails unless the three logs are byte-identical and every summary says
# complete, 0 missed commands, 0 refused and 0 foreign messages, with more than
# MIN_MESSAGES logged. Prints the count.
solo_and_concurrent() {
    local detune=$1 scenario=$2 out=$3 min_messages=$4
    shift 4
    one() { local name=$1; shift; "$detune" sim "$scenario" "$@" --out "$out/$name" > "$out/$name.txt" 2>&1; }
    one solo "$@" || { cat "$out/solo.txt"; return 1; }
    one a "$@" & local a=$!
    one b "$@" & local b=$!
    local rc=0
    wait $a || { echo "concurrent run a failed:"; cat "$out/a.txt"; rc=1; }
    wait $b || { echo "concurrent run b failed:"; cat "$out/b.txt"; rc=1; }
    [ $rc -eq 0 ] || return 1
    cmp "$out/solo/run.lcmlog" "$out/a/run.lcmlog"
    cmp "$out/solo/run.lcmlog" "$out/b/run.lcmlog"
    python3 - "$min_messages" "$out/solo/summary.json" "$out/a/summary.json" "$out/b/summary.json" <<'PY'
import json, sys
least = int(sys.argv[1])
for path in sys.argv[2:]:
    s = json.load(open(path))
    assert s["complete"] is True, (path, s)
    assert s["missed_commands"] == 0, (path, s)
    assert s["rejected_messages"]["plant"]["total"] == 0, (path, s["rejected_messages"])
    assert s["rejected_messages"]["bridge"]["total"] == 0, (path, s["rejected_messages"])
    assert s["foreign_messages"] == 0, (path, s)
    assert s["messages_logged"] > least, (path, s["messages_logged"], least)
print("solo and two concurrent runs: byte-identical logs, %d messages, 0 missed, 0 refused"
      % json.load(open(sys.argv[2]))["messages_logged"])
PY
}
