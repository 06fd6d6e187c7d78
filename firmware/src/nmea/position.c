/* GNSS positions (ddmm.mmmm, dddmm.mmmm + hemisphere) to the bridge's local
 * north/east frame: the plane tangent to the WGS-84 ellipsoid at a reference
 * point (nmea_decode.h). */
#include <string.h>

#include "../math/real_math.h"
#include "nmea_private.h"

#define WGS84_A           DTN_R(6378137.0)            /* m, semi-major axis */
#define WGS84_E2          DTN_R(6.69437999014e-3)     /* first eccentricity squared, f (2 - f) */
#define RAD_PER_MINUTE    DTN_R(2.908882086657216e-4) /* pi / 10800 */
#define MINUTES_HALF_TURN 10800                       /* 180 deg */

void dtn_nmea_position_init(dtn_nmea_decode_state_t *state, const dtn_nmea_decode_params_t *params)
{
    const dtn_real_t angle[2] = {params->reference_latitude, params->reference_longitude};
    for (int i = 0; i < 2; ++i) {
        const dtn_real_t degrees = angle[i] * DTN_R(180.0) / DTN_PI;
        state->reference_degrees[i] = (int32_t)degrees; /* toward zero: minutes keep the sign */
        state->reference_minutes[i] = (degrees - (dtn_real_t)state->reference_degrees[i]) * DTN_R(60.0);
    }
    const dtn_real_t s = DTN_SIN(params->reference_latitude);
    const dtn_real_t w = DTN_R(1.0) - WGS84_E2 * s * s;
    state->normal_radius = WGS84_A / DTN_SQRT(w);
    state->reference_latitude = params->reference_latitude;
}

/* An angle field and its hemisphere letter, as whole degrees and minutes with
 * the hemisphere's sign. `degree_digits_max`: 90 or 180. */
static dtn_nmea_error_t read_angle(const dtn_nmea_sentence_t *s, int index, int32_t max_degrees, char positive,
                                   char negative, int32_t *degrees, dtn_real_t *minutes)
{
    static const int64_t POWER_OF_TEN[19] = {1,
                                             10,
                                             100,
                                             1000,
                                             10000,
                                             100000,
                                             1000000,
                                             10000000,
                                             100000000,
                                             1000000000,
                                             10000000000,
                                             100000000000,
                                             1000000000000,
                                             10000000000000,
                                             100000000000000,
                                             1000000000000000,
                                             10000000000000000,
                                             100000000000000000,
                                             1000000000000000000};
    if (index + 1 >= s->field_count) {
        return DTN_NMEA_ERR_FIELD_COUNT;
    }
    dtn_nmea_decimal_t d;
    dtn_nmea_error_t e = dtn_nmea_field_decimal(s->field[index], &d);
    char hemisphere = '\0';
    if (e == DTN_NMEA_OK) {
        e = dtn_nmea_field_char(s, index + 1, &hemisphere);
    }
    if (e != DTN_NMEA_OK) {
        return e;
    }
    const char first = s->field[index].text[0]; /* the field is not empty */
    if (d.negative || (hemisphere != positive && hemisphere != negative) || first == '+') {
        return DTN_NMEA_ERR_FIELD_SYNTAX;
    }
    const int64_t whole = d.digits / POWER_OF_TEN[d.scale]; /* dddmm */
    const int64_t fraction = d.digits % POWER_OF_TEN[d.scale];
    const int64_t whole_minutes = whole % 100;
    const dtn_real_t m = (dtn_real_t)whole_minutes + (dtn_real_t)fraction / (dtn_real_t)POWER_OF_TEN[d.scale];
    if (whole / 100 > (int64_t)max_degrees || m >= DTN_R(60.0) ||
        (whole / 100 == (int64_t)max_degrees && m > DTN_R(0.0))) {
        return DTN_NMEA_ERR_FIELD_RANGE;
    }
    int32_t sign = 1;
    if (hemisphere == negative) {
        sign = -1;
    }
    *degrees = sign * (int32_t)(whole / 100);
    *minutes = (dtn_real_t)sign * m;
    return DTN_NMEA_OK;
}

/* The signed difference angle - reference in minutes of arc: whole degrees in
 * integers, so only the minutes (below 60) pass through dtn_real_t. */
