#!/usr/bin/env python3
"""Identify the bridge's ship model (surge resistance, Nomoto yaw) of the 6-DOF plant
from calm-water runs of `detune sim`, for the scenario keys bridge.form_factor,
bridge.nomoto_t and bridge.nomoto_k.

    .venv/bin/python -m detune_tools.identify_manoeuvring [--detune build/bin/detune] [--out out/identify] [--waves]

1. Resistance (speed/shaft table): calm water (waves.amplitude = 0), detuning none,
   set-points --speeds; the steady (u, n) of the last 200 s of each run gives the
   effective thrust of (7.51)-(7.52), tau = (1 - t_p)(T_nn n^2 + T_nv n (1 - w_f) u),
   which in steady state equals the resistance R(u). Fitted: the ITTC form factor k_f of
   the bridge's surge model (7.1) with x_u = 0,
       R(u) = 1/2 rho S (1 + k_f) 0.075 / (log10 Rn - 2)^2 u^2,   Rn = u Lpp / nu,
   by linear least squares in (1 + k_f) (Table 7.1's S, Lpp, nu, rho: the bridge's).
2. Nomoto (7.6), t_n r' + r = k_n delta: calm water at --nomoto-speed; at t = 200 s a
   gyro bias fault of 5 deg makes the heading autopilot move the rudder, and a stuck
   rudder-gear fault 4 s later holds it where it is (a rudder step of -2.6 deg at the
   default 6 m/s set-point, held to the end). (t_n, k_n) are fitted by output error
   (scipy least_squares) to the true yaw rate from the true rudder angle over the held part.
3. With --waves: the speed/shaft table of 1. once more in the 2.5-m, 281-m head sea of the
   Chapter 6/7 6-DOF scenarios (from 0 deg of roll, 600 s, --wave-speeds), the resistance
   there and its form factor at each speed (the MPC's bridge.mpc.resistance_factor is (1 + that k_f) / (1 + the calm-water k_f)).

Prints the table and the fitted values; writes OUT/identified.json.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import least_squares

from detune_tools.detune_log import read_log
from detune_tools import sweep

# The bridge's surge and propeller model (firmware defaults, Table 7.1 and Section 7.5.2).
RHO, S, LPP, NU = 1025.0, 11800.0, 281.0, 1.519e-6
T_P, W_F, D_P, ALPHA1, ALPHA2 = 0.1, 0.1, 8.0, 0.4243, -0.9435
T_NN, T_NV = RHO * D_P**4 * ALPHA1, RHO * D_P**3 * ALPHA2

BASE = """[run]
duration = {duration}
[plant]
model = "6dof"
[ship]
speed = {speed}
heading_deg = 0.0
initial_roll_deg = 0.0
[waves]
amplitude = {amplitude}
length = 281.0
direction_deg = 180.0
[bridge]
detuning = "none"
omega_phi = 0.2927
"""

FAULTS = """
[[faults]]
channel = "gyro"
kind = "bias"
start = {t0}
duration = 0.0
magnitude = {bias}
[[faults]]
channel = "rudder_gear"
kind = "stuck"
start = {t1}
duration = 0.0
magnitude = 0.0
"""


def thrust(n: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Effective thrust (7.51)-(7.52), N."""
    return (1.0 - T_P) * (T_NN * np.abs(n) * n + T_NV * np.abs(n) * (1.0 - W_F) * u)


def ittc_cf(u: np.ndarray) -> np.ndarray:
    rn = np.maximum(np.abs(u) * LPP / NU, 1e6)
    return 0.075 / (np.log10(rn) - 2.0) ** 2


def sim(detune: str, out: str, name: str, toml: str) -> dict:
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, name + ".toml")
    with open(path, "w") as f:
        f.write(toml)
    rec = sweep.run_cell(detune, path, {}, {}, os.path.join(out, name), keep_log=True)
    if rec["status"] != "ok":
        raise RuntimeError(f"identify_manoeuvring: {path}: {rec['error']}")
    tr = read_log(rec["log"], os.path.dirname(os.path.dirname(detune))).table("PLANT_TRUTH")
    return {"t": tr["utime"] * 1e-6, "u": np.asarray(tr["nu"])[:, 0], "r": np.asarray(tr["nu"])[:, 5],
            "n": np.asarray(tr["shaft_speed"]), "delta": np.asarray(tr["rudder_angle"]),
            "psi": np.asarray(tr["eta"])[:, 5], "phi": np.asarray(tr["eta"])[:, 3]}


