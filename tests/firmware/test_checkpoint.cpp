// The bridge's checkpoint (firmware/include/detune/checkpoint.h): the record's
// layout and checksums, the round trip, every refusal, and when it is written.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "detune/bridge.h"
#include "detune/checkpoint.h"

namespace {

constexpr uint64_t kConfig = 0x0123456789ABCDEFull;
constexpr int64_t kT0 = 5000000000LL;  // utime of the first cycle, us
constexpr size_t kCrcAt = DTN_CHECKPOINT_SIZE - 4u;

dtn_bridge_inputs_t inputs_at(int64_t utime_us) {
    dtn_bridge_inputs_t in;
    std::memset(&in, 0, sizeof in);
    in.utime_us = utime_us;
    for (dtn_sample_header_t* h : {&in.mru.h, &in.gyro.h, &in.speedlog.h, &in.gnss.h, &in.shaft.h, &in.rudder.h}) {
        h->utime_us = utime_us;
        h->valid = true;
        h->fresh = true;
    }
    in.mru.roll = 0.0;
    in.speedlog.speed = 7.44;
    in.gnss.sog = 7.44;
    in.shaft.shaft_speed = 2.0278885439;  // the steady shaft speed at 7.44 m/s (test_bridge.cpp)
    return in;
}

// The default bridge (Chapter 6 ramp), activated by time at 300 s, constant noise-free inputs.
struct Bridge {
    dtn_bridge_params_t p;
    dtn_bridge_state_t s;
    dtn_bridge_command_t cmd{};
    dtn_bridge_status_t st{};
    explicit Bridge(dtn_detuning_kind_t law = DTN_DETUNING_RAMP) {
        dtn_bridge_default_params(&p);
        p.detuning = law;
        p.supervisor.kind = DTN_ACTIVATION_TIME;
        p.supervisor.activate_time = 300.0;
        for (auto& c : p.inputs.channel) c.freeze_time = 0.0;  // constant inputs are not frozen sensors here
        REQUIRE(dtn_bridge_init(&s, &p) == DTN_OK);
    }
    // Cycles k0 .. k1-1 at 10 Hz from kT0.
    void run(int k0, int k1) {
        for (int k = k0; k < k1; ++k) {
            const auto in = inputs_at(kT0 + k * 100000LL);
            REQUIRE(dtn_bridge_step(&s, &p, &in, &cmd, &st) == DTN_OK);
        }
    }
    std::vector<uint8_t> save(int64_t written_utime_us, uint64_t config = kConfig) const {
        std::vector<uint8_t> out(DTN_CHECKPOINT_SIZE);
        REQUIRE(dtn_checkpoint_save(&s, &p, config, written_utime_us, out.data(), out.size()) == DTN_CHECKPOINT_SIZE);
        return out;
    }
    dtn_checkpoint_outcome_t restore(const std::vector<uint8_t>& record, int64_t now_utime_us,
                                     uint64_t config = kConfig, const char** bad_field = nullptr) {
        dtn_checkpoint_params_t cp;
        dtn_checkpoint_default_params(&cp);
        return dtn_checkpoint_restore(&s, &p, &cp, config, now_utime_us, record.data(), record.size(), nullptr,
                                      bad_field);
    }
};

uint32_t le32(const std::vector<uint8_t>& b, size_t at) {
    return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 | uint32_t(b[at + 3]) << 24;
}

// Rewrites the CRC, so that a test reaches the check behind it.
void reseal(std::vector<uint8_t>& b) {
    const uint32_t crc = dtn_checkpoint_crc32(b.data(), kCrcAt);
    for (size_t i = 0; i < 4; ++i) b[kCrcAt + i] = uint8_t(crc >> (8 * i));
}

// A bridge 50 s into the ramp (activated at 300 s, written at 350 s), its record.
const int kWrittenCycle = 3500;
const int64_t kWrittenAt = kT0 + kWrittenCycle * 100000LL;
std::vector<uint8_t> mid_ramp_record() {
    Bridge b;
    b.run(0, kWrittenCycle + 1);
    REQUIRE(b.st.mode == DTN_MODE_ACTIVE);
    return b.save(kWrittenAt);
}

// A refused record leaves the bridge as dtn_bridge_init made it: what it would save is a fresh bridge's.
void check_refused(const std::vector<uint8_t>& record, dtn_checkpoint_outcome_t expected, int64_t now = kWrittenAt,
                   uint64_t config = kConfig) {
    Bridge fresh;
    const auto before = fresh.save(kWrittenAt);
    CHECK(fresh.restore(record, now, config) == expected);
    CHECK(fresh.save(kWrittenAt) == before);
    CHECK_FALSE(fresh.s.supervisor.active);
    CHECK_FALSE(fresh.s.started);
}

}  // namespace

