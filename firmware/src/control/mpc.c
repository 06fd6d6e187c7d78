/* Detune firmware — nonlinear MPC detuning (thesis Section 7.3) around the
 * CasADi-generated SQP solver (tools/mpc_codegen.py). */
#include "detune/mpc.h"

#include <stddef.h>
#include <string.h>

#include "../math/param_check.h"
#include "detune/angle.h"
#include "detune/rate_limiter.h"

#define NX DTN_MPC_NX
#define NU DTN_MPC_NU
#define NW DTN_MPC_NW
#define NG DTN_MPC_NG
#define MM DTN_MPC_M
#define NN DTN_MPC_N
#define MN 1.0e6 /* thrust scale of the solver: MN */

void dtn_mpc_default_params(dtn_mpc_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->dt = DTN_R(0.1);
    p->sample_time = (dtn_real_t)DTN_MPC_TS;
    p->horizon = DTN_MPC_N;
    p->control_horizon = DTN_MPC_M;
    dtn_detuning_cost_default_params(&p->cost);
    p->rho_tau = DTN_R(0.01);
    p->rho_delta = DTN_R(0.1);
    p->rho_r = DTN_R(3000.0);
    dtn_ship_model_default(&p->ship);
    p->resistance_factor = DTN_R(1.0); /* calm water, as Section 7.3's prediction model */
    p->rudder_time_constant = DTN_R(5.0);
    p->u_min = DTN_R(3.0);
    p->u_max = DTN_R(12.0);
    p->psi_dev_max = DTN_R(0.52359877559829887); /* 30 deg */
    p->tau_min = DTN_R(-1.5e6);
    p->tau_max = DTN_R(3.0e6);
    p->delta_max = DTN_R(0.61086523819801535); /* 35 deg */
    p->dtau_max = DTN_R(4.0e5);
    p->ddelta_max = DTN_R(0.17453292519943295); /* 10 deg */
    p->feas_tol = DTN_R(1.0e-3);
}

static dtn_status_t check_params(const dtn_mpc_params_t *p)
{
    dtn_status_t st = dtn_check_dt(p->dt);
    if (st != DTN_OK) {
        return st;
    }
    st = dtn_ship_model_check(&p->ship);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[] = {
        p->sample_time, p->rho_tau,    p->rho_delta,   p->rho_r,   p->resistance_factor, p->rudder_time_constant,
        p->u_min,       p->u_max,      p->psi_dev_max, p->tau_min, p->tau_max,           p->delta_max,
        p->dtau_max,    p->ddelta_max, p->feas_tol};
    st = dtn_check_finite(v, (int)(sizeof v / sizeof v[0]));
    if (st != DTN_OK) {
        return st;
    }
    st = dtn_detuning_cost_check(&p->cost);
    if (st != DTN_OK) {
        return st;
    }
    /* Generation-time parameters: the compiled solver has fixed N, M, Ts. */
    if (p->horizon != DTN_MPC_N || p->control_horizon != DTN_MPC_M ||
        DTN_FABS(p->sample_time - (dtn_real_t)DTN_MPC_TS) > DTN_R(1e-6) * p->sample_time) {
        return DTN_ERR_RANGE;
    }
    const dtn_real_t dec = p->sample_time / p->dt;
    const dtn_real_t decr = DTN_FLOOR(dec + DTN_R(0.5));
    if (decr < DTN_R(1.0) || decr > DTN_R(1.0e6) || DTN_FABS(dec - decr) > DTN_R(1e-6) * decr) {
        return DTN_ERR_DT;
    }
    if (p->rho_tau < DTN_R(0.0) || p->rho_delta < DTN_R(0.0) || p->rho_r < DTN_R(0.0) ||
        !(p->resistance_factor > DTN_R(0.0)) || !(p->rudder_time_constant > DTN_R(0.0)) || p->u_min < DTN_R(0.0) ||
        !(p->psi_dev_max > DTN_R(0.0)) || !(p->psi_dev_max < DTN_PI) || !(p->delta_max > DTN_R(0.0)) ||
        p->delta_max > DTN_R(1.5707963267948966) || !(p->dtau_max > DTN_R(0.0)) || !(p->ddelta_max > DTN_R(0.0)) ||
        !(p->feas_tol > DTN_R(0.0))) {
        return DTN_ERR_RANGE;
    }
    if (!(p->u_min < p->u_max) || !(p->tau_min < p->tau_max)) {
        return DTN_ERR_ORDER;
    }
    return DTN_OK;
}

