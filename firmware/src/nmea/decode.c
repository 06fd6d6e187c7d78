/* NMEA 0183 sensor sentences into sample readings (nmea_decode.h): the one
 * table of units and signs, the validity rules of each sentence. */
#include "detune/nmea_decode.h"

#include <string.h>

#include "../math/real_math.h"
#include "detune/angle.h"
#include "nmea_private.h"

typedef enum {
    S_HDT,
    S_THS,
    S_ROT,
    S_VBW,
    S_VHW,
    S_GGA,
    S_RMC,
    S_VTG,
    S_VTG_LEGACY,
    S_RSA,
    S_RPM,
    S_HRM,
    S_PSXN20,
    S_PSXN23,
    S_PSXN24,
    S_UNKNOWN
} sentence_kind_t;

/* value indices of the MRU and GNSS readings (nmea_decode.h) */
#define MRU_ROLL  0
#define MRU_PITCH 1
#define MRU_HEAVE 2
#define MRU_P     3
#define MRU_Q     4
#define MRU_R     5
#define GNSS_SOG  2
#define GNSS_COG  3

#define DEG                DTN_R(0.017453292519943295) /* rad per degree */
#define DEG_PER_MIN        DTN_R(2.908882086657216e-4) /* rad/s per deg/min */
#define KNOT               DTN_R(0.5144444444444445)   /* m/s per knot (1852 m / 3600 s) */
#define RPM                DTN_R(0.016666666666666666) /* rev/s per rev/min */
#define METRE              DTN_R(1.0)
#define RUDDER_FROM_PARAMS DTN_R(0.0) /* scale taken from params.rudder_scale */

/* Every unit and sign convention of the sentences read is converted once, in
 * the table CONVERSIONS of convert_all() below:
 * SI value = scale * field value. Signs, against the bridge's body frame
 * (x forward, y starboard, z down):
 *   HDT/THS/RMC/VTG headings and courses: degrees clockwise from true north = +psi;
 *   ROT: negative bow to port, so positive bow to starboard = +r (about z down);
 *   VBW/VHW: longitudinal speed, negative astern = +u;
 *   PSXN,23 (Seapath): roll positive port up = starboard down = +phi; pitch
 *     positive bow up = +theta (about y starboard); heave positive down = +z;
 *   PSXN,24: roll, pitch, yaw rates in the same senses = +p, +q, +r;
 *   HRM: heel positive starboard (down) = +phi;
 *   RSA: positive starboard; the bridge's rudder angle is positive to port:
 *     the sign (and calibration) is the ship's rudder_scale;
 *   RPM: negative counter-clockwise, kept as sent (rev/s).
 * `required`: an empty field refuses the sentence; otherwise the value is
 * simply not present. raw_min/raw_max bound the field as written. */
typedef struct {
    sentence_kind_t kind;
    int field;
    int value;
    dtn_real_t scale;
    dtn_real_t raw_min, raw_max;
    bool required;
    bool wraps; /* an angle put into (-pi, pi] */
} conversion_t;

static sentence_kind_t standard_kind(const dtn_nmea_sentence_t *s)
{
    sentence_kind_t kind = S_UNKNOWN;
    if (dtn_nmea_is(s, "HDT")) {
        kind = S_HDT;
    } else if (dtn_nmea_is(s, "THS")) {
        kind = S_THS;
    } else if (dtn_nmea_is(s, "ROT")) {
        kind = S_ROT;
    } else if (dtn_nmea_is(s, "VBW")) {
        kind = S_VBW;
    } else if (dtn_nmea_is(s, "VHW")) {
        kind = S_VHW;
    } else if (dtn_nmea_is(s, "GGA")) {
        kind = S_GGA;
    } else if (dtn_nmea_is(s, "RMC")) {
        kind = S_RMC;
    } else if (dtn_nmea_is(s, "VTG")) {
        kind = (s->field_count == 4) ? S_VTG_LEGACY : S_VTG; /* pre-3.01: four fields, no unit letters */
    } else if (dtn_nmea_is(s, "RSA")) {
        kind = S_RSA;
    } else if (dtn_nmea_is(s, "RPM")) {
        kind = S_RPM;
    } else if (dtn_nmea_is(s, "HRM")) {
        kind = S_HRM;
    } else {
        kind = S_UNKNOWN;
    }
    return kind;
}

