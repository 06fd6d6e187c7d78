"""Identification of the 1-DOF roll models (tools/identify.py) and the model comparison of
Figures 4.1/4.3 (tools/compare_models.py) on the ch4 6-DOF runs; the heading law's parameter
file through the reduced plant; the Chapter 5 fits on synthetic data.

The two 6-DOF runs (ch4-constant-speed, ch4-speed-ramp, 1000 s each, ~3 s of CPU each) are made
once for the whole file and shared by the assertions. The detune binary comes from DETUNE_BIN,
the generated LCM Python types from DETUNE_BUILD (ctest sets both; else build/).
"""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import tempfile
import unittest
from concurrent.futures import ThreadPoolExecutor

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from detune_tools import compare_models
from detune_tools import identify
from detune_tools import roll_model
from detune_tools import sweep

BUILD = os.environ.get("DETUNE_BUILD") or os.path.join(REPO, "build")
DETUNE = os.environ.get("DETUNE_BIN") or os.path.join(BUILD, "bin", "detune")
SCENARIOS = os.path.join(REPO, "sil", "scenarios")


def sim(scenario: str, cell_dir: str, **sets) -> str:
    """One detune sim of the scenario (tools/sweep.run_cell) into cell_dir; returns its log."""
    rec = sweep.run_cell(DETUNE, os.path.join(SCENARIOS, scenario), {}, sets, cell_dir, keep_log=True)
    if rec["status"] != "ok":
        raise RuntimeError(f"{scenario} {sets}: {rec['error']}")
    return rec["log"]


