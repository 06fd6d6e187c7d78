/* Detune firmware — model-based wave-frequency estimator: the extended Kalman
 * filter of thesis Chapter 8 (observers/).
 *
 * States (8.1): x = [phi, phi_dot, u, omega_0, omega_e] (rad, rad/s, m/s, rad/s, rad/s).
 * Model (8.2)-(8.5), generalised only where noted:
 *   phi_dot     = x2
 *   phi_ddot    = -(d44 x2 + gamma2 (1 + gamma1 cos(phase)) x1 + k3 x1^3) / m44
 *   u_dot       = (tau_1c - d11 x3) / m11                 (the wave term of (8.3) is process noise)
 *   omega_0_dot = 0
 *   omega_e_dot = d/dt of the encounter frequency         (derivative of (8.4) / (7.16))
 * (8.2) is k3 = 0, alpha = 0; (4.10)/(6.6) at constant speed is gamma2 = k44,
 * gamma1 = k_phi_t / k44, alpha = alpha_phi, k3 = k_phi3 (k3 > 0 matters: a plant with a
 * cubic spring seen through the linear (8.2) drives omega_e off by 20 % in the Chapter 8
 * case, tests/observers/test_ch8_ekf.cpp).
 *
 * Phase of the parametric excitation, two choices (phase_model):
 *   DTN_EKF_PHASE_TIME (the thesis): phase = x5 t + alpha, t = k dt the filter's own time
 *     since init: the Mathieu form, "valid for constant omega_e only" (8.2). Its Jacobian
 *     carries the explicit time (d phase / d x5 = t). The estimate locks only if alpha is
 *     the true phase of the excitation at the filter's t = 0 to within about 1 rad, and a
 *     phase error e biases omega_e by about e / t (this is why the thesis' case starts
 *     filter and plant together).
 *   DTN_EKF_PHASE_STATE (extension, the default): a sixth state theta with
 *     theta_dot = omega_e (x5), phase = theta + alpha, wrapped to (-pi, pi]. This is the
 *     integral phase of (4.10)/(9.27), valid for time-varying omega_e, and it needs no
 *     knowledge of the wave phase at start (P0 of theta: a phase uniform on (-pi, pi]).
 *     Chapter 8 case (tests/observers/test_ch8_ekf.cpp): within 0.5 % at 500 s for
 *     initial phase errors of -3 ... 3 rad (observed < 0.1 %), where the thesis form is
 *     2.7-5 % off for |e| >= 2 rad.
 *
 * Encounter frequency: head seas (8.4), omega_e = |omega_0 + omega_0^2 u / g|, unless a
 * heading is given, then (7.16): omega_e = |omega_0 - (omega_0^2 / g) u cos(beta_w - psi)|.
 * Writing c = -cos(beta_w - psi) (c = 1 in head seas) and s = sign(omega_0 + c omega_0^2 u/g),
 * the state equation of omega_e is its time derivative with omega_0 constant,
 *   omega_e_dot = s (omega_0^2 / g) (c u_dot + c_dot u),
 * which is the last row of (8.5) for c = 1. c_dot is (c_k - c_{k-1}) / dt over a step.
 *
 * Choice (where the thesis is silent): (8.5) carries (8.4) only as a derivative, which
 * drops its constant of integration, so omega_0 is observable only while u changes.
 * With `dispersion_constraint` the algebraic relation itself, 0 = omega_e - |omega_0 +
 * c omega_0^2 u / g|, is applied every step as a scalar pseudo-measurement of variance
 * r_dispersion (Simon 2006, Sect. 7.5, "perfect measurements" for state equality
 * constraints, softened by r_dispersion > 0 so the innovation variance never vanishes).
 * With it omega_0 follows from omega_e and u at any speed.
 *
 * Discretisation at the fixed step dt (8.7)-(8.11):
 *   F_{k-1} = expm(J(x+_{k-1}, t_{k-1}) dt), J = df/dx, by scaling-and-squaring [6/6] Pade
 *   (math/small_matrix.c), P-_k = F P+ F^T + Qc (8.15), Qc added once per step as (8.15)
 *   writes it (so it is a per-step covariance: rescale it with dt);
 *   x-_k = x+_{k-1} propagated through the nonlinear model by one classical RK4 step with
 *   tau_1c and c held (8.16).
 * Measurement update (8.17)-(8.19): H = the rows of the fresh measurements among roll,
 * roll rate (MRU) and speed (speed log), processed as sequential scalar updates (Rc is
 * diagonal, (8.12), so this equals the joint update), each in Joseph form (8.19); then the
 * dispersion pseudo-measurement. After the updates P is symmetrised and checked positive
 * definite by a Cholesky factorisation; if that fails P is replaced by its diagonal (a
 * variance that is not finite or not above p_floor by its P0 value) and the step reports
 * DTN_EKF_COV_REPAIRED (the Joseph form alone kept P definite in every test). Every diagonal entry is
 * kept in [p_floor, p_cap_factor * max(p0_i, q_i)] (a congruence scaling, so P stays PSD).
 *
 * Confidence bounds (8.25): x_i +- 3 sqrt(P_ii) (the thesis' "99 %": 99.7 % for a Gaussian).
 *
 * Robustness: measurements are clipped to the state bounds, the state is clamped to them
 * after each update (DTN_EKF_CLAMPED), so the model and its Jacobian stay finite for any
 * finite input. A non-finite input is rejected: the step returns DTN_ERR_INPUT and no
 * input value reaches the state; the time update still runs (a non-finite measurement is
 * treated as not fresh, a non-finite tau_1c or heading by the last valid one), because
 * the filter's clock t_k must stay on the sample grid of the phase model.
 */
