"""tools/mathieu_regions.py: Theorem 6.1 boundaries and the (6.25) amplitude against the 1-DOF plant.

Run by ctest (tests/tools/CMakeLists.txt); by hand:
DETUNE_BIN=build/bin/detune .venv/bin/python tests/tools/test_mathieu_regions.py
"""
import math
import os
import shutil
import sys
import unittest

import numpy as np
from scipy.integrate import solve_ivp

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from detune_tools import mathieu_regions as mr
from detune_tools import roll_model

DETUNE = os.environ.get("DETUNE_BIN", os.path.join(REPO, "build", "bin", "detune"))
OUT = os.environ.get("DETUNE_TEST_OUT", os.path.join(REPO, "build", "test-out", "tools", "test_mathieu_regions"))
BASE = os.path.join(REPO, "sil", "scenarios", "ch6-s1.toml")  # Table 6.1 ship, zeta0 = 2.5 m


def floquet_growth(p, omega_e):
    """Largest Floquet exponent [1/s] of the linearised (6.13) at omega_e (monodromy over one period)."""
    T = 2 * math.pi / omega_e
    kt = p["k_phi_t_zeta"]

    def f(t, y):
        x, v, x2, v2 = y
        k = (p["k44"] + kt * math.cos(omega_e * t)) / p["m44"]
        c = p["d44"] / p["m44"]
        return [v, -c * v - k * x, v2, -c * v2 - k * x2]

    sol = solve_ivp(f, (0, T), [1, 0, 0, 1], rtol=1e-11, atol=1e-13)
    M = sol.y[:, -1].reshape(2, 2).T
    return max(math.log(abs(m)) for m in np.linalg.eigvals(M)) / T


class TheoremTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.eff = roll_model.effective_scenario(DETUNE, BASE, {"bridge.detuning": "none"})
        cls.p = roll_model.reduced_roll_params(cls.eff)

    def test_boundaries_match_the_projects_ramp_value(self):
        low, high = mr.boundaries(self.p)
        # docs/choices.md (and the Chapter 6 ramps' end point, tests/sil/run_test.cpp): the first-order
        # boundary (6.14) for the Table 6.1 coefficients is 0.5823 rad/s, ratio 1.775; quoted to 4
        # digits, so half a unit of the last digit.
        self.assertAlmostEqual(low, 0.5823, delta=0.5e-4)
        self.assertAlmostEqual(low / self.p["omega_phi"], 1.775, delta=0.5e-3)
        # (6.14)/(6.15) are the two roots of 2 sigma = -/+ sqrt(1 - 4 gamma^2): check both identities.
        for w, sign in ((low, -1.0), (high, +1.0)):
            d = mr.dimensionless(w, self.p, self.p["k_phi_t_zeta"])
            self.assertAlmostEqual(2 * d["sigma"], sign * math.sqrt(1 - 4 * d["gamma"] ** 2), places=9)
        # The upper boundary (6.15): 0.7152 rad/s, ratio 2.181 (the region 1.775-2.181 of the
        # maps' tests, tests/tools/test_maps.py); half a unit of the last digit, as for low.
        self.assertAlmostEqual(high, 0.7152, delta=0.5e-4)
        self.assertAlmostEqual(high / self.p["omega_phi"], 2.181, delta=0.5e-3)
        # The exact boundaries (Floquet exponent zero) lie within O(iota) of the first-order ones:
        # docs/choices.md puts the exact lower one at about 0.588 rad/s. Relative distance < iota
        # (= 2 k_phi_t / (m44 omega_e^2) = 0.26 here), and the sign of the Floquet exponent flips
        # across the exact boundary, which sits on the resonant side of (6.14).
        iota = mr.dimensionless(low, self.p, self.p["k_phi_t_zeta"])["iota"]
        self.assertLess(floquet_growth(self.p, low), 0.0)
        self.assertLess(floquet_growth(self.p, 0.588 - 0.002), 0.0)
        self.assertGreater(floquet_growth(self.p, 0.588 + 0.002), 0.0)
        self.assertLess(abs(0.588 - low) / low, iota)

    def test_no_region_without_waves_or_with_strong_damping(self):
        self.assertIsNone(mr.boundaries(self.p, k_phi_t=0.0))                   # calm water: k_phi_t = 0
        strong = dict(self.p, d44=1.01 * self.p["k_phi_t_zeta"] / (2 * self.p["omega_phi"]))  # 2 gamma > 1
        self.assertIsNone(mr.boundaries(strong))
        # The region widens with the wave amplitude (k_phi_t is proportional to zeta0).
        small = mr.boundaries(self.p, 0.5 * self.p["k_phi_t_zeta"])
        big = mr.boundaries(self.p)
        self.assertLess(big[0], small[0])
        self.assertGreater(big[1], small[1])

    def test_steady_amplitude_against_the_1dof_plant(self):
        out = os.path.join(OUT, "sim")
        shutil.rmtree(out, ignore_errors=True)
        low, high = mr.boundaries(self.p)
        rl, rh = low / self.p["omega_phi"], high / self.p["omega_phi"]
        # Inside R_II, below (6.14) and above (6.15) (Region III) from a small and a large initial roll.
        ratios = [rl - 0.01, 1.95, 2.05, rh + 0.07]
        rows = mr.simulate_steady(BASE, {}, self.eff, ratios, [0.5, 45.0], out, DETUNE, jobs=2, duration=1500.0)
        self.assertEqual([r["status"] for r in rows], ["ok"] * 8, [r["error"] for r in rows])
        got = {(round(r["ratio"], 3), r["initial_roll_deg"]): r["steady_roll_deg"] for r in rows}

        def at(ratio, phi0):
            return got[(round(ratio, 3), phi0)]

        # R_I: the origin is globally attractive. d44/(2 m44) = 0.0076 1/s; 0.5 deg or 45 deg
        # decays below 0.05 deg in 1400 s even just below the edge (the Floquet exponent there is
        # smaller in size than the damping's, hence the loose bound).
        self.assertLess(at(rl - 0.01, 0.5), 0.05)
        self.assertLess(at(rl - 0.01, 45.0), 0.05)
        for ratio in (1.95, 2.05):
            a_plus, _ = mr.steady_amplitude(ratio * self.p["omega_phi"], self.p)
            iota = mr.dimensionless(ratio * self.p["omega_phi"], self.p, self.p["k_phi_t_zeta"])["iota"]
            for phi0 in (0.5, 45.0):
                sim = at(ratio, phi0)
                # R_II: one attracting limit cycle whatever the start; (6.25) is the first-order
                # (multiple scales) amplitude, its neglected terms are O(iota) relative (iota = 0.19-0.21 here).
                self.assertLess(abs(math.radians(sim) - a_plus) / a_plus, iota, (ratio, phi0, sim))
        # R_III: origin locally stable (small start dies out), large start goes to the upper branch.
        r3 = rh + 0.07
        a_plus, a_minus = mr.steady_amplitude(r3 * self.p["omega_phi"], self.p)
        # 45 deg starts above the unstable cycle: (6.25) puts it at a_minus = 17.0 deg here (a_plus 40.3 deg).
        self.assertLess(math.degrees(a_minus), 45.0)
        self.assertLess(at(r3, 0.5), 0.05)
        iota = mr.dimensionless(r3 * self.p["omega_phi"], self.p, self.p["k_phi_t_zeta"])["iota"]
        self.assertLess(abs(math.radians(at(r3, 45.0)) - a_plus) / a_plus, iota)

    def test_cli_writes_figures_and_numbers(self):
        out = os.path.join(OUT, "cli")
        shutil.rmtree(out, ignore_errors=True)
        rc = mr.main(["--detune", DETUNE, "--out", out, "--no-sim", "--amplitudes", "0:6:4"])
        self.assertEqual(rc, 0)
        for name in ("theorem61.json", "regions_zeta0.csv", "theorem61_amplitude.csv", "theorem61_amplitude.png"):
            self.assertGreater(os.path.getsize(os.path.join(out, name)), 100, name)
        with open(os.path.join(out, "regions_zeta0.csv")) as f:
            rows = f.read().splitlines()
        self.assertEqual(len(rows), 1 + 4)
        self.assertIn("nan", rows[1])                                    # zeta0 = 0: no region


if __name__ == "__main__":
    if not os.access(DETUNE, os.X_OK):
        print(f"SKIP: no detune binary at {DETUNE}")
        sys.exit(77)
    unittest.main()
