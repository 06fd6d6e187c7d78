/* Detune firmware — the bridge's checkpoint: serialised field by field,
 * little-endian, CRC-32 over everything before the CRC (checkpoint.h). */
#include "detune/checkpoint.h"

#include "../math/byte_stream.h"
#include "../math/real_math.h"

/* ---- the byte stream: the firmware's one writer and reader (math/byte_stream.h) --- */

typedef dtn_byte_writer_t dtn_checkpoint_writer_t;
typedef dtn_byte_reader_t dtn_checkpoint_reader_t;

static void put_u64(dtn_checkpoint_writer_t *w, uint64_t v, size_t count)
{
    dtn_byte_put(w, v, count);
}
static void put_bool(dtn_checkpoint_writer_t *w, bool v)
{
    put_u64(w, v ? 1u : 0u, 1u);
}
static void put_i32(dtn_checkpoint_writer_t *w, int32_t v)
{
    put_u64(w, (uint64_t)(uint32_t)v, 4u);
}
static void put_i64(dtn_checkpoint_writer_t *w, int64_t v)
{
    put_u64(w, (uint64_t)v, 8u);
}
static void put_real(dtn_checkpoint_writer_t *w, dtn_real_t v)
{
    dtn_byte_put_real(w, v);
}

static uint64_t get_u64(dtn_checkpoint_reader_t *r, size_t count)
{
    return dtn_byte_get(r, count);
}
static uint8_t get_u8(dtn_checkpoint_reader_t *r)
{
    return (uint8_t)get_u64(r, 1u);
}
static bool get_bool(dtn_checkpoint_reader_t *r)
{
    return get_u8(r) != 0u;
}
static int32_t get_i32(dtn_checkpoint_reader_t *r)
{
    return (int32_t)(uint32_t)get_u64(r, 4u);
}
static int64_t get_i64(dtn_checkpoint_reader_t *r)
{
    return (int64_t)get_u64(r, 8u);
}
/* r->finite turns false at the first real that is not finite (in the float build also
 * a double too large for a float) */
static dtn_real_t get_real(dtn_checkpoint_reader_t *r)
{
    return dtn_byte_get_real(r);
}

/* ---- the checksums -------------------------------------------------------- */

uint32_t dtn_checkpoint_crc32(const uint8_t *bytes, size_t count)
{
    uint32_t crc = 0xFFFFFFFFu;
    for (size_t i = 0u; bytes != NULL && i < count; ++i) {
        crc ^= bytes[i];
        for (int bit = 0; bit < 8; ++bit) {
            const uint32_t mask = 0u - (crc & 1u);
            crc = (crc >> 1) ^ (0xEDB88320u & mask);
        }
    }
    return crc ^ 0xFFFFFFFFu;
}

uint64_t dtn_checkpoint_fnv1a64(const uint8_t *bytes, size_t count)
{
    uint64_t h = 14695981039346656037u;
    for (size_t i = 0u; bytes != NULL && i < count; ++i) {
        h ^= bytes[i];
        h *= 1099511628211u;
    }
    return h;
}

/* ---- the kept state, one function per concern, written and read in the same order --- */

static void put_detector(dtn_checkpoint_writer_t *w, const dtn_amplitude_detector_state_t *d)
{
    put_real(w, d->hp.u_prev);
    put_real(w, d->hp.y_prev);
    put_real(w, d->lp.s1);
    put_real(w, d->lp.s2);
    put_real(w, d->lp.y_prev);
    put_real(w, d->amplitude);
}

static void get_detector(dtn_checkpoint_reader_t *r, dtn_amplitude_detector_state_t *d)
{
    d->hp.u_prev = get_real(r);
    d->hp.y_prev = get_real(r);
    d->lp.s1 = get_real(r);
    d->lp.s2 = get_real(r);
    d->lp.y_prev = get_real(r);
    d->amplitude = get_real(r);
}

/* The seeker's estimate, phase and filters (7.29)-(7.31); dphase and period_steps follow from params. */
static void put_es(dtn_checkpoint_writer_t *w, const dtn_es_state_t *es)
{
    put_real(w, es->hp.u_prev);
    put_real(w, es->hp.y_prev);
    put_real(w, es->lp.u_prev);
    put_real(w, es->lp.y_prev);
    put_real(w, es->theta);
    put_real(w, es->omega_e0);
    put_real(w, es->phase);
    put_real(w, es->setpoint);
    put_i32(w, es->k);
    put_bool(w, es->primed);
}