#ifndef DETUNE_EKF_H
#define DETUNE_EKF_H

#include "detune/ship_model.h"
#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DTN_EKF_N    5 /* states (8.1) */
#define DTN_EKF_NMAX 6 /* with the optional excitation-phase state */
#define DTN_EKF_M    3 /* measurements (8.6) */

/* State indices (8.1). */
enum {
    DTN_EKF_ROLL = 0,      /* phi, rad */
    DTN_EKF_ROLL_RATE = 1, /* phi_dot, rad/s */
    DTN_EKF_SPEED = 2,     /* u, m/s */
    DTN_EKF_OMEGA_0 = 3,   /* modal wave frequency, rad/s */
    DTN_EKF_OMEGA_E = 4,   /* encounter frequency, rad/s */
    DTN_EKF_PHASE = 5      /* excitation phase, rad, wrapped to (-pi, pi] (PHASE_STATE only) */
};

/* How the filter models the phase of the parametric excitation. */
typedef enum {
    DTN_EKF_PHASE_TIME = 0, /* thesis (8.2)/(8.5): omega_e t + alpha, five states (8.1) */
    DTN_EKF_PHASE_STATE = 1 /* extension: a sixth state theta, theta_dot = omega_e,
                               excitation cos(theta + alpha) as in (4.10)/(9.27) */
} dtn_ekf_phase_model_t;

/* Step flags (bit set), in dtn_ekf_output_t.flags. */
enum {
    DTN_EKF_INPUT_REJECTED = 1u << 0, /* a non-finite input was ignored */
    DTN_EKF_CLAMPED = 1u << 1,        /* a state or measurement hit its bound */
    DTN_EKF_COV_REPAIRED = 1u << 2,   /* P was not positive definite and was repaired */
    DTN_EKF_COV_LIMITED = 1u << 3,    /* a variance hit p_floor or its cap */
    DTN_EKF_EXPM_FAILED = 1u << 4,    /* expm refused J dt (too large): F = I this step */
    DTN_EKF_NO_MEASUREMENT = 1u << 5  /* no fresh measurement: prediction only */
};

