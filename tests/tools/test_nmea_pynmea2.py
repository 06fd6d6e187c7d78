"""Cross-check of the firmware's NMEA parser and writers against pynmea2 (PyPI), an
independent implementation used here as a test oracle.

The firmware runs in tests/tools/nmea_driver.c, a small C program linked against the
same static firmware library the bridge uses (ctypes would need a separately built,
position-independent copy of it: not the code that runs). It answers one line per
command on stdin/stdout.

  pynmea2 -> firmware: 3,300 sentences rendered by pynmea2 (seeded random fields within
    range, 1 to 7 decimals) parse in the firmware to the same values: the firmware turns
    the decimal into digits / 10^scale, Python into float(text); each then multiplies by
    one unit constant, so they agree to a few ulp (the tolerance: 8 ulp of the value).
    Positions: pynmea2's latitude/longitude in degrees to the local ENU frame by the
    textbook ECEF difference in Python (good to ~1e-9 m at these sizes) against the
    firmware's cancellation-free formula: 1 um, 200 times below the 0.19 mm resolution
    of a 1e-7' field.
  firmware -> pynmea2: sentences the firmware writes (HTC, $PDTN SSP/STA, ALF, ALC, HBT,
    ARC) parse in pynmea2 with its checksum check on (sentence classes declared below with
    the layouts of docs/nmea.md, since pynmea2 1.19 has none of these) to the values
    written, within half the field's resolution (e.g. 0.05 deg for 0.1 deg).
"""
import math
import os
import random
import subprocess
import sys
import unittest

try:
    import pynmea2
    from pynmea2.types.proprietary import sxn
except ImportError:  # pragma: no cover
    sys.exit("pynmea2 is missing from the venv: run tools/setup.sh (tools/requirements.txt)")

DRIVER = os.environ.get("DETUNE_NMEA_DRIVER") or os.path.join(
    os.environ.get("DETUNE_BUILD", "build"), "bin", "nmea_driver")
DEG = math.pi / 180.0
KNOT = 1852.0 / 3600.0
MRU, GYRO, SPEEDLOG, GNSS, SHAFT, RUDDER = range(6)  # dtn_input_channel_t
ULP8 = 8 * 2.0 ** -52  # relative tolerance: a few roundings on each side
# an angle wrapped into (-pi, pi] carries the rounding of the unwrapped value, up to 2 pi
ANGLE_TOL = ULP8 * 2 * math.pi
ANGLES = {(GYRO, 0), (GNSS, 3)}
WGS84_A, WGS84_E2 = 6378137.0, 6.69437999014e-3


# Sentence layouts pynmea2 does not have (the firmware writes them; docs/nmea.md).
class HTC(pynmea2.TalkerSentence):
    fields = (("Override", "override"), ("Rudder angle", "rudder_angle", float),
              ("Rudder direction", "rudder_direction"), ("Steering mode", "steering_mode"),
              ("Turn mode", "turn_mode"), ("Rudder limit", "rudder_limit", float),
              ("Off-heading limit", "off_heading_limit"), ("Radius of turn", "radius"),
              ("Rate of turn", "rate_of_turn"), ("Heading to steer", "heading", float),
              ("Off-track limit", "off_track_limit"), ("Track", "track"),
              ("Heading reference", "heading_reference"), ("Status", "status"))


class ALF(pynmea2.TalkerSentence):
    fields = (("Total", "total", int), ("Number", "number", int), ("Sequence", "sequence", int),
              ("Time", "time"), ("Category", "category"), ("Priority", "priority"), ("State", "state"),
              ("Maker", "maker"), ("Alert id", "alert_id", int), ("Instance", "instance", int),
              ("Revision", "revision", int), ("Escalation", "escalation", int), ("Text", "text"))


class ALC(pynmea2.TalkerSentence):
    fields = (("Total", "total", int), ("Number", "number", int), ("Sequence", "sequence", int),
              ("Entries", "entries", int))


class HBT(pynmea2.TalkerSentence):
    fields = (("Interval", "interval", int), ("Status", "status"), ("Sequence", "sequence", int))


class ARC(pynmea2.TalkerSentence):
    fields = (("Time", "time"), ("Maker", "maker"), ("Alert id", "alert_id", int),
              ("Instance", "instance", int), ("Command", "command"))


class DTN(pynmea2.ProprietarySentence):
    sentence_types = {}
    fields = (("Blank", "_blank"), ("Type", "type"))


