// libFuzzer target: the firmware's NMEA input path and the writes it triggers.
// Input bytes -> [mode byte][params bytes] then either
//   mode even: a serial stream, split at LF, each line to dtn_nmea_read_sentence;
//   mode odd:  an IEC 61162-450 datagram (the `UdPbC\0` header prepended when
//              the mode's bit 1 is set), read line by line with
//              dtn_nmea450_next_line, each accepted sentence to the same path.
// Properties (the parser's contract, docs/nmea.md):
//   - never a crash, ASan/UBSan see nothing;
//   - a refused sentence leaves the samples bit for bit as they were;
//   - every value a sentence decodes to is finite and inside
//     dtn_nmea_value_range of its channel and value, and so is every sample;
//   - every sentence the bridge then writes (HTC from the decoded heading and
//     rudder, $PDTN,SSP from the shaft speed, $PDTN,STA, ALF of every alert that
//     changed, ALC, HBT, ARC for a refused ACN) is at most 82 characters,
//     re-parses with dtn_nmea_parse (so its checksum is correct) or is refused by
//     the writer with an error code (never a partial sentence).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "detune/nmea_alert.h"
#include "detune/nmea_decode.h"
#include "detune/nmea_encode.h"
#include "detune/nmea_tag_block.h"

namespace {

[[noreturn]] void fail(const char* what, const char* line, size_t n) {
    std::fprintf(stderr, "fuzz_nmea: %s: '%.*s'\n", what, static_cast<int>(n), line);
    std::abort();
}

void check_written(dtn_nmea_error_t e, const char* b, size_t n, const char* what) {
    if (e != DTN_NMEA_OK) {
        if (n != 0) fail("a refused write reported a length", what, std::strlen(what));
        return;
    }
    if (n > DTN_NMEA_MAX_LENGTH) fail("a written sentence is over 82 characters", b, n);
    dtn_nmea_sentence_t s;
    if (dtn_nmea_parse(b, n, &s) != DTN_NMEA_OK) fail("a written sentence does not re-parse", b, n);
}

void check_value(dtn_input_channel_t ch, int i, double v, const char* line, size_t n) {
    dtn_real_t lo, hi;
    dtn_nmea_value_range(ch, i, &lo, &hi);
    if (!std::isfinite(v) || v < lo || v > hi) fail("a value outside its range", line, n);
}

void check_samples(const dtn_bridge_inputs_t& in, const char* line, size_t n) {
    const double mru[] = {in.mru.roll,      in.mru.pitch,      in.mru.heave,
                          in.mru.roll_rate, in.mru.pitch_rate, in.mru.yaw_rate};
    for (int i = 0; i < 6; ++i) check_value(DTN_INPUT_MRU, i, mru[i], line, n);
    const double gnss[] = {in.gnss.north, in.gnss.east, in.gnss.sog, in.gnss.cog};
    for (int i = 0; i < 4; ++i) check_value(DTN_INPUT_GNSS, i, gnss[i], line, n);
    check_value(DTN_INPUT_GYRO, 0, in.gyro.heading, line, n);
    check_value(DTN_INPUT_SPEEDLOG, 0, in.speedlog.speed, line, n);
    check_value(DTN_INPUT_SHAFT, 0, in.shaft.shaft_speed, line, n);
    check_value(DTN_INPUT_RUDDER, 0, in.rudder.angle, line, n);
}

struct Path {
    dtn_nmea_decode_params_t params;
    dtn_nmea_decode_state_t state;
    dtn_nmea_counters_t counters;
    dtn_bridge_inputs_t inputs;
    dtn_nmea_alerts_t alerts;
    int64_t utime = 0;
};

// The writes a cycle of the bridge would make with what was decoded.
void write_all(Path& p, uint32_t alarms) {
    char b[DTN_NMEA_MAX_LENGTH + 8];
    size_t n = 0;
    check_written(dtn_nmea_write_htc_heading(b, sizeof b, &n, "II", p.inputs.gyro.heading, 0.6), b, n, "HTC H");
    check_written(dtn_nmea_write_htc_rudder(b, sizeof b, &n, "II", p.inputs.rudder.angle, 0.6), b, n, "HTC R");
    check_written(dtn_nmea_write_shaft_setpoint(b, sizeof b, &n, 0, p.inputs.shaft.shaft_speed, true), b, n, "SSP");
    dtn_bridge_status_t st;
    std::memset(&st, 0, sizeof st);
    st.mode = (alarms & 1u) ? DTN_MODE_ACTIVE : DTN_MODE_MONITOR;
    st.alarms = alarms;
    st.roll_amplitude = p.inputs.mru.roll;
    st.omega_e_estimate = p.inputs.mru.yaw_rate;
    st.freq_ratio_estimate = p.inputs.gnss.north;  // up to 2.1e7: the widest field
    st.speed_setpoint = p.inputs.speedlog.speed;
    st.heading_setpoint = p.inputs.gnss.cog;
    check_written(dtn_nmea_write_status(b, sizeof b, &n, &st), b, n, "STA");
    const uint32_t changed = dtn_nmea_alerts_update(&p.alerts, alarms, st.mode, p.utime);
    for (int i = 0; i < DTN_NMEA_ALERT_COUNT; ++i) {
        if (changed & (1u << i)) check_written(dtn_nmea_write_alf(&p.alerts, i, "II", b, sizeof b, &n), b, n, "ALF");
    }
    int pages = 1;
    for (int page = 0; page < pages; ++page) {
        check_written(dtn_nmea_write_alc(&p.alerts, page, "II", b, sizeof b, &n, &pages), b, n, "ALC");
    }
    check_written(dtn_nmea_write_hbt(&p.alerts, 30, "II", b, sizeof b, &n), b, n, "HBT");
}

// An ACN line: applied to the alerts, ARC written if refused, ALF if changed.
void command(Path& p, const char* line, size_t n) {
    dtn_nmea_sentence_t s;
    dtn_nmea_alert_command_t c;
    if (dtn_nmea_parse(line, n, &s) != DTN_NMEA_OK || dtn_nmea_read_acn(&s, &c) != DTN_NMEA_OK) return;
    char b[DTN_NMEA_MAX_LENGTH + 8];
    size_t len = 0;
    uint32_t changed = 0;
    if (!dtn_nmea_alerts_command(&p.alerts, &c, p.utime, &changed)) {
        check_written(dtn_nmea_write_arc(&c, p.utime, "II", b, sizeof b, &len), b, len, "ARC");
    }
    for (int i = 0; i < DTN_NMEA_ALERT_COUNT; ++i) {
        if (changed & (1u << i))
            check_written(dtn_nmea_write_alf(&p.alerts, i, "II", b, sizeof b, &len), b, len, "ALF");
    }
}

void sentence(Path& p, const char* line, size_t n, uint32_t alarms) {
    // decoded values straight from the decoder, checked before they reach a sample
    dtn_nmea_sentence_t s;
    if (dtn_nmea_parse(line, n, &s) == DTN_NMEA_OK) {
        dtn_nmea_decode_state_t probe = p.state;
        dtn_nmea_reading_t r;
        if (dtn_nmea_decode(&probe, &p.params, &s, &r) == DTN_NMEA_OK) {
            for (int i = 0; i < DTN_INPUT_MAX_VALUES; ++i) {
                if (r.present & (1u << i)) check_value(r.channel, i, r.value[i], line, n);
            }
        }
    }
    const dtn_bridge_inputs_t before = p.inputs;
    p.utime += 100000;
    if (dtn_nmea_read_sentence(&p.state, &p.params, line, n, p.utime, &p.inputs, &p.counters) != DTN_NMEA_OK &&
        std::memcmp(&before, &p.inputs, sizeof before) != 0) {
        fail("a refused sentence changed a sample", line, n);
    }
    check_samples(p.inputs, line, n);
    command(p, line, n);
    write_all(p, alarms);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 4) return 0;
    Path p;
    dtn_nmea_decode_default_params(&p.params);
    // params among valid ones: reference latitude/longitude in 1 deg steps, a scale, a shaft
    p.params.reference_latitude = (static_cast<int>(data[1] % 181) - 90) * 3.14159265358979323846 / 180.0;
    p.params.reference_longitude = (static_cast<int>(data[2]) * 360 / 255 - 180) * 3.14159265358979323846 / 180.0;
    p.params.rudder_scale = ((data[3] & 1u) ? 1.0 : -1.0) * (1 + (data[3] >> 1) % 8) * 3.14159265358979323846 / 180.0;
    p.params.shaft_number = data[3] >> 4;
    if (dtn_nmea_decode_init(&p.state, &p.params) != DTN_OK) std::abort();
    std::memset(&p.counters, 0, sizeof p.counters);
    std::memset(&p.inputs, 0, sizeof p.inputs);
    dtn_nmea_alerts_init(&p.alerts);
    const uint32_t alarms = static_cast<uint32_t>(data[0]) * 0x01010101u;
    const char* text = reinterpret_cast<const char*>(data + 4);
    const size_t n = size - 4;
    if ((data[0] & 1u) == 0) {
        size_t begin = 0;
        for (size_t i = 0; i <= n; ++i) {
            if (i == n || text[i] == '\n') {
                const size_t end = (i < n) ? i + 1 : i;
                if (end > begin) sentence(p, text + begin, end - begin, alarms);
                begin = end;
            }
        }
        return 0;
    }
    static char datagram[65536 + 6];
    size_t len = 0;
    if (data[0] & 2u) {
        std::memcpy(datagram, "UdPbC\0", 6);
        len = 6;
    }
    const size_t take = n < 65536 ? n : 65536;
    std::memcpy(datagram + len, text, take);
    len += take;
    if (dtn_nmea450_check_header(datagram, len) != DTN_NMEA_OK) return 0;
    size_t offset = DTN_NMEA450_HEADER_LENGTH;
    dtn_nmea450_line_t line;
    dtn_nmea_error_t e;
    while (dtn_nmea450_next_line(datagram, len, &offset, &line, &e)) {
        if (offset > len) std::abort();
        if (e == DTN_NMEA_OK) {
            if (line.sentence < datagram || line.sentence + line.sentence_length > datagram + len) std::abort();
            sentence(p, line.sentence, line.sentence_length, alarms);
        }
    }
    return 0;
}