typedef struct {
    dtn_real_t dt; /* ts, s, > 0 (thesis 0.1 s) */
    dtn_ekf_phase_model_t phase_model;

    /* Roll (8.2), generalised as in the header comment. */
    dtn_real_t m44;    /* total roll inertia, kg m^2, > 0 */
    dtn_real_t d44;    /* linear roll damping, kg m^2/s, >= 0 */
    dtn_real_t gamma2; /* rho g nabla GM_m (or k44), N m/rad, > 0 */
    dtn_real_t gamma1; /* GM_a / GM_m (or k_phi_t / k44), -, >= 0 */
    dtn_real_t alpha;  /* phase of the parametric excitation at t = 0, rad */
    dtn_real_t k3;     /* cubic restoring, N m/rad^3, >= 0 (0 = (8.2)) */

    /* Surge (8.3) from the ship model: m11 = m - a11 and d11 the secant of its
     * calm-water resistance (7.1) at surge_secant_speed (d11 u = R(u) there). */
    dtn_ship_model_t ship;
    dtn_real_t surge_secant_speed; /* m/s, > 0 */

    dtn_real_t gravity;        /* m/s^2, > 0 */
    dtn_real_t wave_direction; /* beta_w of (7.16), rad (NED, direction the waves travel towards) */

    /* Index 5 (the phase) is used with DTN_EKF_PHASE_STATE only, but checked always. */
    dtn_real_t x0[DTN_EKF_NMAX]; /* x+_0 (8.14) */
    dtn_real_t p0[DTN_EKF_NMAX]; /* diag P+_0 (8.14), each > 0 */
    dtn_real_t q[DTN_EKF_NMAX];  /* diag Qc (8.13), per step, each >= 0 */
    dtn_real_t r[DTN_EKF_M];     /* diag Rc (8.12): roll rad^2, roll rate rad^2/s^2, speed m^2/s^2, > 0 */

    bool dispersion_constraint; /* apply (8.4)/(7.16) as a pseudo-measurement (see above) */
    dtn_real_t r_dispersion;    /* its variance, rad^2/s^2, > 0 */

    /* Bounds (clip measurements, clamp states). */
    dtn_real_t roll_max;      /* rad, > 0 */
    dtn_real_t roll_rate_max; /* rad/s, > 0 */
    dtn_real_t speed_max;     /* m/s, > 0: u in [-speed_max, speed_max] */
    dtn_real_t omega_min;     /* rad/s, > 0: omega_0 and omega_e in [omega_min, omega_max] */
    dtn_real_t omega_max;     /* rad/s, > omega_min, < pi / dt */
    dtn_real_t tau_max;       /* |tau_1c| clip, N, > 0 */

    /* Covariance guards. */
    dtn_real_t p_floor;      /* smallest variance kept on the diagonal, > 0 */
    dtn_real_t p_cap_factor; /* P_ii <= p_cap_factor * max(p0_i, q_i), >= 1 */
} dtn_ekf_params_t;

/* One step's inputs. A measurement is used only when its `_fresh` flag is set
 * (sensors run at their own rates; stale values are simply not fresh). */
typedef struct {
    dtn_real_t roll;      /* phi from the MRU, rad */
    dtn_real_t roll_rate; /* roll rate p from the MRU (= phi_dot at small pitch), rad/s */
    dtn_real_t speed;     /* speed through water from the speed log, m/s */
    dtn_real_t heading;   /* psi from the gyrocompass, rad */
    dtn_real_t tau_surge; /* tau_1c of (8.3), N, held over the coming step [t_k, t_k+1) */
    bool roll_fresh;
    bool roll_rate_fresh;
    bool speed_fresh;
    bool heading_valid; /* false: keep the last valid heading; head seas (8.4) until the first */
} dtn_ekf_input_t;

typedef struct {
    dtn_real_t x[DTN_EKF_NMAX];     /* a posteriori estimate x+_k (x[5] = 0 without the phase state) */
    dtn_real_t bound[DTN_EKF_NMAX]; /* (8.25) half-widths 3 sqrt(P_ii), same units as x */
    dtn_real_t time;                /* t_k = k dt, s */
    uint32_t flags;                 /* DTN_EKF_* bits of this step */
} dtn_ekf_output_t;

