#!/usr/bin/env python3
"""Worst-case stack depth of a function of the Cortex-M7 image.

Our code: the call graphs GCC writes with -fcallgraph-info=su (one .ci file
per object, VCG format), whose nodes carry the -fstack-usage frame of every
function ("N bytes (static)") and whose edges are the calls the compiler
emitted, library helper calls (__aeabi_*) included. Static functions appear
as "file:name" and are resolved within their file.

Library code reached from it (newlib's libm and libc, libgcc), which has no
.ci: measured from the linked image's disassembly (objdump -d), a walk of our
own: a function's frame is the sum of every push/stmdb sp!, vpush/vstmdb sp!
and "sub sp, #imm" in its body (an over-estimate when different paths push
differently), its callees are its bl targets and its tail calls (b/b.w to the
start of another function, counted as nested calls, again an over-estimate).
The walk fails on anything it cannot bound: a dynamic frame (the .su says
"dynamic" or the code does "sub sp, rN"), an indirect call (the .ci's
__indirect_call, or blx/bx to a register other than lr), recursion, or a
callee found nowhere.

Not included: exception entry (the core stacks 32 bytes, 104 with the FP
context, per nested interrupt) -- an interrupt handler's budget is its own.

Usage: stack_report.py --objdump arm-none-eabi-objdump --elf image.elf
       --ci-dir build/firmware-arm --root dtn_bridge_step [--root ...] [--all-steps]
       --limit 16384 [--out report.txt] [--quiet]
"""
import argparse
import os
import re
import subprocess
import sys

NODE = re.compile(r'node:\s*\{\s*title:\s*"([^"]+)"\s*label:\s*"([^"]*)"(.*?)\}')
EDGE = re.compile(r'edge:\s*\{\s*sourcename:\s*"([^"]+)"\s*targetname:\s*"([^"]+)"')
FRAME = re.compile(r'\\n(\d+) bytes \(([a-z,]+)\)')


class Fn:
    def __init__(self, name, frame, origin, where=""):
        self.name = name        # display name
        self.frame = frame      # bytes
        self.origin = origin    # "su" (compiler) or "objdump"
        self.where = where
        self.calls = []         # keys
        self.unbounded = []     # reasons


def read_ci(ci_dirs):
    """Returns {key: Fn} for every function defined in a .ci file under ci_dirs."""
    fns = {}
    files = []
    for ci_dir in ci_dirs:
        for d, _, names in os.walk(ci_dir):
            files += [os.path.join(d, n) for n in names if n.endswith(".ci")]
    per_file = []
    for path in sorted(files):
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
        defined = {}
        for title, label, _rest in NODE.findall(text):
            m = FRAME.search(label)
            if not m:
                continue  # a declaration (shape: ellipse): defined elsewhere
            name = label.split("\\n", 1)[0]
            where = label.split("\\n")[1] if "\\n" in label else ""
            fn = Fn(name, int(m.group(1)), "su", where)
            if m.group(2) != "static":
                fn.unbounded.append(f"frame is {m.group(2)} (-fstack-usage)")
            defined[title] = fn
        per_file.append((path, text, defined))
        for title, fn in defined.items():
            if title in fns and ":" not in title:
                sys.exit(f"stack_report: {title} is defined twice ({fns[title].where}, {fn.where})")
            fns[title] = fn
    # Edges, resolving static callees ("file:name") first within the file.
    for path, text, defined in per_file:
        for src, dst in EDGE.findall(text):
            if src not in defined:
                continue
            if dst == "__indirect_call":
                defined[src].unbounded.append("indirect call")
                continue
            defined[src].calls.append(dst)
    return fns


OBJ_FN = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
INSN = re.compile(r"^\s+([0-9a-f]+):\s+(\S+)\s*(.*)$")


def reglist_bytes(ops):
    m = re.search(r"\{([^}]*)\}", ops)
    if not m:
        return 0
    n = 0
    size = 4
    for part in m.group(1).split(","):
        part = part.strip()
        if not part:
            continue
        if part[0] == "d":
            size = 8
        if "-" in part:
            a, b = part.split("-")
            n += int(b.strip()[1:]) - int(a.strip()[1:]) + 1
        else:
            n += 1
    return n * size


def read_objdump(objdump, elf):
    out = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], check=True,
                         capture_output=True, text=True).stdout
    fns = {}
    starts = {}
    cur = None
    body = {}
    for line in out.splitlines():
        m = OBJ_FN.match(line)
        if m:
            cur = m.group(2)
            starts[int(m.group(1), 16)] = cur
            body[cur] = []
            continue
        m = INSN.match(line)
        if m and cur:
            body[cur].append((m.group(2), m.group(3)))
    for name, insns in body.items():
        fn = Fn(name, 0, "objdump")
        for op, args in insns:
            a = args.split(";")[0].strip()
            if op.startswith(("push", "vpush")) or (op.startswith(("stmdb", "vstmdb")) and a.startswith("sp!")):
                fn.frame += reglist_bytes(a)
            elif re.match(r"^(sub|subw|sub\.w)$", op) and re.match(r"^sp,\s*(sp,\s*)?#", a):
                fn.frame += int(re.search(r"#(\d+)", a).group(1))
            elif re.match(r"^(sub|sub\.w)$", op) and re.match(r"^sp,\s*(sp,\s*)?r", a):
                fn.unbounded.append(f"dynamic frame: {op} {a}")
            elif op.startswith("str") and a.startswith("") and re.search(r"\[sp,\s*#-(\d+)\]!", a):
                fn.frame += int(re.search(r"\[sp,\s*#-(\d+)\]!", a).group(1))
            if re.match(r"^bl(\.w)?$", op):
                t = re.search(r"<([^>+]+)>", args)
                if t:
                    fn.calls.append(t.group(1))
                else:
                    fn.unbounded.append(f"call without a target: {op} {args}")
            elif re.match(r"^blx", op) or (re.match(r"^bx", op) and not a.startswith("lr")):
                fn.unbounded.append(f"indirect branch: {op} {a}")
            elif re.match(r"^b(\.w|\.n)?$", op) or re.match(r"^b(eq|ne|cs|cc|mi|pl|vs|vc|hi|ls|ge|lt|gt|le)(\.w|\.n)?$", op):
                t = re.search(r"([0-9a-f]+) <([^>+]+)>", args)  # "8000 <fn>" = the start of fn
                if t and t.group(2) != name and int(t.group(1), 16) in starts:
                    fn.calls.append(t.group(2))  # tail call
        fns[name] = fn
    return fns


