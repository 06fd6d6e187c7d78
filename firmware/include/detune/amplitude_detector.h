/* Detune firmware — limit-cycle amplitude detector of Figure 7.18 (observers/).
 *
 *   phi --> s/(s+omega_h) --> (.)^2 --> LP2(omega_l, zeta_l) --> sqrt(2 max(.,0)) --> A
 *
 * For phi = a sin(w t) with omega_h << w: the high-pass passes the sinusoid
 * and removes any mean heel; its square is a^2/2 (1 - cos 2wt); the low-pass
 * keeps the mean a^2/2 and attenuates the 2w ripple by ~(omega_l / 2w)^2; so
 * sqrt(2 * a^2/2) = a (Ariyur and Krstic, thesis Section 7.5.4).
 * The thesis draws a first-order low-pass; a second-order one (same corner)
 * is used here so that the 2w ripple falls with the square of omega_l/2w.
 *
 * All three filters are Tustin with prewarping (see filters.h).
 */
#ifndef DETUNE_AMPLITUDE_DETECTOR_H
#define DETUNE_AMPLITUDE_DETECTOR_H

#include "detune/filters.h"
#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    dtn_real_t dt;        /* s, > 0 */
    dtn_real_t omega_h;   /* high-pass corner, rad/s, 0 < omega_h < pi/dt */
    dtn_real_t omega_l;   /* low-pass natural frequency, rad/s, 0 < omega_l < pi/dt */
    dtn_real_t zeta_l;    /* low-pass damping, (0, 10] */
    dtn_real_t input_max; /* |phi| clip before squaring, rad, > 0 (keeps A finite) */
} dtn_amplitude_detector_params_t;

typedef struct {
    dtn_filter1_state_t hp;
    dtn_lowpass2_state_t lp;
    dtn_real_t amplitude; /* last output, rad */
} dtn_amplitude_detector_state_t;

/* Defaults, for roll periods of 16-25 s (omega_phi 0.25-0.4 rad/s):
 *   dt = 0.1 s;
 *   omega_h = 0.02 rad/s: HP gain at 0.33 rad/s is 1/sqrt(1 + (0.02/0.33)^2) = 0.9982 (-0.18 %)
 *     while a constant heel decays with a 50 s time constant;
 *   omega_l = 0.08 rad/s, zeta_l = 1/sqrt(2): ripple of x at 2w = 0.66 rad/s is
 *     (0.08/0.66)^2 = 1.5 % of a^2/2, i.e. +-0.73 % on A; settling (2 %) in about
 *     4/(zeta_l omega_l) = 70 s, a few roll periods as parametric roll builds up;
 *   input_max = pi/2 rad. */
void dtn_amplitude_detector_default_params(dtn_amplitude_detector_params_t *params);

dtn_status_t dtn_amplitude_detector_init(dtn_amplitude_detector_state_t *state,
                                         const dtn_amplitude_detector_params_t *params);

/* One step with the roll angle phi (rad). Returns the amplitude estimate (rad, >= 0).
 * Non-finite phi: state unchanged, the last amplitude returned, *status =
 * DTN_ERR_INPUT (status may be NULL). */
dtn_real_t dtn_amplitude_detector_step(dtn_amplitude_detector_state_t *state,
                                       const dtn_amplitude_detector_params_t *params, dtn_real_t phi,
                                       dtn_status_t *status);

#ifdef __cplusplus
}
#endif

#endif