static void get_es(dtn_checkpoint_reader_t *r, dtn_es_state_t *es)
{
    es->hp.u_prev = get_real(r);
    es->hp.y_prev = get_real(r);
    es->lp.u_prev = get_real(r);
    es->lp.y_prev = get_real(r);
    es->theta = get_real(r);
    es->omega_e0 = get_real(r);
    es->phase = get_real(r);
    es->setpoint = get_real(r);
    es->k = get_i32(r);
    es->primed = get_bool(r);
}

/* What the record keeps, gathered from (and given back to) the bridge state.
 * Whole sub-states, so that what follows from the params (filter coefficients,
 * step sizes) comes from the fresh bridge and only the kept fields from the record. */
typedef struct {
    int64_t start_utime_us; /* the clock's origin */
    dtn_real_t time_s;      /* bridge time when written */
    uint8_t detuning;       /* the law it was made under */
    dtn_supervisor_state_t supervisor;
    dtn_real_t law_speed_setpoint; /* u_d the law handed on */
    dtn_real_t law_omega_e_desired;
    dtn_real_t heading_setpoint; /* psi_d in force */
    dtn_real_t speed_in_force;   /* the rate-limited u_d the speed loop follows */
    dtn_real_t speed_integral;   /* the speed loop's integral z of u - u_d (speed_controller.h) */
    dtn_real_t omega_0_used;
    dtn_amplitude_detector_state_t amplitude;
    dtn_ramp_state_t ramp;
    dtn_es_state_t es;
    dtn_lces_state_t lces;
    dtn_allocation_state_t allocation;
    dtn_real_t mpc_omega_e0;
    bool mpc_primed;
    dtn_mission_return_state_t mission_return;
    uint8_t phase; /* mission_return.phase as read, checked before use */
} dtn_checkpoint_kept_t;

static void gather(dtn_checkpoint_kept_t *k, const dtn_bridge_state_t *s, const dtn_bridge_params_t *p)
{
    k->start_utime_us = s->start_utime_us;
    k->time_s = s->time_s;
    k->detuning = (uint8_t)p->detuning;
    k->supervisor = s->supervisor;
    k->law_speed_setpoint = s->law_speed_setpoint;
    k->law_omega_e_desired = s->law_omega_e_desired;
    k->heading_setpoint = s->heading_setpoint;
    k->speed_in_force = s->speed.u_d_limiter.y;
    k->speed_integral = s->speed.integral;
    k->omega_0_used = s->omega_0_used;
    k->amplitude = s->amplitude;
    k->ramp = s->ramp;
    k->es = s->es;
    k->lces = s->lces;
    k->allocation = s->allocation;
    k->mpc_omega_e0 = s->mpc.omega_e0;
    k->mpc_primed = s->mpc.primed;
    k->mission_return = s->mission_return;
    k->phase = (uint8_t)s->mission_return.phase;
}

/* The clock, the supervisor, the set-points in force, the speed loop's integral, omega_0 in
 * use, the roll detector. */
static void put_bridge(dtn_checkpoint_writer_t *w, const dtn_checkpoint_kept_t *k)
{
    put_i64(w, k->start_utime_us);
    put_real(w, k->time_s);
    put_u64(w, k->detuning, 1u);
    put_bool(w, k->supervisor.active);
    put_real(w, k->supervisor.activation_time);
    put_real(w, k->law_speed_setpoint);
    put_real(w, k->law_omega_e_desired);
    put_real(w, k->heading_setpoint);
    put_real(w, k->speed_in_force);
    put_real(w, k->speed_integral);
    put_real(w, k->omega_0_used);
    put_detector(w, &k->amplitude);
}

static void get_bridge(dtn_checkpoint_reader_t *r, dtn_checkpoint_kept_t *k)
{
    k->start_utime_us = get_i64(r);
    k->time_s = get_real(r);
    k->detuning = get_u8(r);
    k->supervisor.active = get_bool(r);
    k->supervisor.activation_time = get_real(r);
    k->law_speed_setpoint = get_real(r);
    k->law_omega_e_desired = get_real(r);
    k->heading_setpoint = get_real(r);
    k->speed_in_force = get_real(r);
    k->speed_integral = get_real(r);
    k->omega_0_used = get_real(r);
    get_detector(r, &k->amplitude);
}

/* The laws: the ramp (6.10)-(6.12), ES, LCES, the allocation (7.39)-(7.40), the MPC's (7.22). */
static void put_laws(dtn_checkpoint_writer_t *w, const dtn_checkpoint_kept_t *k)
{
    put_bool(w, k->ramp.started);
    put_i64(w, k->ramp.steps);
    put_i64(w, k->ramp.steps_duration);
    put_real(w, k->ramp.omega_e0);
    put_real(w, k->ramp.omega_e_d);
    put_real(w, k->ramp.u_d);
    put_es(w, &k->es);
    put_detector(w, &k->lces.detector);
    put_es(w, &k->lces.es);
    put_real(w, k->allocation.u_d);
    put_real(w, k->allocation.psi_d);
    put_real(w, k->allocation.psi_ref);
    put_bool(w, k->allocation.primed);
    put_real(w, k->mpc_omega_e0);
    put_bool(w, k->mpc_primed);
}

