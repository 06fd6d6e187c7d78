/* Detune firmware — the composed bridge cycle.
 *
 * `dtn_bridge_step()` is the only entry point the outside world (the LCM
 * adapter in sil/, a unit test, `detune replay`) calls. It takes the latest
 * sensor samples, one struct per ship sensor, and returns the actuator command
 * and a status record. Inside it runs, in this order:
 *   validate -> observe (roll amplitude, encounter frequency) -> supervise
 *   (MONITOR -> ACTIVE) -> detune (desired encounter frequency -> u_d, psi_d)
 *   -> speed and heading control -> shaft-speed and rudder set-points.
 * All angles in rad, speeds in m/s, shaft speed in rev/s, times in s (the
 * samples carry their own utime in microseconds).
 */
#ifndef DETUNE_BRIDGE_H
#define DETUNE_BRIDGE_H

#include "detune/types.h"
#include "detune/samples.h"
#include "detune/input_monitor.h"
#include "detune/rate_limiter.h"
#include "detune/amplitude_detector.h"
#include "detune/ramp.h"
#include "detune/ship_model.h"
#include "detune/speed_controller.h"
#include "detune/heading_controller.h"
#include "detune/supervisor.h"
#include "detune/ekf.h"
#include "detune/aranovskii.h"
#include "detune/es.h"
#include "detune/allocation.h"
#include "detune/lces.h"
#include "detune/l1_heading.h"
#include "detune/l1_speed.h"
#include "detune/generalised_force.h"
#include "detune/actuator_monitor.h"
#include "detune/mpc.h"
#include "detune/mission_return.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Where the bridge takes omega_e and omega_0 from (the detuning laws use it). */
typedef enum {
    DTN_ESTIMATE_KNOWN = 0,      /* omega_0 a parameter, omega_e from (7.16) with measured u, psi */
    DTN_ESTIMATE_EKF = 1,        /* Chapter 8: omega_0 and omega_e from the EKF */
    DTN_ESTIMATE_ARANOVSKII = 2, /* Chapter 9: omega_e from the roll signal, omega_0 from (7.16) inverted */
    DTN_ESTIMATE_FUSED = 3       /* the EKF once its omega_0 bound is tight, the signal-based one before */
} dtn_estimate_source_t;

/* ---- outputs ------------------------------------------------------------- */

typedef enum {
    DTN_MODE_MONITOR = 0, /* nominal speed and heading, watching the roll */
    DTN_MODE_ACTIVE = 1   /* a detuning law drives u_d / psi_d */
} dtn_mode_t;

/* Alarm bits in dtn_bridge_status_t.alarms. */
enum {
    DTN_ALARM_PARAMETRIC_ROLL = 1u << 0,       /* roll amplitude above the activation level */
    DTN_ALARM_NO_MRU = 1u << 1,                /* no valid roll measurement yet / rejected */
    DTN_ALARM_NO_SPEED = 1u << 2,              /* no valid speed-log sample yet / rejected */
    DTN_ALARM_NO_HEADING = 1u << 3,            /* no valid gyro sample yet / rejected */
    DTN_ALARM_INPUT_REJECTED = 1u << 4,        /* a sample this cycle was not finite and was ignored */
    DTN_ALARM_SETPOINT_LIMIT = 1u << 5,        /* a set-point is held at its limit */
    DTN_ALARM_NO_DETUNING_AUTHORITY = 1u << 6, /* heading makes speed ineffective on omega_e */
    /* Channel faults (stale, frozen, missing; see input_monitor.h). */
    DTN_ALARM_MRU_FAULT = 1u << 7,      /* detuning held, yaw rate from the gyro */
    DTN_ALARM_GYRO_FAULT = 1u << 8,     /* heading from GNSS COG if possible */
    DTN_ALARM_SPEEDLOG_FAULT = 1u << 9, /* speed from GNSS SOG if possible */
    DTN_ALARM_GNSS_FAULT = 1u << 10,
    DTN_ALARM_SHAFT_FAULT = 1u << 11,       /* tachometer lost, or the shaft not following its command */
    DTN_ALARM_RUDDER_FAULT = 1u << 12,      /* indicator lost, or the rudder not following its command */
    DTN_ALARM_SPEED_FROM_GNSS = 1u << 13,   /* speed controller runs on SOG */
    DTN_ALARM_HEADING_FROM_GNSS = 1u << 14, /* heading controller runs on COG */
    DTN_ALARM_DETUNING_HELD = 1u << 15,     /* an active detuning law is paused (no roll measurement) */
    DTN_ALARM_MPC_NO_FRESH_PLAN = 1u << 16, /* mpc: the last solve was rejected; an older plan (or the
                                               input in force) is used */
    /* 1u << 17 is not the firmware's: the SIL's bridge node raises PLANT_SILENT there when
       nothing comes from the plant (sil/nodes/status_alarms.hpp, docs/faults.md). */
    DTN_ALARM_RETURNING = 1u << 18 /* information: the set-points are returning to the mission
                                      (mission_return.h) */
};

