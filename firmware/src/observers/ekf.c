/* Detune firmware — extended Kalman filter for omega_0 and omega_e (thesis Chapter 8). */
#include "detune/ekf.h"

#include <stddef.h>
#include <string.h>

#include "../math/param_check.h"
#include "../math/small_matrix.h"

/* Array sizes; the active dimension is n = state->n (5, or 6 with the phase state).
 * Matrices are row-major with stride n. */
#define NX DTN_EKF_NMAX

void dtn_ekf_default_params(dtn_ekf_params_t *params)
{
    if (params == NULL) {
        return;
    }
    memset(params, 0, sizeof *params);
    params->dt = DTN_R(0.1); /* thesis ts (Sect. 8.1) and the bridge's default rate */
    /* The integral phase (see the header): no wave phase needed at start, valid while
     * the speed changes. DTN_EKF_PHASE_TIME is the thesis form. */
    params->phase_model = DTN_EKF_PHASE_STATE;
    /* The project's reduced plant (docs/choices.md: m44 = J_b11 + M_A44), (4.10) at
     * constant speed: gamma2 (1 + gamma1 cos) = k44 + k_phi_t cos. */
    params->m44 = DTN_R(1.63e10);
    params->d44 = DTN_R(2.48e8);
    params->gamma2 = DTN_R(1.7533e9);
    params->gamma1 = DTN_R(0.40707808133234472); /* 7.1373e8 / 1.7533e9 */
    params->alpha = DTN_R(0.2741);
    params->k3 = DTN_R(2.2627e9);
    /* The Table 7.1 ship: m11 = m - a11 = 8.44e7 kg; d11 its ITTC resistance's secant at
     * the Chapter 8 speed 5.66 m/s, about 1.01e4 u^2 N there: d11 = 5.7303e4 kg/s. */
    dtn_ship_model_default(&params->ship);
    params->surge_secant_speed = DTN_R(5.66);
    params->gravity = DTN_R(9.81);
    params->wave_direction = DTN_PI;
    /* (8.26); phase 0. */
    params->x0[0] = DTN_R(2.0) * DTN_PI / DTN_R(90.0);
    params->x0[1] = DTN_PI / DTN_R(90.0);
    params->x0[2] = DTN_R(5.0);
    params->x0[3] = DTN_R(0.5);
    params->x0[4] = DTN_R(0.62);
    params->x0[5] = DTN_R(0.0);
    /* P0 (8.14): the measured states are known to about their first measurement (roll
     * 0.1 rad, rate 0.03 rad/s, speed 1 m/s, 1 sigma); omega_0 and omega_e to 0.063 rad/s,
     * which covers the (8.26) initial errors (0.032 and 0.025-0.040 rad/s) at 0.5-0.6
     * sigma; the phase state (if used) is unknown: (pi/sqrt(3))^2, the variance of a phase
     * uniform on (-pi, pi]. */
    params->p0[0] = DTN_R(1e-2);
    params->p0[1] = DTN_R(1e-3);
    params->p0[2] = DTN_R(1.0);
    params->p0[3] = DTN_R(4e-3);
    params->p0[4] = DTN_R(4e-3);
    params->p0[5] = DTN_PI * DTN_PI / DTN_R(3.0);
    /* Qc (8.13), per step: phi has exact kinematics (a numerical 1e-10); phi_dot carries
     * the roll-model error (3e-4 rad/s^2 x 1 s, i.e. 3.2e-4 rad/s per sqrt(step)); u the
     * unmodelled wave surge (1e-3 m/s per sqrt(step)); omega_0 is a parameter: 1e-5 rad/s
     * per sqrt(step) = 3e-4 rad/s per 100 s, small as the thesis asks but not so small that
     * a wrong early lock (first 50 s, roll still small) is frozen in (1e-12 left the
     * Chapter 8 case 1-3 % off at 500 s for 3 of 21 initial phases; 1e-10 gives < 0.1 %);
     * omega_e 1e-4 rad/s per sqrt(step) so it can follow the excitation; the phase 1e-3 rad
     * per sqrt(step). */
    params->q[0] = DTN_R(1e-10);
    params->q[1] = DTN_R(1e-7);
    params->q[2] = DTN_R(1e-6);
    params->q[3] = DTN_R(1e-10);
    params->q[4] = DTN_R(1e-8);
    params->q[5] = DTN_R(1e-6);
    /* Rc (8.12): the project's sensor noise (sensors.mru / sensors.speedlog defaults). */
    params->r[0] = DTN_R(1.2184696791468343e-07); /* (0.02 deg)^2 */
    params->r[1] = DTN_R(3.0461741978670857e-08); /* (0.01 deg/s)^2 */
    params->r[2] = DTN_R(2.5e-3);                 /* (0.05 m/s)^2 */
    params->dispersion_constraint = true;
    params->r_dispersion = DTN_R(1e-6); /* (1e-3 rad/s)^2 */
    params->roll_max = DTN_PI / DTN_R(2.0);
    params->roll_rate_max = DTN_R(1.0);
    params->speed_max = DTN_R(20.0);
    params->omega_min = DTN_R(0.05);
    params->omega_max = DTN_R(3.0);
    params->tau_max = DTN_R(1e8);
    params->p_floor = DTN_R(1e-14);
    params->p_cap_factor = DTN_R(1e4);
}

