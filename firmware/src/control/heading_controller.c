/* Detune firmware — PD heading autopilot (7.43) with a third-order reference model. */
#include "detune/heading_controller.h"

#include <stddef.h>
#include <string.h>

#include "../math/param_check.h"
#include "detune/angle.h"
#include "detune/rate_limiter.h"

dtn_status_t dtn_heading_controller_place_poles(dtn_heading_controller_params_t *p, dtn_real_t omega_n, dtn_real_t zeta)
{
    if (p == NULL) {
        return DTN_ERR_NULL;
    }
    /* (7.44) divided by t_n, matched to s^2 + 2 zeta omega_n s + omega_n^2. */
    const dtn_real_t kp = p->ship.nomoto_t * omega_n * omega_n / p->ship.nomoto_k;
    const dtn_real_t kd = (DTN_R(2.0) * zeta * omega_n * p->ship.nomoto_t - DTN_R(1.0)) / p->ship.nomoto_k;
    /* Any finite result places the poles: the coefficients of (7.44) become t_n,
     * 2 zeta omega_n t_n and omega_n^2 t_n, of one sign. The signs of the gains
     * follow the model: both > 0 for Table 7.1 (t_n, k_n < 0); k_p < 0 for a
     * course-stable ship whose positive rudder turns to port (t_n > 0 > k_n, the
     * 6-DOF plant's rudder), with k_d < 0 too once 2 zeta omega_n t_n > 1. */
    if (!(omega_n > DTN_R(0.0)) || !(zeta > DTN_R(0.0)) || !DTN_ISFINITE(kp) || !DTN_ISFINITE(kd) || kp == DTN_R(0.0)) {
        return DTN_ERR_RANGE;
    }
    p->k_p = kp;
    p->k_d = kd;
    return DTN_OK;
}

void dtn_heading_controller_default_params(dtn_heading_controller_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->dt = DTN_R(0.1);
    dtn_ship_model_default(&p->ship); /* Table 7.1 Nomoto model */
    p->omega_ref = DTN_R(0.03);
    p->zeta_ref = DTN_R(1.0);
    p->delta_max = DTN_R(0.61086523819801535); /* 35 deg */
    p->yaw_rate_max = DTN_R(1.0);
    p->yaw_rate_cutoff = DTN_R(0.5);
    p->k_p = DTN_R(0.0);
    p->k_d = DTN_R(0.0);
    (void)dtn_heading_controller_place_poles(p, DTN_R(0.04), DTN_R(0.9));
}

/* e^(M) for a 4x4 M by scaling and squaring of a Taylor series: M is scaled
 * by 2^-s until its max-row-sum norm is <= 0.5, then 12 Taylor terms leave a
 * truncation error < 0.5^13/13! ~ 2e-14, and s squarings restore e^M. */
static void expm4(const dtn_real_t m[4][4], dtn_real_t out[4][4])
{
    dtn_real_t norm = DTN_R(0.0);
    for (int i = 0; i < 4; ++i) {
        dtn_real_t row = DTN_R(0.0);
        for (int j = 0; j < 4; ++j) {
            row += DTN_FABS(m[i][j]);
        }
        norm = row > norm ? row : norm;
    }
    int squarings = 0;
    dtn_real_t scale = DTN_R(1.0);
    while (norm * scale > DTN_R(0.5) && squarings < 60) { /* at most 60 halvings: bounded */
        scale *= DTN_R(0.5);
        ++squarings;
    }
    dtn_real_t a[4][4];
    dtn_real_t term[4][4];
    dtn_real_t tmp[4][4];
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            a[i][j] = m[i][j] * scale;
            out[i][j] = (i == j) ? DTN_R(1.0) : DTN_R(0.0);
            term[i][j] = out[i][j];
        }
    }
    for (int k = 1; k <= 12; ++k) {
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) {
                dtn_real_t acc = DTN_R(0.0);
                for (int l = 0; l < 4; ++l) {
                    acc += term[i][l] * a[l][j];
                }
                tmp[i][j] = acc / (dtn_real_t)k;
            }
        }
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) {
                term[i][j] = tmp[i][j];
                out[i][j] += term[i][j];
            }
        }
    }
    for (int s = 0; s < squarings; ++s) {
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) {
                dtn_real_t acc = DTN_R(0.0);
                for (int l = 0; l < 4; ++l) {
                    acc += out[i][l] * out[l][j];
                }
                tmp[i][j] = acc;
            }
        }
        memcpy(out, tmp, sizeof tmp);
    }
}