class Firmware:
    def __init__(self):
        if not os.access(DRIVER, os.X_OK):
            raise unittest.SkipTest(f"{DRIVER} not built")
        self.p = subprocess.Popen([DRIVER], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)

    def ask(self, line):
        self.p.stdin.write(line + "\n")
        self.p.stdin.flush()
        return self.p.stdout.readline().rstrip("\n")

    def decode(self, sentence, lat0=0.0, lon0=0.0, rudder_scale=-DEG):
        answer = self.ask(f"D {lat0!r} {lon0!r} {rudder_scale!r} {sentence}").split()
        if answer[0] != "ok":
            raise AssertionError(f"firmware refused {sentence}: {answer}")
        present = int(answer[2])
        values = [float(v) for v in answer[3:]]
        return int(answer[1]), {i: values[i] for i in range(6) if present & (1 << i)}

    def close(self):
        self.p.stdin.close()
        self.p.wait(timeout=10)
        self.p.stdout.close()


def wrap(a):
    a = math.fmod(a + math.pi, 2 * math.pi)
    return a - math.pi if a > 0 else a + math.pi


def enu(lat0, lon0, lat, lon):
    def ecef(la, lo):
        n = WGS84_A / math.sqrt(1 - WGS84_E2 * math.sin(la) ** 2)
        return (n * math.cos(la) * math.cos(lo), n * math.cos(la) * math.sin(lo),
                n * (1 - WGS84_E2) * math.sin(la))
    r, p = ecef(lat0, lon0), ecef(lat, lon)
    d = [p[i] - r[i] for i in range(3)]
    east = -math.sin(lon0) * d[0] + math.cos(lon0) * d[1]
    north = (-math.sin(lat0) * math.cos(lon0) * d[0] - math.sin(lat0) * math.sin(lon0) * d[1]
             + math.cos(lat0) * d[2])
    return north, east


def number(rng, lo, hi, decimals=None):
    d = rng.randint(1, 7) if decimals is None else decimals
    return f"{rng.uniform(lo, hi):.{d}f}"


def angle_text(rng, degrees, whole_digits):
    """ddmm.mmmmmmm of |degrees| with 4 to 7 decimals of minutes."""
    a = abs(degrees)
    whole = int(a)
    d = rng.randint(4, 7)
    minutes = f"{(a - whole) * 60:0{3 + d}.{d}f}"
    if minutes.startswith("60"):  # rounded up to a whole degree
        whole, minutes = whole + 1, f"{0:0{3 + d}.{d}f}"
    return f"{whole:0{whole_digits}d}{minutes}"


