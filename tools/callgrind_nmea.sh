#!/usr/bin/env bash
# Instructions per NMEA sentence read by the firmware, by sentence type, counted by
# valgrind's callgrind: a tiny driver (tools/callgrind_nmea_driver.c) is built against
# the firmware's NMEA sources with the firmware's own optimisation (-O2), in double and
# in float (-DDTN_REAL_IS_FLOAT), reads COUNT copies of one typical sentence of each type
# with collection switched on only inside dtn_nmea_read_sentence (--toggle-collect,
# inclusive: framing, checksum, fields, decoding, the sample written; libm), and the
# total instruction count (Ir) is divided by COUNT. TAG is one 61162-450 line through
# dtn_nmea450_next_line (its TAG block and checksum; the sentence not parsed).
#
# Usage: tools/callgrind_nmea.sh [COUNT] [BUILD]   (default 2000 and build/; needs cc and
# valgrind). BUILD is a configured host build: the writers' headers include bridge.h, which
# includes the NMPC dimensions generated there (BUILD/generated/mpc).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
top="$(cd "$here/.." && pwd)"
count="${1:-2000}"
build="${2:-$top/build}"
[ -f "$build/generated/mpc/dtn_mpc_dims.h" ] ||
  { echo "callgrind_nmea: $build/generated/mpc/dtn_mpc_dims.h missing: configure and build $build first" >&2; exit 1; }
out="$(mktemp -d "${TMPDIR:-/tmp}/detune-callgrind-nmea.XXXXXX")"
trap 'rm -rf "$out"' EXIT
command -v valgrind >/dev/null || { echo "valgrind not found" >&2; exit 1; }
cc="${CC:-cc}"
srcs=("$top"/firmware/src/nmea/*.c "$top"/firmware/src/math/angle.c "$top"/firmware/src/bridge/input_monitor.c)
printf '%-8s %-7s %-24s %14s\n' sentence real function "instr/sentence"
for prec in double float; do
  defs=()
  [ "$prec" = float ] && defs=(-DDTN_REAL_IS_FLOAT)
  exe="$out/driver-$prec"
  "$cc" -std=c11 -O2 -g "${defs[@]}" -I"$top/firmware/include" -I"$build/generated/mpc" \
      "$here/callgrind_nmea_driver.c" "${srcs[@]}" -lm -o "$exe"
  for kind in $("$exe" list 0) TAG; do
    fn=dtn_nmea_read_sentence
    [ "$kind" = TAG ] && fn=dtn_nmea450_next_line
    cg="$out/cg-$prec-$kind.out"
    valgrind --tool=callgrind --callgrind-out-file="$cg" --toggle-collect="$fn" \
        "$exe" "$kind" "$count" >/dev/null 2>"$out/vg.log" || { cat "$out/vg.log" >&2; exit 1; }
    per="$(awk -v n="$count" '/^(summary|totals):/ {printf "%.0f", $2 / n; exit}' "$cg")"
    printf '%-8s %-7s %-24s %14s\n' "$kind" "$prec" "$fn" "$per"
  done
done
