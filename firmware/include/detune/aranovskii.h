/* Detune firmware — signal-based encounter-frequency estimator of thesis
 * Chapter 9 (observers/): the Aranovskii et al. frequency estimator (9.3), (9.14)
 * with the switching gain (9.15) and the amplitude estimator of Section 9.1.2.
 *
 * Continuous algorithm (9.14), input y = roll angle phi (rad):
 *   zeta1_dot = zeta2
 *   zeta2_dot = -2 zeta2 - zeta1 + y                         (filter (9.3): 1/(s+1)^2)
 *   theta_dot = ko zeta1 (zeta2_dot - theta zeta1)           (zeta2_dot = zm of (9.10))
 * For y = sigma sin(w t + p) the filter's steady state obeys zeta1_ddot = -w^2 zeta1, so
 * theta = -w^2 is the equilibrium, approached at the rate ko sigma_f^2 / 2 (9.25).
 *
 * Discretisation at the fixed step h = dt (choice; the thesis ran a 10 Hz fixed-step
 * Simulink solver without saying which):
 *   - the filter (9.3) by the trapezoidal rule, x_k = x_{k-1} + h/2 (f(x_{k-1}, y_{k-1}) +
 *     f(x_k, y_k)), solved exactly for x_k (the system is linear). This IS the Tustin map
 *     s -> (2/h)(z-1)/(z+1) applied to both states, so zeta2 = s' zeta1 and
 *     zm_k = y_k - 2 zeta2_k - zeta1_k = s'^2 zeta1 hold exactly in discrete time with the
 *     Tustin operator s'. For a sampled sinusoid of frequency w the steady state then obeys
 *     zm_k = theta_d zeta1_k exactly, with theta_d = -((2/h) tan(w h / 2))^2 (frequency
 *     warping; relative error (w h)^2/12 = 3.7e-4 at w = 0.67 rad/s, h = 0.1 s).
 *   - the update law implicitly in theta (backward Euler with zeta1 and zm of step k):
 *       theta_k = (theta_{k-1} + h ko zeta1 zm) / (1 + h ko zeta1^2).
 *     theta_d above is its fixed point, as in continuous time, and the error contracts by
 *     1 / (1 + h ko zeta1^2) in (0, 1] every step: stable for every gain and amplitude
 *     (explicit Euler would diverge for h ko zeta1^2 > 2, e.g. ko,3 = 100 on a 20 deg roll).
 *   - the reported theta is mapped back through the inverse warp,
 *       theta = -((2/h) atan((h/2) sqrt(-theta_d)))^2,
 *     so the discrete estimator's equilibrium is exactly the continuous one, theta = -w^2.
 *
 * Switching gain (9.15): ko = ko1 while t < t_init; then ko2 while the estimated roll
 * amplitude sigma > sigma_r, ko3 while sigma <= sigma_r (ko1, ko3 >= ko2).
 *
 * Amplitude (Section 9.1.2): sigma = sqrt(2 mean(y^2)) over the last t_lp seconds ("if
 * t_lp seconds of data are used"), a moving boxcar. Implemented with up to
 * DTN_ARANOVSKII_BLOCKS block sums of L samples each (L >= 1 chosen at init so that the
 * blocks span t_lp as exactly as the sample grid allows); sigma updates at each block end
 * and is exact for the samples of the window, with no running-sum drift. Until the window
 * is full sigma is the estimate over the samples so far, but the regime (gain and
 * interpretation) is not switched on it: a partial window that covers part of a roll
 * period can read up to sqrt(2) times the amplitude. (With the thesis' t_init = 100 s >
 * t_lp = 40 s this changes nothing: ko1 rules until t_init anyway.)
 *
 * Reported encounter frequency: while the ship is in parametric roll the roll oscillates at
 * omega_e / 2, so omega_e = 2 sqrt(|theta|); with only direct wave-induced roll it
 * oscillates at omega_e, so omega_e = sqrt(|theta|). With DTN_ARANOVSKII_AUTO the
 * estimator assumes parametric roll while sigma > sigma_r, the same test that switches the
 * gain (Section 9.2: "at the moment the gains are switched the way omega_e is calculated
 * from theta switches as well"); the output says which it assumed.
 *
 * At the bridge: the "parametric" reading needs the roll to be parametric, the "direct"
 * one needs roll driven directly by the waves (k_wphi > 0, not head seas). In head seas,
 * once the resonance has died, what remains is the free roll near omega_phi and the
 * direct reading reports that (tests/observers/test_ch9_aranovskii.cpp). And sigma_r must
 * lie below the roll amplitude at which detuning activates (bridge.activate_roll_deg,
 * 3 deg by default): with the thesis' 8 deg a 3-8 deg parametric roll is read as direct,
 * i.e. omega_e / 2.
 *
 * Robustness: y is clipped to +-input_max, theta kept in [-omega_max^2, 0]; every state
 * is then bounded for any finite input. A non-finite y is rejected: state held, the last
 * output returned, DTN_ERR_INPUT.
 */
