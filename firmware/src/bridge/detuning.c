/* Detune firmware — bridge stage 4: detune. The law of params->detuning,
 * through one dispatch table, turns the estimate into the set-points u_d,
 * psi_d (and omega_e,d) the inner loops follow.
 *
 * Priority, in ACTIVE mode (in MONITOR mode a law only runs its `monitor`):
 *   1. a law that watches its own inputs (the roll among them) runs, unless it
 *      yields to a return to the mission that has begun: the MPC holds itself
 *      when an input is missing (detuning_mpc.c);
 *   2. without a healthy MRU every other law is held (dtn_detuning_hold): the
 *      set-points stay where the law left them;
 *   3. once the return to the mission has begun, a law that yields to it no
 *      longer runs (the return, supervise.c, decides the set-points);
 *   4. otherwise the law's `active` step runs.
 * A law with no step in a mode leaves the mission set-points (u_d = the
 * mission speed, psi_d = the heading set-point in force). */
#include "bridge_cycle.h"

#include <stddef.h>

#include "detune/encounter.h"

/* How a law takes part in the priority above. */
typedef struct {
    bool monitors;           /* has a step in MONITOR mode (step_law with active = false) */
    bool watches_own_inputs; /* priority 1: runs without the MRU and holds itself */
    bool yields_to_return;   /* priority 3: stops once the return to the mission has begun */
} dtn_detuning_law_t;

/* The dispatch table: one row per dtn_detuning_kind_t, in its order, and the
 * law's steps in step_law(). Adding a law: one file (detuning_<law>.c with its
 * step functions, declared in bridge_cycle.h), one enumerator in bridge.h, one
 * row here and one case in step_law() (-Wswitch flags a law without one), e.g.
 *     [DTN_DETUNING_MY_LAW] = {false, false, false},
 *     case DTN_DETUNING_MY_LAW: if (active) { dtn_detuning_my_law(state, params, cycle); } break;
 * plus its module's init in bridge_init.c if it has state. */
static const dtn_detuning_law_t *law_of(dtn_detuning_kind_t kind)
{
    static const dtn_detuning_law_t detuning_laws[(size_t)DTN_DETUNING_MPC + 1u] = {
        [DTN_DETUNING_NONE] = {false, false, false}, [DTN_DETUNING_RAMP] = {true, false, false},
        [DTN_DETUNING_ES] = {false, false, false},   [DTN_DETUNING_ES_LCM] = {true, false, false},
        [DTN_DETUNING_MPC] = {false, true, true},
    };
    const size_t count = sizeof detuning_laws / sizeof detuning_laws[0];
    /* A kind init would refuse acts as NONE. */
    return ((size_t)kind < count) ? &detuning_laws[kind] : &detuning_laws[DTN_DETUNING_NONE];
}

/* The law's step in ACTIVE mode, or (active = false) in MONITOR mode. A switch,
 * not function pointers in the table: the worst-case stack of the Cortex-M7
 * build (firmware/arm/stack_report.py) is bounded through direct calls only. */
static void step_law(dtn_detuning_kind_t kind, bool active, dtn_bridge_state_t *state,
                     const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle)
{
    switch (kind) {
    case DTN_DETUNING_NONE:
        break;
    case DTN_DETUNING_RAMP: /* the same step in both modes */
        dtn_detuning_ramp(state, params, cycle);
        break;
    case DTN_DETUNING_ES:
        if (active) {
            dtn_detuning_es(state, params, cycle);
        }
        break;
    case DTN_DETUNING_ES_LCM:
        if (active) {
            dtn_detuning_lces(state, params, cycle);
        } else {
            dtn_detuning_lces_observe(state, params, cycle);
        }
        break;
    case DTN_DETUNING_MPC:
        if (active) {
            dtn_detuning_mpc(state, params, cycle);
        }
        break;
    }
}

/* Lost MRU: stop detuning where it is (speed and heading set-points held, the
 * law paused) until the roll is measured again; then it resumes from the same
 * point, so nothing jumps. Whatever the law: the set-points are the ones the
 * detuning stage last handed on. */
void dtn_detuning_hold(const dtn_bridge_state_t *state, dtn_bridge_cycle_t *cycle)
{
    cycle->alarms |= DTN_ALARM_DETUNING_HELD;
    cycle->u_d = state->law_speed_setpoint;
    cycle->omega_e_d = state->law_omega_e_desired;
}

/* Both seekers end in the allocation (7.39)-(7.40): omega_e,d -> (u_d, psi_d)
 * around the measured (u, psi). If it refuses its input the set-points are
 * left untouched. */
void dtn_detuning_allocate(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle,
                           bool seeker_limited)
{
    dtn_allocation_output_t alloc;
    if (dtn_allocation_step(&state->allocation, &params->allocation, &cycle->sea, cycle->omega_e_d, cycle->u_meas,
                            cycle->psi_meas, &alloc) != DTN_OK) {
        return;
    }
    cycle->u_d = alloc.speed_setpoint;
    cycle->psi_d = alloc.heading_setpoint;
    if (alloc.speed_limited || alloc.heading_limited || seeker_limited) {
        cycle->alarms |= DTN_ALARM_SETPOINT_LIMIT;
    }
}

void dtn_bridge_detune(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle)
{
    cycle->psi_d = state->heading_setpoint; /* the ramp does not turn; the allocation does */
    cycle->cost = DTN_R(0.0);
    cycle->u_d = cycle->u_mission;
    cycle->omega_e_d = dtn_encounter_frequency(&cycle->sea, cycle->u_d, cycle->psi_d);
    cycle->mpc_ran = false;
    const dtn_detuning_kind_t kind = params->detuning;
    const dtn_detuning_law_t *law = law_of(kind);
    if (!cycle->sup.active) {
        if (law->monitors) {
            step_law(kind, false, state, params, cycle);
        }
        return;
    }
    const bool returning = state->mission_return.phase != DTN_RETURN_WAITING;
    const bool law_runs = !(returning && law->yields_to_return);
    if (law->watches_own_inputs && law_runs) {
        step_law(kind, true, state, params, cycle);
    } else if (!cycle->mru_ok) {
        dtn_detuning_hold(state, cycle);
    } else if (law_runs) {
        step_law(kind, true, state, params, cycle);
    } else {
        /* priority 3: the return to the mission decides the set-points */
    }
}
