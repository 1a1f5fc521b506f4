"""Wall motion (physics.md "Bodies"; docs/model-decisions.md "One step", stage 6, and "Servo-controlled walls").

A wall moves as told: exact rigid motion p(t) = p_0 + v t, each end p(t) + Rot(w t)(end_0 - p_0) (wall_geometry).
A servo wall (`walls[k].servo`) is told by the stress on it instead: after stage 2 it takes
v = clamp(G (s - sigma), -v_max, v_max) n_w from this step's wall force (servo_velocity); the boundary work uses it at
its contacts (with_servo_velocity) and stage 6 moves it by v dt, pivot and both ends (move_walls). The contact forces
of the next step read that velocity (`State.wall_velocity`). Without servo walls the scene's velocities are used and
none of the servo code runs.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .state import Scene, State


def perp_times(spin: np.ndarray, arm: np.ndarray) -> np.ndarray:
    """w perp(a) with perp(a_x, a_y) = (-a_y, a_x): the velocity of a point at arm a of a body spinning at w."""
    return np.stack([-spin * arm[:, 1], spin * arm[:, 0]], axis=1)


def wall_velocity_at(scene: Scene, wall: np.ndarray, pivot: np.ndarray, point: np.ndarray,
                     wall_velocity: np.ndarray | None = None) -> np.ndarray:
    """v_w + w_w perp(x_c - p_w) of walls `wall` at points `point`; p_w the pivots at t; v_w the scene's velocity
    unless `wall_velocity` (the state's, with servo walls) is given."""
    velocity = scene.wall_velocity if wall_velocity is None else wall_velocity
    return velocity[wall] + perp_times(scene.wall_spin[wall], point - pivot[wall])


def wall_geometry(scene: Scene, time: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact rigid motion of the walls: p(t) = p_0 + v t; each end p(t) + Rot(w t)(end_0 - p_0)."""
    pivot = scene.wall_pivot0 + scene.wall_velocity * time
    angle = scene.wall_spin * time
    c, s = np.cos(angle), np.sin(angle)

    def moved(end0):
        arm = end0 - scene.wall_pivot0
        return pivot + np.stack([c * arm[:, 0] - s * arm[:, 1], s * arm[:, 0] + c * arm[:, 1]], axis=1)

    return moved(scene.wall_from0), moved(scene.wall_to0), pivot


def servo_velocity(scene: Scene, state: State, loads) -> np.ndarray | None:
    """End of stage 2: the velocity of every wall for this step's boundary work and move, None without servo walls.
    A servo wall: v = clamp(G (s - sigma), -v_max, v_max) n_w with n_w = (-e_y, e_x)/L (e = to - from at t,
    L = |e|) and sigma = -(F_w . n_w)/(L t), F_w the force the discs put on it this step (`loads.wall_force`) and
    t the scene's thickness; the other walls keep their scene velocity."""
    if not scene.has_servo:
        return None
    e = state.wall_to - state.wall_from
    normal = np.stack([-e[:, 1], e[:, 0]], axis=1) / np.hypot(e[:, 0], e[:, 1])[:, None]
    sigma = servo_stress(scene, state.wall_from, state.wall_to, loads.wall_force)
    speed = np.clip(scene.wall_servo_gain * (scene.wall_servo_stress - sigma), -scene.wall_servo_max_speed,
                    scene.wall_servo_max_speed)
    return np.where(scene.wall_servo[:, None], speed[:, None] * normal, scene.wall_velocity)


def servo_stress(scene: Scene, wall_from: np.ndarray, wall_to: np.ndarray, wall_force: np.ndarray) -> np.ndarray:
    """sigma = -(F_w . n_w)/(L t) of every wall (Pa, compression positive), as `servo_velocity` measures it."""
    e = wall_to - wall_from
    length = np.hypot(e[:, 0], e[:, 1])
    normal = np.stack([-e[:, 1], e[:, 0]], axis=1) / length[:, None]
    return -(wall_force[:, 0] * normal[:, 0] + wall_force[:, 1] * normal[:, 1]) / (length * scene.thickness)


def with_servo_velocity(scene: Scene, forces, wall_velocity: np.ndarray | None):
    """Stage 2's ContactForces as the boundary work reads them: at a servo wall's contacts body j moves at this
    step's servo velocity (servo walls do not spin: their velocity at x_c is v_w). Unchanged without servo walls."""
    if wall_velocity is None:
        return forces
    contacts = forces.contacts
    p = contacts.pair_count
    wall = contacts.w[p:]
    moved = scene.wall_servo[wall]
    velocity_j = forces.velocity_j.copy()
    velocity_j[p:] = np.where(moved[:, None], wall_velocity[wall], velocity_j[p:])
    return replace(forces, velocity_j=velocity_j)


def move_walls(scene: Scene, state: State, time: float,
               wall_velocity: np.ndarray | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stage 6: (from, to, pivot) of every wall at `time` = t + dt: the exact rigid motion, or for a servo wall its
    geometry at t plus v dt (integrated, not exact)."""
    wall_from, wall_to, wall_pivot = wall_geometry(scene, time)
    if wall_velocity is None:
        return wall_from, wall_to, wall_pivot
    keep = scene.wall_servo[:, None]
    shift = wall_velocity * state.dt
    wall_from = np.where(keep, state.wall_from + shift, wall_from)
    wall_to = np.where(keep, state.wall_to + shift, wall_to)
    wall_pivot = np.where(keep, state.wall_pivot + shift, wall_pivot)
    return wall_from, wall_to, wall_pivot