TEST_CASE("checkpoint: CRC-32 and FNV-1a 64 give their published check values") {
    const char* digits = "123456789";
    // The CRC-32/ISO-HDLC check value (IEEE 802.3), and FNV-1a 64 of "" (its offset basis) and of "a".
    CHECK(dtn_checkpoint_crc32(reinterpret_cast<const uint8_t*>(digits), 9) == 0xCBF43926u);
    CHECK(dtn_checkpoint_fnv1a64(nullptr, 0) == 14695981039346656037ull);
    CHECK(dtn_checkpoint_fnv1a64(reinterpret_cast<const uint8_t*>("a"), 1) == 0xAF63DC4C8601EC8Cull);
}

TEST_CASE("checkpoint: the record's header is little-endian, DTNC, version 1, 436 bytes, its CRC last") {
    const auto r = mid_ramp_record();
    REQUIRE(r.size() == 436u);
    CHECK(std::memcmp(r.data(), "DTNC", 4) == 0);
    CHECK((r[4] | r[5] << 8) == 1);
    CHECK((r[6] | r[7] << 8) == 436);
    uint64_t id = 0, written = 0;
    for (int i = 7; i >= 0; --i) id = id << 8 | r[8 + size_t(i)];
    for (int i = 7; i >= 0; --i) written = written << 8 | r[16 + size_t(i)];
    CHECK(id == kConfig);
    CHECK(int64_t(written) == kWrittenAt);
    CHECK(le32(r, kCrcAt) == dtn_checkpoint_crc32(r.data(), kCrcAt));
    // Too small a buffer gets nothing.
    Bridge b;
    std::vector<uint8_t> small(DTN_CHECKPOINT_SIZE - 1);
    CHECK(dtn_checkpoint_save(&b.s, &b.p, kConfig, 0, small.data(), small.size()) == 0u);
}

TEST_CASE("checkpoint: a restored bridge saves the same record and goes on as the one that wrote it") {
    Bridge original;
    original.run(0, kWrittenCycle + 1);
    const auto record = original.save(kWrittenAt);
    Bridge resumed;
    // 5 s later (a reboot), well inside max_age = 60 s.
    const int gap = 50;
    REQUIRE(resumed.restore(record, kWrittenAt + gap * 100000LL) == DTN_CHECKPOINT_RESTORED);
    // Everything kept came back bit for bit: its record is the same bytes.
    CHECK(resumed.save(kWrittenAt) == record);
    CHECK(resumed.s.supervisor.active);
    CHECK(resumed.s.supervisor.activation_time == 300.0);
    CHECK(resumed.s.ramp.steps == original.s.ramp.steps);

    // Both bridges through the same 100 cycles after the gap: the law's outputs are the same
    // numbers (the same arithmetic on the same kept state: 1e-12 m/s and rad/s allow only rounding),
    // no new activation, and the activation time is the original one.
    const int k0 = kWrittenCycle + 1 + gap;
    for (int k = k0; k < k0 + 100; ++k) {
        original.run(k, k + 1);
        resumed.run(k, k + 1);
        REQUIRE(resumed.st.mode == DTN_MODE_ACTIVE);
        CHECK(resumed.st.activation_time == 300.0);
        CHECK(resumed.st.omega_e_desired == Approx(original.st.omega_e_desired).margin(1e-12));
        CHECK(resumed.st.speed_setpoint == Approx(original.st.speed_setpoint).margin(1e-12));
        CHECK(resumed.st.heading_setpoint == Approx(original.st.heading_setpoint).margin(1e-12));
    }
    // The bridge clock went on from its old origin: 355.0 s + 99 cycles.
    CHECK(resumed.s.time_s == Approx(original.s.time_s).margin(1e-9));
    CHECK(resumed.s.time_s == Approx(0.1 * (k0 + 99)).margin(1e-9));
}

TEST_CASE("checkpoint: an empty buffer or erased flash is no checkpoint") {
    check_refused({}, DTN_CHECKPOINT_NONE);
    check_refused(std::vector<uint8_t>(DTN_CHECKPOINT_SIZE, 0xFFu), DTN_CHECKPOINT_NONE);
}

