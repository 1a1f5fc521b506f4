"""Guards (docs/model-decisions.md "Guards"): the checks that stop a run before anything of a step moves, and
`guards.outside: "remove"`, which takes discs outside the domain out of the run at the start of a step.

The checks (check_guards), after stage 2, in this order: per disc in id order a non-finite force, moment, predicted
velocity or spin, position or angle; then the first contact deeper than `maxOverlap` of the smaller radius; then
the first disc whose predicted step exceeds `maxTravel` of its radius; then the first disc outside the domain. A stop
raises SimulationError; the state kept is the start of the stopping step, its bond breaks stay booked.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .state import Scene, SimulationError, State


def check_guards(scene: Scene, state: State, contacts, loads, bond_breaks: tuple = ()) -> None:
    """The step guards, before anything moves; raises SimulationError (carrying `bond_breaks`, the breaks of this
    step, which stay booked).

    Order: per disc in id order, a non-finite force, moment, predicted velocity or spin, position or angle (a tiny
    disc's moment of inertia can underflow, 1/I = inf, and 0 * inf is NaN); then the first
    contact (in contact order) deeper than max_overlap of the smaller radius; then the first disc whose predicted
    step (v + (F/m + g) dt for free discs, its velocity for driven ones) exceeds max_travel of its radius; then the
    first disc outside the domain.
    """
    try:
        _check(scene, state, contacts, loads)
    except SimulationError as stop:
        stop.bond_breaks = bond_breaks
        raise


def _check(scene: Scene, state: State, contacts, loads) -> None:
    g = scene.guards
    dt = state.dt
    free = scene.free
    predicted = state.velocity + np.where(free[:, None], loads.force * scene.inv_mass[:, None]
                                          + scene.gravity[None, :], 0.0) * dt
    with np.errstate(invalid="ignore"):
        predicted_spin = state.spin + np.where(free, loads.moment * scene.inv_inertia, 0.0) * dt
    values = np.column_stack([loads.force, loads.moment, predicted, predicted_spin, state.position, state.angle])
    active = ~scene.removed if scene.removed is not None else np.ones(scene.particle_count, dtype=bool)
    bad = np.flatnonzero(~np.all(np.isfinite(values), axis=1) & active)
    at = f"step {state.step} (t = {state.time:.6g} s)"
    if bad.size:
        raise SimulationError("non-finite", state.step, int(bad[0]),
                              f"{at}: the force, velocity, spin, position or angle of disc {int(bad[0])} is not finite")
    if contacts.count:
        partner_radius = np.where(contacts.j >= 0, scene.radius[np.where(contacts.j >= 0, contacts.j, 0)], np.inf)
        smaller = np.minimum(scene.radius[contacts.i], partner_radius)
        deep = np.flatnonzero(contacts.overlap > g.max_overlap * smaller)
        if deep.size:
            k = int(deep[0])
            raise SimulationError("overlap", state.step, int(contacts.i[k]),
                                  f"{at}: overlap of {contacts.overlap[k] / smaller[k]:.3f} of the smaller radius "
                                  f"(guards.maxOverlap = {g.max_overlap}); dt = {dt:.3e} s")
    travel = np.hypot(predicted[:, 0], predicted[:, 1]) * dt / scene.radius
    far = np.flatnonzero((travel > g.max_travel) & active)
    if far.size:
        raise SimulationError("travel", state.step, int(far[0]),
                              f"{at}: disc {int(far[0])} would move {travel[far[0]]:.3f} of its radius in one step")
    if g.domain is not None:
        x0, y0, x1, y1 = g.domain
        x, y = state.position[:, 0], state.position[:, 1]
        out = np.flatnonzero(((x < x0) | (x > x1) | (y < y0) | (y > y1)) & active)
        if out.size:
            raise SimulationError("domain", state.step, int(out[0]),
                                  f"{at}: disc {int(out[0])} left the domain {list(g.domain)}")



def remove_outside(scene: Scene, state: State) -> State:
    """guards.outside "remove": at the start of a step every disc outside the domain leaves the run for good (in no
    contact, never moves); its kinetic energy (velocity at t - dt/2) and gravitational energy are booked as removed."""
    g = scene.guards
    if g.domain is None or g.outside != "remove":
        return state
    removed = state.removed if state.removed is not None else np.zeros(scene.particle_count, dtype=bool)
    x0, y0, x1, y1 = g.domain
    x, y = state.position[:, 0], state.position[:, 1]
    out = ~removed & ((x < x0) | (x > x1) | (y < y0) | (y > y1))
    if not out.any():
        return state
    leaving = np.flatnonzero(out & scene.free)
    v, w = state.velocity[leaving], state.spin[leaving]
    m, inertia = scene.mass[leaving], scene.inertia[leaving]
    energy = float(np.sum(0.5 * m * (v[:, 0] ** 2 + v[:, 1] ** 2) + 0.5 * inertia * w * w
                          - m * (scene.gravity[0] * state.position[leaving, 0] + scene.gravity[1] * state.position[leaving, 1])))
    velocity, spin = state.velocity.copy(), state.spin.copy()
    velocity[out] = 0.0
    spin[out] = 0.0
    removals = state.removals + tuple((int(i), state.step, state.time) for i in np.flatnonzero(out))
    return replace(state, velocity=velocity, spin=spin, removed=removed | out, removals=removals,
                   ledger=replace(state.ledger, removed=state.ledger.removed + energy))



def effective_scene(scene: Scene, state: State) -> Scene:
    """The scene as this step sees it: removed discs count as driven (never integrated, no energy) and in no
    contact."""
    if state.removed is None or not state.removed.any():
        return scene
    return replace(scene, driven=scene.driven | state.removed, removed=state.removed)

