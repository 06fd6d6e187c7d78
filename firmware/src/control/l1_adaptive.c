/* Detune firmware — L1 adaptive speed (7.56)-(7.64) and heading (7.65)-(7.74) controllers. */
#include "detune/l1_adaptive.h"

#include <stddef.h>

#include "../math/param_check.h"
#include "detune/angle.h"
#include "detune/rate_limiter.h"

/* ---- shared helpers ------------------------------------------------------ */

dtn_real_t dtn_l1_proj(dtn_real_t th, dtn_real_t y, dtn_real_t lo, dtn_real_t hi, dtn_real_t eps)
{
    const dtn_real_t c = DTN_R(0.5) * (lo + hi);
    const dtn_real_t hw = DTN_R(0.5) * (hi - lo);
    if (!(hw > DTN_R(0.0))) {
        return DTN_R(0.0);
    }
    const dtn_real_t hin = (DTN_R(1.0) - eps) * hw;
    const dtn_real_t d = th - c;
    const dtn_real_t f = (d * d - hin * hin) / (hw * hw - hin * hin);
    /* Hovakimyan and Cao, Definition B.3, for one scalar: the gradient of f
     * is 2 d / (h^2 - h_in^2), so "y points outwards" is y d > 0. */
    if (f > DTN_R(0.0) && y * d > DTN_R(0.0)) {
        const dtn_real_t g = DTN_R(1.0) - f;
        return y * (g > DTN_R(0.0) ? g : DTN_R(0.0));
    }
    return y;
}

void dtn_l1_lyapunov2(dtn_real_t a1, dtn_real_t a2, dtn_real_t q, dtn_real_t p[2][2])
{
    /* A^T P + P A = -q I with A = [0 1; a1 a2], P = [p1 p2; p2 p3]:
     *   (1,1): 2 a1 p2 = -q;  (2,2): 2 (p2 + a2 p3) = -q;  (1,2): a1 p3 + p1 + a2 p2 = 0. */
    const dtn_real_t p2 = -q / (DTN_R(2.0) * a1);
    const dtn_real_t p3 = (-DTN_R(0.5) * q - p2) / a2;
    const dtn_real_t p1 = -a1 * p3 - a2 * p2;
    p[0][0] = p1;
    p[0][1] = p2;
    p[1][0] = p2;
    p[1][1] = p3;
}

static void filter_init(dtn_l1_filter_t *f, dtn_real_t w0, dtn_real_t wn, dtn_real_t dt)
{
    /* Exact ZOH of x' = [0 1; 0 -wn] x + [0 1]^T e. */
    const dtn_real_t e = DTN_EXP(-wn * dt);
    const dtn_real_t g = (DTN_R(1.0) - e) / wn;
    f->phi[0][0] = DTN_R(1.0);
    f->phi[0][1] = g;
    f->phi[1][0] = DTN_R(0.0);
    f->phi[1][1] = e;
    f->gam[0] = (dt - g) / wn;
    f->gam[1] = g;
    f->c[0] = w0;
    f->c[1] = DTN_R(1.0);
    f->x[0] = DTN_R(0.0);
    f->x[1] = DTN_R(0.0);
}

static dtn_real_t filter_out(const dtn_l1_filter_t *f)
{
    return f->c[0] * f->x[0] + f->c[1] * f->x[1];
}

/* The state after one step with input e (phi[1][0] = 0: D(s)'s pole at 0). */
static void filter_next(const dtn_l1_filter_t *f, dtn_real_t e, dtn_real_t x[2])
{
    x[0] = f->phi[0][0] * f->x[0] + f->phi[0][1] * f->x[1] + f->gam[0] * e;
    x[1] = f->phi[1][1] * f->x[1] + f->gam[1] * e;
}

static void filter_step(dtn_l1_filter_t *f, dtn_real_t e)
{
    dtn_real_t x[2];
    filter_next(f, e, x);
    f->x[0] = dtn_clip_big(x[0]);
    f->x[1] = dtn_clip_big(x[1]);
}

