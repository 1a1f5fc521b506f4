"""Applied loads (`load: [F_x, F_y]` on a disc of a `list` group, N; PFC's force-app; docs/model-decisions.md
"Bodies" and "Energy ledger"): a free disc's force sum starts at its F_load, before the bonds' and the contacts'
terms (forces.sum_loads), so local damping, the ratio's numerator, the guards and the integration see
F_contact + F_load; the ratio's denominator is the contacts' (and bonds') forces only. Their work
F_load . v(t + dt/2) dt joins the step's boundary work. `Scene.load` is None without loads: nothing here acts.
"""
from __future__ import annotations

import numpy as np

from .state import Scene


def applied_loads(scene: Scene) -> np.ndarray | None:
    """The loads this step applies (N, 2): the scene's `load` on the free discs, 0 on the others (a driven disc
    never carries one; a removed disc, driven in the step's effective scene, carries none any more). None for a
    scene without loads."""
    if scene.load is None:
        return None
    return np.where(scene.free[:, None], scene.load, 0.0)


def with_load_work(scene: Scene, boundary, new_velocity: np.ndarray, dt: float):
    """The step's boundary work plus sum over loaded free discs F_load . v(t + dt/2) dt (booked with step n's other
    work, so the ledger of step n holds F_load . (x(t_n) - x(t_0))). Unchanged without loads."""
    load = applied_loads(scene)
    if load is None:
        return boundary
    loaded = scene.free & np.any(load != 0.0, axis=1)
    v = new_velocity[loaded]
    return boundary + np.sum((load[loaded, 0] * v[:, 0] + load[loaded, 1] * v[:, 1]) * dt)
