"""The righting arm of `detune hydrostatics` against an independent computation with trimesh
(PyPI): the default hull, loaded, heeled 0-60 deg.

Independent: trimesh cuts the hull mesh at the water plane (slice_faces_plane), the submerged
solid's volume and centroid follow from the wet surface (see submerged()), and scipy's fsolve
finds the heave
and trim at which that volume equals the displacement and the centroid lies under G (the
same equilibrium, none of Detune's code). Both integrate the same polyhedron exactly, so they
agree to the equilibrium tolerances (Detune's 1e-9 of the volume, about 1e-8 m of heave;
fsolve's xtol 1e-12) and the report's 10 significant digits (5e-10 m at GZ = 3 m): measured,
within 1e-9 m over 0-60 deg; asserted, 1e-7 m.
"""
import json
import math
import os
import subprocess
import sys
import unittest

import numpy as np
from scipy.optimize import fsolve

try:
    import trimesh
except ImportError:  # pragma: no cover
    sys.exit("trimesh is missing from the venv: run tools/setup.sh (tools/requirements.txt)")

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("DETUNE_BUILD", os.path.join(REPO, "build"))
DETUNE = os.environ.get("DETUNE_BIN", os.path.join(BUILD, "bin", "detune"))
HULL = os.path.join(REPO, "data", "hulls", "dtc281.stl")
RHO = 1025.0
MASS = 7.7358e7          # kg, Section 3.2.1
CG = (140.5, 0.0, 12.1)  # m, mesh file frame (x fwd from the AP, y port, z up from the keel)


def rotation(heel, trim):
    """Body (x fwd, y stbd, z down) to earth (NED): R = Ry(trim) Rx(heel), heel + stbd down."""
    ch, sh, ct, st = math.cos(heel), math.sin(heel), math.cos(trim), math.sin(trim)
    rx = np.array([[1, 0, 0], [0, ch, -sh], [0, sh, ch]])
    ry = np.array([[ct, 0, st], [0, 1, 0], [-st, 0, ct]])
    return ry @ rx


def to_body(points):
    """File frame (z up, y port) to body axes (z down, y starboard), same origin."""
    return points * np.array([1.0, -1.0, -1.0])


class GzAgainstTrimesh(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not os.path.exists(HULL):
            raise AssertionError(f"{HULL} is missing: tools/setup.sh prepares it (tools/prepare_hull.py)")
        p = subprocess.run([DETUNE, "hydrostatics", HULL, "--mass", str(MASS), "--cg", ",".join(map(str, CG)),
                            "--heel-step", "10"], capture_output=True, text=True)
        if p.returncode != 0:
            raise AssertionError(p.stderr)
        cls.report = json.loads(p.stdout)
        cls.hull = trimesh.load(HULL)
        cls.body = to_body(np.asarray(cls.hull.vertices, dtype=float))
        cls.cg_body = to_body(np.array(CG, dtype=float))

    def submerged(self, heel, trim, heave):
        """Volume and centroid (earth frame, origin above the body origin) of the wet part.

        trimesh cuts the hull's faces at the plane (slice_faces_plane; no cap, whose polygon
        code would need shapely and networkx);
        the volume integrals are taken over the wet surface alone by the divergence theorem
        with fields that vanish on z = 0, V = int z n_z dA and V r_i = int r_i z n_z dA
        (z down, n outward), so the missing cap adds nothing. z is linear and r_i z quadratic
        on a flat triangle: the centroid and edge-midpoint rules are exact.
        """
        earth = self.body @ rotation(heel, trim).T + np.array([0.0, 0.0, heave])
        vertices, faces = trimesh.intersections.slice_faces_plane(
            earth, self.hull.faces, plane_normal=[0.0, 0.0, 1.0], plane_origin=[0.0, 0.0, 0.0])[:2]  # z >= 0
        tri = vertices[faces]                                 # (n, 3, 3)
        n_area = 0.5 * np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])  # outward normal x area
        volume = np.sum(tri[:, :, 2].mean(axis=1) * n_area[:, 2])
        mid = (tri + np.roll(tri, -1, axis=1)) / 2.0          # edge midpoints
        moments = np.einsum("tki,tk,t->i", mid, mid[:, :, 2], n_area[:, 2]) / 3.0
        return volume, moments / volume

    def gz(self, heel):
        g = lambda trim: rotation(heel, trim) @ self.cg_body  # G relative to the body origin

        def residual(x):
            heave, trim = x
            volume, b = self.submerged(heel, trim, heave)
            return [volume / (MASS / RHO) - 1.0, (b[0] - g(trim)[0]) / 100.0]

        heave, trim = fsolve(residual, [11.0, 0.0], xtol=1e-12)
        volume, b = self.submerged(heel, trim, heave)
        self.assertAlmostEqual(volume / (MASS / RHO), 1.0, delta=1e-9)
        return b[1] - g(trim)[1]

    def test_gz_curve_agrees_with_trimesh(self):
        curve = self.report["gz_curve"]
        self.assertEqual([c["heel_deg"] for c in curve], [0, 10, 20, 30, 40, 50, 60])
        for c in curve:
            with self.subTest(heel_deg=c["heel_deg"]):
                self.assertAlmostEqual(c["gz_m"], self.gz(math.radians(c["heel_deg"])), delta=1e-7)

    def test_displacement_and_km(self):
        r = self.report
        self.assertAlmostEqual(r["displacement_t"], MASS / 1000.0, delta=1e-6 * MASS / 1000.0)
        # KM = KG + GM, the keel being the mesh's lowest point at z = 0: KM is measured along the
        # body's vertical, KG + GM along the earth's, which the equilibrium's trim (0.38 deg)
        # tilts by theta: they differ by O(KM theta^2 / 2) = 3e-4 m.
        theta = math.radians(r["trim_deg"])
        self.assertAlmostEqual(r["km_t_m"], CG[2] + r["gm_t_m"], delta=r["km_t_m"] * theta ** 2 / 2 * 1.5)


if __name__ == "__main__":
    if not os.access(DETUNE, os.X_OK):
        print(f"FAIL: no detune binary at {DETUNE} (build it: make build)")
        sys.exit(1)
    unittest.main()
