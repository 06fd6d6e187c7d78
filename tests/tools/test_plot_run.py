"""tools/plot_run.py labels a run from its own configuration (RUN_CONFIG): the law and how it
activates, "uncontrolled", a what-if's differing keys; the activation marker, the resonance
band, the title with sea state and omega_phi; the EKF only when it ran; --format png|pdf|svg.

by hand: DETUNE_BIN=build/bin/detune DETUNE_BUILD=build .venv/bin/python tests/tools/test_plot_run.py
"""
import os
import shutil
import subprocess
import sys
import unittest

from detune_tools import plot_run

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("DETUNE_BUILD", os.path.join(REPO, "build"))
DETUNE = os.environ.get("DETUNE_BIN", os.path.join(BUILD, "bin", "detune"))
OUT = os.environ.get("DETUNE_TEST_OUT", os.path.join(BUILD, "test-out", "tools", "test_plot_run"))
GOLDEN = "tests/data/golden.toml"  # ramp detuning activated at t = 30 s, regular waves 2.5 m / 281 m
RAMP = "ramp detuning (Ch. 6), active at t = 30 s"
BAND = "resonance band $2\\omega_\\phi \\pm 0.25\\,\\omega_\\phi$"  # bridge.return.ratio_margin = 0.25
SEA = "regular waves, amplitude 2.5 m, length 281 m, bridge $\\omega_\\phi$ = 0.32797 rad/s"


def sim(name, *sets):
    log = os.path.join(OUT, f"{name}.lcmlog")
    args = [DETUNE, "sim", GOLDEN, "--log", log, "--summary", os.path.join(OUT, f"{name}.json")]
    for s in sets:
        args += ["--set", s]
    p = subprocess.run(args, cwd=REPO, capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    return log


def effective(*sets):
    args = [DETUNE, "scenario", GOLDEN] + [a for s in sets for a in ("--set", s)]
    return subprocess.run(args, cwd=REPO, capture_output=True, text=True, check=True).stdout


class PlotLabels(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        shutil.rmtree(OUT, ignore_errors=True)
        os.makedirs(OUT)
        cls.controlled = sim("controlled")
        cls.uncontrolled = sim("uncontrolled", "bridge.detuning=none")

    def test_controlled_run_compared_with_the_uncontrolled(self):
        figs = plot_run.figures(self.controlled, BUILD, self.uncontrolled)
        roll = plot_run.texts(figs["roll"])
        self.assertEqual(roll["titles"], [f"Roll and frequency ratio, golden: {RAMP}\n{SEA}"])
        self.assertEqual(roll["legends"], [RAMP, "uncontrolled", "activation, t = 30 s",
                                           BAND, f"{RAMP} (actual)", f"{RAMP} (desired)", "uncontrolled"])
        run = plot_run.texts(figs["run"])
        self.assertEqual(run["legends"][:2], ["roll $\\phi$", "activation, t = 30 s"])
        # golden.toml: estimate_source = known, observer.ekf.run = when_used: the EKF did not run;
        # the signal-based observer runs every cycle (its estimate moves).
        bridge = plot_run.texts(figs["bridge"])
        self.assertEqual(bridge["legends"], [BAND, "$\\omega_e$ (true)", "signal-based (Ch. 9)",
                                             "used by the detuning law (known)", "activation, t = 30 s"])

    def test_uncontrolled_run_has_no_activation_nor_desired_ratio(self):
        figs = plot_run.figures(self.uncontrolled, BUILD)
        roll = plot_run.texts(figs["roll"])
        self.assertEqual(roll["titles"], [f"Roll and frequency ratio, golden: uncontrolled\n{SEA}"])
        self.assertEqual(roll["legends"], ["uncontrolled", BAND, "uncontrolled (actual)"])
        self.assertEqual(plot_run.texts(figs["bridge"])["legends"],
                         [BAND, "$\\omega_e$ (true)", "signal-based (Ch. 9)"])

    def test_what_if_is_labelled_with_the_keys_it_changed(self):
        # A replay what-if: the bridge ran another configuration than the plant recorded.
        config = plot_run.RunConfig({1: effective(), 7: effective("bridge.detuning=es", "bridge.activate_time=20")})
        self.assertEqual(config.label(), "extremum seeking (Sec. 7.4), active at t = 20 s "
                                         "[what-if: bridge.activate_time = 20.0, bridge.detuning = es]")
        self.assertEqual(plot_run.RunConfig({1: effective(), 7: effective()}).label(), RAMP)

    def test_ekf_is_drawn_when_it_ran(self):
        log = sim("ekf", "observer.ekf.run=always", "run.duration=10")
        legends = plot_run.texts(plot_run.figures(log, BUILD)["bridge"])["legends"]
        self.assertEqual(legends[2:4], ["EKF (Ch. 8)", "EKF 99 % bound (8.25)"])

    def test_formats(self):
        for fmt, magic in (("svg", b"<?xml"), ("pdf", b"%PDF"), ("png", b"\x89PNG")):
            out = os.path.join(OUT, fmt)
            p = subprocess.run([sys.executable, "-m", "detune_tools.plot_run", self.uncontrolled, "--out", out,
                                "--build", BUILD, "--format", fmt], capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, p.stderr)
            for name in ("run", "roll", "bridge"):
                with open(os.path.join(out, f"{name}.{fmt}"), "rb") as f:
                    self.assertEqual(f.read(len(magic)), magic, f"{name}.{fmt}")


if __name__ == "__main__":
    unittest.main()