class Chapter4(unittest.TestCase):
    """On the Table 4.1 / 4.2 runs of the 6-DOF DTC ship."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="detune-identify-")
        d = cls.tmp.name
        with ThreadPoolExecutor(max_workers=2) as pool:  # the two 6-DOF runs at the same time
            const = pool.submit(sim, "ch4-constant-speed.toml", os.path.join(d, "const"))
            ramp = pool.submit(sim, "ch4-speed-ramp.toml", os.path.join(d, "ramp"))
            cls.const_log, cls.ramp_log = const.result(), ramp.result()
        cls.const = identify.read_truth(cls.const_log, BUILD)
        cls.ramp = identify.read_truth(cls.ramp_log, BUILD)
        cls.ident = identify.identify(cls.const_log, truth=cls.const)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_fit_and_intervals(self):
        for model in ("timevarying", "mathieu"):
            r = self.ident[model]
            with self.subTest(model=model):
                # k4 of the 6-DOF ship holds more than (4.12) (heave/pitch not in steady state at
                # the start, higher-order restoring): measured 3.5 % of rms(k4); 6 % allows for
                # another hull preparation or step size without hiding a broken fit (a wrong
                # phase gives > 30 %).
                self.assertLess(r["residual_rel"], 0.06)
                for name in ("k44", "k_phi_t", "alpha_phi", "k_phi3"):
                    lo, hi = r[name + "_ci95"]
                    self.assertLess(lo, r[name])
                    self.assertGreater(hi, r[name])
                # 20 000 samples: the (optimistic, white-noise) 95 % half-widths are 0.3 % (k44),
                # 0.5 % (k_phi_t), 1.4 % (k_phi3, set by the few large-roll samples) of the value;
                # 3 % catches an ill-conditioned fit (e.g. a roll too small to see k_phi3).
                for name in ("k44", "k_phi_t", "k_phi3"):
                    lo, hi = r[name + "_ci95"]
                    self.assertLess((hi - lo) / 2, 0.03 * abs(r[name]), msg=name)
                # Mean restoring in waves against the calm-water rho g nabla GM_T = 1.3963e9 N m
                # (docs/hull.md): the wave changes the mean righting arm by tens of percent
                # (measured +13 %), not by a factor.
                self.assertGreater(r["k44"], 1.3963e9)
                self.assertLess(r["k44"], 1.3 * 1.3963e9)
        # At constant speed both phases are the same up to the filter's start-up, so both
        # fits agree (thesis, Table 4.1: within 0.7 %; measured here 1.0-1.7 %).
        tv, ma = self.ident["timevarying"], self.ident["mathieu"]
        for name in ("k44", "k_phi_t", "k_phi3"):
            self.assertAlmostEqual(ma[name] / tv[name], 1.0, delta=0.03, msg=name)

    def test_identified_parameters_reproduce_the_6dof_amplitude(self):
        """(4.10) with the identified s, run by the reduced plant (plant.roll_law = timevarying)
        at the speed that gives the 6-DOF run's mean omega_e: steady amplitude (mean |peak| after
        400 s, compare_models.steady_amplitude) within 15 %. Measured: 34.0 deg against 32.8 deg."""
        s = self.ident["timevarying"]
        eff = roll_model.effective_scenario(DETUNE, os.path.join(SCENARIOS, "ch4-constant-speed.toml"))
        speed = roll_model.speed_for_encounter(eff, self.ident["run"]["mean_omega_e"])  # (4.1) inverted
        log = sim("ch4-constant-speed.toml", os.path.join(self.tmp.name, "reduced"), **{
            "plant.model": "reduced", "bridge.command": "actuators", "plant.roll_law": "timevarying",
            "plant.k44": s["k44"], "plant.k_phi_t": s["k_phi_t"], "plant.alpha_phi": s["alpha_phi"],
            "plant.k_phi3": s["k_phi3"], "plant.m44": self.const.cfg("plant.m44"), "plant.d44": self.const.cfg("plant.d44"),
            "ship.speed": speed})
        red = identify.read_truth(log, BUILD)
        # the reduced ship really ran at that omega_e (its own speed loop holds the set-point)
        self.assertAlmostEqual(np.mean(red.omega_e[red.t > 200]), self.ident["run"]["mean_omega_e"], delta=0.002)
        a6 = compare_models.steady_amplitude(self.const.t, self.const.phi, 400.0)
        a1 = compare_models.steady_amplitude(red.t, red.phi, 400.0)
        self.assertGreater(math.degrees(a6), 20.0)  # the 6-DOF ship is in parametric roll (~33 deg)
        self.assertLess(abs(a1 / a6 - 1.0), 0.15, msg=f"6-DOF {math.degrees(a6):.2f} deg, 1-DOF {math.degrees(a1):.2f} deg")

    def test_committed_heading_functions_reproduce_the_6dof_amplitude(self):
        """data/heading_roll/dtc281.toml ((5.6)-(5.9) identified by identify.py --kappa
        --run-sweep on this hull) in the heading law (5.1) at the Table 4.1 speed in head seas:
        steady amplitude within 15 % of the 6-DOF run's (the thesis, Section 5.2.1: the 1-DOF
        models slightly overestimate). Both from the scenario's 0.5 deg: with kappa1 = 1.542e9
        fitted in the waves (seaway_kappa) omega_e/omega_phi = 2.09 here, inside the band; with
        the calm-water kappa1 of (5.3), 1.366e9, it was 2.22, above the band's upper edge, and
        from 0.5 deg the (5.1) ship did not roll up at all (docs/choices.md). The amplitude here is
        compare_models.steady_amplitude, the mean |peak| after 400 s (not the summary's max |phi|
        over the last 100 s). Measured: 32.3 deg against the 6-DOF ship's 32.8 deg (the last-100-s
        maxima: 32.3 and 33.0 deg)."""
        log = sim("ch4-constant-speed.toml", os.path.join(self.tmp.name, "heading"), **{
            "plant.model": "reduced", "bridge.command": "actuators", "plant.roll_law": "heading",
            "plant.heading_file": os.path.join(REPO, "data", "heading_roll", "dtc281.toml"),
            "ship.speed": self.ident["run"]["mean_speed"]})
        red = identify.read_truth(log, BUILD)
        a6 = compare_models.steady_amplitude(self.const.t, self.const.phi, 400.0)
        a1 = compare_models.steady_amplitude(red.t, red.phi, 400.0)
        self.assertLess(abs(a1 / a6 - 1.0), 0.15, msg=f"6-DOF {math.degrees(a6):.2f} deg, (5.1) {math.degrees(a1):.2f} deg")

    def test_ramp_phase_timevarying_tracks_mathieu_drifts(self):
        """Table 4.2 ramp: after the ramp (700-950 s) the time-varying model's roll is in phase
        with the 6-DOF roll, the Mathieu model's is not (Figure 4.3)."""
        r = compare_models.compare(self.ramp_log, self.ident, "ramp", truth=self.ramp)
        tv, ma = r["phase_error"]["timevarying"], r["phase_error"]["mathieu"]
        # Measured 0.07 rad against 1.39 rad. 0.3 rad (17 deg) is a model that tracks the roll;
        # the Mathieu excitation omega_e,f t ends 2.9 rad off the true phase, so its roll (at
        # half the frequency) is ~1.45 rad off; > 0.8 rad is unmistakably out of phase.
        self.assertLess(tv["mean_abs_rad"], 0.3)
        self.assertGreater(ma["mean_abs_rad"], 0.8)
        self.assertGreater(ma["mean_abs_rad"], 5.0 * tv["mean_abs_rad"])
        # both still roll parametrically (the phase is that of a roll, not of noise)
        self.assertGreater(tv["amplitude_ratio"], 0.8)
        self.assertGreater(ma["amplitude_ratio"], 0.8)

    def test_constant_speed_both_models_in_phase(self):
        r = compare_models.compare(self.const_log, self.ident, "constant", truth=self.const)
        # Figure 4.1: at constant speed the two models behave almost identically (measured
        # 0.04 rad both, amplitudes +3.5 %).
        for model in ("timevarying", "mathieu"):
            self.assertLess(r["phase_error"][model]["mean_abs_rad"], 0.3, msg=model)
            self.assertAlmostEqual(r["steady_amplitude_deg"][model] / r["steady_amplitude_deg"]["6dof"], 1.0,
                                   delta=0.15, msg=model)

    def test_cli_writes_identified_json(self):
        out = os.path.join(self.tmp.name, "cli")
        p = subprocess.run([sys.executable, "-m", "detune_tools.identify", self.const_log,
                            "--out", out, "--build", BUILD], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(out, "identified.json")) as f:
            j = json.load(f)
        for model in ("timevarying", "mathieu"):
            for name in ("k44", "k_phi_t", "alpha_phi", "k_phi3"):
                self.assertEqual(j[model][name], self.ident[model][name])  # same computation, same bits
                self.assertEqual(len(j[model][name + "_ci95"]), 2)
            self.assertIn("residual_rms", j[model])


