/* Detune firmware — encounter frequency (7.16) and its inverse in speed. */
#include "detune/encounter.h"

#include <stddef.h>

#include "real_math.h"

dtn_real_t dtn_wave_number(const dtn_sea_t *sea)
{
    /* Deep-water dispersion (7.13). */
    return sea->omega_0 * sea->omega_0 / sea->gravity;
}

dtn_real_t dtn_encounter_frequency(const dtn_sea_t *sea, dtn_real_t u, dtn_real_t psi)
{
    /* (7.16) */
    return sea->omega_0 - dtn_wave_number(sea) * u * DTN_COS(sea->wave_direction - psi);
}

dtn_status_t dtn_speed_for_encounter_frequency(const dtn_sea_t *sea, dtn_real_t omega_e, dtn_real_t psi,
                                               dtn_real_t min_abs_cos, dtn_real_t *u)
{
    if (sea == NULL || u == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(omega_e) || !DTN_ISFINITE(psi) || !DTN_ISFINITE(min_abs_cos)) {
        return DTN_ERR_INPUT;
    }
    const dtn_real_t c = DTN_COS(sea->wave_direction - psi);
    /* Why a threshold and not c != 0: d omega_e / du = -k_w c, so a small |c|
     * needs an unbounded speed change for a finite change of omega_e. */
    if (DTN_FABS(c) < min_abs_cos || c == DTN_R(0.0)) {
        return DTN_ERR_GEOMETRY;
    }
    /* (7.16) solved for u. */
    *u = (sea->omega_0 - omega_e) / (dtn_wave_number(sea) * c);
    return DTN_OK;
}

dtn_status_t dtn_wave_frequency_for_encounter(const dtn_sea_t *sea, dtn_real_t omega_e, dtn_real_t u, dtn_real_t psi,
                                              dtn_real_t *omega_0)
{
    if (sea == NULL || omega_0 == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(omega_e) || !DTN_ISFINITE(u) || !DTN_ISFINITE(psi) || !(sea->gravity > DTN_R(0.0))) {
        return DTN_ERR_INPUT;
    }
    const dtn_real_t a = -u * DTN_COS(sea->wave_direction - psi) / sea->gravity;
    const dtn_real_t disc = DTN_R(1.0) + DTN_R(4.0) * a * omega_e;
    if (disc < DTN_R(0.0)) {
        return DTN_ERR_GEOMETRY;
    }
    /* (-1 + sqrt(disc)) / (2a) = 2 omega_e / (1 + sqrt(disc)): the second form has no
     * cancellation and no division by a when a -> 0. */
    const dtn_real_t w = DTN_R(2.0) * omega_e / (DTN_R(1.0) + DTN_SQRT(disc));
    if (!(w > DTN_R(0.0))) {
        return DTN_ERR_GEOMETRY;
    }
    *omega_0 = w;
    return DTN_OK;
}
