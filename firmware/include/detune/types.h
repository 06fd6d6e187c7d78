/* Detune firmware — common scalar type and status codes.
 *
 * Every firmware module follows one contract (docs/architecture.md, "The firmware's module contract"): a const
 * params struct, a state struct, `dtn_xxx_init(&state, &params)` that checks
 * the params and precomputes what depends on the fixed step dt, and
 * `dtn_xxx_step(&state, &params, inputs...)` that never allocates, never does
 * I/O and returns finite outputs for finite inputs. The step size dt is part of
 * the params and fixed at init, so the step functions take no dt argument.
 */
#ifndef DETUNE_TYPES_H
#define DETUNE_TYPES_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The firmware's real type. Build with -DDTN_REAL_IS_FLOAT for single precision. */
#ifdef DTN_REAL_IS_FLOAT
typedef float dtn_real_t;
#else
typedef double dtn_real_t;
#endif

/* Status codes returned by init and step functions. Init rejects bad params
 * with the first reason found; DTN_OK is zero so `if (status)` means failure. */
typedef enum {
    DTN_OK = 0,
    DTN_ERR_NULL = 1,       /* a required pointer was NULL */
    DTN_ERR_DT = 2,         /* dt not finite or not > 0 */
    DTN_ERR_NOT_FINITE = 3, /* a parameter is NaN or Inf */
    DTN_ERR_RANGE = 4,      /* a parameter is outside its allowed range */
    DTN_ERR_NYQUIST = 5,    /* a filter corner is at or above the Nyquist frequency */
    DTN_ERR_ORDER = 6,      /* a lower bound is above its upper bound */
    DTN_ERR_TIME_SCALE = 7, /* time-scale separation between loops is violated */
    DTN_ERR_GEOMETRY = 8,   /* the requested manoeuvre cannot change omega_e (e.g. beam seas) */
    DTN_ERR_INPUT = 9       /* a step input was rejected (not finite); output held */
} dtn_status_t;

/* A short, static, human-readable name of a status code (never NULL). */
const char *dtn_status_name(dtn_status_t status);

#ifdef __cplusplus
}
#endif

#endif
