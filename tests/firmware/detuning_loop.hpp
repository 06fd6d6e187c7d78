// Closed-loop harness for the Chapter 7 detuning laws in the firmware tests:
// the bridge's composition (amplitude detector -> activation at 3 deg ->
// detuning law -> u_d, psi_d -> speed/heading controllers -> shaft, rudder)
// around the 3-DOF ship of ship3dof.hpp. Header only.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "detune/amplitude_detector.h"
#include "detune/heading_controller.h"
#include "detune/speed_controller.h"
#include "ship3dof.hpp"

namespace loop3 {

struct Sample {
    double t, phi, amplitude, u, u_d, psi, psi_d, ratio, n_d, delta_d;
};

struct Record {
    std::vector<Sample> s;
    double t_activation = -1.0;
    double max_abs(double t0, double t1, double Sample::*f) const {
        double m = 0.0;
        for (const auto& x : s)
            if (x.t >= t0 && x.t <= t1) m = std::max(m, std::fabs(x.*f));
        return m;
    }
    double max_of(double t0, double t1, double Sample::*f) const {
        double m = -1e300;
        for (const auto& x : s)
            if (x.t >= t0 && x.t <= t1) m = std::max(m, x.*f);
        return m;
    }
    double min_of(double t0, double t1, double Sample::*f) const {
        double m = 1e300;
        for (const auto& x : s)
            if (x.t >= t0 && x.t <= t1) m = std::min(m, x.*f);
        return m;
    }
};

// The detuning law: called every bridge cycle once active, with the ship's
// measured signals, returns (u_d, psi_d). `first` is true at activation.
using Law = std::function<void(bool first, const ship3::Ship&, double amplitude, double& u_d, double& psi_d)>;

// Runs `duration` s at bridge dt = 0.1 s (plant RK4 at 0.05 s), the FL speed
// controller (k_up as given) and the PD heading controller of Section 7.4.4.
inline Record run(ship3::Ship& sh, double duration, const Law& law, double k_up = 0.05, double activate_deg = 3.0) {
    const double dt = 0.1, u0 = sh.u(), psi0 = sh.psi();
    dtn_speed_controller_params_t sp;
    dtn_speed_controller_default_params(&sp);
    sp.k_up = k_up;
    dtn_speed_controller_state_t sc;
    dtn_speed_controller_init(&sc, &sp);
    dtn_speed_controller_reset(&sc, u0, sh.x[1]);
    dtn_heading_controller_params_t hp;
    dtn_heading_controller_default_params(&hp);
    dtn_heading_controller_state_t hc;
    dtn_heading_controller_init(&hc, &hp);
    dtn_amplitude_detector_params_t dp;
    dtn_amplitude_detector_default_params(&dp);
    dtn_amplitude_detector_state_t ad;
    dtn_amplitude_detector_init(&ad, &dp);
    Record rec;
    bool active = false;
    double u_d = u0, psi_d = psi0;
    const long steps = static_cast<long>(duration / dt + 0.5);
    rec.s.reserve(static_cast<std::size_t>(steps));
    for (long k = 0; k < steps; ++k) {
        const double A = dtn_amplitude_detector_step(&ad, &dp, sh.phi(), nullptr);
        bool first = false;
        if (law && !active && A > activate_deg * ship3::kDeg) {
            active = first = true;
            rec.t_activation = sh.t;
        }
        if (active) law(first, sh, A, u_d, psi_d);
        dtn_speed_controller_output_t so;
        dtn_speed_controller_step(&sc, &sp, u_d, sh.u(), &so);
        dtn_heading_controller_output_t ho;
        dtn_heading_controller_step(&hc, &hp, psi_d, sh.psi(), sh.r(), &ho);
        rec.s.push_back({sh.t, sh.phi(), A, sh.u(), u_d, sh.psi(), psi_d, sh.omega_e() / sh.P.omega_phi(),
                         so.shaft_speed_setpoint, ho.rudder_setpoint});
        for (int i = 0; i < 2; ++i) sh.step(0.5 * dt, so.shaft_speed_setpoint, ho.rudder_setpoint);
    }
    return rec;
}

inline void start(ship3::Ship& sh, double u0) {
    sh.x[0] = u0;
    sh.x[1] = sh.steady_shaft(u0);
}

}  // namespace loop3