class HeadingLawFile(unittest.TestCase):
    """The parameter file identify.py writes, loaded by the reduced plant (plant.roll_law =
    heading, plant.heading_file): with constant functions kappa2 = k_phi_t, kappa3 = alpha_phi,
    kappa5 = 0 it is the timevarying law, so the two logs' roll agree."""

    def test_constant_functions_equal_timevarying(self):
        with tempfile.TemporaryDirectory(prefix="detune-heading-") as d:
            const = lambda v: {"coefficients": [v, 0.0, math.pi / 2]}  # v sin(0 psi + pi/2) = v
            res = {"hydrostatic": {"kappa1": 1.7533e9, "kappa4": 2.2627e9},
                   "restoring": {"kappa1": 1.7533e9, "kappa4": 2.2627e9, "source": "calm"},
                   "functions": {"kappa2": const(7.1373e8), "kappa3": const(0.2741), "kappa5": const(0.0),
                                 "kappa6": const(0.0)},
                   "reference_wave_amplitude": 2.5, "psi_min": 0.0, "psi_max": math.pi / 2,
                   "decay_log": "none", "cells": []}
            path = os.path.join(d, "heading_roll.toml")
            with open(path, "w") as f:
                f.write(identify.heading_toml(res, 1.63e10, 2.48e8))
            common = {"run.duration": 600, "ship.heading_deg": 10, "bridge.detuning": "none"}
            logs = [sim("ch6-s1.toml", os.path.join(d, "h"), **{"plant.roll_law": "heading", "plant.heading_file": path},
                        **common),
                    sim("ch6-s1.toml", os.path.join(d, "t"), **{"plant.roll_law": "timevarying"}, **common)]
            h, t = (identify.read_truth(x, BUILD) for x in logs)
            self.assertGreater(np.max(np.abs(t.phi)), math.radians(5.0))  # it rolls parametrically
            # Same expression up to the order of the floating-point operations: 1e-9 rad over 600 s.
            self.assertLess(np.max(np.abs(h.phi - t.phi)), 1e-9)

    def test_bad_file_is_refused_with_its_name(self):
        with tempfile.TemporaryDirectory(prefix="detune-heading-") as d:
            path = os.path.join(d, "bad.toml")
            with open(path, "w") as f:
                f.write("[heading_roll]\nkappa1 = 1.0e9\n")
            p = subprocess.run([DETUNE, "sim", os.path.join(SCENARIOS, "ch6-s1.toml"), "--set", "run.transport=memq",
                                "--set", "plant.roll_law=heading", "--set", f"plant.heading_file={path}",
                                "--log", os.path.join(d, "x.lcmlog")], capture_output=True, text=True)
            self.assertNotEqual(p.returncode, 0)
            self.assertIn("bad.toml", p.stderr)
            self.assertIn("kappa4", p.stderr)