class PynmeaToFirmware(unittest.TestCase):
    N = 300  # per sentence type: 11 types, 3,300 sentences

    @classmethod
    def setUpClass(cls):
        cls.fw = Firmware()
        cls.rng = random.Random(15)

    @classmethod
    def tearDownClass(cls):
        cls.fw.close()

    def close(self, got, expected, what, angle=False):
        self.assertTrue(math.isclose(got, expected, rel_tol=ULP8, abs_tol=ANGLE_TOL if angle else 0.0),
                        f"{what}: firmware {got!r}, pynmea2 {expected!r}")

    def check(self, make, channel, expected_of, **decode_args):
        for _ in range(self.N):
            msg = make(self.rng)
            text = str(msg)
            parsed = pynmea2.parse(text, check=True)
            ch, values = self.fw.decode(text, **decode_args)
            self.assertEqual(ch, channel, text)
            expected = expected_of(parsed)
            self.assertEqual(sorted(values), sorted(expected), text)
            for i, v in expected.items():
                self.close(values[i], v, text, (channel, i) in ANGLES)

    def test_hdt(self):
        self.check(lambda r: pynmea2.HDT("HE", "HDT", (number(r, 0, 359.9), "T")), GYRO,
                   lambda m: {0: wrap(float(m.heading) * DEG)})

    def test_rot(self):
        self.check(lambda r: pynmea2.ROT("TI", "ROT", (number(r, -3600, 3600), "A")), MRU,
                   lambda m: {5: float(m.rate_of_turn) * DEG / 60.0})

    def test_vbw(self):
        self.check(lambda r: pynmea2.VBW("VW", "VBW", (number(r, -99, 99), number(r, -5, 5), "A",
                                                          number(r, -99, 99), number(r, -5, 5), "V")),
                   SPEEDLOG, lambda m: {0: float(m.lon_water_spd) * KNOT})

    def test_vhw(self):
        self.check(lambda r: pynmea2.VHW("VW", "VHW", (number(r, 0, 359), "T", "", "M", number(r, -99, 99), "N",
                                                          "", "K")),
                   SPEEDLOG, lambda m: {0: float(m.water_speed_knots) * KNOT})

    def test_vtg(self):
        self.check(lambda r: pynmea2.VTG("GP", "VTG", (number(r, 0, 359.9), "T", "", "M", number(r, 0, 99), "N",
                                                          "", "K", r.choice("ADFPR"))),
                   GNSS, lambda m: {2: float(m.spd_over_grnd_kts) * KNOT, 3: wrap(float(m.true_track) * DEG)})

    def test_rsa(self):
        self.check(lambda r: pynmea2.RSA("RI", "RSA", (number(r, -45, 45), "A", "", "")), RUDDER,
                   lambda m: {0: float(m.rsa_starboard) * -DEG})

    def test_rpm(self):
        self.check(lambda r: pynmea2.RPM("RC", "RPM", ("S", "0", number(r, -9999, 9999), number(r, -100, 100), "A")),
                   SHAFT, lambda m: {0: float(m.speed) / 60.0})

    def test_psxn23_and_24(self):
        self.check(lambda r: sxn.SXN("SXN", ["", "23", number(r, -90, 90), number(r, -45, 45), number(r, 0, 359),
                                            number(r, -20, 20)]), MRU,
                   lambda m: {0: float(m.roll) * DEG, 1: float(m.pitch) * DEG, 2: float(m.heave)})
        self.check(lambda r: sxn.SXN("SXN", ["", "24", number(r, -90, 90), number(r, -90, 90), number(r, -90, 90),
                                            number(r, -5, 5)]), MRU,
                   lambda m: {3: float(m.roll_rate) * DEG, 4: float(m.pitch_rate) * DEG, 5: float(m.yaw_rate) * DEG})

    def positions(self, make):
        """Random reference points; positions within 0.1 deg of them."""
        for _ in range(self.N):
            lat0, lon0 = self.rng.uniform(-80, 80), self.rng.uniform(-179.8, 179.8)
            lat, lon = lat0 + self.rng.uniform(-0.1, 0.1), lon0 + self.rng.uniform(-0.1, 0.1)
            msg = make(self.rng, lat, lon)
            text = str(msg)
            parsed = pynmea2.parse(text, check=True)
            ch, values = self.fw.decode(text, lat0=lat0, lon0=lon0)
            self.assertEqual(ch, GNSS, text)
            north, east = enu(lat0 * DEG, lon0 * DEG, parsed.latitude * DEG, parsed.longitude * DEG)
            self.assertLess(abs(values[0] - north), 1e-6, text)
            self.assertLess(abs(values[1] - east), 1e-6, text)
            yield parsed, values

    @staticmethod
    def lat_lon_fields(r, lat, lon):
        return (angle_text(r, lat, 2), "N" if lat >= 0 else "S", angle_text(r, lon, 3), "E" if lon >= 0 else "W")

    def test_gga(self):
        make = lambda r, lat, lon: pynmea2.GGA("GP", "GGA", ("123519.00",) + self.lat_lon_fields(r, lat, lon) + (
            str(r.randint(1, 5)), "08", "0.9", "545.4", "M", "46.9", "M", "", ""))
        for _, values in self.positions(make):
            self.assertEqual(sorted(values), [0, 1])

    def test_rmc(self):
        make = lambda r, lat, lon: pynmea2.RMC("GN", "RMC", ("123519", "A") + self.lat_lon_fields(r, lat, lon) + (
            number(r, 0, 99, r.randint(1, 3)), number(r, 0, 359.9, r.randint(1, 3)), "230394", "", "",
            r.choice("AD")))  # at most 82 characters: pynmea2 renders longer ones, which are not NMEA
        for parsed, values in self.positions(make):
            self.close(values[2], float(parsed.spd_over_grnd) * KNOT, str(parsed))
            self.close(values[3], wrap(float(parsed.true_course) * DEG), str(parsed), angle=True)


    def test_what_pynmea2_renders_beyond_82_characters_is_refused(self):
        msg = pynmea2.RMC("GN", "RMC", ("123519", "A", "3202.6185202", "S", "03350.9451290", "W", "17.3458461",
                                         "329.230514", "230394", "", "", "A"))
        self.assertEqual(len(str(msg)) + 2, 84)
        self.assertEqual(pynmea2.parse(str(msg), check=True).spd_over_grnd, 17.3458461)  # pynmea2 takes it
        self.assertEqual(self.fw.ask(f"D 0 0 -0.017 {msg}"), "err too_long")