/* What the command asks of the ship: actuator set-points, or (Section 3.2.1,
 * (3.15)) a surge force and a yaw moment directly. */
typedef enum { DTN_COMMAND_ACTUATORS = 0, DTN_COMMAND_GENERALISED_FORCE = 1 } dtn_command_mode_t;

typedef struct {
    dtn_real_t shaft_speed_setpoint;  /* rev/s */
    dtn_real_t rudder_angle_setpoint; /* rad */
    dtn_mode_t mode;
    dtn_command_mode_t command_mode;
    dtn_real_t surge_force; /* N (generalised-force mode), else 0 */
    dtn_real_t yaw_moment;  /* N m (generalised-force mode), else 0 */
} dtn_bridge_command_t;

typedef struct {
    dtn_mode_t mode;
    uint32_t alarms;
    dtn_real_t roll_amplitude;                 /* rad, from the limit-cycle amplitude detector */
    dtn_real_t omega_e_estimate;               /* rad/s, encounter frequency the bridge believes */
    dtn_real_t omega_e_desired;                /* rad/s, what the detuning law asks for */
    dtn_real_t omega_0;                        /* rad/s, modal wave frequency used */
    dtn_real_t freq_ratio_estimate;            /* omega_e_estimate / omega_phi */
    dtn_real_t speed_setpoint;                 /* u_d, m/s */
    dtn_real_t heading_setpoint;               /* psi_d, rad (reference-model output) */
    dtn_real_t thrust_demand;                  /* N, effective thrust asked for: the speed loop's, or the surge force
                                                  of (3.15) in generalised-force mode */
    dtn_real_t activation_time;                /* s since the bridge started; negative if not active */
    dtn_real_t detuning_cost;                  /* the active law's cost: J of (7.29) at the estimated omega_e (es),
                                                  J of (7.20) of the last plan (mpc), the detected roll amplitude
                                                  in rad (es_lcm); 0 otherwise */
    dtn_estimate_source_t estimate_source;     /* the source used this cycle (FUSED resolved) */
    dtn_real_t omega_e_ekf, omega_e_ekf_bound; /* EKF estimate and its (8.25) half-width, rad/s */
    dtn_real_t omega_0_ekf, omega_0_ekf_bound;
    dtn_real_t omega_e_aranovskii;               /* signal-based estimate, rad/s */
    bool aranovskii_parametric;                  /* it assumed roll at omega_e / 2 */
    uint32_t input_faults[DTN_INPUT_COUNT];      /* current fault bits per channel (dtn_fault_kind_t) */
    uint32_t input_fault_count[DTN_INPUT_COUNT]; /* fault onsets so far per channel */
} dtn_bridge_status_t;

/* ---- params and state ---------------------------------------------------- */

typedef enum {
    DTN_DETUNING_NONE = 0,   /* monitor only: never change speed or heading */
    DTN_DETUNING_RAMP = 1,   /* Chapter 6 ramp (6.10)-(6.12) */
    DTN_DETUNING_ES = 2,     /* Section 7.4: extremum seeking on (7.29) + control allocation (7.39)-(7.40) */
    DTN_DETUNING_ES_LCM = 3, /* Section 7.5: limit-cycle ES (roll amplitude) + allocation + L1 speed/heading */
    DTN_DETUNING_MPC = 4     /* Section 7.3: nonlinear MPC on thrust and rudder (7.20)-(7.27) */
} dtn_detuning_kind_t;

/* The inner loops that turn u_d and psi_d into shaft speed and rudder angle, each chosen on
 * its own, whatever the detuning law (the MPC, which commands thrust and rudder itself,
 * bypasses both while it runs). */
