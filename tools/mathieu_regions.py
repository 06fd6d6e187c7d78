"""Theorem 6.1: the first parametric-resonance region of (6.13) and its steady amplitude.

    python -m detune_tools.mathieu_regions [--scenario sil/scenarios/ch6-s1.toml] [--set K=V]... [--out out/theorem61]
                             [--ratios 1.6:2.3:29] [--zeta0 2.5] [--amplitudes 0:6:13] [--map MAP.csv]
                             [--detune build/bin/detune] [--jobs 2] [--no-sim]

For the reduced plant's 1-DOF model (4.10)/(6.6) with the scenario's coefficients
(tools/roll_model.py) it

1. solves (6.14) for the lower boundary omega_e_low and (6.15) for the upper
   boundary omega_e_high of the first resonance region (scipy brentq), at the
   scenario's wave amplitude and as curves over zeta0 (k_phi_t is proportional to
   zeta0, Chapter 4);
2. evaluates the multiple-scales steady amplitude (6.25),
   a^2 = [8 sigma +- 4 sqrt(1 - 4 gamma^2)] / (3 alpha), with the dimensionless
   parameters of (6.17)/(6.20): iota = 2 k_phi_t / (m44 omega_e^2),
   gamma = d44 omega_e / (2 k_phi_t), kappa = 4 k44 / (m44 omega_e^2),
   alpha = 2 k_phi3 / k_phi_t, sigma = (1 - sqrt(kappa)) / iota;
3. runs the 1-DOF model (reduced plant, `bridge.detuning = none`, head seas, the
   scenario's constant speed) over omega_e / omega_phi at constant zeta0 through
   tools/sweep.py, omega_e set through the wave length (the reduced ship's propeller
   holds at most ~9.3 m/s, ratio 2.06 in the 281-m wave, below the upper boundary;
   the model's coefficients do not depend on the wave length, so the cross-section of
   (6.13) is the same), from a
   small initial roll (0.5 deg) and from a large one (the (6.25) amplitude at the
   region's upper edge, rounded up), so that both stable branches of Figure 6.1 show;
4. writes theorem61.json (boundaries, parameters), theorem61_amplitude.csv (the
   (6.25) branches and the simulated steady amplitudes per ratio), regions_zeta0.csv
   (boundary curves over zeta0), and the figures theorem61_amplitude.png and, with
   --map, theorem61_map.png: the boundary curves over zeta0 on the 1-DOF map of
   tools/stability_map_amplitude.py (run it on the same scenario with
   --plant-coefficients so that the map and the theorem share the coefficients).

Steady amplitude of a run = max |phi| over its last 100 s (summary.json's
final_roll_amplitude_deg), after run.duration (default here 1500 s) so that the
transient from the initial roll has died out except right at the boundaries,
where the Floquet exponent goes to zero.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import sys

import numpy as np
from scipy.optimize import brentq

HERE = os.path.dirname(os.path.abspath(__file__))
from detune_tools import roll_model
from detune_tools import sweep

DEFAULT_SCENARIO = os.path.join(os.path.dirname(HERE), "sil", "scenarios", "ch6-s1.toml")


# ---------------------------------------------------------------------------- theory

def dimensionless(omega_e: float, p: dict, k_phi_t: float) -> dict:
    """The parameters of (6.17) and sigma of (6.20) at encounter frequency omega_e."""
    iota = 2.0 * k_phi_t / (p["m44"] * omega_e ** 2)
    kappa = 4.0 * p["k44"] / (p["m44"] * omega_e ** 2)
    return {"iota": iota, "gamma": p["d44"] * omega_e / (2.0 * k_phi_t), "kappa": kappa,
            "alpha": 2.0 * p["k_phi3"] / k_phi_t, "sigma": (1.0 - math.sqrt(kappa)) / iota}


def _boundary_function(sign: float, p: dict, k_phi_t: float):
    """Left side of (6.14) (sign -1) or (6.15) (sign +1) as a function of omega_e."""
    w_phi = p["omega_phi"]  # sqrt(k44 / m44), roll_model.reduced_roll_params

    def f(w):
        root = 1.0 - (p["d44"] * w / k_phi_t) ** 2
        if root < 0.0:
            return -1.0  # 2 gamma > 1: no resonance at this frequency (handled by the bracket)
        return math.sqrt(root) + sign * p["m44"] * w ** 2 / k_phi_t * (2.0 * w_phi / w - 1.0)

    return f


def boundaries(p: dict, k_phi_t: float | None = None) -> tuple[float, float] | None:
    """(omega_e_low, omega_e_high) [rad/s] of (6.14)/(6.15), or None if 2 gamma >= 1 at
    omega_e = 2 omega_phi (damping too strong for resonance: no region)."""
    kt = p["k_phi_t_zeta"] if k_phi_t is None else k_phi_t
    if kt <= 0.0:
        return None
    w_phi = p["omega_phi"]  # sqrt(k44 / m44), roll_model.reduced_roll_params
    w2 = 2.0 * w_phi
    if p["d44"] * w2 / kt >= 1.0:
        return None
    f_low, f_high = _boundary_function(-1.0, p, kt), _boundary_function(+1.0, p, kt)
    # (6.14): its left side is > 0 at 2 omega_phi and falls as omega_e decreases (the
    # detuning term grows); step down until it changes sign. Likewise (6.15) upwards.
    lo = w2
    while f_low(lo) > 0.0:
        lo *= 0.95
        if lo < 1e-3 * w_phi:
            raise RuntimeError("(6.14) has no root below 2 omega_phi")
    hi = w2
    while f_high(hi) > 0.0:
        hi *= 1.05
        if hi > 100.0 * w_phi:
            raise RuntimeError("(6.15) has no root above 2 omega_phi")
    w_low = brentq(f_low, lo, w2, xtol=1e-12, rtol=1e-12)
    w_high = brentq(f_high, w2, hi, xtol=1e-12, rtol=1e-12)
    return w_low, w_high


def steady_amplitude(omega_e: float, p: dict, k_phi_t: float | None = None) -> tuple[float, float]:
    """(6.25): the stable (+) and unstable (-) non-trivial steady amplitudes a [rad] at
    omega_e; NaN where that root is not real and positive."""
    kt = p["k_phi_t_zeta"] if k_phi_t is None else k_phi_t
    d = dimensionless(omega_e, p, kt)
    disc = 1.0 - 4.0 * d["gamma"] ** 2
    if disc < 0.0:
        return float("nan"), float("nan")
    out = []
    for sign in (+1.0, -1.0):
        a2 = (8.0 * d["sigma"] + sign * 4.0 * math.sqrt(disc)) / (3.0 * d["alpha"])
        out.append(math.sqrt(a2) if a2 > 0.0 else float("nan"))
    return out[0], out[1]


# ---------------------------------------------------------------------------- simulation

def simulate_steady(scenario: str, sets: dict, eff: dict, ratios, initial_rolls_deg, out_dir: str,
                    detune: str, jobs: int, duration: float, scheduler: str | None = None) -> list[dict]:
    """Steady amplitudes of the 1-DOF model per (ratio, initial roll) through tools/sweep.py."""
    p = roll_model.reduced_roll_params(eff)
    u = float(roll_model.get(eff, "ship.speed"))
    cells = []
    for r in ratios:
        length = roll_model.wavelength_for_encounter(eff, r * p["omega_phi"], u)
        if not 10.0 <= length <= 2000.0:
            raise ValueError(f"ratio {r}: wave length {length:.1f} m is outside waves.length's [10, 2000] m")
        for phi0 in initial_rolls_deg:
            cells.append({"waves.length": round(length, 6), "ship.initial_roll_deg": float(phi0)})
    base_sets = {"plant.model": "reduced", "bridge.detuning": "none", "run.duration": duration, **sets}
    recs = sweep.run_sweep(scenario, cells, out_dir, sets=base_sets, detune=detune, jobs=jobs, scheduler=scheduler)
    rows = []
    for rec in recs:
        length = float(rec["params"]["waves.length"])
        cell_eff = {**eff, "waves": {**eff["waves"], "length": length}}
        row = {"wave_length_m": length, "speed_mps": u, "initial_roll_deg": rec["params"]["ship.initial_roll_deg"],
               "omega_e": roll_model.encounter_frequency(cell_eff, u),
               "status": rec["status"]}
        row["ratio"] = row["omega_e"] / p["omega_phi"]
        s = rec.get("summary") or {}
        row["steady_roll_deg"] = s.get("final_roll_amplitude_deg", float("nan")) if rec["status"] == "ok" else float("nan")
        row["error"] = rec.get("error", "")
        rows.append(row)
    return rows


# ---------------------------------------------------------------------------- output

def _linspec(text: str) -> np.ndarray:
    a, b, n = text.split(":")
    return np.linspace(float(a), float(b), int(n))


def plot_amplitude(path: str, p: dict, bounds, ratios_fine, branches, sim_rows):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    if bounds:
        ax.axvspan(bounds[0] / p["omega_phi"], bounds[1] / p["omega_phi"], color="0.9",
                   label=r"region $R_{II}$: (6.14) $\underline{\omega}_e$ to (6.15) $\overline{\omega}_e$")
    stable = np.degrees(branches[:, 0])
    unstable = np.degrees(branches[:, 1])
    ax.plot(ratios_fine, stable, "k-", label="(6.25), + root (stable limit cycle)")
    ax.plot(ratios_fine, unstable, "k--", label="(6.25), − root (unstable limit cycle)")
    ax.plot(ratios_fine, np.zeros_like(ratios_fine), color="0.4", lw=0.8)
    markers = {}
    for row in sim_rows:
        markers.setdefault(row["initial_roll_deg"], []).append(row)
    for (phi0, rows), m in zip(sorted(markers.items()), ("o", "s", "^", "v")):
        ax.plot([r["ratio"] for r in rows], [r["steady_roll_deg"] for r in rows], m, mfc="none",
                label=f"1-DOF model (4.10) simulated, φ(0) = {phi0:g}°")
    ax.set_xlabel(r"$\omega_e/\omega_\phi$ (−)")
    ax.set_ylabel("steady roll amplitude (°)")
    ax.set_title(f"Theorem 6.1 at ζ0 = {p['zeta0']:g} m (ωφ = {p['omega_phi']:.4f} rad/s)")
    ax.set_xlim(ratios_fine[0], ratios_fine[-1])
    ax.set_ylim(bottom=-1.0)
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def read_map_csv(path: str):
    """(ratios, zeta0s, max steady roll [deg] grid [zeta, ratio]) from a map CSV (the timevarying
    rows of stability_map_amplitude.py's map.csv, run with the same coefficients as here)."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if rows and "model" in rows[0]:  # a stability_map_amplitude.py map.csv: its (4.10) panel
        rows = [r for r in rows if r["model"] == "timevarying"]
    if not rows or "ratio" not in rows[0] or "zeta0_m" not in rows[0]:
        raise ValueError(f"{path}: expected a map CSV with columns ratio, zeta0_m, steady_roll_deg")
    rs = sorted({float(r["ratio"]) for r in rows})
    zs = sorted({float(r["zeta0_m"]) for r in rows})
    grid = np.full((len(zs), len(rs)), np.nan)
    for r in rows:
        v = r["steady_roll_deg"]
        grid[zs.index(float(r["zeta0_m"])), rs.index(float(r["ratio"]))] = float(v) if v not in ("", "nan") else np.nan
    return np.array(rs), np.array(zs), grid


def plot_map_overlay(path: str, p: dict, curves, map_csv: str):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rs, zs, grid = read_map_csv(map_csv)
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    mesh = ax.pcolormesh(rs, zs, np.minimum(grid, 90.0), shading="nearest", cmap="viridis", vmin=0, vmax=None)
    fig.colorbar(mesh, ax=ax, label="maximum steady roll angle (°)")
    z = np.array([c["zeta0_m"] for c in curves])
    lo = np.array([c["ratio_low"] for c in curves])
    hi = np.array([c["ratio_high"] for c in curves])
    ax.plot(lo, z, "w-", lw=2, label=r"(6.14) $\underline{\omega}_e/\omega_\phi$")
    ax.plot(hi, z, "w--", lw=2, label=r"(6.15) $\overline{\omega}_e/\omega_\phi$")
    ax.set_xlim(rs[0], rs[-1])
    ax.set_ylim(zs[0], zs[-1])
    ax.set_xlabel(r"$\omega_e/\omega_\phi$ (−)")
    ax.set_ylabel(r"$\zeta_0$ (m)")
    ax.set_title("1-DOF model (4.10) with the Theorem 6.1 boundaries")
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("--scenario", default=DEFAULT_SCENARIO, help="base scenario (default ch6-s1.toml, Table 6.1 ship)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="scenario override (repeatable)")
    ap.add_argument("--zeta0", type=float, help="wave amplitude of the cross-section [m] (default: the scenario's)")
    ap.add_argument("--ratios", default="1.6:2.3:29", help="simulated omega_e/omega_phi A:B:N (default 1.6:2.3:29)")
    ap.add_argument("--amplitudes", default="0:6:25", help="zeta0 A:B:N for the boundary curves (default 0:6:25)")
    ap.add_argument("--duration", type=float, default=1500.0, help="run.duration of each simulation [s]")
    ap.add_argument("--map", help="map.csv of tools/stability_map_amplitude.py run with the same scenario and "
                                  "--plant-coefficients, to overlay the boundaries on its timevarying panel")
    ap.add_argument("--out", default="out/theorem61", help="output folder")
    ap.add_argument("--detune", default=roll_model.default_detune(), help="detune binary (default build/bin/detune)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--scheduler", help="Dask scheduler tcp://HOST:PORT for the simulations")
    ap.add_argument("--no-sim", action="store_true", help="theory only (no simulations)")
    a = ap.parse_args(argv)

    sets = dict(sweep.parse_set_arg(s) for s in a.set)
    sets.setdefault("plant.model", "reduced")
    if a.zeta0 is not None:
        sets["waves.amplitude"] = a.zeta0
    try:
        eff = roll_model.effective_scenario(a.detune, a.scenario, sets)
    except RuntimeError as e:
        print(f"mathieu_regions: {e}", file=sys.stderr)
        return 2
    if roll_model.get(eff, "plant.roll_law") != "timevarying":
        print(f"mathieu_regions: plant.roll_law = {roll_model.get(eff, 'plant.roll_law')}; Theorem 6.1 is about "
              "(6.6), the timevarying law", file=sys.stderr)
        return 2
    p = roll_model.reduced_roll_params(eff)
    os.makedirs(a.out, exist_ok=True)
    bounds = boundaries(p)
    w0, kw = roll_model.wave_numbers(eff)

    ratios_fine = np.linspace(*(float(x) for x in a.ratios.split(":")[:2]), 400)
    branches = np.array([steady_amplitude(r * p["omega_phi"], p) for r in ratios_fine])

    curves = []
    for z in _linspec(a.amplitudes):
        kt = p["k_phi_t"] * z / p["reference_wave_amplitude"]
        b = boundaries(p, kt)
        curves.append({"zeta0_m": float(z), "omega_e_low": b[0] if b else float("nan"),
                       "omega_e_high": b[1] if b else float("nan"),
                       "ratio_low": b[0] / p["omega_phi"] if b else float("nan"),
                       "ratio_high": b[1] / p["omega_phi"] if b else float("nan")})

    sim_rows = []
    if not a.no_sim:
        ratios = _linspec(a.ratios)
        # The large initial roll: above the unstable branch everywhere in the plotted range.
        big = 5.0 * math.ceil(np.nanmax(np.degrees(branches[:, 0])) / 5.0) if np.any(np.isfinite(branches[:, 0])) else 30.0
        sim_rows = simulate_steady(a.scenario, sets, eff, ratios, [0.5, big], os.path.join(a.out, "sweep"),
                                   a.detune, a.jobs, a.duration, a.scheduler)

    result = {
        "scenario": os.path.abspath(a.scenario), "sets": {k: str(v) for k, v in sets.items()},
        "parameters": {k: p[k] for k in ("m44", "d44", "k44", "k_phi_t", "alpha_phi", "k_phi3",
                                         "reference_wave_amplitude", "zeta0", "k_phi_t_zeta", "omega_phi")},
        "omega_0": w0, "k_w": kw,
        "omega_e_low": bounds[0] if bounds else None, "omega_e_high": bounds[1] if bounds else None,
        "ratio_low": bounds[0] / p["omega_phi"] if bounds else None,
        "ratio_high": bounds[1] / p["omega_phi"] if bounds else None,
        "speed_low_mps": roll_model.speed_for_encounter(eff, bounds[0]) if bounds else None,
        "speed_high_mps": roll_model.speed_for_encounter(eff, bounds[1]) if bounds else None,
        "definition": "steady amplitude = max |roll| over the last 100 s of run.duration (summary final_roll_amplitude_deg)",
        "duration_s": a.duration,
    }
    with open(os.path.join(a.out, "theorem61.json"), "w") as f:
        json.dump(result, f, indent=2)
        f.write("\n")
    with open(os.path.join(a.out, "regions_zeta0.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(curves[0]))
        w.writeheader()
        w.writerows(curves)
    with open(os.path.join(a.out, "theorem61_amplitude.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["kind", "ratio", "omega_e", "speed_mps", "wave_length_m", "initial_roll_deg",
                    "amplitude_deg", "status"])
        for r, (s, u) in zip(ratios_fine, branches):
            w.writerow(["6.25+", r, r * p["omega_phi"], "", "", "", math.degrees(s), ""])
            w.writerow(["6.25-", r, r * p["omega_phi"], "", "", "", math.degrees(u), ""])
        for row in sim_rows:
            w.writerow(["sim", row["ratio"], row["omega_e"], row["speed_mps"], row["wave_length_m"],
                        row["initial_roll_deg"], row["steady_roll_deg"], row["status"]])
    plot_amplitude(os.path.join(a.out, "theorem61_amplitude.png"), p, bounds, ratios_fine, branches, sim_rows)
    if a.map:
        plot_map_overlay(os.path.join(a.out, "theorem61_map.png"), p, curves, a.map)
    failed = [r for r in sim_rows if r["status"] != "ok"]
    if bounds:
        print(f"Theorem 6.1 at zeta0 = {p['zeta0']:g} m: omega_e_low = {bounds[0]:.4f} rad/s "
              f"(ratio {bounds[0] / p['omega_phi']:.4f}), omega_e_high = {bounds[1]:.4f} rad/s "
              f"(ratio {bounds[1] / p['omega_phi']:.4f}); {a.out}")
    else:
        print(f"Theorem 6.1 at zeta0 = {p['zeta0']:g} m: 2 gamma >= 1, no resonance region; {a.out}")
    for r in failed:
        print(f"mathieu_regions: FAILED run at ratio {r['ratio']:.3f}: {r['error']}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
