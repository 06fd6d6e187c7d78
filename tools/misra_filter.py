#!/usr/bin/env python3
"""Applies the firmware's MISRA deviations to cppcheck's findings.

Reads the findings (template {file}:{line}:{column}:{severity}:{id}:{message},
one a line), the suppressions file (id, file glob, optional regex of the
flagged line) and the deviations document (a table row "| X.Y ..." per rule).
Prints a summary per deviation and fails (exit 1) on
  - any finding no suppression covers (file:line:col, id, the source line),
  - any suppressed rule that the deviations document does not justify,
  - no findings at all (cppcheck or its addon did not run).
Suppressions that no longer match anything are reported, not fatal.
"""
import argparse
import fnmatch
import os
import re
import sys


def load_suppressions(path):
    out = []
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            parts = line.split(None, 2)
            if len(parts) < 2:
                sys.exit(f"{path}:{n}: expected '<id> <file glob> [<regex>]'")
            rx = re.compile(parts[2]) if len(parts) == 3 else None
            out.append({"id": parts[0], "glob": parts[1], "rx": rx, "line": n, "hits": 0})
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--findings", required=True)
    ap.add_argument("--suppressions", required=True)
    ap.add_argument("--deviations", required=True)
    ap.add_argument("--root", required=True)
    ap.add_argument("--cppcheck-version", default="cppcheck")
    a = ap.parse_args()

    sups = load_suppressions(a.suppressions)
    with open(a.deviations, encoding="utf-8") as f:
        justified = set(re.findall(r"^\|\s*(\d+\.\d+)\s", f.read(), re.M))

    findings = {}
    with open(a.findings, encoding="utf-8", errors="replace") as f:
        for raw in f:
            raw = raw.rstrip("\n")
            parts = raw.split(":", 5)
            if len(parts) < 6 or not parts[1].isdigit():
                if raw.strip():
                    findings[("?", 0, 0, "unparsed")] = raw
                continue
            path, line, col, _sev, fid, msg = parts
            rel = os.path.relpath(os.path.join(a.root, path), a.root) if not os.path.isabs(path) \
                else os.path.relpath(path, a.root)
            if fid.startswith("misra-c2012-") and msg.startswith("misra violation"):
                msg = "MISRA C 2012 rule " + fid[len("misra-c2012-"):]  # cppcheck has no rule texts
            findings[(rel, int(line), int(col) if col.isdigit() else 0, fid)] = msg

    src_cache = {}

    def source_line(rel, n):
        if rel not in src_cache:
            try:
                with open(os.path.join(a.root, rel), encoding="utf-8", errors="replace") as f:
                    src_cache[rel] = f.read().splitlines()
            except OSError:
                src_cache[rel] = []
        lines = src_cache[rel]
        return lines[n - 1] if 0 < n <= len(lines) else ""

    unlisted = []
    outside = sorted(k for k in findings if k[0] != "?" and not k[0].startswith("firmware/"))
    for k in outside:
        del findings[k]  # generated code (e.g. the NMPC solver's header in the build tree)
    for (rel, line, col, fid), msg in sorted(findings.items()):
        text = source_line(rel, line)
        for s in sups:
            if s["id"] == fid and fnmatch.fnmatch(rel, s["glob"]) and (s["rx"] is None or s["rx"].search(text)):
                s["hits"] += 1
                break
        else:
            unlisted.append(f"  {rel}:{line}:{col}: [{fid}] {msg}\n      | {text.strip()}")

    unjustified = sorted({s["id"] for s in sups
                          if s["id"].startswith("misra-c2012-") and s["id"][len("misra-c2012-"):] not in justified})

    print(f"MISRA C 2012 on firmware/ ({a.cppcheck_version}, misra addon, double + float builds): "
          f"{len(findings)} findings")
    for s in sups:
        what = s["glob"] + (f"  /{s['rx'].pattern}/" if s["rx"] else "")
        print(f"  {s['hits']:4d}  {s['id']:18s} {what}")
    if outside:
        print(f"  ({len(outside)} findings in files outside firmware/ -- generated code -- not judged)")
    stale = [s for s in sups if s["hits"] == 0]
    if stale:
        print("  note: deviations that match nothing now (could be removed): " +
              ", ".join(f"{a.suppressions}:{s['line']} {s['id']}" for s in stale))
    ok = True
    if not findings:
        print("misra: FAILED: no findings at all: cppcheck or its MISRA addon did not run")
        ok = False
    if unjustified:
        print(f"misra: FAILED: suppressed but not justified in {a.deviations}: {', '.join(unjustified)}")
        ok = False
    if unlisted:
        print(f"misra: FAILED: {len(unlisted)} findings not covered by {a.suppressions} "
              f"(fix them, or deviate with a justification in {a.deviations}):")
        print("\n".join(unlisted))
        ok = False
    if ok:
        print(f"misra: OK: every finding is a listed, justified deviation "
              f"({sum(s['hits'] for s in sups)} covered, 0 unlisted)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
