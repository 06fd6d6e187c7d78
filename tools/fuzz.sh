#!/usr/bin/env bash
# libFuzzer targets of tests/fuzz/ in their own clang build (the main GCC
# build is untouched), run from the committed seed corpora for a bounded time.
#   tools/fuzz.sh build [FUZZ_BUILD_DIR]              configure (clang) and build
#   tools/fuzz.sh run TARGET SECONDS [FUZZ_BUILD_DIR] run one target
#   tools/fuzz.sh [SECONDS]                           build, then run every target
# FUZZ_BUILD_DIR defaults to build/fuzz. lcm_DIR (LCM's CMake package, for
# lcm-gen) is taken from the environment, else from the project venv.
# A run fails on a crash, a sanitizer report, a violated property, a timeout
# or running out of memory; new inputs and artifacts go to the build dir, the
# committed corpus is only read.
# FUZZ_SEED (libFuzzer's -seed) fixes the mutation sequence: ctest passes 1, so
# a test run explores the same inputs on every machine, as far as its time
# allows (a finding there is reproducible); unset, each run draws a new seed,
# which is how to search further (tools/fuzz.sh 600).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
targets=(fuzz_lcm_decode fuzz_bridge_inputs fuzz_scenario_load fuzz_log_reader fuzz_mesh_load fuzz_nmea)
declare -A corpus=([fuzz_lcm_decode]=lcm [fuzz_bridge_inputs]=bridge [fuzz_scenario_load]=scenario [fuzz_log_reader]=log [fuzz_mesh_load]=mesh [fuzz_nmea]=nmea)

lcm_dir() {
  if [ -n "${lcm_DIR:-}" ]; then echo "$lcm_DIR"; return; fi
  [ -x "$top/.venv/bin/python" ] || { echo "fuzz: no lcm_DIR and no .venv: run tools/setup.sh" >&2; exit 1; }
  "$top/.venv/bin/python" -c 'import lcm, os; print(os.path.join(os.path.dirname(os.path.dirname(lcm.__file__)), "lib", "lcm", "cmake"))'
}

build() {
  local b="${1:-$top/build/fuzz}"
  command -v clang >/dev/null && command -v clang++ >/dev/null ||
    { echo "fuzz: clang missing: run tools/setup.sh (clang, libclang-rt-14-dev)" >&2; exit 1; }
  if [ ! -f "$b/build.ninja" ] && [ ! -f "$b/Makefile" ]; then
    local gen=()
    command -v ninja >/dev/null && gen=(-G Ninja)
    local ld
    ld="$(lcm_dir)"
    CC=clang CXX=clang++ cmake -S "$top/tests/fuzz" -B "$b" "${gen[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -Dlcm_DIR="$ld" -DDTN_GENERATED_MPC_DIR="$(dirname "$b")/generated/mpc" >/dev/null
  fi
  cmake --build "$b"
}

run() {
  local t="$1" secs="$2" b="${3:-$top/build/fuzz}"
  local work="$b/run-$t"
  rm -rf "$work" && mkdir -p "$work/corpus"
  local seed="${FUZZ_SEED:-0}"
  echo "fuzz: $t for ${secs} s from tests/fuzz/corpus/${corpus[$t]} ($(ls "$top/tests/fuzz/corpus/${corpus[$t]}" | wc -l) seeds), seed ${seed} (0: drawn)"
  # -timeout: one input may take at most 10 s; -rss_limit_mb: no leak growth.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$b/$t" -seed="$seed" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$work/" "$work/corpus" "$top/tests/fuzz/corpus/${corpus[$t]}" > "$work/log.txt" 2>&1 || {
      echo "fuzz: $t FAILED (log $work/log.txt):"; tail -60 "$work/log.txt"; exit 1; }
  grep -E "^(Done|stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb)|INFO: seed corpus" \
    "$work/log.txt" || true
  echo "fuzz: $t OK: no crash, no sanitizer report, no property violated"
}

case "${1:-all}" in
  build) build "${2:-}" ;;
  run) run "$2" "$3" "${4:-}" ;;
  *) secs="${1:-60}"; [ "$secs" = all ] && secs=60
     build; for t in "${targets[@]}"; do run "$t" "$secs"; done ;;
esac