#ifndef DETUNE_ARANOVSKII_H
#define DETUNE_ARANOVSKII_H

#include "detune/filters.h"
#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Most block sums the amplitude window keeps (state size: this many reals). */
#define DTN_ARANOVSKII_BLOCKS 64

/* How y's frequency is read as omega_e. */
typedef enum {
    DTN_ARANOVSKII_AUTO = 0,       /* parametric while sigma > sigma_r, else direct */
    DTN_ARANOVSKII_PARAMETRIC = 1, /* always omega_e = 2 sqrt(|theta|) (Figures 9.1, 9.2) */
    DTN_ARANOVSKII_DIRECT = 2      /* always omega_e = sqrt(|theta|) */
} dtn_aranovskii_assume_t;

/* What the estimator assumed in a step (output). */
typedef enum {
    DTN_ARANOVSKII_ASSUMED_PARAMETRIC = 1, /* roll at omega_e / 2 */
    DTN_ARANOVSKII_ASSUMED_DIRECT = 2      /* roll at omega_e */
} dtn_aranovskii_assumed_t;

/* Step flags (bit set). */
enum {
    DTN_ARANOVSKII_INPUT_REJECTED = 1u << 0, /* y not finite: state held */
    DTN_ARANOVSKII_CLIPPED = 1u << 1,        /* |y| > input_max: clipped */
    DTN_ARANOVSKII_THETA_LIMITED = 1u << 2,  /* theta hit [-omega_max^2, 0] */
    DTN_ARANOVSKII_AMPLITUDE_VALID = 1u << 3 /* the t_lp window is full (decisions use sigma) */
};

typedef struct {
    dtn_real_t dt;               /* h, s, > 0 (thesis 0.1 s) */
    dtn_real_t ko1;              /* gain while t < t_init, > 0 */
    dtn_real_t ko2;              /* gain for sigma > sigma_r (parametric roll), > 0 */
    dtn_real_t ko3;              /* gain for sigma <= sigma_r (small roll), > 0 */
    dtn_real_t t_init;           /* s, >= 0 */
    dtn_real_t sigma_r;          /* rad, > 0 */
    dtn_real_t sigma_hysteresis; /* rad, in [0, sigma_r): parametric when sigma > sigma_r + this,
                                    direct when sigma <= sigma_r - this (0 = the thesis' single
                                    threshold) */
    dtn_real_t t_lp;             /* amplitude window, s, >= dt */
    dtn_real_t theta0;           /* initial theta (9.31), rad^2/s^2, in [-omega_max^2, 0] */
    dtn_real_t zeta0[2];         /* initial filter states (9.31) */
    dtn_aranovskii_assume_t assume;
    bool reseed_on_switch; /* at an AUTO switch, theta *= 4 (to direct) or /= 4 (to
                              parametric) so the reported omega_e is continuous (extension;
                              the thesis re-converges with ko3 instead) */
    dtn_real_t omega_hp;   /* optional high-pass on y before everything, rad/s; 0 = off */
    dtn_real_t omega_max;  /* largest signal frequency, rad/s, 0 < omega_max < pi/dt */
    dtn_real_t input_max;  /* |y| clip, rad, > 0 */
} dtn_aranovskii_params_t;

