/* Detune firmware — extremum seeking on the desired encounter frequency (control/).
 *
 * Thesis Section 7.4, Figure 7.7. The ES loop tunes one parameter, the
 * desired encounter frequency omega_e,d, to the minimum of a cost J:
 *
 *   J --> s/(s+omega_h) --> x sin(omega t - phi_d) --> omega_l/(s+omega_l) --> xi
 *   theta' = -k xi,          omega_e,d = theta + a sin(omega t)
 *
 * For J = J(theta + a sin wt) with a small and the inner loop fast, the HP
 * output is J'(theta) a sin(wt - lag) and the LP keeps its mean
 * J' (a/2) cos(lag - phi_d): theta follows the gradient descent
 * theta' = -k (a/2) J'(theta) (averaging, Krstic and Wang; thesis 7.4.5).
 *
 * The cost of Section 7.4.2, (7.29)-(7.31), is
 *   J  = w1 J1 + w2 J2,
 *   J1 = c1 exp(-c2 (omega_e - 2 omega_phi)^2)   penalty on the frequency condition (7.19),
 *   J2 = c3 (omega_e - omega_e,0)^2              deviation from the nominal cruise condition,
 * evaluated at the encounter frequency the bridge observes (Figure 7.7 feeds
 * the ship's omega_e, not omega_e,d, into the objective). `dtn_es_step`
 * evaluates it; `dtn_es_step_cost` takes any cost (the limit-cycle ES of
 * lces.h gives it the roll amplitude).
 *
 * Time scales (Section 7.4.1: plant fastest, then the perturbation, then
 * the filters), checked at init with the margin `time_scale_ratio` >= 1:
 *   omega   * ratio <= inner_bandwidth   (the speed/heading loops follow the perturbation),
 *   omega_h * ratio <= omega,  omega_l * ratio <= omega   (the filters average it).
 * Violations give DTN_ERR_TIME_SCALE.
 *
 * Discretisation: HP and LP are the Tustin/prewarped first-order filters of
 * filters.h; the integrator is forward Euler, theta[k+1] = theta[k] - k dt xi[k],
 * with the step clipped to +-theta_rate_max dt and theta clamped to
 * [theta_min, theta_max]. Both are additions to Figure 7.7 (the thesis is
 * silent): the ship changes omega_e no faster than its speed and heading
 * rate limits allow (k_w u_rate_max = 3.9e-4 rad/s^2 by speed for Table 7.1),
 * and a theta that runs ahead of it, or beyond the reachable frequencies,
 * sees no response to the perturbation and stops there (wind-up). The perturbation phase is kept
 * as an integer step count modulo the number of steps per period when
 * 2 pi / (omega dt) is an integer, otherwise as a phase accumulator wrapped
 * to [0, 2 pi): either way its argument stays in [0, 2 pi) forever.
 */
#ifndef DETUNE_ES_H
#define DETUNE_ES_H

#include "detune/filters.h"
#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The detuning cost (7.29)-(7.31), also (7.20)-(7.22) of the MPC. */
typedef struct {
    dtn_real_t w1, w2;    /* weights, >= 0, not both 0 */
    dtn_real_t c1;        /* > 0, height of the resonance penalty */
    dtn_real_t c2;        /* > 0, s^2: width 1/sqrt(2 c2) of the penalty (rad/s) */
    dtn_real_t c3;        /* > 0, s^2: weight of the deviation from omega_e,0 */
    dtn_real_t omega_phi; /* natural roll frequency the penalty is centred on (at 2 omega_phi), rad/s, > 0 */
} dtn_detuning_cost_params_t;

