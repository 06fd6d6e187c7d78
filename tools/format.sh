#!/usr/bin/env bash
# The layout of every tracked C and C++ file is clang-format's (.clang-format at
# the top, firmware/.clang-format for the C).
#   tools/format.sh check   list the files whose layout differs; exit 1 if any
#   tools/format.sh fix     rewrite them in place
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$top"
command -v clang-format >/dev/null || { echo "format: clang-format missing: run tools/setup.sh" >&2; exit 1; }
mapfile -t files < <(git ls-files '*.c' '*.h' '*.cpp' '*.hpp')
[ "${#files[@]}" -gt 0 ] || { echo "format: no tracked C/C++ file found under $top (not a git checkout?)" >&2; exit 1; }
case "${1:-check}" in
  fix) clang-format -i "${files[@]}"; echo "format: ${#files[@]} files laid out" ;;
  check)
    bad=()
    for f in "${files[@]}"; do
      clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
    done
    if [ "${#bad[@]}" -gt 0 ]; then
      echo "format: ${#bad[@]} of ${#files[@]} files are not laid out as .clang-format says (tools/format.sh fix):"
      printf '  %s\n' "${bad[@]}"
      exit 1
    fi
    echo "format: all ${#files[@]} C/C++ files as .clang-format says" ;;
  *) echo "usage: tools/format.sh check|fix" >&2; exit 2 ;;
esac
