"""Rolling resistance (`contactModel.rolling: "linear"`, PFC's rrlinear; docs/model-decisions.md "Rolling
resistance"; needs `tangential: "coulomb"`): per contact a moment M_r, +M_r on body j and -M_r on body i.

    M_r* = M_r,old - k_r (w_j - w_i) dt,   k_r = K_s Rbar^2,   |M_r| <= mu_r Rbar F_el   (laws.rolling_linear)

Its history rides beside the shear force (`ContactHistory.pair_rolling` / `wall_rolling`); a Burgers contact has
none (k_r = 0). Ledger: M_r^2/(2 k_r) in the strain (ledger.strain_energy), |M_r| |M_r* - M_r|/k_r in `slip` while
it slips, M_r times a driven body's or wall's spin in the boundary work. With rolling "none" nothing here runs.
"""
from __future__ import annotations

import numpy as np

from .contacts import contact_materials
from .history import previous_history
from .laws import rolling_linear, rolling_radius, rolling_stiffness, rolling_wall_radius


def rolling_parameters(scene, contacts) -> tuple[np.ndarray, np.ndarray]:
    """(mu_r, Rbar) per contact for the rolling resistance: mu_r the smaller of the two bodies' rollingFriction (a
    wall's material gives its own), Rbar = R_i R_j/(R_i + R_j) for disc pairs, R_i against a wall."""
    p = contacts.pair_count
    materials = scene.materials
    mu_r = materials.rolling_friction
    if mu_r is None:
        mu_r = np.zeros(len(materials.names))
    material_i, material_j = contact_materials(scene, contacts)
    r_i = scene.radius[contacts.i]
    rbar = np.concatenate([rolling_radius(r_i[:p], scene.radius[contacts.j[:p]]), rolling_wall_radius(r_i[p:])])
    return np.minimum(mu_r[material_i], mu_r[material_j]), rbar


def rolling_moments(scene, state, contacts, burgers: np.ndarray | None) -> dict:
    """Stage 2's rolling moments of every contact, as ContactForces fields (spin_i, spin_j, rolling_stiffness,
    rolling_moment, rolling_trial, rolling_slipping); {} with rolling "none". `burgers`: the Burgers contacts (no
    rolling resistance), None when there is none."""
    if scene.rolling != "linear":
        return {}
    p = contacts.pair_count
    history = state.history
    old_moment = previous_history(scene, history, history.pair_rolling, history.wall_rolling, contacts)
    mu_r, rbar = rolling_parameters(scene, contacts)
    kr = rolling_stiffness(contacts.ks, rbar)
    spin_i = state.spin[contacts.i]
    spin_j = np.concatenate([state.spin[contacts.j[:p]], scene.wall_spin[contacts.w[p:]]])
    if burgers is not None:  # a Burgers contact has no rolling resistance
        kr = np.where(burgers, 0.0, kr)
        mu_r = np.where(burgers, 0.0, mu_r)
    moment, slipping, moment_trial = rolling_linear(old_moment, (spin_j - spin_i) * state.dt, kr,
                                                    mu_r * rbar * contacts.elastic)
    return dict(spin_i=spin_i, spin_j=spin_j, rolling_stiffness=kr, rolling_moment=moment,
                rolling_trial=moment_trial, rolling_slipping=slipping)


def with_rolling_torques(forces, torque_i: np.ndarray, torque_j: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The contact torques with the rolling moment added: -M_r on i, +M_r on j (per contact, before the sums)."""
    if forces.rolling_moment is None:
        return torque_i, torque_j
    return torque_i - forces.rolling_moment, torque_j + forces.rolling_moment


def with_rolling_slip(forces, slip_each: np.ndarray) -> np.ndarray:
    """Per-contact slip work plus the rolling slip |M_r| |M_r* - M_r| / k_r while it slips (0 where k_r = 0)."""
    if forces.rolling_moment is None:
        return slip_each
    kr = forces.rolling_stiffness
    stiff = kr > 0
    rolling_slip = (np.abs(forces.rolling_moment) * np.abs(forces.rolling_trial - forces.rolling_moment)
                    / np.where(stiff, kr, 1.0))
    return slip_each + np.where(forces.rolling_slipping & stiff, rolling_slip, 0.0)


def with_rolling_power(forces, dot_i: np.ndarray, dot_j: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The boundary power terms of a contact's bodies plus the moment on each times its spin:
    (-(-M_r)) w_i on i, (-M_r) w_j on j (a driven disc or the wall)."""
    if forces.rolling_moment is None:
        return dot_i, dot_j
    return dot_i + forces.rolling_moment * forces.spin_i, dot_j - forces.rolling_moment * forces.spin_j
