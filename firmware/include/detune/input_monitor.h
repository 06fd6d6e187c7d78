/* Detune firmware — input monitor: every sensor sample is checked here before
 * any other module sees it (the "validate" stage of dtn_bridge_step()).
 *
 * Per channel it detects: a non-finite value, a value outside its physical
 * range, time going backwards, a stale channel (no fresh sample within its
 * timeout) and a frozen one (every value bit-identical for longer than its
 * freeze time). A sample is `usable` only if it is fresh and passes the value
 * checks; a channel is `healthy` while it is neither stale, frozen nor missing.
 * Duplicate and skipped sequence numbers are the LCM adapter's to see (it sees
 * every message; the firmware only the latest per cycle).
 */
#ifndef DETUNE_INPUT_MONITOR_H
#define DETUNE_INPUT_MONITOR_H

#include "detune/samples.h"
#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    DTN_INPUT_MRU = 0,
    DTN_INPUT_GYRO = 1,
    DTN_INPUT_SPEEDLOG = 2,
    DTN_INPUT_GNSS = 3,
    DTN_INPUT_SHAFT = 4,
    DTN_INPUT_RUDDER = 5,
    DTN_INPUT_COUNT = 6
} dtn_input_channel_t;

/* Fault kinds (bit numbers of dtn_input_monitor_output_t.faults[ch], index of counts[ch][]). */
typedef enum {
    DTN_FAULT_NOT_FINITE = 0,     /* a value is NaN or Inf: sample refused */
    DTN_FAULT_RANGE = 1,          /* a value outside [min, max]: sample refused */
    DTN_FAULT_TIME_BACKWARDS = 2, /* utime older than the last accepted one: sample refused */
    DTN_FAULT_STALE = 3,          /* no usable sample for longer than timeout */
    DTN_FAULT_FROZEN = 4,         /* values bit-identical for longer than freeze_time */
    DTN_FAULT_MISSING = 5,        /* nothing usable since start (for longer than timeout) */
    DTN_FAULT_KINDS = 6
} dtn_fault_kind_t;

#define DTN_INPUT_MAX_VALUES 6

typedef struct {
    dtn_real_t timeout;     /* s, > 0: stale after this long without a usable sample */
    dtn_real_t freeze_time; /* s, >= 0: frozen after this long bit-identical (0 = not checked) */
    dtn_real_t min[DTN_INPUT_MAX_VALUES], max[DTN_INPUT_MAX_VALUES]; /* per value, SI/rad */
} dtn_input_channel_params_t;

typedef struct {
    dtn_input_channel_params_t channel[DTN_INPUT_COUNT];
} dtn_input_monitor_params_t;

typedef struct {
    bool ever_usable;
    int64_t last_usable_utime; /* of the last usable sample */
    int64_t same_since_utime;  /* first sample of the current run of identical values */
    dtn_real_t last_values[DTN_INPUT_MAX_VALUES];
    uint32_t faults;                  /* current fault bits */
    uint32_t counts[DTN_FAULT_KINDS]; /* onsets (refused samples, or transitions into a condition) */
} dtn_input_channel_state_t;

typedef struct {
    bool started;
    int64_t start_utime;
    dtn_input_channel_state_t channel[DTN_INPUT_COUNT];
} dtn_input_monitor_state_t;

typedef struct {
    bool usable[DTN_INPUT_COUNT];  /* a fresh sample passed the checks this cycle */
    bool healthy[DTN_INPUT_COUNT]; /* not stale, frozen or missing */
    uint32_t faults[DTN_INPUT_COUNT];
} dtn_input_monitor_output_t;

/* Number of values of a channel (MRU 6, gyro 1, speed log 1, GNSS 4, shaft 1, rudder 1). */
int dtn_input_value_count(dtn_input_channel_t channel);

/* Defaults (why, per channel, in input_monitor.c): timeouts of about 10 sample
 * periods at the nominal rates (MRU 0.5 s, gyro 1 s, speed log 3 s, GNSS 3 s,
 * shaft 1 s, rudder 1 s); freeze times MRU 2 s, gyro 5 s, speed log 20 s,
 * GNSS 10 s, shaft 5 s, rudder off (a steady rudder legitimately reads the
 * same quantised angle); ranges: roll/pitch +-60 deg, heave +-20 m, rates
 * +-1 rad/s, heading +-2 pi, speed -5...25 m/s, position +-1e7 m, SOG 0...30 m/s,
 * COG +-2 pi, shaft -5...5 rev/s, rudder +-45 deg. */
void dtn_input_monitor_default_params(dtn_input_monitor_params_t *params);

dtn_status_t dtn_input_monitor_init(dtn_input_monitor_state_t *state, const dtn_input_monitor_params_t *params);

/* One cycle at utime `now` with the latest samples. Returns DTN_ERR_INPUT if a
 * sample was refused this cycle, DTN_OK otherwise. */
dtn_status_t dtn_input_monitor_step(dtn_input_monitor_state_t *state, const dtn_input_monitor_params_t *params,
                                    int64_t now, const dtn_bridge_inputs_t *inputs, dtn_input_monitor_output_t *out);

#ifdef __cplusplus
}
#endif

#endif