TEST_CASE("checkpoint: a truncated or overlong buffer is refused as truncated") {
    auto r = mid_ramp_record();
    check_refused(std::vector<uint8_t>(r.begin(), r.begin() + 10), DTN_CHECKPOINT_TRUNCATED);  // inside the header
    check_refused(std::vector<uint8_t>(r.begin(), r.end() - 1), DTN_CHECKPOINT_TRUNCATED);     // one byte short
    r.push_back(0);
    check_refused(r, DTN_CHECKPOINT_TRUNCATED);  // one byte long
}

TEST_CASE("checkpoint: one flipped bit anywhere is a bad CRC") {
    const auto good = mid_ramp_record();
    for (size_t at : {size_t(24), size_t(100), size_t(300), kCrcAt - 1, kCrcAt, kCrcAt + 3}) {
        auto r = good;
        r[at] ^= 0x08u;
        INFO("byte " << at);
        check_refused(r, DTN_CHECKPOINT_BAD_CRC);
    }
}

TEST_CASE("checkpoint: another magic, another version, another configuration or law are refused") {
    auto r = mid_ramp_record();
    r[0] = 'X';
    reseal(r);
    check_refused(r, DTN_CHECKPOINT_NOT_A_CHECKPOINT);

    r = mid_ramp_record();
    r[4] = 2;  // version 2, resealed: the version is checked on its own, before the CRC
    reseal(r);
    check_refused(r, DTN_CHECKPOINT_WRONG_VERSION);

    check_refused(mid_ramp_record(), DTN_CHECKPOINT_OTHER_CONFIGURATION, kWrittenAt, kConfig ^ 1u);

    // The same configuration id but a bridge running another law (a caller whose id does not
    // cover the law): refused all the same.
    Bridge none(DTN_DETUNING_NONE);
    CHECK(none.restore(mid_ramp_record(), kWrittenAt) == DTN_CHECKPOINT_OTHER_CONFIGURATION);
    CHECK_FALSE(none.s.supervisor.active);
}

TEST_CASE("checkpoint: older than max_age, or written after now, is stale") {
    const auto r = mid_ramp_record();
    check_refused(r, DTN_CHECKPOINT_STALE, kWrittenAt + 60000001LL);  // 60 s + 1 us
    check_refused(r, DTN_CHECKPOINT_STALE, kWrittenAt - 1LL);         // 1 us in the future
    Bridge at_limit;
    dtn_checkpoint_params_t cp;
    dtn_checkpoint_default_params(&cp);
    dtn_real_t age = -1.0;
    CHECK(dtn_checkpoint_restore(&at_limit.s, &at_limit.p, &cp, kConfig, kWrittenAt + 60000000LL, r.data(), r.size(),
                                 &age, nullptr) == DTN_CHECKPOINT_RESTORED);  // exactly 60 s: still accepted
    CHECK(age == 60.0);
}

TEST_CASE("checkpoint: a sealed record with values no bridge writes is bad content") {
    auto r = mid_ramp_record();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::memcpy(&r[32], &nan, 8);  // time_s (offset 32, little-endian on this host)
    reseal(r);
    check_refused(r, DTN_CHECKPOINT_BAD_CONTENT);

    r = mid_ramp_record();
    const double one = 1.0;
    std::memcpy(&r[82], &one, 8);  // the speed integral z: with k_ui = 0 (this bridge) a bridge writes 0
    reseal(r);
    check_refused(r, DTN_CHECKPOINT_BAD_CONTENT);

    r = mid_ramp_record();
    r[407] = 7;  // the return to the mission's phase (offset 407, docs/faults.md): 0..2
    reseal(r);
    check_refused(r, DTN_CHECKPOINT_BAD_CONTENT);
}