static dtn_real_t clampr(dtn_real_t x, dtn_real_t lo, dtn_real_t hi)
{
    return (x > hi) ? hi : ((x < lo) ? lo : x);
}

/* Wraps an angle to (-pi, pi]; finite input assumed (bounded loop-free). */
static dtn_real_t wrap_pi(dtn_real_t a)
{
    if (a > DTN_PI || a <= -DTN_PI) {
        a = a - DTN_TWO_PI * DTN_FLOOR((a + DTN_PI) / DTN_TWO_PI);
        if (a <= -DTN_PI) {
            a += DTN_TWO_PI;
        }
    }
    return a;
}

static dtn_status_t check_params(const dtn_ekf_params_t *p)
{
    dtn_status_t st = dtn_check_dt(p->dt);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t scalars[] = {p->m44,
                                  p->d44,
                                  p->gamma2,
                                  p->gamma1,
                                  p->alpha,
                                  p->k3,
                                  p->surge_secant_speed,
                                  p->gravity,
                                  p->wave_direction,
                                  p->r_dispersion,
                                  p->roll_max,
                                  p->roll_rate_max,
                                  p->speed_max,
                                  p->omega_min,
                                  p->omega_max,
                                  p->tau_max,
                                  p->p_floor,
                                  p->p_cap_factor};
    st = dtn_check_finite(scalars, (int)(sizeof scalars / sizeof scalars[0]));
    if (st == DTN_OK) {
        st = dtn_check_finite(p->x0, NX);
    }
    if (st == DTN_OK) {
        st = dtn_check_finite(p->p0, NX);
    }
    if (st == DTN_OK) {
        st = dtn_check_finite(p->q, NX);
    }
    if (st == DTN_OK) {
        st = dtn_check_finite(p->r, DTN_EKF_M);
    }
    if (st != DTN_OK) {
        return st;
    }
    st = dtn_ship_model_check(&p->ship);
    if (st != DTN_OK) {
        return st;
    }
    if (p->phase_model != DTN_EKF_PHASE_TIME && p->phase_model != DTN_EKF_PHASE_STATE) {
        return DTN_ERR_RANGE;
    }
    const dtn_real_t zero = DTN_R(0.0);
    if (!(p->m44 > zero && p->d44 >= zero && p->gamma2 > zero && p->gamma1 >= zero && p->k3 >= zero &&
          p->surge_secant_speed > zero && p->gravity > zero && p->r_dispersion > zero && p->roll_max > zero &&
          p->roll_rate_max > zero && p->speed_max > zero && p->omega_min > zero && p->tau_max > zero &&
          p->p_floor > zero && p->p_cap_factor >= DTN_R(1.0))) {
        return DTN_ERR_RANGE;
    }
    for (int i = 0; i < NX; ++i) {
        if (!(p->p0[i] > zero && p->q[i] >= zero)) {
            return DTN_ERR_RANGE;
        }
    }
    for (int i = 0; i < DTN_EKF_M; ++i) {
        if (!(p->r[i] > zero)) {
            return DTN_ERR_RANGE;
        }
    }
    if (!(p->omega_min < p->omega_max)) {
        return DTN_ERR_ORDER;
    }
    /* The model's fastest motion, omega_max, must be resolved by the fixed step. */
    if (!(p->omega_max * p->dt < DTN_PI)) {
        return DTN_ERR_NYQUIST;
    }
    return DTN_OK;
}

