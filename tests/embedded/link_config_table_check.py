#!/usr/bin/env python3
"""The configuration block's field table covers every scalar of dtn_link_config_t.

Usage: link_config_table_check.py <clang> <table printer> <include dir>...

Runs clang -Xclang -fdump-record-layouts on a translation unit that includes
link_config.h, expands the record layout of dtn_link_config_t into its leaf
fields (path, offset, type; arrays and arrays of structs element by element),
runs the table printer (link_config_table.c, the table as the same compiler
lays it out) and requires the two lists to be the same fields at the same
offsets with matching kinds. A parameter added to a header but not to
config_fields.h fails here, and so does a row in the wrong place.
"""
import re
import subprocess
import sys
import tempfile

SCALAR_KINDS = {"dtn_real_t": "REAL", "double": "REAL", "int32_t": "I32", "uint32_t": "U32", "_Bool": "BOOL"}


def record_layouts(clang, includes):
    with tempfile.NamedTemporaryFile("w", suffix=".c") as tu:
        tu.write('#include "detune/link_config.h"\ndtn_link_config_t probe;\n')
        tu.flush()
        cmd = [clang, "-c", "-o", "/dev/null", "-Xclang", "-fdump-record-layouts", tu.name]
        cmd += [f"-I{d}" for d in includes]
        dump = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    layouts = {}
    for block in dump.split("*** Dumping AST Record Layout")[1:]:
        rows = [line for line in block.split("\n") if "|" in line]
        name = re.match(r"\s*0 \| (?:struct )?(\S+)$", rows[0]).group(1)
        fields = []
        for line in rows[1:]:
            if "sizeof=" in line:
                break
            offset, rest = line.split("|", 1)
            depth = (len(rest) - len(rest.lstrip(" "))) // 2
            typ, field = rest.strip().rsplit(" ", 1)
            fields.append((depth, typ, field, int(offset)))
        size = int(re.search(r"sizeof=(\d+)", block).group(1))
        layouts[name] = (fields, size)
    return layouts


def leaves(layouts, record, prefix, base_offset):
    """Every scalar of `record`: (path, offset, kind)."""
    fields, _ = layouts[record]
    top = fields[0][0] if fields else 1
    out = []
    for depth, typ, name, offset in fields:
        if depth != top:
            continue  # a nested struct's members: expanded from its own layout
        array = re.match(r"(\S+)\[(\d+)\]$", typ)
        element, count = (array.group(1), int(array.group(2))) if array else (typ, 1)
        for i in range(count):
            path = f"{prefix}{name}[{i}]" if array else f"{prefix}{name}"
            if element in layouts:
                step = layouts[element][1]
                out += leaves(layouts, element, path + ".", base_offset + offset + i * step)
            else:
                kind = SCALAR_KINDS.get(element, "ENUM")
                step = 0 if not array else element_size(kind)
                out.append((path, base_offset + offset + i * step, kind))
    return out


def element_size(kind):
    return {"REAL": 8, "I32": 4, "U32": 4, "ENUM": 4, "BOOL": 1}[kind]


def table(printer):
    out = []
    for line in subprocess.run([printer], check=True, capture_output=True, text=True).stdout.splitlines():
        kind, offset, size, count, path = line.split()
        offset, size, count = int(offset), int(size), int(count)
        if count == 1:
            out.append((path, offset, kind))
            continue
        if not path.endswith("[0]"):
            sys.exit(f"array row {path} does not name its first element")
        for i in range(count):
            out.append((f"{path[:-3]}[{i}]", offset + i * size, kind))
    return out


def main():
    clang, printer, includes = sys.argv[1], sys.argv[2], sys.argv[3:]
    layouts = record_layouts(clang, includes)
    compiled = leaves(layouts, "dtn_link_config_t", "", 0)
    listed = table(printer)
    missing = sorted(set(compiled) - set(listed), key=lambda f: f[1])
    extra = sorted(set(listed) - set(compiled), key=lambda f: f[1])
    for path, offset, kind in missing:
        print(f"not in config_fields.h: {path} ({kind} at offset {offset})")
    for path, offset, kind in extra:
        print(f"in config_fields.h but not this field of dtn_link_config_t: {path} ({kind} at offset {offset})")
    if len(listed) != len(set(listed)):
        print("config_fields.h lists a field twice")
        return 1
    order = [f[0] for f in sorted(listed, key=lambda f: f[1])]
    print(f"{len(compiled)} scalars in dtn_link_config_t, {len(listed)} in the table")
    return 1 if missing or extra or order != [f[0] for f in listed] else 0


if __name__ == "__main__":
    sys.exit(main())