/* Defaults for the Table 7.1 ship (omega_phi = 0.3012 rad/s, u0 = 7.5 m/s
 * in head seas, omega_0 = 0.4353 rad/s: omega_e,0 = 0.5802 rad/s, ratio
 * 1.926). The thesis gives no values for w_i, c_i. Chosen:
 *   w1 = w2 = 1, c1 = 1;
 *   c2 = 312.5 s^2: penalty width sigma = 1/sqrt(2 c2) = 0.04 rad/s, i.e. a
 *     frequency ratio of 0.13; the penalty has fallen to e^-1.5 = 0.22 at the
 *     lower edge of the resonant band (ratio 1.785 for Table 7.1, Floquet of
 *     the linearised (7.4)) and to 0.11 at ratio 1.72;
 *   c3 = 46 s^2: puts the minimum of J, for omega_e,0 = 0.5802 rad/s, at
 *     omega_e = 0.518 rad/s (ratio 1.72), 0.065 below the band edge:
 *     J'(omega_e) = 0 there, 2 c2 |d| e^(-c2 d^2) = 2 c3 |omega_e - omega_e,0|
 *     with d = omega_e - 2 omega_phi = -0.0843 rad/s.
 *   omega_phi = 0.3012 rad/s (Table 7.1). */
void dtn_detuning_cost_default_params(dtn_detuning_cost_params_t *params);

/* DTN_OK, or the reason the params are unusable. */
dtn_status_t dtn_detuning_cost_check(const dtn_detuning_cost_params_t *params);

/* J of (7.29) at omega_e with the nominal omega_e,0 (finite for finite
 * input; |omega_e - omega_e,0| is clipped to 10 rad/s). */
dtn_real_t dtn_detuning_cost(const dtn_detuning_cost_params_t *params, dtn_real_t omega_e, dtn_real_t omega_e0);

/* dJ/d omega_e (for tests and the MPC). */
dtn_real_t dtn_detuning_cost_gradient(const dtn_detuning_cost_params_t *params, dtn_real_t omega_e,
                                      dtn_real_t omega_e0);

typedef struct {
    dtn_real_t dt;                   /* s, > 0 */
    dtn_real_t amplitude;            /* a, perturbation amplitude on omega_e,d, rad/s, > 0 */
    dtn_real_t omega;                /* perturbation frequency, rad/s, (0, pi/dt) */
    dtn_real_t omega_h;              /* high-pass corner, rad/s, (0, pi/dt) */
    dtn_real_t omega_l;              /* low-pass corner, rad/s, (0, pi/dt) */
    dtn_real_t gain;                 /* k, > 0: theta' = -k xi (minimisation) */
    dtn_real_t demod_phase;          /* phi_d of the demodulation sin(omega t - phi_d), rad, [-pi/2, pi/2] */
    dtn_real_t inner_bandwidth;      /* rad/s, > 0: bandwidth of the slowest inner loop */
    dtn_real_t time_scale_ratio;     /* >= 1: required separation factor between the three time scales */
    dtn_real_t theta_min, theta_max; /* bounds of the estimate theta (rad/s), theta_min < theta_max:
                                        set them to the encounter frequencies the allocation can
                                        reach (dtn_allocation_reachable) so theta cannot wind up
                                        where the inner loop cannot follow */
    dtn_real_t theta_rate_max;       /* |theta'| limit, rad/s^2, > 0: the inner loop's fastest change of omega_e */
    dtn_real_t cost_max;             /* |J| is clipped to cost_max before the filters, > 0 */
    dtn_detuning_cost_params_t cost; /* the objective of dtn_es_step */
} dtn_es_params_t;

typedef struct {
    dtn_filter1_state_t hp;
    dtn_filter1_state_t lp;
    dtn_real_t theta;     /* current estimate of the optimal omega_e,d */
    dtn_real_t omega_e0;  /* nominal encounter frequency of J2 */
    dtn_real_t phase;     /* perturbation phase, [0, 2 pi) */
    dtn_real_t dphase;    /* omega dt */
    int32_t period_steps; /* 2 pi / (omega dt) if an integer (>= 4), else 0 */
    int32_t k;            /* step within the period when period_steps > 0 */
    dtn_real_t setpoint;  /* last output omega_e,d */
    bool primed;          /* false until the first step after a reset */
} dtn_es_state_t;

