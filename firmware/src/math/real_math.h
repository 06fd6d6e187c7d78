/* Detune firmware — private helpers that make the code independent of the
 * width of dtn_real_t (double by default, float with -DDTN_REAL_IS_FLOAT).
 *
 * Every literal goes through DTN_R() and every libm call through one of the
 * DTN_xxx macros below, so that a float build never promotes to double
 * (-Wdouble-promotion) and never narrows implicitly (-Wconversion).
 * Not a public header: it is included by the sources only.
 */
#ifndef DETUNE_REAL_MATH_H
#define DETUNE_REAL_MATH_H

#include <math.h>

#include "detune/types.h"

#define DTN_R(x) ((dtn_real_t)(x))

#ifdef DTN_REAL_IS_FLOAT
#define DTN_SQRT  sqrtf
#define DTN_EXP   expf
#define DTN_SIN   sinf
#define DTN_COS   cosf
#define DTN_TAN   tanf
#define DTN_ATAN2 atan2f
#define DTN_FABS  fabsf
#define DTN_FLOOR floorf
#define DTN_FMOD  fmodf
#define DTN_LOG10 log10f
#else
#define DTN_SQRT  sqrt
#define DTN_EXP   exp
#define DTN_SIN   sin
#define DTN_COS   cos
#define DTN_TAN   tan
#define DTN_ATAN2 atan2
#define DTN_FABS  fabs
#define DTN_FLOOR floor
#define DTN_FMOD  fmod
#define DTN_LOG10 log10
#endif

#define DTN_ISFINITE(x) (isfinite(x))
#define DTN_ISNAN(x)    (isnan(x))

#define DTN_PI     DTN_R(3.14159265358979323846)
#define DTN_TWO_PI DTN_R(6.28318530717958647692)

/* Magnitude to which the math primitives clip their inputs so that any
 * finite input yields a finite output (products and sums of a few such
 * numbers stay far below FLT_MAX = 3.4e38). No physical signal of the bridge
 * comes anywhere near it. */
#define DTN_REAL_BIG DTN_R(1.0e15)

static inline dtn_real_t dtn_clip_big(dtn_real_t x)
{
    return (x > DTN_REAL_BIG) ? DTN_REAL_BIG : ((x < -DTN_REAL_BIG) ? -DTN_REAL_BIG : x);
}

#endif
