#!/usr/bin/env python3
"""Plot one Detune run from its LCM log, in the layout of Figures 6.4-6.6.

    python -m detune_tools.plot_run LOG --out DIR [--build BUILD_DIR] [--compare OTHER_LOG]

Writes DIR/run.png (roll, frequency ratio, speed, heading, rudder, shaft
speed, bridge mode), DIR/roll.png (roll alone, with --compare the second
run, e.g. the uncontrolled one, beside it) and DIR/bridge.png (the omega_e
estimates of both observers against the truth, the detuning cost, the thrust
demand). Degrees at this edge only.
"""
from __future__ import annotations

import argparse
import os
import sys

import numpy as np

from detune_tools.detune_log import read_log

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MODES = {0: "MONITOR", 1: "ACTIVE"}


def scenario_name(run):
    """run.name of the effective scenario logged on RUN_CONFIG, or None."""
    import tomllib

    for text in run.configs.values():
        return tomllib.loads(text).get("run", {}).get("name")
    return None


def finish(fig, axes, title, path):
    """Grid, legends where there are labels, title on top, write the PNG."""
    for a in axes:
        a.grid(True, lw=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(loc="upper right", fontsize=8)
    axes[0].set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def series(run):
    truth, status, command = run.table("PLANT_TRUTH"), run.table("BRIDGE_STATUS"), run.table("BRIDGE_CMD")
    if not truth:
        raise SystemExit("the log has no PLANT_TRUTH messages: is it a Detune run log?")
    omega_phi = truth["omega_phi"]
    return {
        "t": truth["utime"] * 1e-6,
        "roll": np.degrees(truth["eta"][:, 3]),
        "heading": np.degrees(truth["eta"][:, 5]),
        "u": truth["nu"][:, 0],
        "ratio": truth["omega_e"] / omega_phi,
        "rudder": np.degrees(truth["rudder_angle"]),
        "shaft": truth["shaft_speed"],
        "ts": status.get("utime", np.zeros(0)) * 1e-6,
        "ratio_desired": status.get("omega_e_desired", np.zeros(0)) / omega_phi[0],
        "ratio_estimate": status.get("freq_ratio_estimate", np.zeros(0)),
        "u_d": status.get("speed_setpoint", np.zeros(0)),
        "psi_d": np.degrees(status.get("heading_setpoint", np.zeros(0))),
        "mode": status.get("mode", np.zeros(0)),
        "omega_e": truth["omega_e"],
        "omega_e_used": status.get("omega_e_estimate", np.zeros(0)),
        "omega_e_ekf": status.get("omega_e_ekf", np.zeros(0)),
        "omega_e_ekf_bound": status.get("omega_e_ekf_bound", np.zeros(0)),
        "omega_e_aranovskii": status.get("omega_e_aranovskii", np.zeros(0)),
        "cost": status.get("detuning_cost", np.zeros(0)),
        "thrust": status.get("thrust_demand", np.zeros(0)),
        "tc": command.get("utime", np.zeros(0)) * 1e-6,
        "shaft_d": command.get("shaft_speed_setpoint", np.zeros(0)),
        "rudder_d": np.degrees(command.get("rudder_angle_setpoint", np.zeros(0))),
    }


def plot_run(s, title, path):
    fig, axes = plt.subplots(7, 1, figsize=(10, 15), sharex=True)
    ax = axes[0]
    ax.plot(s["t"], s["roll"], lw=0.8, label="roll $\\phi$")
    ax.set_ylabel("roll (deg)")
    ax = axes[1]
    ax.plot(s["t"], s["ratio"], label="$\\omega_e/\\omega_\\phi$ (actual)")
    ax.plot(s["ts"], s["ratio_desired"], "--", label="$\\omega_{e,d}/\\omega_\\phi$ (desired)")
    ax.axhline(2.0, color="grey", lw=0.5)
    ax.set_ylabel("frequency ratio (-)")
    ax = axes[2]
    ax.plot(s["t"], s["u"], label="$u$")
    ax.plot(s["ts"], s["u_d"], "--", label="$u_d$")
    ax.set_ylabel("speed (m/s)")
    ax = axes[3]
    ax.plot(s["t"], s["heading"], label="$\\psi$")
    ax.plot(s["ts"], s["psi_d"], "--", label="$\\psi_d$")
    ax.set_ylabel("heading (deg)")
    ax = axes[4]
    ax.plot(s["t"], s["rudder"], label="$\\delta_r$")
    ax.plot(s["tc"], s["rudder_d"], "--", lw=0.8, label="$\\delta_{r,d}$")
    ax.set_ylabel("rudder (deg)")
    ax = axes[5]
    ax.plot(s["t"], s["shaft"], label="$n_p$")
    ax.plot(s["tc"], s["shaft_d"], "--", label="$n_{p,d}$")
    ax.set_ylabel("shaft (rev/s)")
    ax = axes[6]
    ax.step(s["ts"], s["mode"], where="post")
    ax.set_yticks(list(MODES), list(MODES.values()))
    ax.set_ylabel("bridge mode")
    ax.set_xlabel("time (s)")
    finish(fig, axes, title, path)


def plot_bridge(s, title, path):
    """What the bridge believed and asked for: omega_e estimates against the truth,
    the detuning cost (7.29) (or the limit-cycle amplitude), the thrust demand."""
    fig, axes = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    ax = axes[0]
    ax.plot(s["t"], s["omega_e"], "k", lw=1.0, label="$\\omega_e$ (true)")
    if len(s["omega_e_ekf"]):
        ax.plot(s["ts"], s["omega_e_ekf"], lw=0.8, label="EKF (Ch. 8)")
        ax.fill_between(s["ts"], s["omega_e_ekf"] - s["omega_e_ekf_bound"],
                        s["omega_e_ekf"] + s["omega_e_ekf_bound"], alpha=0.2, label="EKF 99 % bound (8.25)")
        ax.plot(s["ts"], s["omega_e_aranovskii"], lw=0.8, label="signal-based (Ch. 9)")
        ax.plot(s["ts"], s["omega_e_used"], "--", lw=0.8, label="used by the detuning law")
    lo, hi = np.percentile(s["omega_e"], [0, 100])
    ax.set_ylim(lo - 0.1, hi + 0.1)
    ax.set_ylabel("$\\omega_e$ (rad/s)")
    axes[1].plot(s["ts"], s["cost"])
    axes[1].set_ylabel("cost J (7.29) / amplitude")
    axes[2].plot(s["ts"], s["thrust"] * 1e-6)
    axes[2].set_ylabel("thrust demand (MN)")
    axes[2].set_xlabel("time (s)")
    finish(fig, axes, title, path)


def plot_roll(s, title, path, other=None, other_label="uncontrolled"):
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    axes[0].plot(s["t"], s["roll"], lw=0.8, label="controlled")
    if other is not None:
        axes[0].plot(other["t"], other["roll"], lw=0.8, alpha=0.7, label=other_label)
    axes[0].set_ylabel("$\\phi$ (deg)")
    axes[1].plot(s["t"], s["ratio"], label="controlled (actual)")
    axes[1].plot(s["ts"], s["ratio_desired"], "--", label="controlled (desired)")
    if other is not None:
        axes[1].plot(other["t"], other["ratio"], label=other_label)
    axes[1].set_ylabel("$\\omega_e/\\omega_\\phi$ (-)")
    axes[1].set_xlabel("time (s)")
    finish(fig, axes, title, path)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("log")
    p.add_argument("--out", required=True, help="output folder for the PNG files")
    p.add_argument("--build", default=None, help="build folder holding generated/python (default ./build)")
    p.add_argument("--compare", default=None, help="a second log (e.g. the uncontrolled run) for roll.png")
    a = p.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    run = read_log(a.log, a.build)
    s = series(run)
    name = scenario_name(run) or os.path.basename(os.path.dirname(os.path.abspath(a.log)))
    plot_run(s, f"Detune run {name}", os.path.join(a.out, "run.png"))
    plot_bridge(s, f"Bridge estimates and demands, {name}", os.path.join(a.out, "bridge.png"))
    other = series(read_log(a.compare, a.build)) if a.compare else None
    plot_roll(s, f"Roll and frequency ratio, {name}", os.path.join(a.out, "roll.png"), other)
    print(f"plot_run: wrote {a.out}/run.png, {a.out}/roll.png and {a.out}/bridge.png")


if __name__ == "__main__":
    main()
