#!/usr/bin/env bash
# Instructions counted by valgrind --tool=callgrind on the built driver
# <build>/bin/callgrind_driver (tools/callgrind_driver.cpp), in three sections:
#   modules  per step of each Chapter 7 detuning module (the ES and limit-cycle
#            ES laws with the allocation and their inner controllers, the L1
#            speed and heading controllers, the NMPC per bridge step), in closed
#            loop with the 3-DOF ship of tests/firmware/ship3dof.hpp: the mean
#            over the calls;
#   cycles   per dtn_bridge_step() call, the whole bridge cycle, for each
#            detuning law of LAWS, in the closed loop of
#            tests/embedded/closed_loop.hpp (reduced ship, sensors, the law's
#            Chapter 6/7 scenario), over CYCLES consecutive cycles from the
#            law's activation (none: from the parametric-roll alarm): median and
#            max over the cycles, with the share of the two observers, which run
#            every cycle (inclusive cost of dtn_ekf_step, dtn_aranovskii_step),
#            and the rest of the cycle (the median/max of total - observers);
#   solves   per NMPC solve (dtn_mpc_nlp), median and worst over the solves of
#            MPC_STEPS bridge steps (one callgrind dump per solve).
#
#   tools/callgrind_bridge.sh [BUILD_DIR [SECTION...]]   (default: build, all sections)
#   env: CYCLES (default 2000), MPC_STEPS (default 10000)
# Needs `cmake --build BUILD_DIR --target callgrind_driver` (make build does it).
# Instruction counts are of the host build (x86-64, -O2): a guide to the
# relative cost on a microcontroller, not a cycle count. Deterministic: one run each.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
shift || true
sections=("$@")
[ ${#sections[@]} -eq 0 ] && sections=(modules cycles solves)
# The detuning laws measured, by their scenario names (bridge.detuning). The one list: a law
# the bridge does not have yet is reported as absent.
LAWS=(none ramp es es_lcm mpc)
cycles="${CYCLES:-2000}"
mpc_steps="${MPC_STEPS:-10000}"
driver="$build/bin/callgrind_driver"
gen="$build/generated/mpc"
[ -x "$driver" ] || { echo "callgrind_bridge: $driver not found: build first (make build)" >&2; exit 1; }
command -v valgrind >/dev/null || { echo "callgrind_bridge: valgrind not installed (tools/setup.sh installs it)" >&2; exit 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
[ -n "${KEEP:-}" ] && trap - EXIT && echo "work: $work"

has() { local s; for s in "${sections[@]}"; do [ "$s" = "$1" ] && return 0; done; return 1; }

# Per dump file of a directory: total Ir, and the inclusive Ir of the calls to the named functions
# (from the "calls=" lines: the cost line after one is the callee's inclusive cost).
dump_costs() { # DIR FN...
  local dir="$1"; shift
  local files=("$dir"/cg.out.*)  # the numbered dumps (the end-of-run dump cg.out is not one of them)
  [ -e "${files[0]}" ] || return 0
  awk -v fns="$*" '
    function emit(  i) {
      if (total > 0) { printf "%.0f", total; for (i = 1; i <= n; ++i) printf " %.0f", inc[i] + 0; printf "\n" }
      total = 0; incall = 0; split("", inc); split("", names)
    }
    BEGIN { n = split(fns, a, " "); for (i = 1; i <= n; ++i) want[a[i]] = i }
    FNR == 1 && NR > 1 { emit() }
    /^c?fn=\(/ {
      id = $1; sub(/^c?fn=/, "", id); name = $0; sub(/^[^ ]* ?/, "", name)
      if (name != "") names[id] = name
      if ($0 ~ /^cfn=/) callee = names[id]
      next }
    /^calls=/ { incall = 1; next }
    incall { if (callee in want) inc[want[callee]] += $2; incall = 0; next }
    /^summary:/ { total = $2 }
    END { emit() }
  ' "${files[@]}"
}
median_col() { sort -n -k1,1 | awk '{v[NR] = $1} END {print (NR ? v[int((NR + 1) / 2)] : 0)}'; }
max_col() { sort -n -k1,1 | tail -n 1; }

if has modules; then
  calls_of() { grep "^calls $1 " "$work/calls.txt" | awk '{print $3}'; }
  "$driver" all > "$work/calls.txt"
  printf "%-34s %12s %14s\n" "function (per call, mean)" "calls" "instructions"
  for fn in dtn_es_step dtn_allocation_step dtn_speed_controller_step dtn_heading_controller_step \
            dtn_lces_step dtn_l1_speed_step dtn_l1_heading_step dtn_mpc_step; do
    out="$work/cg.$fn"
    valgrind --tool=callgrind --callgrind-out-file="$out" --toggle-collect="$fn" "$driver" all \
        >/dev/null 2>&1
    n="$(calls_of "$fn")"
    t="$(awk '/^summary:/ {s += $2} END {print s + 0}' "$out"*)"
    printf "%-34s %12s %14.0f\n" "$fn" "$n" "$(echo "$t / $n" | bc -l)"
  done
fi

if has cycles; then
  echo "bridge cycle, dtn_bridge_step() per call, over $cycles cycles from the law's activation:"
  printf "%-6s %-8s %-11s %7s %9s %9s %9s %9s %9s %9s\n" "" law scenario cycles median max \
      ekf_med aran_med rest_med rest_max
  for law in "${LAWS[@]}"; do
    d="$work/cycles-$law"
    mkdir -p "$d"
    rc=0
    valgrind --tool=callgrind --callgrind-out-file="$d/cg.out" --instr-atstart=no \
        --toggle-collect=dtn_bridge_step "$driver" bridge "$law" "$cycles" >"$d/stdout" 2>"$d/vg.log" || rc=$?
    if [ "$rc" = 3 ]; then
      printf "%-6s %-8s absent: this build of the bridge has no law %s\n" cycle "$law" "$law"
      continue
    elif [ "$rc" != 0 ]; then
      cat "$d/stdout" "$d/vg.log" >&2
      exit 1
    fi
    scenario="$(awk '/^bridge law/ {print $5}' "$d/stdout")"
    dump_costs "$d" dtn_ekf_step dtn_aranovskii_step > "$d/costs.txt"
    n="$(wc -l < "$d/costs.txt")"
    med="$(awk '{print $1}' "$d/costs.txt" | median_col)"
    mx="$(awk '{print $1}' "$d/costs.txt" | max_col)"
    ekf="$(awk '{print $2}' "$d/costs.txt" | median_col)"
    ara="$(awk '{print $3}' "$d/costs.txt" | median_col)"
    rmed="$(awk '{print $1 - $2 - $3}' "$d/costs.txt" | median_col)"
    rmax="$(awk '{print $1 - $2 - $3}' "$d/costs.txt" | max_col)"
    printf "%-6s %-8s %-11s %7s %9s %9s %9s %9s %9s %9s\n" cycle "$law" "$scenario" "$n" "$med" "$mx" \
        "$ekf" "$ara" "$rmed" "$rmax"
  done
fi

if has solves; then
  # One dump per NMPC solve: median and worst.
  mkdir -p "$work/solves"
  valgrind --tool=callgrind --callgrind-out-file="$work/solves/cg.out" --toggle-collect=dtn_mpc_nlp \
      --dump-after=dtn_mpc_nlp "$driver" mpc "$mpc_steps" >/dev/null 2>&1
  dump_costs "$work/solves" | sort -n > "$work/solves.txt"
  n="$(wc -l < "$work/solves.txt")"
  median="$(median_col < "$work/solves.txt")"
  worst="$(max_col < "$work/solves.txt")"
  dims="$(awk '/define DTN_MPC_(N|M|TS|MAX_ITER) / {printf "%s=%s ", $2, $3}' "$gen/dtn_mpc_dims.h")"
  printf "%-34s %12s %14s\n" "dtn_mpc_nlp (per solve, median)" "$n" "$median"
  printf "%-34s %12s %14s\n" "dtn_mpc_nlp (per solve, worst)" "$n" "$worst"
  echo "NMPC: $dims"
fi
