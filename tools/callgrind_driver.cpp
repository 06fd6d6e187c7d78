// Driver for tools/callgrind_bridge.sh (built by CMake: tests/bench/CMakeLists.txt).
//   callgrind_driver es|lces|mpc|all [STEPS]: each Chapter 7 detuning module in
//     closed loop with the 3-DOF ship of tests/firmware/ship3dof.hpp, so that
//     callgrind can count the instructions of each module's step function on
//     representative inputs (activation, transients, steady state). Prints the
//     number of calls of each step function (the script divides by it).
//   callgrind_driver bridge LAW CYCLES: the whole bridge cycle, dtn_bridge_step(),
//     with detuning law LAW (bridge.detuning names) in the closed loop of
//     tests/embedded/closed_loop.hpp (reduced ship, sensors, lockstep), on the
//     scenario of that law (law_scenario below). The measured stretch is CYCLES
//     consecutive cycles from the first cycle in which the law is active (for
//     none: from the first cycle with the parametric-roll alarm, where a law would
//     have started); callgrind's instrumentation is on only in the stretch, and
//     one dump is written after each cycle in it (run with --instr-atstart=no
//     --toggle-collect=dtn_bridge_step: each dump is one call, inclusive).
//     Exit status 3: LAW is not in this build of the bridge.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else  // valgrind's headers absent: the client requests are no-ops (the counts need valgrind anyway)
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#define CALLGRIND_DUMP_STATS
#endif

#include "detune/amplitude_detector.h"
#include "detune/allocation.h"
#include "detune/es.h"
#include "detune/heading_controller.h"
#include "detune/l1_heading.h"
#include "detune/l1_speed.h"
#include "detune/lces.h"
#include "detune/mpc.h"
#include "detune/speed_controller.h"
#include "closed_loop.hpp"
#include "ship3dof.hpp"

using ship3::kDeg;

static long calls_es = 0, calls_alloc = 0, calls_lces = 0, calls_l1s = 0, calls_l1h = 0, calls_mpc = 0, solves_mpc = 0,
            calls_fl = 0, calls_pd = 0;

static void es_loop(int steps) {
    ship3::Ship sh;
    sh.x[0] = 7.5;
    sh.x[1] = sh.steady_shaft(7.5);
    sh.yaw_disturbance = [](double t) { return 2e-5 * std::sin(0.1 * t); };
    const dtn_sea_t sea{sh.P.omega0, sh.P.g, sh.P.beta};
    dtn_es_params_t ep;
    dtn_es_default_params(&ep);
    dtn_allocation_params_t ap;
    dtn_allocation_default_params(&ap);
    dtn_allocation_state_t al;
    dtn_allocation_init(&al, &ap);
    dtn_allocation_reachable(&ap, &sea, 0.0, &ep.theta_min, &ep.theta_max);
    dtn_es_state_t es;
    dtn_es_init(&es, &ep);
    dtn_speed_controller_params_t sp;
    dtn_speed_controller_default_params(&sp);
    sp.k_up = 0.05;
    dtn_speed_controller_state_t sc;
    dtn_speed_controller_init(&sc, &sp);
    dtn_speed_controller_reset(&sc, 7.5, sh.x[1]);
    dtn_heading_controller_params_t hp;
    dtn_heading_controller_default_params(&hp);
    dtn_heading_controller_state_t hc;
    dtn_heading_controller_init(&hc, &hp);
    dtn_es_reset(&es, &ep, sh.omega_e(), sh.omega_e());
    dtn_allocation_reset(&al, 7.5, 0.0, 0.0);
    sh.x[2] = 10.0 * kDeg;  // active from the start, in parametric roll
    for (int k = 0; k < steps; ++k) {
        dtn_es_output_t eo;
        dtn_es_step(&es, &ep, sh.omega_e(), &eo);
        ++calls_es;
        dtn_allocation_output_t ao;
        dtn_allocation_step(&al, &ap, &sea, eo.omega_e_desired, sh.u(), sh.psi(), &ao);
        ++calls_alloc;
        dtn_speed_controller_output_t so;
        dtn_speed_controller_step(&sc, &sp, ao.speed_setpoint, sh.u(), &so);
        ++calls_fl;
        dtn_heading_controller_output_t ho;
        dtn_heading_controller_step(&hc, &hp, ao.heading_setpoint, sh.psi(), sh.r(), &ho);
        ++calls_pd;
        for (int i = 0; i < 2; ++i) sh.step(0.05, so.shaft_speed_setpoint, ho.rudder_setpoint);
    }
}

