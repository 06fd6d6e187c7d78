#!/usr/bin/env python3
"""A scenario on the host and on the emulated Cortex-M7, side by side (processor in the loop).

    .venv/bin/python -m detune_tools.pil_compare SCENARIO... [--build build] [--out DIR] [--set KEY=VALUE ...]

Each scenario runs three times, closed loop against the same plant and seed, differing only in
`bridge.target` (docs/pil.md):
  host       the firmware in the bridge node, on the plant's samples as LCM messages (full precision);
  host_link  the serial-line application compiled for the host, fed the sentences a target gets
             (the sensors at the resolution of their sentences);
  qemu       the same application in the PIL image on qemu-system-arm -M mps2-an500 -icount.
It prints, per scenario and target: max and final roll (summary.json), the wall time, and the
largest difference over the run of each command (shaft-speed and rudder set-points, per
BRIDGE_CMD of the same plant step) and of the speed and heading set-points of the status, between
qemu and host_link (what the processor and its libm change) and between qemu and host (what the
serial line's resolution changes as well); and the target's instructions per dtn_bridge_step
(median / max over the run, from PIL_SERIAL). Exit status 1 if a run fails.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys

import numpy as np

from detune_tools import detune_log

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGETS = ("host", "host_link", "qemu")
COMMANDS = (("BRIDGE_CMD", "shaft_speed_setpoint", 1.0, "rev/s"),
            ("BRIDGE_CMD", "rudder_angle_setpoint", 180.0 / np.pi, "deg"),
            ("BRIDGE_STATUS", "speed_setpoint", 1.0, "m/s"),
            ("BRIDGE_STATUS", "heading_setpoint", 180.0 / np.pi, "deg"))


def run_one(build: str, scenario: str, target: str, out: str, sets: list[str]) -> dict:
    os.makedirs(out, exist_ok=True)
    log = os.path.join(out, "run.lcmlog")
    cmd = [os.path.join(build, "bin", "detune"), "sim", scenario, "--set", f"bridge.target={target}",
           "--set", "run.transport=memq", "--log", log, "--out", out]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, cwd=TOP, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"pil_compare: {scenario} on {target} failed ({p.returncode}):\n{p.stderr[-2000:]}")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    return {"summary": summary, "log": detune_log.read_log(log, build)}


def by_step(run, channel: str, field: str) -> dict:
    t = run.table(channel)
    return dict(zip(t["step"].astype(np.int64).tolist(), t[field].tolist()))


def largest_difference(a, b, channel: str, field: str, scale: float) -> float:
    x, y = by_step(a, channel, field), by_step(b, channel, field)
    common = sorted(set(x) & set(y))
    if not common:
        raise RuntimeError(f"pil_compare: no common steps on {channel}")
    d = np.array([x[k] - y[k] for k in common])
    if field == "heading_setpoint":
        d = np.angle(np.exp(1j * d))
    return float(np.max(np.abs(d)) * scale)


def compare(build: str, scenario: str, out: str, sets: list[str]) -> dict:
    name = os.path.splitext(os.path.basename(scenario))[0]
    runs = {t: run_one(build, scenario, t, os.path.join(out, name, t), sets) for t in TARGETS}
    row = {"scenario": name}
    for t, r in runs.items():
        s = r["summary"]
        row[t] = {"max_roll_deg": s["max_abs_roll_deg"], "final_roll_amplitude_deg": s["final_roll_amplitude_deg"],
                  "activation_time_s": s["activation_time_s"], "wall_s": s["wall_time_s"]}
    for other in ("host_link", "host"):
        row[f"qemu_vs_{other}"] = {f"{field} [{unit}]": largest_difference(runs["qemu"]["log"], runs[other]["log"],
                                                                           channel, field, scale)
                                   for channel, field, scale, unit in COMMANDS}
    serial = runs["qemu"]["log"].table("PIL_SERIAL")
    steps = serial["step_instructions"][serial["cycle"] >= 0].astype(np.int64).tolist()
    row["target_step_instructions"] = {"median": int(statistics.median(steps)), "max": int(max(steps)),
                                       "cycles": len(steps)}
    return row


def print_row(row: dict) -> None:
    print(f"== {row['scenario']}")
    for t in TARGETS:
        r = row[t]
        act = r["activation_time_s"]
        print(f"  {t:10s} max roll {r['max_roll_deg']:7.3f} deg, final {r['final_roll_amplitude_deg']:7.3f} deg, "
              f"activation {act if act is None else round(act, 1)} s, wall {r['wall_s']:.1f} s")
    for other in ("host_link", "host"):
        diffs = ", ".join(f"{k} {v:.3g}" for k, v in row[f"qemu_vs_{other}"].items())
        print(f"  largest |qemu - {other}|: {diffs}")
    s = row["target_step_instructions"]
    print(f"  target dtn_bridge_step: median {s['median']:,}, max {s['max']:,} instructions over {s['cycles']} cycles")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario", nargs="+")
    ap.add_argument("--build", default=os.path.join(TOP, "build"))
    ap.add_argument("--out", default=os.path.join(TOP, "out", "pil_compare"))
    ap.add_argument("--set", action="append", default=[], help="KEY=VALUE for every run (repeatable)")
    ap.add_argument("--json", default=None, help="write the rows here too")
    a = ap.parse_args(argv)
    rows = []
    try:
        for sc in a.scenario:
            rows.append(compare(os.path.abspath(a.build), os.path.abspath(sc), a.out, a.set))
            print_row(rows[-1])
    except RuntimeError as e:
        print(e, file=sys.stderr)
        return 1
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f, indent=2)
            f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
