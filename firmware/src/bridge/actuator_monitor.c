/* Detune firmware — actuator monitor (see the header). */
#include "detune/actuator_monitor.h"

#include <stddef.h>

#include "../math/param_check.h"
#include "detune/rate_limiter.h"
#include "detune/ship_model.h"

#define DEG DTN_R(0.017453292519943295)

void dtn_actuator_monitor_default_params(dtn_actuator_monitor_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->dt = DTN_R(0.1);
    p->rudder_time_constant = DTN_R(5.0);
    p->rudder_rate_max = DTN_R(2.3) * DEG;
    p->rudder_angle_max = DTN_R(35.0) * DEG;
    p->rudder_tolerance = DTN_R(3.0) * DEG;
    p->rudder_time = DTN_R(10.0);
    dtn_ship_model_t ship; /* the shaft lag T_p,n (7.53) of the bridge's ship model */
    dtn_ship_model_default(&ship);
    p->shaft_time_constant = ship.shaft_time_constant;
    p->shaft_tolerance = DTN_R(0.15);
    p->shaft_time = DTN_R(30.0);
}

dtn_status_t dtn_actuator_monitor_init(dtn_actuator_monitor_state_t *state, const dtn_actuator_monitor_params_t *p)
{
    if (state == NULL || p == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_status_t st = dtn_check_dt(p->dt);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[] = {p->rudder_time_constant, p->rudder_rate_max,     p->rudder_angle_max, p->rudder_tolerance,
                            p->rudder_time,          p->shaft_time_constant, p->shaft_tolerance,  p->shaft_time};
    st = dtn_check_finite(v, (int)(sizeof v / sizeof v[0]));
    if (st != DTN_OK) {
        return st;
    }
    for (size_t i = 0; i < sizeof v / sizeof v[0]; ++i) {
        if (!(v[i] > DTN_R(0.0))) {
            return DTN_ERR_RANGE;
        }
    }
    state->primed = false;
    state->rudder_model = DTN_R(0.0);
    state->shaft_model = DTN_R(0.0);
    state->rudder_mismatch_time = DTN_R(0.0);
    state->shaft_mismatch_time = DTN_R(0.0);
    state->rudder_fault = false;
    state->shaft_fault = false;
    return DTN_OK;
}

/* Time a residual has been too large: grows while it is, resets when it is not,
 * holds while there is no valid reading. */
static dtn_real_t mismatch_time(dtn_real_t t, bool valid, dtn_real_t residual, dtn_real_t tolerance, dtn_real_t dt)
{
    if (!valid) {
        return t;
    }
    return DTN_FABS(residual) > tolerance ? t + dt : DTN_R(0.0);
}

dtn_status_t dtn_actuator_monitor_step(dtn_actuator_monitor_state_t *s, const dtn_actuator_monitor_params_t *p,
                                       dtn_real_t rudder_command, dtn_real_t shaft_command, dtn_real_t rudder_measured,
                                       bool rudder_valid, dtn_real_t shaft_measured, bool shaft_valid)
{
    if (s == NULL || p == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(rudder_command) || !DTN_ISFINITE(shaft_command) ||
        (rudder_valid && !DTN_ISFINITE(rudder_measured)) || (shaft_valid && !DTN_ISFINITE(shaft_measured))) {
        return DTN_ERR_INPUT;
    }
    if (!s->primed) {
        /* Start where the actuators are (or at the command before any reading). */
        s->rudder_model = rudder_valid ? rudder_measured : rudder_command;
        s->shaft_model = shaft_valid ? shaft_measured : shaft_command;
        s->primed = true;
    }
    /* (7.54) with the gear's limits; (7.53). Forward Euler at the bridge step (dt/t << 1). */
    const dtn_real_t target = dtn_saturate(rudder_command, -p->rudder_angle_max, p->rudder_angle_max);
    const dtn_real_t rate =
        dtn_saturate((target - s->rudder_model) / p->rudder_time_constant, -p->rudder_rate_max, p->rudder_rate_max);
    s->rudder_model += rate * p->dt;
    s->shaft_model += (shaft_command - s->shaft_model) / p->shaft_time_constant * p->dt;
    s->rudder_mismatch_time = mismatch_time(s->rudder_mismatch_time, rudder_valid, rudder_measured - s->rudder_model,
                                            p->rudder_tolerance, p->dt);
    s->shaft_mismatch_time =
        mismatch_time(s->shaft_mismatch_time, shaft_valid, shaft_measured - s->shaft_model, p->shaft_tolerance, p->dt);
    s->rudder_fault = s->rudder_mismatch_time > p->rudder_time;
    s->shaft_fault = s->shaft_mismatch_time > p->shaft_time;
    return DTN_OK;
}
