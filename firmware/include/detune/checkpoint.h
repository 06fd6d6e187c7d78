/* Detune firmware — the bridge's checkpoint: the state a restarted bridge
 * resumes an active detuning from (what a bridge computer keeps in
 * non-volatile memory).
 *
 * A fixed-size record of exactly the state that must survive a restart,
 * serialised field by field in a fixed little-endian layout (never a struct
 * copy: the bytes are the same on every compiler, in the float and the double
 * build, and on the Cortex-M7), with a magic, a format version, the identity
 * of the configuration it was made with, the time it was written at and a
 * CRC-32. docs/faults.md, "Bridge restart: the checkpoint", has the layout
 * table.
 *
 * Kept (the state that would otherwise be rebuilt wrongly, or not at all):
 *   - the clock's origin and the bridge time (activation time and the planned
 *     mission change are in bridge time);
 *   - the supervisor: active, activation time (latched: a fresh bridge would
 *     activate again on the roll, or never, once the roll has decayed);
 *   - the law's own state: the ramp's progress (6.10)-(6.12); the seekers'
 *     estimate theta, perturbation phase and washout/low-pass filters
 *     (7.29)-(7.31), and the limit-cycle seeker's own amplitude detector; the
 *     allocation's set-points (7.39)-(7.40); the MPC's omega_e,0 of (7.22);
 *   - the set-points in force: u_d the law handed on, the rate-limited u_d the
 *     speed loop follows, psi_d, omega_e,d; and the speed loop's integral z
 *     (speed_controller.h: the added resistance in waves it has learnt, which
 *     a fresh integral would take ~100 s to learn again, the ship slowing
 *     meanwhile);
 *   - what decides the deactivation: the roll-amplitude detector (a fresh one
 *     reads 0 and the return to the mission would count quiet roll at once)
 *     and the return to the mission's phase, quiet count and set-points;
 *   - omega_0 in use (the held estimate the laws' (7.16) runs on).
 * Not kept, because it re-converges in seconds or is primed from the ship as
 * it is on the first cycle (bridge_start.c): the input monitor (a channel is
 * judged again within its timeout, <= 3 s), the last accepted samples, the
 * output rate limiters and the shaft/rudder set-points (primed from the
 * tachometer and the rudder indicator: no jump), the heading loop's reference
 * model (primed at the measured heading) and yaw-rate filter (tens of cycles),
 * the L1 predictors (primed at the first measurement), the generalised-force
 * filter, the actuator monitor, and the observers: the EKF (Chapter 8) and the
 * signal-based estimate (Chapter 9) restart from their priors — the EKF
 * needs tens of seconds to converge again, and until it does the bridge runs
 * on the kept omega_0 in use; omega_phi is a parameter, not an estimate.
 *
 * Refusals: every refused record leaves the bridge state untouched (fresh
 * from dtn_bridge_init); the outcome names why.
 */
#ifndef DETUNE_CHECKPOINT_H
#define DETUNE_CHECKPOINT_H

#include <stddef.h>
#include <stdint.h>

#include "detune/bridge.h"
#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DTN_CHECKPOINT_MAGIC       0x434E5444u /* "DTNC" in the record's first four bytes */
#define DTN_CHECKPOINT_VERSION     1u
#define DTN_CHECKPOINT_HEADER_SIZE 24u  /* magic, version, size, configuration id, written at */
#define DTN_CHECKPOINT_SIZE        436u /* the whole version-1 record, CRC included */

typedef enum {
    DTN_CHECKPOINT_RESTORED = 0,            /* the bridge resumes from it */
    DTN_CHECKPOINT_NONE = 1,                /* nothing there: empty, or erased flash (all 0xFF) */
    DTN_CHECKPOINT_TRUNCATED = 2,           /* fewer (or more) bytes than its version's record */
    DTN_CHECKPOINT_NOT_A_CHECKPOINT = 3,    /* the magic is not DTNC */
    DTN_CHECKPOINT_WRONG_VERSION = 4,       /* another format version */
    DTN_CHECKPOINT_BAD_CRC = 5,             /* the CRC-32 does not match: damaged */
    DTN_CHECKPOINT_OTHER_CONFIGURATION = 6, /* made with other params (or another law) */
    DTN_CHECKPOINT_STALE = 7,               /* older than max_age, or written after now */
    DTN_CHECKPOINT_BAD_CONTENT = 8          /* CRC good, but a value no bridge writes (non-finite, out of range) */
} dtn_checkpoint_outcome_t;