typedef struct {
    int n; /* active states: 5, or 6 with the phase state */
    dtn_real_t x[DTN_EKF_NMAX];
    dtn_real_t p[DTN_EKF_NMAX * DTN_EKF_NMAX]; /* n x n row-major, symmetric positive definite */
    dtn_real_t q[DTN_EKF_NMAX];                /* copy of the diagonal of Qc */
    dtn_real_t p_cap[DTN_EKF_NMAX];            /* p_cap_factor * max(p0_i, q_i) */
    uint64_t k;                                /* steps since init: t_k = k dt */
    dtn_real_t tau_prev;                       /* tau_1c over [t_k, t_k+1) */
    dtn_real_t c_prev;                         /* -cos(beta_w - psi) at t_k (1 = head seas) */
    dtn_real_t inv_m44, inv_m11, inv_g;
    dtn_real_t d11;       /* linear surge damping of (8.3), kg/s (from the ship model at init) */
    uint32_t rejected;    /* steps with a rejected input since init */
    uint32_t repaired;    /* covariance repairs since init */
    dtn_ekf_output_t out; /* last output */
} dtn_ekf_state_t;

/* Defaults (every value's reason in ekf.c):
 *   dt = 0.1 s (thesis ts); phase_model = DTN_EKF_PHASE_STATE;
 *   roll model: Table 6.1 / Section 3.2.1 of the project's reduced plant in (4.10) form at
 *     constant speed: m44 = 1.63e10, d44 = 2.48e8, gamma2 = k44 = 1.7533e9,
 *     gamma1 = k_phi_t / k44 = 0.40708, alpha = alpha_phi = 0.2741, k3 = k_phi3 = 2.2627e9;
 *   surge: the Table 7.1 ship (dtn_ship_model_default), m11 = m - a11 = 8.44e7 kg,
 *     d11 = 5.7303e4 kg/s (its ITTC resistance's secant at surge_secant_speed = 5.66 m/s);
 *     g = 9.81; beta_w = pi (head seas at psi = 0);
 *   x0 = (8.26) = [2 pi/90, pi/90, 5, 0.5, 0.62] and phase 0;
 *   p0 = [1e-2, 1e-3, 1, 4e-3, 4e-3, pi^2/3];
 *   q = [1e-10, 1e-7, 1e-6, 1e-10, 1e-8, 1e-6]; r = [(0.02 deg)^2, (0.01 deg/s)^2, (0.05 m/s)^2]
 *     (the project's MRU and speed-log noise);
 *   dispersion_constraint = true, r_dispersion = (1e-3 rad/s)^2;
 *   bounds: roll pi/2, roll rate 1 rad/s, speed 20 m/s, omega in [0.05, 3] rad/s,
 *     tau 1e8 N; p_floor = 1e-14, p_cap_factor = 1e4. */
void dtn_ekf_default_params(dtn_ekf_params_t *params);

/* Checks params (DTN_ERR_NULL, DTN_ERR_DT, DTN_ERR_NOT_FINITE, DTN_ERR_RANGE,
 * DTN_ERR_ORDER for omega_min >= omega_max, DTN_ERR_NYQUIST for omega_max >= pi/dt),
 * sets x = x0 (clamped), P = diag(p0), t = 0. */
dtn_status_t dtn_ekf_init(dtn_ekf_state_t *state, const dtn_ekf_params_t *params);

/* Step k: time update t_{k-1} -> t_k, then the updates with the fresh measurements of
 * t_k. Writes *out (may be NULL; the output is also in state->out). Returns DTN_OK, or
 * DTN_ERR_INPUT if an input was not finite (see the header comment), or DTN_ERR_NULL. */
dtn_status_t dtn_ekf_step(dtn_ekf_state_t *state, const dtn_ekf_params_t *params, const dtn_ekf_input_t *in,
                          dtn_ekf_output_t *out);

#ifdef __cplusplus
}
#endif

#endif
