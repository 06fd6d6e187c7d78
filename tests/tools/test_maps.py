"""Coarse stability maps (tools/stability_map_amplitude.py): they run and their numbers are physical.

Run by ctest (tests/tools/CMakeLists.txt); by hand:
DETUNE_BIN=build/bin/detune DETUNE_BUILD=build .venv/bin/python tests/tools/test_maps.py
"""
import csv
import math
import os
import shutil
import sys
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from detune_tools import mathieu_regions
from detune_tools import roll_model
from detune_tools import stability_map_amplitude as sma
from detune_tools import stability_map_heading as smh

DETUNE = os.environ.get("DETUNE_BIN", os.path.join(REPO, "build", "bin", "detune"))
BUILD = os.environ.get("DETUNE_BUILD", os.path.join(REPO, "build"))
OUT = os.environ.get("DETUNE_TEST_OUT", os.path.join(REPO, "build", "test-out", "tools", "test_maps"))
CH6 = os.path.join(REPO, "sil", "scenarios", "ch6-s1.toml")  # reduced plant, Table 6.1 ship


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def cell(rows, model, u, z):
    for r in rows:
        if r["model"] == model and float(r["speed_mps"]) == u and float(r["zeta0_m"]) == z:
            return r
    raise KeyError((model, u, z))


class HeadingMapPerCellTest(unittest.TestCase):
    def test_no_percell_run_survives(self):
        # A softening seaway fit (kappa4 < 0) is the same for every cell, so roll_map.physical_1dof
        # refuses every cell: the map gets "skipped" records and runs nothing (the base does not
        # exist, so a run would fail), and a cell without an identification is "failed".
        cells = [{"ship.speed": u, "ship.heading_deg": 0.0} for u in (4.0, 8.0, 6.0)]
        recid = [{"status": "ok", "log": "/x/a.lcmlog"}, {"status": "ok", "log": "/x/b.lcmlog"},
                 {"status": "failed", "error": "detune sim failed"}]
        kc = {"kappa2": 6e8, "kappa3": 0.3, "kappa5": 1e7, "kappa6": 0.2}
        kappa = {"restoring": {"kappa1": 1.7e9, "kappa4": -1.0e9},
                 "cells": [{"log": "/x/a.lcmlog", **kc}, {"log": "/x/b.lcmlog", **kc}]}
        recs = smh.percell_records(os.path.join(OUT, "no-such-base.toml"), cells, recid, kappa, 1.0, {},
                                   os.path.join(OUT, "percell-none"), None)
        self.assertEqual([r["status"] for r in recs], ["skipped", "skipped", "failed"])
        self.assertIn("k_phi3", recs[0]["error"])
        self.assertIn("detune sim failed", recs[2]["error"])


