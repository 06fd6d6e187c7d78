/* The sentences the bridge writes to the ship: HTC set-points, the
 * proprietary shaft-speed set-point and status (nmea_encode.h, docs/nmea.md). */
#include "detune/nmea_encode.h"

#include "../math/real_math.h"
#include "nmea_private.h"

#define DEG_PER_RAD   DTN_R(57.29577951308232)
#define RPM_PER_REV_S DTN_R(60.0)

/* Fields 5 (turn mode) to 14 (status) of HTC after the rudder limit. */
static void htc_tail(dtn_nmea_writer_t *w, dtn_real_t rudder_limit, bool has_heading, dtn_real_t heading)
{
    dtn_nmea_write_fixed(w, DTN_FABS(rudder_limit) * DEG_PER_RAD, 1); /* 6 commanded rudder limit */
    dtn_nmea_write_empty(w);                                          /* 7 off-heading limit */
    dtn_nmea_write_empty(w);                                          /* 8 radius of turn */
    dtn_nmea_write_empty(w);                                          /* 9 rate of turn */
    if (has_heading) {
        dtn_nmea_write_fixed(w, heading, 1); /* 10 heading to steer, deg */
    } else {
        dtn_nmea_write_empty(w);
    }
    dtn_nmea_write_empty(w);     /* 11 off-track limit */
    dtn_nmea_write_empty(w);     /* 12 track */
    dtn_nmea_write_char(w, 'T'); /* 13 heading reference true */
    dtn_nmea_write_char(w, 'A'); /* 14 sentence status valid */
}

dtn_nmea_error_t dtn_nmea_write_htc_rudder(char *buffer, size_t capacity, size_t *length, const char *talker,
                                           dtn_real_t rudder_angle, dtn_real_t rudder_limit)
{
    dtn_nmea_writer_t w;
    dtn_nmea_begin_talker(&w, buffer, capacity, talker, "HTC");
    dtn_nmea_write_char(&w, 'V');                                      /* 1 no override */
    dtn_nmea_write_fixed(&w, DTN_FABS(rudder_angle) * DEG_PER_RAD, 1); /* 2 rudder angle, deg */
    dtn_nmea_write_char(&w, (rudder_angle > DTN_R(0.0)) ? 'L' : 'R');  /* 3 positive = to port */
    dtn_nmea_write_char(&w, 'R');                                      /* 4 steering mode: rudder control */
    dtn_nmea_write_empty(&w);                                          /* 5 turn mode */
    htc_tail(&w, rudder_limit, false, DTN_R(0.0));
    return dtn_nmea_finish(&w, length);
}

dtn_nmea_error_t dtn_nmea_write_htc_heading(char *buffer, size_t capacity, size_t *length, const char *talker,
                                            dtn_real_t heading, dtn_real_t rudder_limit)
{
    dtn_nmea_writer_t w;
    dtn_nmea_begin_talker(&w, buffer, capacity, talker, "HTC");
    dtn_nmea_write_char(&w, 'V'); /* 1 no override */
    dtn_nmea_write_empty(&w);     /* 2 rudder angle */
    dtn_nmea_write_empty(&w);     /* 3 rudder direction */
    dtn_nmea_write_char(&w, 'H'); /* 4 steering mode: heading control */
    dtn_nmea_write_char(&w, 'N'); /* 5 turn mode: neither radius nor rate controlled */
    dtn_real_t degrees = DTN_FMOD(heading * DEG_PER_RAD, DTN_R(360.0));
    degrees = (degrees < DTN_R(0.0)) ? degrees + DTN_R(360.0) : degrees;
    degrees = (degrees >= DTN_R(359.95)) ? DTN_R(0.0) : degrees; /* 359.96 would round to 360.0 */
    if (!DTN_ISFINITE(heading)) {
        w.error = DTN_NMEA_ERR_FIELD_RANGE;
    }
    htc_tail(&w, rudder_limit, true, degrees);
    return dtn_nmea_finish(&w, length);
}

dtn_nmea_error_t dtn_nmea_write_shaft_setpoint(char *buffer, size_t capacity, size_t *length, uint32_t shaft,
                                               dtn_real_t shaft_speed, bool valid)
{
    dtn_nmea_writer_t w;
    dtn_nmea_write_begin(&w, buffer, capacity, '$', "PDTN");
    dtn_nmea_write_text(&w, "SSP");
    dtn_nmea_write_uint(&w, shaft, 1);
    dtn_nmea_write_fixed(&w, shaft_speed * RPM_PER_REV_S, 1);
    dtn_nmea_write_char(&w, valid ? 'A' : 'V');
    return dtn_nmea_finish(&w, length);
}

dtn_nmea_error_t dtn_nmea_write_status(char *buffer, size_t capacity, size_t *length, const dtn_bridge_status_t *status)
{
    static const char HEX[16] = {'0', '1', '2', '3', '4', '5', '6', '7', '8', '9', 'A', 'B', 'C', 'D', 'E', 'F'};
    char alarms[9];
    for (int i = 0; i < 8; ++i) {
        const uint32_t shift = 28u - 4u * (uint32_t)i;
        alarms[i] = HEX[(status->alarms >> shift) & 0x0Fu];
    }
    alarms[8] = '\0';
    dtn_nmea_writer_t w;
    dtn_nmea_write_begin(&w, buffer, capacity, '$', "PDTN");
    dtn_nmea_write_text(&w, "STA");
    dtn_nmea_write_uint(&w, (uint32_t)status->mode, 1);
    dtn_nmea_write_fixed_or_empty(&w, status->roll_amplitude * DEG_PER_RAD, 1);
    dtn_nmea_write_fixed_or_empty(&w, status->omega_e_estimate, 3);
    dtn_nmea_write_fixed_or_empty(&w, status->freq_ratio_estimate, 3);
    dtn_nmea_write_fixed_or_empty(&w, status->speed_setpoint, 2);
    dtn_nmea_write_fixed_or_empty(&w, status->heading_setpoint * DEG_PER_RAD, 1);
    dtn_nmea_write_text(&w, alarms);
    return dtn_nmea_finish(&w, length);
}