static sentence_kind_t kind_of(const dtn_nmea_sentence_t *s)
{
    if (!s->proprietary) {
        const char start = s->start;
        return (start == '$') ? standard_kind(s) : S_UNKNOWN;
    }
    const uint8_t length = (s->field_count >= 1) ? s->field[0].length : 0u;
    if (!dtn_nmea_text_equal(s->formatter, "SXN") || length != 2u) {
        return S_UNKNOWN;
    }
    const char a = s->field[0].text[0];
    const char b = s->field[0].text[1];
    if (a != '2') {
        return S_UNKNOWN;
    }
    sentence_kind_t kind = S_UNKNOWN;
    if (b == '0') {
        kind = S_PSXN20;
    } else if (b == '3') {
        kind = S_PSXN23;
    } else if (b == '4') {
        kind = S_PSXN24;
    } else {
        kind = S_UNKNOWN; /* PSXN,21 events, 22 gyro calibration, ...: not read */
    }
    return kind;
}

static int channel_of_kind(sentence_kind_t kind)
{
    static const int channels[] = {/* in the order of sentence_kind_t */
                                   DTN_INPUT_GYRO,     DTN_INPUT_GYRO,   DTN_INPUT_MRU,   DTN_INPUT_SPEEDLOG,
                                   DTN_INPUT_SPEEDLOG, DTN_INPUT_GNSS,   DTN_INPUT_GNSS,  DTN_INPUT_GNSS,
                                   DTN_INPUT_GNSS,     DTN_INPUT_RUDDER, DTN_INPUT_SHAFT, DTN_INPUT_MRU,
                                   DTN_INPUT_MRU,      DTN_INPUT_MRU,    DTN_INPUT_MRU,   DTN_NMEA_CHANNEL_UNKNOWN};
    return channels[kind];
}

int dtn_nmea_channel_of(const dtn_nmea_sentence_t *sentence)
{
    return channel_of_kind(kind_of(sentence));
}

void dtn_nmea_value_range(dtn_input_channel_t channel, int value, dtn_real_t *min, dtn_real_t *max)
{
    /* What the sentences can carry (the CONVERSIONS' raw bounds in SI), not
     * what is plausible for a ship: that is the input monitor's judgement. */
    static const dtn_real_t bound[DTN_INPUT_COUNT][DTN_INPUT_MAX_VALUES] = {
        {DTN_PI, DTN_R(1.5707963267948966), DTN_R(99.0), DTN_TWO_PI, DTN_TWO_PI, DTN_TWO_PI},
        {DTN_PI, DTN_R(0.0), DTN_R(0.0), DTN_R(0.0), DTN_R(0.0), DTN_R(0.0)},
        {DTN_R(99.0) * KNOT, DTN_R(0.0), DTN_R(0.0), DTN_R(0.0), DTN_R(0.0), DTN_R(0.0)},
        {DTN_R(2.1e7), DTN_R(2.1e7), DTN_R(99.0) * KNOT, DTN_PI, DTN_R(0.0), DTN_R(0.0)},
        {DTN_R(9999.0) * RPM, DTN_R(0.0), DTN_R(0.0), DTN_R(0.0), DTN_R(0.0), DTN_R(0.0)},
        {DTN_R(1.5707963267948966), DTN_R(0.0), DTN_R(0.0), DTN_R(0.0), DTN_R(0.0), DTN_R(0.0)}};
    /* One unsigned comparison: an enum may be unsigned (arm-none-eabi's short enums). */
    const bool valid =
        (unsigned)channel < (unsigned)DTN_INPUT_COUNT && value >= 0 && value < dtn_input_value_count(channel);
    *max = valid ? bound[channel][value] : DTN_R(0.0);
    *min = (valid && !(channel == DTN_INPUT_GNSS && value == GNSS_SOG)) ? -*max : DTN_R(0.0);
}

/* `e` if it is a failure; else OK if `ok`, `otherwise` if not. */
static dtn_nmea_error_t first_error(dtn_nmea_error_t e, bool ok, dtn_nmea_error_t otherwise)
{
    dtn_nmea_error_t result = e;
    if (e == DTN_NMEA_OK) {
        result = ok ? DTN_NMEA_OK : otherwise;
    }
    return result;
}