dtn_status_t dtn_mpc_init(dtn_mpc_state_t *s, const dtn_mpc_params_t *p)
{
    if (s == NULL || p == NULL) {
        return DTN_ERR_NULL;
    }
    const dtn_status_t st = check_params(p);
    if (st != DTN_OK) {
        return st;
    }
    memset(s, 0, sizeof *s);
    s->decimation = (int32_t)DTN_FLOOR(p->sample_time / p->dt + DTN_R(0.5));
    s->counter = 0;
    s->primed = false;
    return DTN_OK;
}

/* The prediction model's x_|u|u at speed u: the ship model's ITTC line (7.1)
 * times the resistance factor of the sea it predicts in. */
static double xuu(const dtn_mpc_params_t *p, double u)
{
    return (double)p->resistance_factor * (double)dtn_ship_model_quadratic_damping(&p->ship, (dtn_real_t)u);
}

void dtn_mpc_reset(dtn_mpc_state_t *s, const dtn_mpc_params_t *p, dtn_real_t psi_mission, dtn_real_t omega_e0,
                   dtn_real_t thrust, dtn_real_t rudder)
{
    if (s == NULL || p == NULL || !DTN_ISFINITE(psi_mission) || !DTN_ISFINITE(omega_e0) || !DTN_ISFINITE(thrust) ||
        !DTN_ISFINITE(rudder)) {
        return;
    }
    s->psi_mission = dtn_wrap_pi(psi_mission);
    s->omega_e0 = omega_e0;
    s->tau_cmd = dtn_saturate(thrust, p->tau_min, p->tau_max);
    s->delta_cmd = dtn_saturate(rudder, -p->delta_max, p->delta_max);
    s->have_plan = false;
    s->plan_age = 0;
    s->counter = 0;
    memset(s->lam_x, 0, sizeof s->lam_x);
    memset(s->lam_g, 0, sizeof s->lam_g);
    s->primed = true;
}

/* One sample of the prediction model with RK4 (the same model as the
 * generated solver; used for the initial guess only). */
static void model_step(const double *pp, const double *x, const double *v, double h, double *xn)
{
    double k[4][NX];
    double t[NX];
    for (int st = 0; st < 4; ++st) {
        const double *xi = x;
        if (st > 0) {
            const double c = (st == 3) ? 1.0 : 0.5;
            for (int i = 0; i < NX; ++i) {
                t[i] = x[i] + c * h * k[st - 1][i];
            }
            xi = t;
        }
        const double u = xi[0];
        k[st][0] = (pp[DTN_MPC_P_X_UU] * (u < 0.0 ? -u : u) * u + MN * xi[3]) / pp[DTN_MPC_P_M_TOT];
        k[st][1] = xi[2];
        k[st][2] = (pp[DTN_MPC_P_K_N] * xi[4] - xi[2]) / pp[DTN_MPC_P_T_N];
        k[st][3] = (v[0] - xi[3]) / pp[DTN_MPC_P_T_PN];
        k[st][4] = (v[1] - xi[4]) / pp[DTN_MPC_P_T_DELTA];
    }
    for (int i = 0; i < NX; ++i) {
        xn[i] = x[i] + h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
    }
}