static void lces_loop(int steps) {
    ship3::Ship sh;
    sh.x[0] = 7.0;
    sh.x[1] = sh.steady_shaft(7.0);
    sh.x[2] = 10.0 * kDeg;
    sh.yaw_disturbance = [](double t) { return 0.0005 * std::sin(0.1 * t); };
    const dtn_sea_t sea{sh.P.omega0, sh.P.g, sh.P.beta};
    dtn_lces_params_t lp;
    dtn_lces_default_params(&lp);
    dtn_allocation_params_t ap;
    dtn_allocation_default_params(&ap);
    dtn_allocation_state_t al;
    dtn_allocation_init(&al, &ap);
    dtn_allocation_reachable(&ap, &sea, 0.0, &lp.es.theta_min, &lp.es.theta_max);
    dtn_lces_state_t lc;
    dtn_lces_init(&lc, &lp);
    dtn_lces_reset(&lc, &lp, sh.omega_e());
    dtn_allocation_reset(&al, 7.0, 0.0, 0.0);
    dtn_l1_speed_params_t sp;
    dtn_l1_speed_default_params(&sp);
    dtn_l1_speed_state_t ss;
    dtn_l1_speed_init(&ss, &sp);
    dtn_l1_speed_reset(&ss, &sp, 7.0, -sh.P.xuu(7.0) * 49.0);
    dtn_l1_heading_params_t hp;
    dtn_l1_heading_default_params(&hp);
    dtn_l1_heading_state_t hs;
    dtn_l1_heading_init(&hs, &hp);
    for (int k = 0; k < steps; ++k) {
        dtn_lces_output_t lo;
        dtn_lces_step(&lc, &lp, sh.phi(), &lo);
        ++calls_lces;
        dtn_allocation_output_t ao;
        dtn_allocation_step(&al, &ap, &sea, lo.omega_e_desired, sh.u(), sh.psi(), &ao);
        ++calls_alloc;
        dtn_l1_speed_output_t so;
        dtn_l1_speed_step(&ss, &sp, ao.speed_setpoint, sh.u(), sh.x[1], &so);
        ++calls_l1s;
        dtn_l1_heading_output_t ho;
        dtn_l1_heading_step(&hs, &hp, ao.heading_setpoint, sh.psi(), sh.r(), sh.x[6], &ho);
        ++calls_l1h;
        for (int i = 0; i < 2; ++i) sh.step(0.05, so.shaft_speed_setpoint, ho.rudder_setpoint);
    }
}

static void mpc_loop(int steps) {
    ship3::Ship sh;
    sh.x[0] = 7.5;
    sh.x[1] = sh.steady_shaft(7.5);
    sh.x[2] = 5.0 * kDeg;
    sh.yaw_disturbance = [](double t) { return 2e-5 * std::sin(0.1 * t); };
    const dtn_sea_t sea{sh.P.omega0, sh.P.g, sh.P.beta};
    dtn_mpc_params_t p;
    dtn_mpc_default_params(&p);
    auto s = std::make_unique<dtn_mpc_state_t>();
    dtn_mpc_init(s.get(), &p);
    dtn_speed_controller_params_t sp;
    dtn_speed_controller_default_params(&sp);
    dtn_speed_controller_state_t sc;
    dtn_speed_controller_init(&sc, &sp);
    const double thrust0 = sh.P.thrust(sh.x[1], sh.u());
    dtn_mpc_reset(s.get(), &p, 0.0, sh.omega_e(), thrust0, 0.0);
    for (int k = 0; k < steps; ++k) {
        const double thrust = sh.P.thrust(sh.x[1], sh.u());
        dtn_mpc_output_t o;
        dtn_mpc_step(s.get(), &p, &sea, sh.u(), sh.psi(), sh.r(), thrust, sh.x[6], &o);
        ++calls_mpc;
        solves_mpc += o.solved ? 1 : 0;
        double n = 0.0;
        dtn_ship_model_shaft_speed_for_thrust(&sp.ship, o.thrust_setpoint, sh.u(), &n);
        n = n < 0.0 ? 0.0 : (n > 2.5 ? 2.5 : n);
        for (int i = 0; i < 2; ++i) sh.step(0.05, n, o.rudder_setpoint);
    }
}