/* A status field: A valid, V invalid. */
static dtn_nmea_error_t status_field(const dtn_nmea_sentence_t *s, int index)
{
    char c = '\0';
    const dtn_nmea_error_t e = dtn_nmea_field_char(s, index, &c);
    if (e != DTN_NMEA_OK) {
        return e;
    }
    dtn_nmea_error_t result = DTN_NMEA_ERR_FIELD_SYNTAX;
    if (c == 'A') {
        result = DTN_NMEA_OK;
    } else if (c == 'V') {
        result = DTN_NMEA_ERR_STATUS_INVALID;
    } else {
        result = DTN_NMEA_ERR_FIELD_SYNTAX;
    }
    return result;
}

/* A unit or reference letter that must be `expected`. */
static dtn_nmea_error_t unit_field(const dtn_nmea_sentence_t *s, int index, char expected)
{
    char c = '\0';
    const dtn_nmea_error_t e = dtn_nmea_field_char(s, index, &c);
    return first_error(e, c == expected, DTN_NMEA_ERR_UNIT);
}

/* A GNSS mode indicator (NMEA 2.3+): autonomous, differential, float RTK,
 * precise, RTK are fixes; estimated, manual, simulated, no fix are not. */
static dtn_nmea_error_t gnss_mode_field(const dtn_nmea_sentence_t *s, int index)
{
    char c = '\0';
    const dtn_nmea_error_t e = dtn_nmea_field_char(s, index, &c);
    if (e != DTN_NMEA_OK) {
        return e;
    }
    return first_error(e, c == 'A' || c == 'D' || c == 'F' || c == 'P' || c == 'R', DTN_NMEA_ERR_STATUS_INVALID);
}

/* RMC: the mode (field 11), where sent, overrides the status (field 1). */
static dtn_nmea_error_t rmc_valid(const dtn_nmea_sentence_t *s)
{
    return dtn_nmea_field_present(s, 11) ? gnss_mode_field(s, 11) : status_field(s, 1);
}

/* GGA quality: 1 GPS, 2 DGPS, 3 PPS, 4 RTK, 5 float RTK are fixes; 0 none,
 * 6 dead reckoning, 7 manual, 8 simulation are not. */
static dtn_nmea_error_t gga_valid(const dtn_nmea_sentence_t *s)
{
    uint32_t q = 0u;
    const dtn_nmea_error_t e = dtn_nmea_field_uint(s, 5, 9u, &q);
    return first_error(e, q >= 1u && q <= 5u, DTN_NMEA_ERR_STATUS_INVALID);
}

static dtn_nmea_error_t vtg_valid(const dtn_nmea_sentence_t *s)
{
    dtn_nmea_error_t e = unit_field(s, 1, 'T');
    if (e == DTN_NMEA_OK) {
        e = unit_field(s, 5, 'N');
    }
    if (e == DTN_NMEA_OK && dtn_nmea_field_present(s, 8)) {
        e = gnss_mode_field(s, 8);
    }
    return e;
}

/* RPM: source S(haft), the configured shaft, status A. */
static dtn_nmea_error_t rpm_valid(const dtn_nmea_sentence_t *s, const dtn_nmea_decode_params_t *p)
{
    char source = '\0';
    uint32_t number = 0u;
    dtn_nmea_error_t e = dtn_nmea_field_char(s, 0, &source);
    if (e == DTN_NMEA_OK) {
        e = dtn_nmea_field_uint(s, 1, 99u, &number);
    }
    if (e == DTN_NMEA_OK && (source != 'S' || number != p->shaft_number)) {
        e = DTN_NMEA_ERR_SOURCE;
    }
    return (e == DTN_NMEA_OK) ? status_field(s, 4) : e;
}

/* Seapath attitude and rates: refused while the last PSXN,20 says roll/pitch invalid. */
static dtn_nmea_error_t seapath_valid(const dtn_nmea_decode_state_t *state)
{
    return (state->seapath_attitude_quality == 2) ? DTN_NMEA_ERR_STATUS_INVALID : DTN_NMEA_OK;
}

/* THS mode: only A (autonomous) is a measured heading; E estimated, M manual,
 * S simulator and V invalid are not. */
