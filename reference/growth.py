"""Radius expansion of graded assemblies with a target porosity (docs/model-decisions.md "Graded assemblies",
"Expansion"): stage 0 of each step gives the growing discs their radii and masses; the energy ledger starts at step
N_e. Without a growing group (`Scene.growth` None) the scene is used as it is.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .laws import mass_and_inertia
from .state import Scene


def grown_scene(scene: Scene, n: int) -> Scene:
    """Stage 0 of step n (docs/model-decisions.md "Graded assemblies", "Expansion"): each disc of a grading group with
    a target porosity takes R = r' + (r - r') n / N_e for n < N_e and exactly r from n = N_e on, its mass, moment of
    inertia and inverse mass recomputed from R (density fixed); the other discs keep theirs."""
    growth = scene.growth
    if growth is None:
        return scene
    growing = growth.growing
    steps = np.where(growing, growth.steps, 1)
    partial = growing & (n < growth.steps)
    radius = np.where(partial, growth.start + (growth.final - growth.start) * float(n) / steps,
                      np.where(growing, growth.final, scene.radius))
    mass, inertia = mass_and_inertia(scene.mass_model, growth.density, radius, scene.thickness)
    mass = np.where(growing, mass, scene.mass)
    inertia = np.where(growing, inertia, scene.inertia)
    update = growing & ~scene.driven
    with np.errstate(divide="ignore"):
        inv_mass = np.where(update, 1.0 / mass, scene.inv_mass)
        inv_inertia = np.where(update, 1.0 / inertia, scene.inv_inertia)
    return replace(scene, radius=radius, mass=mass, inertia=inertia, inv_mass=inv_mass, inv_inertia=inv_inertia)



def ledger_started(scene: Scene, n: int) -> bool:
    """The energy ledger starts at step N_e with a radius expansion (at step 0 without one)."""
    return scene.growth is None or n >= scene.growth.ledger_start