/* Keeps x inside the bounds (the phase wrapped); true if something was clamped. */
static bool clamp_state(dtn_real_t *x, int n, const dtn_ekf_params_t *p)
{
    dtn_real_t y[NX];
    y[0] = clampr(x[0], -p->roll_max, p->roll_max);
    y[1] = clampr(x[1], -p->roll_rate_max, p->roll_rate_max);
    y[2] = clampr(x[2], -p->speed_max, p->speed_max);
    y[3] = clampr(x[3], p->omega_min, p->omega_max);
    y[4] = clampr(x[4], p->omega_min, p->omega_max);
    bool hit = false;
    for (int i = 0; i < 5; ++i) {
        /* A NaN cannot reach here (every operand is finite); keep the answer defined anyway. */
        if (!DTN_ISFINITE(y[i])) {
            y[i] = p->x0[i];
        }
        if (y[i] != x[i]) {
            hit = true;
        }
        x[i] = y[i];
    }
    if (n > 5) {
        x[5] = DTN_ISFINITE(x[5]) ? wrap_pi(x[5]) : DTN_R(0.0); /* a wrap is not a clamp */
    }
    return hit;
}

/* The dispersion relation: w0 + c w0^2 u / g (its absolute value is omega_e). */
static dtn_real_t dispersion(const dtn_real_t *x, dtn_real_t c, dtn_real_t inv_g)
{
    return x[3] + c * x[3] * x[3] * x[2] * inv_g;
}

/* Phase of the parametric excitation: x5 t + alpha (thesis) or x6 + alpha. */
static dtn_real_t excitation_phase(const dtn_ekf_state_t *s, const dtn_ekf_params_t *p, const dtn_real_t *x,
                                   dtn_real_t t)
{
    return (s->n > 5) ? x[5] + p->alpha : x[4] * t + p->alpha;
}

/* Continuous model f(x, t) with tau, c and c_dot held over the step. */
static void model(const dtn_ekf_state_t *s, const dtn_ekf_params_t *p, const dtn_real_t *x, dtn_real_t t, dtn_real_t c,
                  dtn_real_t cdot, dtn_real_t *f)
{
    const dtn_real_t spring = p->gamma2 * (DTN_R(1.0) + p->gamma1 * DTN_COS(excitation_phase(s, p, x, t)));
    f[0] = x[1];
    f[1] = -(p->d44 * x[1] + spring * x[0] + p->k3 * x[0] * x[0] * x[0]) * s->inv_m44;
    f[2] = (s->tau_prev - s->d11 * x[2]) * s->inv_m11;
    f[3] = DTN_R(0.0);
    const dtn_real_t sgn = dispersion(x, c, s->inv_g) < DTN_R(0.0) ? DTN_R(-1.0) : DTN_R(1.0);
    f[4] = sgn * x[3] * x[3] * s->inv_g * (c * f[2] + cdot * x[2]);
    if (s->n > 5) {
        f[5] = x[4];
    }
}

/* Jacobian df/dx at (x, t), n x n row-major. */
static void jacobian(const dtn_ekf_state_t *s, const dtn_ekf_params_t *p, const dtn_real_t *x, dtn_real_t t,
                     dtn_real_t c, dtn_real_t cdot, dtn_real_t *j)
{
    const int n = s->n;
    for (int i = 0; i < n * n; ++i) {
        j[i] = DTN_R(0.0);
    }
    const dtn_real_t phase = excitation_phase(s, p, x, t);
    const dtn_real_t u_dot = (s->tau_prev - s->d11 * x[2]) * s->inv_m11;
    const dtn_real_t sgn = dispersion(x, c, s->inv_g) < DTN_R(0.0) ? DTN_R(-1.0) : DTN_R(1.0);
    /* d/dphase of -gamma2 gamma1 cos(phase) x1 / m44. */
    const dtn_real_t dphase = p->gamma2 * p->gamma1 * DTN_SIN(phase) * x[0] * s->inv_m44;
    j[0 * n + 1] = DTN_R(1.0);
    j[1 * n + 0] =
        -(p->gamma2 * (DTN_R(1.0) + p->gamma1 * DTN_COS(phase)) + DTN_R(3.0) * p->k3 * x[0] * x[0]) * s->inv_m44;
    j[1 * n + 1] = -p->d44 * s->inv_m44;
    j[2 * n + 2] = -s->d11 * s->inv_m11;
    j[4 * n + 2] = sgn * x[3] * x[3] * s->inv_g * (-c * s->d11 * s->inv_m11 + cdot);
    j[4 * n + 3] = sgn * DTN_R(2.0) * x[3] * s->inv_g * (c * u_dot + cdot * x[2]);
    if (n > 5) {
        j[1 * n + 5] = dphase;
        j[5 * n + 4] = DTN_R(1.0);
    } else {
        /* phase = x5 t + alpha: the explicit time of (8.5) enters the Jacobian. */
        j[1 * n + 4] = dphase * t;
    }
}

