"""Constant cohesion (`contactModel.cohesion: "constant"`; docs/model-decisions.md "Cohesion").

While a contact overlaps, a pull F_c acts on it, after the no-pull clip of the spring-dashpot:
    F_n = max(F_el - c_n v_n, 0) - F_c,  F_c = min(F_c,i, F_c,j)   (materials' `cohesion`, N; a wall's material too)
Its potential U = -F_c delta joins the strain energy; the dashpot's work stays that of the spring-dashpot force.
"""
from __future__ import annotations

import numpy as np

from .state import Scene


def contact_cohesion(scene: Scene, material_i: np.ndarray, material_j: np.ndarray) -> np.ndarray:
    """F_c (N) per contact: the smaller of its two bodies' `cohesion` (0 for a material without it)."""
    table = scene.materials.cohesion
    if table is None:
        return np.zeros(material_i.shape[0])
    return np.minimum(table[material_i], table[material_j])


def cohesion_pull(spring_dashpot: np.ndarray, cohesion: np.ndarray) -> np.ndarray:
    """F_n = (the clipped spring-dashpot force) - F_c (N, compression positive)."""
    return spring_dashpot - cohesion


def cohesion_energy(cohesion: np.ndarray, overlap: np.ndarray) -> float:
    """sum over contacts of U = -F_c delta (J)."""
    return float(-np.sum(cohesion * overlap))