// The scenario each law is measured on (closed_loop.hpp): none and es on ch7-es (the
// Table 7.1 ship in parametric roll), ramp on ch6-s3, es_lcm on ch7-es-lcm, mpc on ch7-mpc.
static bool law_scenario(const std::string& law, detune::embedded_test::Scenario* sc) {
    using namespace detune::embedded_test;
    if (law == "none") {
        *sc = kCh7[0];
        sc->law = DTN_DETUNING_NONE;
        return true;
    }
    if (law == "ramp") {
        *sc = kCh6[2];
        return true;
    }
    for (const Scenario& s : all_scenarios()) {
        if (law == law_name(s.law)) {
            *sc = s;
            return true;
        }
    }
    return false;
}

static int bridge_loop(const std::string& law, long cycles) {
    using namespace detune::embedded_test;
    Scenario sc{};
    if (!law_scenario(law, &sc)) {
        std::fprintf(stderr, "callgrind_driver: law %s is not in this build of the bridge\n", law.c_str());
        return 3;
    }
    ClosedLoop loop(sc);
    bool measuring = false;
    long measured = 0;
    double t0 = -1.0, t1 = -1.0;
    long active = 0;
    loop.run(
        [&](const Cycle& c) {
            if (measuring) {
                t1 = c.t;
                active += c.command->mode == DTN_MODE_ACTIVE ? 1 : 0;
                if (measured == cycles) {
                    measuring = false;
                    CALLGRIND_STOP_INSTRUMENTATION;
                    loop.stop();
                }
                return;
            }
            const bool started = sc.law == DTN_DETUNING_NONE ? (c.status->alarms & DTN_ALARM_PARAMETRIC_ROLL) != 0
                                                             : c.command->mode == DTN_MODE_ACTIVE;
            if (measured == 0 && started) {
                measuring = true;
                t0 = c.t + 1.0 / ClosedLoop::kBridgeHz;
                CALLGRIND_START_INSTRUMENTATION;
            }
        },
        [&](bool before) {
            if (measuring && !before) {
                CALLGRIND_DUMP_STATS;
                ++measured;
            }
        });
    std::printf("bridge law %s scenario %s measured %ld cycles t %.1f %.1f s active %ld\n", law.c_str(), sc.name,
                measured, t0, t1, active);
    return measured > 0 ? 0 : 1;
}

int main(int argc, char** argv) {
    const char* which = argc > 1 ? argv[1] : "all";
    if (!std::strcmp(which, "bridge")) {
        if (argc != 4) {
            std::fprintf(stderr, "usage: %s bridge LAW CYCLES\n", argv[0]);
            return 2;
        }
        return bridge_loop(argv[2], std::atol(argv[3]));
    }
    const int scale = argc > 2 ? std::atoi(argv[2]) : 0;  // steps of each loop (0: the defaults below)
    if (!std::strcmp(which, "es") || !std::strcmp(which, "all")) es_loop(scale > 0 ? scale : 6000);
    if (!std::strcmp(which, "lces") || !std::strcmp(which, "all")) lces_loop(scale > 0 ? scale : 6000);
    if (!std::strcmp(which, "mpc") || !std::strcmp(which, "all")) mpc_loop(scale > 0 ? scale : 10000);
    std::printf(
        "calls dtn_es_step %ld\ncalls dtn_allocation_step %ld\ncalls dtn_lces_step %ld\n"
        "calls dtn_l1_speed_step %ld\ncalls dtn_l1_heading_step %ld\ncalls dtn_mpc_step %ld\n"
        "calls dtn_mpc_nlp %ld\ncalls dtn_speed_controller_step %ld\ncalls dtn_heading_controller_step %ld\n",
        calls_es, calls_alloc, calls_lces, calls_l1s, calls_l1h, calls_mpc, solves_mpc, calls_fl, calls_pd);
    return 0;
}
