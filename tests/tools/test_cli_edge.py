"""The user's edge of the `detune` command line (issue 13): `detune --version` from git
describe at build time, `detune keys PREFIX`, and reals printed as the shortest text that
reads back to the same double (the effective scenario, RUN_CONFIG); the golden log recorded
with that text replays, and so does a log recorded with the former 17-digit text.

by hand: DETUNE_BIN=build/bin/detune DETUNE_BUILD=build .venv/bin/python tests/tools/test_cli_edge.py
"""
import lzma
import os
import re
import subprocess
import tempfile
import tomllib
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("DETUNE_BUILD", os.path.join(REPO, "build"))
DETUNE = os.environ.get("DETUNE_BIN", os.path.join(BUILD, "bin", "detune"))
GOLDEN_TOML = os.path.join(REPO, "tests", "data", "golden.toml")


def detune(*args):
    return subprocess.run([DETUNE, *args], capture_output=True, text=True, cwd=REPO)


def significant_digits(text: str) -> str:
    """The mantissa's digits without sign, point, exponent, leading or trailing zeros."""
    mantissa = re.split(r"[eE]", text)[0].lstrip("+-").replace(".", "")
    return mantissa.strip("0") or "0"


class Version(unittest.TestCase):
    def test_version_is_the_git_describe_of_the_build(self):
        header = os.path.join(BUILD, "sil", "generated", "detune_version.hpp")
        with open(header) as f:
            describe = re.search(r'#define DETUNE_VERSION "([^"]*)"', f.read()).group(1)
        p = detune("--version")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stdout, f"detune {describe}\n")
        # git describe --always: [TAG-N-g]HASH[-dirty]; the hash names a commit of this repository.
        m = re.fullmatch(r"(?:.+-\d+-g)?([0-9a-f]{7,40})(-dirty)?", describe)
        self.assertIsNotNone(m, describe)
        git = subprocess.run(["git", "-C", REPO, "cat-file", "-t", m.group(1)], capture_output=True, text=True)
        self.assertEqual(git.stdout, "commit\n", git.stderr)

    def test_sources_without_git_history_say_so(self):
        with tempfile.TemporaryDirectory() as copy:
            header = os.path.join(copy, "detune_version.hpp")
            p = subprocess.run(["cmake", f"-DSOURCE_DIR={copy}", f"-DOUTPUT={header}", "-P",
                                os.path.join(REPO, "sil", "cli", "version.cmake")], capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(header) as f:
                self.assertIn('#define DETUNE_VERSION "unknown (built without git history)"\n', f.read())


class Keys(unittest.TestCase):
    def test_prefix_keeps_exactly_the_rows_of_its_keys(self):
        full = detune("keys").stdout.splitlines()
        p = detune("keys", "sensors.gyro")
        self.assertEqual(p.returncode, 0, p.stderr)
        rows = p.stdout.splitlines()
        self.assertEqual(rows[:2], full[:2])  # the table's header
        expected = [r for r in full[2:] if r.startswith("| `sensors.gyro")]
        self.assertGreater(len(expected), 0)
        self.assertEqual(rows[2:], expected)

    def test_prefix_of_no_key_is_refused_naming_it(self):
        p = detune("keys", "sensor.")
        self.assertEqual(p.returncode, 1)
        self.assertEqual(p.stdout, "")
        sections = sorted({r.split("`")[1].split(".")[0] for r in detune("keys").stdout.splitlines()[2:]})
        self.assertEqual(p.stderr, "detune: error: keys 'sensor.': no scenario key starts with it (sections: "
                                   + ", ".join(sections) + ")\n")


class ShortestNumbers(unittest.TestCase):
    def test_effective_scenario_prints_the_shortest_round_trip(self):
        p = detune("scenario", GOLDEN_TOML)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("\n[plant]\n", p.stdout)
        self.assertRegex(p.stdout, r"\ndt = 0\.05\n")
        values = tomllib.loads(p.stdout)
        checked = 0
        for line in p.stdout.splitlines():
            m = re.fullmatch(r"(\w+) = ([-+0-9.eE]+|[-+]?inf|nan)", line)
            if not m or not re.search(r"[.eE]", m.group(2)):
                continue  # integers, strings, booleans, tables
            text = m.group(2)
            value = float(text)
            # Python's repr is the shortest round-trip too: the same significant digits.
            self.assertEqual(significant_digits(text), significant_digits(repr(value)), line)
            checked += 1
        self.assertGreater(checked, 50)
        self.assertEqual(values["plant"]["dt"], 0.05)

    def test_golden_log_replays_bit_for_bit(self):
        p = detune("replay", "tests/data/golden.lcmlog", "--compare")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("identical: ", p.stdout)
        with open(os.path.join(REPO, "tests", "data", "golden.lcmlog"), "rb") as f:
            log = f.read()
        # Its RUN_CONFIG (plant's and bridge's) was recorded with the shortest text.
        self.assertEqual(log.count(b"\ndt = 0.05\n"), 2)
        self.assertEqual(log.count(b"0.050000000000000003"), 0)

    def test_log_with_17_digit_reals_still_replays(self):
        # tests/data/golden-17-digits.lcmlog.xz is the golden log of commit bbe68a9, recorded
        # before numbers were printed as their shortest text (xz: 1.0 MB -> 0.27 MB).
        with lzma.open(os.path.join(REPO, "tests", "data", "golden-17-digits.lcmlog.xz")) as f:
            recorded = f.read()
        out = os.environ.get("DETUNE_TEST_OUT", tempfile.mkdtemp())
        os.makedirs(out, exist_ok=True)
        old = os.path.join(out, "golden-17-digits.lcmlog")
        with open(old, "wb") as f:
            f.write(recorded)
        self.assertIn(b"dt = 0.050000000000000003", recorded)
        p = detune("replay", old, "--compare")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("identical: ", p.stdout)

if __name__ == "__main__":
    unittest.main()
