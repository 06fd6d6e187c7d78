/* Driver for tools/callgrind_observers.sh: runs one observer for a number of steps on a
 * synthetic parametric roll (0.3 rad at 0.2975 rad/s = omega_e / 2, omega_e = 0.595 rad/s,
 * MRU at 10 Hz, speed log at 2 Hz), so that callgrind can count the instructions of the
 * step function. Usage: driver ekf-state|ekf-time|aranovskii STEPS */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "detune/aranovskii.h"
#include "detune/ekf.h"

int main(int argc, char** argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s ekf-state|ekf-time|aranovskii STEPS\n", argv[0]);
        return 2;
    }
    const long steps = atol(argv[2]);
    const double w = 0.2975, dt = 0.1;
    double sink = 0.0;
    if (strncmp(argv[1], "ekf", 3) == 0) {
        dtn_ekf_params_t p;
        dtn_ekf_state_t s;
        dtn_ekf_default_params(&p);
        p.phase_model = strcmp(argv[1], "ekf-time") == 0 ? DTN_EKF_PHASE_TIME : DTN_EKF_PHASE_STATE;
        if (dtn_ekf_init(&s, &p) != DTN_OK) {
            return 1;
        }
        for (long k = 1; k <= steps; ++k) {
            const double t = (double)k * dt;
            dtn_ekf_input_t in;
            memset(&in, 0, sizeof in);
            in.roll = (dtn_real_t)(0.3 * sin(w * t));
            in.roll_rate = (dtn_real_t)(0.3 * w * cos(w * t));
            in.speed = (dtn_real_t)5.66;
            in.tau_surge = (dtn_real_t)(5.73e4 * 5.66);
            in.roll_fresh = true;
            in.roll_rate_fresh = true;
            in.speed_fresh = (k % 5) == 0;
            dtn_ekf_output_t o;
            dtn_ekf_step(&s, &p, &in, &o);
            sink += (double)o.x[DTN_EKF_OMEGA_E];
        }
    } else if (strcmp(argv[1], "aranovskii") == 0) {
        dtn_aranovskii_params_t p;
        dtn_aranovskii_state_t s;
        dtn_aranovskii_default_params(&p);
        if (dtn_aranovskii_init(&s, &p) != DTN_OK) {
            return 1;
        }
        for (long k = 1; k <= steps; ++k) {
            dtn_aranovskii_output_t o;
            dtn_aranovskii_step(&s, &p, (dtn_real_t)(0.3 * sin(w * (double)k * dt)), &o);
            sink += (double)o.omega_e;
        }
    } else {
        fprintf(stderr, "unknown observer %s\n", argv[1]);
        return 2;
    }
    printf("%s: %ld steps, checksum %.6f\n", argv[1], steps, sink);
    return 0;
}
