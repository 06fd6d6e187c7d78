#!/usr/bin/env python3
"""The Chapter 7 results table: every ch7 scenario on both plants, uncontrolled
and controlled, at the activation levels of Figures 7.6 / 7.12.

    .venv/bin/python -m detune_tools.chapter7_table [--detune build/bin/detune] [--out out/chapter7]

Runs `detune sim` (memq, one process) for each scenario with
bridge.detuning = none and with its own law, and prints a Markdown table of
max |roll|, the final roll amplitude (max |roll| over the last 100 s), the
final true frequency ratio, speed and heading, the largest heading
deviation from the mission heading, and how long after activation the roll
took to fall below 2 deg for good (summary.json roll_below_2deg_after_s); the same rows go to OUT/chapter7.json.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys

import numpy as np

from detune_tools.detune_log import read_log
from detune_tools import sweep

SCENARIOS = ["ch7-mpc", "ch7-es", "ch7-es-lcm-l1", "ch7-mpc-6dof", "ch7-es-6dof", "ch7-es-lcm-l1-6dof"]
ACTIVATION_DEG = [3.0, 5.0, 10.0]


def run(detune: str, scenario: str, out_dir: str, sets: dict) -> dict:
    path = os.path.join("sil", "scenarios", scenario + ".toml")
    rec = sweep.run_cell(detune, path, {}, sets, out_dir, keep_log=True)
    if rec["status"] != "ok":
        raise RuntimeError(f"chapter7_table: {scenario} {sets}: {rec['error']}")
    summary = rec["summary"]
    truth = read_log(rec["log"], os.path.dirname(os.path.dirname(detune))).table("PLANT_TRUTH")
    heading = np.asarray(truth["eta"])[:, 5]  # every ch7 scenario's mission heading is 0
    summary["final_heading_deg"] = math.degrees(math.remainder(heading[-1], 2 * math.pi))
    summary["max_abs_heading_deg"] = float(np.degrees(np.abs(np.remainder(heading + math.pi, 2 * math.pi) - math.pi)).max())
    return summary


def settle(summary: dict) -> str:
    t = summary.get("roll_below_2deg_after_s")
    return "not within the run" if t is None else f"{t:.0f}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--detune", default="build/bin/detune")
    ap.add_argument("--out", default="out/chapter7")
    ap.add_argument("--scenarios", nargs="*", default=SCENARIOS)
    a = ap.parse_args()
    rows = []
    print("| scenario | activation | uncontrolled max / final (deg) | controlled max / final (deg) | final ratio "
          "| final speed (m/s) / heading (deg) | max heading dev. (deg) | below 2 deg after (s) |")
    print("|---|---|---|---|---|---|---|---|")
    for sc in a.scenarios:
        off = run(a.detune, sc, os.path.join(a.out, sc, "none"), {"bridge.detuning": "none"})
        for act in ACTIVATION_DEG:
            on = run(a.detune, sc, os.path.join(a.out, sc, f"{act:g}deg"), {"bridge.activate_roll_deg": act})
            rows.append({"scenario": sc, "activate_roll_deg": act, "uncontrolled": off, "controlled": on})
            print(f"| {sc} | {act:g} deg | {off['max_abs_roll_deg']:.2f} / {off['final_roll_amplitude_deg']:.2f} "
                  f"| {on['max_abs_roll_deg']:.2f} / {on['final_roll_amplitude_deg']:.3f} | {on['final_freq_ratio']:.3f} "
                  f"| {on['final_speed_mps']:.2f} / {on['final_heading_deg']:.1f} | {on['max_abs_heading_deg']:.1f} "
                  f"| {settle(on)} |",
                  flush=True)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "chapter7.json"), "w") as f:
        json.dump(rows, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