static void get_laws(dtn_checkpoint_reader_t *r, dtn_checkpoint_kept_t *k)
{
    k->ramp.started = get_bool(r);
    k->ramp.steps = get_i64(r);
    k->ramp.steps_duration = get_i64(r);
    k->ramp.omega_e0 = get_real(r);
    k->ramp.omega_e_d = get_real(r);
    k->ramp.u_d = get_real(r);
    get_es(r, &k->es);
    get_detector(r, &k->lces.detector);
    get_es(r, &k->lces.es);
    k->allocation.u_d = get_real(r);
    k->allocation.psi_d = get_real(r);
    k->allocation.psi_ref = get_real(r);
    k->allocation.primed = get_bool(r);
    k->mpc_omega_e0 = get_real(r);
    k->mpc_primed = get_bool(r);
}

/* The return to the mission: what decides the deactivation. */
static void put_return(dtn_checkpoint_writer_t *w, const dtn_checkpoint_kept_t *k)
{
    put_u64(w, k->phase, 1u);
    put_i32(w, k->mission_return.quiet_cycles);
    put_real(w, k->mission_return.speed);
    put_real(w, k->mission_return.heading);
    put_i32(w, k->mission_return.side);
}

static void get_return(dtn_checkpoint_reader_t *r, dtn_checkpoint_kept_t *k)
{
    k->phase = get_u8(r);
    k->mission_return.quiet_cycles = get_i32(r);
    k->mission_return.speed = get_real(r);
    k->mission_return.heading = get_real(r);
    k->mission_return.side = get_i32(r);
}

/* Back into the bridge: the kept fields; the clock goes on from its old origin, and the
 * speed loop's set-point and integral are the ones in force (bridge_start.c primes the loop
 * from the set-point and keeps the integral). */
static void give_back(dtn_bridge_state_t *s, const dtn_checkpoint_kept_t *k)
{
    s->started = true;
    s->start_utime_us = k->start_utime_us;
    s->time_s = k->time_s;
    s->supervisor = k->supervisor;
    s->law_speed_setpoint = k->law_speed_setpoint;
    s->law_omega_e_desired = k->law_omega_e_desired;
    s->heading_setpoint = k->heading_setpoint;
    s->speed.u_d_limiter.y = k->speed_in_force;
    s->speed.u_d_limiter.rate = DTN_R(0.0);
    s->speed.u_d_limiter.primed = true;
    s->speed.integral = k->speed_integral;
    s->omega_0_used = k->omega_0_used;
    s->amplitude = k->amplitude;
    s->ramp = k->ramp;
    s->es = k->es;
    s->lces = k->lces;
    s->allocation = k->allocation;
    s->mpc.omega_e0 = k->mpc_omega_e0;
    s->mpc.primed = k->mpc_primed;
    s->mission_return = k->mission_return;
    s->mission_return.phase = (dtn_mission_return_phase_t)k->phase;
}

/* ---- params, schedule ------------------------------------------------------ */

void dtn_checkpoint_default_params(dtn_checkpoint_params_t *params)
{
    if (params == NULL) {
        return;
    }
    params->period = DTN_R(1.0);
    params->max_age = DTN_R(60.0);
}

dtn_status_t dtn_checkpoint_init(dtn_checkpoint_state_t *state, const dtn_checkpoint_params_t *params)
{
    if (state == NULL || params == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(params->period) || !DTN_ISFINITE(params->max_age)) {
        return DTN_ERR_NOT_FINITE;
    }
    if (!(params->period > DTN_R(0.0)) || !(params->max_age > DTN_R(0.0))) {
        return DTN_ERR_RANGE;
    }
    state->written = false;
    state->last_time = DTN_R(0.0);
    state->last_active = false;
    state->last_phase = DTN_RETURN_WAITING;
    return DTN_OK;
}

