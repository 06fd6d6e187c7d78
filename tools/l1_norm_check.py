#!/usr/bin/env python3
"""L1-norm conditions (7.64) and (7.74) of the L1 adaptive speed and heading
controllers (thesis Section 7.5, Hovakimyan and Cao 2010, Sections 2.2, 2.4).

The L1 norm of a stable LTI system is the integral of the absolute value of
its impulse response (for a vector output: the largest row sum). Computed
here by scipy.signal.impulse on a fine grid long enough for every pole to
decay by e^-30, trapezoidal integration. The defaults are those of
firmware/src/control/l1_speed.c and l1_heading.c (dtn_l1_speed_default_params,
dtn_l1_heading_default_params) and the Table 7.1 ship.

Speed, (7.64), the condition of H&C Section 2.4 for an unknown nonlinearity
f(t, u) = theta(u) u + sigma with theta(u) = x_|u|u |u|:
    ||G||_L1 < (rho_r - ||xi||_L1 ||u_d||_Linf - rho_in) / (L_rho_r rho_r + B)
    H = b / (s - a_m), C = k D / (1 + k D), G = H (1 - C), xi = H C k_g,
    L_rho_r = max |d f / d u| on |u| <= rho_r (= 2 |x_|u|u| rho_r, with
    x_|u|u at its largest magnitude, i.e. the Reynolds number at 1 m/s),
    B = the disturbance bound |sigma| (tau_1e), rho_in = ||s H_x||_L1 rho_0
    (the initial-error term; 0 when the predictor starts at the measured speed).
The tool reports the smallest rho_r > ||xi|| ||u_d|| that satisfies it.

Heading, (7.74): ||G||_L1 L < 1 with H = (sI - A_m)^-1 B, C = omega k D /
(1 + omega k D), G = H (1 - C), L = max ||theta||_1. Checked (a) at the
Table 7.1 values (omega = k_n/t_n, L = ||theta_true||_1), which is where the
thesis' k_hd = 2500 satisfies it, and (b) over the firmware's projection box
(every omega in [omega_lo, omega_hi], L from the theta bounds), reported
for information: with k_hd = 2500 it does not hold there, and the k that
would make it hold is too large for the 10 Hz discrete filter loop.

The heading law limits its rudder inside D(s) to the steering gear's rate
(2.3 deg/s) and stops (35 deg) by clamping the filter input
(firmware/include/detune/l1_heading.h). While neither limit is reached the
clamp is inactive and the loop is the linear one checked here, with the same
k, omega_0, omega_n, A_m; when one is reached the loop is a saturated one,
which (7.74), a small-gain condition on the linear loop, does not cover.

Exit status 0 when (7.64) and (7.74)(a) hold, 1 otherwise. Needs numpy, scipy.
"""
import argparse
import math
import sys

import numpy as np
from scipy import signal


def l1_norm(num, den):
    """Integral of |impulse response| of num/den (strictly proper, stable)."""
    poles = np.roots(den)
    if np.any(poles.real >= 0.0):
        return math.inf
    slow = min(-poles.real)
    fast = max(abs(poles))
    t_end = 30.0 / slow
    n = int(min(2e6, max(2e4, 20.0 * fast * t_end)))
    t = np.linspace(0.0, t_end, n)
    _, y = signal.impulse((num, den), T=t)
    return float(np.trapezoid(np.abs(y), t))


def pmul(*ps):
    out = np.array([1.0])
    for p in ps:
        out = np.polymul(out, p)
    return out


def speed_check(a):
    m_tot = a.mass - a.added_mass
    b = 1.0 / m_tot
    kg = -a.a_m / b
    # D = (s + w0) / (s^2 + wn s); C = kD/(1+kD) = k (s + w0) / (s^2 + (wn + k) s + k w0)
    cden = np.array([1.0, a.omega_n + a.k, a.k * a.omega_0])
    cnum = a.k * np.array([1.0, a.omega_0])
    one_minus_c = np.array([1.0, a.omega_n, 0.0])  # s (s + wn) over cden
    h_den = np.array([1.0, -a.a_m])
    g = l1_norm(b * one_minus_c, pmul(h_den, cden))
    xi = l1_norm(kg * b * cnum, pmul(h_den, cden))
    # ITTC: |x_|u|u| is largest at the lowest Reynolds number used (u = 1 m/s).
    rn = max(1.0 * a.lpp / a.nu, 1e6)
    xuu = 0.5 * a.rho * a.wetted_surface * (1 + a.form_factor) * 0.075 / (math.log10(rn) - 2) ** 2
    rho_in = 0.0
    need = xi * a.ud_max + rho_in
    best = None
    for rho_r in np.linspace(need * 1.0001, need * 10.0, 20000):
        L = 2.0 * xuu * rho_r  # d/du of x|u|u |u| u on |u| <= rho_r
        rhs = (rho_r - xi * a.ud_max - rho_in) / (L * rho_r + a.sigma_bound)
        if g < rhs:
            best = (rho_r, rhs)
            break
    print("speed (7.64): a_m = %g, k = %g, omega_0 = %g, omega_n = %g" % (a.a_m, a.k, a.omega_0, a.omega_n))
    print("  ||G||_L1 = %.4e   ||xi||_L1 = %.6f   ||u_d||_inf = %g m/s   |x_|u|u|max = %.0f kg/m   B = %g N"
          % (g, xi, a.ud_max, xuu, a.sigma_bound))
    if best is None:
        print("  FAILS: no rho_r up to 10x ||xi|| ||u_d|| satisfies (7.64)")
        return False
    print("  holds with rho_r = %.4f m/s: ||G||_L1 = %.3e < %.3e" % (best[0], g, best[1]))
    return True