static dtn_real_t minutes_from_reference(int32_t degrees, dtn_real_t minutes, int32_t ref_degrees,
                                         dtn_real_t ref_minutes, bool wraps)
{
    int32_t whole = (degrees - ref_degrees) * 60;
    if (wraps && whole > MINUTES_HALF_TURN) {
        whole -= 2 * MINUTES_HALF_TURN; /* across the antimeridian */
    } else if (wraps && whole < -MINUTES_HALF_TURN) {
        whole += 2 * MINUTES_HALF_TURN;
    } else {
        /* already the short way round */
    }
    return (dtn_real_t)whole + (minutes - ref_minutes);
}

/* North and east in the plane tangent to the WGS-84 ellipsoid at the
 * reference point (local ENU of the point at height 0), from the differences
 * dlat, dlon to the reference. Every difference of two large numbers (ECEF
 * coordinates near 6.4e6 m) is written as a product of small ones
 * (sin a - sin b = 2 cos((a+b)/2) sin((a-b)/2), ...), so the float build
 * loses nothing to cancellation. */
static void tangent_plane(const dtn_nmea_decode_state_t *st, dtn_real_t dlat, dtn_real_t dlon, dtn_real_t *north,
                          dtn_real_t *east)
{
    const dtn_real_t lat0 = st->reference_latitude, lat = lat0 + dlat;
    const dtn_real_t mid = lat0 + DTN_R(0.5) * dlat, half = DTN_SIN(DTN_R(0.5) * dlat);
    const dtn_real_t dsin = DTN_R(2.0) * DTN_COS(mid) * half;  /* sin lat - sin lat0 */
    const dtn_real_t dcos = -DTN_R(2.0) * DTN_SIN(mid) * half; /* cos lat - cos lat0 */
    const dtn_real_t s = DTN_SIN(lat), s0 = DTN_SIN(lat0), c = DTN_COS(lat), c0 = DTN_COS(lat0);
    const dtn_real_t w = DTN_R(1.0) - WGS84_E2 * s * s;
    const dtn_real_t x = WGS84_E2 * dsin * (s + s0) / w; /* w0 / w - 1 */
    const dtn_real_t n = WGS84_A / DTN_SQRT(w), n0 = st->normal_radius;
    const dtn_real_t dn = n0 * x / (DTN_SQRT(DTN_R(1.0) + x) + DTN_R(1.0)); /* N - N0 */
    const dtn_real_t h = DTN_SIN(DTN_R(0.5) * dlon);
    /* ECEF differences in the frame turned to the reference's meridian */
    const dtn_real_t dx = -DTN_R(2.0) * n * c * h * h + dn * c + n0 * dcos;
    const dtn_real_t dz = (DTN_R(1.0) - WGS84_E2) * (dn * s + n0 * dsin);
    *north = -s0 * dx + c0 * dz;
    *east = n * c * DTN_SIN(dlon);
}

dtn_nmea_error_t dtn_nmea_decode_position(const dtn_nmea_decode_state_t *state, const dtn_nmea_sentence_t *sentence,
                                          int lat_field, dtn_nmea_reading_t *reading)
{
    int32_t lat_deg = 0, lon_deg = 0;
    dtn_real_t lat_min = DTN_R(0.0), lon_min = DTN_R(0.0);
    dtn_nmea_error_t e = read_angle(sentence, lat_field, 90, 'N', 'S', &lat_deg, &lat_min);
    if (e == DTN_NMEA_OK) {
        e = read_angle(sentence, lat_field + 2, 180, 'E', 'W', &lon_deg, &lon_min);
    }
    if (e != DTN_NMEA_OK) {
        return e;
    }
    const dtn_real_t dlat = RAD_PER_MINUTE * minutes_from_reference(lat_deg, lat_min, state->reference_degrees[0],
                                                                    state->reference_minutes[0], false);
    const dtn_real_t dlon = RAD_PER_MINUTE * minutes_from_reference(lon_deg, lon_min, state->reference_degrees[1],
                                                                    state->reference_minutes[1], true);
    tangent_plane(state, dlat, dlon, &reading->value[0], &reading->value[1]);
    reading->present |= 3u;
    return DTN_NMEA_OK;
}