bool dtn_checkpoint_due(dtn_checkpoint_state_t *state, const dtn_checkpoint_params_t *params,
                        const dtn_bridge_state_t *bridge)
{
    if (state == NULL || params == NULL || bridge == NULL) {
        return false;
    }
    const bool changed =
        bridge->supervisor.active != state->last_active || bridge->mission_return.phase != state->last_phase;
    /* The period in bridge time, from the last write (not a grid: a write on a change restarts it). */
    const bool periodic = bridge->time_s - state->last_time >= params->period * (DTN_R(1.0) - DTN_R(1e-9));
    if (state->written && !changed && !periodic) {
        return false;
    }
    state->written = true;
    state->last_time = bridge->time_s;
    state->last_active = bridge->supervisor.active;
    state->last_phase = bridge->mission_return.phase;
    return true;
}

/* ---- save ------------------------------------------------------------------ */

size_t dtn_checkpoint_save(const dtn_bridge_state_t *bridge, const dtn_bridge_params_t *params, uint64_t config_id,
                           int64_t written_utime_us, uint8_t *out, size_t capacity)
{
    if (bridge == NULL || params == NULL || out == NULL || capacity < (size_t)DTN_CHECKPOINT_SIZE) {
        return 0u;
    }
    dtn_checkpoint_writer_t w = {out, (size_t)DTN_CHECKPOINT_SIZE, 0u};
    put_u64(&w, DTN_CHECKPOINT_MAGIC, 4u);
    put_u64(&w, DTN_CHECKPOINT_VERSION, 2u);
    put_u64(&w, DTN_CHECKPOINT_SIZE, 2u);
    put_u64(&w, config_id, 8u);
    put_i64(&w, written_utime_us);
    dtn_checkpoint_kept_t kept;
    gather(&kept, bridge, params);
    put_bridge(&w, &kept);
    put_laws(&w, &kept);
    put_return(&w, &kept);
    if (w.at != (size_t)DTN_CHECKPOINT_SIZE - 4u) {
        return 0u; /* the layout and DTN_CHECKPOINT_SIZE disagree (a test guards this) */
    }
    put_u64(&w, dtn_checkpoint_crc32(out, w.at), 4u);
    return w.at;
}

/* ---- restore ----------------------------------------------------------------- */

static bool erased_or_empty(const uint8_t *record, size_t size)
{
    if (record == NULL || size == 0u) {
        return true;
    }
    for (size_t i = 0u; i < size; ++i) {
        if (record[i] != 0xFFu) {
            return false;
        }
    }
    return true;
}

/* The framing: size, magic, version, the version's size, CRC. */
static dtn_checkpoint_outcome_t check_frame(const uint8_t *record, size_t size)
{
    if (erased_or_empty(record, size)) {
        return DTN_CHECKPOINT_NONE;
    }
    if (size < (size_t)DTN_CHECKPOINT_HEADER_SIZE) {
        return DTN_CHECKPOINT_TRUNCATED;
    }
    dtn_checkpoint_reader_t r = {record, size, 0u, true, true, true};
    if (get_u64(&r, 4u) != DTN_CHECKPOINT_MAGIC) {
        return DTN_CHECKPOINT_NOT_A_CHECKPOINT;
    }
    if (get_u64(&r, 2u) != DTN_CHECKPOINT_VERSION) {
        return DTN_CHECKPOINT_WRONG_VERSION;
    }
    if (get_u64(&r, 2u) != DTN_CHECKPOINT_SIZE || size != (size_t)DTN_CHECKPOINT_SIZE) {
        return DTN_CHECKPOINT_TRUNCATED;
    }
    dtn_checkpoint_reader_t crc = {record, size, size - 4u, true, true, true};
    if (get_u64(&crc, 4u) != dtn_checkpoint_crc32(record, size - 4u)) {
        return DTN_CHECKPOINT_BAD_CRC;
    }
    return DTN_CHECKPOINT_RESTORED;
}

/* Values no bridge writes: a phase that is none, counters out of their range, a clock before its
 * origin, a speed integral beyond its anti-windup bound (0 with the integral off). Returns the
 * first failing field's name (a static string), or NULL when all are well. */
static const char *content_fault(const dtn_checkpoint_kept_t *k, const dtn_bridge_state_t *fresh,
                                 const dtn_bridge_params_t *params)
{
    const char *fault = NULL;
    if (!(k->time_s >= DTN_R(0.0))) {
        fault = "time_s";
    } else if (k->ramp.steps < 0 || k->ramp.steps > k->ramp.steps_duration) {
        fault = "ramp.steps";
    } else if (k->ramp.steps_duration != fresh->ramp.steps_duration) {
        fault = "ramp.steps_duration";
    } else if (k->phase > (uint8_t)DTN_RETURN_STOPPED) {
        fault = "mission_return.phase";
    } else if (k->mission_return.quiet_cycles < 0) {
        fault = "mission_return.quiet_cycles";
    } else if (k->mission_return.side < -1 || k->mission_return.side > 1) {
        fault = "mission_return.side";
    } else if (k->es.k < 0 || (fresh->es.period_steps != 0 && k->es.k >= fresh->es.period_steps)) {
        fault = "es.k";
    } else if (k->lces.es.k < 0 || (fresh->lces.es.period_steps != 0 && k->lces.es.k >= fresh->lces.es.period_steps)) {
        fault = "lces.es.k";
    } else if (!(DTN_FABS(k->speed_integral) <= dtn_speed_controller_integral_bound(&params->speed))) {
        fault = "speed_integral";
    } else {
        fault = NULL;
    }
    return fault;
}

