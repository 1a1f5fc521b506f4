"""Critical time step (physics.md eq. 65; docs/model-decisions.md, "Critical time step").

For each free disc p: k_tran = sum over its contacts (K_n + K_s), k_rot = sum over its contacts K_s R_p^2
(K_s = 0 with tangential "none"). A free disc with no contact counts one contact: the largest (K_n + K_s) and,
separately, the largest K_s R_p^2 among a contact with a like disc (its own material) and a contact with each
wall's material. dt_crit = min over free discs of min(sqrt(m/k_tran), sqrt(I/k_rot)), a term with zero
stiffness left out; +inf without a free disc. With viscous damping the result is multiplied by
sqrt(1 + beta^2) - beta, beta the largest damping ratio of any material pair (physics.md's stability bound of the
damped oscillator; docs/model-decisions.md).
"""
from __future__ import annotations

import numpy as np

from .contacts import Contacts, sum_per_disc
from .laws import damping_ratio_from_restitution, series_stiffness
from .state import Scene


def critical_time_step(scene: Scene, contacts: Contacts) -> float:
    """dt_crit (s) from the contacts in force (stage 2's list); +inf without a free disc."""
    count = scene.particle_count
    free = scene.free
    if not free.any():
        return float("inf")
    radius_sq = scene.radius ** 2
    j_disc = np.where(contacts.j >= 0, contacts.j, 0)
    translational = contacts.kn + contacts.ks
    k_tran = sum_per_disc(count, contacts, translational, translational)
    k_rot = sum_per_disc(count, contacts, contacts.ks * radius_sq[contacts.i], contacts.ks * radius_sq[j_disc])
    ones = np.ones(contacts.count)
    contact_count = sum_per_disc(count, contacts, ones, ones)

    lonely = free & (contact_count == 0)
    if lonely.any():
        materials = scene.materials
        material = scene.disc_material[lonely]
        kn_own = materials.normal_stiffness[material]
        ks_own = materials.shear_stiffness[material]
        coulomb = scene.tangential == "coulomb"
        best_shear = series_stiffness(ks_own, ks_own) if coulomb else np.zeros(material.size)
        best_tran = series_stiffness(kn_own, kn_own) + best_shear
        for wall_material in np.unique(scene.wall_material):
            kn_wall = series_stiffness(kn_own, materials.normal_stiffness[wall_material])
            ks_wall = (series_stiffness(ks_own, materials.shear_stiffness[wall_material]) if coulomb
                       else np.zeros(material.size))
            best_tran = np.maximum(best_tran, kn_wall + ks_wall)
            best_shear = np.maximum(best_shear, ks_wall)
        k_tran = k_tran.copy()
        k_rot = k_rot.copy()
        k_tran[lonely] = best_tran
        k_rot[lonely] = best_shear * radius_sq[lonely]

    mass, inertia = scene.mass[free], scene.inertia[free]
    k_tran, k_rot = k_tran[free], k_rot[free]
    translation = np.where(k_tran > 0, np.sqrt(mass / np.where(k_tran > 0, k_tran, 1.0)), np.inf)
    rotation = np.where(k_rot > 0, np.sqrt(inertia / np.where(k_rot > 0, k_rot, 1.0)), np.inf)
    return float(np.min(np.minimum(translation, rotation))) * damping_factor(scene)


def damping_factor(scene: Scene) -> float:
    """sqrt(1 + beta^2) - beta for the largest pair damping ratio, beta(min(e_a, e_b)); 1 without damping."""
    if scene.damping != "viscous":
        return 1.0
    e = scene.materials.restitution
    beta = float(np.max(damping_ratio_from_restitution(np.minimum.outer(e, e))))
    return float(np.sqrt(1.0 + beta * beta) - beta)
