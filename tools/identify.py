#!/usr/bin/env python3
"""Identify the 1-DOF roll models of Breu (2013) from a 6-DOF Detune run.

    python -m detune_tools.identify LOG --out DIR [--t-start S] [--t-end S] [--filter-time S]
    python -m detune_tools.identify --kappa --decay CALM_LOG --out DIR LOG_OR_DIR...

Chapter 4 (default): fits s = [k44, k_phi_t, alpha_phi, k_phi3] of the spring
torques (4.12) (time-varying model (4.10), phase = the true integral of omega_e)
and (4.13) (Mathieu model (4.11), phase = omega_e,f t with omega_e,f the
low-pass-filtered omega_e) to the 6-DOF pressure moment k4 by nonlinear least
squares (4.14)/(4.15), and writes DIR/identified.json.

Chapter 5 (--kappa): kappa1, kappa4 from a calm-water free-decay run
(5.2)-(5.3) and (default, --restoring seaway) as the mean restoring in the
waves, (5.5) over all the sweep's runs at once with kappa1, kappa4 common;
kappa2, kappa3, kappa5, kappa6 for every (u, psi) run of a sweep (5.4)-(5.5)
with those kappa1, kappa4; then the heading functions (5.6)-(5.9), written to
DIR/heading_roll.toml (loaded by the reduced plant, plant.roll_law =
"heading", plant.heading_file) and DIR/kappa.json (per-run values, fits).

Everything SI (rad, N m) inside; degrees only in --kappa's printed table.

Choices where the thesis is ambiguous (docs/choices.md has the long form):
- (4.12)-(4.15) write the 1-DOF model's own roll phi_c / phi_m inside k_phi,c /
  k_phi,m. Fitted here is the equation error with the 6-DOF roll phi of the
  log (k4 is a function of the 6-DOF state; the 1-DOF roll is not known before
  s is), i.e. k4(t) ~ [k44 + k_phi_t cos(theta(t) + alpha_phi)] phi(t) + k_phi3 phi(t)^3.
- Mathieu phase: omega_e,f(t) t, as (4.11) is written and as the reduced
  plant's mathieu law integrates it, with omega_e,f the first-order low-pass
  (time constant --filter-time, default the run's plant.mathieu_filter_time)
  of the logged true omega_e, started at omega_e(0).
- kappa1, kappa4: Section 5.1.1 takes them from calm water. On this hull the
  restoring in the Table 4.1 wave is 11-13 % stiffer on average over the wave
  cycle, at every (u, psi) (the mean waterplane and sinkage in a wave as long
  as the ship), and (5.4) has no other term that can carry it, so the calm
  value puts (5.1)'s resonance at the wrong encounter frequency. They stay
  constants, as (5.1) has them, but fitted in the seaway (--restoring calm:
  the thesis' literal procedure).
- Confidence intervals: covariance s^2 (J^T J)^-1 of the least-squares
  Jacobian J at the optimum, s^2 = SSR / (N - p), 95 % = +-1.96 sigma. The
  residuals of a 20 Hz log are strongly correlated in time, so these intervals
  are optimistic (they treat every sample as independent).

API (importable, no side effects): `identify(log_path, ...) -> dict`,
`fit_spring(...)`, `read_truth(...)`, `hydrostatic_kappa(...)`,
`hydrodynamic_kappa(...)`, `seaway_kappa(...)`, `fit_heading_function(...)`, `kappa_procedure(...)`.
"""
from __future__ import annotations

import argparse
import glob
import json
import math
import os
import sys
import tomllib
from dataclasses import dataclass

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

Z95 = 1.959963984540054  # two-sided 95 % quantile of the normal distribution


# --------------------------------------------------------------------------- log reading
@dataclass
class Truth:
    """PLANT_TRUTH columns of one run plus its effective scenario (RUN_CONFIG)."""

    t: np.ndarray          # [s]
    phi: np.ndarray        # roll [rad]
    p: np.ndarray          # roll rate [rad/s]
    k4: np.ndarray         # restoring roll moment k4 of (3.9) [N m]
    wave_phase: np.ndarray  # the plant's wave phase = integral of omega_e dt (+ wave phase at the origin) [rad]
    omega_e: np.ndarray    # true encounter frequency [rad/s]
    u: np.ndarray          # surge [m/s]
    heading: np.ndarray    # psi [rad], continuous
    omega_phi: float       # natural roll frequency the plant reports [rad/s]
    config: dict           # effective scenario (parsed TOML), {} if the log has none

    def cfg(self, key: str, default=None):
        node = self.config
        for part in key.split("."):
            if not isinstance(node, dict) or part not in node:
                return default
            node = node[part]
        return node