def resistance(detune: str, out: str, speeds: list[float], duration: float, amplitude: float = 0.0) -> dict:
    rows = []
    for v in speeds:
        d = sim(detune, out, f"sea{amplitude:g}-{v:g}", BASE.format(duration=duration, speed=v, amplitude=amplitude))
        m = d["t"] >= d["t"][-1] - 200.0
        u, n = float(d["u"][m].mean()), float(d["n"][m].mean())
        rows.append({"setpoint": v, "u": u, "n": n, "u_drift": float(np.ptp(d["u"][m])),
                     "max_roll_deg": float(np.degrees(np.abs(d["phi"]).max())),
                     "thrust": float(thrust(np.array(n), np.array(u)))})
    u = np.array([r["u"] for r in rows])
    r = np.array([r["thrust"] for r in rows])
    base = 0.5 * RHO * S * ittc_cf(u) * u**2
    one_plus_k = float(base @ r / (base @ base))
    for row, b in zip(rows, base):
        row["k_f_pointwise"] = row["thrust"] / b - 1.0
        row["fit_error"] = (one_plus_k * b - row["thrust"]) / row["thrust"]
    return {"rows": rows, "form_factor": one_plus_k - 1.0}


def nomoto(detune: str, out: str, speed: float, duration: float, bias_deg: float) -> dict:
    t0, t1 = 200.0, 204.0
    d = sim(detune, out, "rudder-step",
            BASE.format(duration=duration, speed=speed, amplitude=0.0) + FAULTS.format(t0=t0, t1=t1, bias=math.radians(bias_deg)))
    m = d["t"] >= t1
    t, r, delta, u = d["t"][m], d["r"][m], d["delta"][m], d["u"][m]

    def model(p):
        tn, kn = p
        sol = solve_ivp(lambda tt, x: [(kn * np.interp(tt, t, delta) - x[0]) / tn], (t[0], t[-1]), [r[0]],
                        t_eval=t, max_step=1.0, rtol=1e-8, atol=1e-12)
        return sol.y[0]

    fit = least_squares(lambda p: (model(p) - r) * 1e4, x0=[200.0, -0.005], x_scale=[100.0, 0.005])
    tn, kn = (float(x) for x in fit.x)
    resid = model(fit.x) - r
    return {"speed_mean": float(u.mean()), "speed_range": [float(u.min()), float(u.max())],
            "rudder_deg": float(np.degrees(delta.mean())), "r_end": float(r[-1]),
            "nomoto_t": tn, "nomoto_k": kn, "rms_residual": float(np.sqrt(np.mean(resid**2))),
            "r_rms": float(np.sqrt(np.mean(r**2))), "window_s": [float(t[0]), float(t[-1])]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--detune", default="build/bin/detune")
    ap.add_argument("--out", default="out/identify")
    ap.add_argument("--speeds", type=float, nargs="*", default=[4.0, 5.0, 6.0, 7.0])
    ap.add_argument("--duration", type=float, default=900.0)
    ap.add_argument("--nomoto-speed", type=float, default=6.0)
    ap.add_argument("--nomoto-duration", type=float, default=1500.0)
    ap.add_argument("--bias-deg", type=float, default=5.0)
    ap.add_argument("--waves", action="store_true", help="also the table in the 2.5-m, 281-m head sea")
    ap.add_argument("--wave-speeds", type=float, nargs="*", default=[4.0, 5.0, 6.0])
    a = ap.parse_args()
    res = resistance(a.detune, a.out, a.speeds, a.duration)
    print("| set-point (m/s) | u (m/s) | n (rev/s) | thrust (kN) | k_f at this speed | fit error |")
    print("|---|---|---|---|---|---|")
    for row in res["rows"]:
        print(f"| {row['setpoint']:g} | {row['u']:.3f} | {row['n']:.3f} | {row['thrust'] / 1e3:.0f} "
              f"| {row['k_f_pointwise']:.3f} | {100 * row['fit_error']:+.1f} % |")
    print(f"form factor k_f = {res['form_factor']:.3f}")
    nom = nomoto(a.detune, a.out, a.nomoto_speed, a.nomoto_duration, a.bias_deg)
    print(f"rudder step {nom['rudder_deg']:.2f} deg at u = {nom['speed_mean']:.2f} m/s "
          f"({nom['speed_range'][0]:.2f}-{nom['speed_range'][1]:.2f}): t_n = {nom['nomoto_t']:.1f} s, "
          f"k_n = {nom['nomoto_k']:.5f} 1/s, rms residual {nom['rms_residual']:.2e} rad/s "
          f"(yaw rate rms {nom['r_rms']:.2e})")
    out = {"resistance": res, "nomoto": nom}
    if a.waves:
        sea = resistance(a.detune, a.out, a.wave_speeds, 600.0, amplitude=2.5)
        print("in the 2.5-m, 281-m head sea:")
        print("| set-point (m/s) | u (m/s) | n (rev/s) | thrust (kN) | k_f at this speed | max roll (deg) |")
        print("|---|---|---|---|---|---|")
        for row in sea["rows"]:
            print(f"| {row['setpoint']:g} | {row['u']:.3f} | {row['n']:.3f} | {row['thrust'] / 1e3:.0f} "
                  f"| {row['k_f_pointwise']:.2f} | {row['max_roll_deg']:.2f} |")
        out["resistance_in_waves"] = sea
    with open(os.path.join(a.out, "identified.json"), "w") as f:
        json.dump(out, f, indent=1, default=float)
    return 0


if __name__ == "__main__":
    sys.exit(main())
