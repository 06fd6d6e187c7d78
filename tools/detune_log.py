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
import importlib.util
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
    "PIL_SERIAL": "pil_serial_t",  # a bridge on a serial line: its lines and END's instruction counts
}
INTEGRITY_CHANNEL = "LOG_INTEGRITY"
TEXT_FIELDS = ("to_target", "from_target")  # pil_serial_t's lines (bytes, concatenated), kept as lists of str


def load_types(build_dir: str | None = None):
    """The generated `detune` LCM Python package, imported from its folder
    <build>/generated/python/detune by file location (a build folder has no place on
    sys.path: it would shadow whatever else is called `detune`). Imported once."""
    if "detune" in sys.modules:
        return sys.modules["detune"]
    here = os.path.dirname(os.path.abspath(__file__))
    candidates = [build_dir] if build_dir else []
    candidates += [os.environ.get("DETUNE_BUILD", ""), os.path.join(here, "..", "build")]
    for b in candidates:
        package = os.path.join(b, "generated", "python", "detune") if b else ""
        init = os.path.join(package, "__init__.py")
        if package and os.path.isfile(init):
            spec = importlib.util.spec_from_file_location("detune", init, submodule_search_locations=[package])
            module = importlib.util.module_from_spec(spec)
            sys.modules["detune"] = module  # before running it: its `from .status_t import ...` needs it
            spec.loader.exec_module(module)
            return module
    raise RuntimeError("generated LCM Python types not found: build the project first (make build)")


@dataclass
class Run:
    """Per-channel columns: run.table("PLANT_TRUTH")["utime"], ...; run.config: channel -> text."""
    tables: dict = field(default_factory=dict)
    configs: dict = field(default_factory=dict)
    events: int = 0  # messages (the integrity records are the log's own, not counted)
    counts: dict = field(default_factory=dict)  # channel -> messages, every channel (RUN_CONFIG too)
    spans: dict = field(default_factory=dict)  # channel -> (first, last) utime, us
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
        run.counts[event.channel] = run.counts.get(event.channel, 0) + 1
        first, _ = run.spans.get(event.channel, (event.timestamp, None))
        run.spans[event.channel] = (first, event.timestamp)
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
            values = [getattr(m, f) for m in msgs]
            if f in TEXT_FIELDS:
                columns[f] = [split_lines(v[: getattr(m, f + "_length")]) for v, m in zip(values, msgs)]
            elif not f.endswith("_length") or f[: -len("_length")] not in TEXT_FIELDS:
                columns[f] = np.array(values, dtype=float)
        run.tables[channel] = columns
    run.integrity_problem = final_record_problem(path, last_record, events, run.events)
    if run.integrity_problem and require_integrity:
        raise ValueError(f"{path}: {run.integrity_problem}; `detune replay {path}` says where it breaks")
    return run


def split_lines(data: bytes) -> list[str]:
    """A PIL_SERIAL byte array as its lines, each up to and including its LF (a cut last line kept)."""
    parts = bytes(data).decode("latin-1").split("\n")
    return [p + "\n" for p in parts[:-1]] + ([parts[-1]] if parts[-1] else [])


def summary(path: str, run: Run) -> str:
    """One line per channel: messages, first and last time, span and mean rate (the event
    timestamps, simulation time); then the integrity verdict."""
    lines = [f"{path}: {run.events} messages on {len(run.counts)} channels",
             f"{'channel':<16} {'count':>7} {'first_s':>10} {'last_s':>10} {'span_s':>10} {'rate_hz':>9}"]
    for channel in sorted(run.counts):
        n = run.counts[channel]
        first, last = (t * 1e-6 for t in run.spans[channel])
        span = last - first
        rate = f"{(n - 1) / span:9.3f}" if n > 1 and span > 0 else f"{'-':>9}"
        lines.append(f"{channel:<16} {n:>7} {first:>10.3f} {last:>10.3f} {span:>10.3f} {rate}")
    lines.append("integrity: " + (run.integrity_problem or "verified (the final record matches every byte)"))
    return "\n".join(lines)


def main(argv=None) -> int:
    import argparse

    ap = argparse.ArgumentParser(prog="python -m detune_tools.detune_log",
                                 description="per-channel summary of a Detune log (count, time span, rate)")
    ap.add_argument("log", help="Detune LCM event log")
    ap.add_argument("--build", default=None, help="build folder with the generated LCM Python types")
    a = ap.parse_args(argv)
    try:
        run = read_log(a.log, a.build, require_integrity=False)
    except (OSError, RuntimeError) as e:
        print(f"detune_log: {a.log}: {e}", file=sys.stderr)
        return 1
    print(summary(a.log, run))
    return 1 if run.integrity_problem else 0


if __name__ == "__main__":
    sys.exit(main())
