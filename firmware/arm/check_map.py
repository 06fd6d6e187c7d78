#!/usr/bin/env python3
"""Fails if the Cortex-M7 link map or the image's symbol table names heap,
printf-family or exception/unwinding machinery, or if an object of ours (the
firmware library) puts anything in .data or .bss, or the entry anything in
.data or any .bss but its one bridge instance (the firmware has no mutable
globals; the instance, params, state and messages, is zeroed .bss and listed,
as are library contributions, e.g. newlib's errno block).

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


# The entry's function-local statics, one input section each (-fdata-sections): the bridge
# instance of main.c, or the link and the board's clock of the PIL image's pil_main.c.
# Any other .bss from the entry is a global that should not be there.
ENTRY_BSS = re.compile(r"^\.bss\.(params|state|inputs|command|status|link|board)\.\d+$")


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
    for sec in ("data", "bss"):
        m = re.search(r"^\." + sec + r"\s+0x[0-9a-f]+\s+0x[0-9a-f]+.*?$(.*?)^\S", map_text, re.M | re.S)
        if not m:
            continue
        for im in re.finditer(r"^ (\.(?:s?" + sec + r"|COMMON)\S*)\s+0x[0-9a-f]+\s+0x([0-9a-f]+)\s+(\S+)",
                              m.group(1), re.M):
            size, obj = int(im.group(2), 16), im.group(3)
            if size == 0:
                continue
            entry = obj.endswith("main.c.obj")
            if entry and sec == "bss" and not ENTRY_BSS.match(im.group(1)):
                print(f"check_map: {obj} puts {size} bytes in {im.group(1)}: the entry's only .bss is its "
                      "one bridge instance (params, state, inputs, command, status; the PIL link's link, board)")
                ok = False
            elif "libdetune_firmware_arm.a" in obj or (entry and sec == "data"):
                print(f"check_map: {obj} puts {size} bytes in .{sec}: the firmware may have no "
                      "mutable or initialised globals")
                ok = False
            else:
                key = (sec, obj.rsplit("/", 1)[-1])
                lib_bytes[key] = lib_bytes.get(key, 0) + size
    if not ok:
        return 1
    print("check_map: no malloc/calloc/realloc/free, no printf family, no exception/unwind "
          "machinery in the map or the symbol table; no .data/.bss from firmware/, no .data from the entry")
    for (sec, obj), size in sorted(lib_bytes.items()):
        print(f"check_map:   .{sec} {size:5d} B from {obj}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
