"""Figure 4.2: maximum steady roll over omega_e/omega_phi x zeta0, 6-DOF vs 1-DOF vs Mathieu.

    python -m detune_tools.stability_map_amplitude [--speeds 0.5:8:4] [--amplitudes 0:6:3] [--out out/maps/fig4.2]
        [--models 6dof,timevarying,mathieu] [--identified identified.json | --plant-coefficients]
        [--base sil/scenarios/ch4-constant-speed.toml] [--duration 1000] [--jobs 2] [--scheduler tcp://H:P]

Head seas, constant speed (Section 4.1.2): every cell (u, zeta0) runs
- the 6-DOF panel ship (`plant.model = "6dof"`, the base scenario's speed hold by
  (3.15), `bridge.detuning = none`);
- the reduced plant with the time-varying 1-DOF law (4.10) (`plant.roll_law = "timevarying"`)
  and with the Mathieu law (4.11) (`"mathieu"`, low-pass-filtered omega_e), at the
  same speed and wave.

Coefficients of the 1-DOF models (plant.k44, k_phi_t, alpha_phi, k_phi3):
- default, as Section 4.1.2: re-identified per cell from that cell's 6-DOF log by
  tools/identify.py (s_c of (4.14) for (4.10), s_m of (4.15) for (4.11)). Where the
  6-DOF roll stays below --cubic-min-roll (2 deg) the cubic term is not identifiable
  (phi^3 is < 1e-3 of phi): k_phi3 is then the plant's default (Table 6.1); the CSV
  says which (k_phi3_source). A cell whose fit fails is reported and left out.
- --identified FILE: one set for all cells, the `timevarying` and `mathieu` objects of
  an identify.py identified.json (k_phi_t rescaled from the amplitude it was identified
  at to zeta0 as in the plant, proportional to zeta0);
- --plant-coefficients: the reduced plant's defaults (the Table 6.1 ship, not this hull).

The grid is in speed (as the thesis sets it); the x axis is the nominal
omega_e/omega_phi = (omega_0 + k_w u)/omega_phi with the base scenario's
bridge.omega_phi (the 6-DOF hull's 0.2927 rad/s in ch4-constant-speed). The thesis'
0.5-12.8 m/s gave 1.4-2.2 with its omega_phi = 0.343; this hull's ship starts at most
at ~8.4 m/s (the plant's steady shaft-speed limit), so the default full grid is
0.5-8 m/s: ratio 1.64-2.21, which holds the resonant band (edge 1.90, docs/hull.md).

Outputs (OUT/): map.csv (one row per model and cell: speed, zeta0, omega_e, ratio,
maximum steady roll, maximum roll, status, error, coefficients), map.json (grid,
definition, coefficient mode, run times), fig4_2.png (one panel per model), and
sweeps/<model>/ (tools/sweep.py folders: a re-run resumes).
Maximum steady roll: tools/roll_map.py.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
from detune_tools import roll_map
from detune_tools import roll_model
from detune_tools import sweep

DEFAULT_BASE = os.path.join(os.path.dirname(HERE), "sil", "scenarios", "ch4-constant-speed.toml")
MODELS = ("6dof", "timevarying", "mathieu")
TITLES = {"6dof": "(a) 6-DOF model (3.8)–(3.9)", "timevarying": "(b) simplified roll model (4.10)",
          "mathieu": "(c) Mathieu model (4.11)"}
COEFF_KEYS = ("k44", "k_phi_t", "alpha_phi", "k_phi3")
IDENT_CACHE = "identified_cells.jsonl"


def coefficient_sets(c: dict, zeta0: float, reference: float) -> dict:
    """--set overrides of the reduced plant for 1-DOF coefficients c identified at zeta0:
    plant.k_phi_t is given at the plant's reference amplitude (it scales with zeta0)."""
    k_phi_t = c["k_phi_t"] * reference / zeta0 if zeta0 > 0 else 0.0
    return {"plant.k44": c["k44"], "plant.k_phi_t": k_phi_t, "plant.alpha_phi": c["alpha_phi"],
            "plant.k_phi3": c["k_phi3"]}