static dtn_nmea_error_t ths_valid(const dtn_nmea_sentence_t *s)
{
    char c = '\0';
    const dtn_nmea_error_t e = dtn_nmea_field_char(s, 1, &c);
    return first_error(e, c == 'A', DTN_NMEA_ERR_STATUS_INVALID);
}

static dtn_nmea_error_t check_validity(const dtn_nmea_decode_state_t *state, const dtn_nmea_decode_params_t *p,
                                       sentence_kind_t kind, const dtn_nmea_sentence_t *s)
{
    dtn_nmea_error_t e = DTN_NMEA_OK; /* legacy VTG has no status; PSXN,20 is read apart */
    switch (kind) {
    case S_HDT:
        e = unit_field(s, 1, 'T');
        break;
    case S_THS:
        e = ths_valid(s);
        break;
    case S_ROT:
        e = status_field(s, 1);
        break;
    case S_VBW:
        e = status_field(s, 2);
        break;
    case S_VHW:
        e = unit_field(s, 5, 'N');
        break;
    case S_GGA:
        e = gga_valid(s);
        break;
    case S_RMC:
        e = rmc_valid(s);
        break;
    case S_VTG:
        e = vtg_valid(s);
        break;
    case S_RSA:
        e = status_field(s, 1);
        break;
    case S_RPM:
        e = rpm_valid(s, p);
        break;
    case S_HRM:
        e = status_field(s, 4);
        break;
    case S_PSXN23:
        e = seapath_valid(state);
        break;
    case S_PSXN24:
        e = seapath_valid(state);
        break;
    default:
        break;
    }
    return e;
}

/* One row of CONVERSIONS applied to `s`, into `reading`. */
static dtn_nmea_error_t convert(const conversion_t *row, const dtn_nmea_decode_params_t *p,
                                const dtn_nmea_sentence_t *s, dtn_nmea_reading_t *reading)
{
    dtn_real_t raw = DTN_R(0.0);
    const dtn_nmea_error_t e = dtn_nmea_field_real(s, row->field, &raw);
    if (e == DTN_NMEA_ERR_FIELD_EMPTY && !row->required) {
        return DTN_NMEA_OK; /* not available: not present, never 0 */
    }
    if (e != DTN_NMEA_OK) {
        return e;
    }
    if (raw < row->raw_min || raw > row->raw_max) {
        return DTN_NMEA_ERR_FIELD_RANGE;
    }
    const dtn_real_t scale = (row->scale == RUDDER_FROM_PARAMS) ? p->rudder_scale : row->scale;
    dtn_real_t v = raw * scale;
    v = row->wraps ? dtn_wrap_pi(v) : v;
    dtn_real_t min = DTN_R(0.0), max = DTN_R(0.0);
    dtn_nmea_value_range(reading->channel, row->value, &min, &max);
    if (!(v >= min && v <= max)) {
        return DTN_NMEA_ERR_FIELD_RANGE;
    }
    reading->value[row->value] = v;
    reading->present |= 1u << (unsigned)row->value;
    return DTN_NMEA_OK;
}

