#!/usr/bin/env python3
"""Figures 4.1 and 4.3 of Breu (2013): the 6-DOF ship against the time-varying 1-DOF
model (4.10) and the Mathieu model (4.11), at constant speed (Table 4.1) and in the speed
ramp of Table 4.2.

    python -m detune_tools.compare_models --out DIR [--detune BIN] [--constant-log LOG] [--ramp-log LOG]
                            [--identified JSON]

Without logs it runs sil/scenarios/ch4-constant-speed.toml and ch4-speed-ramp.toml (6-DOF,
memq, 1000 s each) into DIR. The parameters s of both 1-DOF models are identified by
tools/identify.py on the constant-speed log ((4.14)/(4.15), the Table 4.1 set; Table 4.2
repeats the Table 4.1 set for the time-varying model) unless --identified gives an
identified.json. Each 1-DOF model is then integrated from the 6-DOF run's initial roll,
driven as in Section 4.1: the time-varying model by the 6-DOF run's true integral of omega_e
(PLANT_TRUTH.wave_phase), the Mathieu model by omega_e,f t with omega_e,f the low-pass-filtered
omega_e (the reduced plant cannot be fed a recorded omega_e, so the two equations are integrated
here, with m44, d44 of the 6-DOF hull).

Writes, per case (constant, ramp): DIR/fig4_1_constant.png / fig4_3_ramp.png (roll; omega_e /
omega_phi and its filtered value; spring torque over roll k4/phi, k_phi,c/phi_c, k_phi,m/phi_m),
DIR/<case>.csv (the time series) and DIR/comparison.json (parameters, steady amplitudes, phase
errors of phi_c and phi_m against phi).

API: `simulate_1dof(...)`, `phase_error(...)`, `compare(...)`.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

from detune_tools import identify as ident
from detune_tools import roll_model
from detune_tools import sweep

SCENARIOS = {"constant": "ch4-constant-speed.toml", "ramp": "ch4-speed-ramp.toml"}


def run_scenario(detune: str, case: str, out_dir: str) -> str:
    """detune sim of the case's ch4 scenario (memq) into out_dir/<case>/run.lcmlog; returns the log path."""
    path = os.path.join(ROOT, "sil", "scenarios", SCENARIOS[case])
    rec = sweep.run_cell(detune, path, {}, {}, os.path.join(out_dir, case), keep_log=True)
    if rec["status"] != "ok":
        raise RuntimeError(f"compare_models: {path}: {rec['error']}")
    return rec["log"]


def simulate_1dof(t: np.ndarray, theta: np.ndarray, s: dict, phi0: float, p0: float,
                  m44: float, d44: float) -> np.ndarray:
    """Roll of m44 phi'' + d44 phi' + [k44 + k_phi_t cos(theta(t) + alpha_phi)] phi + k_phi3 phi^3 = 0,
    (4.10) with theta = the integral of omega_e, (4.11) with theta = omega_e,f t, theta given at the
    samples t. Classical RK4 on the log's own time grid (the plant's integrator and step, 0.05 s),
    theta at the half steps interpolated linearly (its curvature, d omega_e/dt, is ~1e-4 rad/s^2:
    an error of ~3e-8 rad). Returns phi at t."""
    k44, kt, al, k3 = s["k44"], s["k_phi_t"], s["alpha_phi"], s["k_phi3"]
    tt = [float(v) for v in t]
    th = [float(v) for v in theta]
    cos = math.cos

    def acc(phi, p, thv):
        return -(d44 * p + (k44 + kt * cos(thv + al)) * phi + k3 * phi * phi * phi) / m44

    out = [0.0] * len(tt)
    phi, p = float(phi0), float(p0)
    out[0] = phi
    for i in range(len(tt) - 1):
        h = tt[i + 1] - tt[i]
        tha, thb = th[i], th[i + 1]
        thm = 0.5 * (tha + thb)
        a1 = acc(phi, p, tha)
        p2 = p + 0.5 * h * a1
        a2 = acc(phi + 0.5 * h * p, p2, thm)
        p3 = p + 0.5 * h * a2
        a3 = acc(phi + 0.5 * h * p2, p3, thm)
        p4 = p + h * a3
        a4 = acc(phi + h * p3, p4, thb)
        phi += h / 6.0 * (p + 2.0 * p2 + 2.0 * p3 + p4)
        p += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        out[i + 1] = phi
    return np.asarray(out)


def spring(phi: np.ndarray, theta: np.ndarray, s: dict) -> np.ndarray:
    """(4.12)/(4.13): [k44 + k_phi_t cos(theta + alpha_phi)] phi + k_phi3 phi^3."""
    return (s["k44"] + s["k_phi_t"] * np.cos(theta + s["alpha_phi"])) * phi + s["k_phi3"] * phi ** 3


