/* Detune firmware — sensor samples: what the ship's instruments report, one
 * struct per sensor, as the LCM adapter hands them to dtn_bridge_step().
 * SI units, radians; utime in microseconds. */
#ifndef DETUNE_SAMPLES_H
#define DETUNE_SAMPLES_H

#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- sensor samples (what the ship's instruments report) ---------------- */

/* Every sample says when it was taken and whether a new one arrived since the
 * previous bridge cycle. `valid` is false until the first sample arrives. */
typedef struct {
    int64_t utime_us;
    bool valid;
    bool fresh;
} dtn_sample_header_t;

typedef struct { /* motion reference unit */
    dtn_sample_header_t h;
    dtn_real_t roll, pitch, heave;              /* rad, rad, m (down positive) */
    dtn_real_t roll_rate, pitch_rate, yaw_rate; /* rad/s (body p, q, r) */
} dtn_mru_sample_t;

typedef struct { /* gyrocompass */
    dtn_sample_header_t h;
    dtn_real_t heading; /* rad, (-pi, pi] */
} dtn_gyro_sample_t;

typedef struct { /* speed log, speed through water */
    dtn_sample_header_t h;
    dtn_real_t speed; /* m/s */
} dtn_speedlog_sample_t;

typedef struct { /* satellite position, local north/east */
    dtn_sample_header_t h;
    dtn_real_t north, east; /* m */
    dtn_real_t sog, cog;    /* m/s, rad */
} dtn_gnss_sample_t;

typedef struct { /* shaft tachometer */
    dtn_sample_header_t h;
    dtn_real_t shaft_speed; /* rev/s */
} dtn_shaft_sample_t;

typedef struct { /* rudder angle indicator */
    dtn_sample_header_t h;
    dtn_real_t angle; /* rad */
} dtn_rudder_sample_t;

typedef struct {
    int64_t utime_us; /* time of this bridge cycle (simulation time in SIL) */
    dtn_mru_sample_t mru;
    dtn_gyro_sample_t gyro;
    dtn_speedlog_sample_t speedlog;
    dtn_gnss_sample_t gnss;
    dtn_shaft_sample_t shaft;
    dtn_rudder_sample_t rudder;
} dtn_bridge_inputs_t;

#ifdef __cplusplus
}
#endif

#endif
