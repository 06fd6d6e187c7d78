/* Detune firmware — Aranovskii frequency estimator with switching gain (thesis Chapter 9). */
#include "detune/aranovskii.h"

#include <stddef.h>
#include <string.h>

#include "../math/param_check.h"

/* Largest gain accepted: with |y| <= input_max the update terms stay far from overflow. */
#define DTN_ARANOVSKII_GAIN_MAX DTN_R(1e6)

void dtn_aranovskii_default_params(dtn_aranovskii_params_t *params)
{
    if (params == NULL) {
        return;
    }
    memset(params, 0, sizeof *params);
    params->dt = DTN_R(0.1);
    /* Section 9.2, switching case. */
    params->ko1 = DTN_R(10.0);
    params->ko2 = DTN_R(0.5);
    params->ko3 = DTN_R(100.0);
    params->t_init = DTN_R(100.0);
    params->sigma_r = DTN_R(8.0) * DTN_PI / DTN_R(180.0);
    params->sigma_hysteresis = DTN_R(0.0);
    params->t_lp = DTN_R(40.0);
    params->theta0 = DTN_R(-0.25); /* (9.31) */
    params->zeta0[0] = DTN_R(0.0);
    params->zeta0[1] = DTN_R(0.0);
    params->assume = DTN_ARANOVSKII_AUTO;
    params->reseed_on_switch = false;
    params->omega_hp = DTN_R(0.0);
    params->omega_max = DTN_R(3.0);
    params->input_max = DTN_PI / DTN_R(2.0);
}

dtn_real_t dtn_aranovskii_theta_from_discrete(dtn_real_t theta_d, dtn_real_t dt)
{
    /* Tustin: the discrete estimator at frequency w behaves like the continuous one at
     * w' = (2/h) tan(w h / 2), so w = (2/h) atan((h/2) w'). atan(v) = atan2(v, 1). */
    const dtn_real_t wd = DTN_SQRT(theta_d < DTN_R(0.0) ? -theta_d : DTN_R(0.0));
    const dtn_real_t w = (DTN_R(2.0) / dt) * DTN_ATAN2(DTN_R(0.5) * dt * wd, DTN_R(1.0));
    return -w * w;
}

dtn_real_t dtn_aranovskii_theta_to_discrete(dtn_real_t theta, dtn_real_t dt)
{
    const dtn_real_t w = DTN_SQRT(theta < DTN_R(0.0) ? -theta : DTN_R(0.0));
    /* w h / 2 < pi / 2 for w < pi / h (checked at init for omega_max). */
    dtn_real_t arg = DTN_R(0.5) * w * dt;
    const dtn_real_t arg_max = DTN_R(1.5707);
    if (arg > arg_max) {
        arg = arg_max;
    }
    const dtn_real_t wd = (DTN_R(2.0) / dt) * DTN_TAN(arg);
    return -wd * wd;
}

static bool gain_ok(dtn_real_t k)
{
    return k > DTN_R(0.0) && k <= DTN_ARANOVSKII_GAIN_MAX;
}

/* Block layout of the t_lp window: n samples in `blocks` blocks of `len` samples. */
static void window_layout(dtn_real_t t_lp, dtn_real_t dt, int *len, int *blocks)
{
    dtn_real_t nf = DTN_FLOOR(t_lp / dt + DTN_R(0.5));
    const dtn_real_t n_cap = DTN_R(DTN_ARANOVSKII_BLOCKS) * DTN_R(1048576.0);
    if (nf < DTN_R(1.0)) {
        nf = DTN_R(1.0);
    } else if (nf > n_cap) {
        nf = n_cap; /* 6.7e7 samples; t_lp is range-checked well below */
    }
    const long n = (long)nf;
    const long nb = DTN_ARANOVSKII_BLOCKS;
    long l = (n + nb - 1) / nb; /* smallest block length that fits n in nb blocks */
    /* Prefer a block length that divides n exactly, within a factor 2 (bounded search). */
    for (long cand = l; cand <= 2 * l && cand <= n; ++cand) {
        if (n % cand == 0) {
            l = cand;
            break;
        }
    }
    long b = (n + l / 2) / l;
    if (b < 1) {
        b = 1;
    } else if (b > nb) {
        b = nb;
    }
    *len = (int)l;
    *blocks = (int)b;
}

