"""The heading roll law (5.1) with the committed functions (5.6)-(5.9), data/heading_roll/dtc281.toml,
against the 6-DOF ship at a few (u, psi) cells of Figures 5.5/5.7, where Section 5.2.1 says what the
maps show: parametric roll at small headings and high speeds, direct roll near beam seas, nothing
much elsewhere.

Both models run as tools/stability_map_heading.py runs them (base ch4-constant-speed: the Table 4.1
wave, zeta0 = 2.5 m, lambda = 281 m; no detuning; both from the map's 0.5 deg initial roll) for
600 s, and the maximum steady roll is max |phi| over the last 100 s (summary
final_roll_amplitude_deg). 600 s instead of the map's 1000 s keeps the test under 30 s: the 6-DOF
ship reaches its parametric limit cycle by ~400 s from 0.5 deg at 8 m/s, and a direct roll is
steady after ~5 roll-decay time constants 2 m44/d44 = 131 s.

Run by ctest (tests/tools/CMakeLists.txt); by hand:
DETUNE_BIN=build/bin/detune .venv/bin/python tests/tools/test_heading_map.py
"""
import os
import sys
import tempfile
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from detune_tools import roll_map
from detune_tools import sweep

DETUNE = os.environ.get("DETUNE_BIN", os.path.join(REPO, "build", "bin", "detune"))
BASE = os.path.join(REPO, "sil", "scenarios", "ch4-constant-speed.toml")
HEADING_FILE = os.path.join(REPO, "data", "heading_roll", "dtc281.toml")
DURATION = 600.0  # s
INITIAL_ROLL_DEG = 0.5  # the map's (tools/stability_map_heading.py --initial-roll)

# (u [m/s], psi [deg], 0 = head seas): the thesis' regions, and two cells where (5.1) with the
# calm-water kappa1 of (5.3) rolled parametrically while the 6-DOF ship does not (the full map
# of that identification: 9.2 deg at 3 m/s in head seas, 18.5 deg at 7 m/s, 70 deg; the 6-DOF
# ship 0.4 and 1.9 deg).
HEAD_FAST = (8.0, 0.0)
BEAM = (6.0, 90.0)
OUTSIDE = ((3.0, 0.0), (7.0, 70.0))


def cell(model: str, u: float, psi: float) -> dict:
    """The overrides of one run."""
    sets = {"ship.speed": u, "ship.heading_deg": psi}
    if model == "6dof":
        sets["plant.model"] = "6dof"
    else:  # as the map's Figure 5.7 runs
        sets.update({"plant.model": "reduced", "bridge.command": "actuators", "plant.roll_law": "heading",
                     "plant.heading_file": HEADING_FILE})
    return sets


class HeadingMapAgreement(unittest.TestCase):
    """Maximum steady roll [deg] of the 6-DOF ship and of (5.1) at the cells above."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="detune-heading-map-")
        keys = [(model, u, psi) for model in ("6dof", "heading") for u, psi in (HEAD_FAST, BEAM, *OUTSIDE)]
        # two runs at a time (the 6-DOF: ~2-6 s of CPU each)
        recs = sweep.run_sweep(BASE, [cell(*k) for k in keys], cls.tmp.name, detune=DETUNE, jobs=2, progress=False,
                               sets={"run.duration": DURATION, "bridge.detuning": "none",
                                     "ship.initial_roll_deg": INITIAL_ROLL_DEG})
        failed = [r.get("error") for r in recs if r["status"] != "ok"]
        if failed:
            raise RuntimeError(f"{len(failed)} runs failed, first: {failed[0]}")
        cls.roll = {k: roll_map.steady_roll(r)[0] for k, r in zip(keys, recs)}

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def both(self, cell):
        return self.roll[("6dof", *cell)], self.roll[("heading", *cell)]

    def test_parametric_roll_in_head_seas_at_high_speed(self):
        six, one = self.both(HEAD_FAST)
        msg = f"6-DOF {six:.1f} deg, (5.1) {one:.1f} deg"
        # omega_e/omega_phi = 2.1: both in parametric resonance, from 0.5 deg to tens of degrees
        # (full map, 1000 s: 33.5 and 33.1 deg; with the calm-water kappa1 (5.1) stayed at 0.0).
        self.assertGreater(six, 15.0, msg)
        self.assertGreater(one, 15.0, msg)
        # Section 5.2.1: the 1-DOF model "slightly overestimates"; its limit cycle is set by kappa4,
        # identified to a few % -> the steady amplitude within 20 % of the 6-DOF ship's.
        self.assertLess(abs(one / six - 1.0), 0.20, msg)

    def test_direct_roll_in_beam_seas(self):
        six, one = self.both(BEAM)
        msg = f"6-DOF {six:.1f} deg, (5.1) {one:.1f} deg"
        # omega_e = omega_0 = 0.47 rad/s = 1.52 omega_phi: no parametric roll; the
        # direct moment kappa5 gives a few degrees (map: 2.7 and 3.5 deg at every speed). At least
        # 1 deg shows the moment is there (the 0.5 deg start has decayed by 600 s), at most 5 deg
        # that nothing resonates.
        for v in (six, one):
            self.assertGreater(v, 1.0, msg)
            self.assertLess(v, 5.0, msg)
        # (5.1) at most 1.5 deg above the 6-DOF ship (measured +0.8 deg: kappa5 is fitted to the whole
        # moment, the 6-DOF ship's roll damping at the wave frequency is not all d44).
        self.assertLess(abs(one - six), 1.5, msg)

    def test_no_parametric_roll_outside_the_band(self):
        for cell in OUTSIDE:
            six, one = self.both(cell)
            with self.subTest(u=cell[0], psi=cell[1]):
                # omega_e/omega_phi = 1.74 (3 m/s, head seas) and 1.70 (7 m/s, 70 deg), omega_phi =
                # sqrt(kappa1 / m44) = 0.308 rad/s: below the band, whose lower edge is at ~1.8 at
                # this zeta0 (4 m/s head seas, 1.81: 5.5 deg 6-DOF, 9.6 deg (5.1) on the map): at
                # most the direct roll (< 2.5 deg at these headings on the map) for both; 5 deg is
                # far below any parametric limit cycle here (> 15 deg once the band is entered).
                self.assertLess(six, 5.0, f"6-DOF {six:.1f} deg")
                self.assertLess(one, 5.0, f"(5.1) {one:.1f} deg")


if __name__ == "__main__":
    if not os.access(DETUNE, os.X_OK):
        print(f"FAIL: no detune binary at {DETUNE} (build it: make build)")
        sys.exit(1)
    unittest.main()