/* Is the discrete loop x+ = (Phi - g k Gamma C) x stable (Jury, 2x2)? */
static bool loop_stable(const dtn_l1_filter_t *f, dtn_real_t gk)
{
    const dtn_real_t m00 = f->phi[0][0] - gk * f->gam[0] * f->c[0];
    const dtn_real_t m01 = f->phi[0][1] - gk * f->gam[0] * f->c[1];
    const dtn_real_t m10 = f->phi[1][0] - gk * f->gam[1] * f->c[0];
    const dtn_real_t m11 = f->phi[1][1] - gk * f->gam[1] * f->c[1];
    const dtn_real_t tr = m00 + m11, det = m00 * m11 - m01 * m10;
    return DTN_FABS(det) < DTN_R(1.0) && DTN_FABS(tr) < DTN_R(1.0) + det;
}

static dtn_real_t clamp_est(dtn_real_t x, dtn_real_t lo, dtn_real_t hi, bool *at)
{
    const dtn_real_t y = dtn_saturate(x, lo, hi);
    if (y <= lo || y >= hi) {
        *at = true;
    }
    return y;
}

/* ---- speed --------------------------------------------------------------- */

void dtn_l1_speed_default_params(dtn_l1_speed_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->dt = DTN_R(0.1);
    p->substeps = 10;
    p->mass = DTN_R(7.6654e7);     /* Table 7.1 */
    p->added_mass = DTN_R(-7.746e6);
    p->x_u = DTN_R(0.0);
    p->rho = DTN_R(1025.0);        /* Section 7.5.2 */
    p->thrust_deduction = DTN_R(0.1);
    p->wake_fraction = DTN_R(0.1);
    p->prop_diameter = DTN_R(8.0);
    p->alpha1 = DTN_R(0.4243);
    p->alpha2 = DTN_R(-0.9435);
    p->n_min = DTN_R(0.0);
    p->n_max = DTN_R(2.5);
    p->a_m = DTN_R(-0.05);
    p->gamma = DTN_R(1.0e8);
    p->q = DTN_R(1.0e6);
    p->k = DTN_R(3.0);
    p->omega_0 = DTN_R(0.0167);
    p->omega_n = DTN_R(0.05);
    p->theta_min = DTN_R(-3.0e5);
    p->theta_max = DTN_R(3.0e5);
    p->sigma_min = DTN_R(-3.0e6);
    p->sigma_max = DTN_R(3.0e6);
    p->theta0 = DTN_R(0.0);
    p->sigma0 = DTN_R(0.0);
    p->proj_eps = DTN_R(0.1);
    p->u_abs_max = DTN_R(20.0);
    p->use_shaft_feedback = true;
}

static dtn_status_t speed_check(const dtn_l1_speed_params_t *p)
{
    dtn_status_t st = dtn_check_dt(p->dt);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[] = {p->mass, p->added_mass, p->x_u, p->rho, p->thrust_deduction,
                            p->wake_fraction, p->prop_diameter, p->alpha1, p->alpha2, p->n_min,
                            p->n_max, p->a_m, p->gamma, p->q, p->k, p->omega_0, p->omega_n,
                            p->theta_min, p->theta_max, p->sigma_min, p->sigma_max, p->theta0,
                            p->sigma0, p->proj_eps, p->u_abs_max};
    st = dtn_check_finite(v, (int)(sizeof v / sizeof v[0]));
    if (st != DTN_OK) {
        return st;
    }
    if (p->substeps < 1 || p->substeps > 1000 || !(p->mass > DTN_R(0.0)) ||
        !(p->mass - p->added_mass > DTN_R(0.0)) || p->x_u > DTN_R(0.0) || !(p->rho > DTN_R(0.0)) ||
        p->thrust_deduction < DTN_R(0.0) || !(p->thrust_deduction < DTN_R(1.0)) ||
        p->wake_fraction < DTN_R(0.0) || !(p->wake_fraction < DTN_R(1.0)) ||
        !(p->prop_diameter > DTN_R(0.0)) || !(p->alpha1 > DTN_R(0.0)) || p->alpha2 > DTN_R(0.0) ||
        p->n_min < DTN_R(0.0) || !(p->a_m < DTN_R(0.0)) || !(p->gamma > DTN_R(0.0)) ||
        !(p->q > DTN_R(0.0)) || !(p->k > DTN_R(0.0)) || !(p->omega_0 > DTN_R(0.0)) ||
        !(p->omega_n > DTN_R(0.0)) || !(p->proj_eps > DTN_R(0.0)) || !(p->proj_eps < DTN_R(1.0)) ||
        !(p->u_abs_max > DTN_R(0.0))) {
        return DTN_ERR_RANGE;
    }
    if (!(p->n_min < p->n_max) || !(p->theta_min < p->theta_max) || !(p->sigma_min < p->sigma_max)) {
        return DTN_ERR_ORDER;
    }
    if (p->theta0 < p->theta_min || p->theta0 > p->theta_max || p->sigma0 < p->sigma_min ||
        p->sigma0 > p->sigma_max) {
        return DTN_ERR_RANGE;
    }
    return DTN_OK;
}

