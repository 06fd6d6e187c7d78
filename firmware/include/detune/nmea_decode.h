/* Detune firmware — NMEA 0183 sensor sentences read into the bridge's samples
 * (samples.h): SI units, radians, the body frame x forward, y starboard,
 * z down (roll positive starboard down, pitch positive bow up, heave and yaw
 * rate positive down / bow to starboard), headings in (-pi, pi].
 *
 *   sensor       sentences                      sample values
 *   gyro         HDT, THS                       heading
 *   MRU          PSXN,23 PSXN,24 (Seapath),     roll, pitch, heave; roll, pitch, yaw rate;
 *                HRM (heel), ROT (rate of turn) roll; yaw rate
 *   speed log    VBW, VHW                       speed through water (longitudinal)
 *   GNSS         GGA, RMC, VTG                  north, east (around a reference point); SOG, COG
 *   rudder       RSA                            angle (starboard/single rudder, per-ship scale)
 *   shaft        RPM (source S)                 shaft speed
 *
 * Every unit and sign is converted in one table (decode.c, CONVERSIONS), and
 * every converted value is checked against its channel's range
 * (dtn_nmea_value_range). A sentence whose status or mode marks its data
 * invalid (RMC status V unless mode A/D, THS mode other than A, ROT/RSA/RPM/
 * VBW/HRM status V, GGA quality 0/6/7/8, VTG mode N/E/M/S, Seapath quality 2)
 * is refused, and so is one with a needed field empty: a refused sentence
 * never changes a sample. A sentence carries some of its channel's values
 * (a `present` mask): ROT only the yaw rate, PSXN,23 no rates; applying it
 * changes those values only.
 *
 * Positions: north and east in the plane tangent to the WGS-84 ellipsoid at
 * the reference point (local ENU, height 0), the frame of a flat-earth ship
 * model; its distance error over a run's area is measured in
 * tests/firmware/test_nmea_decode.cpp and given in docs/nmea.md. The
 * latitude/longitude differences are formed in minutes of arc from the
 * sentence's digits before any conversion, and the ECEF differences without
 * cancellation, so the float build keeps centimetres.
 */
#ifndef DETUNE_NMEA_DECODE_H
#define DETUNE_NMEA_DECODE_H

#include <stddef.h>

#include "detune/input_monitor.h"
#include "detune/nmea_sentence.h"
#include "detune/samples.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Channels of the failure counters: the six sensors (dtn_input_channel_t), the
 * alert commands (ACN/ARC) and sentences that could not be attributed. */
#define DTN_NMEA_CHANNEL_ALERT   ((int)DTN_INPUT_COUNT)
#define DTN_NMEA_CHANNEL_UNKNOWN ((int)DTN_INPUT_COUNT + 1)
#define DTN_NMEA_CHANNELS        ((int)DTN_INPUT_COUNT + 2)

/* Owned by the caller; dtn_nmea_read_sentence counts into it. */
typedef struct {
    uint32_t accepted[DTN_NMEA_CHANNELS];
    uint32_t refused[DTN_NMEA_CHANNELS][DTN_NMEA_ERROR_COUNT];
} dtn_nmea_counters_t;

typedef struct {
    dtn_real_t reference_latitude;  /* rad, [-pi/2, pi/2]: origin of north/east */
    dtn_real_t reference_longitude; /* rad, [-pi, pi] */
    /* Rudder angle in rad per RSA degree, sign included, 0 < |.| <= 10: RSA
     * reads positive to starboard, while the bridge's rudder angle is a
     * rotation about z down (positive: trailing edge to port, a turn to port),
     * so a calibrated indicator has scale -pi/180 ... times its calibration. */
    dtn_real_t rudder_scale;
    uint32_t shaft_number; /* RPM shaft to read: 0 single/centre, odd starboard, even port */
} dtn_nmea_decode_params_t;

typedef struct {
    int32_t reference_degrees[2];    /* whole degrees of latitude, longitude */
    dtn_real_t reference_minutes[2]; /* and the minutes past them */
    dtn_real_t reference_latitude;   /* rad */
    dtn_real_t normal_radius;        /* N(lat0), prime-vertical radius of curvature, m */
    int seapath_attitude_quality;    /* last PSXN,20 roll/pitch quality; -1: none received */
} dtn_nmea_decode_state_t;

/* What one sentence says about one channel. value[] follows the input
 * monitor's order (MRU: roll, pitch, heave, roll rate, pitch rate, yaw rate;
 * GNSS: north, east, SOG, COG; the others one value). */
typedef struct {
    dtn_input_channel_t channel;
    uint32_t present; /* bit i: value[i] was in the sentence */
    dtn_real_t value[DTN_INPUT_MAX_VALUES];
} dtn_nmea_reading_t;

/* Reference 0, 0; rudder_scale = -pi/180; shaft 0. */
void dtn_nmea_decode_default_params(dtn_nmea_decode_params_t *params);
dtn_status_t dtn_nmea_decode_init(dtn_nmea_decode_state_t *state, const dtn_nmea_decode_params_t *params);

/* The range every decoded value of (channel, value index) lies in, SI. */
void dtn_nmea_value_range(dtn_input_channel_t channel, int value, dtn_real_t *min, dtn_real_t *max);

/* The channel a sentence belongs to (DTN_NMEA_CHANNEL_UNKNOWN if none). */
int dtn_nmea_channel_of(const dtn_nmea_sentence_t *sentence);

/* Decodes a parsed sentence into `reading` (OK), or says why not. PSXN,20
 * updates the state's quality and gives a reading with nothing present. */
dtn_nmea_error_t dtn_nmea_decode(dtn_nmea_decode_state_t *state, const dtn_nmea_decode_params_t *params,
                                 const dtn_nmea_sentence_t *sentence, dtn_nmea_reading_t *reading);

/* Writes the present values into their sample of `inputs` and marks it valid
 * and fresh at utime_us (nothing if nothing is present). */
void dtn_nmea_apply(const dtn_nmea_reading_t *reading, int64_t utime_us, dtn_bridge_inputs_t *inputs);

/* The whole input path for one line: parse, decode, apply, count (accepted or
 * refused, by channel and reason). Returns the reason, DTN_NMEA_OK if applied. */
dtn_nmea_error_t dtn_nmea_read_sentence(dtn_nmea_decode_state_t *state, const dtn_nmea_decode_params_t *params,
                                        const char *line, size_t length, int64_t utime_us, dtn_bridge_inputs_t *inputs,
                                        dtn_nmea_counters_t *counters);

#ifdef __cplusplus
}
#endif

#endif
