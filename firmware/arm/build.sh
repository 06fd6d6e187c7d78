#!/usr/bin/env bash
# Cortex-M7 build of the bridge firmware (`make firmware-arm`, and a ctest):
# configures and builds firmware/arm/ with the toolchain file into BUILD_DIR
# (default build/firmware-arm), which fails on a warning, on heap/printf/
# exception machinery in the link map, on mutable data from the firmware, or
# on an unbounded or too deep stack; then prints the image size and the
# worst-case stack of dtn_bridge_step().
# Usage: firmware/arm/build.sh [BUILD_DIR] [extra cmake -D options...]
# The host build's generated NMPC solver (build/generated/mpc, if made) is
# compiled in; without it the firmware sources that need it are left out.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
top="$(cd "$here/../.." && pwd)"
bdir="${1:-$top/build/firmware-arm}"
shift || true
command -v arm-none-eabi-gcc >/dev/null ||
  { echo "firmware-arm: arm-none-eabi-gcc missing: run tools/setup.sh (gcc-arm-none-eabi)" >&2; exit 1; }
gen=()
[ -f "$bdir/CMakeCache.txt" ] || { command -v ninja >/dev/null && gen=(-G Ninja); }
host_build="$(dirname "$bdir")"
mkdir -p "$bdir"
cmake -S "$here" -B "$bdir" "${gen[@]}" --toolchain "$here/cortex-m7.cmake" \
  -DDTN_GENERATED_MPC_DIR="$host_build/generated/mpc" "$@" > "$bdir/configure.log" 2>&1 ||
  { cat "$bdir/configure.log"; exit 1; }
grep "firmware-arm:" "$bdir/configure.log" || true
cmake --build "$bdir"
elf="$bdir/detune_firmware_arm.elf"
echo "== arm-none-eabi-size (Berkeley; bss includes the 16 KiB reserved stack) =="
echo "   detune_firmware_arm.elf: the bridge cycle (--gc-sections); _all.elf: every module kept"
arm-none-eabi-size -B -d "$elf" "$bdir/detune_firmware_arm_all.elf"
echo "== sections =="
arm-none-eabi-size -A -d "$elf" | grep -E '^(\.isr_vector|\.text|\.rodata|\.ARM\.exidx|\.data|\.bss|\.stack) '
python3 "$here/check_map.py" --map "$bdir/detune_firmware_arm.map" --elf "$elf" --nm arm-none-eabi-nm
cat "$bdir/stack_report.txt"
python3 "$here/check_map.py" --map "$bdir/detune_firmware_arm_all.map" --elf "$bdir/detune_firmware_arm_all.elf" \
  --nm arm-none-eabi-nm | sed 's/^check_map:/check_map (all modules):/'
cat "$bdir/stack_report_all.txt"
