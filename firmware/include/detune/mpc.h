/* Detune firmware — nonlinear model predictive detuning (control/).
 *
 * Thesis Section 7.3. Each sample Ts the NMPC minimises (7.20)-(7.22),
 *     J = sum_{k=1..N} w1 c1 exp(-c2 (omega_e,k - 2 omega_phi)^2) + w2 c3 (omega_e,k - omega_e,0)^2
 *         + rho_tau sum dtau_k^2 + rho_delta sum ddelta_k^2 + rho_r sum r_k^2,
 * over the thrust and rudder moves, subject to the prediction model (surge
 * (7.1), Nomoto yaw (7.6), first-order thrust and rudder lags (7.53)-(7.54),
 * coupled to roll through omega_e (7.16)), the state bounds (7.25) on u and
 * psi - psi_mission, the input bounds (7.26) and the move bounds (7.27);
 * prediction horizon N, control horizon M (moves held after M). The small
 * penalties rho_* are not in the thesis: they make every QP strictly convex
 * and damp the course-unstable yaw (t_n < 0); the yaw rate is penalised
 * rather than bounded (half the QP rows).
 *
 * The solver is CasADi's sqpmethod with the qrqp QP solver on a single-
 * shooting formulation (2 M variables) with a generalised Gauss-Newton
 * Hessian (convex QPs, first derivatives only); real-time iterations: at
 * most DTN_MPC_MAX_ITER SQP iterations per solve, warm started from the
 * previous solution shifted by one sample. It is generated as
 * plain C at build time by tools/mpc_codegen.py (dtn_mpc_dims.h in the
 * build tree); N, M, Ts and the iteration count are generation-time
 * parameters (CMake cache variables DETUNE_MPC_N, _M, _TS, _MAX_ITER): init
 * checks that the runtime params ask for the compiled ones. All work memory
 * (iw, w) is in the state. The generated solver computes in double even in
 * the float build.
 *
 * The MPC drives the actuators directly, as in the thesis (Figures 7.3-7.4
 * show the thrust tau_1c and the rudder delta_r it commands): its outputs
 * are an effective-thrust set-point (the bridge inverts the propeller
 * (7.51), e.g. dtn_propeller_shaft_speed_for_thrust) and a rudder set-point,
 * held for Ts. It needs the measured speed, heading and yaw rate and the
 * actual thrust (from the shaft tachometer through (7.51)) and rudder angle
 * (rudder indicator), which are the initial state of the prediction.
 *
 * A solve is accepted when its result is finite and satisfies the bounds
 * and the model (defects) to feas_tol; otherwise the previous accepted plan
 * is used, shifted by the samples since it was computed (flag plan_stale),
 * and when that runs out (after M samples) the input in force is held
 * (flag no_plan).
 */
#ifndef DETUNE_MPC_H
#define DETUNE_MPC_H

#include "detune/encounter.h"
#include "detune/es.h"
#include "detune/ship_model.h"
#include "detune/types.h"
#include "dtn_mpc_dims.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    dtn_real_t dt;                   /* bridge step, s; sample_time / dt must be an integer */
    dtn_real_t sample_time;          /* Ts, s: must equal DTN_MPC_TS */
    int32_t horizon;                 /* N: must equal DTN_MPC_N */
    int32_t control_horizon;         /* M: must equal DTN_MPC_M */
    dtn_detuning_cost_params_t cost; /* w1, w2, c1, c2, c3, omega_phi of (7.20)-(7.22) */
    dtn_real_t rho_tau;              /* per MN^2 of thrust move */
    dtn_real_t rho_delta;            /* per rad^2 of rudder move */
    dtn_real_t rho_r;                /* per (rad/s)^2 of yaw rate */
    /* Prediction model: surge (7.1) with the ITTC line, Nomoto (7.6), lags */
    dtn_ship_model_t ship;           /* mass, ITTC line, Nomoto, shaft lag T_p,n of (7.53) */
    dtn_real_t resistance_factor;    /* the sea's resistance / the ship model's calm-water
                                        resistance at the same speed, > 0 (1: calm water) */
    dtn_real_t rudder_time_constant; /* t_delta of (7.54), s, > 0 */
    /* Constraints (7.25)-(7.27) */
    dtn_real_t u_min, u_max;     /* m/s */
    dtn_real_t psi_dev_max;      /* |psi - psi_mission|, rad, (0, pi) */
    dtn_real_t tau_min, tau_max; /* effective thrust, N */
    dtn_real_t delta_max;        /* rudder, rad */
    dtn_real_t dtau_max;         /* |thrust move| per sample, N */
    dtn_real_t ddelta_max;       /* |rudder move| per sample, rad */
    dtn_real_t feas_tol;         /* acceptance tolerance of a solve (scaled units), > 0 */
} dtn_mpc_params_t;