def analytic_phase(t: np.ndarray, x: np.ndarray, omega: float, half_band: float = 0.5):
    """Instantaneous phase and envelope of x by the Hilbert transform of x band-passed
    (FFT mask) to omega * [1 - half_band, 1 + half_band]."""
    from scipy.signal import hilbert

    n = len(x)
    dt = float(np.median(np.diff(t)))
    spec = np.fft.rfft(x - np.mean(x))
    w = 2 * np.pi * np.fft.rfftfreq(n, dt)
    spec[(w < omega * (1 - half_band)) | (w > omega * (1 + half_band))] = 0.0
    xb = np.fft.irfft(spec, n)
    z = hilbert(xb)
    return np.unwrap(np.angle(z)), np.abs(z)


def phase_error(t: np.ndarray, ref: np.ndarray, model: np.ndarray, omega_roll: float, window) -> dict:
    """Phase of `model` minus phase of `ref` (Hilbert, band-passed around omega_roll), wrapped to
    (-pi, pi], over the window [t0, t1]: mean of its absolute value, its value at the end, and
    the envelopes' mean ratio there. Where the model's envelope is below 1 % of the reference's
    the phase is meaningless; `amplitude_ratio` then tells it has died out."""
    ph_r, env_r = analytic_phase(t, ref, omega_roll)
    ph_m, env_m = analytic_phase(t, model, omega_roll)
    d = np.angle(np.exp(1j * (ph_m - ph_r)))
    m = (t >= window[0]) & (t <= window[1])
    return {
        "window": [float(window[0]), float(window[1])],
        "mean_abs_rad": float(np.mean(np.abs(d[m]))),
        "max_abs_rad": float(np.max(np.abs(d[m]))),
        "end_rad": float(d[m][-1]),
        "amplitude_ratio": float(np.mean(env_m[m]) / np.mean(env_r[m])),
    }


def steady_amplitude(t: np.ndarray, x: np.ndarray, t0: float) -> float:
    """Mean of the positive and negative peaks of |x| after t0 (in x's unit)."""
    m = t >= t0
    y = x[m]
    peaks = [abs(y[i]) for i in range(1, len(y) - 1) if abs(y[i]) >= abs(y[i - 1]) and abs(y[i]) > abs(y[i + 1])
             and y[i] * y[i - 1] > 0]
    return float(np.mean(peaks)) if peaks else 0.0


def compare(log: str, params: dict, case: str, out_dir: str | None = None, m44: float | None = None,
            d44: float | None = None, truth=None) -> dict:
    """Runs both 1-DOF models against one 6-DOF log; writes the figure and CSV if out_dir.
    m44, d44 default to the run's plant.m44, plant.d44 (its RUN_CONFIG; J_b11 + M_A44 and D44
    of Section 3.2.1, the 6-DOF hull's)."""
    tr = truth if truth is not None else ident.read_truth(log)
    m44 = float(tr.cfg("plant.m44")) if m44 is None else m44
    d44 = float(tr.cfg("plant.d44")) if d44 is None else d44
    t = tr.t
    ft = params["mathieu"].get("filter_time", 50.0)
    theta_m, wf = ident.mathieu_phase(t, tr.omega_e, ft)
    theta_c = tr.wave_phase
    phi_c = simulate_1dof(t, theta_c, params["timevarying"], tr.phi[0], tr.p[0], m44, d44)
    phi_m = simulate_1dof(t, theta_m, params["mathieu"], tr.phi[0], tr.p[0], m44, d44)
    k_c = spring(phi_c, theta_c, params["timevarying"])
    k_m = spring(phi_m, theta_m, params["mathieu"])
    omega_roll = 0.5 * float(np.mean(tr.omega_e))  # parametric roll at omega_e / 2
    t_end = float(t[-1])
    # Windows: the steady part after the 6-DOF roll has built up (thesis: ~220 s), and for
    # the ramp the part after its end (t2 = 607 s), where the Mathieu model "never gets back
    # in phase".
    window = (700.0, t_end - 50.0) if case == "ramp" else (400.0, t_end - 50.0)
    res = {
        "case": case,
        "log": os.path.abspath(log),
        "m44": m44,
        "d44": d44,
        "omega_phi": math.sqrt(params["timevarying"]["k44"] / m44),
        "steady_amplitude_deg": {
            name: math.degrees(steady_amplitude(t, x, window[0])) for name, x in
            (("6dof", tr.phi), ("timevarying", phi_c), ("mathieu", phi_m))},
        "max_abs_roll_deg": {name: float(np.degrees(np.max(np.abs(x)))) for name, x in
                             (("6dof", tr.phi), ("timevarying", phi_c), ("mathieu", phi_m))},
        "phase_error": {"timevarying": phase_error(t, tr.phi, phi_c, omega_roll, window),
                        "mathieu": phase_error(t, tr.phi, phi_m, omega_roll, window)},
        "excitation_phase_error_end_rad": float(np.angle(np.exp(1j * (theta_m[-1] - theta_c[-1])))),
    }
    if out_dir:
        os.makedirs(out_dir, exist_ok=True)
        stem = "fig4_1_constant" if case == "constant" else "fig4_3_ramp"
        header = "t_s,phi_rad,phi_c_rad,phi_m_rad,omega_e_rad_s,omega_e_f_rad_s,k4_Nm,k_phi_c_Nm,k_phi_m_Nm"
        np.savetxt(os.path.join(out_dir, f"{case}.csv"),
                   np.column_stack([t, tr.phi, phi_c, phi_m, tr.omega_e, wf, tr.k4, k_c, k_m]),
                   delimiter=",", header=header, comments="", fmt="%.9g")
        plot(os.path.join(out_dir, stem + ".png"), case, t, tr, phi_c, phi_m, wf, k_c, k_m, res["omega_phi"])
    return res