class FirmwareToPynmea(unittest.TestCase):
    N = 500

    @classmethod
    def setUpClass(cls):
        cls.fw = Firmware()
        cls.rng = random.Random(150)

    @classmethod
    def tearDownClass(cls):
        cls.fw.close()

    def parse(self, text):
        self.assertLessEqual(len(text) + 2, 82, text)  # + CR LF
        return pynmea2.parse(text, check=True)  # raises on a wrong or missing checksum

    def test_htc_rudder_order(self):
        for _ in range(self.N):
            rudder, limit = self.rng.uniform(-35, 35) * DEG, self.rng.uniform(5, 45) * DEG
            m = self.parse(self.fw.ask(f"HR {rudder!r} {limit!r}"))
            self.assertIsInstance(m, HTC)
            signed = m.rudder_angle if m.rudder_direction == "L" else -m.rudder_angle  # port positive
            self.assertLessEqual(abs(signed - rudder / DEG), 0.05 + 1e-9)
            self.assertLessEqual(abs(m.rudder_limit - limit / DEG), 0.05 + 1e-9)
            self.assertEqual((m.override, m.steering_mode, m.heading_reference, m.status), ("V", "R", "T", "A"))

    def test_htc_heading_to_steer(self):
        for _ in range(self.N):
            heading = self.rng.uniform(-math.pi, math.pi)
            m = self.parse(self.fw.ask(f"HH {heading!r} 0.6"))
            self.assertTrue(0.0 <= m.heading < 360.0, m)
            error = (m.heading - heading / DEG) % 360.0
            self.assertLessEqual(min(error, 360.0 - error), 0.05 + 1e-9)
            self.assertEqual((m.steering_mode, m.turn_mode), ("H", "N"))

    def test_shaft_setpoint(self):
        for _ in range(self.N):
            rev_s = self.rng.uniform(-3, 3)
            m = self.parse(self.fw.ask(f"SSP 0 {rev_s!r} 1"))
            self.assertIsInstance(m, DTN)
            self.assertEqual(m.data[1], "SSP")
            self.assertEqual(int(m.data[2]), 0)
            self.assertLessEqual(abs(float(m.data[3]) - rev_s * 60.0), 0.05 + 1e-9)
            self.assertEqual(m.data[4], "A")

    def test_status(self):
        for _ in range(self.N):
            v = [self.rng.uniform(0, 0.8), self.rng.uniform(0.2, 1.5), self.rng.uniform(0, 3),
                 self.rng.uniform(0, 12), self.rng.uniform(-math.pi, math.pi)]
            alarms = self.rng.getrandbits(19)
            m = self.parse(self.fw.ask("STA 1 " + " ".join(repr(x) for x in v) + f" {alarms}"))
            d = m.data
            self.assertEqual(d[1:3], ["STA", "1"])
            for got, want, half in ((d[3], v[0] / DEG, 0.05), (d[4], v[1], 5e-4), (d[5], v[2], 5e-4),
                                    (d[6], v[3], 5e-3), (d[7], v[4] / DEG, 0.05)):
                self.assertLessEqual(abs(float(got) - want), half + 1e-9, m)
            self.assertEqual(int(d[8], 16), alarms)

    def test_alerts(self):
        fw = Firmware()  # a fresh alert state
        try:
            t = (12 * 3600 + 35 * 60 + 19) * 1000000 + 500000
            sentences = fw.ask(f"AL {1 | 1 << 12} 1 {t}").split("|")  # parametric roll, rudder fault, active
            alfs = [self.parse(s) for s in sentences]
            self.assertEqual([(a.alert_id, a.priority, a.category, a.state, a.text) for a in alfs],
                             [(10001, "A", "B", "V", "PARAMETRIC ROLL"), (10002, "W", "B", "V", "DETUNING ACTIVE"),
                              (10008, "A", "B", "V", "RUDDER FAULT")])
            self.assertEqual([a.sequence for a in alfs], [0, 1, 2])
            self.assertEqual(alfs[0].time, "123519.50")
            alc = self.parse(fw.ask("ALC"))
            self.assertEqual((alc.total, alc.number, alc.entries), (1, 1, 3))
            self.assertEqual(alc.data[4:], ["DTN", "10001", "1", "2", "DTN", "10002", "1", "2", "DTN", "10008", "1", "2"])
            for k in range(12):
                hbt = self.parse(fw.ask("HBT 30"))
                self.assertEqual((hbt.interval, hbt.status, hbt.sequence), (30, "A", k % 10))
            arc = self.parse(fw.ask(f"ARC 10008 O {t}"))
            self.assertEqual((arc.time, arc.maker, arc.alert_id, arc.instance, arc.command),
                             ("123519.50", "DTN", 10008, 1, "O"))
            cleared = [self.parse(s) for s in fw.ask(f"AL 0 0 {t + 1000000}").split("|")]
            self.assertEqual([(a.alert_id, a.state, a.revision) for a in cleared],
                             [(10001, "U", 3), (10002, "U", 3), (10008, "U", 3)])
        finally:
            fw.close()


if __name__ == "__main__":
    unittest.main()
