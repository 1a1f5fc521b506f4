"""Critical time step (physics.md eq. 65; docs/model-decisions.md, "Critical time step").

For each free disc p: k_tran = sum over its contacts (K_n + K_s), k_rot = sum over its contacts K_s R_p^2
(K_s = 0 with tangential "none"), plus k_r = K_s Rbar^2 per contact with rolling resistance (rolling "linear";
a lone disc's one contact then takes the largest K_s R_p^2 + k_r, Rbar = R_p/2 for a like disc, R_p for a wall). A free disc with no contact counts one contact: the largest (K_n + K_s) and,
separately, the largest K_s R_p^2 among a contact with a like disc (its own material) and a contact with each
wall's material. dt_crit = min over free discs of min(sqrt(m/k_tran), sqrt(I/k_rot)), a term with zero
stiffness left out; +inf without a free disc. With viscous damping the result is multiplied by
sqrt(1 + beta^2) - beta, beta the largest damping ratio of any material pair (physics.md's stability bound of the
damped oscillator; docs/model-decisions.md).

Per contact type (`contactTypes`) a contact's own K_n, K_s count (a lone disc: a like disc with discDisc, each wall
material with discWall), and the damping factor takes the largest beta of either type. A Burgers contact counts its
Maxwell stiffnesses K_m,n + K_m,s and K_m,s R_p^2 (no rolling stiffness); a lone disc's Burgers candidates likewise.

Hertz-Mindlin (docs/model-decisions.md "Hertz-Mindlin"): a contact counts its tangent stiffness K_t and its Mindlin
K_s at max(delta, 0.01 min(R_i, R_j)) (0.01 R_i against a wall). A free disc with no contact counts one at the reference
overlap delta_ref = 0.01 R_p: the stiffest of a like disc (R* = R_p, its own G and nu) and of each wall material
(R* = 2 R_p, G and nu the means of the disc's and the wall's).

Clumps (docs/model-decisions.md "Clumps"): members are not free discs; each clump b counts instead, from its members'
sums over their contacts, k_tran_b = sum_k k_tran_k and k_rot_b = sum_k (k_tran_k rho_k^2 + k_rot_k) (rho_k the
member's reach), or, with no contact on any member, the largest member's lone contact (clumps.clump_critical_steps).
"""
from __future__ import annotations

import numpy as np

from .bonds import bond_stiffness
from .clumps import clump_critical_steps
from .contacts import Contacts, burgers_parameters, contact_materials, linear_pair_parameters, sum_per_disc
from .laws import (damping_ratio_from_restitution, hertz_effective_radius, hertz_mindlin, hertz_wall_radius, mean,
                   rolling_stiffness)
from .rolling import rolling_parameters
from .state import Scene


def _sum_with_bonds(count, contacts, value_i, value_j, bond_i, bond_j, bond_value_i, bond_value_j):
    """Per-disc sums: the contacts' terms in contact order (as `sum_per_disc`), then the bonds' in bond order (for
    a bond: i's term, then j's)."""
    p = contacts.pair_count
    index = np.concatenate([np.stack([contacts.i[:p], contacts.j[:p]], axis=1).reshape(-1), contacts.i[p:],
                            np.stack([bond_i, bond_j], axis=1).reshape(-1)])
    value = np.concatenate([np.stack([value_i[:p], value_j[:p]], axis=1).reshape(-1), value_i[p:],
                            np.stack([bond_value_i, bond_value_j], axis=1).reshape(-1)])
    return np.bincount(index, weights=value, minlength=count)[:count].astype(np.float64)


