/* Detune firmware — control allocation from omega_e,d to (u_d, psi_d) (control/).
 *
 * Thesis Section 7.4.3. The encounter frequency (7.16),
 *     omega_e(u, psi) = omega_0 - k_w u cos(beta_w - psi),  k_w = omega_0^2 / g,
 * linearised at the operating point (u, psi) (7.32) gives the virtual control
 *     tau_v = -(g / omega_0^2) (omega_e,d - omega_e(u, psi))           (7.33)
 *           = B_e^T zeta,  B_e = [cos(beta_w - psi), u sin(beta_w - psi)]^T,
 *     zeta = [du, dpsi]^T in [zeta_min, zeta_max]                        (7.34)-(7.36)
 * and the set-points u_d = u + du, psi_d = psi + dpsi (7.37)-(7.38), with
 * zeta from the two-step sequential least squares (7.39)-(7.40),
 *     S  = argmin_{zeta_min <= zeta <= zeta_max} |B_e^T zeta - tau_v|,
 *     zeta = argmin_{zeta in S} || W_zeta (zeta - zeta_d) ||,
 * solved by the active-set method of sequential_lsq.h with a fixed maximum
 * iteration count. W_zeta = diag(w_u, w_psi) (per radian and per m/s; the
 * scalar W_tau of (7.39) does not change the minimisers).
 *
 * The box [zeta_min, zeta_max] is, per variable, the intersection of
 *   (a) the absolute limits: u_d in [u_min, u_max], and psi_d within
 *       +-psi_dev_max of the mission heading psi_ref (Figure 7.21: 25 deg);
 *   (b) the linearisation's trust region: |du| <= du_max, |dpsi| <= dpsi_max;
 *   (c) the rate limits of u_d and psi_d: |u_d - u_d,prev| <= u_rate_max dt,
 *       |psi_d - psi_d,prev| <= psi_rate_max dt.
 * (a) and (b) are combined first (always non-empty: each limit is clipped
 * into the trust region); if (c) does not meet them, zeta is pinned to the
 * point of (c) closest to them. So the rate limits always hold exactly (the
 * allocation knows them, which is why they are box constraints and not
 * limiters after it: a rate-limited speed is made up by heading where the
 * heading has authority, Haerkegaard's use of QCAT).
 *
 * Head seas (beta_w - psi = pi) give B_e = [-1, 0]: heading has no
 * first-order effect, so it moves only once psi leaves the head-sea
 * direction; the thesis notes this (Section 7.5.5, "the heading angle
 * remains zero for quite a while"), and its Figures 7.10 and 7.21 turn to
 * -30 and +25 deg. The operating point (u, psi) is an input: (7.37)-(7.38)
 * use the ship's measured speed and heading; the previous set-points also
 * work (then the symmetry at psi = pi - beta_w is never broken).
 */
#ifndef DETUNE_CONTROL_ALLOCATION_H
#define DETUNE_CONTROL_ALLOCATION_H

#include "detune/encounter.h"
#include "detune/sequential_lsq.h"
#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    dtn_real_t dt;           /* s, > 0 */
    dtn_real_t w_u;          /* W_zeta weight on du, 1/(m/s), > 0 */
    dtn_real_t w_psi;        /* W_zeta weight on dpsi, 1/rad, > 0 */
    dtn_real_t du_pref;      /* zeta_d: preferred du, m/s (thesis: "presumably null") */
    dtn_real_t dpsi_pref;    /* zeta_d: preferred dpsi, rad */
    dtn_real_t u_min, u_max; /* speed set-point limits, m/s, 0 <= u_min < u_max */
    dtn_real_t psi_dev_max;  /* |psi_d - psi_ref| limit, rad, [0, pi) */
    dtn_real_t du_max;       /* trust region of (7.32), m/s, > 0 */
    dtn_real_t dpsi_max;     /* trust region of (7.32), rad, (0, pi/2] */
    dtn_real_t u_rate_max;   /* |u_d'| limit, m/s^2, > 0 */
    dtn_real_t psi_rate_max; /* |psi_d'| limit, rad/s, > 0 */
    int32_t max_iter;        /* active-set iterations per least-squares step, [1, 100] */
} dtn_allocation_params_t;

