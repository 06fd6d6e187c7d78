#!/usr/bin/env bash
# Instructions per step of the two wave-frequency observers (dtn_ekf_step,
# dtn_aranovskii_step), counted by valgrind's callgrind: a tiny driver
# (tools/callgrind_observers_driver.c) is built against the firmware sources with
# the firmware's own optimisation (-O2), in double and in float (-DDTN_REAL_IS_FLOAT),
# run for STEPS steps with collection switched on only inside the step function
# (--toggle-collect, inclusive of everything it calls: expm, libm), and the total
# instruction count (Ir) is divided by STEPS.
#
# Usage: tools/callgrind_observers.sh [STEPS]   (default 2000; needs cc and valgrind)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
top="$(cd "$here/.." && pwd)"
steps="${1:-2000}"
out="$(mktemp -d "${TMPDIR:-/tmp}/detune-callgrind.XXXXXX")"
trap 'rm -rf "$out"' EXIT
command -v valgrind >/dev/null || { echo "valgrind not found" >&2; exit 1; }
cc="${CC:-cc}"
srcs=("$top"/firmware/src/control/ship_model.c "$top"/firmware/src/observers/ekf.c "$top"/firmware/src/observers/aranovskii.c
      "$top"/firmware/src/math/small_matrix.c "$top"/firmware/src/math/filters.c)
printf '%-12s %-7s %-22s %14s\n' observer real step-function "instr/step"
for prec in double float; do
  defs=()
  [ "$prec" = float ] && defs=(-DDTN_REAL_IS_FLOAT)
  exe="$out/driver-$prec"
  "$cc" -std=c11 -O2 -g "${defs[@]}" -I"$top/firmware/include" \
      "$here/callgrind_observers_driver.c" "${srcs[@]}" -lm -o "$exe"
  for obs in ekf-state ekf-time aranovskii; do
    fn=dtn_ekf_step
    [ "$obs" = aranovskii ] && fn=dtn_aranovskii_step
    cg="$out/cg-$prec-$obs.out"
    valgrind --tool=callgrind --callgrind-out-file="$cg" --toggle-collect="$fn" \
        "$exe" "$obs" "$steps" >/dev/null 2>"$out/vg.log" || { cat "$out/vg.log" >&2; exit 1; }
    per="$(awk -v n="$steps" '/^(summary|totals):/ {printf "%.0f", $2 / n; exit}' "$cg")"
    printf '%-12s %-7s %-22s %14s\n' "$obs" "$prec" "$fn" "$per"
  done
done