static dtn_nmea_error_t convert_all(sentence_kind_t kind, const dtn_nmea_decode_params_t *p,
                                    const dtn_nmea_sentence_t *s, dtn_nmea_reading_t *reading)
{
    static const conversion_t CONVERSIONS[] = {
        {S_HDT, 0, 0, DEG, DTN_R(0.0), DTN_R(360.0), true, true},
        {S_THS, 0, 0, DEG, DTN_R(0.0), DTN_R(360.0), true, true},
        {S_ROT, 0, MRU_R, DEG_PER_MIN, DTN_R(-3600.0), DTN_R(3600.0), true, false},
        {S_VBW, 0, 0, KNOT, DTN_R(-99.0), DTN_R(99.0), true, false},
        {S_VHW, 4, 0, KNOT, DTN_R(-99.0), DTN_R(99.0), true, false},
        {S_RMC, 6, GNSS_SOG, KNOT, DTN_R(0.0), DTN_R(99.0), false, false},
        {S_RMC, 7, GNSS_COG, DEG, DTN_R(0.0), DTN_R(360.0), false, true},
        {S_VTG, 4, GNSS_SOG, KNOT, DTN_R(0.0), DTN_R(99.0), false, false},
        {S_VTG, 0, GNSS_COG, DEG, DTN_R(0.0), DTN_R(360.0), false, true},
        {S_VTG_LEGACY, 2, GNSS_SOG, KNOT, DTN_R(0.0), DTN_R(99.0), false, false},
        {S_VTG_LEGACY, 0, GNSS_COG, DEG, DTN_R(0.0), DTN_R(360.0), false, true},
        {S_RSA, 0, 0, RUDDER_FROM_PARAMS, DTN_R(-90.0), DTN_R(90.0), true, false},
        {S_RPM, 2, 0, RPM, DTN_R(-9999.0), DTN_R(9999.0), true, false},
        {S_HRM, 0, MRU_ROLL, DEG, DTN_R(-180.0), DTN_R(180.0), true, false},
        {S_PSXN23, 1, MRU_ROLL, DEG, DTN_R(-180.0), DTN_R(180.0), true, false},
        {S_PSXN23, 2, MRU_PITCH, DEG, DTN_R(-90.0), DTN_R(90.0), true, false},
        {S_PSXN23, 4, MRU_HEAVE, METRE, DTN_R(-99.0), DTN_R(99.0), false, false},
        {S_PSXN24, 1, MRU_P, DEG, DTN_R(-360.0), DTN_R(360.0), true, false},
        {S_PSXN24, 2, MRU_Q, DEG, DTN_R(-360.0), DTN_R(360.0), true, false},
        {S_PSXN24, 3, MRU_R, DEG, DTN_R(-360.0), DTN_R(360.0), true, false},
    };
    for (int i = 0; i < (int)(sizeof CONVERSIONS / sizeof CONVERSIONS[0]); ++i) {
        if (CONVERSIONS[i].kind == kind) {
            const dtn_nmea_error_t e = convert(&CONVERSIONS[i], p, s, reading);
            if (e != DTN_NMEA_OK) {
                return e;
            }
        }
    }
    return DTN_NMEA_OK;
}

/* PSXN,20: qualities 0 normal, 1 reduced, 2 invalid of horizontal position,
 * height, heading, roll/pitch; the bridge keeps the roll/pitch one. */
static dtn_nmea_error_t read_seapath_quality(dtn_nmea_decode_state_t *state, const dtn_nmea_sentence_t *s)
{
    uint32_t quality[4] = {0u, 0u, 0u, 0u};
    for (int i = 0; i < 4; ++i) {
        const dtn_nmea_error_t e = dtn_nmea_field_uint(s, i + 1, 2u, &quality[i]);
        if (e != DTN_NMEA_OK) {
            return e;
        }
    }
    state->seapath_attitude_quality = (int)quality[3];
    return DTN_NMEA_OK;
}

dtn_nmea_error_t dtn_nmea_decode(dtn_nmea_decode_state_t *state, const dtn_nmea_decode_params_t *params,
                                 const dtn_nmea_sentence_t *sentence, dtn_nmea_reading_t *reading)
{
    const sentence_kind_t kind = kind_of(sentence);
    if (kind == S_UNKNOWN) {
        return DTN_NMEA_ERR_UNKNOWN_SENTENCE;
    }
    dtn_nmea_reading_t r;
    memset(&r, 0, sizeof r);
    r.channel = (dtn_input_channel_t)channel_of_kind(kind);
    dtn_nmea_error_t e = check_validity(state, params, kind, sentence);
    if (e == DTN_NMEA_OK && kind == S_PSXN20) {
        e = read_seapath_quality(state, sentence);
    } else if (e == DTN_NMEA_OK && (kind == S_GGA || kind == S_RMC)) {
        e = dtn_nmea_decode_position(state, sentence, (kind == S_GGA) ? 1 : 2, &r);
    } else {
        /* the other kinds carry no position */
    }
    if (e == DTN_NMEA_OK) {
        e = convert_all(kind, params, sentence, &r);
    }
    if (e == DTN_NMEA_OK && r.present == 0u && kind != S_PSXN20) {
        e = DTN_NMEA_ERR_FIELD_EMPTY; /* e.g. a VTG with every field empty */
    }
    if (e == DTN_NMEA_OK) {
        *reading = r;
    }
    return e;
}