/* One sample Ts of the model: DTN_MPC_RK4_STEPS RK4 steps, as generated. */
static void model_sample(const double *pp, const double *x, const double *v, double ts, double *xn)
{
    double xa[NX];
    memcpy(xa, x, sizeof xa);
    for (int i = 0; i < DTN_MPC_RK4_STEPS; ++i) {
        model_step(pp, xa, v, ts / (double)DTN_MPC_RK4_STEPS, xn);
        memcpy(xa, xn, sizeof xa);
    }
}

static double fmax2(double a, double b)
{
    return a > b ? a : b;
}

/* Largest violation of the bounds and of the constraints, scaled; *where
 * is its index (variables first, then constraints), -1 if none. */
static double violation(const double *z, const double *g, const double *lbx, const double *ubx, const double *lbg,
                        const double *ubg, int32_t *where)
{
    double v = 0.0;
    *where = -1;
    for (int i = 0; i < NW; ++i) {
        if (!(z[i] == z[i]) || z[i] > 1e300 || z[i] < -1e300) {
            *where = i;
            return 1e300;
        }
        const double e = fmax2(lbx[i] - z[i], z[i] - ubx[i]);
        if (e > v) {
            v = e;
            *where = i;
        }
    }
    for (int i = 0; i < NG; ++i) {
        if (!(g[i] == g[i])) {
            *where = NW + i;
            return 1e300;
        }
        const double e = fmax2(lbg[i] - g[i], g[i] - ubg[i]);
        if (e > v) {
            v = e;
            *where = NW + i;
        }
    }
    return v;
}

/* The solve's bounds: moves (7.26) on the variables; states (7.25) and moves (7.27)
 * as constraints g = [u_1..u_N, psi_1..psi_N, dv_0..dv_{M-1}]. */
typedef struct {
    double lbx[NW];
    double ubx[NW];
    double lbg[NG];
    double ubg[NG];
} mpc_bounds_t;

/* The measured state x0 (clamped into the model's range) and the parameter
 * vector of this solve. */
static void fill_parameters(const dtn_mpc_state_t *s, const dtn_mpc_params_t *p, const dtn_sea_t *sea,
                            const double x0[NX], double *pp)
{
    for (int i = 0; i < NX; ++i) {
        pp[i] = x0[i];
    }
    pp[DTN_MPC_P_TAU_PREV] = (double)s->tau_cmd / MN;
    pp[DTN_MPC_P_DELTA_PREV] = (double)s->delta_cmd;
    pp[DTN_MPC_P_OMEGA_0] = (double)sea->omega_0;
    pp[DTN_MPC_P_K_W] = (double)dtn_wave_number(sea);
    pp[DTN_MPC_P_BETA_REL] = (double)dtn_angle_diff(sea->wave_direction, s->psi_mission);
    pp[DTN_MPC_P_TWO_OMEGA_PHI] = 2.0 * (double)p->cost.omega_phi;
    pp[DTN_MPC_P_OMEGA_E0] = (double)s->omega_e0;
    pp[DTN_MPC_P_W1C1] = (double)(p->cost.w1 * p->cost.c1);
    pp[DTN_MPC_P_C2] = (double)p->cost.c2;
    pp[DTN_MPC_P_W2C3] = (double)(p->cost.w2 * p->cost.c3);
    pp[DTN_MPC_P_RHO_TAU] = (double)p->rho_tau;
    pp[DTN_MPC_P_RHO_DELTA] = (double)p->rho_delta;
    pp[DTN_MPC_P_RHO_R] = (double)p->rho_r;
    pp[DTN_MPC_P_M_TOT] = (double)dtn_ship_model_surge_mass(&p->ship);
    pp[DTN_MPC_P_X_UU] = xuu(p, x0[0]);
    pp[DTN_MPC_P_T_N] = (double)p->ship.nomoto_t;
    pp[DTN_MPC_P_K_N] = (double)p->ship.nomoto_k;
    pp[DTN_MPC_P_T_PN] = (double)p->ship.shaft_time_constant;
    pp[DTN_MPC_P_T_DELTA] = (double)p->rudder_time_constant;
}

