"""Figures 5.5-5.7: maximum steady roll over surge speed u x heading psi, 6-DOF vs 1-DOF (5.1).

    python -m detune_tools.stability_map_heading [--speeds 0:8:3] [--headings 0:90:4] [--out out/maps/fig5.5]
        [--base sil/scenarios/ch4-constant-speed.toml] [--duration 1000] [--jobs 2] [--scheduler tcp://H:P]

psi is the heading relative to the waves (0 = head seas, 90 deg = beam seas; the base
scenario's waves travel towards 180 deg, so ship.heading_deg = psi). Every cell (u, psi)
runs the 6-DOF panel ship at constant speed and heading (the base scenario's (3.15)
hold, `bridge.detuning = none`, Figure 5.5). Then Section 5.1, through tools/identify.py:
a calm-water free decay of the 6-DOF ship (5.2)-(5.3) (one extra run, 20 deg initial roll);
kappa1, kappa4 as the mean restoring in the waves, (5.5) over all the cells' 6-DOF logs at
once (--restoring seaway, default; --restoring calm: the decay's (5.3), as Section 5.1.1
writes it, docs/choices.md); kappa2, kappa3, kappa5, kappa6 per cell (5.4)-(5.5) from its
6-DOF log, and the heading functions (5.6)-(5.9) fitted over the cells (needs >= 12 cells).
Every run of the map, 6-DOF and 1-DOF, starts from the same roll, --initial-roll (default
0.5 deg, the Chapter 4 runs' small disturbance: the thesis gives none); the decay run's 20 deg
is for kappa4 of (5.3) only. The identification (5.5) has its own 6-DOF runs at the same cells
from --ident-roll (default 5 deg, 600 s, as tools/identify.py --run-sweep): from 0.5 deg the
cells outside the resonance roll too little to show kappa2, kappa3.
The reduced plant then runs (5.1) at the same (u, psi)
- with the cell's own coefficients (Figure 5.6): the timevarying law with plant.k44 =
  kappa1, plant.k_phi_t = kappa2, plant.alpha_phi = kappa3, plant.k_phi3 = kappa4 and the
  direct moment plant.direct_roll_moment = kappa5, plant.direct_roll_phase = kappa6 (the
  same equation as (5.1) for psi >= 0);
- with the fitted functions (Figure 5.7): `plant.roll_law = "heading"`,
  `plant.heading_file` = OUT/heading_roll.toml (written by identify.heading_toml),
  when this detune has that law.
The 6-DOF ship of this project starts at most at ~8.4 m/s, so the default full grid is
u = 0-8 m/s (the thesis' 0-10 m/s).

Outputs (OUT/): map.csv (model, u, psi, omega_e, maximum steady roll, maximum roll,
status, error, coefficients), map.json, kappa.json (identify's per-cell values and fitted
functions), heading_roll.toml, fig5_5-5_7.png, sweeps/<model>/ (resumable).
Maximum steady roll: tools/roll_map.py.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
from detune_tools import roll_map
from detune_tools import roll_model

DEFAULT_BASE = os.path.join(os.path.dirname(HERE), "sil", "scenarios", "ch4-constant-speed.toml")
TITLES = {"6dof": "Figure 5.5: 6-DOF model", "percell": "Figure 5.6: 1-DOF model (5.1), per-cell κ",
          "functions": "Figure 5.7: 1-DOF model (5.1), functions (5.6)–(5.9)"}
DECAY_ROLL_DEG = 20.0  # initial roll of the calm-water decay: phi^3 must matter for kappa4


def percell_records(base: str, cells: list[dict], recid: list[dict], kappa: dict, scale: float, sets: dict,
                    out: str, opts) -> list[dict]:
    """The "percell" model (Figure 5.5 right): one (4.10) + (9.27) run per cell with the values the
    cell's own identification took (kappa1, kappa4 the heading file's, kappa2, kappa5 scaled by
    `scale` = reference amplitude / zeta0). One record per cell; a cell without an identification is
    "failed", one whose set roll_map.physical_1dof refuses is "skipped" (not run). kappa4 is the
    same for every cell, so a softening fit (kappa4 < 0) skips them all and nothing runs."""
    by_log = {os.path.abspath(c["log"]): c for c in kappa["cells"]}
    k1, k4 = kappa["restoring"]["kappa1"], kappa["restoring"]["kappa4"]  # the heading file's
    pc_cells, pc_index, not_run = [], [], {}  # not_run[i] = (status, reason)
    for i, (c, r) in enumerate(zip(cells, recid)):
        kc = by_log.get(os.path.abspath(r["log"])) if r.get("log") else None
        if kc is None:
            not_run[i] = ("failed", f"no 6-DOF identification for this cell ({r.get('error', 'run failed')})")
            continue
        cell = {**c, "plant.k44": k1, "plant.k_phi3": k4, "plant.k_phi_t": kc["kappa2"] * scale,
                "plant.alpha_phi": kc["kappa3"], "plant.direct_roll_moment": kc["kappa5"] * scale,
                "plant.direct_roll_phase": kc["kappa6"]}
        why = roll_map.physical_1dof(cell)
        if why:
            not_run[i] = ("skipped", why)
            continue
        pc_cells.append(cell)
        pc_index.append(i)
    recs = roll_map.run_model("percell", base, pc_cells, sets, out, opts) if pc_cells else []
    by_i = dict(zip(pc_index, recs))
    return [by_i.get(i) or {"status": not_run[i][0], "error": not_run[i][1], "params": {}} for i in range(len(cells))]


def main(argv=None) -> int:
    ap = roll_map.make_parser(__doc__, DEFAULT_BASE, "out/maps/fig5.5")
    ap.add_argument("--speeds", default="0:8:3", help="surge speeds A:B:N or list [m/s] (default coarse 0:8:3)")
    ap.add_argument("--headings", default="0:90:4", help="headings psi A:B:N or list [deg] (default coarse 0:90:4)")
    ap.add_argument("--initial-roll", type=float, default=0.5,
                    help="ship.initial_roll_deg of every 6-DOF and 1-DOF run of the map [deg] (default 0.5)")
    ap.add_argument("--ident-roll", type=float, default=5.0,
                    help="ship.initial_roll_deg of the 6-DOF identification runs (5.5) [deg] (default 5, as "
                         "tools/identify.py --run-sweep); equal to --initial-roll with --ident-duration = "
                         "--duration: the map's own 6-DOF runs are identified")
    ap.add_argument("--ident-duration", type=float, default=600.0,
                    help="run.duration of the identification runs [s] (default 600, as identify.py --run-sweep)")
    ap.add_argument("--restoring", choices=("seaway", "calm"), default="seaway",
                    help="kappa1, kappa4 of (5.1): the mean restoring in the waves from the cells' 6-DOF logs "
                         "(seaway, default) or the calm-water decay's (5.3) (calm)")
    a = ap.parse_args(argv)
    t_wall = time.monotonic()
    from detune_tools import identify  # tools/identify.py (the identification helper's)

    speeds, headings = roll_map.linspec(a.speeds), roll_map.linspec(a.headings)
    os.makedirs(a.out, exist_ok=True)
    eff = roll_map.base_scenario("stability_map_heading", a.detune, a.base)
    zeta0 = float(roll_model.get(eff, "waves.amplitude"))
    reference = roll_model.REFERENCE_WAVE_AMPLITUDE  # plant.k_phi_t, direct moment at 2.5 m
    m44 = float(roll_model.get(eff, "plant.m44"))
    d44 = float(roll_model.get(eff, "plant.d44"))
    common = {"run.duration": a.duration, "bridge.detuning": "none", "ship.initial_roll_deg": a.initial_roll}
    cells = [{"ship.speed": u, "ship.heading_deg": psi} for u in speeds for psi in headings]
    timing = {}

    t0 = time.monotonic()
    opts = argparse.Namespace(**vars(a))
    opts.keep_logs = True
    rec6 = roll_map.run_model("6dof", a.base, cells, {**common, "plant.model": "6dof"}, a.out, opts)
    kappa_path = os.path.join(a.out, "kappa.json")

    def identification_runs():
        """The calm-water decay (5.3) and Section 5.1.2's runs. kappa2, kappa3 need a roll to be
        seen in k4: from the map's small initial roll the cells outside the resonance barely roll
        (~1 deg) and (5.5) takes unmodelled moment for kappa2 (measured: 9.6e8 N m at 4 m/s, 30 deg
        against 6.2e8 from 5 deg), so by default the identification has its own 6-DOF runs from
        --ident-roll, as tools/identify.py --run-sweep."""
        dec = roll_map.run_model("decay", a.base, [{"waves.amplitude": 0.0, "ship.initial_roll_deg": DECAY_ROLL_DEG}],
                                 {"run.duration": min(a.duration, 400.0), "bridge.detuning": "none",
                                  "plant.model": "6dof"}, a.out, opts)[0]
        if a.ident_roll == a.initial_roll and a.ident_duration == a.duration:
            return dec, rec6
        return dec, roll_map.run_model("ident", a.base, cells,
                                       {"run.duration": a.ident_duration, "bridge.detuning": "none",
                                        "ship.initial_roll_deg": a.ident_roll, "plant.model": "6dof"}, a.out, opts)

    def ok_logs(recs):
        return [os.path.abspath(r["log"]) for r in recs if r["status"] == "ok" and r.get("log")]

    decay, recid = identification_runs()
    previous = None
    if os.path.exists(kappa_path):  # a resumed map: the logs were deleted after the first identification
        with open(kappa_path) as f:
            previous = json.load(f)
        if ({os.path.abspath(c["log"]) for c in previous["cells"]} != set(ok_logs(recid))
                or (previous.get("restoring") or {}).get("source") != a.restoring):
            previous = None
    missing = [p for p in ok_logs(recid + [decay]) if not os.path.exists(p)]
    if previous is None and missing:
        # logs deleted by an earlier run and no identification of them to read back: run them again
        # (the map's own 6-DOF runs only when they are the identification runs)
        print(f"stability_map_heading: {len(missing)} identification logs are gone; running them again",
              file=sys.stderr)
        for label in ("decay", "ident") if recid is not rec6 else ("decay", "6dof"):
            shutil.rmtree(os.path.join(a.out, "sweeps", label), ignore_errors=True)
        if recid is rec6:
            rec6 = roll_map.run_model("6dof", a.base, cells, {**common, "plant.model": "6dof"}, a.out, opts)
        decay, recid = identification_runs()
    timing["6dof_s"] = time.monotonic() - t0

    records = {"6dof": rec6}
    kappa, ident_error = None, None
    t0 = time.monotonic()
    logs = [p for p in ok_logs(recid) if os.path.exists(p)]
    if previous is not None and missing:
        kappa = previous
        print(f"stability_map_heading: identification read back from {kappa_path}", file=sys.stderr)
    elif decay["status"] != "ok":
        ident_error = f"calm-water decay run failed: {decay.get('error')}"
    else:
        try:
            kappa = identify.kappa_procedure(decay["log"], logs, t_start=a.ident_start, build_dir=a.build,
                                             restoring=a.restoring)
        except Exception as e:  # reported; the 6-DOF map is still written
            ident_error = f"identify.kappa_procedure: {type(e).__name__}: {e}"
    timing["identification_s"] = time.monotonic() - t0
    if kappa:
        roll_map.write_json(os.path.join(a.out, "kappa.json"), kappa)
        heading_path, text = os.path.join(a.out, "heading_roll.toml"), identify.heading_toml(kappa, m44, d44)
        if os.path.exists(heading_path):
            with open(heading_path) as f:
                if f.read() != text:  # the functions' runs name the file, not its content: re-run them
                    shutil.rmtree(os.path.join(a.out, "sweeps", "functions"), ignore_errors=True)
        with open(heading_path, "w") as f:
            f.write(text)
        t0 = time.monotonic()
        red = {**common, "plant.model": "reduced", "bridge.command": "actuators"}
        records["percell"] = percell_records(a.base, cells, recid, kappa, reference / zeta0 if zeta0 > 0 else 0.0,
                                             {**red, "plant.roll_law": "timevarying"}, a.out, a)
        timing["percell_s"] = time.monotonic() - t0
        t0 = time.monotonic()
        records["functions"] = roll_map.run_model(
            "functions", a.base, cells, {**red, "plant.roll_law": "heading",
                                         "plant.heading_file": os.path.abspath(os.path.join(a.out, "heading_roll.toml"))},
            a.out, a)
        timing["functions_s"] = time.monotonic() - t0
    if not a.keep_logs:
        for r in rec6 + (recid if recid is not rec6 else []) + [decay]:
            if r.get("log") and os.path.exists(r["log"]):
                os.remove(r["log"])

    rows = []
    for m, recs in records.items():
        for c, rec in zip(cells, recs):
            steady, peak = roll_map.steady_roll(rec)
            u, psi = c["ship.speed"], c["ship.heading_deg"]
            row = {"model": m, "speed_mps": u, "heading_deg": psi, "omega_e": roll_model.encounter_frequency(eff, u, psi),
                   "steady_roll_deg": steady, "max_roll_deg": peak, "status": rec["status"],
                   "error": (rec.get("error") or "").splitlines()[-1] if rec["status"] != "ok" else ""}
            for k in ("plant.k44", "plant.k_phi_t", "plant.alpha_phi", "plant.k_phi3", "plant.direct_roll_moment",
                      "plant.direct_roll_phase"):
                row[k] = (rec.get("params") or {}).get(k)
            rows.append(row)
    roll_map.write_rows(os.path.join(a.out, "map.csv"), rows)
    panels = []
    for m in records:
        x, y, v = roll_map.grid_of([r for r in rows if r["model"] == m], "heading_deg", "speed_mps", "steady_roll_deg")
        panels.append({"title": TITLES[m], "x": x, "y": y, "v": v,
                       "status": roll_map.status_grid([r for r in rows if r["model"] == m], "heading_deg", "speed_mps"),
                       "skipped_label": "not run: non-physical fitted κ"})
    roll_map.plot_maps(os.path.join(a.out, "fig5_5-5_7.png"), panels, "ψ (°)", "u (m/s)",
                       f"Maximum steady roll angle (last 100 s of {a.duration:g} s), ζ0 = {zeta0:g} m, "
                       f"λ = {roll_model.get(eff, 'waves.length'):g} m; ψ = 0 head seas, 90° beam seas")
    timing["total_s"] = time.monotonic() - t_wall
    roll_map.write_json(os.path.join(a.out, "map.json"), {
        "figures": "Breu (2013) Figures 5.5-5.7", "base": os.path.abspath(a.base), "speeds_mps": speeds,
        "headings_deg": headings, "zeta0_m": zeta0, "duration_s": a.duration, "identification_error": ident_error,
        "initial_roll_deg": a.initial_roll, "restoring": a.restoring, "ident_roll_deg": a.ident_roll,
        "ident_duration_s": a.ident_duration,
        "kappa1": kappa["restoring"]["kappa1"] if kappa else None,
        "kappa4": kappa["restoring"]["kappa4"] if kappa else None,
        "definition": "maximum steady roll = max |roll| over the last 100 s of the run (summary final_roll_amplitude_deg)",
        "wall_time": timing, "failed": sum(r["status"] == "failed" for r in rows),
        "skipped": sum(r["status"] == "skipped" for r in rows),
        "rows": [{k: roll_map.nan_to_none(v) for k, v in r.items()} for r in rows]})
    if ident_error:
        print(f"stability_map_heading: no 1-DOF maps: {ident_error}", file=sys.stderr)
    rc = roll_map.report("stability_map_heading", rows, timing["total_s"], a.out,
                         lambda r: f"u={r['speed_mps']:g} psi={r['heading_deg']:g}")
    return 1 if ident_error else rc

if __name__ == "__main__":
    sys.exit(main())