dtn_status_t dtn_aranovskii_init(dtn_aranovskii_state_t *state, const dtn_aranovskii_params_t *params)
{
    if (state == NULL || params == NULL) {
        return DTN_ERR_NULL;
    }
    const dtn_aranovskii_params_t *p = params;
    dtn_status_t st = dtn_check_dt(p->dt);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[] = {p->ko1,      p->ko2,    p->ko3,      p->t_init,   p->sigma_r,  p->sigma_hysteresis,
                            p->t_lp,     p->theta0, p->zeta0[0], p->zeta0[1], p->omega_hp, p->omega_max,
                            p->input_max};
    st = dtn_check_finite(v, (int)(sizeof v / sizeof v[0]));
    if (st != DTN_OK) {
        return st;
    }
    if (!gain_ok(p->ko1) || !gain_ok(p->ko2) || !gain_ok(p->ko3)) {
        return DTN_ERR_RANGE;
    }
    /* t_lp up to a day; t_init up to 1e7 s. */
    if (!(p->t_init >= DTN_R(0.0) && p->t_init <= DTN_R(1e7) && p->sigma_r > DTN_R(0.0) &&
          p->sigma_hysteresis >= DTN_R(0.0) && p->t_lp >= p->dt && p->t_lp <= DTN_R(86400.0) &&
          p->input_max > DTN_R(0.0) && p->omega_hp >= DTN_R(0.0) && p->omega_max > DTN_R(0.0))) {
        return DTN_ERR_RANGE;
    }
    if (p->assume != DTN_ARANOVSKII_AUTO && p->assume != DTN_ARANOVSKII_PARAMETRIC &&
        p->assume != DTN_ARANOVSKII_DIRECT) {
        return DTN_ERR_RANGE;
    }
    if (!(p->sigma_hysteresis < p->sigma_r)) {
        return DTN_ERR_ORDER;
    }
    if (!(p->omega_max * p->dt < DTN_PI)) {
        return DTN_ERR_NYQUIST;
    }
    if (!(p->theta0 <= DTN_R(0.0) && p->theta0 >= -p->omega_max * p->omega_max)) {
        return DTN_ERR_RANGE;
    }
    memset(state, 0, sizeof *state);
    if (p->omega_hp > DTN_R(0.0)) {
        const dtn_filter1_params_t hp = {p->dt, p->omega_hp};
        st = dtn_highpass1_init(&state->hp, &hp);
        if (st != DTN_OK) {
            return st;
        }
    }

    /* Trapezoidal rule for x' = A x + B y, A = [0 1; -1 -2], B = [0; 1]:
     *   x_k = (I - hA/2)^-1 (I + hA/2) x_{k-1} + (I - hA/2)^-1 B h/2 (y_{k-1} + y_k),
     *   det(I - hA/2) = (1 + h/2)^2. */
    const dtn_real_t h = p->dt;
    const dtn_real_t det = (DTN_R(1.0) + DTN_R(0.5) * h) * (DTN_R(1.0) + DTN_R(0.5) * h);
    state->a11 = (DTN_R(1.0) + h - DTN_R(0.25) * h * h) / det;
    state->a12 = h / det;
    state->a21 = -h / det;
    state->a22 = (DTN_R(1.0) - h - DTN_R(0.25) * h * h) / det;
    state->b1 = DTN_R(0.25) * h * h / det;
    state->b2 = DTN_R(0.5) * h / det;
    state->half_h = DTN_R(0.5) * h;
    state->two_over_h = DTN_R(2.0) / h;
    state->theta_min = dtn_aranovskii_theta_to_discrete(-p->omega_max * p->omega_max, h);

    const dtn_real_t kinit = DTN_FLOOR(p->t_init / h + DTN_R(0.5));
    state->k_init = (uint64_t)kinit;
    window_layout(p->t_lp, h, &state->block_len, &state->blocks);

    state->z1 = p->zeta0[0];
    state->z2 = p->zeta0[1];
    state->y_prev = DTN_R(0.0);
    state->theta_d = dtn_aranovskii_theta_to_discrete(p->theta0, h);
    state->k = 0;
    state->parametric = (p->assume == DTN_ARANOVSKII_PARAMETRIC);

    dtn_aranovskii_output_t *o = &state->out;
    o->theta = dtn_aranovskii_theta_from_discrete(state->theta_d, h);
    o->omega_signal = DTN_SQRT(-o->theta);
    o->assumed = state->parametric ? DTN_ARANOVSKII_ASSUMED_PARAMETRIC : DTN_ARANOVSKII_ASSUMED_DIRECT;
    o->omega_e = state->parametric ? DTN_R(2.0) * o->omega_signal : o->omega_signal;
    o->amplitude = DTN_R(0.0);
    o->gain = p->ko1;
    o->flags = 0;
    return DTN_OK;
}

/* Adds y^2 to the window; at a block end recomputes sigma = sqrt(2 mean(y^2)). */
static void amplitude_step(dtn_aranovskii_state_t *s, dtn_real_t y)
{
    s->acc += y * y;
    s->acc_n++;
    if (s->acc_n < s->block_len) {
        return;
    }
    s->block_sum[s->head] = s->acc;
    s->head = (s->head + 1 == s->blocks) ? 0 : s->head + 1;
    if (s->filled < s->blocks) {
        s->filled++;
    }
    s->acc = DTN_R(0.0);
    s->acc_n = 0;
    /* Fresh sum of the blocks (at most DTN_ARANOVSKII_BLOCKS adds, once per block):
     * no running-sum drift. Unfilled slots are zero. */
    dtn_real_t sum = DTN_R(0.0);
    for (int i = 0; i < s->blocks; ++i) {
        sum += s->block_sum[i];
    }
    const dtn_real_t n = (dtn_real_t)(s->filled * s->block_len);
    s->amplitude = DTN_SQRT(DTN_R(2.0) * sum / n);
}