/* The state bounds are widened to include the measured state over the first
 * samples, so a ship that starts outside them (e.g. above u_max) still gets a
 * feasible problem. */
static void fill_bounds(const dtn_mpc_params_t *p, const double x0[NX], mpc_bounds_t *b)
{
    double *lbx = b->lbx;
    double *ubx = b->ubx;
    double *lbg = b->lbg;
    double *ubg = b->ubg;
    for (int k = 0; k < MM; ++k) {
        lbx[NU * k] = (double)p->tau_min / MN;
        ubx[NU * k] = (double)p->tau_max / MN;
        lbx[NU * k + 1] = -(double)p->delta_max;
        ubx[NU * k + 1] = (double)p->delta_max;
    }
    for (int k = 0; k < NN; ++k) {
        const int k1 = k + 1;
        const double relax = (k < 3) ? (double)k1 : 0.0;
        double lo = (double)p->u_min;
        double hi = (double)p->u_max;
        lo = (x0[0] - 0.05 * relax < lo && relax > 0.0) ? x0[0] - 0.05 * relax : lo;
        hi = (x0[0] + 0.05 * relax > hi && relax > 0.0) ? x0[0] + 0.05 * relax : hi;
        lbg[k] = lo;
        ubg[k] = hi;
        lo = -(double)p->psi_dev_max;
        hi = (double)p->psi_dev_max;
        lo = (x0[1] - 0.005 * relax < lo && relax > 0.0) ? x0[1] - 0.005 * relax : lo;
        hi = (x0[1] + 0.005 * relax > hi && relax > 0.0) ? x0[1] + 0.005 * relax : hi;
        lbg[NN + k] = lo;
        ubg[NN + k] = hi;
    }
    for (int k = 0; k < MM; ++k) { /* (7.27) */
        lbg[2 * NN + NU * k] = -(double)p->dtau_max / MN;
        ubg[2 * NN + NU * k] = (double)p->dtau_max / MN;
        lbg[2 * NN + NU * k + 1] = -(double)p->ddelta_max;
        ubg[2 * NN + NU * k + 1] = (double)p->ddelta_max;
    }
}

/* Initial guess: the accepted plan shifted by the samples since (the
 * multipliers with it), or the input in force held. */
static void initial_guess(const dtn_mpc_state_t *s, const mpc_bounds_t *b, double zg[NW], double lxg[NW],
                          double lgg[NG])
{
    const double *lbx = b->lbx;
    const double *ubx = b->ubx;
    const int sh = s->have_plan ? s->plan_age + 1 : 0;
    for (int k = 0; k < MM; ++k) {
        const int src = (k + sh < MM) ? k + sh : MM - 1;
        for (int j = 0; j < NU; ++j) {
            zg[NU * k + j] =
                s->have_plan ? s->z[NU * src + j] : (j == 0 ? (double)s->tau_cmd / MN : (double)s->delta_cmd);
            zg[NU * k + j] = zg[NU * k + j] < lbx[NU * k + j]
                                 ? lbx[NU * k + j]
                                 : (zg[NU * k + j] > ubx[NU * k + j] ? ubx[NU * k + j] : zg[NU * k + j]);
            lxg[NU * k + j] = s->have_plan ? s->lam_x[NU * src + j] : 0.0;
            lgg[2 * NN + NU * k + j] = s->have_plan ? s->lam_g[2 * NN + NU * src + j] : 0.0;
        }
    }
    for (int k = 0; k < NN; ++k) {
        const int src = (k + sh < NN) ? k + sh : NN - 1;
        lgg[k] = s->have_plan ? s->lam_g[src] : 0.0;
        lgg[NN + k] = s->have_plan ? s->lam_g[NN + src] : 0.0;
    }
}

/* A solve within the feasibility tolerance becomes the plan; otherwise the
 * plan in force ages by a sample and is dropped once its moves are used up. */