typedef struct {
    dtn_real_t omega_e;      /* encounter-frequency estimate, rad/s */
    dtn_real_t omega_signal; /* frequency of y, sqrt(|theta|), rad/s */
    dtn_real_t theta;        /* continuous-equivalent theta = -omega_signal^2 */
    dtn_real_t amplitude;    /* sigma estimate, rad (0 until the first block) */
    dtn_real_t gain;         /* ko used this step */
    dtn_aranovskii_assumed_t assumed;
    uint32_t flags; /* DTN_ARANOVSKII_* */
} dtn_aranovskii_output_t;

typedef struct {
    /* precomputed at init: trapezoidal (Tustin) filter x_k = A x_{k-1} + b (y_{k-1} + y_k) */
    dtn_real_t a11, a12, a21, a22, b1, b2;
    dtn_real_t half_h, two_over_h, theta_min;
    uint64_t k_init; /* steps spent with ko1: ceil(t_init / dt) */
    int block_len;   /* L */
    int blocks;      /* blocks in the window */
    /* dynamic */
    dtn_real_t z1, z2, y_prev;
    dtn_real_t theta_d; /* discrete (warped) theta */
    uint64_t k;         /* steps since init */
    dtn_filter1_state_t hp;
    dtn_real_t block_sum[DTN_ARANOVSKII_BLOCKS];
    dtn_real_t acc; /* sum of y^2 over the current, incomplete block */
    int acc_n;      /* samples in it */
    int head;       /* next block slot */
    int filled;     /* complete blocks in the window */
    dtn_real_t amplitude;
    bool parametric;             /* regime currently assumed (AUTO) */
    dtn_aranovskii_output_t out; /* last output */
} dtn_aranovskii_state_t;

/* Defaults: the Section 9.2 switching case: dt = 0.1 s, ko1 = 10, ko2 = 0.5, ko3 = 100,
 * t_init = 100 s, sigma_r = 8 deg, sigma_hysteresis = 0, t_lp = 40 s, theta0 = -0.25,
 * zeta0 = (0, 0) (9.31), assume = AUTO, reseed_on_switch = false, omega_hp = 0 (off: the
 * thesis feeds the raw roll), omega_max = 3 rad/s, input_max = pi/2. */
void dtn_aranovskii_default_params(dtn_aranovskii_params_t *params);

/* Checks params (DTN_ERR_NULL, DTN_ERR_DT, DTN_ERR_NOT_FINITE, DTN_ERR_RANGE,
 * DTN_ERR_NYQUIST for omega_max or omega_hp at or above pi/dt, DTN_ERR_ORDER for
 * sigma_hysteresis >= sigma_r) and sets the initial state (9.31). */
dtn_status_t dtn_aranovskii_init(dtn_aranovskii_state_t *state, const dtn_aranovskii_params_t *params);

/* One step with the roll angle y (rad). Writes *out (may be NULL; also in state->out).
 * Returns DTN_OK, DTN_ERR_INPUT (y not finite: state held, last output), DTN_ERR_NULL. */
dtn_status_t dtn_aranovskii_step(dtn_aranovskii_state_t *state, const dtn_aranovskii_params_t *params, dtn_real_t y,
                                 dtn_aranovskii_output_t *out);

/* The maps between the discrete estimator's theta_d and the continuous-equivalent theta
 * (header comment), for h = dt: exported for the tests. theta <= 0 in and out. */
dtn_real_t dtn_aranovskii_theta_from_discrete(dtn_real_t theta_d, dtn_real_t dt);
dtn_real_t dtn_aranovskii_theta_to_discrete(dtn_real_t theta, dtn_real_t dt);

#ifdef __cplusplus
}
#endif

#endif