dtn_status_t dtn_heading_controller_init(dtn_heading_controller_state_t *state,
                                         const dtn_heading_controller_params_t *p)
{
    if (state == NULL || p == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_status_t st = dtn_check_dt(p->dt);
    if (st != DTN_OK) {
        return st;
    }
    st = dtn_ship_model_check(&p->ship);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[] = {p->k_p,       p->k_d,          p->omega_ref,      p->zeta_ref,
                            p->delta_max, p->yaw_rate_max, p->yaw_rate_cutoff};
    st = dtn_check_finite(v, (int)(sizeof v / sizeof v[0]));
    if (st != DTN_OK) {
        return st;
    }
    st = dtn_check_corner(p->omega_ref, p->dt);
    if (st != DTN_OK) {
        return st;
    }
    if (!(p->zeta_ref > DTN_R(0.0)) || p->zeta_ref > DTN_R(10.0) || !(p->delta_max > DTN_R(0.0)) ||
        p->delta_max > DTN_R(1.5707963267948966) || !(p->yaw_rate_max > DTN_R(0.0))) {
        return DTN_ERR_RANGE;
    }
    const dtn_filter1_params_t rate_filter = {p->dt, p->yaw_rate_cutoff};
    st = dtn_lowpass1_init(&state->yaw_rate_lp, &rate_filter);
    if (st != DTN_OK) {
        return st;
    }
    /* Stability of (7.44): a second-order polynomial is Hurwitz iff its three
     * coefficients are nonzero with one sign; here the sign of t_n. */
    const dtn_real_t c2 = p->ship.nomoto_t;
    const dtn_real_t c1 = DTN_R(1.0) + p->ship.nomoto_k * p->k_d;
    const dtn_real_t c0 = p->ship.nomoto_k * p->k_p;
    const bool stable = (c2 > DTN_R(0.0)) ? (c1 > DTN_R(0.0) && c0 > DTN_R(0.0)) : (c1 < DTN_R(0.0) && c0 < DTN_R(0.0));
    if (!stable) {
        return DTN_ERR_RANGE;
    }
    /* Why: the reference model must be slower than the loop that tracks it. */
    if (p->omega_ref * p->omega_ref > c0 / c2) {
        return DTN_ERR_TIME_SCALE;
    }

    /* Reference model x' = A x + B psi_d, x = [x_lp, psi_r, psi_r']:
     *   x_lp'   = w (psi_d - x_lp)
     *   psi_r'' = w^2 (x_lp - psi_r) - 2 zeta w psi_r'.
     * Zero-order-hold discretisation via e^([A B; 0 0] dt). */
    const dtn_real_t w = p->omega_ref;
    const dtn_real_t h = p->dt;
    const dtn_real_t m[4][4] = {
        {-w * h, DTN_R(0.0), DTN_R(0.0), w * h},
        {DTN_R(0.0), DTN_R(0.0), h, DTN_R(0.0)},
        {w * w * h, -w * w * h, -DTN_R(2.0) * p->zeta_ref * w * h, DTN_R(0.0)},
        {DTN_R(0.0), DTN_R(0.0), DTN_R(0.0), DTN_R(0.0)},
    };
    dtn_real_t e[4][4];
    expm4(m, e);
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            state->phi[i][j] = e[i][j];
        }
        state->gam[i] = e[i][3];
        state->x[i] = DTN_R(0.0);
    }
    state->rudder = DTN_R(0.0);
    state->saturated = false;
    state->primed = false;
    return DTN_OK;
}

void dtn_heading_controller_reset(dtn_heading_controller_state_t *state, dtn_real_t psi_r)
{
    if (state == NULL || !DTN_ISFINITE(psi_r)) {
        return;
    }
    const dtn_real_t a = dtn_wrap_pi(psi_r);
    state->x[0] = a;
    state->x[1] = a;
    state->x[2] = DTN_R(0.0);
    state->primed = true;
}

static void fill_reference(const dtn_heading_controller_state_t *s, const dtn_heading_controller_params_t *p,
                           dtn_heading_controller_output_t *out)
{
    const dtn_real_t w = p->omega_ref;
    out->psi_r = s->x[1];
    out->psi_r_dot = s->x[2];
    out->psi_r_ddot = w * w * (s->x[0] - s->x[1]) - DTN_R(2.0) * p->zeta_ref * w * s->x[2];
}

dtn_status_t dtn_heading_controller_step(dtn_heading_controller_state_t *state,
                                         const dtn_heading_controller_params_t *p, dtn_real_t psi_d, dtn_real_t psi,
                                         dtn_real_t r, dtn_heading_controller_output_t *out)
{
    if (state == NULL || p == NULL || out == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(psi_d) || !DTN_ISFINITE(psi) || !DTN_ISFINITE(r)) {
        fill_reference(state, p, out);
        out->rudder_setpoint = state->rudder;
        out->saturated = state->saturated;
        return DTN_ERR_INPUT;
    }
    psi = dtn_wrap_pi(psi);
    r = dtn_saturate(r, -p->yaw_rate_max, p->yaw_rate_max);
    if (!state->primed) {
        dtn_heading_controller_reset(state, psi);
        dtn_filter1_reset(&state->yaw_rate_lp, r);
    }
    r = dtn_filter1_step(&state->yaw_rate_lp, r);

    /* Control law (7.43) on the current reference (psi_r, psi_r'). */
    const dtn_real_t e = dtn_angle_diff(psi, state->x[1]);
    const dtn_real_t delta = -p->k_p * e - p->k_d * (r - state->x[2]);
    const dtn_real_t sat = dtn_saturate(delta, -p->delta_max, p->delta_max);
    state->rudder = sat;
    state->saturated = (sat != delta);
    fill_reference(state, p, out);
    out->rudder_setpoint = sat;
    out->saturated = state->saturated;

    /* Advance the reference model by one step. The target is expressed next
     * to the low-pass state (shortest way round), and the two angle states
     * are shifted together by 2 pi when psi_r leaves (-pi, pi]: the model is
     * linear and shift-invariant in angle, so the shift changes nothing but
     * keeps the numbers bounded. */
    const dtn_real_t target = state->x[0] + dtn_angle_diff(psi_d, state->x[0]);
    dtn_real_t xn[3];
    for (int i = 0; i < 3; ++i) {
        xn[i] = state->phi[i][0] * state->x[0] + state->phi[i][1] * state->x[1] + state->phi[i][2] * state->x[2] +
                state->gam[i] * target;
    }
    const dtn_real_t shift = dtn_wrap_pi(xn[1]) - xn[1];
    state->x[0] = xn[0] + shift;
    state->x[1] = xn[1] + shift;
    state->x[2] = xn[2];
    return DTN_OK;
}