def heading_g(a, w):
    """||G||_L1 of the heading loop at input gain w."""
    h_den = np.array([1.0, -a.a_m2, -a.a_m1])  # H = [1, s]^T / (s^2 - am2 s - am1)
    wk = w * a.k
    cden = np.array([1.0, a.omega_n + wk, wk * a.omega_0])
    one_minus_c = np.array([1.0, a.omega_n, 0.0])  # (1 - C) = s (s + wn) / cden
    den = pmul(h_den, cden)
    g_psi = l1_norm(one_minus_c, den)
    g_r = l1_norm(np.polymul([1.0, 0.0], one_minus_c), den)
    return max(g_psi, g_r), g_psi, g_r


def heading_check(a):
    print("heading (7.74): a_m1 = %g, a_m2 = %g, k = %g, omega_0 = %g, omega_n = %g"
          % (a.a_m1, a.a_m2, a.k, a.omega_0, a.omega_n))
    # (a) the thesis' claim: the true parameters of Table 7.1.
    w_true = a.kn / a.tn
    theta_true = (-a.a_m1, -a.a_m2 - 1.0 / a.tn)
    L_true = abs(theta_true[0]) + abs(theta_true[1])
    g, gp, gr = heading_g(a, w_true)
    ok = g * L_true < 1.0
    print("  at the Table 7.1 values omega = k_n/t_n = %.4e, theta = (%.4f, %.4f), L = %.4f:"
          % (w_true, theta_true[0], theta_true[1], L_true))
    print("    ||G||_L1 = %.4f (psi row %.4f, r row %.4f), ||G|| L = %.4f: %s"
          % (g, gp, gr, g * L_true, "holds" if ok else "FAILS"))
    # (b) over the firmware's projection box (information: the condition of
    # the L1 theory proper, for every admissible omega and theta).
    L_box = abs(a.theta1_max) + abs(a.theta2_max)
    worst = 0.0
    for w in np.geomspace(a.omega_lo, a.omega_hi, 7):
        worst = max(worst, heading_g(a, w)[0] * L_box)
    print("  over the projection box (omega in [%.2e, %.2e], L = %.3f): max ||G|| L = %.3f: %s"
          % (a.omega_lo, a.omega_hi, L_box, worst, "holds" if worst < 1 else "does not hold"))
    if worst >= 1.0:
        # The gain that would make it hold at the smallest omega of the box.
        k_need = None
        for k in np.geomspace(a.k, 1000.0 * a.k, 60):
            b = argparse.Namespace(**vars(a))
            b.k = k
            if heading_g(b, a.omega_lo)[0] * L_box < 1.0:
                k_need = k
                break
        if k_need is not None:
            print("    it would need k >= %.0f (omega k dt = %.2f at omega_hi and dt = 0.1 s; the"
                  " discrete filter loop needs it well below 2)" % (k_need, k_need * a.omega_hi * 0.1))
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    # speed (dtn_l1_speed_default_params, Table 7.1)
    ap.add_argument("--mass", type=float, default=7.6654e7)
    ap.add_argument("--added-mass", type=float, default=-7.746e6)
    ap.add_argument("--rho", type=float, default=1025.0)
    ap.add_argument("--wetted-surface", type=float, default=11800.0)
    ap.add_argument("--form-factor", type=float, default=0.1)
    ap.add_argument("--lpp", type=float, default=281.0)
    ap.add_argument("--nu", type=float, default=1.519e-6)
    ap.add_argument("--a-m", type=float, default=-0.05)
    ap.add_argument("--k-sp", dest="k", type=float, default=3.0)
    ap.add_argument("--omega-0-sp", dest="omega_0", type=float, default=0.0167)
    ap.add_argument("--omega-n-sp", dest="omega_n", type=float, default=0.05)
    ap.add_argument("--ud-max", type=float, default=9.25, help="||u_d||_inf of Figure 7.13: 7 + 0.25 + 2 m/s")
    ap.add_argument("--sigma-bound", type=float, default=3.0e6, help="B: |tau_1e| bound, N (the sigmah box)")
    # heading (dtn_l1_heading_default_params)
    ap.add_argument("--a-m1", type=float, default=-0.01)
    ap.add_argument("--a-m2", type=float, default=-0.14)
    ap.add_argument("--k-hd", type=float, default=2500.0)
    ap.add_argument("--omega-0-hd", type=float, default=0.0667)
    ap.add_argument("--omega-n-hd", type=float, default=0.2)
    ap.add_argument("--theta1-max", type=float, default=0.1)
    ap.add_argument("--theta2-max", type=float, default=0.5)
    ap.add_argument("--omega-lo", type=float, default=0.25 * 0.1986 / 160.15,
                    help="smallest input gain k_n/t_n the condition must hold for (1/4 of Table 7.1)")
    ap.add_argument("--omega-hi", type=float, default=5.0e-3)
    ap.add_argument("--tn", type=float, default=-160.15)
    ap.add_argument("--kn", type=float, default=-0.1986)
    a = ap.parse_args()
    ok_s = speed_check(a)
    h = argparse.Namespace(a_m1=a.a_m1, a_m2=a.a_m2, k=a.k_hd, omega_0=a.omega_0_hd, omega_n=a.omega_n_hd,
                           theta1_max=a.theta1_max, theta2_max=a.theta2_max, omega_lo=a.omega_lo,
                           omega_hi=a.omega_hi, tn=a.tn, kn=a.kn)
    ok_h = heading_check(h)
    return 0 if (ok_s and ok_h) else 1


if __name__ == "__main__":
    sys.exit(main())
