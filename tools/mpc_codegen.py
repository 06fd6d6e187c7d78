#!/usr/bin/env python3
"""Generates the C solver of the detuning NMPC (thesis Section 7.3) with CasADi.

Run by CMake at build time (firmware/CMakeLists.txt); never commit its output.

    python -m detune_tools.mpc_codegen --out DIR [--N 30] [--M 8] [--Ts 4.0] [--max-iter 3]

writes DIR/dtn_mpc_solver.c (the sqpmethod + qrqp solver, plain C) and
DIR/dtn_mpc_dims.h (its sizes and the layout of its parameter vector).

Problem (single shooting):
  states  x = [u, psi, r, T, delta]: surge speed (7.1) with the quadratic
          damping x_|u|u |u| u (x_|u|u a parameter, set from the ITTC line at
          the current speed each solve), heading relative to the mission
          heading, yaw rate by Nomoto (7.6), the effective thrust T lagging
          its command with the shaft time constant (7.53) and the rudder
          angle lagging its command by the servo (7.54);
  inputs  v = [tau_c (MN), delta_c (rad)], moves v_0..v_{M-1}, then held to N;
  coupling omega_e = omega_0 - k_w u cos(beta_rel - psi)                  (7.16)
  cost    sum_{k=1..N} w1 c1 exp(-c2 (omega_e,k - 2 omega_phi)^2)           (7.21)
                     + w2 c3 (omega_e,k - omega_e,0)^2                      (7.22)
          + rho_tau sum dtau^2 + rho_delta sum ddelta^2 + rho_r sum r_k^2
          (the small move and yaw-rate penalties make the QPs strictly convex
          and damp the course-unstable yaw; the thesis' objective is (7.20))
  constraints  (7.25) u and psi bounds at k = 1..N (general constraints; the
               yaw rate is penalised, not bounded, which halves the QP rows),
               (7.26) tau_c, delta_c bounds (bounds of the move variables),
               (7.27) move bounds dv_k = v_k - v_{k-1}, v_{-1} the input in force.
Decision vector: [v_0 .. v_{M-1}] (v_k = [tau_c, delta_c]); constraint vector
[u_1 .. u_N, psi_1 .. psi_N, dv_0 .. dv_{M-1}].
Discretisation: RK4 with `--rk4-steps` steps per sample Ts.
Solver: sqpmethod with a generalised Gauss-Newton Hessian (hess_lag below),
`--max-iter` SQP iterations per solve, qrqp with at most 12 active-set
iterations per QP: that caps the worst solve at about 1.8 M instructions on
x86-64 (tools/callgrind_bridge.sh); a QP that needs more is cut off and the
firmware then rejects the solve (it keeps the previous plan).

The generated sqpmethod keeps a small struct of work pointers in static
arrays indexed by a memory id (CasADi's thread-safe checkout/release); it is
rebuilt from the caller's iw/w on every call and holds nothing between
calls, so this script moves it onto the stack and removes the memory
bookkeeping, which leaves the file free of mutable globals (the firmware's
symbol check). Everything else is CasADi's output unchanged.
"""
import argparse
import os
import re
import sys

import casadi as ca

NX, NU = 5, 2
# Parameter vector layout (also written to dtn_mpc_dims.h).
P_NAMES = [
    "u0", "psi0", "r0", "T0", "delta0",          # measured initial state (psi relative to the mission heading)
    "tau_prev", "delta_prev",                    # input in force (MN, rad), for the first move bound
    "omega_0", "k_w", "beta_rel",                # sea: modal frequency, wave number, beta_w - psi_mission
    "two_omega_phi", "omega_e0",                 # penalty centre, nominal encounter frequency
    "w1c1", "c2", "w2c3",                        # cost (7.20)-(7.22)
    "rho_tau", "rho_delta", "rho_r",             # regularisation
    "m_tot", "x_uu", "t_n", "k_n", "t_pn", "t_delta",  # model
]
NP = len(P_NAMES)


