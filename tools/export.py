"""Export a Detune log to CSV, Parquet or MCAP: one table per channel, SI units in the
column names (roll_rad, speed_mps, shaft_speed_revps), so that a spreadsheet, pandas,
DuckDB, Foxglove or PlotJuggler open a run without knowing LCM.

    python -m detune_tools.export LOG --format csv|parquet|mcap --out DIR [--build BUILD]
    detune export LOG --format ... --out DIR        (the same, from the command line)

csv      DIR/<CHANNEL>.csv, a header row, every number in the shortest text that reads back
         to the same double (Python's repr), so a reader gets the log's values exactly.
parquet  DIR/<CHANNEL>.parquet (pyarrow): int64/float64/bool columns; the run's effective
         scenarios (RUN_CONFIG, plant and bridge) in the file metadata.
mcap     DIR/run.mcap: one MCAP channel per LCM channel, JSON messages with a JSON-schema
         (the encoding Foxglove and PlotJuggler decode without plug-ins), log time = the
         message's simulation time; RUN_CONFIG as MCAP metadata "run_config".

Every column is named here with its unit (COLUMNS): a message field the table does not name
is refused, so a new field of an LCM type cannot be exported without its unit. The time
column of every table is time_s, the message's utime in seconds.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import sys

import numpy as np

from detune_tools.detune_log import CHANNEL_TYPES, load_types, read_log

INPUT_CHANNELS = ("mru", "gyro", "speedlog", "gnss", "shaft", "rudder")
# rejected_by_reason[8], in the order of sil/nodes/rejections.hpp (status_t.lcm).
REJECTION_REASONS = ("unauthenticated", "bad_mac", "replayed", "malformed", "foreign_source", "sequence",
                     "wrong_step", "invalid_value")


def _each(field: str, names) -> list:
    return [(field, i, n) for i, n in enumerate(names)]


# channel -> [(field, array index or None, column name with its unit)], utime and seq first.
_HEADER = [("seq", None, "seq")]
COLUMNS = {
    "SENSOR_MRU": _HEADER + [("roll", None, "roll_rad"), ("pitch", None, "pitch_rad"), ("heave", None, "heave_m"),
                             ("roll_rate", None, "roll_rate_radps"), ("pitch_rate", None, "pitch_rate_radps"),
                             ("yaw_rate", None, "yaw_rate_radps")],
    "SENSOR_GYRO": _HEADER + [("heading", None, "heading_rad")],
    "SENSOR_SPEEDLOG": _HEADER + [("speed", None, "speed_mps")],
    "SENSOR_GNSS": _HEADER + [("north", None, "north_m"), ("east", None, "east_m"), ("sog", None, "sog_mps"),
                              ("cog", None, "cog_rad")],
    "SENSOR_SHAFT": _HEADER + [("shaft_speed", None, "shaft_speed_revps")],
    "SENSOR_RUDDER": _HEADER + [("angle", None, "angle_rad")],
    "SIM_TICK": _HEADER + [("step", None, "step"), ("bridge_cycle", None, "bridge_cycle"), ("last", None, "last")],
    "BRIDGE_CMD": _HEADER + [
        ("step", None, "step"), ("source_id", None, "source_id"), ("mode", None, "mode"),
        ("shaft_speed_setpoint", None, "shaft_speed_setpoint_revps"),
        ("rudder_angle_setpoint", None, "rudder_angle_setpoint_rad"), ("command_mode", None, "command_mode"),
        ("surge_force", None, "surge_force_N"), ("yaw_moment", None, "yaw_moment_Nm")],
    "BRIDGE_STATUS": _HEADER + [
        ("step", None, "step"), ("source_id", None, "source_id"), ("mode", None, "mode"),
        ("alarms", None, "alarms"), ("firmware_status", None, "firmware_status"),
        ("roll_amplitude", None, "roll_amplitude_rad"), ("omega_e_estimate", None, "omega_e_estimate_radps"),
        ("omega_e_desired", None, "omega_e_desired_radps"), ("omega_0", None, "omega_0_radps"),
        ("freq_ratio_estimate", None, "freq_ratio_estimate"), ("speed_setpoint", None, "speed_setpoint_mps"),
        ("heading_setpoint", None, "heading_setpoint_rad"), ("thrust_demand", None, "thrust_demand_N"),
        ("activation_time", None, "activation_time_s"), ("detuning_cost", None, "detuning_cost"),
        ("estimate_source", None, "estimate_source"), ("omega_e_ekf", None, "omega_e_ekf_radps"),
        ("omega_e_ekf_bound", None, "omega_e_ekf_bound_radps"), ("omega_0_ekf", None, "omega_0_ekf_radps"),
        ("omega_0_ekf_bound", None, "omega_0_ekf_bound_radps"),
        ("omega_e_aranovskii", None, "omega_e_aranovskii_radps"),
        ("aranovskii_parametric", None, "aranovskii_parametric")]
        + _each("input_faults", [f"input_faults_{c}" for c in INPUT_CHANNELS])
        + _each("input_fault_count", [f"input_fault_count_{c}" for c in INPUT_CHANNELS])
        + _each("consumed_seq", [f"consumed_seq_{c}" for c in INPUT_CHANNELS + ("sim_tick",)])
        + [("rejected_messages", None, "rejected_messages")]
        + _each("rejected_by_reason", [f"rejected_{r}" for r in REJECTION_REASONS]),
    "PLANT_TRUTH": _HEADER + [("step", None, "step")]
        + _each("eta", ["north_m", "east_m", "down_m", "roll_rad", "pitch_rad", "yaw_rad"])
        + _each("nu", ["u_mps", "v_mps", "w_mps", "p_radps", "q_radps", "r_radps"])
        + [("shaft_speed", None, "shaft_speed_revps"), ("rudder_angle", None, "rudder_angle_rad"),
           ("omega_e", None, "omega_e_radps"), ("omega_0", None, "omega_0_radps"),
           ("omega_phi", None, "omega_phi_radps"), ("wave_phase", None, "wave_phase_rad"),
           ("wave_elevation", None, "wave_elevation_m"), ("roll_moment", None, "roll_moment_Nm")]
        + _each("k", ["k_surge_N", "k_sway_N", "k_heave_N", "k_roll_Nm", "k_pitch_Nm", "k_yaw_Nm"])
        + [("shaft_setpoint", None, "shaft_setpoint_revps"), ("rudder_setpoint", None, "rudder_setpoint_rad")],
}
FORMATS = ("csv", "parquet", "mcap")


class ExportError(Exception):
    """A log that cannot be exported as asked: the message names the channel and field."""


def _check_every_field_named(channel: str, table: dict) -> None:
    named = {"utime"} | {field for field, _, _ in COLUMNS[channel]}
    unnamed = [f for f in table if f not in named]
    if unnamed:
        raise ExportError(f"{channel}: field(s) {', '.join(unnamed)} have no column name with a unit in "
                          "tools/export.py COLUMNS (add them there)")


def _typed(values: np.ndarray, lcm_type: str) -> np.ndarray:
    """read_log gives float64; the LCM type says what the column is."""
    if lcm_type == "boolean":
        return values.astype(bool)
    if lcm_type in ("int8_t", "int16_t", "int32_t", "int64_t"):
        return values.astype(np.int64)
    return values


def channel_tables(run, types) -> dict:
    """channel -> {column name: numpy array}, time_s first, the columns of COLUMNS in order."""
    tables = {}
    for channel, table in run.tables.items():
        if channel not in COLUMNS:
            raise ExportError(f"{channel}: a channel tools/export.py does not know (CHANNEL_TYPES has it, COLUMNS not)")
        _check_every_field_named(channel, table)
        lcm_class = getattr(types, CHANNEL_TYPES[channel])
        lcm_types = dict(zip(lcm_class.__slots__, lcm_class.__typenames__))
        columns = {"time_s": table["utime"] / 1e6}  # division, correctly rounded: 50000 us is 0.05 s
        for field, index, name in COLUMNS[channel]:
            values = table[field] if index is None else table[field][:, index]
            columns[name] = _typed(values, lcm_types[field])
        tables[channel] = columns
    return tables


def _python_value(v):
    """A cell as JSON/CSV text wants it: Python int/float/bool (repr is the shortest round-trip)."""
    return v.item() if hasattr(v, "item") else v


def write_csv(tables: dict, out: str) -> list:
    paths = []
    for channel, columns in tables.items():
        path = os.path.join(out, f"{channel}.csv")
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(columns.keys())
            for row in zip(*(c.tolist() for c in columns.values())):
                w.writerow(repr(v) if isinstance(v, float) else int(v) for v in row)
        paths.append(path)
    return paths


def write_parquet(tables: dict, configs: dict, out: str) -> list:
    import pyarrow as pa
    import pyarrow.parquet as pq

    metadata = {f"detune.run_config.{name}": text for name, text in named_configs(configs).items()}
    paths = []
    for channel, columns in tables.items():
        table = pa.table(columns).replace_schema_metadata({**metadata, "detune.channel": channel})
        path = os.path.join(out, f"{channel}.parquet")
        pq.write_table(table, path)
        paths.append(path)
    return paths


PLANT_SOURCE_ID = 1  # kPlantSourceId (sil/nodes): every other RUN_CONFIG is a bridge's (bridge.source_id)


def named_configs(configs: dict) -> dict:
    """RUN_CONFIG texts by who sent them: "plant", "bridge" (bridge_<id> if several bridges)."""
    bridges = [s for s in configs if s != PLANT_SOURCE_ID]
    def name(s):
        if s == PLANT_SOURCE_ID:
            return "plant"
        return "bridge" if len(bridges) == 1 else f"bridge_{s}"
    return {name(s): text for s, text in configs.items()}


def json_schema(channel: str, columns: dict) -> dict:
    def kind(values):
        if values.dtype == bool:
            return {"type": "boolean"}
        if np.issubdtype(values.dtype, np.integer):
            return {"type": "integer"}
        return {"type": ["number", "null"]}  # null: a NaN (JSON has none)
    return {"title": f"detune.{channel}", "type": "object",
            "properties": {name: kind(v) for name, v in columns.items()}}


def _json_number(v):
    return None if isinstance(v, float) and not math.isfinite(v) else v


def write_mcap(tables: dict, configs: dict, out: str) -> list:
    from mcap.writer import Writer

    path = os.path.join(out, "run.mcap")
    rows = []  # (utime ns, channel, row index): every message of the run in time order
    for channel, columns in tables.items():
        ns = np.rint(columns["time_s"] * 1e9).astype(np.int64)  # whole microseconds: exact in ns
        rows += [(int(t), channel, i) for i, t in enumerate(ns)]
    rows.sort(key=lambda r: (r[0], r[1]))
    with open(path, "wb") as f:
        w = Writer(f)
        w.start(profile="", library="detune export")
        ids, lists = {}, {}
        for channel, columns in tables.items():
            schema = w.register_schema(name=f"detune.{channel}", encoding="jsonschema",
                                       data=json.dumps(json_schema(channel, columns)).encode())
            ids[channel] = w.register_channel(topic=channel, message_encoding="json", schema_id=schema)
            lists[channel] = {name: v.tolist() for name, v in columns.items()}
        for t, channel, i in rows:
            message = {name: _json_number(values[i]) for name, values in lists[channel].items()}
            w.add_message(channel_id=ids[channel], log_time=t, publish_time=t,
                          sequence=int(message.get("seq", 0)) & 0xFFFFFFFF,
                          data=json.dumps(message, allow_nan=False).encode())
        w.add_metadata("run_config", named_configs(configs))
        w.finish()
    return [path]


def export(log: str, fmt: str, out: str, build: str | None = None) -> list:
    """Write the log's tables into `out` in `fmt`; returns the files written."""
    if fmt not in FORMATS:
        raise ExportError(f"--format {fmt!r}: expected one of {', '.join(FORMATS)}")
    run = read_log(log, build)
    tables = channel_tables(run, load_types(build))
    os.makedirs(out, exist_ok=True)
    if fmt == "csv":
        return write_csv(tables, out)
    if fmt == "parquet":
        return write_parquet(tables, run.configs, out)
    return write_mcap(tables, run.configs, out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="detune export", description=__doc__.split("\n\n")[0])
    ap.add_argument("log", help="Detune LCM event log (run.lcmlog)")
    ap.add_argument("--format", required=True, choices=FORMATS)
    ap.add_argument("--out", required=True, help="folder for the exported files (created)")
    ap.add_argument("--build", default=None, help="build folder with the generated LCM Python types")
    a = ap.parse_args(argv)
    try:
        paths = export(a.log, a.format, a.out, a.build)
    except (ExportError, ValueError, OSError, RuntimeError) as e:
        print(f"detune export: {e}", file=sys.stderr)
        return 1
    print(f"detune export: {a.log}: {len(paths)} file(s) in {a.out} ({a.format})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