/* Scalar measurement update with row h, innovation nu, variance r, Joseph form (8.19):
 *   P+ = (I - K h) P (I - K h)^T + r K K^T
 *      = M - K (h M) + r K K^T  with M = P - (P h^T) K^T, K = P h^T / (h P h^T + r). */
static void scalar_update(dtn_real_t *x, dtn_real_t *pm, int n, const dtn_real_t *h, dtn_real_t nu, dtn_real_t r)
{
    dtn_real_t ph[NX], k[NX], g[NX], m[NX * NX];
    dtn_real_t sv = r;
    for (int i = 0; i < n; ++i) {
        dtn_real_t acc = DTN_R(0.0);
        for (int j = 0; j < n; ++j) {
            acc += pm[i * n + j] * h[j];
        }
        ph[i] = acc;
        sv += h[i] * acc;
    }
    if (!(sv > DTN_R(0.0)) || !DTN_ISFINITE(sv)) {
        return; /* cannot happen for r > 0 and P PSD; skip rather than divide */
    }
    for (int i = 0; i < n; ++i) {
        k[i] = ph[i] / sv;
        x[i] += k[i] * nu;
    }
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            m[i * n + j] = pm[i * n + j] - ph[i] * k[j];
        }
    }
    for (int j = 0; j < n; ++j) {
        dtn_real_t acc = DTN_R(0.0);
        for (int i = 0; i < n; ++i) {
            acc += h[i] * m[i * n + j];
        }
        g[j] = acc;
    }
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            pm[i * n + j] = m[i * n + j] - k[i] * g[j] + r * k[i] * k[j];
        }
    }
}

/* Symmetrise, check positive definiteness (Cholesky), and keep every variance in
 * [p_floor, p_cap] by a congruence scaling D P D (which preserves definiteness).
 * Returns the DTN_EKF_COV_* flags. */
static uint32_t guard_covariance(dtn_ekf_state_t *s, const dtn_ekf_params_t *p)
{
    const int n = s->n;
    uint32_t flags = 0;
    dtn_real_t *pm = s->p;
    dtn_mat_symmetrize(pm, n);
    bool finite = true;
    for (int i = 0; i < n * n; ++i) {
        if (!DTN_ISFINITE(pm[i])) {
            finite = false;
        }
    }
    dtn_real_t l[NX * NX];
    if (!finite || !dtn_mat_cholesky(pm, l, n)) {
        /* Keep the variances that are still usable, drop the correlations. */
        for (int i = 0; i < n; ++i) {
            dtn_real_t d = pm[i * n + i];
            if (!DTN_ISFINITE(d) || !(d > p->p_floor)) {
                d = p->p0[i];
            }
            for (int j = 0; j < n; ++j) {
                pm[i * n + j] = DTN_R(0.0);
            }
            pm[i * n + i] = d;
        }
        flags |= DTN_EKF_COV_REPAIRED;
        s->repaired++;
    }
    for (int i = 0; i < n; ++i) {
        const dtn_real_t d = pm[i * n + i];
        dtn_real_t target = d;
        if (d < p->p_floor) {
            target = p->p_floor;
        } else if (d > s->p_cap[i]) {
            target = s->p_cap[i];
        }
        if (target != d) {
            const dtn_real_t f = DTN_SQRT(target / d); /* d > 0 after the Cholesky check */
            for (int j = 0; j < n; ++j) {
                pm[i * n + j] *= f;
                pm[j * n + i] *= f;
            }
            pm[i * n + i] = target;
            flags |= DTN_EKF_COV_LIMITED;
        }
    }
    return flags;
}

