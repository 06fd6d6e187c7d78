#!/usr/bin/env bash
# MISRA C 2012 check of the firmware: Debian's cppcheck with its MISRA addon
# on firmware/src and the headers it includes (double and float builds, C11, 32-bit
# Arm platform), then tools/misra_filter.py applies the deviations of
# firmware/misra-suppressions.txt (justified in firmware/MISRA-deviations.md)
# and fails on any finding they do not cover. A ctest runs it.
# Usage: tools/misra_check.sh [WORK_DIR]   (default build/misra)
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="${1:-$top/build/misra}"
mkdir -p "$work"
command -v cppcheck >/dev/null || { echo "misra: cppcheck missing: run tools/setup.sh" >&2; exit 1; }
cd "$top"
# Headers generated into the host build (the NMPC solver's dtn_mpc_dims.h)
# are found there; findings inside generated files are not ours to judge.
extra=()
gen_mpc="$(dirname "$work")/generated/mpc"
[ -d "$gen_mpc" ] && extra=(-I "$gen_mpc")
: > "$work/findings.txt"
for cfg in -UDTN_REAL_IS_FLOAT -DDTN_REAL_IS_FLOAT; do
  # Exit status ignored here: the filter decides. --error-exitcode is not
  # used because every MISRA finding is "style" and the filter owns them.
  cppcheck --quiet --std=c11 --language=c --platform=arm32-wchar_t4 \
    --addon=misra --enable=warning,portability,performance --inline-suppr \
    "$cfg" -I firmware/include -I firmware/src "${extra[@]}" \
    --template='{file}:{line}:{column}:{severity}:{id}:{message}' \
    firmware/src 2>> "$work/findings.txt" || true
done
"$top/.venv/bin/python" -m detune_tools.misra_filter --findings "$work/findings.txt" \
  --suppressions firmware/misra-suppressions.txt --deviations firmware/MISRA-deviations.md \
  --root "$top" --cppcheck-version "$(cppcheck --version)"