/* Decodes the payload next to the fresh state; the bridge is written only if all is well. */
static dtn_checkpoint_outcome_t decode_payload(dtn_bridge_state_t *bridge, const dtn_bridge_params_t *params,
                                               const uint8_t *record, size_t size, const char **bad_field)
{
    dtn_checkpoint_kept_t kept;
    gather(&kept, bridge, params);
    dtn_checkpoint_reader_t r = {record, size, (size_t)DTN_CHECKPOINT_HEADER_SIZE, true, true, true};
    get_bridge(&r, &kept);
    get_laws(&r, &kept);
    get_return(&r, &kept);
    if (kept.detuning != (uint8_t)params->detuning) {
        return DTN_CHECKPOINT_OTHER_CONFIGURATION;
    }
    const char *fault = r.finite ? content_fault(&kept, bridge, params) : "a value that is not finite";
    if (fault != NULL) {
        if (bad_field != NULL) {
            *bad_field = fault;
        }
        return DTN_CHECKPOINT_BAD_CONTENT;
    }
    give_back(bridge, &kept);
    return DTN_CHECKPOINT_RESTORED;
}

dtn_checkpoint_outcome_t dtn_checkpoint_restore(dtn_bridge_state_t *bridge, const dtn_bridge_params_t *params,
                                                const dtn_checkpoint_params_t *checkpoint, uint64_t config_id,
                                                int64_t now_utime_us, const uint8_t *record, size_t size,
                                                dtn_real_t *age_s, const char **bad_field)
{
    if (age_s != NULL) {
        *age_s = DTN_R(0.0);
    }
    if (bad_field != NULL) {
        *bad_field = NULL;
    }
    const dtn_checkpoint_outcome_t frame = check_frame(record, size);
    if (frame != DTN_CHECKPOINT_RESTORED || bridge == NULL || params == NULL || checkpoint == NULL) {
        return (frame != DTN_CHECKPOINT_RESTORED) ? frame : DTN_CHECKPOINT_NONE;
    }
    dtn_checkpoint_reader_t r = {record, size, 8u, true, true, true};
    const uint64_t id = get_u64(&r, 8u);
    const int64_t written = get_i64(&r);
    /* Written after now: from another timeline (a clock reset, another run). Otherwise the
     * age by unsigned arithmetic: the difference of two int64 values fits in uint64. */
    const bool future = written > now_utime_us;
    const uint64_t age_us =
        future ? ((uint64_t)written - (uint64_t)now_utime_us) : ((uint64_t)now_utime_us - (uint64_t)written);
    const double age_abs = (double)age_us / 1.0e6;
    const dtn_real_t age = (dtn_real_t)(future ? -age_abs : age_abs);
    if (age_s != NULL) {
        *age_s = age;
    }
    if (id != config_id) {
        return DTN_CHECKPOINT_OTHER_CONFIGURATION;
    }
    if (future || age > checkpoint->max_age) {
        return DTN_CHECKPOINT_STALE;
    }
    return decode_payload(bridge, params, record, size, bad_field);
}

const char *dtn_checkpoint_outcome_name(dtn_checkpoint_outcome_t outcome)
{
    switch (outcome) {
    case DTN_CHECKPOINT_RESTORED:
        return "restored";
    case DTN_CHECKPOINT_NONE:
        return "no checkpoint";
    case DTN_CHECKPOINT_TRUNCATED:
        return "truncated";
    case DTN_CHECKPOINT_NOT_A_CHECKPOINT:
        return "not a checkpoint";
    case DTN_CHECKPOINT_WRONG_VERSION:
        return "wrong version";
    case DTN_CHECKPOINT_BAD_CRC:
        return "bad CRC";
    case DTN_CHECKPOINT_OTHER_CONFIGURATION:
        return "other configuration";
    case DTN_CHECKPOINT_STALE:
        return "stale";
    case DTN_CHECKPOINT_BAD_CONTENT:
        return "bad content";
    }
    return "unknown outcome";
}