def load_identified(path: str) -> dict:
    with open(path) as f:
        d = json.load(f)
    for m in ("timevarying", "mathieu"):
        if m not in d or any(k not in d[m] for k in COEFF_KEYS):
            raise ValueError(f"{path}: needs '{m}' with {', '.join(COEFF_KEYS)} (tools/identify.py identified.json)")
    zeta = (d.get("run") or {}).get("wave_amplitude")
    if zeta is None:
        raise ValueError(f"{path}: run.wave_amplitude (the amplitude the set was identified at) is missing")
    return {"timevarying": d["timevarying"], "mathieu": d["mathieu"], "zeta0": float(zeta), "path": os.path.abspath(path)}


def _identify_one(log: str | None, t_start: float, build: str | None) -> dict:
    """Section 4.1.2 fit of one cell's 6-DOF log (runs in a worker process)."""
    from detune_tools import identify  # tools/identify.py

    entry = {}
    if not log or not os.path.exists(log):
        entry["error"] = f"the cell's 6-DOF log {log} is gone; re-run with --fresh to identify it"
        return entry
    try:
        res = identify.identify(log, t_start=t_start, build_dir=build)
        entry.update({m: {k: res[m][k] for k in COEFF_KEYS + ("residual_rel",)} for m in ("timevarying", "mathieu")})
        entry["max_abs_roll_deg"] = res["run"]["max_abs_roll_deg"]
        entry["mean_omega_e"] = res["run"]["mean_omega_e"]
    except Exception as e:  # a cell whose fit fails is reported, the others go on
        entry["error"] = f"identify: {type(e).__name__}: {e}"
    return entry


def identify_cells(records: list[dict], out_dir: str, build: str | None, keep_logs: bool, t_start: float,
                   jobs: int = 2) -> dict:
    """Per-cell identification (Section 4.1.2) of the 6-DOF logs on `jobs` processes; cached in
    OUT/identified_cells.jsonl (a re-run does not fit a cell twice)."""
    import concurrent.futures

    cache_path = os.path.join(out_dir, IDENT_CACHE)
    cache = {}
    if os.path.exists(cache_path):
        with open(cache_path) as f:
            for line in f:
                if line.strip():
                    r = json.loads(line)
                    cache[r["key"]] = r
    todo = [rec for rec in records if rec["status"] == "ok" and rec["key"] not in cache]
    with concurrent.futures.ProcessPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = {pool.submit(_identify_one, rec.get("log"), t_start, build): rec for rec in todo}
        for n, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            rec = futures[fut]
            entry = {"key": rec["key"], **fut.result()}
            with open(cache_path, "a") as f:
                f.write(json.dumps(entry) + "\n")
            cache[rec["key"]] = entry
            print(f"identify: {n}/{len(todo)} {'FAILED ' + entry['error'] if 'error' in entry else 'ok'}",
                  file=sys.stderr)
            log = rec.get("log")
            if not keep_logs and log and os.path.exists(log):
                os.remove(log)  # ~16 MB per 1000-s 6-DOF run
    return cache


