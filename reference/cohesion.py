"""Constant cohesion (`contactModel.cohesion: "constant"`; docs/model-decisions.md "Cohesion").

While a contact overlaps, a pull F_c acts on it, after the no-pull clip of the spring-dashpot:
    F_n = max(F_el - c_n v_n, 0) - F_c,  F_c = min(F_c,i, F_c,j)   (materials' `cohesion`, N; a wall's material too)
Its potential U = -F_c delta joins the strain energy; the dashpot's work stays that of the spring-dashpot force.
The kernels (the pull, its energy) are `laws.cohesion_constant` and `laws.cohesion_energy`; here the per-contact F_c.
"""
from __future__ import annotations

import numpy as np

from .contacts import contact_materials
from .laws import cohesion_constant
from .state import Scene


def contact_cohesion(scene: Scene, material_i: np.ndarray, material_j: np.ndarray) -> np.ndarray:
    """F_c (N) per contact: the smaller of its two bodies' `cohesion` (0 for a material without it)."""
    table = scene.materials.cohesion
    if table is None:
        return np.zeros(material_i.shape[0])
    return np.minimum(table[material_i], table[material_j])


def with_cohesion(scene: Scene, contacts, fn: np.ndarray) -> tuple[np.ndarray, dict]:
    """Stage 2's F_n with the pull (`laws.cohesion_constant`) and the ContactForces field `cohesion` (F_c per
    contact); unchanged and {} without `contactModel.cohesion`. A wall's material counts as the disc's partner."""
    if scene.cohesion != "constant":
        return fn, {}
    pull = contact_cohesion(scene, *contact_materials(scene, contacts))
    return cohesion_constant(fn, pull), dict(cohesion=pull)
