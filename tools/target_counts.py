#!/usr/bin/env python3
"""Instructions of the bridge cycle counted on the emulated Cortex-M7 (processor in the loop).

    .venv/bin/python -m detune_tools.target_counts [--build build] [--cycles 2000] [--law LAW ...] [--json FILE]

For each detuning law, its Chapter 6/7 scenario (the same pairs as tools/callgrind_bridge.sh and
tools/callgrind_driver.cpp: none and es on ch7-es, ramp on ch6-s3, es_lcm on ch7-es-lcm-l1, mpc on
ch7-mpc) runs with `bridge.target = "qemu"`: the PIL image on qemu-system-arm -M mps2-an500 under
-icount, against the reduced plant, in one process (memq). The target reports, per cycle, the
virtual time of dtn_bridge_step() and of its whole cycle (the sensor lines parsed, the step, the
sentences written), which the gateway turns into instructions (2^shift ns an instruction) and logs
on PIL_SERIAL (docs/pil.md). The measured stretch is --cycles consecutive cycles from the first
cycle in which the law is active (none: from the first cycle with the parametric-roll alarm), as
callgrind_bridge.sh measures the host build: median and max over it; and the max over every cycle
of the run (run_max). The NMPC's worst solve is the dearest cycle of the whole mpc run (its solves
differ more from one to the next than a 2000-cycle stretch samples): the solve and the rest of its
cycle (~5,000 instructions on the target), as the target has no cheaper way to isolate it.

Under -icount a virtual ns is 2^shift instructions, and END's costs are on the target's busy clock
(its timer less the time spun waiting for a full UART transmitter: docs/pil.md), so the counts are
the instructions the cycle's code executed. Not quite alone: the UART receive interrupt's
instructions for bytes that arrive while a line is handled are in them, and when bytes arrive is
the host's scheduling; one run each, the spread between runs not measured here.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

import numpy as np

from detune_tools import detune_log

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# law -> (scenario, extra --set): the one list of what is measured on each law.
LAWS = {
    "none": ("ch7-es.toml", ["bridge.detuning=none"]),
    "ramp": ("ch6-s3.toml", []),
    "es": ("ch7-es.toml", []),
    "es_lcm": ("ch7-es-lcm-l1.toml", []),
    "mpc": ("ch7-mpc.toml", []),
}
MODE_ACTIVE = 1
ALARM_PARAMETRIC_ROLL = 1 << 0  # DTN_ALARM_PARAMETRIC_ROLL, firmware/include/detune/bridge.h
# The clock the share of the bridge period is stated at, and the bound it is: one instruction a
# clock cycle (a Cortex-M7 issues up to two; its flash wait states and FPU latencies take more).
CLOCK_HZ = 400e6


def stretch_start(status: dict, law: str, from_start: bool = False) -> float | None:
    """The time of the first cycle with the law active (none: with the parametric-roll alarm);
    from_start: the first cycle (bench --smoke, whose runs end before any activation)."""
    if from_start:
        return float(status["utime"][0]) if len(status["utime"]) else None
    if law == "none":
        hit = (status["alarms"].astype(np.int64) & ALARM_PARAMETRIC_ROLL) != 0
    else:
        hit = status["mode"] == MODE_ACTIVE
    return float(status["utime"][np.argmax(hit)]) if hit.any() else None


def measure(build: str, law: str, cycles: int, work: str, duration: float | None = None,
            from_start: bool = False) -> dict:
    """Runs the law's scenario on the target; its instruction counts over the stretch."""
    scenario, sets = LAWS[law]
    log = os.path.join(work, f"{law}.lcmlog")
    out = os.path.join(work, law)
    cmd = [os.path.join(build, "bin", "detune"), "sim", os.path.join(TOP, "sil", "scenarios", scenario),
           "--set", "bridge.target=qemu", "--set", "run.transport=memq", "--log", log, "--out", out]
    for s in sets:
        cmd += ["--set", s]
    if duration is not None:
        cmd += ["--set", f"run.duration={duration}"]
    p = subprocess.run(cmd, cwd=TOP, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"target_counts: {law}: detune sim failed ({p.returncode}):\n{p.stderr[-2000:]}")
    run = detune_log.read_log(log, build)
    serial = run.table("PIL_SERIAL")
    status = run.table("BRIDGE_STATUS")
    if not serial or not status:
        raise RuntimeError(f"target_counts: {law}: the log has no PIL_SERIAL or BRIDGE_STATUS")
    start = stretch_start(status, law, from_start)
    if start is None:
        raise RuntimeError(f"target_counts: {law}: the law never became active in {scenario}")
    in_run = serial["cycle"] >= 0  # cycle -1 is the start-up exchange
    after = in_run & (serial["utime"] >= start)
    step = serial["step_instructions"][after][:cycles].astype(np.int64)
    whole = serial["cycle_instructions"][after][:cycles].astype(np.int64)
    if len(step) == 0:
        raise RuntimeError(f"target_counts: {law}: no cycle after the activation at {start * 1e-6:.1f} s")
    with open(os.path.join(out, "summary.json")) as f:
        wall = json.load(f).get("wall_time_s")
    every_cycle = serial["step_instructions"][in_run].astype(np.int64)
    return {"median": int(statistics.median(step.tolist())), "max": int(step.max()),
            "run_max": int(every_cycle.max()),
            "cycle_median": int(statistics.median(whole.tolist())), "cycle_max": int(whole.max()),
            "cycles": int(len(step)), "_from_s": start * 1e-6, "_wall_s": wall, "_scenario": scenario[:-5]}


def figures(build: str, cycles: int, laws=None, duration: float | None = None, from_start: bool = False) -> dict:
    """bench.json's target figures: target_cycle_instructions (per law), target_mpc_solve_instructions_max."""
    result = {}
    with tempfile.TemporaryDirectory() as work:
        for law in laws or LAWS:
            result[law] = measure(build, law, cycles, work, duration, from_start)
    out = {"target_cycle_instructions": result, "target_clock_hz": CLOCK_HZ}
    if "mpc" in result:
        out["target_mpc_solve_instructions_max"] = result["mpc"]["run_max"]
    return out


def share_of_period(instructions: int, period_s: float = 0.1) -> float:
    """The share of the bridge period `instructions` take at CLOCK_HZ, one instruction a cycle."""
    return instructions / (CLOCK_HZ * period_s)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(TOP, "build"))
    ap.add_argument("--cycles", type=int, default=2000)
    ap.add_argument("--law", action="append", choices=sorted(LAWS), help="(repeatable) default: every law")
    ap.add_argument("--duration", type=float, default=None, help="run.duration of every run (default: the scenario's)")
    ap.add_argument("--json", default=None, help="write the figures here too")
    a = ap.parse_args(argv)
    try:
        r = figures(os.path.abspath(a.build), a.cycles, a.law, a.duration)
    except RuntimeError as e:
        print(e, file=sys.stderr)
        return 1
    for law, c in r["target_cycle_instructions"].items():
        print(f"{law:7s} {c['_scenario']:14s} step {c['median']:>10,} / {c['max']:>10,}   "
              f"cycle {c['cycle_median']:>10,} / {c['cycle_max']:>10,}   {c['cycles']} cycles from "
              f"{c['_from_s']:.1f} s; max = {100 * share_of_period(c['max']):.2f} % of 100 ms at "
              f"{CLOCK_HZ / 1e6:.0f} MHz; wall {c['_wall_s']:.1f} s")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(r, f, indent=2)
            f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