typedef struct {
    dtn_real_t u_d;       /* last speed set-point, m/s */
    dtn_real_t psi_d;     /* last heading set-point, rad, (-pi, pi] */
    dtn_real_t psi_ref;   /* mission heading: centre of the heading band, rad */
    dtn_real_t du_step;   /* u_rate_max dt */
    dtn_real_t dpsi_step; /* psi_rate_max dt */
    bool primed;          /* false until a reset */
} dtn_allocation_state_t;

typedef struct {
    dtn_real_t speed_setpoint;   /* u_d, m/s */
    dtn_real_t heading_setpoint; /* psi_d, rad, (-pi, pi] */
    dtn_real_t du, dpsi;         /* zeta of (7.36) (relative to the operating point) */
    dtn_real_t tau_v;            /* virtual control demanded (7.33), m/s */
    dtn_real_t tau_achieved;     /* B_e^T zeta, m/s */
    dtn_real_t omega_e_planned;  /* (7.16) at (u_d, psi_d), rad/s */
    int32_t iterations;          /* active-set iterations used */
    bool max_iter_hit;           /* the solver stopped at max_iter (zeta feasible) */
    bool speed_limited;          /* du at a bound of its box */
    bool heading_limited;        /* dpsi at a bound of its box */
    bool infeasible;             /* |tau_achieved - tau_v| > 1e-6 (|tau_v| + 1): omega_e,d not reachable this step */
} dtn_allocation_output_t;

/* Defaults (Table 7.1 ship, the inner loops of speed_controller.h and
 * heading_controller.h, dt = 0.1 s):
 *   w_u = 1 per m/s, w_psi = 1 per rad: one m/s of speed change costs as much
 *     as 57 deg of heading change; with B_e = [cos, u sin] the min-norm split
 *     of an attainable tau_v is du : dpsi = cos : u sin (w = 1), so away from
 *     head seas heading takes the larger share (u = 7 m/s);
 *   zeta_d = 0 (thesis);
 *   u in [3, 12] m/s (3 m/s keeps steerage way in waves); psi_dev_max = 25 deg
 *     (Section 7.5.5);
 *   du_max = 1 m/s, dpsi_max = 10 deg: (7.16) is linear in u, and its
 *     second-order term in dpsi is k_w u dpsi^2 / 2 cos(.) = 2.0e-3 rad/s at
 *     10 deg, 7.5 m/s, 0.4353 rad/s;
 *   u_rate_max = 0.02 m/s^2 (= the speed controller's u_dot_max);
 *   psi_rate_max = 0.2 deg/s = 3.49e-3 rad/s (a 25 deg turn in 125 s,
 *     slow for the 0.03 rad/s heading reference model);
 *   max_iter = 10. */
void dtn_allocation_default_params(dtn_allocation_params_t *params);

dtn_status_t dtn_allocation_init(dtn_allocation_state_t *state, const dtn_allocation_params_t *params);

/* Sets the previous set-points (the rate limits start from them) and the
 * mission heading psi_ref. Call at activation with the set-points in force
 * then. Non-finite values: nothing changes. */
void dtn_allocation_reset(dtn_allocation_state_t *state, dtn_real_t u_d, dtn_real_t psi_d, dtn_real_t psi_ref);

/* One allocation with the desired encounter frequency omega_e_d, the
 * operating point (u, psi) and the sea state. Before the first reset the
 * previous set-points are taken as (u, psi), psi_ref = psi. Non-finite input:
 * state unchanged, *out repeats the last set-points (zeta = 0),
 * DTN_ERR_INPUT. u is clipped to [0, 2 u_max]. */
dtn_status_t dtn_allocation_step(dtn_allocation_state_t *state, const dtn_allocation_params_t *params,
                                 const dtn_sea_t *sea, dtn_real_t omega_e_d, dtn_real_t u, dtn_real_t psi,
                                 dtn_allocation_output_t *out);

/* The encounter frequencies (7.16) the absolute limits allow: u in
 * [u_min, u_max] and psi within psi_dev_max of psi_ref, exactly (the extreme
 * of cos(beta_w - psi) over the heading band is at an end or at a multiple
 * of pi inside it). For the limits of the extremum seeker's estimate. */
dtn_status_t dtn_allocation_reachable(const dtn_allocation_params_t *params, const dtn_sea_t *sea, dtn_real_t psi_ref,
                                      dtn_real_t *omega_e_min, dtn_real_t *omega_e_max);

#ifdef __cplusplus
}
#endif

#endif
