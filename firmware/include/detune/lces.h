/* Detune firmware — extremum seeking with limit-cycle minimisation (control/).
 *
 * Thesis Section 7.5.4, Figures 7.15-7.18 (after Ariyur and Krstic): the
 * roll amplitude A from the limit-cycle amplitude detector of Figure 7.18
 * (amplitude_detector.h: HP, square, LP, sqrt(2 .)) replaces the objective
 * (7.29) of Figure 7.7, and the ES loop of es.h minimises it:
 *
 *   phi --> detector --> A --> HP --> x sin(omega t - phi_d) --> LP --> theta' = -k xi
 *   omega_e,d = theta + a sin(omega t)
 *
 * No frequency condition and no omega_phi is used: the minimum of the
 * steady-state limit cycle is wherever the ship leaves the resonant band.
 * Once the roll has died out A no longer depends on omega_e,d (the map is
 * flat), the gradient estimate vanishes and theta stays where it is.
 *
 * Time scales: for the ES loop the "plant" now includes the roll limit
 * cycle and the detector, so besides the checks of es.h
 * (inner_bandwidth is then the slowest of the speed/heading loops and of the
 * roll-amplitude dynamics) init also refuses (DTN_ERR_TIME_SCALE) a
 * perturbation that is not time_scale_ratio slower than the detector's
 * low-pass (omega * ratio <= omega_l of the detector), and detector corners
 * that are not below the roll frequency the bridge assumes (omega_phi_min:
 * the HP must pass the roll, the LP must smooth its square).
 */
#ifndef DETUNE_LCES_H
#define DETUNE_LCES_H

#include "detune/amplitude_detector.h"
#include "detune/es.h"
#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    dtn_amplitude_detector_params_t detector; /* its dt must equal es.dt */
    dtn_es_params_t es;                       /* es.cost is not used */
    dtn_real_t amplitude_scale;               /* J = A / amplitude_scale, rad, > 0 */
    dtn_real_t omega_phi_min;                 /* lowest roll frequency expected, rad/s, > 0 */
    dtn_real_t hold_amplitude;                /* theta is held while A < this, rad, >= 0 (0: never) */
} dtn_lces_params_t;

typedef struct {
    dtn_amplitude_detector_state_t detector;
    dtn_es_state_t es;
} dtn_lces_state_t;

typedef struct {
    dtn_real_t omega_e_desired; /* rad/s */
    dtn_real_t theta;           /* rad/s */
    dtn_real_t amplitude;       /* detected roll amplitude A, rad */
    dtn_real_t gradient;        /* xi */
    bool limited;               /* theta at a bound */
} dtn_lces_output_t;

/* Defaults (dt = 0.1 s; tuned with the 3-DOF model in
 * tests/firmware/test_lces.cpp):
 *   detector: dtn_amplitude_detector_default_params (omega_h = 0.02,
 *     omega_l = 0.08 rad/s);
 *   es: dtn_es_default_params with omega = 0.02 rad/s (period 314 s: the
 *     roll amplitude answers a change of omega_e within its growth/decay
 *     time, 1/0.02 = 50 s, plus the detector's 70 s), omega_h = omega_l =
 *     0.008 rad/s, a = 0.008 rad/s, inner_bandwidth = 0.03 rad/s,
 *     time_scale_ratio = 1.5, theta_rate_max = 2e-4 rad/s^2;
 *     k = 2e-4 (J = A in units of amplitude_scale): xi is 1-3 while the ship
 *     rolls 5-20 deg, so theta moves at about the rate limit then, and at
 *     2e-4 xi once the roll has gone (xi ~ 1e-3): a larger k keeps theta
 *     coasting on the filters' memory of the falling amplitude;
 *   amplitude_scale = 1 deg = 0.01745 rad (J of order 1-20 in parametric roll);
 *   omega_phi_min = 0.25 rad/s (roll periods up to 25 s);
 *   hold_amplitude = 0 (the seeker never holds: the scheme of Figure 7.15).
 * hold_amplitude > 0 is a guard the thesis does not have: outside the band
 * the roll decays over a few perturbation periods, and the seeker reads
 * that decay (not caused by the perturbation) as a gradient; on the 6-DOF
 * ship it climbed back into the band from a detuning that had already
 * taken the roll below 1 deg (docs/chapter7.md). Below hold_amplitude the
 * detected amplitude is taken to be no limit cycle and theta is held. */
void dtn_lces_default_params(dtn_lces_params_t *params);

dtn_status_t dtn_lces_init(dtn_lces_state_t *state, const dtn_lces_params_t *params);

/* Starts the search at theta0 (the encounter frequency at activation); the
 * detector keeps running (it also runs before activation: call
 * dtn_lces_observe then). */
void dtn_lces_reset(dtn_lces_state_t *state, const dtn_lces_params_t *params, dtn_real_t theta0);

/* Detector only (before activation). Returns A (rad). */
dtn_real_t dtn_lces_observe(dtn_lces_state_t *state, const dtn_lces_params_t *params, dtn_real_t phi,
                            dtn_status_t *status);

/* One step with the measured roll angle phi (rad): detector, then ES on A
 * (theta held while A < hold_amplitude; the filters run on).
 * Non-finite phi: nothing changes, the last output held, DTN_ERR_INPUT. */
dtn_status_t dtn_lces_step(dtn_lces_state_t *state, const dtn_lces_params_t *params, dtn_real_t phi,
                           dtn_lces_output_t *out);

#ifdef __cplusplus
}
#endif

#endif
