"""Contact-law kernels: pure functions over arrays of contacts (one entry per contact), float64.

Sign conventions (physics.md): compression positive; n points from body i to body j; t = (-n_y, n_x);
v_n = v_rel . n (> 0 opening), v_s = v_rel . t, v_rel = (velocity of j) - (velocity of i) at the contact point.
The force on j is F_n n + F_s t, the force on i its opposite.
"""
from __future__ import annotations

import numpy as np


def series_stiffness(k_i, k_j):
    """K = k_i k_j / (k_i + k_j): two per-body stiffnesses (N/m, > 0) in series (physics.md, seed eq. 4-7)."""
    return k_i * k_j / (k_i + k_j)


def effective_mass(inv_mass_i, inv_mass_j):
    """m = 1 / (1/m_i + 1/m_j), with 1/m = 0 for a wall or a driven disc (docs/model-decisions.md)."""
    return 1.0 / (inv_mass_i + inv_mass_j)


def damping_ratio_from_restitution(restitution):
    """beta = -ln e / sqrt(ln^2 e + pi^2), e in (0, 1]; beta = 0 for e = 1 (seed eq. 24 with its sign fixed).

    It is the inverse of e = exp(-beta pi / sqrt(1 - beta^2)), the restitution of a linear spring-dashpot that
    is allowed to pull (the contact ends when the overlap returns to zero).
    """
    log_e = np.log(np.asarray(restitution, dtype=np.float64))
    beta = -log_e / np.sqrt(log_e * log_e + np.pi * np.pi)
    return beta + 0.0  # turns -0.0 (e = 1) into +0.0


def dashpot_coefficient(beta, stiffness, mass):
    """c = 2 beta sqrt(K m) (N s/m), the viscous dashpot of a contact (physics.md, seed eq. 19-23)."""
    return 2.0 * beta * np.sqrt(stiffness * mass)


def normal_linear(kn, cn, delta, vn, no_pull=True):
    """F_n = K_n delta - c_n v_n, clipped at 0 when `no_pull` (unbonded contacts do not pull; seed eq. 17).

    kn: N/m; cn: N s/m; delta: overlap m (>= 0 in contact); vn: m/s, > 0 opening. Returns F_n in N.
    `no_pull=False` exists only for tests that measure the unclipped spring-dashpot.
    """
    fn = kn * delta - cn * vn
    if no_pull:
        fn = np.maximum(fn, 0.0)
    return fn


def tangential_coulomb(ks, cs, mu, kn, delta, vs, shear_old, dt):
    """Incremental elastic shear force capped by Coulomb friction (physics.md; seed eq. 8-10, 18).

    trial F_s* = F_s_old - K_s v_s dt; cap C = mu K_n delta (the elastic normal force, as PFC's linear model);
    |F_s*| > C: F_s = sign(F_s*) C, sliding; else F_s = F_s*, sticking.
    The stored (elastic) part is F_s; the applied shear is F_s - c_s v_s while sticking, F_s while sliding
    (the dashpot is off while sliding, so friction never exceeds the cap).

    Returns (stored F_s, applied shear, sliding mask, trial F_s*), all per contact, N.
    """
    trial = shear_old - ks * vs * dt
    cap = mu * kn * delta
    sliding = np.abs(trial) > cap
    stored = np.where(sliding, np.sign(trial) * cap, trial)
    applied = np.where(sliding, stored, stored - cs * vs)
    return stored, applied, sliding, trial


def tangential_none(count):
    """No shear force and no history: `tangential: "none"`. Same outputs as `tangential_coulomb`."""
    zeros = np.zeros(count)
    return zeros, zeros.copy(), np.zeros(count, dtype=bool), zeros.copy()