def read_truth(log_path: str, build_dir: str | None = None) -> Truth:
    """Decode only PLANT_TRUTH and RUN_CONFIG of a Detune log (faster than detune_log.read_log)."""
    import lcm

    from detune_tools.detune_log import load_types

    if not os.path.isfile(log_path):
        raise FileNotFoundError(f"identify: log {log_path!r} does not exist")
    types = load_types(build_dir)
    cols = {k: [] for k in ("t", "phi", "p", "k4", "wave_phase", "omega_e", "u", "heading", "omega_phi")}
    config_text = None
    for event in lcm.EventLog(log_path, "r"):
        if event.channel == "PLANT_TRUTH":
            m = types.truth_t.decode(event.data)
            cols["t"].append(m.utime * 1e-6)
            cols["phi"].append(m.eta[3])
            cols["p"].append(m.nu[3])
            cols["k4"].append(m.k[3])
            cols["wave_phase"].append(m.wave_phase)
            cols["omega_e"].append(m.omega_e)
            cols["u"].append(m.nu[0])
            cols["heading"].append(m.eta[5])
            cols["omega_phi"].append(m.omega_phi)
        elif event.channel == "RUN_CONFIG" and config_text is None:
            m = types.run_config_t.decode(event.data)
            config_text = bytes((b & 0xFF) for b in m.text[: m.text_length]).decode()
    if len(cols["t"]) < 10:
        raise ValueError(f"identify: {log_path}: {len(cols['t'])} PLANT_TRUTH messages, need at least 10 "
                         "(is it a Detune run log?)")
    arrays = {k: np.asarray(v, dtype=float) for k, v in cols.items()}
    config = tomllib.loads(config_text) if config_text else {}
    return Truth(t=arrays["t"], phi=arrays["phi"], p=arrays["p"], k4=arrays["k4"],
                 wave_phase=arrays["wave_phase"], omega_e=arrays["omega_e"], u=arrays["u"],
                 heading=arrays["heading"], omega_phi=float(np.median(arrays["omega_phi"])), config=config)


def lowpass(t: np.ndarray, x: np.ndarray, time_constant: float) -> np.ndarray:
    """First-order low-pass y' = (x - y) / T, y(t0) = x(t0), exact for x held over each sample interval."""
    if not time_constant > 0.0:
        raise ValueError(f"identify: low-pass time constant must be > 0, got {time_constant}")
    y = np.empty_like(x)
    y[0] = x[0]
    a = 1.0 - np.exp(-np.diff(t) / time_constant)
    for i in range(1, len(x)):
        y[i] = y[i - 1] + a[i - 1] * (x[i - 1] - y[i - 1])
    return y


def mathieu_phase(t: np.ndarray, omega_e: np.ndarray, filter_time: float) -> tuple[np.ndarray, np.ndarray]:
    """Phase omega_e,f t of (4.11)/(4.13) and omega_e,f (low-pass of the true omega_e)."""
    wf = lowpass(t, omega_e, filter_time)
    return wf * t, wf


# --------------------------------------------------------------------------- least squares
def _lsq(residual, jac, x0, names, n, y_scale):
    """scipy least_squares with the 95 % intervals from s^2 (J^T J)^-1 (J at the optimum)."""
    from scipy.optimize import least_squares

    sol = least_squares(residual, x0, jac=jac, method="lm", x_scale="jac", xtol=1e-14, ftol=1e-14, gtol=1e-14)
    p = len(x0)
    ssr = float(np.sum(sol.fun ** 2))
    dof = max(n - p, 1)
    s2 = ssr / dof
    jtj = sol.jac.T @ sol.jac
    try:
        cov = s2 * np.linalg.inv(jtj)
        sigma = np.sqrt(np.maximum(np.diag(cov), 0.0))
    except np.linalg.LinAlgError:
        cov = np.full((p, p), np.nan)
        sigma = np.full(p, np.nan)
    rms = math.sqrt(ssr / n)
    out = {
        "residual_rms": rms,                                  # sqrt(SSR / N), same unit as the data
        "residual_rel": rms / y_scale if y_scale > 0 else float("nan"),  # / RMS of the data
        "samples": int(n),
        "nfev": int(sol.nfev),
        "success": bool(sol.success),
    }
    for i, name in enumerate(names):
        out[name] = float(sol.x[i])
        out[name + "_ci95"] = [float(sol.x[i] - Z95 * sigma[i]), float(sol.x[i] + Z95 * sigma[i])]
    return out, sol.x


def _canonical_amplitude_phase(amp: float, phase: float) -> tuple[float, float]:
    """a cos(x + b) with a >= 0 and b in (-pi, pi]."""
    if amp < 0.0:
        amp, phase = -amp, phase + math.pi
    phase = math.atan2(math.sin(phase), math.cos(phase))
    return amp, phase


def fit_spring(phi: np.ndarray, k4: np.ndarray, theta: np.ndarray) -> dict:
    """(4.14)/(4.15): s = [k44, k_phi_t, alpha_phi, k_phi3] minimising
    sum |k4 - ([k44 + k_phi_t cos(theta + alpha_phi)] phi + k_phi3 phi^3)|^2.

    theta is the phase of the model: the integral of omega_e (4.12) or omega_e,f t (4.13).
    The start point is the exact minimiser of the same problem written linearly in
    [k44, k_phi_t cos(alpha), -k_phi_t sin(alpha), k_phi3]; least_squares then refines it in
    the thesis' parameters and gives the Jacobian for the intervals.
    """
    phi, k4, theta = (np.asarray(a, dtype=float) for a in (phi, k4, theta))
    if not (len(phi) == len(k4) == len(theta)) or len(phi) < 8:
        raise ValueError(f"fit_spring: need >= 8 equal-length samples, got {len(phi)}, {len(k4)}, {len(theta)}")
    if not np.max(np.abs(phi)) > 1e-9:
        raise ValueError("fit_spring: the roll is zero throughout: (4.12)/(4.13) cannot be identified "
                         "(start the run with an initial roll)")
    c, s = np.cos(theta), np.sin(theta)
    basis = np.column_stack([phi, c * phi, -s * phi, phi ** 3])
    lin, *_ = np.linalg.lstsq(basis, k4, rcond=None)
    kt0, a0 = _canonical_amplitude_phase(math.hypot(lin[1], lin[2]), math.atan2(lin[2], lin[1]))
    x0 = np.array([lin[0], kt0, a0, lin[3]])

    def model(x):
        return (x[0] + x[1] * np.cos(theta + x[2])) * phi + x[3] * phi ** 3

    def residual(x):
        return model(x) - k4

    def jac(x):
        return np.column_stack([phi, np.cos(theta + x[2]) * phi, -x[1] * np.sin(theta + x[2]) * phi, phi ** 3])

    out, x = _lsq(residual, jac, x0, ["k44", "k_phi_t", "alpha_phi", "k_phi3"], len(k4),
                  float(np.sqrt(np.mean(k4 ** 2))))
    kt, al = _canonical_amplitude_phase(out["k_phi_t"], out["alpha_phi"])
    if (kt, al) != (out["k_phi_t"], out["alpha_phi"]):  # the canonical form shifts the interval too
        shift = al - out["alpha_phi"]
        out["alpha_phi_ci95"] = [v + shift for v in out["alpha_phi_ci95"]]
        lo, hi = out["k_phi_t_ci95"]
        out["k_phi_t_ci95"] = sorted([abs(lo), abs(hi)]) if lo * hi > 0 else [0.0, max(abs(lo), abs(hi))]
        out["k_phi_t"], out["alpha_phi"] = kt, al
    return out