class Chapter5Fits(unittest.TestCase):
    """(5.3), (5.5) and (5.6)-(5.9) recover known coefficients from synthetic data."""

    def setUp(self):
        rng = np.random.default_rng(5)
        self.t = np.arange(0.0, 600.0, 0.05)
        self.theta = 0.62 * self.t + 0.3 * np.sin(0.01 * self.t)
        self.phi = 0.3 * np.exp(-self.t / 300) * np.cos(0.31 * self.t) + 0.01 * rng.standard_normal(self.t.size)

    def test_hydrostatic(self):
        k4 = 1.5e9 * self.phi + 1.9e9 * self.phi ** 3
        r = identify.hydrostatic_kappa(self.phi, k4)
        self.assertAlmostEqual(r["kappa1"] / 1.5e9, 1.0, delta=1e-9)  # exact data: rounding only
        self.assertAlmostEqual(r["kappa4"] / 1.9e9, 1.0, delta=1e-9)

    def test_hydrodynamic(self):
        k1, k4c = 1.5e9, 1.9e9
        for k2, k3, k5, k6 in ((7e8, 2.2, 1e8, 0.9), (3e8, -1.0, 2.5e8, -2.5)):
            y = ((k1 + k2 * np.cos(self.theta + k3)) * self.phi + k4c * self.phi ** 3
                 - k5 * np.sin(self.theta + k6))  # (5.4)
            r = identify.hydrodynamic_kappa(self.phi, y, self.theta, k1, k4c)
            self.assertAlmostEqual(r["kappa2"] / k2, 1.0, delta=1e-8)
            self.assertAlmostEqual(r["kappa5"] / k5, 1.0, delta=1e-8)
            self.assertAlmostEqual(math.remainder(r["kappa3"] - k3, 2 * math.pi), 0.0, delta=1e-8)
            self.assertAlmostEqual(math.remainder(r["kappa6"] - k6, 2 * math.pi), 0.0, delta=1e-8)

    def test_seaway_restoring(self):
        """seaway_kappa: kappa1, kappa4 common to several runs, each with its own kappa2, kappa3,
        kappa5, kappa6 (5.4), are recovered exactly from noise-free data."""
        k1, k4c = 1.54e9, 2.03e9
        runs = []
        for k2, k3, k5, k6, w in ((7e8, 2.2, 0.0, 0.0, 0.62), (6e8, 1.8, 7e7, 2.5, 0.55), (5.5e8, 1.9, 1.1e8, -3.1, 0.47)):
            theta = w * self.t
            k4 = ((k1 + k2 * np.cos(theta + k3)) * self.phi + k4c * self.phi ** 3
                  - k5 * np.sin(theta + k6))  # (5.4)
            runs.append((self.phi, k4, theta))
        r = identify.seaway_kappa(runs)
        self.assertEqual(r["runs"], 3)
        self.assertAlmostEqual(r["kappa1"] / k1, 1.0, delta=1e-9)  # exact data: rounding only
        self.assertAlmostEqual(r["kappa4"] / k4c, 1.0, delta=1e-8)
        self.assertLess(r["residual_rel"], 1e-8)
        with self.assertRaisesRegex(ValueError, "do not roll"):
            identify.seaway_kappa([(np.zeros_like(self.t), np.zeros_like(self.t), self.theta)])

    def test_heading_function(self):
        psi = np.radians(np.arange(0.0, 90.1, 5.0))
        truth = [2.0e8, 1.0, 0.2, 5.0e7, 3.0, 1.0]
        r = identify.fit_heading_function(psi, identify.sum_of_sines(psi, truth), 2)
        # The rates 1 and 3 are on the start grid, so the fit finds this exact function: its
        # residual is rounding (the sum of sines is not unique, so compare values, not coefficients).
        self.assertLess(r["residual_rel"], 1e-8)

    def test_zero_roll_is_refused(self):
        with self.assertRaisesRegex(ValueError, "roll is zero"):
            identify.fit_spring(np.zeros_like(self.t), np.zeros_like(self.t), self.theta)
        with self.assertRaisesRegex(ValueError, "does not roll"):
            identify.hydrostatic_kappa(np.zeros_like(self.t), np.zeros_like(self.t))

    def test_kappa_figures_and_table(self):
        """write_kappa_figures: one CSV row per run with the values it was given, and the PNG."""
        cells = []
        for u in (0.0, 5.0):
            for deg in (0.0, 45.0, 90.0):
                psi = math.radians(deg)
                cells.append({"u": u, "psi": psi, "psi_deg": deg, "kappa2": 5e8 + 1e7 * u, "kappa3": 2.0,
                              "kappa3_unwrapped": 2.0, "kappa5": 1e8 * math.sin(psi), "kappa6": 1.0 + psi,
                              "kappa6_unwrapped": 1.0 + psi, "kappa6_used": deg > 0, "residual_rel": 0.1,
                              "max_abs_roll_deg": 5.0, "mean_speed": u})
        const = {"coefficients": [1.0, 0.0, math.pi / 2]}
        res = {"cells": cells, "psi_min": 0.0, "psi_max": math.pi / 2,
               "functions": {k: const for k in ("kappa2", "kappa3", "kappa5", "kappa6")}}
        with tempfile.TemporaryDirectory(prefix="detune-kappa-") as d:
            identify.write_kappa_figures(res, d)
            rows = np.loadtxt(os.path.join(d, "kappa_cells.csv"), delimiter=",", skiprows=1)
            self.assertEqual(rows.shape, (6, 9))
            self.assertEqual(rows[4, 0], 5.0)                    # u of the 5th run
            self.assertAlmostEqual(rows[4, 4], 1e8 * math.sin(math.radians(45.0)), delta=1e-3)  # its kappa5
            self.assertGreater(os.path.getsize(os.path.join(d, "kappa_functions.png")), 10000)

    def test_fit_spring_recovers_s(self):
        s = [1.58e9, 7.7e8, 2.21, 1.8e9]
        k4 = (s[0] + s[1] * np.cos(self.theta + s[2])) * self.phi + s[3] * self.phi ** 3
        r = identify.fit_spring(self.phi, k4, self.theta)
        for name, v in zip(("k44", "k_phi_t", "alpha_phi", "k_phi3"), s):
            self.assertAlmostEqual(r[name] / v, 1.0, delta=1e-9, msg=name)


if __name__ == "__main__":
    unittest.main()