def critical_time_step(scene: Scene, contacts: Contacts, bond_intact: np.ndarray | None = None) -> float:
    """dt_crit (s) from the contacts in force (stage 2's list) and the intact bonds (`bond_intact`, default all of
    the scene's bonds; docs/model-decisions.md "Bonds"); +inf without a free disc.

    Each intact bond adds, for each of its discs p: a contact bond K_n + K_s to k_tran and K_s R_p^2 to k_rot; a
    parallel bond (kb_n + kb_s) A and kb_s A R_p^2 + kb_n Ib. A free disc with no contact (bonds do not count) adds
    its one lone contact on top of its bonds'."""
    count = scene.particle_count
    free = scene.free
    if not free.any() and scene.clumps is None:
        return float("inf")
    radius_sq = scene.radius ** 2
    j_disc = np.where(contacts.j >= 0, contacts.j, 0)
    if scene.normal == "hertz":
        contact_kt, contact_ks = _hertz_contact_stiffness(scene, contacts)
    else:
        contact_kt, contact_ks = contacts.kn, contacts.ks
    translational = contact_kt + contact_ks
    rot_i, rot_j = contact_ks * radius_sq[contacts.i], contact_ks * radius_sq[j_disc]
    rolling = scene.rolling == "linear"
    if rolling:  # each contact's rolling stiffness k_r = K_s Rbar^2 joins k_rot of each of its discs
        _, rbar = rolling_parameters(scene, contacts)
        kr = rolling_stiffness(contact_ks, rbar)
        if contacts.burgers is not None:  # a Burgers contact has no rolling resistance
            kr = np.where(contacts.burgers, 0.0, kr)
        rot_i, rot_j = rot_i + kr, rot_j + kr
    bonded = scene.bonds is not None
    if bonded:
        intact = np.ones(scene.bonds.count, dtype=bool) if bond_intact is None else bond_intact
        bond_i, bond_j, bond_tran, bond_rot_i, bond_rot_j = bond_stiffness(scene, intact)
        k_tran = _sum_with_bonds(count, contacts, translational, translational, bond_i, bond_j, bond_tran, bond_tran)
        k_rot = _sum_with_bonds(count, contacts, rot_i, rot_j, bond_i, bond_j, bond_rot_i, bond_rot_j)
    else:
        k_tran = sum_per_disc(count, contacts, translational, translational)
        k_rot = sum_per_disc(count, contacts, rot_i, rot_j)
    ones = np.ones(contacts.count)
    contact_count = sum_per_disc(count, contacts, ones, ones)

    lonely = free & (contact_count == 0)
    if lonely.any():
        # rolling "none": the largest K_s R_p^2; rolling "linear": the largest K_s R_p^2 + k_r
        best_tran, lone_rot = _lone_stiffness(scene, lonely)
        k_tran = k_tran.copy()
        k_rot = k_rot.copy()
        if bonded:  # on top of the disc's bonds (its contact sums are 0: it has no contact)
            k_tran[lonely] = k_tran[lonely] + best_tran
            k_rot[lonely] = k_rot[lonely] + lone_rot
        else:
            k_tran[lonely] = best_tran
            k_rot[lonely] = lone_rot

    # clumps (docs "Clumps", "Critical time step"): each body from its members' sums, before the lone-disc rule
    bodies = clump_critical_steps(scene, k_tran, k_rot, contact_count, lambda mask: _lone_stiffness(scene, mask))
    mass, inertia = scene.mass[free], scene.inertia[free]
    k_tran, k_rot = k_tran[free], k_rot[free]
    translation = np.where(k_tran > 0, np.sqrt(mass / np.where(k_tran > 0, k_tran, 1.0)), np.inf)
    rotation = np.where(k_rot > 0, np.sqrt(inertia / np.where(k_rot > 0, k_rot, 1.0)), np.inf)
    candidates = np.minimum(translation, rotation)
    if bodies is not None:
        candidates = np.concatenate([candidates, bodies])
        if candidates.size == 0:
            return float("inf")
    return float(np.min(candidates)) * damping_factor(scene)


