/* Detune firmware — private helpers for the params checks done at init. */
#ifndef DETUNE_PARAM_CHECK_H
#define DETUNE_PARAM_CHECK_H

#include "real_math.h"

/* DTN_OK if dt is finite and > 0, DTN_ERR_DT otherwise. */
static inline dtn_status_t dtn_check_dt(dtn_real_t dt)
{
    return (DTN_ISFINITE(dt) && dt > DTN_R(0.0)) ? DTN_OK : DTN_ERR_DT;
}

/* DTN_OK if every one of the n values is finite. */
static inline dtn_status_t dtn_check_finite(const dtn_real_t *v, int n)
{
    for (int i = 0; i < n; ++i) {
        if (!DTN_ISFINITE(v[i])) {
            return DTN_ERR_NOT_FINITE;
        }
    }
    return DTN_OK;
}

/* A corner frequency must be > 0 and strictly below Nyquist, pi/dt. */
static inline dtn_status_t dtn_check_corner(dtn_real_t omega, dtn_real_t dt)
{
    if (!(omega > DTN_R(0.0))) {
        return DTN_ERR_RANGE;
    }
    return (omega * dt < DTN_PI) ? DTN_OK : DTN_ERR_NYQUIST;
}

#endif
