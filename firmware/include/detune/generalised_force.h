/* Detune firmware — the generalised-force command of Section 3.2.1, (3.15):
 * a surge force and a yaw moment instead of shaft and rudder set-points, from
 * PI control of the surge speed and PID control of the heading,
 *   tau_1 = -(k_p (u - u_d) + k_i int (u - u_d) dt),
 *   tau_6 = -(kappa_p (psi - psi_d) + kappa_d (r - psi_d') + kappa_i int (psi - psi_d) dt).
 * The thesis uses it to hold the 6-DOF ship's speed and heading in Chapters 4
 * and 6 (its gains below); a ship would realise it with its own thrust and
 * rudder allocation. */
#ifndef DETUNE_GENERALISED_FORCE_H
#define DETUNE_GENERALISED_FORCE_H

#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    dtn_real_t dt;                        /* s, > 0 */
    dtn_real_t k_p, k_i;                  /* surge, N s/m and N/m, >= 0 */
    dtn_real_t kappa_p, kappa_d, kappa_i; /* yaw, N m/rad, N m s/rad, N m/(rad s), >= 0 */
    dtn_real_t surge_force_max;           /* |tau_1| limit, N, > 0 */
    dtn_real_t yaw_moment_max;            /* |tau_6| limit, N m, > 0 */
} dtn_generalised_force_params_t;

typedef struct {
    dtn_real_t int_u;   /* integral of u - u_d, m */
    dtn_real_t int_psi; /* integral of the wrapped heading error, rad s */
} dtn_generalised_force_state_t;

typedef struct {
    dtn_real_t surge_force; /* tau_1, N */
    dtn_real_t yaw_moment;  /* tau_6, N m */
} dtn_generalised_force_output_t;

/* Defaults: Section 3.2.1: k_p = 7.7358e7, k_i = 7.7358e6, kappa_p = 8.18e11,
 * kappa_d = kappa_i = 0; limits 2e7 N and 1e11 N m (the Chapter 6 ship's largest
 * needs are ~1e6 N and ~1e9 N m; the limits only bound a corrupt input's effect). */
void dtn_generalised_force_default_params(dtn_generalised_force_params_t *params);

dtn_status_t dtn_generalised_force_init(dtn_generalised_force_state_t *state,
                                        const dtn_generalised_force_params_t *params);

/* Presets the surge integral so that the first output is `surge_force` at u = u_d
 * (bumpless start at a known thrust). */
void dtn_generalised_force_preload(dtn_generalised_force_state_t *state, const dtn_generalised_force_params_t *params,
                                   dtn_real_t surge_force);

/* One step with u, u_d (m/s), psi, psi_d (rad), r and psi_d' (rad/s). Non-finite
 * input: the state is held, *out is not written, DTN_ERR_INPUT. The
 * integrals stop while the output is at its limit (no wind-up). */
dtn_status_t dtn_generalised_force_step(dtn_generalised_force_state_t *state,
                                        const dtn_generalised_force_params_t *params, dtn_real_t u, dtn_real_t u_d,
                                        dtn_real_t psi, dtn_real_t psi_d, dtn_real_t r, dtn_real_t psi_d_rate,
                                        dtn_generalised_force_output_t *out);

#ifdef __cplusplus
}
#endif

#endif