typedef struct {
    long long iw[DTN_MPC_SZ_IW];
    double w[DTN_MPC_SZ_W];
    double z[DTN_MPC_NW]; /* last accepted solution [v_0..v_{M-1}, x_1..x_N] (thrust in MN) */
    double lam_x[DTN_MPC_NW];
    double lam_g[DTN_MPC_NG];
    double p[DTN_MPC_NP]; /* parameter vector of the last solve */
    int32_t decimation;   /* Ts / dt */
    int32_t counter;      /* bridge steps until the next solve */
    int32_t plan_age;     /* samples since the accepted plan was computed */
    bool have_plan;
    dtn_real_t psi_mission; /* rad */
    dtn_real_t omega_e0;    /* nominal encounter frequency of J2 */
    dtn_real_t tau_cmd;     /* input in force: thrust (N) and rudder (rad) */
    dtn_real_t delta_cmd;
    dtn_real_t last_cost;
    dtn_real_t speed_predicted; /* the last solve's predictions, reported until the next one */
    dtn_real_t heading_predicted;
    dtn_real_t omega_e_final;
    int32_t solves, failures;
    bool primed;
} dtn_mpc_state_t;

typedef struct {
    dtn_real_t thrust_setpoint;   /* effective thrust tau_1c, N */
    dtn_real_t rudder_setpoint;   /* delta_r, rad */
    dtn_real_t speed_predicted;   /* u at the end of the sample of the last solve (for status: u_d), m/s */
    dtn_real_t heading_predicted; /* psi at the end of that sample (psi_d), rad */
    dtn_real_t omega_e_final;     /* omega_e at the end of its horizon, rad/s */
    dtn_real_t cost;              /* J of the accepted plan */
    dtn_real_t violation;         /* largest bound/constraint violation of the last solve (scaled) */
    int32_t violation_index;      /* where: move variable (< 2M) or constraint 2M + [u_1..u_N, psi_1..psi_N, dv] */
    int32_t plan_age;             /* samples since the plan in use was computed */
    bool solved;                  /* a solve ran in this step */
    bool solve_failed;            /* ... and was rejected */
    bool plan_stale;              /* the plan in use is an older one, shifted */
    bool no_plan;                 /* no plan left: the input in force is held */
} dtn_mpc_output_t;

/* Defaults: the Table 7.1 ship with the Section 7.5.2 shaft lag (T_p,n = 20 s,
 * dtn_ship_model_default) in calm water (resistance_factor = 1), rudder
 * servo t_delta = 5 s; cost: dtn_detuning_cost_default_params (w1 = w2 = 1,
 * c1 = 1, c2 = 312.5 s^2, c3 = 46 s^2, omega_phi = 0.3012 rad/s), rho_tau =
 * 0.01 per MN^2, rho_delta = 0.1 per rad^2, rho_r = 3000 per (rad/s)^2 (a turn
 * at 0.01 rad/s costs 0.3 per sample: without it successive real-time
 * iterations hop between the two symmetric headings of head seas);
 * constraints u in [3, 12] m/s, |psi - psi_mission| <= 30 deg (Figure 7.4
 * turns to 30 deg), thrust in [-1.5, 3.0] MN (what the
 * propeller gives between 0 and 2.5 rev/s at cruise speed), |delta| <= 35 deg,
 * moves per sample |dtau| <= 0.4 MN and |ddelta| <= 10 deg; feas_tol = 1e-3;
 * Ts, N, M = the compiled DTN_MPC_TS, DTN_MPC_N, DTN_MPC_M; dt = 0.1 s. */
void dtn_mpc_default_params(dtn_mpc_params_t *params);

dtn_status_t dtn_mpc_init(dtn_mpc_state_t *state, const dtn_mpc_params_t *params);

/* At activation: the mission heading (centre of the heading constraint),
 * the nominal omega_e,0 of (7.22), and the thrust and rudder in force. The
 * next step solves. Non-finite values: nothing changes. */
void dtn_mpc_reset(dtn_mpc_state_t *state, const dtn_mpc_params_t *params, dtn_real_t psi_mission, dtn_real_t omega_e0,
                   dtn_real_t thrust, dtn_real_t rudder);

/* One bridge step with the measured speed u, heading psi, yaw rate r,
 * actual effective thrust T (N) and rudder angle delta (rad). Solves every
 * Ts (the first step after a reset solves), holds the set-points between.
 * Non-finite input: no solve, the set-points held, DTN_ERR_INPUT. */
dtn_status_t dtn_mpc_step(dtn_mpc_state_t *state, const dtn_mpc_params_t *params, const dtn_sea_t *sea, dtn_real_t u,
                          dtn_real_t psi, dtn_real_t r, dtn_real_t thrust, dtn_real_t rudder, dtn_mpc_output_t *out);

#ifdef __cplusplus
}
#endif

#endif
