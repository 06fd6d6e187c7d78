/* Detune firmware — the bridge's params: defaults, the one time step, and the
 * sub-module params that follow from the others (dtn_bridge_derive_params). */
#include "detune/bridge.h"

#include <stddef.h>
#include <string.h>

#include "../math/real_math.h"
#include "detune/encounter.h"

dtn_speed_law_t dtn_bridge_default_speed_law(dtn_detuning_kind_t detuning)
{
    return (detuning == DTN_DETUNING_ES_LCM) ? DTN_SPEED_LAW_L1 : DTN_SPEED_LAW_FEEDBACK_LINEARISING;
}

void dtn_bridge_default_params(dtn_bridge_params_t *p)
{
    if (p == NULL) {
        return;
    }
    memset(p, 0, sizeof *p);
    p->detuning = DTN_DETUNING_RAMP;
    p->nominal_speed = DTN_R(7.44); /* Table 6.2 */
    p->nominal_heading = DTN_R(0.0);
    p->omega_0 = DTN_R(0.4684); /* Table 6.1 */
    p->wave_direction = DTN_PI; /* towards south: head seas at psi = 0 */
    p->gravity = DTN_R(9.81);
    /* sqrt(k44 / (J11 + MA44)) = sqrt(1.7533e9 / 1.63e10), Table 6.1 ship. */
    p->omega_phi = DTN_SQRT(DTN_R(1.7533e9) / DTN_R(1.63e10));
    dtn_ship_model_default(&p->ship);
    dtn_amplitude_detector_default_params(&p->amplitude);
    dtn_supervisor_default_params(&p->supervisor);
    dtn_ramp_default_params(&p->ramp);
    dtn_speed_controller_default_params(&p->speed);
    dtn_heading_controller_default_params(&p->heading);
    p->speed_law = DTN_SPEED_LAW_FEEDBACK_LINEARISING;
    p->heading_law = DTN_HEADING_LAW_PD;
    dtn_input_monitor_default_params(&p->inputs);
    p->command_mode = DTN_COMMAND_ACTUATORS;
    dtn_generalised_force_default_params(&p->generalised_force);
    dtn_actuator_monitor_default_params(&p->actuators);
    p->estimate_source = DTN_ESTIMATE_KNOWN;
    dtn_ekf_default_params(&p->ekf);
    p->ekf.wave_direction = p->wave_direction;
    dtn_aranovskii_default_params(&p->aranovskii);
    /* 5 %: the omega_0 accuracy the Chapter 8 case asks of the EKF. */
    p->fused_bound_ratio = DTN_R(0.05);
    p->aranovskii_min_amplitude = DTN_R(1.0) * DTN_R(0.017453292519943295);
    dtn_es_default_params(&p->es);
    p->es.cost.omega_phi = p->omega_phi;
    dtn_allocation_default_params(&p->allocation);
    dtn_lces_default_params(&p->lces);
    dtn_l1_speed_default_params(&p->l1_speed);
    dtn_l1_heading_default_params(&p->l1_heading);
    /* The bridge's L1 heading design, not the thesis' (the module's defaults, Figure 7.14):
     * with sensor noise (heading 0.1 deg, yaw rate 0.01 deg/s) the thesis' C(s) at ~3 rad/s
     * and Gamma = 100 ask the 2.3 deg/s gear for ~190 deg/s and the ship circles. A_m at
     * 0.05 rad/s (zeta 0.9), k = 250 (C(s) at ~0.3 rad/s) and Gamma = 0.3 keep the rudder
     * demand within the gear for 1/2-2 x the rudder effect and 3 x the noise
     * (tests/firmware/test_l1_adaptive.cpp); (7.74) does not hold for them (docs/chapter7.md). */
    p->l1_heading.a_m1 = -DTN_R(0.05) * DTN_R(0.05);
    p->l1_heading.a_m2 = -DTN_R(2.0) * DTN_R(0.9) * DTN_R(0.05);
    p->l1_heading.k = DTN_R(250.0);
    p->l1_heading.gamma = DTN_R(0.3);
    dtn_mpc_default_params(&p->mpc);
    p->mpc.cost.omega_phi = p->omega_phi;
    dtn_mission_return_default_params(&p->mission_return);
    p->mission_return.omega_phi = p->omega_phi;
    /* The steering gear's own limit (2.3 deg/s, Section 7.5.3's rudder): a
     * set-point faster than the gear only stores a jump in it. */
    p->rudder_rate_max = DTN_R(2.3) * DTN_R(0.017453292519943295);
    p->gnss_heading_min_sog = DTN_R(1.0);
    dtn_bridge_set_dt(p, DTN_R(0.1));
}

