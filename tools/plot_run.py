#!/usr/bin/env python3
"""Plot one Detune run from its LCM log, in the layout of Figures 6.4-6.6.

    python -m detune_tools.plot_run LOG --out DIR [--build BUILD_DIR] [--compare OTHER_LOG] [--format png|pdf|svg]

Writes DIR/run.<fmt> (roll, frequency ratio, speed, heading, rudder, shaft speed, bridge
mode), DIR/roll.<fmt> (roll alone, with --compare a second run beside it) and
DIR/bridge.<fmt> (the omega_e estimates of the observers that ran against the truth, the
detuning cost, the thrust demand). Degrees at this edge only.

Everything a figure says about a run comes from the run's own configuration, the
effective scenarios the log carries on RUN_CONFIG: its label (the detuning law and how it
activates, "uncontrolled" for bridge.detuning = none, and "what-if" with the keys that
differ when the bridge ran another configuration than the plant's, as a replay with
--config/--set does), the title (scenario, sea state, the bridge's omega_phi), the
resonance band 2 omega_phi (1 -+ bridge.return.ratio_margin / 2) shaded, and which
observers ran (the EKF only with estimate_source ekf/fused or observer.ekf.run = always).
The activation is marked where the bridge's mode first turns ACTIVE. Set-points are drawn
dashed, thinner and behind the actual values.
"""
from __future__ import annotations

import argparse
import os
import tomllib

import numpy as np

from detune_tools.detune_log import read_log

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MODES = {0: "MONITOR", 1: "ACTIVE"}
FORMATS = ("png", "pdf", "svg")
PLANT_SOURCE_ID = 1  # kPlantSourceId (sil/nodes): every other RUN_CONFIG is the bridge's
LAWS = {"ramp": "ramp detuning (Ch. 6)", "es": "extremum seeking (Sec. 7.4)",
        "es_lcm": "limit-cycle ES (Sec. 7.5)", "mpc": "MPC (Sec. 7.3)"}
ACTUAL = {"lw": 1.1, "zorder": 3}  # actual values on top
SETPOINT = {"ls": "--", "lw": 0.7, "zorder": 2, "alpha": 0.8}  # set-points behind, dashed, thinner