def main(argv=None) -> int:
    ap = roll_map.make_parser(__doc__, DEFAULT_BASE, "out/maps/fig4.2")
    ap.add_argument("--speeds", default="0.5:8:4", help="initial speeds A:B:N or list [m/s] (default coarse 0.5:8:4)")
    ap.add_argument("--amplitudes", default="0:6:3", help="wave amplitudes zeta0 A:B:N or list [m] (default 0:6:3)")
    ap.add_argument("--models", default=",".join(MODELS), help="comma list of 6dof, timevarying, mathieu")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--identified", help="one identified.json (tools/identify.py) for all cells")
    g.add_argument("--plant-coefficients", action="store_true", help="the reduced plant's default coefficients")
    ap.add_argument("--cubic-min-roll", type=float, default=2.0,
                    help="per-cell: below this 6-DOF roll [deg] k_phi3 is not identified (default 2)")
    a = ap.parse_args(argv)
    t_wall = time.monotonic()

    models = [m.strip() for m in a.models.split(",") if m.strip()]
    bad = [m for m in models if m not in MODELS]
    if bad:
        ap.error(f"--models: unknown {bad}; choose from {', '.join(MODELS)}")
    speeds, zetas = roll_map.linspec(a.speeds), roll_map.linspec(a.amplitudes)
    fixed = load_identified(a.identified) if a.identified else None
    mode = "file" if fixed else "plant" if a.plant_coefficients else "per-cell"
    reduced_models = [m for m in models if m != "6dof"]
    if mode == "per-cell" and reduced_models and "6dof" not in models:
        ap.error("per-cell coefficients need the 6dof model in --models (or --identified / --plant-coefficients)")
    os.makedirs(a.out, exist_ok=True)
    eff = roll_map.base_scenario("stability_map_amplitude", a.detune, a.base)
    omega_phi = float(roll_model.get(eff, "bridge.omega_phi"))
    w0, kw = roll_model.wave_numbers(eff)
    # plant.k_phi_t is given at 2.5 m and scaled with zeta0 by the plant (schema help, docs/choices.md)
    reference = roll_model.REFERENCE_WAVE_AMPLITUDE
    cells = [{"ship.speed": u, "waves.amplitude": z} for z in zetas for u in speeds]
    common = {"run.duration": a.duration, "bridge.detuning": "none"}
    records, timing = {}, {}

    if "6dof" in models:
        t0 = time.monotonic()
        opts6 = argparse.Namespace(**vars(a))
        opts6.keep_logs = True if (mode == "per-cell" and reduced_models) else a.keep_logs
        records["6dof"] = roll_map.run_model("6dof", a.base, cells, {**common, "plant.model": "6dof"}, a.out, opts6)
        timing["6dof_s"] = time.monotonic() - t0
    ident = {}
    if mode == "per-cell" and reduced_models:
        t0 = time.monotonic()
        ident = identify_cells(records["6dof"], a.out, a.build, a.keep_logs, a.ident_start, a.jobs)
        timing["identification_s"] = time.monotonic() - t0

    rows = []
    for m in reduced_models:
        t0 = time.monotonic()
        red_cells, notes = [], {}
        for i, c in enumerate(cells):
            z = c["waves.amplitude"]
            cell = dict(c)
            if mode == "file":
                cell.update(coefficient_sets(fixed[m], fixed["zeta0"], reference))
                # the file's k_phi_t belongs to its own amplitude: the plant scales it to this cell's zeta0
                notes[i] = {"k_phi3_source": "file"}
            elif mode == "per-cell":
                rec6 = records["6dof"][i]
                entry = ident.get(rec6["key"], {"error": f"6-DOF run failed: {rec6.get('error', '')}"})
                if "error" in entry:
                    notes[i] = {"skip": entry["error"]}
                    continue
                coeffs = dict(entry[m])
                if z == 0.0 or entry["mean_omega_e"] == 0.0:
                    # Calm water: the phase is constant, so k44 and k_phi_t cos(alpha_phi) are one
                    # term (the fit cannot separate them); k_phi_t = 0 by definition (it is prop. to zeta0).
                    coeffs["k44"] += coeffs["k_phi_t"] * math.cos(coeffs["alpha_phi"])
                    coeffs["k_phi_t"] = 0.0
                src = "cell"
                if entry["max_abs_roll_deg"] < a.cubic_min_roll:
                    src = "plant default"
                    coeffs["k_phi3"] = float(roll_model.get(eff, "plant.k_phi3"))  # the base's
                cell.update(coefficient_sets(coeffs, z, reference))
                notes[i] = {"k_phi3_source": src, "residual_rel": entry[m]["residual_rel"]}
            else:
                notes[i] = {"k_phi3_source": "plant default"}
            why = roll_map.physical_1dof(cell)
            if why:
                notes[i] = {**notes.get(i, {}), "skip": why, "skipped": True, "sets": cell}
                continue
            red_cells.append((i, cell))
        sets = {**common, "plant.model": "reduced", "plant.roll_law": m, "bridge.command": "actuators"}
        recs = roll_map.run_model(m, a.base, [c for _, c in red_cells], sets, a.out, a) if red_cells else []
        by_index = {i: r for (i, _), r in zip(red_cells, recs)}
        records[m] = [by_index.get(i) for i in range(len(cells))]
        for i in range(len(cells)):
            if by_index.get(i) is None:
                records[m][i] = {"status": "skipped" if notes[i].get("skipped") else "failed",
                                 "error": notes[i]["skip"], "params": dict(notes[i].get("sets", {}))}
        timing[f"{m}_s"] = time.monotonic() - t0
        for i, rec in enumerate(records[m]):
            rec["_note"] = notes.get(i, {})

    for m in models:
        for c, rec in zip(cells, records[m]):
            u, z = c["ship.speed"], c["waves.amplitude"]
            steady, peak = roll_map.steady_roll(rec)
            we = roll_model.encounter_frequency(eff, u)
            row = {"model": m, "speed_mps": u, "zeta0_m": z, "omega_e": we, "ratio": we / omega_phi,
                   "steady_roll_deg": steady, "max_roll_deg": peak, "status": rec["status"],
                   "error": (rec.get("error") or "").splitlines()[-1] if rec["status"] != "ok" else ""}
            p = rec.get("params") or {}
            for k in COEFF_KEYS:  # the values set (plant.k_phi_t is at 2.5 m; the plant scales it)
                row["plant." + k] = p.get("plant." + k)
            row.update({k: v for k, v in rec.get("_note", {}).items() if k not in ("skip", "skipped", "sets")})
            rows.append(row)
    roll_map.write_rows(os.path.join(a.out, "map.csv"), rows)
    panels = []
    for m in models:
        mr = [r for r in rows if r["model"] == m]
        x, y, v = roll_map.grid_of(mr, "ratio", "zeta0_m", "steady_roll_deg")
        panels.append({"title": TITLES[m], "x": x, "y": y, "v": v,
                       "status": roll_map.status_grid(mr, "ratio", "zeta0_m"),
                       "skipped_label": "not run: fitted $k_{\\phi 3}$ < 0"})
    roll_map.plot_maps(os.path.join(a.out, "fig4_2.png"), panels, r"$\omega_e/\omega_\phi$ (−)", r"$\zeta_0$ (m)",
                       f"Maximum steady roll angle (last 100 s of {a.duration:g} s), head seas, λ = "
                       f"{roll_model.get(eff, 'waves.length'):g} m, ωφ = {omega_phi:g} rad/s; 1-DOF coefficients: {mode}",
                       secondary_x=("initial speed u (m/s)", lambda r: roll_model.speed_for_encounter(eff, r * omega_phi),
                                    lambda u: roll_model.encounter_frequency(eff, u) / omega_phi))
    timing["total_s"] = time.monotonic() - t_wall
    roll_map.write_json(os.path.join(a.out, "map.json"), {
        "figure": "Breu (2013) Figure 4.2", "base": os.path.abspath(a.base), "models": models,
        "speeds_mps": speeds, "zeta0_m": zetas, "omega_phi": omega_phi, "omega_0": w0, "k_w": kw,
        "duration_s": a.duration, "coefficients": mode, "identified_file": fixed["path"] if fixed else None,
        "definition": "maximum steady roll = max |roll| over the last 100 s of the run (summary final_roll_amplitude_deg)",
        "wall_time": timing, "failed": sum(r["status"] == "failed" for r in rows),
        "skipped": sum(r["status"] == "skipped" for r in rows),
        "rows": [{k: roll_map.nan_to_none(v) for k, v in r.items()} for r in rows]})
    return roll_map.report("stability_map_amplitude", rows, timing["total_s"], a.out,
                           lambda r: f"u={r['speed_mps']:g} zeta0={r['zeta0_m']:g}")

if __name__ == "__main__":
    sys.exit(main())