static void make_output(dtn_ekf_state_t *s, const dtn_ekf_params_t *p, uint32_t flags)
{
    const int n = s->n;
    for (int i = 0; i < NX; ++i) {
        s->out.x[i] = (i < n) ? s->x[i] : DTN_R(0.0);
        s->out.bound[i] = (i < n) ? DTN_R(3.0) * DTN_SQRT(s->p[i * n + i]) : DTN_R(0.0);
    }
    s->out.time = (dtn_real_t)s->k * p->dt;
    s->out.flags = flags;
}

dtn_status_t dtn_ekf_init(dtn_ekf_state_t *state, const dtn_ekf_params_t *params)
{
    if (state == NULL || params == NULL) {
        return DTN_ERR_NULL;
    }
    const dtn_status_t st = check_params(params);
    if (st != DTN_OK) {
        return st;
    }
    memset(state, 0, sizeof *state);
    const int n = (params->phase_model == DTN_EKF_PHASE_STATE) ? 6 : 5;
    state->n = n;
    for (int i = 0; i < n; ++i) {
        state->x[i] = params->x0[i];
        state->q[i] = params->q[i];
        state->p[i * n + i] = params->p0[i];
        const dtn_real_t base = params->p0[i] > params->q[i] ? params->p0[i] : params->q[i];
        state->p_cap[i] = params->p_cap_factor * base;
    }
    (void)clamp_state(state->x, n, params);
    state->k = 0;
    state->d11 = dtn_ship_model_surge_damping_secant(&params->ship, params->surge_secant_speed);
    state->tau_prev = state->d11 * state->x[2]; /* steady surge until told otherwise */
    state->c_prev = DTN_R(1.0);                 /* head seas (8.4) */
    state->inv_m44 = DTN_R(1.0) / params->m44;
    state->inv_m11 = DTN_R(1.0) / dtn_ship_model_surge_mass(&params->ship);
    state->inv_g = DTN_R(1.0) / params->gravity;
    make_output(state, params, 0);
    return DTN_OK;
}

/* One classical RK4 step of the model from (x, t) over dt, in place. */
static void predict_state(const dtn_ekf_state_t *s, const dtn_ekf_params_t *p, dtn_real_t *x, dtn_real_t t,
                          dtn_real_t c, dtn_real_t cdot)
{
    const int n = s->n;
    const dtn_real_t h = p->dt;
    const dtn_real_t h2 = DTN_R(0.5) * h;
    dtn_real_t k1[NX], k2[NX], k3[NX], k4[NX], tmp[NX];
    model(s, p, x, t, c, cdot, k1);
    for (int i = 0; i < n; ++i) {
        tmp[i] = x[i] + h2 * k1[i];
    }
    model(s, p, tmp, t + h2, c, cdot, k2);
    for (int i = 0; i < n; ++i) {
        tmp[i] = x[i] + h2 * k2[i];
    }
    model(s, p, tmp, t + h2, c, cdot, k3);
    for (int i = 0; i < n; ++i) {
        tmp[i] = x[i] + h * k3[i];
    }
    model(s, p, tmp, t + h, c, cdot, k4);
    for (int i = 0; i < n; ++i) {
        x[i] += h / DTN_R(6.0) * (k1[i] + DTN_R(2.0) * k2[i] + DTN_R(2.0) * k3[i] + k4[i]);
    }
}

