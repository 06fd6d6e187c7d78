#!/usr/bin/env python3
"""Fails if the Cortex-M7 link map or the image's symbol table names heap,
printf-family or exception/unwinding machinery, or if an object of ours puts
anything in .data, or in .bss anything but what its allow-list (BOARD_BSS)
names: the firmware library nothing (no mutable globals), each board object
(firmware/arm/main.c, firmware/arm/mps2_an500/*.c) only its listed statics.
Library contributions (e.g. newlib's errno block) are listed.

Usage: check_map.py --map detune_firmware_arm.map --elf image.elf --nm arm-none-eabi-nm
"""
import argparse
import re
import subprocess
import sys

# Whole identifiers (so _malloc_r is caught and "freestanding" is not).
FORBIDDEN = re.compile(
    r"(?<![A-Za-z0-9_])("
    r"_{0,2}(?:malloc|calloc|realloc|free)(?:_[A-Za-z0-9_]*)?"
    r"|_[A-Za-z0-9]*_(?:malloc|calloc|realloc|free)(?:_[A-Za-z0-9_]*)?"
    r"|[A-Za-z0-9_]*printf[A-Za-z0-9_]*"
    r"|__cxa_[A-Za-z0-9_]*"
    r"|__gxx_personality[A-Za-z0-9_]*"
    r"|_Unwind_[A-Za-z0-9_]*"
    r"|__aeabi_unwind_cpp_pr[0-9]"
    r"|__gnu_unwind_[A-Za-z0-9_]*"
    r")(?![A-Za-z0-9_])")


# The board objects' allowed .bss input sections (-fdata-sections: one a static), by object; a
# board object not listed may have none. Function-local statics carry a ".<n>" suffix.
BRIDGE_INSTANCE = r"\.bss\.(params|state|inputs|command|status)\.\d+"  # one bridge: params, state, messages
BOARD_BSS = {
    "main.c.obj": BRIDGE_INSTANCE,        # firmware/arm/main.c, the link-only image
    "boot_check.c.obj": BRIDGE_INSTANCE,  # the PIL boot check's bridge
    "pil_main.c.obj": r"\.bss\.(link|board)\.\d+",  # the PIL target: its dtn_link_t, the board's clock and schedule
    "cmsdk_uart.c.obj": r"\.bss\.rx_ring",  # UART0's receive ring, written by its interrupt
}


def refusal(obj, sec, section, size):
    """Why `size` bytes of input section `section` (in output section .sec) from `obj` may not be
    there; None if they may."""
    name = obj.rsplit("/", 1)[-1]
    if "libdetune_firmware_arm.a" in obj:
        return f"{obj} puts {size} bytes in .{sec}: the firmware may have no mutable or initialised globals"
    if not name.endswith(".c.obj"):
        return None  # a library's (listed below)
    if sec == "data":
        return f"{obj} puts {size} bytes in {section}: board code may have no initialised globals"
    allowed = BOARD_BSS.get(name)
    if allowed is None or not re.fullmatch(allowed, section):
        return (f"{obj} puts {size} bytes in {section}: not on its allow-list "
                f"({allowed or 'none'}; check_map.py BOARD_BSS)")
    return None

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--map", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--nm", required=True)
    a = ap.parse_args()
    with open(a.map, encoding="utf-8", errors="replace") as f:
        map_text = f.read()
    syms = subprocess.run([a.nm, "-P", a.elf], check=True, capture_output=True, text=True).stdout
    bad = sorted(set(m.group(1) for text in (map_text, syms) for m in FORBIDDEN.finditer(text)))
    ok = True
    if bad:
        print(f"check_map: FORBIDDEN symbols in the Cortex-M7 image/map: {' '.join(bad)}")
        ok = False
    # Input sections inside the output sections .data and .bss of the map:
    # " .data   0x24000008   0x430 /path/libc.a(lib_a-impure.o)" (the name may
    # stand alone on the line before when it is long).
    lib_bytes = {}
    board_bytes = {}
    for sec in ("data", "bss"):
        m = re.search(r"^\." + sec + r"\s+0x[0-9a-f]+\s+0x[0-9a-f]+.*?$(.*?)^\S", map_text, re.M | re.S)
        if not m:
            continue
        for im in re.finditer(r"^ (\.(?:s?" + sec + r"|COMMON)\S*)\s+0x[0-9a-f]+\s+0x([0-9a-f]+)\s+(\S+)",
                              m.group(1), re.M):
            size, obj = int(im.group(2), 16), im.group(3)
            if size == 0:
                continue
            why = refusal(obj, sec, im.group(1), size)
            if why is not None:
                print(f"check_map: {why}")
                ok = False
            elif obj.rsplit("/", 1)[-1].endswith(".c.obj"):
                board_bytes[(im.group(1), obj.rsplit("/", 1)[-1])] = size
            else:
                key = (sec, obj.rsplit("/", 1)[-1])
                lib_bytes[key] = lib_bytes.get(key, 0) + size
    if not ok:
        return 1
    print("check_map: no malloc/calloc/realloc/free, no printf family, no exception/unwind "
          "machinery in the map or the symbol table; no .data/.bss from firmware/, no .data from the board, "
          "its .bss only the allow-list's")
    for (section, obj), size in sorted(board_bytes.items()):
        print(f"check_map:   {section} {size:6d} B from {obj} (allowed)")
    for (sec, obj), size in sorted(lib_bytes.items()):
        print(f"check_map:   .{sec} {size:5d} B from {obj}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