/* A short, static name of an outcome (never NULL), e.g. "bad CRC". */
const char *dtn_checkpoint_outcome_name(dtn_checkpoint_outcome_t outcome);

typedef struct {
    /* s of bridge time between writes, > 0; also written on every activation and every change
     * of the return to the mission's phase (the deactivation). */
    dtn_real_t period;
    /* s: a record older than this is refused as stale, > 0. */
    dtn_real_t max_age;
} dtn_checkpoint_params_t;

/* When the next record is due. */
typedef struct {
    bool written;         /* a record has been written */
    dtn_real_t last_time; /* bridge time of the last one, s */
    bool last_active;     /* the supervisor's state in it */
    dtn_mission_return_phase_t last_phase;
} dtn_checkpoint_state_t;

/* period = 1 s: the detuning's slowest states change over tens of seconds
 * (the ramp's 144 s, the seekers' 50-100 s periods), so a restart loses at
 * most 1 s of them. That is 86,400 writes a day: too many for NOR flash
 * (typically 100,000 erase cycles per sector; 9 records of 436 bytes fill a
 * 4 KiB sector, so even 8 sectors in rotation are worn out in 83 days). A
 * target keeps the record in FRAM or MRAM (10^12-10^14 writes: centuries at
 * 1 Hz), or in flash at a period of 60 s or more. max_age = 60 s: a bridge
 * computer's watchdog reboot takes seconds, and in 60 s the ship (actuators
 * held, then in their safe state) has moved on by three roll periods
 * (2 pi / 0.33 rad/s = 19 s): an older record no longer describes the ship
 * the law would resume on. */
void dtn_checkpoint_default_params(dtn_checkpoint_params_t *params);

/* Checks the params (period and max_age finite and > 0) and clears state. */
dtn_status_t dtn_checkpoint_init(dtn_checkpoint_state_t *state, const dtn_checkpoint_params_t *params);

/* After a bridge cycle: is a record due? On the first cycle, every period s
 * of bridge time since the last one, and whenever the supervisor's state or
 * the return to the mission's phase changed. Marks it written (call
 * dtn_checkpoint_save when true). */
bool dtn_checkpoint_due(dtn_checkpoint_state_t *state, const dtn_checkpoint_params_t *params,
                        const dtn_bridge_state_t *bridge);

/* CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, initial and final
 * value 0xFFFFFFFF; "123456789" -> 0xCBF43926), bit by bit: no table. */
uint32_t dtn_checkpoint_crc32(const uint8_t *bytes, size_t count);

/* FNV-1a 64 of bytes: the configuration identity the SIL passes (of the
 * effective scenario, the same hash as RUN_CONFIG's scenario_hash). A target
 * passes the CRC of its configuration block instead. */
uint64_t dtn_checkpoint_fnv1a64(const uint8_t *bytes, size_t count);

/* Serialises the bridge's kept state into out[0 .. DTN_CHECKPOINT_SIZE),
 * stamped with config_id and written_utime_us (the utime of the cycle it
 * follows). Returns the bytes written, DTN_CHECKPOINT_SIZE, or 0 when out is
 * NULL or capacity is smaller. */
size_t dtn_checkpoint_save(const dtn_bridge_state_t *bridge, const dtn_bridge_params_t *params, uint64_t config_id,
                           int64_t written_utime_us, uint8_t *out, size_t capacity);

/* Checks the record (in this order: empty or erased, size, magic, version,
 * size of the version, CRC, configuration, age, content) and, only if every
 * check passes, writes the kept state into bridge, which must be fresh from
 * dtn_bridge_init with the same params. now_utime_us is the clock's time now
 * (the first cycle's utime): the age is now - written. On any refusal bridge
 * is not touched. *age_s (may be NULL) gets the record's age when its header
 * could be read, else 0. *bad_field (may be NULL) gets, for DTN_CHECKPOINT_BAD_CONTENT,
 * the name of the first value that failed (a static string, e.g. "speed_integral"),
 * else NULL. */
dtn_checkpoint_outcome_t dtn_checkpoint_restore(dtn_bridge_state_t *bridge, const dtn_bridge_params_t *params,
                                                const dtn_checkpoint_params_t *checkpoint, uint64_t config_id,
                                                int64_t now_utime_us, const uint8_t *record, size_t size,
                                                dtn_real_t *age_s, const char **bad_field);

#ifdef __cplusplus
}
#endif

#endif