dtn_status_t dtn_l1_speed_init(dtn_l1_speed_state_t *s, const dtn_l1_speed_params_t *p)
{
    if (s == NULL || p == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_status_t st = speed_check(p);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t mt = p->mass - p->added_mass;
    s->a_sp = p->x_u / mt;
    s->b_sp = DTN_R(1.0) / mt;
    s->k_g = -p->a_m / s->b_sp;                 /* -1/(a_m^-1 b_sp), (7.62) */
    s->tau_m_gain = -(s->a_sp - p->a_m) / s->b_sp; /* tau_m = -(a_sp - a_m)/b_sp u */
    const dtn_real_t d = p->prop_diameter;
    s->t_nn = p->rho * d * d * d * d * p->alpha1; /* (7.52) */
    s->t_nv = p->rho * d * d * d * p->alpha2;
    const dtn_real_t pl = p->q / (DTN_R(-2.0) * p->a_m); /* a_m P + P a_m = -q */
    s->gpb = p->gamma * pl * s->b_sp;
    s->h = p->dt / (dtn_real_t)p->substeps;
    filter_init(&s->d, p->omega_0, p->omega_n, p->dt);
    /* The loop tau_a -> eta has unit gain (eta contains tau_a itself). */
    if (!loop_stable(&s->d, p->k)) {
        return DTN_ERR_TIME_SCALE;
    }
    /* Adaptation frequency: u~' = a_m u~ + b (theta~ |u| + sigma~),
     * estimates' = -Gamma P b u~ reg: omega_a^2 ~ Gamma P b^2 (1 + u_max^2). */
    const dtn_real_t wa2 = s->gpb * s->b_sp * (DTN_R(1.0) + p->u_abs_max * p->u_abs_max);
    if (wa2 * s->h * s->h > DTN_R(1.0) || -p->a_m * s->h > DTN_R(1.0)) {
        return DTN_ERR_TIME_SCALE;
    }
    s->u_hat = DTN_R(0.0);
    s->theta_hat = p->theta0;
    s->sigma_hat = p->sigma0;
    s->tau_a = DTN_R(0.0);
    s->n_d = p->n_min;
    s->primed = false;
    return DTN_OK;
}

void dtn_l1_speed_reset(dtn_l1_speed_state_t *s, const dtn_l1_speed_params_t *p, dtn_real_t u,
                        dtn_real_t thrust)
{
    if (s == NULL || p == NULL || !DTN_ISFINITE(u) || !DTN_ISFINITE(thrust)) {
        return;
    }
    u = dtn_saturate(u, -p->u_abs_max, p->u_abs_max);
    s->u_hat = u;
    s->theta_hat = p->theta0;
    s->sigma_hat = p->sigma0;
    /* At rest (e = 0) the filter output is omega_0 x_1; tau_a = -k omega_0 x_1. */
    s->tau_a = dtn_clip_big(thrust) - s->tau_m_gain * u;
    s->d.x[0] = -s->tau_a / (p->k * p->omega_0);
    s->d.x[1] = DTN_R(0.0);
    s->primed = true;
}

/* Inverse of (7.51) on its increasing branch at speed u; *below when the
 * demand is under the propeller's minimum (then n = n*). */
static dtn_real_t shaft_for_thrust(const dtn_l1_speed_state_t *s, const dtn_l1_speed_params_t *p,
                                   dtn_real_t tau, dtn_real_t u, bool *below)
{
    const dtn_real_t va = (DTN_R(1.0) - p->wake_fraction) * u;
    const dtn_real_t n_star = -s->t_nv * va / (DTN_R(2.0) * s->t_nn);
    const dtn_real_t disc = n_star * n_star + tau / ((DTN_R(1.0) - p->thrust_deduction) * s->t_nn);
    *below = disc < DTN_R(0.0);
    return disc > DTN_R(0.0) ? n_star + DTN_SQRT(disc) : n_star;
}

static dtn_real_t thrust_of(const dtn_l1_speed_state_t *s, const dtn_l1_speed_params_t *p,
                            dtn_real_t n, dtn_real_t u)
{
    const dtn_real_t an = DTN_FABS(n);
    return (DTN_R(1.0) - p->thrust_deduction) *
           (s->t_nn * an * n + s->t_nv * an * (DTN_R(1.0) - p->wake_fraction) * u); /* (7.51) */
}

dtn_status_t dtn_l1_speed_step(dtn_l1_speed_state_t *s, const dtn_l1_speed_params_t *p,
                               dtn_real_t u_d, dtn_real_t u, dtn_real_t n_meas,
                               dtn_l1_speed_output_t *out)
{
    if (s == NULL || p == NULL || out == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(u_d) || !DTN_ISFINITE(u) || (p->use_shaft_feedback && !DTN_ISFINITE(n_meas))) {
        out->shaft_speed_setpoint = s->n_d;
        return DTN_ERR_INPUT;
    }
    u = dtn_saturate(u, -p->u_abs_max, p->u_abs_max);
    u_d = dtn_saturate(u_d, -p->u_abs_max, p->u_abs_max);
    if (!s->primed) {
        s->u_hat = u;
        s->primed = true;
    }
    const dtn_real_t au = DTN_FABS(u);

    /* Control law (7.62): tau_a from the filter state, tau_1c,d = tau_a + tau_m. */
    const dtn_real_t tau_a_cmd = -p->k * filter_out(&s->d);
    const dtn_real_t tau_m = s->tau_m_gain * u;
    const dtn_real_t demand = tau_a_cmd + tau_m;
    bool below = false;
    const dtn_real_t n_raw = shaft_for_thrust(s, p, demand, u, &below);
    const dtn_real_t n_d = dtn_saturate(n_raw, p->n_min, p->n_max);
    s->n_d = n_d;
    const bool limited = below || (n_d != n_raw);
    const dtn_real_t applied = limited ? thrust_of(s, p, n_d, u) : demand;
    /* The thrust that enters eta and the predictor: the one the actuator is
     * asked for, or with shaft feedback the one the measured shaft speed
     * gives through (7.51) (the shaft lag (7.53) is then seen, not guessed). */
    const dtn_real_t used = p->use_shaft_feedback
                                ? thrust_of(s, p, dtn_saturate(n_meas, DTN_R(-2.0) * p->n_max,
                                                               DTN_R(2.0) * p->n_max), u)
                                : applied;
    const dtn_real_t tau_a = used - tau_m;
    s->tau_a = tau_a;

    /* eta = tau_a + thetah |u| + sigmah; the filter integrates eta - k_g u_d,
     * except in the direction that pushes further into the shaft limit. */
    const dtn_real_t e = tau_a + s->theta_hat * au + s->sigma_hat - s->k_g * u_d;
    const bool hold = limited && ((applied < demand && e < DTN_R(0.0)) ||
                                  (applied > demand && e > DTN_R(0.0)));
    if (!hold) {
        filter_step(&s->d, e);
    }

    /* Predictor (7.58) and adaptation (7.60)-(7.61) over [t_k, t_k + dt]. */
    bool at = false;
    for (int32_t j = 0; j < p->substeps; ++j) {
        const dtn_real_t ut = s->u_hat - u;
        const dtn_real_t yt = -ut * s->gpb * au;
        const dtn_real_t ys = -ut * s->gpb;
        s->theta_hat = clamp_est(
            s->theta_hat + s->h * dtn_l1_proj(s->theta_hat, yt, p->theta_min, p->theta_max, p->proj_eps),
            p->theta_min, p->theta_max, &at);
        s->sigma_hat = clamp_est(
            s->sigma_hat + s->h * dtn_l1_proj(s->sigma_hat, ys, p->sigma_min, p->sigma_max, p->proj_eps),
            p->sigma_min, p->sigma_max, &at);
        s->u_hat += s->h * (p->a_m * s->u_hat +
                            s->b_sp * (tau_a + s->theta_hat * au + s->sigma_hat));
        s->u_hat = dtn_saturate(s->u_hat, DTN_R(-2.0) * p->u_abs_max, DTN_R(2.0) * p->u_abs_max);
    }

    out->shaft_speed_setpoint = n_d;
    out->thrust_demand = demand;
    out->thrust_applied = applied;
    out->u_hat = s->u_hat;
    out->theta_hat = s->theta_hat;
    out->sigma_hat = s->sigma_hat;
    out->shaft_limited = limited;
    out->estimate_at_bound = at;
    return DTN_OK;
}

/* ---- heading ------------------------------------------------------------- */

void dtn_l1_heading_default_params(dtn_l1_heading_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->dt = DTN_R(0.1);
    p->substeps = 10;
    p->a_m1 = DTN_R(-0.01);
    p->a_m2 = DTN_R(-0.14);
    p->gamma = DTN_R(100.0);
    p->q = DTN_R(1.0e-3);
    p->k = DTN_R(2500.0);
    p->omega_0 = DTN_R(0.0667);
    p->omega_n = DTN_R(0.2);
    p->theta_min[0] = DTN_R(-0.1);
    p->theta_max[0] = DTN_R(0.1);
    p->theta_min[1] = DTN_R(-0.5);
    p->theta_max[1] = DTN_R(0.5);
    p->sigma_min = DTN_R(-0.01);
    p->sigma_max = DTN_R(0.01);
    p->omega_min = DTN_R(0.0);
    p->omega_max = DTN_R(5.0e-3);
    p->theta0[0] = DTN_R(0.0);
    p->theta0[1] = DTN_R(0.0);
    p->sigma0 = DTN_R(0.0);
    p->omega0 = DTN_R(0.0);
    p->proj_eps = DTN_R(0.1);
    p->delta_max = DTN_R(0.61086523819801535); /* 35 deg */
    p->delta_rate_max = DTN_R(1.0); /* rad/s: no gear limit, the loop of Section 7.5.3 (see the header) */
    p->yaw_rate_max = DTN_R(1.0);
    p->use_rudder_feedback = false;
}

static dtn_status_t heading_check(const dtn_l1_heading_params_t *p)
{
    dtn_status_t st = dtn_check_dt(p->dt);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[] = {p->a_m1, p->a_m2, p->gamma, p->q, p->k, p->omega_0, p->omega_n,
                            p->theta_min[0], p->theta_max[0], p->theta_min[1], p->theta_max[1],
                            p->sigma_min, p->sigma_max, p->omega_min, p->omega_max,
                            p->theta0[0], p->theta0[1], p->sigma0, p->omega0, p->proj_eps,
                            p->delta_max, p->delta_rate_max, p->yaw_rate_max};
    st = dtn_check_finite(v, (int)(sizeof v / sizeof v[0]));
    if (st != DTN_OK) {
        return st;
    }
    if (p->substeps < 1 || p->substeps > 1000 || !(p->a_m1 < DTN_R(0.0)) ||
        !(p->a_m2 < DTN_R(0.0)) || !(p->gamma > DTN_R(0.0)) || !(p->q > DTN_R(0.0)) ||
        !(p->k > DTN_R(0.0)) || !(p->omega_0 > DTN_R(0.0)) || !(p->omega_n > DTN_R(0.0)) ||
        !(p->proj_eps > DTN_R(0.0)) || !(p->proj_eps < DTN_R(1.0)) || p->omega_min < DTN_R(0.0) ||
        !(p->delta_max > DTN_R(0.0)) || p->delta_max > DTN_R(1.5707963267948966) ||
        !(p->delta_rate_max > DTN_R(0.0)) || !(p->yaw_rate_max > DTN_R(0.0))) {
        return DTN_ERR_RANGE;
    }
    if (!(p->theta_min[0] < p->theta_max[0]) || !(p->theta_min[1] < p->theta_max[1]) ||
        !(p->sigma_min < p->sigma_max) || !(p->omega_min < p->omega_max)) {
        return DTN_ERR_ORDER;
    }
    for (int i = 0; i < 2; ++i) {
        if (p->theta0[i] < p->theta_min[i] || p->theta0[i] > p->theta_max[i]) {
            return DTN_ERR_RANGE;
        }
    }
    if (p->sigma0 < p->sigma_min || p->sigma0 > p->sigma_max || p->omega0 < p->omega_min ||
        p->omega0 > p->omega_max) {
        return DTN_ERR_RANGE;
    }
    return DTN_OK;
}

dtn_status_t dtn_l1_heading_init(dtn_l1_heading_state_t *s, const dtn_l1_heading_params_t *p)
{
    if (s == NULL || p == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_status_t st = heading_check(p);
    if (st != DTN_OK) {
        return st;
    }
    dtn_l1_lyapunov2(p->a_m1, p->a_m2, p->q, s->p);
    s->pb[0] = s->p[0][1]; /* P B, B = [0 1]^T */
    s->pb[1] = s->p[1][1];
    s->k_g = -p->a_m1; /* -1/(C^T A_m^-1 B), A_m^-1 B = [1/a_m1, 0]^T */
    s->h = p->dt / (dtn_real_t)p->substeps;
    filter_init(&s->d, p->omega_0, p->omega_n, p->dt);
    s->filter_b = -p->k * (s->d.c[0] * s->d.gam[0] + s->d.c[1] * s->d.gam[1]); /* < 0: gam, c > 0 */
    /* The loop delta -> eta has gain omegah in [omega_min, omega_max]; the
     * Jury conditions are affine in it, so the end points decide. */
    if (!loop_stable(&s->d, p->omega_max * p->k) ||
        (p->omega_min > DTN_R(0.0) && !loop_stable(&s->d, p->omega_min * p->k))) {
        return DTN_ERR_TIME_SCALE;
    }
    /* Adaptation frequency ~ sqrt(Gamma |PB| |reg|^2), reg = [1, psi, r, delta]
     * with |psi| <= pi. */
    const dtn_real_t reg2 = DTN_R(1.0) + DTN_PI * DTN_PI + p->yaw_rate_max * p->yaw_rate_max +
                            p->delta_max * p->delta_max;
    const dtn_real_t pbn = DTN_FABS(s->pb[0]) + DTN_FABS(s->pb[1]);
    if (p->gamma * pbn * reg2 * s->h * s->h > DTN_R(1.0)) {
        return DTN_ERR_TIME_SCALE;
    }
    s->x_hat[0] = s->x_hat[1] = DTN_R(0.0);
    s->theta_hat[0] = p->theta0[0];
    s->theta_hat[1] = p->theta0[1];
    s->sigma_hat = p->sigma0;
    s->omega_hat = p->omega0;
    s->delta = DTN_R(0.0);
    s->psi_origin = DTN_R(0.0);
    s->primed = false;
    return DTN_OK;
}

void dtn_l1_heading_reset(dtn_l1_heading_state_t *s, const dtn_l1_heading_params_t *p,
                          dtn_real_t psi_origin, dtn_real_t psi)
{
    if (s == NULL || p == NULL || !DTN_ISFINITE(psi_origin) || !DTN_ISFINITE(psi)) {
        return;
    }
    s->psi_origin = dtn_wrap_pi(psi_origin);
    s->x_hat[0] = dtn_angle_diff(psi, s->psi_origin);
    s->x_hat[1] = DTN_R(0.0);
    s->theta_hat[0] = p->theta0[0];
    s->theta_hat[1] = p->theta0[1];
    s->sigma_hat = p->sigma0;
    s->omega_hat = p->omega0;
    s->d.x[0] = s->d.x[1] = DTN_R(0.0);
    s->delta = DTN_R(0.0);
    s->primed = true;
}

dtn_status_t dtn_l1_heading_step(dtn_l1_heading_state_t *s, const dtn_l1_heading_params_t *p,
                                 dtn_real_t psi_d, dtn_real_t psi, dtn_real_t r,
                                 dtn_real_t delta_meas, dtn_l1_heading_output_t *out)
{
    if (s == NULL || p == NULL || out == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(psi_d) || !DTN_ISFINITE(psi) || !DTN_ISFINITE(r) ||
        (p->use_rudder_feedback && !DTN_ISFINITE(delta_meas))) {
        out->rudder_setpoint = s->delta;
        return DTN_ERR_INPUT;
    }
    if (!s->primed) {
        dtn_l1_heading_reset(s, p, psi, psi);
    }
    const dtn_real_t x[2] = {dtn_angle_diff(psi, s->psi_origin),
                             dtn_saturate(r, -p->yaw_rate_max, p->yaw_rate_max)};
    const dtn_real_t xd = dtn_angle_diff(psi_d, s->psi_origin);

    /* Control law (7.72) with the steering gear inside D(s): the filter
     * output delta_k = -k c^T x_k was planned last step to lie within the
     * rudder limit and within delta_rate_max dt of delta_(k-1) (the clamp
     * below only removes rounding), so the rudder the law asks for is one
     * the gear can follow, and eta carries the rudder actually commanded. */
    const dtn_real_t step_max = p->delta_rate_max * p->dt;
    const dtn_real_t cmd = -p->k * filter_out(&s->d);
    const dtn_real_t delta_cmd =
        dtn_saturate(dtn_saturate(cmd, s->delta - step_max, s->delta + step_max), -p->delta_max, p->delta_max);
    /* The rudder that drives the predictor and the regressor of omegah: the
     * commanded one, or with rudder feedback the rudder indicator (servo lag
     * (7.54) and the gear's own rate limit then enter the predictor as they
     * are, not as an error the estimates must absorb). */
    const dtn_real_t delta =
        p->use_rudder_feedback ? dtn_saturate(delta_meas, -DTN_R(2.0) * p->delta_max, DTN_R(2.0) * p->delta_max)
                               : delta_cmd;
    s->delta = delta_cmd;
    const dtn_real_t e = s->omega_hat * delta_cmd + s->theta_hat[0] * x[0] + s->theta_hat[1] * x[1] +
                         s->sigma_hat - s->k_g * xd;
    /* delta_(k+1) = a + b e is affine in the filter input (b = -k c^T Gamma
     * < 0): e is clamped to the interval that keeps delta_(k+1) inside the
     * rudder limit and the rate window around delta_k. This is the
     * anti-windup: the filter never integrates a rudder the gear cannot give. */
    dtn_real_t free_next[2];
    filter_next(&s->d, DTN_R(0.0), free_next);
    const dtn_real_t a = -p->k * (s->d.c[0] * free_next[0] + s->d.c[1] * free_next[1]);
    const dtn_real_t lo = dtn_saturate(delta_cmd - step_max, -p->delta_max, p->delta_max);
    const dtn_real_t hi = dtn_saturate(delta_cmd + step_max, -p->delta_max, p->delta_max);
    const dtn_real_t e_c = dtn_saturate(e, (hi - a) / s->filter_b, (lo - a) / s->filter_b);
    filter_step(&s->d, e_c);
    const bool limited = (e_c != e);

    /* Predictor (7.67) and adaptation (7.69)-(7.71) over [t_k, t_k + dt]. */
    bool at = false;
    const dtn_real_t g = p->gamma;
    for (int32_t j = 0; j < p->substeps; ++j) {
        const dtn_real_t sx = s->pb[0] * (s->x_hat[0] - x[0]) + s->pb[1] * (s->x_hat[1] - x[1]);
        for (int i = 0; i < 2; ++i) {
            s->theta_hat[i] = clamp_est(
                s->theta_hat[i] + s->h * g * dtn_l1_proj(s->theta_hat[i], -sx * x[i], p->theta_min[i],
                                                         p->theta_max[i], p->proj_eps),
                p->theta_min[i], p->theta_max[i], &at);
        }
        s->sigma_hat = clamp_est(
            s->sigma_hat + s->h * g * dtn_l1_proj(s->sigma_hat, -sx, p->sigma_min, p->sigma_max, p->proj_eps),
            p->sigma_min, p->sigma_max, &at);
        s->omega_hat = clamp_est(
            s->omega_hat + s->h * g * dtn_l1_proj(s->omega_hat, -sx * delta, p->omega_min, p->omega_max,
                                                  p->proj_eps),
            p->omega_min, p->omega_max, &at);
        const dtn_real_t acc = p->a_m1 * s->x_hat[0] + p->a_m2 * s->x_hat[1] + s->omega_hat * delta +
                               s->theta_hat[0] * x[0] + s->theta_hat[1] * x[1] + s->sigma_hat;
        s->x_hat[1] = dtn_clip_big(s->x_hat[1] + s->h * acc);
        s->x_hat[0] = dtn_clip_big(s->x_hat[0] + s->h * s->x_hat[1]);
    }

    out->rudder_setpoint = delta_cmd;
    out->psi_hat = dtn_wrap_pi(s->x_hat[0] + s->psi_origin);
    out->r_hat = s->x_hat[1];
    out->theta_hat[0] = s->theta_hat[0];
    out->theta_hat[1] = s->theta_hat[1];
    out->sigma_hat = s->sigma_hat;
    out->omega_hat = s->omega_hat;
    out->saturated = limited || DTN_FABS(delta_cmd) >= p->delta_max;
    out->estimate_at_bound = at;
    return DTN_OK;
}