typedef enum {
    DTN_SPEED_LAW_FEEDBACK_LINEARISING = 0, /* speed_controller.h, (7.41)-(7.42) */
    DTN_SPEED_LAW_L1 = 1                    /* l1_speed.h, the L1 adaptive speed law of Section 7.5.2 */
} dtn_speed_law_t;

typedef enum {
    DTN_HEADING_LAW_PD = 0, /* heading_controller.h, the PD (7.43) behind a reference model */
    DTN_HEADING_LAW_L1 = 1  /* l1_heading.h, the L1 adaptive heading law (7.65)-(7.74) */
} dtn_heading_law_t;

typedef struct {
    dtn_real_t dt; /* bridge cycle period, s (fixed) */
    dtn_detuning_kind_t detuning;
    /* Nominal mission. */
    dtn_real_t nominal_speed;   /* u_0, m/s */
    dtn_real_t nominal_heading; /* psi_0, rad */
    /* A planned change of the mission speed (Chapter 9's speed cases): from
     * nominal_speed to nominal_speed + mission_speed_change, linearly over
     * [mission_change_start, + mission_change_duration] (s of bridge time). */
    dtn_real_t mission_speed_change;    /* m/s, 0 = none */
    dtn_real_t mission_change_start;    /* s, >= 0 */
    dtn_real_t mission_change_duration; /* s, >= 0 (0 = a step) */
    /* Known sea state (Chapter 6: omega_0, k_w and the wave direction known). */
    dtn_real_t omega_0;        /* modal wave frequency, rad/s */
    dtn_real_t wave_direction; /* beta_w: direction the waves travel towards, rad (NED) */
    dtn_real_t gravity;        /* m/s^2, for k_w = omega_0^2 / g (7.13) */
    dtn_real_t omega_phi;      /* natural roll frequency the bridge assumes, rad/s */
    /* The bridge's one model of its ship (ship_model.h): dtn_bridge_derive_params assigns it
     * whole to speed, l1_speed, mpc, heading and ekf; init refuses a module copy that differs. */
    dtn_ship_model_t ship;
    /* Building blocks. */
    dtn_amplitude_detector_params_t amplitude;
    dtn_supervisor_params_t supervisor;
    dtn_ramp_params_t ramp;
    dtn_speed_controller_params_t speed;
    dtn_heading_controller_params_t heading;
    dtn_input_monitor_params_t inputs;
    dtn_command_mode_t command_mode;
    dtn_generalised_force_params_t generalised_force;
    dtn_actuator_monitor_params_t actuators;
    dtn_estimate_source_t estimate_source;
    dtn_ekf_params_t ekf;
    dtn_aranovskii_params_t aranovskii;
    dtn_real_t fused_bound_ratio; /* FUSED uses the EKF once its omega_0 bound < this x omega_0 */
    bool ekf_always;              /* step the EKF every cycle, not only when the estimate source uses it (it is
                                     most of a cycle's cost); otherwise the status repeats its last output */
    dtn_es_params_t es;           /* with DTN_DETUNING_ES its cost's omega_phi must be the bridge's omega_phi */
    dtn_allocation_params_t allocation;
    dtn_lces_params_t lces;
    dtn_l1_speed_params_t l1_speed;
    dtn_l1_heading_params_t l1_heading;
    dtn_mpc_params_t mpc; /* with DTN_DETUNING_MPC its cost's omega_phi must be the bridge's omega_phi */
    dtn_mission_return_params_t mission_return; /* its omega_phi must be the bridge's omega_phi */
    dtn_speed_law_t speed_law;                  /* default FEEDBACK_LINEARISING; Section 7.5 pairs es_lcm with L1
                                                   (dtn_bridge_default_speed_law) */
    dtn_heading_law_t heading_law;              /* default PD. The L1 law is off by default: with the SIL's sensor
                                                   noise its rudder demand saturates the 2.3 deg/s gear and the ship
                                                   circles (docs/chapter7.md "Not done yet"); the scenario key
                                                   bridge.heading_law = "l1" turns it on. */
    dtn_real_t aranovskii_min_amplitude;        /* rad: below it the roll carries no frequency worth
                                                   trusting and omega_0 is held (see bridge.c) */
    dtn_real_t rudder_rate_max;                 /* rate limit of the rudder set-point, rad/s (no jumps) */
    dtn_real_t gnss_heading_min_sog;            /* COG replaces a lost heading only above this SOG, m/s */
} dtn_bridge_params_t;