def flat(table: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in table.items():
        key = f"{prefix}{k}"
        out.update(flat(v, key + ".") if isinstance(v, dict) else {key: v})
    return out


class RunConfig:
    """The run's configuration as the log recorded it: the plant's and the bridge's scenario."""

    def __init__(self, configs: dict):
        if not configs:
            raise SystemExit("the log has no RUN_CONFIG: is it a Detune run log?")
        plant_text = configs.get(PLANT_SOURCE_ID)
        bridge_texts = [t for s, t in configs.items() if s != PLANT_SOURCE_ID]
        bridge_text = bridge_texts[-1] if bridge_texts else plant_text
        self.bridge = flat(tomllib.loads(bridge_text))
        self.plant = flat(tomllib.loads(plant_text)) if plant_text else self.bridge

    def what_if(self) -> list:
        """'key = value' of the bridge's keys that differ from the plant's (a replayed what-if)."""
        return [f"{k} = {v}" for k, v in sorted(self.bridge.items())
                if k != "run.name" and self.plant.get(k) != v]

    def law(self) -> str:
        law = self.bridge["bridge.detuning"]
        if law == "none":
            return "uncontrolled"
        if self.bridge["bridge.activation"] == "time":
            when = f"active at t = {self.bridge['bridge.activate_time']:g} s"
        else:
            when = f"active at roll > {self.bridge['bridge.activate_roll_deg']:g} deg"
        return f"{LAWS.get(law, law)}, {when}"

    def label(self) -> str:
        diff = self.what_if()
        return self.law() + (f" [what-if: {', '.join(diff)}]" if diff else "")

    def omega_phi(self) -> float:
        return self.bridge["bridge.omega_phi"]

    def band(self) -> tuple:
        """omega_e edges of the resonance band: 2 omega_phi -+ ratio_margin omega_phi."""
        m = self.bridge["bridge.return.ratio_margin"]
        return ((2.0 - m) * self.omega_phi(), (2.0 + m) * self.omega_phi())

    def sea_state(self) -> str:
        p = self.plant
        if p["waves.kind"] == "regular":
            return f"regular waves, amplitude {p['waves.amplitude']:g} m, length {p['waves.length']:g} m"
        return f"{p['waves.kind'].upper()} Hs {p['waves.hs']:g} m, Tp {p['waves.tp']:g} s"

    def ekf_ran(self) -> bool:
        return self.bridge["observer.ekf.run"] == "always" or self.bridge["bridge.estimate_source"] in ("ekf", "fused")

    def name(self) -> str:
        return self.plant.get("run.name") or "run"


def series(run):
    truth, status, command = run.table("PLANT_TRUTH"), run.table("BRIDGE_STATUS"), run.table("BRIDGE_CMD")
    if not truth:
        raise SystemExit("the log has no PLANT_TRUTH messages: is it a Detune run log?")
    omega_phi = truth["omega_phi"]
    empty = np.zeros(0)
    s = {
        "t": truth["utime"] * 1e-6,
        "roll": np.degrees(truth["eta"][:, 3]),
        "heading": np.degrees(truth["eta"][:, 5]),
        "u": truth["nu"][:, 0],
        "ratio": truth["omega_e"] / omega_phi,
        "omega_phi_true": omega_phi[0],
        "rudder": np.degrees(truth["rudder_angle"]),
        "shaft": truth["shaft_speed"],
        "ts": status.get("utime", empty) * 1e-6,
        "ratio_desired": status.get("omega_e_desired", empty) / omega_phi[0],
        "u_d": status.get("speed_setpoint", empty),
        "psi_d": np.degrees(status.get("heading_setpoint", empty)),
        "mode": status.get("mode", empty),
        "omega_e": truth["omega_e"],
        "omega_e_used": status.get("omega_e_estimate", empty),
        "omega_e_ekf": status.get("omega_e_ekf", empty),
        "omega_e_ekf_bound": status.get("omega_e_ekf_bound", empty),
        "omega_e_aranovskii": status.get("omega_e_aranovskii", empty),
        "cost": status.get("detuning_cost", empty),
        "thrust": status.get("thrust_demand", empty),
        "tc": command.get("utime", empty) * 1e-6,
        "shaft_d": command.get("shaft_speed_setpoint", empty),
        "rudder_d": np.degrees(command.get("rudder_angle_setpoint", empty)),
    }
    active = np.flatnonzero(s["mode"] == 1)
    s["activation_s"] = s["ts"][active[0]] if len(active) else None
    return s


def mark_activation(axes, s, label=True):
    if s["activation_s"] is None:
        return
    for i, a in enumerate(axes):
        a.axvline(s["activation_s"], color="tab:red", lw=0.8, ls=":", zorder=4,
                  label=f"activation, t = {s['activation_s']:g} s" if label and i == 0 else None)


def shade_band(ax, config, scale=1.0):
    """The resonance band in omega_e (scale 1) or in the plotted ratio (scale 1/omega_phi)."""
    lo, hi = config.band()
    m = config.bridge["bridge.return.ratio_margin"]
    ax.axhspan(lo * scale, hi * scale, color="tab:orange", alpha=0.15, zorder=1, lw=0,
               label=f"resonance band $2\\omega_\\phi \\pm {m:g}\\,\\omega_\\phi$")


def finish(fig, axes, title, path):
    """Grid, legends where there are labels, title on top, write the figure (format by extension)."""
    for a in axes:
        a.grid(True, lw=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(loc="upper right", fontsize=7)
    axes[0].set_title(title, fontsize=9)
    fig.tight_layout()
    if path:
        fig.savefig(path, dpi=110)


def title(config, what):
    return (f"{what}, {config.name()}: {config.label()}\n{config.sea_state()}, "
            f"bridge $\\omega_\\phi$ = {config.omega_phi():g} rad/s")


def plot_run(s, config, path=None):
    fig, axes = plt.subplots(7, 1, figsize=(10, 15), sharex=True)
    ax = axes[0]
    ax.plot(s["t"], s["roll"], lw=0.8, label="roll $\\phi$")
    ax.set_ylabel("roll (deg)")
    ax = axes[1]
    shade_band(ax, config, 1.0 / s["omega_phi_true"])
    ax.plot(s["t"], s["ratio"], **ACTUAL, label="$\\omega_e/\\omega_\\phi$ (actual)")
    if config.bridge["bridge.detuning"] != "none":
        ax.plot(s["ts"], s["ratio_desired"], **SETPOINT, label="$\\omega_{e,d}/\\omega_\\phi$ (desired)")
    ax.set_ylabel("frequency ratio (-)")
    for ax, actual, t_set, setpoint, unit, (la, ls) in (
            (axes[2], "u", "ts", "u_d", "speed (m/s)", ("$u$", "$u_d$")),
            (axes[3], "heading", "ts", "psi_d", "heading (deg)", ("$\\psi$", "$\\psi_d$")),
            (axes[4], "rudder", "tc", "rudder_d", "rudder (deg)", ("$\\delta_r$", "$\\delta_{r,d}$")),
            (axes[5], "shaft", "tc", "shaft_d", "shaft (rev/s)", ("$n_p$", "$n_{p,d}$"))):
        ax.plot(s["t"], s[actual], **ACTUAL, label=la)
        ax.plot(s[t_set], s[setpoint], **SETPOINT, label=ls)
        ax.set_ylabel(unit)
    ax = axes[6]
    ax.step(s["ts"], s["mode"], where="post")
    ax.set_yticks(list(MODES), list(MODES.values()))
    ax.set_ylabel("bridge mode")
    ax.set_xlabel("time (s)")
    mark_activation(axes, s)
    finish(fig, axes, title(config, "Run"), path)
    return fig


def plot_bridge(s, config, path=None):
    """What the bridge believed and asked for: the omega_e estimates of the observers that
    ran against the truth, the detuning cost (7.29) (or the limit-cycle amplitude), the thrust."""
    fig, axes = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    ax = axes[0]
    shade_band(ax, config)
    ax.plot(s["t"], s["omega_e"], "k", lw=1.0, zorder=3, label="$\\omega_e$ (true)")
    if config.ekf_ran():
        ax.plot(s["ts"], s["omega_e_ekf"], lw=0.8, label="EKF (Ch. 8)")
        ax.fill_between(s["ts"], s["omega_e_ekf"] - s["omega_e_ekf_bound"],
                        s["omega_e_ekf"] + s["omega_e_ekf_bound"], alpha=0.2, label="EKF 99 % bound (8.25)")
    if len(s["omega_e_aranovskii"]) and np.ptp(s["omega_e_aranovskii"]) > 0:
        ax.plot(s["ts"], s["omega_e_aranovskii"], lw=0.8, label="signal-based (Ch. 9)")
    if config.bridge["bridge.detuning"] != "none":
        ax.plot(s["ts"], s["omega_e_used"], **SETPOINT,
                label=f"used by the detuning law ({config.bridge['bridge.estimate_source']})")
    lo, hi = np.percentile(s["omega_e"], [0, 100])
    ax.set_ylim(min(lo, config.band()[0]) - 0.1, max(hi, config.band()[1]) + 0.1)
    ax.set_ylabel("$\\omega_e$ (rad/s)")
    axes[1].plot(s["ts"], s["cost"])
    axes[1].set_ylabel("cost J (7.29) / amplitude")
    axes[2].plot(s["ts"], s["thrust"] * 1e-6)
    axes[2].set_ylabel("thrust demand (MN)")
    axes[2].set_xlabel("time (s)")
    mark_activation(axes, s)
    finish(fig, axes, title(config, "Bridge estimates and demands"), path)
    return fig


def plot_roll(s, config, path=None, other=None, other_config=None):
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    label = config.label()
    axes[0].plot(s["t"], s["roll"], lw=0.8, zorder=3, label=label)
    if other is not None:
        axes[0].plot(other["t"], other["roll"], lw=0.8, alpha=0.7, zorder=2, label=other_config.label())
    axes[0].set_ylabel("$\\phi$ (deg)")
    shade_band(axes[1], config, 1.0 / s["omega_phi_true"])
    axes[1].plot(s["t"], s["ratio"], **ACTUAL, label=f"{label} (actual)")
    if config.bridge["bridge.detuning"] != "none":
        axes[1].plot(s["ts"], s["ratio_desired"], **SETPOINT, label=f"{label} (desired)")
    if other is not None:
        axes[1].plot(other["t"], other["ratio"], lw=0.8, alpha=0.7, zorder=2, label=other_config.label())
    axes[1].set_ylabel("$\\omega_e/\\omega_\\phi$ (-)")
    axes[1].set_xlabel("time (s)")
    mark_activation(axes, s)
    finish(fig, axes, title(config, "Roll and frequency ratio"), path)
    return fig


def figures(log, build=None, compare=None) -> dict:
    """name -> matplotlib Figure of the run (and the --compare run in "roll"), not yet written."""
    run = read_log(log, build)
    s, config = series(run), RunConfig(run.configs)
    other = other_config = None
    if compare:
        other_run = read_log(compare, build)
        other, other_config = series(other_run), RunConfig(other_run.configs)
    return {"run": plot_run(s, config), "roll": plot_roll(s, config, None, other, other_config),
            "bridge": plot_bridge(s, config)}


def texts(fig) -> dict:
    """What a reader sees as words: {"titles": [...], "legends": [...]} (tests read these)."""
    titles = [a.get_title() for a in fig.axes if a.get_title()]
    legends = [t.get_text() for a in fig.axes if a.get_legend() for t in a.get_legend().get_texts()]
    return {"titles": titles, "legends": legends}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("log")
    p.add_argument("--out", required=True, help="output folder for the figures")
    p.add_argument("--build", default=None, help="build folder holding generated/python (default ./build)")
    p.add_argument("--compare", default=None, help="a second log (e.g. the uncontrolled run) for roll.<format>")
    p.add_argument("--format", default="png", choices=FORMATS, help="figure file format (default png)")
    a = p.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    written = []
    for name, fig in figures(a.log, a.build, a.compare).items():
        path = os.path.join(a.out, f"{name}.{a.format}")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    print(f"plot_run: wrote {', '.join(written)}")


if __name__ == "__main__":
    main()
