"""The 1-DOF roll model (4.10)/(6.6) as a scenario sets it up, seen from the tools.

    m44 phi'' + d44 phi' + [k44 + k_phi_t cos(theta + alpha_phi)] phi + k_phi3 phi^3 = 0

`effective_scenario()` asks `detune scenario` for every key of a scenario with its
overrides; `reduced_roll_params()` takes the reduced plant's coefficients from it:
m44 from `plant.m44`, and k44, k_phi_t, alpha_phi, k_phi3, d44 from scenario keys
where the schema has them, else the reduced plant's compiled-in Table 6.1 values
(plant/include/detune/plant/reduced_ship_params.hpp). k_phi_t is given at the
reference wave amplitude (2.5 m, Table 6.1) and scales with zeta0 as in the plant
(docs/choices.md). Wave numbers follow the plant's regular wave: deep water,
k_w = 2 pi / lambda, omega_0 = sqrt(g k_w), omega_e = omega_0 - k_w u cos(beta_w - psi)
(7.16).
"""
from __future__ import annotations

import math
import os
import subprocess
import tomllib

GRAVITY = 9.81  # m/s^2, the plant's (reduced_ship_params.hpp, Table 7.1)

# The reduced plant's reference_wave_amplitude (reduced_ship_params.hpp, no scenario key):
# plant.k_phi_t and plant.direct_roll_moment are given at this wave amplitude.
REFERENCE_WAVE_AMPLITUDE = 2.5  # m
# The scenario keys of the coefficients of (4.10)/(4.11) (every one is in the schema).
PARAM_KEYS = {"m44": "plant.m44", "d44": "plant.d44", "k44": "plant.k44", "k_phi_t": "plant.k_phi_t",
              "alpha_phi": "plant.alpha_phi", "k_phi3": "plant.k_phi3"}


def effective_scenario(detune: str, scenario: str, sets: dict | None = None) -> dict:
    """Every key of SCENARIO with the overrides applied (`detune scenario`), as a nested dict."""
    cmd = [detune, "scenario", scenario]
    for k, v in (sets or {}).items():
        cmd += ["--set", f"{k}={v}"]
    try:
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, check=False)
    except OSError as e:
        raise RuntimeError(f"cannot run {detune}: {e}") from None
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed: {proc.stderr.strip()}")
    return tomllib.loads(proc.stdout)


def schema_keys(detune: str) -> set[str]:
    """The scenario keys this detune binary knows (`detune keys`)."""
    proc = subprocess.run([detune, "keys"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, check=True)
    keys = set()
    for line in proc.stdout.splitlines():
        if line.startswith("| `"):
            keys.add(line.split("`")[1])
    return keys


def get(eff: dict, key: str, default=None):
    node = eff
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return default
        node = node[part]
    return node


def wave_numbers(eff: dict) -> tuple[float, float]:
    """(omega_0 [rad/s], k_w [rad/m]) of the scenario's regular wave."""
    length = float(get(eff, "waves.length"))
    kw = 2.0 * math.pi / length
    return math.sqrt(GRAVITY * kw), kw


def encounter_frequency(eff: dict, u: float, heading_deg: float | None = None) -> float:
    """(7.16): omega_e = omega_0 - k_w u cos(beta_w - psi) for the scenario's wave."""
    w0, kw = wave_numbers(eff)
    psi = math.radians(get(eff, "ship.heading_deg") if heading_deg is None else heading_deg)
    beta = math.radians(get(eff, "waves.direction_deg"))
    return w0 - kw * u * math.cos(beta - psi)


def speed_for_encounter(eff: dict, omega_e: float, heading_deg: float | None = None) -> float:
    """The surge speed that gives omega_e at the scenario's heading ((7.16) inverted)."""
    w0, kw = wave_numbers(eff)
    psi = math.radians(get(eff, "ship.heading_deg") if heading_deg is None else heading_deg)
    c = -math.cos(math.radians(get(eff, "waves.direction_deg")) - psi)
    if abs(c) < 1e-9:
        raise ValueError("beam seas: the speed does not change omega_e")
    return (omega_e - w0) / (kw * c)


def wavelength_for_encounter(eff: dict, omega_e: float, u: float | None = None,
                             heading_deg: float | None = None) -> float:
    """The deep-water wave length that gives omega_e at speed u (default the scenario's):
    omega_e = sqrt(g k) + k u c with c = -cos(beta_w - psi), a quadratic in sqrt(k)."""
    u = float(get(eff, "ship.speed")) if u is None else u
    psi = math.radians(get(eff, "ship.heading_deg") if heading_deg is None else heading_deg)
    uc = -u * math.cos(math.radians(get(eff, "waves.direction_deg")) - psi)
    g = GRAVITY
    if abs(uc) < 1e-12:
        s = omega_e / math.sqrt(g)
    else:
        disc = g + 4.0 * uc * omega_e
        if disc < 0.0:
            raise ValueError(f"omega_e = {omega_e} rad/s is not reachable at u = {u} m/s in these seas")
        s = (-math.sqrt(g) + math.sqrt(disc)) / (2.0 * uc)
    if s <= 0.0:
        raise ValueError(f"omega_e = {omega_e} rad/s is not reachable at u = {u} m/s in these seas")
    return 2.0 * math.pi / (s * s)


def reduced_roll_params(eff: dict) -> dict:
    """The coefficients of (4.10) the reduced plant runs with for this effective scenario,
    k_phi_t scaled to the scenario's wave amplitude (key `k_phi_t_zeta`)."""
    p = {name: float(get(eff, key)) for name, key in PARAM_KEYS.items()}
    p["reference_wave_amplitude"] = REFERENCE_WAVE_AMPLITUDE
    zeta0 = float(get(eff, "waves.amplitude"))
    p["zeta0"] = zeta0
    p["k_phi_t_zeta"] = p["k_phi_t"] * zeta0 / p["reference_wave_amplitude"]
    p["omega_phi"] = math.sqrt(p["k44"] / p["m44"])
    return p


def default_detune() -> str:
    """build/bin/detune of this repository, the tools' one default (sweep.DEFAULT_DETUNE)."""
    from detune_tools import sweep  # tools/sweep.py, beside this file

    return sweep.DEFAULT_DETUNE