static void accept_or_age(dtn_mpc_state_t *s, bool accepted, const double zr[NW], const double lxr[NW],
                          const double lgr[NG], double fr, dtn_mpc_output_t *out)
{
    if (accepted) {
        (void)memcpy(s->z, zr, sizeof s->z);
        (void)memcpy(s->lam_x, lxr, sizeof s->lam_x);
        (void)memcpy(s->lam_g, lgr, sizeof s->lam_g);
        s->have_plan = true;
        s->plan_age = 0;
        s->last_cost = (dtn_real_t)fr;
    } else {
        ++s->failures;
        out->solve_failed = true;
        if (s->have_plan) {
            ++s->plan_age;
            if (s->plan_age >= MM) {
                s->have_plan = false; /* the plan's moves are used up */
            }
        }
    }
}

/* The move in use and the predictions for the status: the plan's states by the
 * same model, from the measured state (moves from the one in use on); without a
 * plan, the measured state. */
static void predict(dtn_mpc_state_t *s, const dtn_mpc_params_t *p, const dtn_sea_t *sea, const double x0[NX],
                    const double *pp, dtn_real_t u, dtn_real_t psi, dtn_mpc_output_t *out)
{
    if (s->have_plan) {
        const int k = s->plan_age < MM ? s->plan_age : MM - 1;
        /* The accepted moves satisfy the bounds; clamp against rounding. */
        s->tau_cmd = dtn_saturate((dtn_real_t)(s->z[NU * k] * MN), p->tau_min, p->tau_max);
        s->delta_cmd = dtn_saturate((dtn_real_t)s->z[NU * k + 1], -p->delta_max, p->delta_max);
        /* Predictions for the status: the plan's states by the same model,
         * from the measured state (moves from the one in use on). */
        double xs[NX];
        double xn[NX];
        memcpy(xs, x0, sizeof xs);
        for (int j = 0; j < NN; ++j) {
            const int kv = (k + j < MM) ? k + j : MM - 1;
            model_sample(pp, xs, &s->z[NU * kv], (double)p->sample_time, xn);
            memcpy(xs, xn, sizeof xs);
            if (j == 0) {
                out->speed_predicted = (dtn_real_t)xs[0];
                out->heading_predicted = dtn_wrap_pi((dtn_real_t)xs[1] + s->psi_mission);
            }
        }
        out->omega_e_final =
            (dtn_real_t)(pp[DTN_MPC_P_OMEGA_0] -
                         pp[DTN_MPC_P_K_W] * xs[0] * (double)DTN_COS((dtn_real_t)(pp[DTN_MPC_P_BETA_REL] - xs[1])));
    } else {
        out->speed_predicted = u;
        out->heading_predicted = dtn_wrap_pi(psi);
        out->omega_e_final = dtn_encounter_frequency(sea, u, psi);
    }
}

