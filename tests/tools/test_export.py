"""`detune export` (tools/export.py) writes a log's channels as tables with SI units in the
column names; each format read back with its own reader (csv, pyarrow, the mcap package)
holds exactly the log's values. `python -m detune_tools.detune_log LOG` prints a per-channel
summary with counts and rates.

by hand: DETUNE_BIN=build/bin/detune DETUNE_BUILD=build .venv/bin/python tests/tools/test_export.py
"""
import csv
import json
import os
import shutil
import subprocess
import sys
import unittest

from detune_tools import detune_log, export

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("DETUNE_BUILD", os.path.join(REPO, "build"))
DETUNE = os.environ.get("DETUNE_BIN", os.path.join(BUILD, "bin", "detune"))
OUT = os.environ.get("DETUNE_TEST_OUT", os.path.join(BUILD, "test-out", "tools", "test_export"))
# 5 s of the golden scenario on memq: 101 plant steps (20 Hz) and 51 bridge cycles (10 Hz).
DURATION_S = 5.0


def expected_tables(run):
    """The log's values under the export's column names, straight from read_log."""
    tables = {}
    for channel, table in run.tables.items():
        columns = {"time_s": (table["utime"] / 1e6).tolist()}
        for field, index, name in export.COLUMNS[channel]:
            values = table[field] if index is None else table[field][:, index]
            columns[name] = values.tolist()
        tables[channel] = columns
    return tables


class Export(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        shutil.rmtree(OUT, ignore_errors=True)
        os.makedirs(OUT)
        cls.log = os.path.join(OUT, "run.lcmlog")
        p = subprocess.run([DETUNE, "sim", "tests/data/golden.toml", "--set", f"run.duration={DURATION_S}",
                            "--log", cls.log, "--summary", os.path.join(OUT, "summary.json")],
                           cwd=REPO, capture_output=True, text=True)
        assert p.returncode == 0, p.stdout + p.stderr
        cls.recorded = detune_log.read_log(cls.log, BUILD)
        cls.expected = expected_tables(cls.recorded)

    def export(self, fmt):
        out = os.path.join(OUT, fmt)
        p = subprocess.run([DETUNE, "export", self.log, "--format", fmt, "--out", out], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        return out

    def test_the_run_has_every_channel(self):
        self.assertEqual(sorted(self.expected), sorted(export.COLUMNS))
        self.assertEqual(len(self.expected["PLANT_TRUTH"]["time_s"]), 101)
        self.assertEqual(len(self.expected["BRIDGE_STATUS"]["time_s"]), 51)
        self.assertEqual(self.expected["SENSOR_MRU"]["time_s"][1], 0.05)

    def test_csv_reads_back_equal(self):
        out = self.export("csv")
        for channel, columns in self.expected.items():
            with open(os.path.join(out, f"{channel}.csv"), newline="") as f:
                rows = list(csv.reader(f))
            self.assertEqual(rows[0], list(columns), channel)
            read = {name: [float(r[i]) for r in rows[1:]] for i, name in enumerate(rows[0])}
            self.assertEqual(read, columns, channel)
        with open(os.path.join(out, "SENSOR_MRU.csv")) as f:
            self.assertEqual(f.readline(), "time_s,seq,roll_rad,pitch_rad,heave_m,roll_rate_radps,"
                                           "pitch_rate_radps,yaw_rate_radps\n")

    def test_parquet_reads_back_equal(self):
        import pyarrow.parquet as pq

        out = self.export("parquet")
        for channel, columns in self.expected.items():
            table = pq.read_table(os.path.join(out, f"{channel}.parquet"))
            self.assertEqual(table.column_names, list(columns), channel)
            read = {name: [float(v) for v in values] for name, values in table.to_pydict().items()}
            self.assertEqual(read, columns, channel)
        table = pq.read_table(os.path.join(out, "BRIDGE_STATUS.parquet"))
        self.assertEqual(str(table.schema.field("seq").type), "int64")
        self.assertEqual(str(table.schema.field("roll_amplitude_rad").type), "double")
        self.assertEqual(str(table.schema.field("aranovskii_parametric").type), "bool")
        metadata = table.schema.metadata
        self.assertEqual(metadata[b"detune.run_config.plant"].decode(), self.recorded.configs[1])
        self.assertEqual(metadata[b"detune.channel"], b"BRIDGE_STATUS")

    def test_mcap_reads_back_equal(self):
        from mcap.reader import make_reader

        out = self.export("mcap")
        read, encodings, last_time = {}, set(), -1
        with open(os.path.join(out, "run.mcap"), "rb") as f:
            reader = make_reader(f)
            for schema, channel, message in reader.iter_messages(log_time_order=False):
                encodings.add((schema.encoding, channel.message_encoding))
                self.assertGreaterEqual(message.log_time, last_time)  # written in time order
                last_time = message.log_time
                row = json.loads(message.data)
                self.assertEqual(message.log_time, round(row["time_s"] * 1e9))
                table = read.setdefault(channel.topic, {name: [] for name in row})
                for name, v in row.items():
                    table[name].append(float(v))
                self.assertEqual(json.loads(schema.data)["properties"].keys(), row.keys())
            metadata = {m.name: m.metadata for m in reader.iter_metadata()}
        self.assertEqual(encodings, {("jsonschema", "json")})
        self.assertEqual(read, self.expected)
        self.assertEqual(metadata["run_config"]["bridge"], self.recorded.configs[7])  # golden.toml: bridge.source_id = 7

    def test_field_without_a_unit_is_refused(self):
        with self.assertRaises(export.ExportError) as e:
            export._check_every_field_named("SENSOR_GYRO", {"utime": 0, "seq": 0, "heading": 0, "heading_rate": 0})
        self.assertEqual(str(e.exception), "SENSOR_GYRO: field(s) heading_rate have no column name with a unit in "
                                           "tools/export.py COLUMNS (add them there)")

    def test_log_summary_counts_and_rates(self):
        p = subprocess.run([sys.executable, "-m", "detune_tools.detune_log", self.log, "--build", BUILD],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = p.stdout.splitlines()
        self.assertEqual(lines[0], f"{self.log}: {self.recorded.events} messages on 11 channels")
        rows = {line.split()[0]: line.split()[1:] for line in lines[2:-1]}
        self.assertEqual(rows["PLANT_TRUTH"], ["101", "0.000", "5.000", "5.000", "20.000"])
        self.assertEqual(rows["BRIDGE_CMD"], ["51", "0.000", "5.000", "5.000", "10.000"])
        self.assertEqual(rows["RUN_CONFIG"], ["2", "0.000", "0.000", "0.000", "-"])
        self.assertEqual(lines[-1], "integrity: verified (the final record matches every byte)")


if __name__ == "__main__":
    unittest.main()