/* Which parameter (or group) dtn_bridge_init refused, so that the caller can name
 * what it set it from. A sub-module's own check is reported as its group: the
 * sub-module says only its status. */
typedef enum {
    DTN_BRIDGE_PARAM_NONE = 0,            /* init accepted the params */
    DTN_BRIDGE_PARAM_DT,                  /* dt, or a sub-module dt not the bridge's */
    DTN_BRIDGE_PARAM_MISSION,             /* mission_speed_change, _change_start, _change_duration */
    DTN_BRIDGE_PARAM_NOMINAL,             /* nominal_speed, nominal_heading not finite */
    DTN_BRIDGE_PARAM_SEA,                 /* omega_0, wave_direction, gravity */
    DTN_BRIDGE_PARAM_OMEGA_PHI,           /* omega_phi */
    DTN_BRIDGE_PARAM_ESTIMATE_SOURCE,     /* estimate_source, fused_bound_ratio, aranovskii_min_amplitude */
    DTN_BRIDGE_PARAM_COMMAND_MODE,        /* command_mode */
    DTN_BRIDGE_PARAM_DETUNING,            /* detuning kind */
    DTN_BRIDGE_PARAM_AMPLITUDE,           /* sub-module params: amplitude */
    DTN_BRIDGE_PARAM_SUPERVISOR,          /* supervisor */
    DTN_BRIDGE_PARAM_RAMP,                /* ramp */
    DTN_BRIDGE_PARAM_SPEED,               /* speed (its shaft rate limit included) */
    DTN_BRIDGE_PARAM_HEADING,             /* heading */
    DTN_BRIDGE_PARAM_INPUTS,              /* inputs */
    DTN_BRIDGE_PARAM_EKF,                 /* ekf */
    DTN_BRIDGE_PARAM_GENERALISED_FORCE,   /* generalised_force */
    DTN_BRIDGE_PARAM_ACTUATORS,           /* actuators */
    DTN_BRIDGE_PARAM_ARANOVSKII,          /* aranovskii */
    DTN_BRIDGE_PARAM_ES,                  /* es */
    DTN_BRIDGE_PARAM_ALLOCATION,          /* allocation */
    DTN_BRIDGE_PARAM_LCES,                /* lces */
    DTN_BRIDGE_PARAM_L1_SPEED,            /* l1_speed */
    DTN_BRIDGE_PARAM_L1_HEADING,          /* l1_heading */
    DTN_BRIDGE_PARAM_MPC,                 /* mpc */
    DTN_BRIDGE_PARAM_MISSION_RETURN,      /* mission_return */
    DTN_BRIDGE_PARAM_RUDDER_RATE,         /* rudder_rate_max */
    DTN_BRIDGE_PARAM_GNSS_HEADING_SOG,    /* gnss_heading_min_sog */
    DTN_BRIDGE_PARAM_SPEED_RANGE,         /* nominal_speed (+ mission_speed_change) outside speed.u_d_min..u_d_max */
    DTN_BRIDGE_PARAM_DETECTOR_CORNERS,    /* amplitude.omega_h, omega_l not below omega_phi */
    DTN_BRIDGE_PARAM_ES_TIME_SCALE,       /* speed loop slower than es.inner_bandwidth */
    DTN_BRIDGE_PARAM_OBJECTIVE_OMEGA_PHI, /* es/mpc cost or mission_return omega_phi not the bridge's */
    DTN_BRIDGE_PARAM_RAMP_GEOMETRY,       /* ramp at |cos(wave_direction - nominal_heading)| < ramp.min_abs_cos */
    DTN_BRIDGE_PARAM_RAMP_RATE,           /* ramp.eps needs more than 1.05 x speed.u_dot_max */
    DTN_BRIDGE_PARAM_INNER_LOOPS,         /* speed_law, heading_law not one of their kinds */
    DTN_BRIDGE_PARAM_SHIP,                /* ship, or a module's copy of it not the bridge's */
    DTN_BRIDGE_PARAM_COUNT
} dtn_bridge_param_t;