dtn_status_t dtn_ekf_step(dtn_ekf_state_t *state, const dtn_ekf_params_t *params, const dtn_ekf_input_t *in,
                          dtn_ekf_output_t *out)
{
    if (state == NULL || params == NULL || in == NULL) {
        return DTN_ERR_NULL;
    }
    const int n = state->n;
    uint32_t flags = 0;
    bool rejected = false;

    /* ---- inputs: reject non-finite values, clip the rest to the bounds ---- */
    bool use[DTN_EKF_M] = {in->roll_fresh, in->roll_rate_fresh, in->speed_fresh};
    const dtn_real_t raw[DTN_EKF_M] = {in->roll, in->roll_rate, in->speed};
    const dtn_real_t lim[DTN_EKF_M] = {params->roll_max, params->roll_rate_max, params->speed_max};
    dtn_real_t y[DTN_EKF_M];
    for (int i = 0; i < DTN_EKF_M; ++i) {
        y[i] = DTN_R(0.0);
        if (!use[i]) {
            continue;
        }
        if (!DTN_ISFINITE(raw[i])) {
            use[i] = false;
            rejected = true;
            continue;
        }
        y[i] = clampr(raw[i], -lim[i], lim[i]);
        if (y[i] != raw[i]) {
            flags |= DTN_EKF_CLAMPED;
        }
    }
    dtn_real_t c = state->c_prev;
    if (in->heading_valid) {
        if (DTN_ISFINITE(in->heading)) {
            c = -DTN_COS(params->wave_direction - in->heading);
        } else {
            rejected = true;
        }
    }
    dtn_real_t tau_next = state->tau_prev;
    if (DTN_ISFINITE(in->tau_surge)) {
        tau_next = clampr(in->tau_surge, -params->tau_max, params->tau_max);
    } else {
        rejected = true;
    }

    /* ---- time update t_{k-1} -> t_k: (8.9), (8.15), (8.16) ---- */
    const dtn_real_t t_prev = (dtn_real_t)state->k * params->dt;
    const dtn_real_t cdot = (c - state->c_prev) / params->dt;
    dtn_real_t jac[NX * NX], f[NX * NX], fp[NX * NX];
    jacobian(state, params, state->x, t_prev, state->c_prev, cdot, jac);
    for (int i = 0; i < n * n; ++i) {
        jac[i] *= params->dt;
    }
    if (dtn_mat_expm(jac, f, n, NULL) != DTN_OK) {
        flags |= DTN_EKF_EXPM_FAILED; /* f = I */
    }
    dtn_mat_mul(f, state->p, fp, n);
    dtn_mat_mul_bt(fp, f, state->p, n);
    for (int i = 0; i < n; ++i) {
        state->p[i * n + i] += state->q[i];
    }
    predict_state(state, params, state->x, t_prev, state->c_prev, cdot);
    state->k++;
    if (clamp_state(state->x, n, params)) {
        flags |= DTN_EKF_CLAMPED;
    }

    /* ---- measurement update (8.17)-(8.19): sequential scalar, Joseph form ---- */
    bool any = false;
    for (int i = 0; i < DTN_EKF_M; ++i) {
        if (!use[i]) {
            continue;
        }
        dtn_real_t h[NX] = {DTN_R(0.0)};
        h[i] = DTN_R(1.0); /* (8.6): the first three states are measured directly */
        scalar_update(state->x, state->p, n, h, y[i] - state->x[i], params->r[i]);
        any = true;
    }
    if (!any) {
        flags |= DTN_EKF_NO_MEASUREMENT;
    }
    if (params->dispersion_constraint) {
        /* 0 = omega_e - |w0 + c w0^2 u / g|, linearised at the current estimate. */
        const dtn_real_t d = dispersion(state->x, c, state->inv_g);
        const dtn_real_t sgn = d < DTN_R(0.0) ? DTN_R(-1.0) : DTN_R(1.0);
        const dtn_real_t w0 = state->x[3];
        dtn_real_t h[NX] = {DTN_R(0.0)};
        h[2] = -sgn * c * w0 * w0 * state->inv_g;
        h[3] = -sgn * (DTN_R(1.0) + DTN_R(2.0) * c * w0 * state->x[2] * state->inv_g);
        h[4] = DTN_R(1.0);
        scalar_update(state->x, state->p, n, h, -(state->x[4] - sgn * d), params->r_dispersion);
    }
    if (clamp_state(state->x, n, params)) {
        flags |= DTN_EKF_CLAMPED;
    }
    flags |= guard_covariance(state, params);

    state->tau_prev = tau_next;
    state->c_prev = c;
    if (rejected) {
        flags |= DTN_EKF_INPUT_REJECTED;
        state->rejected++;
    }
    make_output(state, params, flags);
    if (out != NULL) {
        *out = state->out;
    }
    return rejected ? DTN_ERR_INPUT : DTN_OK;
}