def _window(truth: Truth, t_start: float, t_end: float | None) -> np.ndarray:
    end = truth.t[-1] if t_end is None else t_end
    mask = (truth.t >= t_start) & (truth.t <= end)
    if np.count_nonzero(mask) < 8:
        raise ValueError(f"identify: window [{t_start}, {end}] s holds {np.count_nonzero(mask)} samples "
                         f"(the log spans [{truth.t[0]}, {truth.t[-1]}] s)")
    return mask


def identify(log_path: str, t_start: float = 0.0, t_end: float | None = None, filter_time: float | None = None,
             build_dir: str | None = None, truth: Truth | None = None) -> dict:
    """Chapter 4 identification of one 6-DOF log: {"timevarying": {...}, "mathieu": {...}, "run": {...}}.

    Each model holds k44, k_phi_t, alpha_phi, k_phi3 [SI], their `_ci95` intervals and the fit
    residual (residual_rms [N m], residual_rel = rms / rms(k4)). `truth` skips re-reading the log.
    """
    tr = truth if truth is not None else read_truth(log_path, build_dir)
    if filter_time is None:
        filter_time = float(tr.cfg("plant.mathieu_filter_time", 50.0))
    m = _window(tr, t_start, t_end)
    theta_m, _ = mathieu_phase(tr.t, tr.omega_e, filter_time)
    tv = fit_spring(tr.phi[m], tr.k4[m], tr.wave_phase[m])         # (4.12), (4.14)
    ma = fit_spring(tr.phi[m], tr.k4[m], theta_m[m])                # (4.13), (4.15)
    tv["phase"] = "integral of the true omega_e (PLANT_TRUTH.wave_phase)"
    ma["phase"] = f"omega_e,f t, first-order low-pass of omega_e, T_f = {filter_time} s"
    ma["filter_time"] = filter_time
    run = {
        "log": os.path.abspath(log_path) if log_path else None,
        "t_start": float(tr.t[m][0]),
        "t_end": float(tr.t[m][-1]),
        "mean_speed": float(np.mean(tr.u[m])),
        "mean_omega_e": float(np.mean(tr.omega_e[m])),
        "omega_phi_plant": tr.omega_phi,
        "max_abs_roll_deg": float(np.degrees(np.max(np.abs(tr.phi[m])))),
        "plant_model": tr.cfg("plant.model"),
        "wave_amplitude": tr.cfg("waves.amplitude"),
        "wave_length": tr.cfg("waves.length"),
    }
    return {"timevarying": tv, "mathieu": ma, "run": run}


# --------------------------------------------------------------------------- Chapter 5
def hydrostatic_kappa(phi: np.ndarray, k4: np.ndarray) -> dict:
    """(5.2)-(5.3): kappa = [kappa1, kappa4] minimising sum |k4 - kappa1 phi - kappa4 phi^3|^2 (calm water)."""
    phi, k4 = np.asarray(phi, float), np.asarray(k4, float)
    if not np.max(np.abs(phi)) > 1e-9:
        raise ValueError("hydrostatic_kappa: the decay run does not roll: (5.3) needs an initial roll")
    basis = np.column_stack([phi, phi ** 3])
    x0, *_ = np.linalg.lstsq(basis, k4, rcond=None)
    out, _ = _lsq(lambda x: basis @ x - k4, lambda x: basis, x0, ["kappa1", "kappa4"], len(k4),
                  float(np.sqrt(np.mean(k4 ** 2))))
    return out