class CoarseMapTest(unittest.TestCase):
    def test_reduced_models_with_the_plants_coefficients(self):
        out = os.path.join(OUT, "reduced")
        shutil.rmtree(out, ignore_errors=True)
        duration = 600.0
        # u = 4 m/s: omega_e/omega_phi = 1.70, below Theorem 6.1's region (1.775-2.181);
        # u = 7 m/s: 1.905, inside it.
        rc = sma.main(["--base", CH6, "--detune", DETUNE, "--models", "timevarying,mathieu", "--plant-coefficients",
                       "--speeds", "4,7", "--amplitudes", "0,2.5", "--duration", str(duration), "--out", out])
        self.assertEqual(rc, 0)
        for name in ("map.csv", "map.json", "fig4_2.png"):
            self.assertGreater(os.path.getsize(os.path.join(out, name)), 100, name)
        rows = read(os.path.join(out, "map.csv"))
        self.assertEqual(len(rows), 2 * 4)
        eff = roll_model.effective_scenario(DETUNE, CH6)
        p = roll_model.reduced_roll_params(eff)
        zeta = p["d44"] / (2.0 * math.sqrt(p["k44"] * p["m44"]))     # damping ratio 0.023
        for m in ("timevarying", "mathieu"):
            for u in (4.0, 7.0):
                calm = cell(rows, m, u, 0.0)
                # Calm water: free decay from the initial 0.5 deg, so the maximum is the initial roll
                # (to the summary's 10 digits) and the last 100 s lie under the linear decay envelope
                # 0.5 exp(-zeta omega_phi (T - 100)) / sqrt(1 - zeta^2) (cubic term: 1e-4 of the linear at 0.5 deg).
                self.assertAlmostEqual(float(calm["max_roll_deg"]), 0.5, places=6)
                envelope = 0.5 * math.exp(-zeta * p["omega_phi"] * (duration - 100.0)) / math.sqrt(1 - zeta ** 2)
                self.assertLess(float(calm["steady_roll_deg"]), envelope)
            # Below the region the roll dies out in waves too (same envelope bound: the
            # parametric term only slows the decay there, so allow the envelope at 300 s).
            below = cell(rows, m, 4.0, 2.5)
            self.assertLess(float(below["steady_roll_deg"]), 0.5 * math.exp(-zeta * p["omega_phi"] * 300.0))
            # Inside the Theorem 6.1 region the roll grows to the limit cycle: (6.25) gives the
            # amplitude to O(iota) relative (iota = 0.22 at this omega_e).
            inside = cell(rows, m, 7.0, 2.5)
            we = roll_model.encounter_frequency(eff, 7.0)
            a_plus, _ = mathieu_regions.steady_amplitude(we, p)
            iota = mathieu_regions.dimensionless(we, p, p["k_phi_t_zeta"])["iota"]
            self.assertGreater(float(inside["steady_roll_deg"]), 10 * 0.5)
            self.assertLess(abs(math.radians(float(inside["steady_roll_deg"])) - a_plus) / a_plus, iota)
        # At constant speed omega_e is constant and (4.10) and (4.11) are the same equation
        # (Section 4.1.1), up to the phase the filter starts from: same limit cycle to 1 %.
        tv, ma = cell(rows, "timevarying", 7.0, 2.5), cell(rows, "mathieu", 7.0, 2.5)
        self.assertAlmostEqual(float(tv["steady_roll_deg"]) / float(ma["steady_roll_deg"]), 1.0, delta=0.01)

    def test_6dof_with_per_cell_identification(self):
        out = os.path.join(OUT, "6dof")
        shutil.rmtree(out, ignore_errors=True)
        # Two cells, 400 s (the 6-DOF ship costs ~1 s of CPU per 100 s): calm water and the ch4
        # resonance (8 m/s, 3 m: 34 deg steady at 600 s on the full map).
        rc = sma.main(["--detune", DETUNE, "--build", BUILD, "--speeds", "8", "--amplitudes", "0,3",
                       "--duration", "400", "--out", out])
        rows = read(os.path.join(out, "map.csv"))
        self.assertEqual(rc, 0, [r["error"] for r in rows if r["status"] != "ok"])
        calm6, wave6 = cell(rows, "6dof", 8.0, 0.0), cell(rows, "6dof", 8.0, 3.0)
        # Calm water: nothing excites the roll; it decays from 0.5 deg (maximum = the initial roll).
        self.assertAlmostEqual(float(calm6["max_roll_deg"]), 0.5, places=3)
        self.assertLess(float(calm6["steady_roll_deg"]), 0.5)
        # omega_e/omega_phi = 2.21 with zeta0 = 3 m: parametric roll builds up (> 10 x the initial roll).
        self.assertGreater(float(wave6["steady_roll_deg"]), 5.0)
        self.assertAlmostEqual(float(wave6["ratio"]), (0.46835 + 0.022360 * 8.0) / 0.2927, delta=1e-3)
        # The calm-water fit is the hydrostatic one: k_phi_t = 0 and k44 = the hull's
        # omega_phi^2 m44 = 0.2927^2 x 1.63e10 = 1.397e9 N m/rad (docs/hull.md), to 2 %.
        calm1 = cell(rows, "timevarying", 8.0, 0.0)
        self.assertEqual(float(calm1["plant.k_phi_t"]), 0.0)
        self.assertAlmostEqual(float(calm1["plant.k44"]) / (0.2927 ** 2 * 1.63e10), 1.0, delta=0.02)
        # Fed back its own coefficients the 1-DOF model rolls in the resonant cell as well.
        self.assertGreater(float(cell(rows, "timevarying", 8.0, 3.0)["steady_roll_deg"]), 5.0)


if __name__ == "__main__":
    if not os.access(DETUNE, os.X_OK):
        print(f"FAIL: no detune binary at {DETUNE} (build it: make build)")
        sys.exit(1)
    unittest.main()
