/* Detune firmware — the stages of one bridge cycle (private to src/bridge/).
 *
 * dtn_bridge_step() (bridge.c) runs them in this order, each in its own file:
 *   inputs.c      measure: validate the samples, select speed/heading/yaw-rate sources
 *   estimate.c    observe: roll amplitude, EKF, signal-based estimate, omega_e and omega_0
 *   supervise.c   MONITOR -> ACTIVE, and the return to the mission
 *   detuning.c    the detuning law, through one dispatch table (laws in detuning_*.c)
 *   inner_loops.c speed and heading loops, chosen by speed_law and heading_law
 *   output.c      command (with generalised force) and status
 * A stage reads what the stages before it wrote into the cycle record and
 * writes its own part; the bridge state carries only what outlives a cycle. */
#ifndef DETUNE_BRIDGE_CYCLE_H
#define DETUNE_BRIDGE_CYCLE_H

#include "../math/real_math.h"
#include "detune/bridge.h"

/* What one cycle knows, stage by stage. */
typedef struct {
    /* inputs.c */
    dtn_real_t t;                   /* bridge time, s */
    dtn_input_monitor_output_t mon; /* per channel: healthy, usable this cycle, fault bits */
    bool rejected;                  /* a sample was rejected this cycle */
    bool mru_ok;                    /* the roll (and the MRU's yaw rate) are measured */
    bool heading_ok;                /* heading from the gyro, or GNSS COG */
    bool yaw_rate_ok;               /* from the MRU, or differentiated heading */
    bool speed_ok;                  /* from the speed log, or GNSS SOG */
    dtn_real_t n_meas;              /* shaft speed as it is (tachometer, else the command in force), rev/s */
    dtn_real_t delta_meas;          /* rudder angle as it is (indicator, else the command in force), rad */
    /* estimate.c */
    dtn_real_t amplitude;         /* roll amplitude, rad */
    dtn_real_t u_meas;            /* measured speed, nominal until measured, m/s */
    dtn_real_t psi_meas;          /* measured heading, nominal until measured, rad */
    dtn_real_t omega_e;           /* encounter frequency the bridge believes, rad/s */
    dtn_sea_t sea;                /* the sea with the omega_0 in use */
    dtn_estimate_source_t source; /* FUSED resolved */
    dtn_ekf_output_t ekf_out;
    dtn_aranovskii_output_t ara_out;
    /* supervise.c */
    dtn_supervisor_output_t sup;
    dtn_real_t u_mission; /* the mission speed at t, m/s */
    /* detuning.c, then the return to the mission */
    dtn_real_t u_d;       /* speed set-point handed to the speed loop, m/s */
    dtn_real_t psi_d;     /* heading set-point handed to the heading loop, rad */
    dtn_real_t omega_e_d; /* encounter frequency asked for, rad/s */
    dtn_real_t cost;      /* the active law's cost (dtn_bridge_status_t.detuning_cost) */
    bool mpc_ran;         /* the MPC commands thrust and rudder this cycle */
    dtn_mpc_output_t mpc_out;
    /* inner_loops.c */
    dtn_real_t shaft;    /* shaft-speed set-point, rev/s */
    dtn_real_t rudder;   /* rudder set-point, rad */
    dtn_real_t thrust;   /* effective thrust demand, N */
    dtn_real_t speed_sp; /* speed set-point the status reports, m/s */
    dtn_real_t psi_sp;   /* heading set-point the status reports, rad */
    /* every stage */
    uint32_t alarms;
} dtn_bridge_cycle_t;

/* inputs.c */
dtn_real_t dtn_bridge_clock(dtn_bridge_state_t *state, int64_t utime_us);
void dtn_bridge_measure_inputs(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                               const dtn_bridge_inputs_t *inputs, dtn_bridge_cycle_t *cycle);

/* estimate.c */
dtn_sea_t dtn_bridge_known_sea(const dtn_bridge_params_t *params); /* omega_0, g, beta_w as set */
void dtn_bridge_estimate(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                         const dtn_bridge_inputs_t *inputs, dtn_bridge_cycle_t *cycle);

/* supervise.c */
dtn_real_t dtn_bridge_mission_speed(const dtn_bridge_params_t *params, dtn_real_t t);
void dtn_bridge_supervise(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle);
void dtn_bridge_return_to_mission(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                                  dtn_bridge_cycle_t *cycle);

/* detuning.c and the laws (detuning_*.c) */
void dtn_bridge_detune(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle);
void dtn_detuning_hold(const dtn_bridge_state_t *state, dtn_bridge_cycle_t *cycle);
void dtn_detuning_allocate(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle,
                           bool seeker_limited);
void dtn_detuning_ramp(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle);
void dtn_detuning_es(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle);
void dtn_detuning_lces_observe(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle);
void dtn_detuning_lces(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle);
void dtn_detuning_mpc(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle);
/* The MPC gives thrust and rudder back to the speed and heading loops (detuning_mpc.c). */
void dtn_bridge_hand_over_from_mpc(dtn_bridge_state_t *state, dtn_real_t u_d);

/* inner_loops.c */
void dtn_bridge_inner_loops(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle);

/* output.c */
void dtn_bridge_command_out(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle,
                            dtn_bridge_command_t *command);
void dtn_bridge_status_out(const dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                           const dtn_bridge_cycle_t *cycle, dtn_bridge_status_t *status);

/* bridge_start.c: the first cycle starts from where the ship is. */
void dtn_bridge_prime_from_measurements(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                                        const dtn_bridge_inputs_t *inputs, const dtn_input_monitor_output_t *mon);

#endif
