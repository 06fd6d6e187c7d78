/* Detune firmware — encounter frequency (math/).
 *
 * (7.16): omega_e = omega_0 - (omega_0^2 / g) u cos(beta_w - psi), with the
 * deep-water dispersion k_w = omega_0^2 / g (7.13). beta_w is the direction
 * the waves travel towards (NED, rad) and psi the heading: head seas are
 * beta_w - psi = pi, where omega_e = omega_0 + k_w u.
 */
#ifndef DETUNE_ENCOUNTER_H
#define DETUNE_ENCOUNTER_H

#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The sea state the bridge assumes known (Chapter 6). */
typedef struct {
    dtn_real_t omega_0;        /* modal wave frequency, rad/s, > 0 */
    dtn_real_t gravity;        /* m/s^2, > 0 */
    dtn_real_t wave_direction; /* beta_w, rad */
} dtn_sea_t;

/* k_w = omega_0^2 / g (7.13), rad/m. */
dtn_real_t dtn_wave_number(const dtn_sea_t *sea);

/* (7.16). */
dtn_real_t dtn_encounter_frequency(const dtn_sea_t *sea, dtn_real_t u, dtn_real_t psi);

/* Inverse of (7.16) in u at fixed psi: u = (omega_0 - omega_e) / (k_w cos(beta_w - psi)).
 * Returns DTN_ERR_GEOMETRY (and leaves *u untouched) when
 * |cos(beta_w - psi)| < min_abs_cos: near beam seas speed has no authority on
 * omega_e. DTN_ERR_NULL for NULL pointers, DTN_ERR_INPUT for non-finite input. */
dtn_status_t dtn_speed_for_encounter_frequency(const dtn_sea_t *sea, dtn_real_t omega_e, dtn_real_t psi,
                                               dtn_real_t min_abs_cos, dtn_real_t *u);

/* Inverse of (7.16) in omega_0: the modal wave frequency that gives the encounter
 * frequency omega_e at speed u and heading psi, with k_w = omega_0^2 / g (7.13):
 * a omega_0^2 + omega_0 - omega_e = 0, a = -u cos(beta_w - psi) / g; the root that
 * tends to omega_e as a -> 0. sea->omega_0 is not read. Returns DTN_ERR_GEOMETRY
 * (and leaves *omega_0 untouched) if no positive root exists (following seas faster
 * than the waves' group can be ambiguous), DTN_ERR_INPUT for non-finite input. */
dtn_status_t dtn_wave_frequency_for_encounter(const dtn_sea_t *sea, dtn_real_t omega_e, dtn_real_t u, dtn_real_t psi,
                                              dtn_real_t *omega_0);

#ifdef __cplusplus
}
#endif

#endif
