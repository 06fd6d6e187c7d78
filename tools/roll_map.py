"""Maps of the maximum steady roll angle over two scenario variables (Figures 4.2, 5.5-5.7).

Maximum steady roll of a run = max |phi| over its last 100 s (summary.json's
final_roll_amplitude_deg), the runs lasting `run.duration` (1000 s by default in
the map tools). Why: the 6-DOF ship needs ~200 s before heave and pitch are
steady (Section 4.1.1) and its roll overshoots the limit cycle while it builds up
(ch4-constant-speed: 37 deg at most, 33 deg steady), so the maximum over the
whole run (the thesis' Figure 4.2 "maximum roll angle", kept in the CSV as
max_roll_deg) mixes the transient with the steady state; the thesis' Figures
5.5-5.7 plot the "maximum steady-state roll angle". 100 s holds at least four
parametric-roll periods (2 x 2 pi / omega_e = 19-26 s) and eight of directly
excited roll. Where the growth is slow (near the region's edges) a 1000-s run
may not have reached the limit cycle yet; the map shows what 1000 s gives.

This module runs a model over explicit cells through tools/sweep.py, turns the
records into rows, writes them (CSV) and plots one or more maps side by side.
"""
from __future__ import annotations

import csv
import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
from detune_tools import roll_model
from detune_tools import sweep

PLOT_CAP_DEG = 90.0  # the thesis limits its plots to 90 deg "for the sake of presentability"


def linspec(text: str) -> list[float]:
    """A:B:N -> N evenly spaced values (numpy.linspace), or V1,V2,... as listed."""
    if ":" in text:
        a, b, n = text.split(":")
        return [float(v) for v in np.linspace(float(a), float(b), int(n))]
    return [float(v) for v in text.split(",")]


def steady_roll(record: dict) -> tuple[float, float]:
    """(maximum steady roll, maximum roll over the whole run) [deg] of a sweep record; NaN if failed."""
    if record.get("status") != "ok":
        return float("nan"), float("nan")
    s = record["summary"]
    return float(s["final_roll_amplitude_deg"]), float(s["max_abs_roll_deg"])


def write_rows(path: str, rows: list[dict]) -> None:
    fields = []
    for r in rows:
        for k in r:
            if k not in fields:
                fields.append(k)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if v is None else v) for k, v in r.items()})


def write_json(path: str, obj) -> None:
    def default(o):
        if isinstance(o, (np.floating, np.integer)):
            return o.item()
        raise TypeError(type(o))

    with open(path, "w") as f:
        json.dump(obj, f, indent=2, default=default)
        f.write("\n")


def grid_of(rows: list[dict], xkey: str, ykey: str, vkey: str):
    """(xs, ys, values[y, x]) from rows holding xkey, ykey, vkey (missing cells NaN)."""
    xs = sorted({r[xkey] for r in rows})
    ys = sorted({r[ykey] for r in rows})
    v = np.full((len(ys), len(xs)), np.nan)
    for r in rows:
        val = r.get(vkey)
        if val is not None and val != "":
            v[ys.index(r[ykey]), xs.index(r[xkey])] = float(val)
    return np.array(xs), np.array(ys), v


def status_grid(rows: list[dict], xkey: str, ykey: str):
    """The rows' status ("ok", "failed", "skipped") on the grid of grid_of (missing cells "")."""
    xs = sorted({r[xkey] for r in rows})
    ys = sorted({r[ykey] for r in rows})
    g = np.full((len(ys), len(xs)), "", dtype=object)
    for r in rows:
        g[ys.index(r[ykey]), xs.index(r[xkey])] = r["status"]
    return g


def physical_1dof(sets: dict) -> str | None:
    """Why a 1-DOF coefficient set cannot run in the reduced plant, or None. (4.10)/(6.6) assume
    k44 > 0 and a hardening k_phi3 >= 0 (the schema's ranges); a fit can give a softening cubic
    where the 6-DOF ship rolls far, and (6.25) has no limit cycle then (alpha < 0)."""
    k44, k3 = sets.get("plant.k44"), sets.get("plant.k_phi3")
    if k44 is not None and not k44 > 0.0:
        return f"fitted k44 = {k44:.4g} N m/rad is not > 0"
    if k3 is not None and k3 < 0.0:
        return f"fitted k_phi3 = {k3:.4g} N m/rad^3 < 0 (softening): (4.10) needs k_phi3 >= 0"
    return None


