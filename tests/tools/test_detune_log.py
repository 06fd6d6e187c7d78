"""tools/detune_log.py reads Detune logs with their integrity records: the
golden log reads complete (its messages only counted), and a log with one
changed byte, or cut before its final record, is refused naming the file.

by hand: DETUNE_BUILD=build .venv/bin/python tests/tools/test_detune_log.py
"""
import os
import sys
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from detune_tools import detune_log

BUILD = os.environ.get("DETUNE_BUILD", os.path.join(REPO, "build"))
OUT = os.environ.get("DETUNE_TEST_OUT", os.path.join(REPO, "build", "test-out", "tools", "test_detune_log"))
GOLDEN = os.path.join(REPO, "tests", "data", "golden.lcmlog")


def damaged(name, change):
    with open(GOLDEN, "rb") as f:
        data = bytearray(f.read())
    data = change(data)
    os.makedirs(OUT, exist_ok=True)
    path = os.path.join(OUT, name)
    with open(path, "wb") as f:
        f.write(data)
    return path


class DetuneLog(unittest.TestCase):
    def test_golden_log_is_complete(self):
        run = detune_log.read_log(GOLDEN, BUILD)
        self.assertIsNone(run.integrity_problem)
        # 60 s of the golden run: 1201 plant steps; 601 bridge cycles of one status and one command.
        self.assertEqual(len(run.table("PLANT_TRUTH")["utime"]), 1201)
        self.assertEqual(len(run.table("BRIDGE_STATUS")["utime"]), 601)
        self.assertNotIn(detune_log.INTEGRITY_CHANNEL, run.tables)
        # The golden log's 6792 messages (`detune sim` printed them), integrity records not counted.
        self.assertEqual(run.events, 6792)

    def test_changed_byte_is_refused(self):
        def flip(data):
            data[len(data) // 2] ^= 0x01  # inside some message of the middle of the run
            return data
        path = damaged("flipped.lcmlog", flip)
        with self.assertRaises(ValueError) as e:
            detune_log.read_log(path, BUILD)
        self.assertEqual(str(e.exception), f"{path}: the hash of its bytes differs from its final integrity record "
                                           f"(the log was altered); `detune replay {path}` says where it breaks")

    def test_log_without_final_record_is_refused(self):
        # The final record is the last 114 bytes: a 28-byte header, 13 of channel, 73 of log_integrity_t.
        path = damaged("no-final.lcmlog", lambda data: data[:-114])
        run = detune_log.read_log(path, BUILD, require_integrity=False)
        self.assertEqual(run.integrity_problem,
                         "it does not end with its final integrity record (truncated, or its writer was killed)")
        self.assertEqual(run.events, 6792)


if __name__ == "__main__":
    unittest.main()