typedef struct {
    dtn_real_t omega_e_desired; /* omega_e,d = theta + a sin(omega t), rad/s */
    dtn_real_t theta;           /* the estimate without the perturbation, rad/s */
    dtn_real_t cost;            /* J used this step (after the clip) */
    dtn_real_t cost_hp;         /* high-passed J */
    dtn_real_t gradient;        /* xi, the low-passed demodulated cost: ~ (a/2) dJ/dtheta */
    bool limited;               /* theta at theta_min or theta_max */
} dtn_es_output_t;

/* Defaults (dt = 0.1 s, Table 7.1 ship; tuned in closed loop with the
 * 3-DOF model, tests/firmware/test_es.cpp):
 *   omega = 0.04 rad/s (period 157 s); inner_bandwidth = 0.05 rad/s, the
 *     speed loop of speed_controller.h with k_up = 0.05 1/s: with the 20 s
 *     shaft lag its poles are at sqrt(k_up / T_p,n) = 0.05 rad/s, damping 0.5
 *     (in head seas the perturbation is carried by speed: B_e = [-1, 0]);
 *     its phase lag at 0.04 rad/s, arg (s + k)/(T s^2 + s + k), is 31 deg,
 *     about the 22 deg lead of the HP at omega, so demod_phase = 0;
 *   time_scale_ratio = 1.25; omega_h = omega_l = 0.016 rad/s (2.5x below omega);
 *   a = 0.008 rad/s (ratio +-0.027, speed +-0.41 m/s in head seas);
 *   k = 0.03: near the minimum theta converges with the rate
 *     k (a/2) J'' = 0.03 * 0.004 * 190 = 0.023 1/s (J'' of the default cost),
 *     below omega_l; far from it the step is limited by
 *   theta_rate_max = 2e-4 rad/s^2, half of what the speed rate limit allows
 *     (k_w * 0.02 m/s^2 = 3.9e-4 rad/s^2 at omega_0 = 0.4353 rad/s);
 *   theta in [0.3, 0.9] rad/s (set them from dtn_allocation_reachable);
 *   cost_max = 100; cost: dtn_detuning_cost_default_params. */
void dtn_es_default_params(dtn_es_params_t *params);

/* Checks params (time scales: DTN_ERR_TIME_SCALE) and resets to theta = 0
 * and omega_e,0 = 0; call dtn_es_reset before the first step. */
dtn_status_t dtn_es_init(dtn_es_state_t *state, const dtn_es_params_t *params);

/* Starts the search at theta0 (the encounter frequency at activation) with
 * the nominal omega_e,0 of J2; the perturbation phase restarts at 0 and the
 * filters start in the steady state of the first cost. Non-finite values
 * are ignored (nothing changes). theta0 is clamped to the bounds. */
void dtn_es_reset(dtn_es_state_t *state, const dtn_es_params_t *params, dtn_real_t theta0, dtn_real_t omega_e0);

/* One step with the observed encounter frequency omega_e (rad/s): J of
 * (7.29) at omega_e, then dtn_es_step_cost. */
dtn_status_t dtn_es_step(dtn_es_state_t *state, const dtn_es_params_t *params, dtn_real_t omega_e,
                         dtn_es_output_t *out);

/* One step with a given cost J. hold: the filters see J and the
 * perturbation goes on, but theta does not move (for a caller that judges
 * this J uninformative). Non-finite J: nothing changes, *out repeats the
 * last set-point, DTN_ERR_INPUT. */
dtn_status_t dtn_es_step_cost(dtn_es_state_t *state, const dtn_es_params_t *params, dtn_real_t cost, bool hold,
                              dtn_es_output_t *out);

#ifdef __cplusplus
}
#endif

#endif
