"""tools/sweep.py: Dask LocalCluster = local pool, resume, a failing cell.

Run by ctest (tests/tools/CMakeLists.txt) with DETUNE_BIN, DETUNE_TEST_OUT set;
by hand: DETUNE_BIN=build/bin/detune .venv/bin/python tests/tools/test_sweep.py
"""
import json
import os
import shutil
import sys
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from detune_tools import sweep

DETUNE = os.environ.get("DETUNE_BIN", os.path.join(REPO, "build", "bin", "detune"))
OUT = os.environ.get("DETUNE_TEST_OUT", os.path.join(REPO, "build", "test-out", "tools", "test_sweep"))
BASE = os.path.join(REPO, "sil", "scenarios", "ch6-s1.toml")
# Reduced plant (the ch6-s1 ship), 60 s, no detuning: ~0.05 s of CPU per cell.
SETS = {"run.duration": 60, "bridge.detuning": "none"}
# Summary fields that depend on the machine, not on the simulation.
VOLATILE = {"wall_time_s", "log_file"}


def fresh_dir(name):
    path = os.path.join(OUT, name)
    shutil.rmtree(path, ignore_errors=True)
    return path


def physics(record):
    return {k: v for k, v in record["summary"].items() if k not in VOLATILE}


class SweepTest(unittest.TestCase):
    def test_dask_local_cluster_gives_the_pools_results(self):
        from distributed import LocalCluster

        grid = {"ship.speed": [6.0, 7.0]}
        pool = sweep.run_sweep(BASE, grid, fresh_dir("pool"), sets=SETS, detune=DETUNE, jobs=2, progress=False)
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
            dask = sweep.run_sweep(BASE, grid, fresh_dir("dask"), sets=SETS, detune=DETUNE,
                                   scheduler=cluster.scheduler_address, progress=False)
        self.assertEqual([r["status"] for r in pool + dask], ["ok"] * 4, [r.get("error") for r in pool + dask])
        self.assertEqual([r["params"] for r in pool], [r["params"] for r in dask])
        for p, d in zip(pool, dask):
            # Identical inputs give byte-identical runs (lockstep, seeded noise), so every
            # simulated number of the summary is equal, not merely close.
            self.assertEqual(physics(p), physics(d))
        # The two cells differ (the sweep did vary the speed): ratio (omega_0 + k_w u)/omega_phi,
        # k_w = 2 pi / 281 m, omega_phi = 0.32797 rad/s -> 0.0682 per m/s, to 4 digits of the summary.
        self.assertAlmostEqual(pool[1]["summary"]["initial_freq_ratio"] - pool[0]["summary"]["initial_freq_ratio"],
                               (2 * 3.141592653589793 / 281.0) / 0.32797, places=3)

    def test_resume_skips_finished_cells(self):
        out = fresh_dir("resume")
        first = sweep.run_sweep(BASE, {"ship.speed": [5.0, 6.0, 7.0]}, out, sets=SETS, detune=DETUNE, progress=False)
        self.assertEqual(sum(r["status"] == "ok" for r in first), 3)
        ran = []
        second = sweep.run_sweep(BASE, {"ship.speed": [5.0, 6.0, 7.0, 8.0]}, out, sets=SETS, detune=DETUNE,
                                 progress=False, on_result=ran.append)
        self.assertEqual(len(ran), 1)                                   # only the new cell ran
        self.assertEqual(ran[0]["params"], {"ship.speed": 8.0})
        self.assertEqual(sum(r["resumed"] for r in second), 3)          # the three finished ones were read back
        with open(os.path.join(out, sweep.RESULTS)) as f:
            self.assertEqual(len([line for line in f if line.strip()]), 4)  # one line per cell run, none twice
        for a, b in zip(first, second):
            self.assertEqual(physics(a), physics(b))
        # A different shared override is a different sweep: refused, not mixed in.
        with self.assertRaises(sweep.SweepError):
            sweep.run_sweep(BASE, {"ship.speed": [5.0]}, out, sets={**SETS, "run.duration": 30},
                            detune=DETUNE, progress=False)

    def test_failing_cell_is_reported_and_the_others_finish(self):
        out = fresh_dir("failing")
        # Each value passes the schema alone; together they break a rule between two keys, which
        # only the cell that combines them can find.
        cells = [{"ship.speed": 6.0}, {"ship.speed": 6.5, "report.mse_start": 50.0, "report.mse_end": 40.0},
                 {"ship.speed": 7.0}]
        recs = sweep.run_sweep(BASE, cells, out, sets=SETS, detune=DETUNE, jobs=2, progress=False)
        self.assertEqual([r["status"] for r in recs], ["ok", "failed", "ok"])
        self.assertIn("'report.mse_start' = 50 s is after 'report.mse_end' = 40 s", recs[1]["error"])  # detune's own
        self.assertEqual(recs[1]["returncode"], 2)
        self.assertEqual(recs[0]["summary"]["duration_s"], 60)
        # The failure is in the results file too, so a resume runs it again (and only it).
        with open(os.path.join(out, sweep.RESULTS)) as f:
            stored = [json.loads(line) for line in f if line.strip()]
        self.assertEqual(sorted(r["status"] for r in stored), ["failed", "ok", "ok"])
        ran = []
        sweep.run_sweep(BASE, cells, out, sets=SETS, detune=DETUNE, progress=False, on_result=ran.append)
        self.assertEqual([r["params"] for r in ran], [cells[1]])

    def test_mistyped_key_fails_before_any_cell_naming_it(self):
        out = fresh_dir("mistyped")
        with self.assertRaises(sweep.SweepError) as e:
            sweep.run_sweep(BASE, {"ship.speed": [6.0, 7.0], "ship.heding_deg": [0, 10]}, out, sets=SETS,
                            detune=DETUNE, progress=False)
        self.assertEqual(str(e.exception),
                         "grid ship.heding_deg=0 is refused, no cell run: --set ship.heding_deg=0: unknown key "
                         "'ship.heding_deg' (known keys there: ship.speed, ship.heading_deg, ship.initial_roll_deg)")
        self.assertFalse(os.path.exists(os.path.join(out, "cells")))
        self.assertFalse(os.path.exists(os.path.join(out, sweep.RESULTS)))

    def test_out_of_range_value_fails_before_any_cell(self):
        out = fresh_dir("range")
        rc = sweep.main([BASE, "--detune", DETUNE, "--grid", "ship.speed=6,40", "--set", "run.duration=60",
                         "--out", out])
        self.assertEqual(rc, 2)
        self.assertFalse(os.path.exists(os.path.join(out, "cells")))
        with self.assertRaises(sweep.SweepError) as e:
            sweep.run_sweep(BASE, {"ship.speed": [6.0, 40.0]}, out, sets=SETS, detune=DETUNE, progress=False)
        self.assertEqual(str(e.exception), "grid ship.speed=40.0 is refused, no cell run: --set ship.speed=40.0: "
                                           "'ship.speed' = 40.0 is out of range [0, 15] m/s")
        with self.assertRaises(sweep.SweepError) as e:
            sweep.run_sweep(BASE, {"ship.speed": [6.0]}, out, sets={**SETS, "run.duration": -1}, detune=DETUNE,
                            progress=False)
        self.assertEqual(str(e.exception), "the shared overrides are refused, no cell run: --set run.duration=-1: "
                                           "'run.duration' = -1.0 is out of range (0, 1e+06] s")

    def test_cli_grid_and_csv(self):
        out = fresh_dir("cli")
        rc = sweep.main([BASE, "--detune", DETUNE, "--grid", "ship.speed=6:7:3", "--set", "run.duration=60",
                         "--set", "bridge.detuning=none", "--out", out])
        self.assertEqual(rc, 0)
        with open(os.path.join(out, "results.csv")) as f:
            lines = f.read().splitlines()
        self.assertEqual(len(lines), 1 + 3)                  # header + 6.0, 6.5, 7.0
        self.assertTrue(lines[0].startswith("ship.speed,status,"))


if __name__ == "__main__":
    if not os.access(DETUNE, os.X_OK):
        print(f"SKIP: no detune binary at {DETUNE}")
        sys.exit(77)
    unittest.main()