// A refusal for bad content names the first value that failed (docs/faults.md, "bad content").
TEST_CASE("checkpoint: a record refused as bad content names its first failing value") {
    auto with_integral = [](Bridge& b) {
        b.p.speed.k_ui = 1e-4;  // the 6-DOF scenarios' bridge.speed.k_ui: z_max = 3 MN / ((m - a11) k_ui)
        REQUIRE(dtn_bridge_init(&b.s, &b.p) == DTN_OK);
    };
    Bridge original;
    with_integral(original);
    original.run(0, kWrittenCycle + 1);
    const double z_max = dtn_speed_controller_integral_bound(&original.p.speed);
    REQUIRE(z_max > 0.0);
    auto r = original.save(kWrittenAt);
    const double beyond = std::nextafter(z_max, 2.0 * z_max);  // the first double beyond the bound
    std::memcpy(&r[82], &beyond, 8);                           // the speed integral z (offset 82)
    reseal(r);
    Bridge fresh;
    with_integral(fresh);
    const char* field = "not written";
    CHECK(fresh.restore(r, kWrittenAt, kConfig, &field) == DTN_CHECKPOINT_BAD_CONTENT);
    REQUIRE(field != nullptr);
    CHECK(std::string(field) == "speed_integral");
    CHECK(fresh.s.speed.integral == 0.0);  // refused: the bridge is not touched

    // At the bound it is a value a bridge writes: restored, and no field named.
    std::memcpy(&r[82], &z_max, 8);
    reseal(r);
    Bridge at_bound;
    with_integral(at_bound);
    field = "not written";
    CHECK(at_bound.restore(r, kWrittenAt, kConfig, &field) == DTN_CHECKPOINT_RESTORED);
    CHECK(field == nullptr);

    // The other refusals of the bad-content case above, each with its field.
    r = mid_ramp_record();
    r[407] = 7;
    reseal(r);
    Bridge phase;
    CHECK(phase.restore(r, kWrittenAt, kConfig, &field) == DTN_CHECKPOINT_BAD_CONTENT);
    REQUIRE(field != nullptr);
    CHECK(std::string(field) == "mission_return.phase");
    r = mid_ramp_record();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::memcpy(&r[32], &nan, 8);
    reseal(r);
    Bridge not_finite;
    CHECK(not_finite.restore(r, kWrittenAt, kConfig, &field) == DTN_CHECKPOINT_BAD_CONTENT);
    REQUIRE(field != nullptr);
    CHECK(std::string(field) == "a value that is not finite");
}

TEST_CASE("checkpoint: written on the first cycle, every period, and on the activation") {
    Bridge b;
    dtn_checkpoint_params_t cp;
    dtn_checkpoint_default_params(&cp);
    CHECK(cp.period == 1.0);
    CHECK(cp.max_age == 60.0);
    dtn_checkpoint_state_t cs;
    REQUIRE(dtn_checkpoint_init(&cs, &cp) == DTN_OK);
    cp.period = 0.7;  // so that no periodic write falls on the activation at 300 s
    std::vector<double> times;
    for (int k = 0; k < 3010; ++k) {
        b.run(k, k + 1);
        if (dtn_checkpoint_due(&cs, &cp, &b.s)) times.push_back(b.s.time_s);
    }
    // Every 0.7 s from the first cycle (0 s) to 299.6 s: 429 records; the activation at 300.0 s
    // (0.4 s after the last one) one more, and the period counts from it: 300.7 s.
    REQUIRE(times.size() == 431u);
    CHECK(times[0] == 0.0);
    CHECK(times[1] == Approx(0.7).margin(1e-9));
    CHECK(times[428] == Approx(299.6).margin(1e-9));
    CHECK(times[429] == Approx(300.0).margin(1e-9));
    CHECK(times[430] == Approx(300.7).margin(1e-9));

    dtn_checkpoint_params_t bad = cp;
    bad.period = 0.0;
    CHECK(dtn_checkpoint_init(&cs, &bad) == DTN_ERR_RANGE);
    bad = cp;
    bad.max_age = std::numeric_limits<double>::infinity();
    CHECK(dtn_checkpoint_init(&cs, &bad) == DTN_ERR_NOT_FINITE);
}

TEST_CASE("checkpoint: every outcome has its own name") {
    CHECK(std::string(dtn_checkpoint_outcome_name(DTN_CHECKPOINT_RESTORED)) == "restored");
    CHECK(std::string(dtn_checkpoint_outcome_name(DTN_CHECKPOINT_NONE)) == "no checkpoint");
    CHECK(std::string(dtn_checkpoint_outcome_name(DTN_CHECKPOINT_TRUNCATED)) == "truncated");
    CHECK(std::string(dtn_checkpoint_outcome_name(DTN_CHECKPOINT_NOT_A_CHECKPOINT)) == "not a checkpoint");
    CHECK(std::string(dtn_checkpoint_outcome_name(DTN_CHECKPOINT_WRONG_VERSION)) == "wrong version");
    CHECK(std::string(dtn_checkpoint_outcome_name(DTN_CHECKPOINT_BAD_CRC)) == "bad CRC");
    CHECK(std::string(dtn_checkpoint_outcome_name(DTN_CHECKPOINT_OTHER_CONFIGURATION)) == "other configuration");
    CHECK(std::string(dtn_checkpoint_outcome_name(DTN_CHECKPOINT_STALE)) == "stale");
    CHECK(std::string(dtn_checkpoint_outcome_name(DTN_CHECKPOINT_BAD_CONTENT)) == "bad content");
}

