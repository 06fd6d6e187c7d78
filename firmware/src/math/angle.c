/* Detune firmware — angle wrap and difference. */
#include "detune/angle.h"

#include "real_math.h"

dtn_real_t dtn_wrap_pi(dtn_real_t a)
{
    if (!DTN_ISFINITE(a)) {
        return DTN_R(0.0);
    }
    /* fmod is exact, so r is a mod 2pi (2pi rounded to dtn_real_t) without
     * the cancellation of a - 2pi*floor(a/2pi) for large a. r in (-2pi, 2pi). */
    dtn_real_t r = DTN_FMOD(a, DTN_TWO_PI);
    if (r > DTN_PI) {
        r -= DTN_TWO_PI;
    } else if (r <= -DTN_PI) {
        r += DTN_TWO_PI;
    }
    return r;
}

dtn_real_t dtn_angle_diff(dtn_real_t a, dtn_real_t b)
{
    /* Wrap both first so the subtraction cannot overflow or lose the
     * small difference of two huge angles more than the inputs already did. */
    return dtn_wrap_pi(dtn_wrap_pi(a) - dtn_wrap_pi(b));
}
