/* Detune firmware — the generalised-force command (3.15) (see the header). */
#include "detune/generalised_force.h"

#include <stddef.h>

#include "../math/param_check.h"
#include "detune/angle.h"
#include "detune/rate_limiter.h"

void dtn_generalised_force_default_params(dtn_generalised_force_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->dt = DTN_R(0.1);
    p->k_p = DTN_R(7.7358e7); /* Section 3.2.1 */
    p->k_i = DTN_R(7.7358e6);
    p->kappa_p = DTN_R(8.18e11);
    p->kappa_d = DTN_R(0.0);
    p->kappa_i = DTN_R(0.0);
    p->surge_force_max = DTN_R(2.0e7);
    p->yaw_moment_max = DTN_R(1.0e11);
}

dtn_status_t dtn_generalised_force_init(dtn_generalised_force_state_t *state, const dtn_generalised_force_params_t *p)
{
    if (state == NULL || p == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_status_t st = dtn_check_dt(p->dt);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[] = {p->k_p, p->k_i, p->kappa_p, p->kappa_d, p->kappa_i, p->surge_force_max, p->yaw_moment_max};
    st = dtn_check_finite(v, (int)(sizeof v / sizeof v[0]));
    if (st != DTN_OK) {
        return st;
    }
    if (p->k_p < DTN_R(0.0) || p->k_i < DTN_R(0.0) || p->kappa_p < DTN_R(0.0) || p->kappa_d < DTN_R(0.0) ||
        p->kappa_i < DTN_R(0.0) || !(p->surge_force_max > DTN_R(0.0)) || !(p->yaw_moment_max > DTN_R(0.0))) {
        return DTN_ERR_RANGE;
    }
    state->int_u = DTN_R(0.0);
    state->int_psi = DTN_R(0.0);
    return DTN_OK;
}

void dtn_generalised_force_preload(dtn_generalised_force_state_t *state, const dtn_generalised_force_params_t *p,
                                   dtn_real_t surge_force)
{
    if (state == NULL || p == NULL || !DTN_ISFINITE(surge_force) || !(p->k_i > DTN_R(0.0))) {
        return;
    }
    state->int_u = -surge_force / p->k_i; /* tau_1 = -k_i int at u = u_d */
}

dtn_status_t dtn_generalised_force_step(dtn_generalised_force_state_t *state, const dtn_generalised_force_params_t *p,
                                        dtn_real_t u, dtn_real_t u_d, dtn_real_t psi, dtn_real_t psi_d, dtn_real_t r,
                                        dtn_real_t psi_d_rate, dtn_generalised_force_output_t *out)
{
    if (state == NULL || p == NULL || out == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(u) || !DTN_ISFINITE(u_d) || !DTN_ISFINITE(psi) || !DTN_ISFINITE(psi_d) || !DTN_ISFINITE(r) ||
        !DTN_ISFINITE(psi_d_rate)) {
        return DTN_ERR_INPUT;
    }
    const dtn_real_t e_u = u - u_d;
    const dtn_real_t e_psi = dtn_angle_diff(psi, psi_d);
    const dtn_real_t tau1 = -(p->k_p * e_u + p->k_i * state->int_u);
    const dtn_real_t tau6 = -(p->kappa_p * e_psi + p->kappa_d * (r - psi_d_rate) + p->kappa_i * state->int_psi);
    out->surge_force = dtn_saturate(tau1, -p->surge_force_max, p->surge_force_max);
    out->yaw_moment = dtn_saturate(tau6, -p->yaw_moment_max, p->yaw_moment_max);
    /* Integrate (forward Euler, the step's errors) only while not at a limit. */
    if (out->surge_force == tau1) {
        state->int_u += e_u * p->dt;
    }
    if (out->yaw_moment == tau6) {
        state->int_psi += e_psi * p->dt;
    }
    return DTN_OK;
}