def _hydrodynamic_basis(phi: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Columns of (5.4) in which kappa2, kappa3, kappa5, kappa6 enter linearly:
    kappa2 cos(th + k3) phi = [k2 cos k3] c phi - [k2 sin k3] s phi,
    -kappa5 sin(th + k6)   = -[k5 cos k6] s - [k5 sin k6] c."""
    c, s = np.cos(theta), np.sin(theta)
    return np.column_stack([c * phi, -s * phi, -s, -c])


def seaway_kappa(runs) -> dict:
    """kappa1, kappa4 of (5.4) as the mean restoring of the ship in the seaway: (5.5) over all
    constant (u, psi) runs at once, kappa1 and kappa4 common to every run (constants, as Section
    5.1 has them), kappa2, kappa3, kappa5, kappa6 free per run.

    runs: iterable of (phi, k4, theta) arrays of each run. The joint problem is linear in
    [kappa1, kappa4] and in each run's [k2 cos k3, k2 sin k3, k5 cos k6, k5 sin k6], so the
    per-run parameters are projected out exactly (variable projection: each run's k4, phi and
    phi^3 minus their least-squares part on that run's (5.4) columns) and least_squares solves the
    remaining two-parameter problem, whose residual is that of the joint (5.5) at its optimum.
    Returns kappa1, kappa4 [SI] with 95 % intervals (white-noise, optimistic as above), the
    residual (residual_rel = rms / rms(k4) over all runs) and the number of runs."""
    ys, cols, scale, count = [], [], [], 0
    for phi, k4, theta in runs:
        phi, k4, theta = (np.asarray(a, float) for a in (phi, k4, theta))
        q, _ = np.linalg.qr(_hydrodynamic_basis(phi, theta))
        def project(v, q=q):
            return v - q @ (q.T @ v)
        ys.append(project(k4))
        cols.append(np.column_stack([project(phi), project(phi ** 3)]))
        scale.append(k4)
        count += 1
    if count < 1:
        raise ValueError("seaway_kappa: no runs")
    y, basis = np.concatenate(ys), np.vstack(cols)
    if not np.max(np.abs(basis[:, 0])) > 1e-9:
        raise ValueError("seaway_kappa: the runs do not roll: (5.5) cannot see kappa1 (start them with a roll)")
    x0, *_ = np.linalg.lstsq(basis, y, rcond=None)
    out, _ = _lsq(lambda x: basis @ x - y, lambda x: basis, x0, ["kappa1", "kappa4"], len(y),
                  float(np.sqrt(np.mean(np.concatenate(scale) ** 2))))
    out["runs"] = count
    return out


def hydrodynamic_kappa(phi: np.ndarray, k4: np.ndarray, theta: np.ndarray, kappa1: float, kappa4: float) -> dict:
    """(5.4)-(5.5): [kappa2, kappa3, kappa5, kappa6] minimising
    sum |k4 - ([kappa1 + kappa2 cos(theta + kappa3)] phi + kappa4 phi^3 - kappa5 sin(theta + kappa6))|^2
    with kappa1, kappa4 fixed. kappa2, kappa5 >= 0; the phases in (-pi, pi]."""
    phi, k4, theta = (np.asarray(a, float) for a in (phi, k4, theta))
    y = k4 - kappa1 * phi - kappa4 * phi ** 3
    basis = _hydrodynamic_basis(phi, theta)
    lin, *_ = np.linalg.lstsq(basis, y, rcond=None)
    x0 = np.array([math.hypot(lin[0], lin[1]), math.atan2(lin[1], lin[0]),
                   math.hypot(lin[2], lin[3]), math.atan2(lin[3], lin[2])])

    def residual(x):
        return x[0] * np.cos(theta + x[1]) * phi - x[2] * np.sin(theta + x[3]) - y

    def jac(x):
        return np.column_stack([np.cos(theta + x[1]) * phi, -x[0] * np.sin(theta + x[1]) * phi,
                                -np.sin(theta + x[3]), -x[2] * np.cos(theta + x[3])])

    out, x = _lsq(residual, jac, x0, ["kappa2", "kappa3", "kappa5", "kappa6"], len(k4),
                  float(np.sqrt(np.mean(k4 ** 2))))
    for a, b in (("kappa2", "kappa3"), ("kappa5", "kappa6")):
        amp, ph = _canonical_amplitude_phase(out[a], out[b])
        if (amp, ph) != (out[a], out[b]):
            shift = ph - out[b]
            out[b + "_ci95"] = [v + shift for v in out[b + "_ci95"]]
            lo, hi = out[a + "_ci95"]
            out[a + "_ci95"] = sorted([abs(lo), abs(hi)]) if lo * hi > 0 else [0.0, max(abs(lo), abs(hi))]
            out[a], out[b] = amp, ph
    return out


def sum_of_sines(psi: np.ndarray, coeffs) -> np.ndarray:
    """(5.6)-(5.9): sum_j a_j sin(b_j psi + c_j), coeffs = [a1, b1, c1, a2, b2, c2, ...], psi [rad]."""
    psi = np.asarray(psi, float)
    out = np.zeros_like(psi)
    for j in range(0, len(coeffs), 3):
        out = out + coeffs[j] * np.sin(coeffs[j + 1] * psi + coeffs[j + 2])
    return out


def fit_heading_function(psi: np.ndarray, values: np.ndarray, terms: int, max_rate: float = 6.0,
                         min_separation: float = 1.0) -> dict:
    """Fit (5.6)-(5.9), a sum of `terms` sinusoids a sin(b psi + c) in psi [rad], by least squares.

    The problem is linear in (a cos c, a sin c) once the rates b are fixed, so the rates are
    searched on a grid (0.25 ... max_rate rad/rad in steps of 0.25, ascending, at least
    min_separation apart) with the amplitudes and phases solved linearly; the best grid point starts scipy's least_squares
    over all 3 terms parameters, each rate bounded to its grid cell (+-0.125), so that two terms
    cannot merge into a nearly cancelling pair of large amplitudes. max_rate 6 over [0, pi/2]
    allows 1.5 periods per term, enough for the smooth curves of Figures 5.1-5.4 and not enough
    to thread every sweep point.
    """
    from itertools import combinations

    from scipy.optimize import least_squares

    psi, values = np.asarray(psi, float), np.asarray(values, float)
    if len(psi) < 3 * terms:
        raise ValueError(f"fit_heading_function: {len(psi)} points for {3 * terms} parameters")
    rates = np.arange(0.25, max_rate + 1e-9, 0.25)
    best = None
    for bs in combinations(rates, terms):
        if any(b2 - b1 < min_separation for b1, b2 in zip(bs, bs[1:])):
            continue  # nearly equal rates: a cancelling pair that threads the points
        cols = []
        for b in bs:
            cols += [np.sin(b * psi), np.cos(b * psi)]
        basis = np.column_stack(cols)
        lin, *_ = np.linalg.lstsq(basis, values, rcond=None)
        ssr = float(np.sum((basis @ lin - values) ** 2))
        if best is None or ssr < best[0]:
            best = (ssr, bs, lin)
    _, bs, lin = best
    x0 = []
    for j, b in enumerate(bs):
        # a sin(b psi + c) = a cos c sin(b psi) + a sin c cos(b psi)
        x0 += [math.hypot(lin[2 * j], lin[2 * j + 1]), b, math.atan2(lin[2 * j + 1], lin[2 * j])]
    lo, hi = [], []
    for b in bs:
        lo += [-np.inf, b - 0.125, -np.inf]
        hi += [np.inf, b + 0.125, np.inf]
    sol = least_squares(lambda x: sum_of_sines(psi, x) - values, np.array(x0), method="trf", x_scale="jac",
                        bounds=(lo, hi))
    coeffs = [float(v) for v in sol.x]
    resid = sum_of_sines(psi, coeffs) - values
    scale = float(np.sqrt(np.mean(values ** 2)))
    rms = float(np.sqrt(np.mean(resid ** 2)))
    return {"coefficients": coeffs, "residual_rms": rms, "residual_rel": rms / scale if scale > 0 else float("nan"),
            "points": int(len(psi))}


def relative_heading(heading: float, wave_direction: float) -> float:
    """The thesis' psi of Chapter 5 [rad]: 0 in head seas, pi/2 in beam seas, signed (waves from
    starboard > 0). heading psi (NED) and the direction the waves travel towards, beta_w."""
    x = heading - wave_direction - math.pi
    return math.atan2(math.sin(x), math.cos(x))


def _logs_of(paths) -> list[str]:
    """Log files of the arguments: files as given; a tools/sweep.py folder (results.jsonl) gives
    the kept logs of its finished ("ok") cells; any other folder every *.lcmlog below it. A log
    named twice (a resumed sweep appends a cell's record again) counts once."""
    out = []
    for p in paths:
        results = os.path.join(p, "results.jsonl")
        if os.path.isdir(p) and os.path.isfile(results):
            with open(results) as f:
                recs = [json.loads(line) for line in f if line.strip()]
            out += sorted(r["log"] for r in recs if r.get("status") == "ok" and r.get("log"))
        elif os.path.isdir(p):
            out += sorted(glob.glob(os.path.join(p, "**", "*.lcmlog"), recursive=True))
        else:
            out.append(p)
    if not out:
        raise ValueError(f"identify --kappa: no .lcmlog files in {list(paths)}")
    return list(dict.fromkeys(os.path.abspath(p) for p in out))


RESTORING = ("seaway", "calm")  # where kappa1, kappa4 of (5.1) come from (kappa_procedure)


def kappa_procedure(decay_log: str, sweep_logs, t_start: float = 0.0, build_dir: str | None = None,
                    psi_range_deg=(0.0, 90.0), restoring: str = "seaway") -> dict:
    """Chapter 5: (5.3) on the calm-water decay run, (5.5) on every sweep log, (5.6)-(5.9) over psi.

    Each sweep log is one constant (u, psi) run; its cell is read from the logged scenario
    (ship.speed, ship.heading_deg, waves.direction_deg). kappa1, kappa4 of (5.4)-(5.5) and of the
    parameter file: restoring = "seaway" (default) the mean restoring in the waves, seaway_kappa
    over the sweep runs with psi in psi_range_deg; "calm" the free decay's (5.3), as Section 5.1.1
    writes it (on this hull 11-13 % below the seaway's, docs/choices.md). (5.3) is reported either
    way. Returns a dict with `hydrostatic` (5.3), `restoring` (the kappa1, kappa4 used, `source`),
    `cells` (one per log) and `functions` (coefficients of (5.6)-(5.9), psi in rad).
    """
    if restoring not in RESTORING:
        raise ValueError(f"identify --kappa: restoring must be one of {RESTORING}, got {restoring!r}")
    decay = read_truth(decay_log, build_dir)
    if decay.cfg("waves.amplitude", 0.0) not in (0, 0.0):
        raise ValueError(f"identify --kappa: the decay run {decay_log} has waves.amplitude = "
                         f"{decay.cfg('waves.amplitude')}; (5.3) needs calm water (waves.amplitude = 0)")
    hydro = hydrostatic_kappa(decay.phi, decay.k4)
    lo, hi = (math.radians(v) for v in psi_range_deg)
    runs = []
    for path in _logs_of(sweep_logs):
        tr = read_truth(path, build_dir)
        m = _window(tr, t_start, None)
        psi = relative_heading(math.radians(float(tr.cfg("ship.heading_deg"))),
                               math.radians(float(tr.cfg("waves.direction_deg"))))
        runs.append({"log": os.path.abspath(path), "u": float(tr.cfg("ship.speed")), "psi": psi,
                     "phi": tr.phi[m], "k4": tr.k4[m], "theta": tr.wave_phase[m],
                     "mean_speed": float(np.mean(tr.u[m])), "mean_omega_e": float(np.mean(tr.omega_e[m])),
                     "wave_amplitude": float(tr.cfg("waves.amplitude"))})
    if restoring == "seaway":
        fitted = [(r["phi"], r["k4"], r["theta"]) for r in runs if lo - 1e-9 <= r["psi"] <= hi + 1e-9]
        rest = seaway_kappa(fitted)
    else:
        rest = dict(hydro)
    rest["source"] = restoring
    k1, k4c = rest["kappa1"], rest["kappa4"]
    cells = []
    for r in runs:
        fit = hydrodynamic_kappa(r["phi"], r["k4"], r["theta"], k1, k4c)
        fit.update({"log": r["log"], "u": r["u"], "psi": r["psi"], "psi_deg": math.degrees(r["psi"]),
                    "mean_speed": r["mean_speed"], "mean_omega_e": r["mean_omega_e"],
                    "max_abs_roll_deg": float(np.degrees(np.max(np.abs(r["phi"])))),
                    "wave_amplitude": r["wave_amplitude"]})
        cells.append(fit)
    del runs
    cells.sort(key=lambda c: (c["u"], c["psi"], c["log"]))  # same fit whatever order the logs come in
    amplitudes = {c["wave_amplitude"] for c in cells}
    if len(amplitudes) != 1:
        raise ValueError(f"identify --kappa: the sweep logs have different wave amplitudes {sorted(amplitudes)}")
    use = [c for c in cells if lo - 1e-9 <= c["psi"] <= hi + 1e-9]
    if len(use) < 12:
        raise ValueError(f"identify --kappa: {len(use)} sweep cells with psi in {psi_range_deg} deg; need >= 12")
    psi = np.array([c["psi"] for c in use])
    # Phases: unwrap along psi for each speed so that one smooth function can pass through them.
    for name in ("kappa3", "kappa6"):
        by_u = {}
        for c in use:
            by_u.setdefault(c["u"], []).append(c)
        for row in by_u.values():
            row.sort(key=lambda c: c["psi"])
            un = np.unwrap([c[name] for c in row])
            # unwrap along each speed's row of headings; the rows are then shifted by whole turns
            # to the median over all cells, so that rows agree
            for c, v in zip(row, un):
                c[name + "_unwrapped"] = float(v)
        ref = np.median([c[name + "_unwrapped"] for c in use])
        for c in use:
            v = c[name + "_unwrapped"]
            c[name + "_unwrapped"] = float(v - 2 * math.pi * round((v - ref) / (2 * math.pi)))
    k5 = np.array([c["kappa5"] for c in use])
    # kappa6 is undefined where kappa5 ~ 0 (head seas, Section 5.1.2): fitted only where the
    # direct moment is at least 5 % of its largest value.
    direct = k5 >= 0.05 * np.max(k5)
    for c, d in zip(use, direct):
        c["kappa6_used"] = bool(d)
    functions = {
        "kappa2": fit_heading_function(psi, np.array([c["kappa2"] for c in use]), 3),            # (5.6)
        "kappa3": fit_heading_function(psi, np.array([c["kappa3_unwrapped"] for c in use]), 2),  # (5.7)
        "kappa5": fit_heading_function(psi, k5, 2),                                              # (5.8)
        "kappa6": fit_heading_function(psi[direct],
                                       np.array([c["kappa6_unwrapped"] for c in use])[direct], 2),  # (5.9)
    }
    return {"hydrostatic": hydro, "restoring": rest, "cells": cells, "functions": functions,
            "reference_wave_amplitude": amplitudes.pop(), "psi_min": lo, "psi_max": hi,
            "decay_log": os.path.abspath(decay_log)}


KAPPA_SPEEDS = [float(u) for u in range(0, 11)]           # m/s, Figures 5.1-5.4
KAPPA_HEADINGS = [float(h) for h in range(0, 91, 10)]     # deg off head seas


def run_kappa_sweep(out_dir: str, detune: str | None = None, base: str | None = None,
                    speeds=None, headings=None, duration: float = 600.0, initial_roll_deg: float = 5.0,
                    decay_roll_deg: float = 30.0, jobs: int = 2) -> tuple[str, list[str]]:
    """Runs the 6-DOF runs of Chapter 5 through tools/sweep.py: one calm-water free decay from
    decay_roll_deg (5.3) and one run per (u, psi) of the grid (5.5), base = ch4-constant-speed
    (Table 4.1 wave, (3.15) holding u and psi). Waves travel towards 180 deg; psi is the ship's
    heading, so psi = 0 is head seas and psi = 90 deg beam seas with the waves from starboard.
    initial_roll_deg (default 5) gives every cell a roll to identify kappa2, kappa3 from where
    no parametric roll builds up (the thesis does not give its initial roll). Returns
    (decay log, sweep logs)."""
    from detune_tools.sweep import run_sweep

    root = os.path.dirname(HERE)
    if detune is None:
        from detune_tools import roll_model

        detune = roll_model.default_detune()
    base = base or os.path.join(root, "sil", "scenarios", "ch4-constant-speed.toml")
    os.makedirs(out_dir, exist_ok=True)
    # One-cell sweep: resumed like the grid's cells (out_dir/decay/results.jsonl).
    decay = run_sweep(base, [{"waves.amplitude": 0, "ship.initial_roll_deg": decay_roll_deg}],
                      os.path.join(out_dir, "decay"), detune=detune, jobs=1, keep_logs=True,
                      sets={"run.duration": duration})[0]
    if decay["status"] != "ok":
        raise RuntimeError(f"identify: calm-water decay run failed: {decay.get('error')}")
    grid = {"ship.speed": list(speeds or KAPPA_SPEEDS), "ship.heading_deg": list(headings or KAPPA_HEADINGS)}
    records = run_sweep(base, grid, os.path.join(out_dir, "sweep"), detune=detune, jobs=jobs, keep_logs=True,
                        sets={"run.duration": duration, "ship.initial_roll_deg": initial_roll_deg})
    failed = [r for r in records if r["status"] != "ok"]
    if failed:
        raise RuntimeError(f"identify: {len(failed)} sweep cells failed, first {failed[0]['params']}: "
                           f"{failed[0].get('error')}")
    return decay["log"], [r["log"] for r in records]


def heading_toml(result: dict, m44: float, d44: float) -> str:
    """The parameter file of the reduced plant's heading law (5.1), plant.heading_file."""
    f = result["functions"]
    rest, calm = result["restoring"], result["hydrostatic"]
    if rest["source"] == "seaway":
        origin = (f"seaway_kappa: (5.5) over the {rest['runs']} runs at once, kappa1, kappa4 common, "
                  "the mean restoring in these waves")
        restoring_lines = [
            f"# kappa1, kappa4: {origin}; the calm-water decay (5.3) gives "
            f"{calm['kappa1']:.5g}, {calm['kappa4']:.5g} (docs/choices.md).",
            f"kappa1 = {rest['kappa1']!r}   # (5.5), seaway N m/rad",
            f"kappa4 = {rest['kappa4']!r}   # (5.5), seaway N m/rad^3",
        ]
    else:
        restoring_lines = [
            f"kappa1 = {rest['kappa1']!r}   # (5.3) N m/rad",
            f"kappa4 = {rest['kappa4']!r}   # (5.3) N m/rad^3",
        ]

    def arr(v):
        return "[" + ", ".join(repr(float(x)) for x in v) + "]"

    lines = [
        "# Heading-dependent 1-DOF roll model (5.1) of Breu (2013), identified by tools/identify.py --kappa",
        f"# from the calm-water decay run {os.path.basename(result['decay_log'])} and "
        f"{len(result['cells'])} constant (u, psi) runs.",
        "# kappa_i(psi) = sum_j a_j sin(b_j psi + c_j), coefficients [a1, b1, c1, a2, b2, c2, ...],",
        "# psi [rad] = 0 head seas, pi/2 beam seas; SI units (N m per rad^n).",
        "[heading_roll]",
        f"# m44, d44 of (5.1) are not identified: the reduced plant's plant.m44, plant.d44 "
        f"(the 6-DOF hull's: {m44:.4g}, {d44:.4g}).",
        *restoring_lines,
        f"kappa2 = {arr(f['kappa2']['coefficients'])}   # (5.6) N m/rad",
        f"kappa3 = {arr(f['kappa3']['coefficients'])}   # (5.7) rad",
        f"kappa5 = {arr(f['kappa5']['coefficients'])}   # (5.8) N m",
        f"kappa6 = {arr(f['kappa6']['coefficients'])}   # (5.9) rad",
        f"reference_wave_amplitude = {result['reference_wave_amplitude']!r}   # m: kappa2, kappa5 scale with zeta0",
        f"psi_min = {result['psi_min']!r}   # rad: the functions are evaluated with |psi| clamped to",
        f"psi_max = {result['psi_max']!r}   # rad  [psi_min, psi_max], the range they were fitted on",
        "",
    ]
    return "\n".join(lines)


def write_kappa_figures(result: dict, out_dir: str) -> None:
    """Figures 5.1-5.4: kappa2, kappa3, kappa5, kappa6 of every (u, psi) run against psi (one
    colour per speed) with the fitted heading functions (5.6)-(5.9); DIR/kappa_functions.png and
    the numbers behind it, DIR/kappa_cells.csv (one row per run)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cells = result["cells"]
    cols = ["u", "psi_deg", "kappa2", "kappa3", "kappa5", "kappa6", "residual_rel", "max_abs_roll_deg", "mean_speed"]
    with open(os.path.join(out_dir, "kappa_cells.csv"), "w") as f:
        f.write("u_m_s,psi_deg,kappa2_Nm,kappa3_rad,kappa5_Nm,kappa6_rad,residual_rel,max_abs_roll_deg,mean_speed_m_s\n")
        for c in cells:
            f.write(",".join(repr(float(c[k])) for k in cols) + "\n")
    speeds = sorted({c["u"] for c in cells})
    cmap = plt.get_cmap("viridis")
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    grid = np.linspace(result["psi_min"], result["psi_max"], 200)
    panels = (("kappa2", "kappa2", r"$\kappa_2$ (N m)", "(5.6), Figure 5.1"),
              ("kappa3", "kappa3_unwrapped", r"$\kappa_3$ (rad)", "(5.7), Figure 5.2"),
              ("kappa5", "kappa5", r"$\kappa_5$ (N m)", "(5.8), Figure 5.3"),
              ("kappa6", "kappa6_unwrapped", r"$\kappa_6$ (rad)", "(5.9), Figure 5.4"))
    for ax, (name, key, label, title) in zip(axes.flat, panels):
        for i, u in enumerate(speeds):
            row = [c for c in cells if c["u"] == u and key in c and (name != "kappa6" or c.get("kappa6_used"))]
            ax.plot([c["psi_deg"] for c in row], [c[key] for c in row], "o", ms=3,
                    color=cmap(i / max(len(speeds) - 1, 1)), label=f"u = {u:g} m/s")
        ax.plot(np.degrees(grid), sum_of_sines(grid, result["functions"][name]["coefficients"]), "r-", lw=1.5,
                label="fitted function")
        ax.set_xlabel(r"$\psi$ (deg, 0 = head seas)")
        ax.set_ylabel(label)
        ax.set_title(f"{label} per (u, psi) run and {title}")
        ax.grid(True, lw=0.3)
    axes[0, 0].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "kappa_functions.png"), dpi=110)
    plt.close(fig)


# --------------------------------------------------------------------------- command line
def _json_default(o):
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    raise TypeError(type(o))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("logs", nargs="*", help="6-DOF run log (Chapter 4), or with --kappa the sweep logs / folders")
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--t-start", type=float, default=0.0, help="start of the fitted window [s] (default 0)")
    ap.add_argument("--t-end", type=float, default=None, help="end of the fitted window [s] (default: the log's end)")
    ap.add_argument("--filter-time", type=float, default=None,
                    help="Mathieu model: omega_e low-pass time constant [s] (default: the run's plant.mathieu_filter_time)")
    ap.add_argument("--kappa", action="store_true", help="Chapter 5 procedure (5.2)-(5.9) over a sweep's logs")
    ap.add_argument("--decay", help="--kappa: calm-water free-decay run of the same ship (5.3)")
    ap.add_argument("--restoring", choices=RESTORING, default="seaway",
                    help="--kappa: kappa1, kappa4 of (5.1) from the sweep runs in waves (seaway, default: the "
                         "mean restoring in the seaway) or from the calm-water decay (calm, (5.3) as written)")
    ap.add_argument("--run-sweep", action="store_true",
                    help="--kappa: first run the decay and the (u, psi) sweep (tools/sweep.py) into OUT/runs; "
                         "LOGS may then be omitted")
    ap.add_argument("--duration", type=float, default=600.0, help="--run-sweep: seconds per run (default 600)")
    ap.add_argument("--jobs", type=int, default=2, help="--run-sweep: parallel detune processes (default 2)")
    ap.add_argument("--detune", default=None, help="--run-sweep: detune binary (default build/bin/detune)")
    ap.add_argument("--m44", type=float, default=None,
                    help="--kappa: m44 written to the parameter file [kg m^2] (default the decay run's plant.m44)")
    ap.add_argument("--d44", type=float, default=None,
                    help="--kappa: d44 written to the parameter file [kg m^2/s] (default the decay run's plant.d44)")
    ap.add_argument("--build", default=None, help="build folder with generated/python (default: build/)")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    if a.kappa:
        if a.run_sweep:
            a.decay, swept = run_kappa_sweep(os.path.join(a.out, "runs"), detune=a.detune, duration=a.duration,
                                             jobs=a.jobs)
            a.logs = a.logs or swept
        if not a.decay:
            ap.error("--kappa needs --decay CALM_LOG (or --run-sweep)")
        if not a.logs:
            ap.error("--kappa needs the sweep logs (or --run-sweep)")
        res = kappa_procedure(a.decay, a.logs, t_start=a.t_start, build_dir=a.build, restoring=a.restoring)
        with open(os.path.join(a.out, "kappa.json"), "w") as f:
            json.dump(res, f, indent=2, default=_json_default)
        if a.m44 is None or a.d44 is None:
            decay = read_truth(a.decay, a.build)
            a.m44 = float(decay.cfg("plant.m44")) if a.m44 is None else a.m44
            a.d44 = float(decay.cfg("plant.d44")) if a.d44 is None else a.d44
        with open(os.path.join(a.out, "heading_roll.toml"), "w") as f:
            f.write(heading_toml(res, a.m44, a.d44))
        write_kappa_figures(res, a.out)
        h, r = res["hydrostatic"], res["restoring"]
        print(f"(5.3) calm water: kappa1 = {h['kappa1']:.5g} N m  kappa4 = {h['kappa4']:.5g} N m  "
              f"(residual {h['residual_rel']:.3g})")
        if r["source"] == "seaway":
            print(f"seaway ({r['runs']} runs): kappa1 = {r['kappa1']:.5g} N m  kappa4 = {r['kappa4']:.5g} N m  "
                  f"(joint (5.5) residual {r['residual_rel']:.3g}) - used")
        for name, fit in res["functions"].items():
            print(f"{name}: {['%.5g' % c for c in fit['coefficients']]}  rel. residual {fit['residual_rel']:.3f}")
        print(f"wrote {os.path.join(a.out, 'heading_roll.toml')}, kappa.json, kappa_cells.csv, kappa_functions.png "
              f"({len(res['cells'])} cells)")
        return 0
    if len(a.logs) != 1:
        ap.error("give one log (or --kappa for a sweep)")
    res = identify(a.logs[0], t_start=a.t_start, t_end=a.t_end, filter_time=a.filter_time, build_dir=a.build)
    path = os.path.join(a.out, "identified.json")
    with open(path, "w") as f:
        json.dump(res, f, indent=2, default=_json_default)
    for model in ("timevarying", "mathieu"):
        r = res[model]
        print(f"{model:11s} k44 {r['k44']:.5g}  k_phi_t {r['k_phi_t']:.5g}  alpha_phi {r['alpha_phi']:.4f} rad  "
              f"k_phi3 {r['k_phi3']:.5g}  residual {r['residual_rel']:.3%} of rms(k4)")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
