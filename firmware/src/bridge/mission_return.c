/* Detune firmware — the slow return to the mission after detuning. */
#include "detune/mission_return.h"

#include <stddef.h>

#include "../math/param_check.h"
#include "detune/angle.h"
#include "detune/rate_limiter.h"

void dtn_mission_return_default_params(dtn_mission_return_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->dt = DTN_R(0.1);
    p->enabled = false;
    p->roll_quiet = DTN_R(0.017453292519943295); /* 1 deg */
    p->quiet_time = DTN_R(300.0);
    p->roll_abort = DTN_R(0.03490658503988659); /* 2 deg */
    p->speed_rate = DTN_R(0.005);
    p->heading_rate = DTN_R(0.0017453292519943295); /* 0.1 deg/s */
    p->ratio_margin = DTN_R(0.25);
    p->omega_phi = DTN_R(0.328);
}

dtn_status_t dtn_mission_return_init(dtn_mission_return_state_t *s, const dtn_mission_return_params_t *p)
{
    if (s == NULL || p == NULL) {
        return DTN_ERR_NULL;
    }
    const dtn_status_t st = dtn_check_dt(p->dt);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[] = {p->roll_quiet,   p->quiet_time,   p->roll_abort, p->speed_rate,
                            p->heading_rate, p->ratio_margin, p->omega_phi};
    if (dtn_check_finite(v, (int)(sizeof v / sizeof v[0])) != DTN_OK) {
        return DTN_ERR_NOT_FINITE;
    }
    if (!(p->roll_quiet > DTN_R(0.0)) || p->quiet_time < DTN_R(0.0) || !(p->speed_rate > DTN_R(0.0)) ||
        !(p->heading_rate > DTN_R(0.0)) || p->ratio_margin < DTN_R(0.0) || !(p->ratio_margin < DTN_R(1.0)) ||
        !(p->omega_phi > DTN_R(0.0))) {
        return DTN_ERR_RANGE;
    }
    if (p->roll_abort < p->roll_quiet) {
        return DTN_ERR_ORDER;
    }
    s->phase = DTN_RETURN_WAITING;
    s->quiet_cycles = 0;
    const dtn_real_t n = -DTN_FLOOR(-(p->quiet_time / p->dt) + DTN_R(1e-9)); /* ceil, 1e-9 slack */
    if (n > DTN_R(2.0e9)) {
        return DTN_ERR_RANGE;
    }
    s->quiet_needed = (int32_t)n;
    s->speed = DTN_R(0.0);
    s->heading = DTN_R(0.0);
    s->side = -1;
    return DTN_OK;
}

/* One rate-limited move of x towards target. */
static dtn_real_t towards(dtn_real_t x, dtn_real_t target, dtn_real_t step)
{
    const dtn_real_t d = target - x;
    return x + dtn_saturate(d, -step, step);
}

/* Is (u, psi) on the detuned side and outside the margin? */
static bool clear_of_band(const dtn_mission_return_state_t *s, const dtn_mission_return_params_t *p,
                          const dtn_sea_t *sea, dtn_real_t u, dtn_real_t psi)
{
    const dtn_real_t ratio = dtn_encounter_frequency(sea, u, psi) / p->omega_phi;
    return (s->side < 0) ? ratio <= DTN_R(2.0) - p->ratio_margin : ratio >= DTN_R(2.0) + p->ratio_margin;
}

dtn_status_t dtn_mission_return_step(dtn_mission_return_state_t *s, const dtn_mission_return_params_t *p,
                                     const dtn_sea_t *sea, dtn_real_t amplitude, dtn_real_t u_law, dtn_real_t psi_law,
                                     dtn_real_t u_mission, dtn_real_t psi_mission, dtn_mission_return_output_t *out)
{
    if (s == NULL || p == NULL || sea == NULL || out == NULL) {
        return DTN_ERR_NULL;
    }
    const bool returning = s->phase != DTN_RETURN_WAITING;
    out->in_control = returning;
    out->speed_setpoint = returning ? s->speed : u_law;
    out->heading_setpoint = returning ? s->heading : psi_law;
    out->margin_limited = false;
    out->home = false;
    if (!DTN_ISFINITE(amplitude) || !DTN_ISFINITE(u_law) || !DTN_ISFINITE(psi_law) || !DTN_ISFINITE(u_mission) ||
        !DTN_ISFINITE(psi_mission) || !DTN_ISFINITE(sea->omega_0)) {
        return DTN_ERR_INPUT;
    }
    if (!p->enabled || s->phase == DTN_RETURN_STOPPED) {
        return DTN_OK;
    }
    if (s->phase == DTN_RETURN_WAITING) {
        s->quiet_cycles = (amplitude < p->roll_quiet) ? s->quiet_cycles + 1 : 0;
        if (s->quiet_cycles < s->quiet_needed) {
            return DTN_OK;
        }
        /* Start from the law's set-points, on the side of 2 omega_phi they reached. */
        s->phase = DTN_RETURN_RETURNING;
        s->speed = u_law;
        s->heading = dtn_wrap_pi(psi_law);
        s->side = 1;
        if (dtn_encounter_frequency(sea, u_law, psi_law) < DTN_R(2.0) * p->omega_phi) {
            s->side = -1;
        }
        out->in_control = true;
    }
    if (amplitude > p->roll_abort) {
        s->phase = DTN_RETURN_STOPPED; /* the roll came back: hold here */
        out->speed_setpoint = s->speed;
        out->heading_setpoint = s->heading;
        return DTN_OK;
    }
    const dtn_real_t u_next = towards(s->speed, u_mission, p->speed_rate * p->dt);
    const dtn_real_t psi_next =
        dtn_wrap_pi(s->heading + towards(DTN_R(0.0), dtn_angle_diff(psi_mission, s->heading), p->heading_rate * p->dt));
    if (clear_of_band(s, p, sea, u_next, psi_next)) {
        s->speed = u_next;
        s->heading = psi_next;
    } else {
        out->margin_limited = true;
        /* The speed that puts omega_e on the margin at the next heading, (7.16)
         * inverted; a hair inside the margin, so rounding cannot put it on the
         * wrong side. None in beam seas (speed has no authority there). */
        const dtn_real_t margin_omega =
            (DTN_R(2.0) + (dtn_real_t)s->side * (p->ratio_margin + DTN_R(1e-6))) * p->omega_phi;
        bool turned = false;
        dtn_real_t u_margin = DTN_R(0.0);
        if (dtn_speed_for_encounter_frequency(sea, margin_omega, psi_next, DTN_R(1e-6), &u_margin) == DTN_OK) {
            const dtn_real_t u_turn = towards(s->speed, u_margin, p->speed_rate * p->dt);
            if (u_margin >= DTN_R(0.0) && clear_of_band(s, p, sea, u_turn, psi_next)) {
                s->speed = u_turn;
                s->heading = psi_next;
                turned = true;
            }
        }
        if (!turned && clear_of_band(s, p, sea, u_next, s->heading)) {
            s->speed = u_next;
        }
    }
    out->speed_setpoint = s->speed;
    out->heading_setpoint = s->heading;
    out->home = s->speed == u_mission && dtn_angle_diff(psi_mission, s->heading) == DTN_R(0.0);
    return DTN_OK;
}