def plot_maps(path: str, panels: list[dict], xlabel: str, ylabel: str, suptitle: str,
              secondary_x=None) -> None:
    """One filled-contour panel per entry {"title", "x", "y", "v"[y, x]}, shared colour scale
    0 ... min(90 deg, max). `secondary_x` = (label, forward, inverse) adds a top axis."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    vmax = max([np.nanmax(p["v"]) if np.any(np.isfinite(p["v"])) else 0.0 for p in panels] + [1.0])
    vmax = min(PLOT_CAP_DEG, 5.0 * math.ceil(vmax / 5.0))
    levels = np.linspace(0.0, vmax, int(vmax / 2.5) + 1 if vmax <= 45 else int(vmax / 5.0) + 1)
    fig, axes = plt.subplots(1, len(panels), figsize=(4.6 * len(panels) + 1.2, 4.2), squeeze=False)
    cs = None
    for ax, p in zip(axes[0], panels):
        v = np.minimum(p["v"], PLOT_CAP_DEG)
        x, y = p["x"], p["y"]
        if len(x) >= 2 and len(y) >= 2:
            cs = ax.contourf(x, y, np.ma.masked_invalid(v), levels=levels, cmap="viridis", extend="max")
            ax.contour(x, y, np.ma.masked_invalid(v), levels=levels[1::3], colors="k", linewidths=0.4)
        else:
            cs = ax.scatter(np.repeat(x[None, :], len(y), 0), np.repeat(y[:, None], len(x), 1), c=v,
                            vmin=0, vmax=vmax, cmap="viridis")
        status = p.get("status")
        skipped = (status == "skipped") if status is not None else np.zeros(p["v"].shape, bool)
        bad = ~np.isfinite(p["v"]) & ~skipped
        for mask, style, label in ((bad, "rx", "failed run"), (skipped, "wo", p.get("skipped_label", "not run"))):
            if np.any(mask):
                yy, xx = np.nonzero(mask)
                ax.plot(x[xx], y[yy], style, ms=4, mec="k", mew=0.5, label=label)
        if np.any(bad) or np.any(skipped):
            ax.legend(fontsize=7, loc="lower right")
        ax.plot(*np.meshgrid(x, y), "k.", ms=1.5, alpha=0.5)
        ax.set_title(p["title"], fontsize=10)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        if secondary_x:
            sec = ax.secondary_xaxis("top", functions=secondary_x[1:])
            sec.set_xlabel(secondary_x[0], fontsize=8)
    fig.colorbar(cs, ax=axes[0].tolist(), label="maximum steady roll angle (°)")
    fig.suptitle(suptitle, fontsize=10, y=1.06 if secondary_x else 1.0)
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)


def run_model(label: str, base: str, cells: list[dict], sets: dict, out_dir: str, opts) -> list[dict]:
    """Sweep one model over explicit cells; return the sweep records in cell order."""
    print(f"{label}: {len(cells)} cells", file=sys.stderr)
    return sweep.run_sweep(base, cells, os.path.join(out_dir, "sweeps", label), sets=sets, detune=opts.detune,
                           jobs=opts.jobs, scheduler=opts.scheduler, keep_logs=getattr(opts, "keep_logs", False),
                           timeout=opts.timeout)


def make_parser(doc: str, default_base: str, default_out: str, duration_default: float = 1000.0):
    """The map tools' command line: --base, --out, --keep-logs, --ident-start and the common options."""
    import argparse

    ap = argparse.ArgumentParser(description=doc.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=doc)
    ap.add_argument("--base", default=default_base, help=f"base scenario (default {os.path.basename(default_base)})")
    ap.add_argument("--out", default=default_out, help=f"output folder (default {default_out})")
    ap.add_argument("--keep-logs", action="store_true", help="keep every run's LCM log")
    ap.add_argument("--ident-start", type=float, default=0.0, help="start of the identification fit window [s]")
    add_common_args(ap, duration_default)
    return ap


def base_scenario(tool: str, detune: str, base: str) -> dict:
    """The effective base scenario (tools/roll_model.py), or exit 2 naming what went wrong."""
    from detune_tools import roll_model

    try:
        return roll_model.effective_scenario(detune, base)
    except RuntimeError as e:
        print(f"{tool}: {e}", file=sys.stderr)
        raise SystemExit(2) from None


def report(tool: str, rows: list[dict], total_s: float, out: str, where) -> int:
    """Print the outcome of a map (failed runs with `where(row)` naming the cell); exit status."""
    failed = [r for r in rows if r["status"] == "failed"]
    skipped = [r for r in rows if r["status"] == "skipped"]
    print(f"{tool}: {len(rows) - len(failed) - len(skipped)}/{len(rows)} runs ok, {len(skipped)} not run "
          f"(non-physical fitted coefficients, in map.csv), {len(failed)} failed, in {total_s:.0f} s; {out}")
    for r in failed:
        print(f"  FAILED {r['model']} {where(r)}: {r['error']}", file=sys.stderr)
    return 1 if failed else 0


def add_common_args(ap, duration_default: float = 1000.0) -> None:
    ap.add_argument("--detune", default=roll_model.default_detune(), help="detune binary (default build/bin/detune)")
    ap.add_argument("--jobs", type=int, default=2, help="local pool size (default 2)")
    ap.add_argument("--scheduler", help="Dask scheduler tcp://HOST:PORT (default: local pool)")
    ap.add_argument("--duration", type=float, default=duration_default, help="run.duration of every run [s]")
    ap.add_argument("--timeout", type=float, help="wall-clock limit per run [s]")
    ap.add_argument("--build", default=None, help="build dir with the generated LCM Python types (log reading)")


def nan_to_none(v):
    return None if isinstance(v, float) and math.isnan(v) else v
