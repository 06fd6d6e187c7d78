"""Read a Detune LCM event log into numpy arrays, one table per channel.

The message classes are the ones lcm-gen generates at build time into
build/generated/python (never committed); `load_types()` finds them.

A Detune log ends with an integrity record (LOG_INTEGRITY, detune.log_integrity_t,
sil/log/event_log.hpp) that counts the events before it and carries the
BLAKE2b-256 of every byte before it; `read_log` checks it and refuses a log
that does not prove its integrity (truncated, altered, never closed) unless
asked not to. `detune replay` checks more (every checkpoint, every frame, the
RUN_CONFIG hashes) and says where a log breaks.
"""
from __future__ import annotations

import hashlib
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
INTEGRITY_CHANNEL = "LOG_INTEGRITY"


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
    events: int = 0  # messages (the integrity records are the log's own, not counted)
    integrity_problem: str | None = None  # None: the final integrity record verified

    def table(self, channel: str) -> dict:
        return self.tables.get(channel, {})

    def time(self, channel: str) -> np.ndarray:
        return self.table(channel).get("utime", np.zeros(0)) * 1e-6


def final_record_problem(path: str, final, events: int, messages: int) -> str | None:
    """None if `final` (the last event, decoded) is a final record that matches the log, else why not."""
    if final is None:
        return "it does not end with its final integrity record (truncated, or its writer was killed)"
    if final.events != events - 1 or final.messages != messages:
        return (f"its final integrity record counts {final.events} events and {final.messages} messages, "
                f"the log has {events - 1} and {messages}")
    with open(path, "rb") as f:
        covered = f.read(final.bytes)
    if len(covered) != final.bytes or hashlib.blake2b(covered, digest_size=32).digest() != bytes(
            b & 0xFF for b in final.hash):
        return "the hash of its bytes differs from its final integrity record (the log was altered)"
    return None


def read_log(path: str, build_dir: str | None = None, require_integrity: bool = True) -> Run:
    """The log's tables; a log that does not prove its integrity raises ValueError
    naming it (require_integrity=False: read anyway, the problem in run.integrity_problem)."""
    import lcm

    types = load_types(build_dir)
    rows: dict[str, list] = {}
    run = Run()
    log = lcm.EventLog(path, "r")
    events, last_record = 0, None
    for event in log:
        events += 1
        last_record = None
        if event.channel == INTEGRITY_CHANNEL:
            record = types.log_integrity_t.decode(event.data)
            last_record = record if record.final else None
            continue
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
    run.integrity_problem = final_record_problem(path, last_record, events, run.events)
    if run.integrity_problem and require_integrity:
        raise ValueError(f"{path}: {run.integrity_problem}; `detune replay {path}` says where it breaks")
    return run