/* The field path of a refused parameter ("speed", "ramp.eps", ...), "?" if out of range. */
const char *dtn_bridge_param_name(dtn_bridge_param_t param);

typedef struct {
    int64_t cycles;
    int64_t start_utime_us;
    bool started;
    dtn_real_t measured_speed;    /* last accepted speed-log value, m/s */
    dtn_real_t measured_heading;  /* last accepted heading, rad */
    dtn_real_t measured_yaw_rate; /* last accepted yaw rate, rad/s */
    dtn_real_t measured_roll;     /* last accepted roll, rad */
    dtn_amplitude_detector_state_t amplitude;
    dtn_supervisor_state_t supervisor;
    dtn_ramp_state_t ramp;
    dtn_speed_controller_state_t speed;     /* paired with params->speed */
    dtn_heading_controller_state_t heading; /* paired with params->heading */
    dtn_bridge_command_t last_command;
    /* Added after the first version of this header (fields above unchanged). */
    dtn_real_t time_s;                /* bridge clock, s since the first cycle (never decreases) */
    bool have_roll;                   /* a finite roll has been accepted */
    bool have_yaw_rate;               /* a finite yaw rate has been accepted */
    bool have_heading;                /* a finite heading has been accepted */
    bool have_speed;                  /* a finite speed has been accepted */
    dtn_real_t nominal_shaft_speed;   /* steady-state n at the nominal speed, rev/s */
    dtn_real_t nominal_thrust;        /* the effective thrust that holds the nominal speed, N */
    dtn_input_monitor_state_t inputs; /* paired with params->inputs */
    dtn_rate_limiter_state_t rudder_limiter;
    dtn_rate_limiter_state_t shaft_limiter; /* speed.n_dot_max on the shaft set-point, whatever the law */
    int64_t last_heading_utime;             /* of the heading used for the gyro yaw-rate fallback */
    dtn_real_t last_heading_sample;         /* rad */
    bool have_heading_sample;
    dtn_real_t last_thrust; /* thrust demand of the last cycle, N */
    dtn_ekf_state_t ekf;
    dtn_aranovskii_state_t aranovskii;
    dtn_real_t omega_0_used; /* last usable omega_0 of the selected source, rad/s */
    dtn_es_state_t es;
    dtn_allocation_state_t allocation;
    dtn_lces_state_t lces;
    dtn_generalised_force_state_t generalised_force;
    dtn_actuator_monitor_state_t actuators;
    dtn_l1_speed_state_t l1_speed;
    dtn_l1_heading_state_t l1_heading;
    dtn_real_t heading_setpoint;    /* psi_d in force (the allocation turns the ship), rad */
    dtn_real_t law_speed_setpoint;  /* u_d the detuning stage last handed the speed loop, m/s */
    dtn_real_t law_omega_e_desired; /* omega_e,d it last asked for, rad/s */
    dtn_mpc_state_t mpc;            /* only with DTN_DETUNING_MPC (solver work memory, ~49 KB) */
    bool mpc_in_control;            /* the MPC drove thrust and rudder last cycle */
    dtn_mission_return_state_t mission_return;
    dtn_bridge_param_t refused; /* set by dtn_bridge_init: what it refused, or NONE */
} dtn_bridge_state_t;

/* Defaults: the Table 7.1 ship, head seas, Chapter 6 ramp, 10 Hz.
 *   dt = 0.1 s; detuning RAMP; u_0 = 7.44 m/s, psi_0 = 0 (north);
 *   omega_0 = 0.4684 rad/s (Table 6.1); beta_w = pi (waves travel south:
 *   head seas at psi_0 = 0); g = 9.81 m/s^2;
 *   omega_phi = sqrt(k44 / m44) with the Table 6.1 ship: k44 = 1.7533e9,
 *   m44 = J11 + MA44 = 1.41e10 + 2.20e9 = 1.63e10 -> 0.328 rad/s;
 *   sub-modules: their dtn_xxx_default_params (see each header), except the
 *   L1 heading law's A_m (0.05 rad/s, zeta 0.9), k_hd = 250 and Gamma_hd = 0.3:
 *   the bridge's design for sensor noise (bridge.c; the thesis' values are
 *   dtn_l1_heading_default_params'). */
void dtn_bridge_default_params(dtn_bridge_params_t *params);