def _lone_stiffness(scene: Scene, lonely: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(k_tran, k_rot) of the one contact a disc with no contact counts, for the discs of the mask: the largest
    K_n + K_s (K_t + K_s with Hertz) and the largest K_s R_p^2 (+ k_r with rolling resistance) of its candidates."""
    if scene.normal == "hertz":
        best_tran, best_shear, best_rot = _lone_hertz_stiffness(scene, lonely)
    else:
        best_tran, best_shear, best_rot = _lone_linear_stiffness(scene, lonely)
    return best_tran, (best_rot if scene.rolling == "linear" else best_shear * scene.radius[lonely] ** 2)


HERTZ_REFERENCE_OVERLAP = 0.01  # delta_ref / R_p of a lone disc's one contact (Hertz-Mindlin)


def _hertz_contact_stiffness(scene: Scene, contacts: Contacts) -> tuple[np.ndarray, np.ndarray]:
    """(K_t, K_s) of each Hertz contact for the estimate, at max(delta, delta_ref), delta_ref = 0.01 min(R_i, R_j)
    (0.01 R_i against a wall): a shallow contact never counts as no stiffness (docs/model-decisions.md)."""
    p = contacts.pair_count
    i = contacts.i
    m = scene.materials
    mat_i, mat_j = contact_materials(scene, contacts)
    g = mean(m.shear_modulus[mat_i], m.shear_modulus[mat_j])
    nu = mean(m.poisson_ratio[mat_i], m.poisson_ratio[mat_j])
    r_i = scene.radius[i]
    r_j = scene.radius[contacts.j[:p]]
    radius_eff = np.concatenate([hertz_effective_radius(r_i[:p], r_j), hertz_wall_radius(r_i[p:])])
    smaller = np.concatenate([np.minimum(r_i[:p], r_j), r_i[p:]])
    delta = np.maximum(contacts.overlap, HERTZ_REFERENCE_OVERLAP * smaller)
    return hertz_reference_stiffness(g, nu, radius_eff, delta, scene.tangential == "coulomb")


def _lone_rotational(ks, radius, rbar):
    """K_s R_p^2 + k_r, k_r = K_s Rbar^2: a lone disc's one contact in k_rot with rolling resistance."""
    return ks * radius * radius + rolling_stiffness(ks, rbar)


def _lone_candidate(scene: Scene, material, other, kind: str, radius, rbar):
    """(K_n + K_s, K_s, K_s R_p^2 + k_r) of a lone disc's candidate contact with a body of material `other` (linear
    law): the contact's own values (`contactTypes` of `kind` included); a Burgers pair's Maxwell stiffnesses
    K_m,n + K_m,s and K_m,s R_p^2 (no rolling resistance) (docs/model-decisions.md "Burgers contacts")."""
    coulomb = scene.tangential == "coulomb"
    kn, ks, _, _ = linear_pair_parameters(scene, material, other, kind)
    rot = _lone_rotational(ks, radius, rbar)
    if scene.has_burgers:
        burgers, params = burgers_parameters(scene, material, other)
        kn = np.where(burgers, params[:, 0], kn)
        if coulomb:
            ks = np.where(burgers, params[:, 4], ks)
        rot = np.where(burgers, ks * radius * radius, rot)
    return kn + ks, ks, rot


def _lone_linear_stiffness(scene: Scene, lonely: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Largest K_n + K_s, largest K_s and largest K_s R_p^2 + k_r (rolling: like disc Rbar = R_p/2, wall
    Rbar = R_p) of the lonely discs' possible contacts (linear law): a like disc (its own material and radius,
    with `contactTypes.discDisc`) and each wall material (with `contactTypes.discWall`); Burgers pairs count their
    Maxwell stiffnesses."""
    material = scene.disc_material[lonely]
    radius = scene.radius[lonely]
    best_tran, best_shear, best_rot = _lone_candidate(scene, material, material, "discDisc", radius, radius / 2.0)
    for wall_material in np.unique(scene.wall_material):
        tran, shear, rot = _lone_candidate(scene, material, np.full(material.size, wall_material), "discWall",
                                           radius, radius)
        best_tran = np.maximum(best_tran, tran)
        best_shear = np.maximum(best_shear, shear)
        best_rot = np.maximum(best_rot, rot)
    return best_tran, best_shear, best_rot


def hertz_reference_stiffness(shear_modulus, poisson, radius_eff, delta, coulomb: bool):
    """(K_t, K_s) of a Hertz-Mindlin contact at overlap delta (K_s = 0 without coulomb)."""
    _, tangent, shear = hertz_mindlin(delta, shear_modulus, poisson, radius_eff, coulomb)
    return tangent, shear


def _lone_hertz_stiffness(scene: Scene, lonely: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Largest K_t + K_s, largest K_s and largest K_s R_p^2 + k_r (like disc Rbar = R_p/2, wall Rbar = R_p) of the
    lonely discs' possible contacts at delta_ref = 0.01 R_p (Hertz)."""
    materials = scene.materials
    material = scene.disc_material[lonely]
    radius = scene.radius[lonely]
    delta = HERTZ_REFERENCE_OVERLAP * radius
    coulomb = scene.tangential == "coulomb"
    g_own, nu_own = materials.shear_modulus[material], materials.poisson_ratio[material]
    # a like disc: R* = 2 R R / (R + R) = R_p, its own G and nu
    kt, ks = hertz_reference_stiffness(g_own, nu_own, radius, delta, coulomb)
    best_tran, best_shear = kt + ks, ks
    best_rot = _lone_rotational(ks, radius, radius / 2.0)
    for wall_material in np.unique(scene.wall_material):
        kt, ks = hertz_reference_stiffness(mean(g_own, materials.shear_modulus[wall_material]),
                                           mean(nu_own, materials.poisson_ratio[wall_material]),
                                           2.0 * radius, delta, coulomb)
        best_tran = np.maximum(best_tran, kt + ks)
        best_shear = np.maximum(best_shear, ks)
        best_rot = np.maximum(best_rot, _lone_rotational(ks, radius, radius))
    return best_tran, best_shear, best_rot


def damping_factor(scene: Scene) -> float:
    """sqrt(1 + beta^2) - beta for the largest damping ratio of either contact type; 1 without damping.

    A type whose restitution `contactTypes` gives has beta(that e); otherwise its largest pair value
    beta(min(e_a, e_b)) over all pairs a, b of the scene's materials (docs/model-decisions.md "Critical time step"
    and "Contacts", "Per contact type")."""
    if scene.damping != "viscous":
        return 1.0
    e = scene.materials.restitution
    material_beta = float(np.max(damping_ratio_from_restitution(np.minimum.outer(e, e))))
    betas = []
    for kind in (scene.contact_types.disc_disc, scene.contact_types.disc_wall):
        given = kind.restitution
        betas.append(material_beta if given is None else float(damping_ratio_from_restitution(given)))
    beta = max(betas)
    return float(np.sqrt(1.0 + beta * beta) - beta)