def plot(path, case, t, tr, phi_c, phi_m, wf, k_c, k_m, omega_phi):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(3, 1, figsize=(9, 9))
    ax[0].plot(t, np.degrees(tr.phi), "k", lw=0.8, label=r"$\phi$ (6-DOF)")
    ax[0].plot(t, np.degrees(phi_c), "b--", lw=0.8, label=r"$\phi_c$ (4.10)")
    ax[0].plot(t, np.degrees(phi_m), "r:", lw=0.9, label=r"$\phi_m$ (4.11)")
    ax[0].set_ylabel("roll angle (deg)")
    ax[0].set_title(("(a) Roll angle, constant speed (Table 4.1)" if case == "constant"
                     else "(a) Roll angle, speed ramp (Table 4.2)"))
    ax[1].plot(t, tr.omega_e / omega_phi, "k", lw=0.6, label=r"$\omega_e/\omega_\phi$")
    ax[1].plot(t, wf / omega_phi, "r", lw=1.0, label=r"filtered $\omega_e/\omega_\phi$")
    ax[1].set_ylabel(r"$\omega_e/\omega_\phi$ (-)")
    ax[1].set_title(r"(b) Frequency ratio ($\omega_\phi$ = %.4f rad/s, identified)" % omega_phi)
    # Torque over roll is undefined at phi = 0: shown where |phi| > 2 deg.
    lim = math.radians(2.0)

    def over(k, phi):
        out = np.full_like(phi, np.nan)
        m = np.abs(phi) > lim
        out[m] = k[m] / phi[m]
        return out

    ax[2].plot(t, over(tr.k4, tr.phi), "k", lw=0.6, label=r"$k_4/\phi$")
    ax[2].plot(t, over(k_c, phi_c), "b--", lw=0.6, label=r"$k_{\phi,c}/\phi_c$")
    ax[2].plot(t, over(k_m, phi_m), "r:", lw=0.8, label=r"$k_{\phi,m}/\phi_m$")
    ax[2].set_ylabel(r"torque/roll (kg m$^2$/s$^2$)")
    ax[2].set_title(r"(c) Spring torque divided by roll angle (where $|\phi| > 2^\circ$)")
    if case == "ramp":
        ax[2].set_xlim(300, 700)
    for a in ax:
        a.set_xlabel("time (s)")
        a.grid(True, lw=0.3)
        a.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--detune", default=roll_model.default_detune(), help="detune binary (default build/bin/detune)")
    ap.add_argument("--constant-log", default=None, help="6-DOF log of ch4-constant-speed (default: run it)")
    ap.add_argument("--ramp-log", default=None, help="6-DOF log of ch4-speed-ramp (default: run it)")
    ap.add_argument("--identified", default=None, help="identified.json to use (default: identify the constant log)")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    logs = {"constant": a.constant_log, "ramp": a.ramp_log}
    for case in logs:
        if logs[case] is None:
            logs[case] = run_scenario(a.detune, case, a.out)
    truths = {case: ident.read_truth(log) for case, log in logs.items()}
    if a.identified:
        with open(a.identified) as f:
            params = json.load(f)
    else:
        params = ident.identify(logs["constant"], truth=truths["constant"])
        with open(os.path.join(a.out, "identified.json"), "w") as f:
            json.dump(params, f, indent=2)
    ramp_fit = ident.identify(logs["ramp"], truth=truths["ramp"])  # Table 4.2's refit, for the record
    out = {"parameters": params, "ramp_refit": ramp_fit,
           "cases": {case: compare(logs[case], params, case, a.out, truth=truths[case]) for case in logs}}
    with open(os.path.join(a.out, "comparison.json"), "w") as f:
        json.dump(out, f, indent=2)
    for case, r in out["cases"].items():
        pe = r["phase_error"]
        print(f"{case:8s} steady amplitude (deg): 6-DOF {r['steady_amplitude_deg']['6dof']:.2f}, "
              f"timevarying {r['steady_amplitude_deg']['timevarying']:.2f}, mathieu {r['steady_amplitude_deg']['mathieu']:.2f}; "
              f"mean |phase error| (rad): timevarying {pe['timevarying']['mean_abs_rad']:.3f}, "
              f"mathieu {pe['mathieu']['mean_abs_rad']:.3f}")
    print(f"wrote {a.out}/comparison.json, fig4_1_constant.png, fig4_3_ramp.png, constant.csv, ramp.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())