/* The speed loop the thesis pairs with a detuning law: the L1 adaptive law with the
 * limit-cycle seeker (Section 7.5), the feedback-linearising controller with every other. */
dtn_speed_law_t dtn_bridge_default_speed_law(dtn_detuning_kind_t detuning);

/* Sets dt in the bridge params and in every sub-module's params. */
void dtn_bridge_set_dt(dtn_bridge_params_t *params, dtn_real_t dt);

/* Fills the sub-module params that follow from the others; call it after
 * setting omega_phi, the sea (omega_0, wave_direction, gravity), the nominal
 * heading, the allocation's limits and the detuning law:
 *   - the ES objective (7.29), the MPC objective (7.20) and the mission return
 *     take the bridge's omega_phi;
 *   - both seekers keep omega_e,d within what the allocation can reach (its
 *     speed limits and heading band, at the prior sea state);
 *   - with ES, the speed loop gets at least the bandwidth the seeker's time-
 *     scale check asks: sqrt(k_up / T_p,n) >= es.inner_bandwidth;
 *   - the copies of the ship model and the actuator limits take the one
 *     value: the MPC's Nomoto model is the heading loop's; the L1 heading
 *     law's and the actuator monitor's rudder stop is heading.delta_max, their
 *     rudder rate the bridge's rudder_rate_max; the monitor's servo time
 *     constant is the MPC's, its shaft lag the speed loop's;
 *   - the L1 heading law's rudder-effect bounds are [1/4, 4] x |k_n/t_n| of
 *     the Nomoto model, its initial estimate the lower bound (the bridge turns
 *     its rudder round where k_n/t_n < 0). */
void dtn_bridge_derive_params(dtn_bridge_params_t *params);

/* Checks every sub-module's params (all share params->dt: a different
 * sub-module dt gives DTN_ERR_DT) and resets state. Also rejects
 *   DTN_ERR_RANGE       a bad detuning kind; omega_0, g or omega_phi <= 0;
 *                       nominal speed outside the speed controller's limits;
 *                       the active objective's (or the mission return's)
 *                       omega_phi not the bridge's;
 *   DTN_ERR_TIME_SCALE  amplitude-detector corners not below omega_phi, or a
 *                       ramp that needs more than 1.05 x the speed set-point
 *                       rate limit;
 *   DTN_ERR_GEOMETRY    ramp detuning at a nominal heading where speed has no
 *                       authority on omega_e (near beam seas).
 * Sets state->refused (also when it refuses) to the parameter or group it
 * refused, DTN_BRIDGE_PARAM_NONE when it accepts; on a refusal the rest of
 * state is unspecified. */
dtn_status_t dtn_bridge_init(dtn_bridge_state_t *state, const dtn_bridge_params_t *params);

/* One bridge cycle. Always fills `command` and `status` with finite values;
 * returns DTN_ERR_INPUT when a sample was rejected this cycle (the command is
 * still valid: rejected samples are ignored and the last accepted value held).
 *
 * Inputs used: mru.roll, mru.yaw_rate, gyro.heading, speedlog.speed, each
 * whenever its sample is `valid` (the adapter passes the latest sample).
 * A non-finite value is ignored: the last accepted value is held and
 * DTN_ALARM_INPUT_REJECTED plus the sensor's NO_* alarm are raised for the
 * cycle. Finite values are made safe: heading wrapped to (-pi, pi], speed,
 * yaw rate and roll clipped to the controllers' +-u_abs_max, +-yaw_rate_max
 * and the detector's +-input_max.
 * Until a value has been accepted the sensor's NO_* alarm stays on and:
 *   no speed   -> shaft set-point = nominal_shaft_speed (the steady state of
 *                 the nominal speed, the speed controller's inversion with u' = 0);
 *   no heading or yaw rate -> rudder set-point 0;
 *   no roll    -> amplitude 0 (no roll activation; time activation still runs);
 * and omega_e_estimate uses the nominal speed/heading in place of the missing one.
 * The bridge clock is utime_us minus the utime_us of the first cycle; a
 * cycle whose time goes backwards keeps the previous time. */
dtn_status_t dtn_bridge_step(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                             const dtn_bridge_inputs_t *inputs, dtn_bridge_command_t *command,
                             dtn_bridge_status_t *status);

#ifdef __cplusplus
}
#endif

#endif