dtn_status_t dtn_aranovskii_step(dtn_aranovskii_state_t *state, const dtn_aranovskii_params_t *params, dtn_real_t y,
                                 dtn_aranovskii_output_t *out)
{
    if (state == NULL || params == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_aranovskii_state_t *s = state;
    const dtn_aranovskii_params_t *p = params;
    if (!DTN_ISFINITE(y)) {
        s->out.flags |= DTN_ARANOVSKII_INPUT_REJECTED;
        if (out != NULL) {
            *out = s->out;
        }
        s->out.flags &= ~(uint32_t)DTN_ARANOVSKII_INPUT_REJECTED;
        return DTN_ERR_INPUT;
    }
    uint32_t flags = 0;
    if (y > p->input_max || y < -p->input_max) {
        y = (y > DTN_R(0.0)) ? p->input_max : -p->input_max;
        flags |= DTN_ARANOVSKII_CLIPPED;
    }
    if (p->omega_hp > DTN_R(0.0)) {
        y = dtn_filter1_step(&s->hp, y);
    }

    /* Filter (9.3), trapezoidal; zm (9.10) in the same (Tustin) sense. */
    const dtn_real_t ysum = s->y_prev + y;
    const dtn_real_t z1 = s->a11 * s->z1 + s->a12 * s->z2 + s->b1 * ysum;
    const dtn_real_t z2 = s->a21 * s->z1 + s->a22 * s->z2 + s->b2 * ysum;
    s->z1 = z1;
    s->z2 = z2;
    s->y_prev = y;
    const dtn_real_t zm = y - DTN_R(2.0) * z2 - z1;

    /* Amplitude (9.1.2) and the regime it implies (one threshold, optional hysteresis). */
    amplitude_step(s, y);
    /* Decisions wait for a full window: a partial one sees part of a roll period and can
     * read up to sqrt(2) times the amplitude. Until then the initial regime holds. */
    const bool valid = s->filled == s->blocks;
    if (valid) {
        flags |= DTN_ARANOVSKII_AMPLITUDE_VALID;
    }
    const bool was_parametric = s->parametric;
    bool large = was_parametric;
    if (!valid) {
        /* keep the regime */
    } else if (p->assume == DTN_ARANOVSKII_AUTO) {
        if (was_parametric && s->amplitude <= p->sigma_r - p->sigma_hysteresis) {
            large = false;
        } else if (!was_parametric && s->amplitude > p->sigma_r + p->sigma_hysteresis) {
            large = true;
        }
        s->parametric = large;
        if (p->reseed_on_switch && large != was_parametric) {
            /* Keep omega_e: the roll frequency doubles (to direct) or halves. */
            const dtn_real_t th = dtn_aranovskii_theta_from_discrete(s->theta_d, p->dt);
            const dtn_real_t f = large ? DTN_R(0.25) : DTN_R(4.0);
            dtn_real_t tn = th * f;
            const dtn_real_t tmin = -p->omega_max * p->omega_max;
            if (tn < tmin) {
                tn = tmin;
            }
            s->theta_d = dtn_aranovskii_theta_to_discrete(tn, p->dt);
        }
    } else {
        /* Fixed interpretation: the gain still switches on the amplitude (9.15). */
        large = s->amplitude > p->sigma_r;
    }

    /* Switching gain (9.15). */
    dtn_real_t ko;
    if (s->k < s->k_init) {
        ko = p->ko1;
    } else {
        ko = large ? p->ko2 : p->ko3;
    }

    /* Update law (9.14), implicit in theta. */
    const dtn_real_t hk = p->dt * ko;
    dtn_real_t th = (s->theta_d + hk * z1 * zm) / (DTN_R(1.0) + hk * z1 * z1);
    if (th < s->theta_min) {
        th = s->theta_min;
        flags |= DTN_ARANOVSKII_THETA_LIMITED;
    } else if (th > DTN_R(0.0)) {
        th = DTN_R(0.0);
        flags |= DTN_ARANOVSKII_THETA_LIMITED;
    }
    s->theta_d = th;
    s->k++;

    dtn_aranovskii_output_t *o = &s->out;
    o->theta = dtn_aranovskii_theta_from_discrete(th, p->dt);
    o->omega_signal = DTN_SQRT(-o->theta);
    o->assumed = s->parametric ? DTN_ARANOVSKII_ASSUMED_PARAMETRIC : DTN_ARANOVSKII_ASSUMED_DIRECT;
    o->omega_e = s->parametric ? DTN_R(2.0) * o->omega_signal : o->omega_signal;
    o->amplitude = s->amplitude;
    o->gain = ko;
    o->flags = flags;
    if (out != NULL) {
        *out = *o;
    }
    return DTN_OK;
}
