"""Read a Detune LCM event log into numpy arrays, one table per channel.

The message classes are the ones lcm-gen generates at build time into
build/generated/python (never committed); `load_types()` finds them.
"""
from __future__ import annotations

import os
import sys
from dataclasses import dataclass, field

import numpy as np

CHANNEL_TYPES = {
    "SENSOR_MRU": "mru_t",
    "SENSOR_GYRO": "gyro_t",
    "SENSOR_SPEEDLOG": "speedlog_t",
    "SENSOR_GNSS": "gnss_t",
    "SENSOR_SHAFT": "shaft_t",
    "SENSOR_RUDDER": "rudder_t",
    "SIM_TICK": "tick_t",
    "BRIDGE_CMD": "command_t",
    "BRIDGE_STATUS": "status_t",
    "PLANT_TRUTH": "truth_t",
    "RUN_CONFIG": "run_config_t",
}


def load_types(build_dir: str | None = None):
    """Import the generated `detune` LCM Python package."""
    here = os.path.dirname(os.path.abspath(__file__))
    candidates = [build_dir] if build_dir else []
    candidates += [os.environ.get("DETUNE_BUILD", ""), os.path.join(here, "..", "build")]
    for b in candidates:
        path = os.path.join(b, "generated", "python") if b else ""
        if path and os.path.isdir(os.path.join(path, "detune")):
            if path not in sys.path:
                sys.path.insert(0, path)
            import detune  # noqa: E402  (generated package)
            return detune
    raise RuntimeError("generated LCM Python types not found: build the project first (make build)")


@dataclass
class Run:
    """Per-channel columns: run.table("PLANT_TRUTH")["utime"], ...; run.config: channel -> text."""
    tables: dict = field(default_factory=dict)
    configs: dict = field(default_factory=dict)
    events: int = 0

    def table(self, channel: str) -> dict:
        return self.tables.get(channel, {})

    def time(self, channel: str) -> np.ndarray:
        return self.table(channel).get("utime", np.zeros(0)) * 1e-6


def read_log(path: str, build_dir: str | None = None) -> Run:
    import lcm

    types = load_types(build_dir)
    rows: dict[str, list] = {}
    run = Run()
    log = lcm.EventLog(path, "r")
    for event in log:
        run.events += 1
        type_name = CHANNEL_TYPES.get(event.channel)
        if type_name is None:
            continue
        msg = getattr(types, type_name).decode(event.data)
        if event.channel == "RUN_CONFIG":
            text = bytes((b & 0xFF) for b in msg.text[: msg.text_length]).decode()
            run.configs[msg.source_id] = text
            continue
        rows.setdefault(event.channel, []).append(msg)
    for channel, msgs in rows.items():
        fields = msgs[0].__slots__
        columns = {}
        for f in fields:
            columns[f] = np.array([getattr(m, f) for m in msgs], dtype=float)
        run.tables[channel] = columns
    return run