// The speed loop's integral z (speed_controller.h): kept, so that a restarted loop asks for the
// thrust the ship was getting (on the 6-DOF ship z carries 1.1-1.4 MN of resistance in waves).
TEST_CASE("checkpoint: the speed loop's integral is kept, at offset 82, and the restarted loop goes on from it") {
    const double k_ui = 1e-4;  // the design value of the 6-DOF scenarios (bridge.speed.k_ui)
    auto with_integral = [k_ui](Bridge& b) {
        b.p.speed.k_ui = k_ui;
        REQUIRE(dtn_bridge_init(&b.s, &b.p) == DTN_OK);
    };
    Bridge original;
    with_integral(original);
    original.run(0, kWrittenCycle + 1);
    // 50 s into the ramp the constant 7.44 m/s measured is above the slowing set-point (7.04 m/s):
    // z = 9.928 m (the same arithmetic in every build: 1 mm only allows for its rounding).
    const double z = original.s.speed.integral;
    CHECK(z == Approx(9.928).margin(1e-3));
    const auto record = original.save(kWrittenAt);
    double z_in_record = 0.0;
    std::memcpy(&z_in_record, &record[82], 8);  // little-endian on this host, as the record
    CHECK(z_in_record == z);

    // Restored 5 s later: z back bit for bit, and not cleared by the first cycle's priming.
    Bridge resumed;
    with_integral(resumed);
    REQUIRE(resumed.restore(record, kWrittenAt + 50 * 100000LL) == DTN_CHECKPOINT_RESTORED);
    CHECK(resumed.s.speed.integral == z);
    CHECK(resumed.save(kWrittenAt) == record);

    // The same record with z = 0 (a loop that forgot it): on the first cycle after the gap the two
    // thrust demands differ by exactly the integral's thrust (m - a11) k_ui z (same u, u_d, u_d'),
    // here (m - a11) = 8.44e7 kg times 1e-4 1/s^2 times 9.93 m = 83.8 kN; 1 N allows for rounding in a
    // sum of MN terms.
    auto forgotten = record;
    const double zero = 0.0;
    std::memcpy(&forgotten[82], &zero, 8);
    reseal(forgotten);
    Bridge amnesic;
    with_integral(amnesic);
    REQUIRE(amnesic.restore(forgotten, kWrittenAt + 50 * 100000LL) == DTN_CHECKPOINT_RESTORED);
    const int k0 = kWrittenCycle + 1 + 50;
    const double n_before = resumed.s.speed.n_limiter.y;
    resumed.run(k0, k0 + 1);
    amnesic.run(k0, k0 + 1);
    const double integral_thrust = dtn_ship_model_surge_mass(&resumed.p.speed.ship) * k_ui * z;
    CHECK(integral_thrust == Approx(8.38e4).margin(0.01e4));
    CHECK(amnesic.st.thrust_demand - resumed.st.thrust_demand == Approx(integral_thrust).margin(1.0));
    // One step on, z is held exactly (this run is deterministic; it is not z + (u - u_d) dt =
    // z + 0.040): u - u_d = +0.40 m/s asks for less thrust, and the shaft set-point is already
    // going down at its rate limit n_dot_max (the demand n_cl below the limited n_d: stopped
    // downwards), so the conditional integration holds z (speed_controller.c, integrate). Not
    // the shaft limits or the propeller's minimum: those would raise the set-point-limit alarm.
    CHECK(n_before - resumed.s.speed.n_limiter.y == Approx(resumed.p.speed.n_dot_max * 0.1).margin(1e-9));
    CHECK((resumed.st.alarms & DTN_ALARM_SETPOINT_LIMIT) == 0u);
    CHECK(resumed.s.speed.integral == z);
}
