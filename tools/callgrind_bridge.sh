#!/usr/bin/env bash
# Instructions per step of each Chapter 7 detuning module, counted by
# valgrind --tool=callgrind on a closed-loop driver (tools/callgrind_driver.cpp,
# the 3-DOF ship of tests/firmware/ship3dof.hpp): the ES and limit-cycle ES
# laws with the allocation and their inner controllers, the L1 speed and
# heading controllers, and the NMPC (per bridge step, and per solve: median
# and worst over the solves, one callgrind dump per solve).
#
#   tools/callgrind_bridge.sh [BUILD_DIR]        (default: build; needs the
#                                                 built libdetune_firmware.a)
# Instruction counts are of the host build (x86-64, -O2): a guide to the
# relative cost on a microcontroller, not a cycle count.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
lib="$build/firmware/libdetune_firmware.a"
gen="$build/generated/mpc"
[ -f "$lib" ] || { echo "callgrind_bridge: $lib not found: build first (make build)" >&2; exit 1; }
command -v valgrind >/dev/null || { echo "callgrind_bridge: valgrind not installed" >&2; exit 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
[ -n "${KEEP:-}" ] && trap - EXIT && echo "work: $work"
g++ -std=c++17 -O2 -g -I"$here/firmware/include" -I"$gen" -I"$here/tests/firmware" \
    "$here/tools/callgrind_driver.cpp" "$lib" -lm -o "$work/driver"

calls_of() { grep "^calls $1 " "$work/calls.txt" | awk '{print $3}'; }
"$work/driver" all > "$work/calls.txt"

total_of() { # total Ir of one callgrind output file (its "summary:" lines, summed over dumps)
  awk '/^summary:/ {s += $2} END {print s + 0}' "$1"*
}

printf "%-34s %12s %14s\n" "function (per call)" "calls" "instructions"
for fn in dtn_es_step dtn_allocation_step dtn_speed_controller_step dtn_heading_controller_step \
          dtn_lces_step dtn_l1_speed_step dtn_l1_heading_step dtn_mpc_step; do
  out="$work/cg.$fn"
  valgrind --tool=callgrind --callgrind-out-file="$out" --toggle-collect="$fn" "$work/driver" all \
      >/dev/null 2>&1
  n="$(calls_of "$fn")"
  t="$(total_of "$out")"
  printf "%-34s %12s %14.0f\n" "$fn" "$n" "$(echo "$t / $n" | bc -l)"
done

# One dump per NMPC solve: median and worst.
mkdir -p "$work/solves"
valgrind --tool=callgrind --callgrind-out-file="$work/solves/cg.%p" --toggle-collect=dtn_mpc_nlp \
    --dump-after=dtn_mpc_nlp "$work/driver" mpc >/dev/null 2>&1
for f in "$work"/solves/cg.*; do
  grep -h "^summary:" "$f" | awk '{print $2}'
done | awk '$1 > 0' | sort -n > "$work/solves.txt"
n="$(wc -l < "$work/solves.txt")"
median="$(awk -v n="$n" 'NR == int((n + 1) / 2) {print}' "$work/solves.txt")"
worst="$(tail -n 1 "$work/solves.txt")"
dims="$(awk '/define DTN_MPC_(N|M|TS|MAX_ITER) / {printf "%s=%s ", $2, $3}' "$gen/dtn_mpc_dims.h")"
printf "%-34s %12s %14s\n" "dtn_mpc_nlp (per solve, median)" "$n" "$median"
printf "%-34s %12s %14s\n" "dtn_mpc_nlp (per solve, worst)" "$n" "$worst"
echo "NMPC: $dims"
