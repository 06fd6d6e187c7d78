"""tools/ship_hydrodynamics.py on a ship with closed forms: a floating sphere, half immersed.

A sphere rotating about its centre displaces no water, so its roll, pitch and yaw added inertias
vanish, and the body origin the tool rotates about is the centre here (mid-length, on the
waterline): A44 = A55 = A66 = 0 up to the panels' error. With no added inertia the roll
frequency the tool iterates to is sqrt(g GM / kxx^2) exactly. The written file must be a ship
the plant reads (`detune ship`), and the tool must refuse to overwrite [hydrodynamics] without
--force.
"""
import math
import os
import re
import struct
import subprocess
import sys
import tempfile
import tomllib
import unittest

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("DETUNE_BUILD", os.path.join(REPO, "build"))
DETUNE = os.environ.get("DETUNE_BIN", os.path.join(BUILD, "bin", "detune"))
PYTHON = os.path.join(REPO, ".venv", "bin", "python")
A = 5.0  # sphere radius [m]


def sphere_stl(path, n_lat=12, n_lon=24):
    """Binary STL of a sphere of radius A, keel at z = 0, outward facets."""
    def point(i, j):
        if i in (0, n_lat):  # a pole: one vertex (sin(pi) is 1.2e-16, not 0)
            return np.array([0.0, 0.0, 2 * A if i == 0 else 0.0])
        th, ph = math.pi * i / n_lat, 2 * math.pi * (j % n_lon) / n_lon  # the seam: the same vertex
        return np.array([A * math.sin(th) * math.cos(ph), A * math.sin(th) * math.sin(ph), A + A * math.cos(th)])
    tris = []
    for i in range(n_lat):
        for j in range(n_lon):
            p00, p01, p10, p11 = point(i, j), point(i, j + 1), point(i + 1, j), point(i + 1, j + 1)
            if i < n_lat - 1:  # at the bottom pole p10 = p11
                tris.append((p00, p10, p11))
            if i > 0:  # at the top pole p00 = p01
                tris.append((p00, p11, p01))
    with open(path, "wb") as f:
        f.write(b"sphere".ljust(80, b" ") + struct.pack("<I", len(tris)))
        for t in tris:
            n = np.cross(t[1] - t[0], t[2] - t[0])
            n = n / np.linalg.norm(n)
            f.write(struct.pack("<3f", *n) + b"".join(struct.pack("<3f", *v) for v in t) + b"\0\0")


class SphereShip(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = os.environ.get("DETUNE_TEST_OUT") or tempfile.mkdtemp()
        os.makedirs(cls.dir, exist_ok=True)
        sphere_stl(os.path.join(cls.dir, "sphere.stl"))
        cls.ship = os.path.join(cls.dir, "sphere.toml")
        with open(cls.ship, "w") as f:
            # GM 0.5 m; radii 2 m about the CG; the origin at the centre (mid-length, waterline).
            f.write('[hull]\nmesh = "sphere.stl"\n[loading]\ndraught_m = 5.0\ngm_t_m = 0.5\n'
                    "kxx_m = 2.0\nkyy_m = 2.0\nkzz_m = 2.0\n[damping]\nroll_zeta = 0.05\n")
        env = dict(os.environ, DETUNE_BIN=DETUNE)
        cls.tool = subprocess.run([PYTHON, "-m", "detune_tools.ship_hydrodynamics", cls.ship], capture_output=True,
                                 text=True, env=env, cwd=REPO)
        with open(cls.ship) as f:
            cls.text = f.read()

    def test_written_and_read_by_the_plant(self):
        self.assertEqual(self.tool.returncode, 0, self.tool.stdout + self.tool.stderr)
        p = subprocess.run([DETUNE, "ship", self.ship], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn('"has_hydrodynamics": true', p.stdout)

    def test_rotational_added_inertia_of_a_sphere_vanishes(self):
        h = tomllib.loads(self.text)["hydrodynamics"]
        a = np.array(h["added_mass"])
        self.assertTrue(np.allclose(a, a.T, rtol=0, atol=0))  # symmetrised
        rho = 1025.0
        # Against rho a^5 (the scale of a rotational added inertia, 3.2e6 kg m^2): the panels'
        # faceting (12 x 24) leaves a few 1e-3 of it; heave added mass is O(rho a^3) = 1.3e5 kg.
        for i in (3, 4, 5):
            self.assertLess(abs(a[i, i]), 0.01 * rho * A ** 5, f"A{i + 1}{i + 1} = {a[i, i]:.4g}")
        self.assertGreater(a[2, 2], 0.3 * rho * 2 / 3 * math.pi * A ** 3)

    def test_roll_frequency_is_the_closed_form(self):
        omega = float(re.search(r"omega_phi = ([0-9.]+) rad/s", tomllib.loads(self.text)["hydrodynamics"]["source"])[1])
        # sqrt(k44 / J44) with k44 = m g GM, J44 = m kxx^2 (the origin is the CG's height: J44 about
        # the origin adds m z_G^2, z_G = 5 - KG = GM - BM + ... computed by detune ship).
        p = subprocess.run([DETUNE, "ship", self.ship], capture_output=True, text=True)
        import json
        ship = json.loads(p.stdout)
        expected = math.sqrt(ship["mass_kg"] * 9.81 * ship["gm_t_m"] / ship["inertia_kgm2"][0][0])
        self.assertAlmostEqual(omega, expected, delta=0.01 * expected)

    def test_refuses_to_overwrite_without_force(self):
        p = subprocess.run([PYTHON, "-m", "detune_tools.ship_hydrodynamics", self.ship], capture_output=True,
                           text=True, env=dict(os.environ, DETUNE_BIN=DETUNE), cwd=REPO)
        self.assertEqual(p.returncode, 1)
        self.assertEqual(p.stderr.strip(), f"ship_hydrodynamics: {self.ship} already has [hydrodynamics]: --force "
                                           "replaces it")


if __name__ == "__main__":
    if not os.access(DETUNE, os.X_OK):
        print(f"FAIL: no detune binary at {DETUNE} (build it: make build)")
        sys.exit(1)
    unittest.main()
