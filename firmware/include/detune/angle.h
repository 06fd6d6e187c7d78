/* Detune firmware — angle helpers (math/). Radians throughout. */
#ifndef DETUNE_ANGLE_H
#define DETUNE_ANGLE_H

#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The angle equal to a modulo 2 pi in (-pi, pi]. Exact (fmod) for any finite
 * a, so 1e300 rad wraps without loss beyond the representation of a itself;
 * a non-finite a gives 0. */
dtn_real_t dtn_wrap_pi(dtn_real_t a);

/* The shortest signed rotation from b to a: wrap(a - b) in (-pi, pi]. */
dtn_real_t dtn_angle_diff(dtn_real_t a, dtn_real_t b);

#ifdef __cplusplus
}
#endif

#endif