def resolve(key, ci, od):
    if key in ci:
        return key, ci[key]
    if key in od:
        return key, od[key]
    if ":" in key:  # a static function that objdump shows by its plain name
        plain = key.split(":", 1)[1]
        if plain in od:
            return plain, od[plain]
    return key, None


def worst(key, ci, od, memo, stack, problems):
    key, fn = resolve(key, ci, od)
    if fn is None:
        problems.append(f"{key}: not found in any .ci nor in the image")
        return 0, [key]
    if key in memo:
        return memo[key]
    if key in stack:
        problems.append("recursion: " + " -> ".join(stack[stack.index(key):] + [key]))
        return 0, [key]
    for r in fn.unbounded:
        problems.append(f"{fn.name}: {r}")
    stack.append(key)
    best, best_path = 0, []
    for c in dict.fromkeys(fn.calls):
        d, p = worst(c, ci, od, memo, stack, problems)
        if d > best:
            best, best_path = d, p
    stack.pop()
    memo[key] = (fn.frame + best, [key] + best_path)
    return memo[key]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--objdump", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--ci-dir", action="append", required=True)
    ap.add_argument("--root", action="append", default=[])
    ap.add_argument("--all-steps", action="store_true",
                    help="also every dtn_*_step defined in the .ci files, one line each")
    ap.add_argument("--limit", type=int, required=True)
    ap.add_argument("--out")
    ap.add_argument("--quiet", action="store_true", help="print only on failure")
    a = ap.parse_args()
    ci = read_ci(a.ci_dir)
    if not ci:
        sys.exit(f"stack_report: no .ci files under {a.ci_dir} (needs -fcallgraph-info=su)")
    od = read_objdump(a.objdump, a.elf)
    # The disassembly walk is trusted for library code because it reproduces
    # the compiler's own figure for every function of ours.
    both = [(k, f) for k, f in ci.items() if k.split(":")[-1] in od]
    differ = [f"{f.name} (su {f.frame}, objdump {od[k.split(':')[-1]].frame})"
              for k, f in both if od[k.split(":")[-1]].frame != f.frame]
    lines = [f"Worst-case stack (-fcallgraph-info=su graphs with -fstack-usage frames for our code; "
             f"objdump walk for library code; limit {a.limit} B = reserved stack):"]
    failed = False
    for root in a.root:
        problems = []
        depth, path = worst(root, ci, od, {}, [], problems)
        own = 0
        lines.append(f"  {root}: {depth} bytes, worst path:")
        for k in path:
            _, fn = resolve(k, ci, od)
            if fn is None:
                continue
            src = "su" if fn.origin == "su" else "objdump"
            if fn.origin == "su":
                own += fn.frame
            lines.append(f"    {fn.frame:6d}  {fn.name:40s} [{src}] {fn.where}")
        lines.append(f"    = {depth} bytes on that path ({own} in firmware/ frames from -fstack-usage, "
                     f"{depth - own} in library frames from the disassembly)")
        if problems:
            failed = True
            lines += [f"  UNBOUNDED: {p}" for p in sorted(set(problems))]
        if depth > a.limit:
            failed = True
            lines.append(f"  OVER LIMIT: {depth} > {a.limit}")
    if a.all_steps:
        steps = sorted(k for k in ci if re.match(r"^dtn_\w+_step$", k))
        lines.append(f"  every dtn_*_step of the firmware library (whole-archive image):")
        for root in steps:
            problems = []
            depth, path = worst(root, ci, od, {}, [], problems)
            own = sum(ci[k].frame for k in path if k in ci)
            deepest = path[-1].split(":")[-1] if path else ""
            lines.append(f"    {depth:6d} B  {root:40s} ({own} B firmware, {depth - own} B library; deepest: {deepest})")
            if problems:
                failed = True
                lines += [f"      UNBOUNDED: {p}" for p in sorted(set(problems))]
            if depth > a.limit:
                failed = True
                lines.append(f"      OVER LIMIT: {depth} > {a.limit}")
    lines.append(f"  cross-check: the disassembly walk gives the -fstack-usage frame for "
                 f"{len(both) - len(differ)} of {len(both)} functions of ours in the image"
                 + (f"; differs for {', '.join(differ)}" if differ else ""))
    text = "\n".join(lines)
    if failed or not a.quiet:
        print(text)
    if a.out:
        with open(a.out, "w", encoding="utf-8") as f:
            f.write(text + "\n")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