def build(N, M, Ts, rk4_steps, max_iter):
    """Single shooting NLP over the moves w = [v_0 .. v_{M-1}]. The stage
    integrator F and the stage cost L are SX functions; the MX graph runs F
    with mapaccum (a loop in the generated code, one copy of F and of its
    derivatives) and L with map, so the code stays small and the QPs have
    only 2 M variables."""
    xs = ca.SX.sym("x", NX)
    vs = ca.SX.sym("v", NU)
    ps = ca.SX.sym("p", NP)
    p = {n: ps[i] for i, n in enumerate(P_NAMES)}

    def f(x, v):
        u, r, T, d = x[0], x[2], x[3], x[4]
        du = (p["x_uu"] * ca.fabs(u) * u + 1e6 * T) / p["m_tot"]
        dr = (p["k_n"] * d - r) / p["t_n"]
        dT = (v[0] - T) / p["t_pn"]
        dd = (v[1] - d) / p["t_delta"]
        return ca.vertcat(du, r, dr, dT, dd)

    h = Ts / rk4_steps
    x = xs
    for _ in range(rk4_steps):
        k1 = f(x, vs)
        k2 = f(x + 0.5 * h * k1, vs)
        k3 = f(x + 0.5 * h * k2, vs)
        k4 = f(x + h * k3, vs)
        x = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    F = ca.Function("F", [xs, vs, ps], [x])
    we = p["omega_0"] - p["k_w"] * xs[0] * ca.cos(p["beta_rel"] - xs[1])      # (7.16)
    L = (p["w1c1"] * ca.exp(-p["c2"] * (we - p["two_omega_phi"]) ** 2)       # (7.21)
         + p["w2c3"] * (we - p["omega_e0"]) ** 2                             # (7.22)
         + p["rho_r"] * xs[2] ** 2)
    Lf = ca.Function("L", [xs, ps], [L])

    def p_we(Pm, Xm):  # omega_e (7.16) along a state trajectory, 1 x N
        return Pm[P_NAMES.index("omega_0")] - Pm[P_NAMES.index("k_w")] * Xm[0, :] * ca.cos(
            Pm[P_NAMES.index("beta_rel")] - Xm[1, :])

    W = ca.MX.sym("w", NU * M)
    P = ca.MX.sym("P", NP)
    V = ca.reshape(W, NU, M)                                # column k = v_k
    x0 = P[0:NX]
    Vfull = ca.horzcat(V, ca.repmat(V[:, M - 1], 1, N - M)) if N > M else V
    X = F.mapaccum("Facc", N)(x0, Vfull, ca.repmat(P, 1, N))  # column k = x_{k+1}
    vprev = ca.horzcat(P[NX:NX + NU], V[:, :M - 1]) if M > 1 else P[NX:NX + NU]
    dV = V - vprev                                          # (7.27)
    J = ca.sum2(Lf.map(N)(X, ca.repmat(P, 1, N)))
    J += ca.sum2(P[P_NAMES.index("rho_tau")] * dV[0, :] ** 2 + P[P_NAMES.index("rho_delta")] * dV[1, :] ** 2)
    G = ca.vertcat(ca.vec(X[0:2, :].T), ca.vec(dV))          # [u_1..u_N, psi_1..psi_N, dv_0, .., dv_{M-1}]
    nlp = {"x": W, "p": P, "f": J, "g": G}

    # Generalised Gauss-Newton Hessian: J = sum phi(omega_e,k) + rho_r r_k^2
    # + rho dv^2 is a sum of scalar functions of z(w) = [omega_e,k, r_k, dv];
    # H = J_z^T diag(max(phi'', eps)) J_z needs first derivatives only, is
    # positive definite (convex QPs) and ignores the constraints' curvature
    # (the bounds on u, psi are on states that are nearly linear in w).
    WE = p_we(P, X)
    d = WE - P[P_NAMES.index("two_omega_phi")]
    c2 = P[P_NAMES.index("c2")]
    phi2 = (P[P_NAMES.index("w1c1")] * ca.exp(-c2 * d ** 2) * (4 * c2 ** 2 * d ** 2 - 2 * c2)
            + 2 * P[P_NAMES.index("w2c3")])
    Z = ca.vertcat(WE.T, X[2, :].T, dV[0, :].T, dV[1, :].T)
    D = ca.vertcat(ca.fmax(phi2, 1e-3).T, 2 * P[P_NAMES.index("rho_r")] * ca.DM.ones(N, 1),
                   2 * P[P_NAMES.index("rho_tau")] * ca.DM.ones(M, 1),
                   2 * P[P_NAMES.index("rho_delta")] * ca.DM.ones(M, 1))
    Jz = ca.jacobian(Z, W)
    lam_f = ca.MX.sym("lam_f")
    lam_g = ca.MX.sym("lam_g", G.shape[0])
    H = lam_f * ca.mtimes(Jz.T, ca.mtimes(ca.diag(D), Jz))
    H = ca.densify(0.5 * (H + H.T))
    hess = ca.Function("nlp_hess_l", [W, P, lam_f, lam_g], [H],
                       ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"])
    opts = {
        "qpsol": "qrqp",
        "qpsol_options": {"print_iter": False, "print_header": False, "error_on_fail": False,
                          "max_iter": 12},
        "max_iter": max_iter,
        "max_iter_ls": 3,
        "print_header": False, "print_iteration": False, "print_status": False, "print_time": False,
        "error_on_fail": False,
        "hessian_approximation": "exact",
        "hess_lag": hess,
    }
    return ca.nlpsol("dtn_mpc_nlp", "sqpmethod", nlp, opts), G.shape[0]


def strip_memory(src):
    """Move the static work-pointer struct onto the stack; drop the memory bookkeeping."""
    out, n = re.subn(r"struct casadi_sqpmethod_data\* d=&(casadi_f\d+)_mem\[mem\];",
                     r"struct casadi_sqpmethod_data d_mem; struct casadi_sqpmethod_data* d=&d_mem; (void)mem;", src)
    if n != 1:
        sys.exit("mpc_codegen: expected one sqpmethod memory reference, found %d" % n)
    # Static counters, stacks and memory arrays.
    out = re.sub(r"^static (int|struct casadi_sqpmethod_data) casadi_f\d+_(mem_counter|unused_stack_counter|"
                 r"unused_stack|mem|ref_counter)(\[[^\]]*\])?( = -?\d+)?;\n", "", out, flags=re.M)
    # Functions that use them (bodies end at the first "}" in column 0).
    out = re.sub(r"^(CASADI_SYMBOL_EXPORT )?(int|void) \w+_(alloc_mem|init_mem|free_mem|checkout|release|"
                 r"incref|decref)\((void|int mem)?\) \{\n.*?^\}\n", "", out, flags=re.M | re.S)
    # stdio/stdarg are included but not used (no printf in the generated
    # solver: the symbol check would catch one); the firmware includes only libm.
    out = out.replace("#include <stdarg.h>\n", "").replace("#include <stdio.h>\n", "#include <stddef.h>\n")
    body = "\n".join(l for l in out.splitlines() if not l.startswith("#define"))
    for bad in ("_mem_counter", "_unused_stack", "_ref_counter", "_mem["):
        if bad in body:
            sys.exit("mpc_codegen: memory bookkeeping left in the generated code (%s)" % bad)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--N", type=int, default=10, help="prediction horizon (samples)")
    ap.add_argument("--M", type=int, default=3, help="control horizon (moves), 1 <= M <= N")
    ap.add_argument("--Ts", type=float, default=12.0, help="sample time of the prediction, s")
    ap.add_argument("--rk4-steps", type=int, default=2)
    ap.add_argument("--max-iter", type=int, default=2, help="SQP iterations per solve")
    a = ap.parse_args()
    if not (1 <= a.M <= a.N):
        sys.exit("mpc_codegen: need 1 <= M <= N")
    os.makedirs(a.out, exist_ok=True)
    solver, ng = build(a.N, a.M, a.Ts, a.rk4_steps, a.max_iter)
    cwd = os.getcwd()
    os.chdir(a.out)
    try:
        cg = ca.CodeGenerator("dtn_mpc_solver_raw.c", {"with_header": False, "prefix": "dtn_mpc_"})
        cg.add(solver)
        cg.generate()
        with open("dtn_mpc_solver_raw.c") as fh:
            src = fh.read()
        os.remove("dtn_mpc_solver_raw.c")
    finally:
        os.chdir(cwd)
    src = strip_memory(src)
    with open(os.path.join(a.out, "dtn_mpc_solver.c"), "w") as fh:
        fh.write("/* Generated by tools/mpc_codegen.py with CasADi %s: do not edit, do not commit. */\n"
                 % ca.__version__)
        fh.write(src)
    dims = {
        "DTN_MPC_N": a.N, "DTN_MPC_M": a.M, "DTN_MPC_NX": NX, "DTN_MPC_NU": NU,
        "DTN_MPC_NW": NU * a.M, "DTN_MPC_NG": ng, "DTN_MPC_NP": NP,
        "DTN_MPC_SZ_ARG": solver.sz_arg(), "DTN_MPC_SZ_RES": solver.sz_res(),
        "DTN_MPC_SZ_IW": solver.sz_iw(), "DTN_MPC_SZ_W": solver.sz_w(),
        "DTN_MPC_RK4_STEPS": a.rk4_steps, "DTN_MPC_MAX_ITER": a.max_iter,
    }
    with open(os.path.join(a.out, "dtn_mpc_dims.h"), "w") as fh:
        fh.write("/* Generated by tools/mpc_codegen.py: do not edit, do not commit. */\n")
        fh.write("#ifndef DTN_MPC_DIMS_H\n#define DTN_MPC_DIMS_H\n")
        for k, v in dims.items():
            fh.write("#define %s %d\n" % (k, v))
        fh.write("#define DTN_MPC_TS %.17g\n" % a.Ts)
        for i, n in enumerate(P_NAMES):
            fh.write("#define DTN_MPC_P_%s %d\n" % (n.upper(), i))
        fh.write("/* The solver: arg = {x0, p, lbx, ubx, lbg, ubg, lam_x0, lam_g0},\n"
                 " * res = {x, f, g, lam_x, lam_g, lam_p}; returns nonzero on an evaluation error. */\n")
        fh.write("int dtn_mpc_nlp(const double **arg, double **res, long long *iw, double *w, int mem);\n")
        fh.write("#endif\n")
    print("mpc_codegen: N=%d M=%d Ts=%g variables=%d constraints=%d sz_w=%d sz_iw=%d" %
          (a.N, a.M, a.Ts, NU * a.M, ng, solver.sz_w(), solver.sz_iw()))


if __name__ == "__main__":
    main()