dtn_status_t dtn_mpc_step(dtn_mpc_state_t *s, const dtn_mpc_params_t *p, const dtn_sea_t *sea, dtn_real_t u,
                          dtn_real_t psi, dtn_real_t r, dtn_real_t thrust, dtn_real_t rudder, dtn_mpc_output_t *out)
{
    if (s == NULL || p == NULL || sea == NULL || out == NULL) {
        return DTN_ERR_NULL;
    }
    out->thrust_setpoint = s->tau_cmd;
    out->rudder_setpoint = s->delta_cmd;
    out->solved = false;
    out->solve_failed = false;
    out->violation = DTN_R(0.0);
    out->violation_index = -1;
    out->plan_age = s->plan_age;
    out->cost = s->last_cost;
    out->speed_predicted = s->speed_predicted;
    out->heading_predicted = s->heading_predicted;
    out->omega_e_final = s->omega_e_final;
    out->plan_stale = s->have_plan && s->plan_age > 0;
    out->no_plan = !s->have_plan;
    if (!DTN_ISFINITE(u) || !DTN_ISFINITE(psi) || !DTN_ISFINITE(r) || !DTN_ISFINITE(thrust) || !DTN_ISFINITE(rudder) ||
        !DTN_ISFINITE(sea->omega_0) || !DTN_ISFINITE(sea->gravity) || !DTN_ISFINITE(sea->wave_direction) ||
        !(sea->gravity > DTN_R(0.0))) {
        return DTN_ERR_INPUT;
    }
    if (!s->primed) {
        dtn_mpc_reset(s, p, psi, dtn_encounter_frequency(sea, u, psi), thrust, rudder);
    }
    if (s->counter > 0) {
        --s->counter;
        return DTN_OK;
    }
    s->counter = s->decimation - 1;

    /* Parameters of this solve. */
    double *pp = s->p;
    const double x0[NX] = {
        (double)dtn_saturate(u, DTN_R(0.0), DTN_R(2.0) * p->u_max), (double)dtn_angle_diff(psi, s->psi_mission),
        (double)dtn_saturate(r, DTN_R(-1.0), DTN_R(1.0)),
        (double)dtn_saturate(thrust, DTN_R(-2.0) * DTN_FABS(p->tau_min) - DTN_R(1.0e6), DTN_R(2.0) * p->tau_max) / MN,
        (double)dtn_saturate(rudder, DTN_R(-1.6), DTN_R(1.6))};
    fill_parameters(s, p, sea, x0, pp);
    mpc_bounds_t bounds;
    (void)memset(&bounds, 0, sizeof bounds); /* every entry is set by fill_bounds; cppcheck cannot see it */
    fill_bounds(p, x0, &bounds);
    const double *lbx = bounds.lbx;
    const double *ubx = bounds.ubx;
    const double *lbg = bounds.lbg;
    const double *ubg = bounds.ubg;
    double zg[NW];
    double lxg[NW];
    double lgg[NG];
    initial_guess(s, &bounds, zg, lxg, lgg);

    double zr[NW];
    double fr = 0.0;
    double gr[NG];
    double lxr[NW];
    double lgr[NG];
    double lpr[DTN_MPC_NP];
    (void)memset(zr, 0, sizeof zr);
    (void)memset(gr, 0, sizeof gr);
    (void)memset(lxr, 0, sizeof lxr);
    (void)memset(lgr, 0, sizeof lgr);
    (void)memset(lpr, 0, sizeof lpr);
    const double *arg[DTN_MPC_SZ_ARG];
    double *res[DTN_MPC_SZ_RES];
    (void)memset(arg, 0, sizeof arg);
    (void)memset(res, 0, sizeof res);
    arg[0] = zg;
    arg[1] = pp;
    arg[2] = lbx;
    arg[3] = ubx;
    arg[4] = lbg;
    arg[5] = ubg;
    arg[6] = lxg;
    arg[7] = lgg;
    res[0] = zr;
    res[1] = &fr;
    res[2] = gr;
    res[3] = lxr;
    res[4] = lgr;
    res[5] = lpr;
    const int rc = dtn_mpc_nlp(arg, res, s->iw, s->w, 0);
    ++s->solves;
    out->solved = true;

    int32_t where = -1;
    const double viol = (rc == 0) ? violation(zr, gr, lbx, ubx, lbg, ubg, &where) : 1e300;
    out->violation_index = where;
    out->violation = (dtn_real_t)(viol < 1e30 ? viol : 1e30);
    accept_or_age(s, rc == 0 && viol <= (double)p->feas_tol && fr == fr, zr, lxr, lgr, fr, out);
    predict(s, p, sea, x0, pp, u, psi, out);
    s->speed_predicted = out->speed_predicted;
    s->heading_predicted = out->heading_predicted;
    s->omega_e_final = out->omega_e_final;
    out->thrust_setpoint = s->tau_cmd;
    out->rudder_setpoint = s->delta_cmd;
    out->plan_age = s->plan_age;
    out->plan_stale = s->have_plan && s->plan_age > 0;
    out->no_plan = !s->have_plan;
    out->cost = s->last_cost;
    return DTN_OK;
}