void dtn_bridge_set_dt(dtn_bridge_params_t *p, dtn_real_t dt)
{
    if (p == NULL) {
        return;
    }
    p->dt = dt;
    p->amplitude.dt = dt;
    p->ramp.dt = dt;
    p->speed.dt = dt;
    p->heading.dt = dt;
    p->ekf.dt = dt;
    p->aranovskii.dt = dt;
    p->es.dt = dt;
    p->allocation.dt = dt;
    p->lces.detector.dt = dt;
    p->lces.es.dt = dt;
    p->l1_speed.dt = dt;
    p->l1_heading.dt = dt;
    p->mpc.dt = dt;
    p->mission_return.dt = dt;
    p->generalised_force.dt = dt;
    p->actuators.dt = dt;
}

void dtn_bridge_derive_params(dtn_bridge_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->es.cost.omega_phi = p->omega_phi;
    p->mpc.cost.omega_phi = p->omega_phi;
    p->mission_return.omega_phi = p->omega_phi;
    const dtn_sea_t sea = {p->omega_0, p->gravity, p->wave_direction};
    dtn_real_t lo = DTN_R(0.0);
    dtn_real_t hi = DTN_R(0.0);
    if (dtn_allocation_reachable(&p->allocation, &sea, p->nominal_heading, &lo, &hi) == DTN_OK) {
        p->es.theta_min = lo;
        p->es.theta_max = hi;
        p->lces.es.theta_min = lo;
        p->lces.es.theta_max = hi;
    }
    /* The seeker treats the speed loop as static: its bandwidth sqrt(k_up / T_p,n)
     * (the shaft lag with damping >= 0.5) must reach the seeker's inner bandwidth. */
    const dtn_real_t t_pn = p->ship.shaft_time_constant;
    dtn_real_t k_up_min = p->es.inner_bandwidth * p->es.inner_bandwidth * t_pn;
    if (t_pn > DTN_R(0.0) && k_up_min * t_pn > DTN_R(1.0)) {
        /* Not above the speed controller's damping bound k_up T_p,n <= 1 (rounding at
         * equality included); if that is too slow, init refuses the pair. */
        k_up_min = DTN_R(1.0) / t_pn;
    }
    if (p->detuning == DTN_DETUNING_ES && p->speed.k_up < k_up_min) {
        p->speed.k_up = k_up_min;
    }
    /* One ship model, assigned whole to every module that needs the ship, and one set of
     * actuator limits for every module that has a copy: the heading loop's rudder stop, the
     * bridge's rudder rate (the gear's), the MPC's servo time constant and the ship's shaft lag. */
    p->speed.ship = p->ship;
    p->l1_speed.ship = p->ship;
    p->mpc.ship = p->ship;
    p->heading.ship = p->ship;
    p->ekf.ship = p->ship;
    p->l1_heading.delta_max = p->heading.delta_max;
    p->l1_heading.delta_rate_max = p->rudder_rate_max;
    /* The L1 heading law's rudder effect omega = |k_n/t_n| (7.65) (the bridge turns the rudder
     * round for it where k_n/t_n < 0, see rudder_sign() in inner_loops.c): known to a factor of 4 either
     * way from the Nomoto model, and started at its lower bound (the cautious guess: more
     * rudder than needed, not less). Bounded away from 0: at omegah = 0 the filter D(s)
     * integrates with no feedback through the rudder, and noise alone winds it up. */
    const dtn_real_t rudder_effect = DTN_FABS(dtn_ship_model_rudder_effect(&p->ship));
    if (rudder_effect > DTN_R(0.0)) {
        p->l1_heading.omega_min = DTN_R(0.25) * rudder_effect;
        p->l1_heading.omega_max = DTN_R(4.0) * rudder_effect;
        p->l1_heading.omega0 = p->l1_heading.omega_min;
    }
    p->actuators.rudder_angle_max = p->heading.delta_max;
    p->actuators.rudder_rate_max = p->rudder_rate_max;
    p->actuators.rudder_time_constant = p->mpc.rudder_time_constant;
    p->actuators.shaft_time_constant = p->ship.shaft_time_constant;
}
