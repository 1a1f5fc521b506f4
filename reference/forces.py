"""Stage 2 of a step (docs/model-decisions.md "One step"): every contact's kinematics and forces by the scene's laws,
and their sums per disc, per wall and per driven disc.

For each contact (physics.md "Kinematics of a contact", "Contact laws"), with positions at t and velocities at
t - dt/2:
    v_rel = (v_j + w_j perp(x_c - x_j)) - (v_i + w_i perp(x_c - x_i)),   v_n = v_rel . n,   v_s = v_rel . t
    F_n = normal law (linear K_n delta, or Hertz A delta^(3/2)) - c_n v_n, clipped at 0      laws.normal_*
    F_s = F_s,old - K_s v_s dt, capped at mu F_el; applied F_s - c_s v_s while sticking     laws.tangential_*
    force on j = F_n n + F_s,applied t,   on i its opposite
The optional laws join where the documents put them: cohesion's pull after the no-pull clip (cohesion.py), the
Burgers contacts' own update (burgers.py), the rolling moment (rolling.py). Torques: -(R_k - delta/2) F_s on each
disc of a contact (the exact 2D form of the cross product; a normal force has no moment).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .applied_loads import applied_loads
from .bonds import BondTerms
from .burgers import burgers_contacts, with_burgers
from .cohesion import with_cohesion
from .contacts import Contacts, sum_per_disc, viscous_dashpots
from .history import previous_history
from .laws import normal_force, normal_linear, tangential_coulomb, tangential_coulomb_capped, tangential_none
from .periodic import separation_rows
from .rolling import rolling_moments, with_rolling_torques
from .state import Scene, State
from .walls import perp_times, wall_velocity_at


@dataclass(frozen=True)
class ContactForces:
    """Per-contact kinematics and forces of stage 2, in contact order."""

    contacts: Contacts
    velocity_i: np.ndarray  # (C, 2) velocity of body i at x_c, m/s
    velocity_j: np.ndarray  # (C, 2) velocity of body j (disc or wall) at x_c
    normal_velocity: np.ndarray  # v_n, > 0 opening
    shear_velocity: np.ndarray  # v_s
    normal_force: np.ndarray  # F_n, N (>= 0 with no-pull)
    shear: np.ndarray  # stored elastic F_s, N
    shear_trial: np.ndarray  # F_s*
    shear_applied: np.ndarray  # F_s - c_s v_s sticking, F_s sliding
    sliding: np.ndarray  # bool
    force: np.ndarray  # (C, 2) force on body j: F_n n + F_s_applied t
    # rolling resistance (rolling "linear"; None otherwise): +M_r on body j, -M_r on body i
    spin_i: np.ndarray | None = None  # w_i, rad/s
    spin_j: np.ndarray | None = None  # w_j (a wall's spin)
    rolling_stiffness: np.ndarray | None = None  # k_r = K_s Rbar^2, N m/rad
    rolling_moment: np.ndarray | None = None  # stored M_r, N m
    rolling_trial: np.ndarray | None = None  # M_r*
    rolling_slipping: np.ndarray | None = None  # bool
    # contactModel.cohesion "constant": F_c per contact (N); normal_force is then the spring-dashpot's minus it
    cohesion: np.ndarray | None = None
    # Burgers contacts (docs/model-decisions.md "Burgers contacts"; None without a Burgers material in the scene), per
    # contact (rows of 0 for the other contacts): the new history (C, 4) F_n, u_kn, delta_prev (= delta), u_ks; the
    # energy stored in the springs at t; the dissipation of this step ((F_old + F_new)/2 du - (E_new - E_old), summed
    # over the directions), booked into `dashpot`
    burgers_state: np.ndarray | None = None
    burgers_strain: np.ndarray | None = None
    burgers_dashpot: np.ndarray | None = None


@dataclass(frozen=True)
class Loads:
    force: np.ndarray  # (N, 2) force sum per disc, N: the applied load (if any), the bonds' and the contacts' forces
    moment: np.ndarray  # (N,) contact moment sum per disc, N m
    wall_force: np.ndarray  # (W, 2) force the discs put on each wall


def contact_velocities(scene: Scene, state: State, contacts: Contacts) -> tuple[np.ndarray, np.ndarray]:
    """The velocities of bodies i and j at each contact point x_c: v_k + w_k perp(x_c - x_k), a wall's
    v_w + w_w perp(x_c - p_w) (its velocity from the state with servo walls)."""
    p = contacts.pair_count
    j_disc = contacts.j[:p]
    point = contacts.point
    position, velocity, spin = state.position, state.velocity, state.spin
    velocity_i = velocity[contacts.i] + perp_times(spin[contacts.i], point - position[contacts.i])
    velocity_j = np.concatenate([
        # x_c - x_j: the minimum image in a periodic direction (docs "Periodic boundaries")
        velocity[j_disc] + perp_times(spin[j_disc], separation_rows(scene.periodic, point[:p] - position[j_disc])),
        wall_velocity_at(scene, contacts.w[p:], state.wall_pivot, point[p:], state.wall_velocity),
    ])
    return velocity_i, velocity_j


def contact_forces(scene: Scene, state: State, contacts: Contacts, no_pull: bool = True) -> ContactForces:
    """Stage 2: v_rel, v_n, v_s and the laws of the scene for every contact (physics.md, "Contact laws")."""
    velocity_i, velocity_j = contact_velocities(scene, state, contacts)
    relative = velocity_j - velocity_i
    normal = contacts.normal
    tangent = np.stack([-normal[:, 1], normal[:, 0]], axis=1)
    vn = relative[:, 0] * normal[:, 0] + relative[:, 1] * normal[:, 1]
    vs = relative[:, 0] * tangent[:, 0] + relative[:, 1] * tangent[:, 1]

    # contacts.kn is K_n (linear) or the tangent K_t (hertz): c_n = 2 beta sqrt(K m) either way
    burgers = burgers_contacts(contacts)
    cn, cs = viscous_dashpots(scene, contacts.restitution, contacts.kn, contacts.ks, contacts.mass, burgers)
    hertz = scene.normal == "hertz"
    if hertz:
        fn = normal_force(contacts.elastic, vn, cn, no_pull=no_pull)
    else:
        fn = normal_linear(contacts.overlap, vn, contacts.kn, cn, no_pull=no_pull)
    old = None
    if scene.tangential == "coulomb":
        old = previous_history(scene, state.history, state.history.pair_shear, state.history.wall_shear, contacts)
        if hertz:  # cap mu F_el
            tangential = tangential_coulomb_capped(old, vs, state.dt, contacts.ks, cs,
                                                   contacts.friction * contacts.elastic)
        else:  # cap mu K_n delta
            tangential = tangential_coulomb(old, contacts.overlap, vs, state.dt, contacts.ks, cs, contacts.friction,
                                            contacts.kn)
    else:
        tangential = tangential_none(contacts.count)
    fn, cohesive = with_cohesion(scene, contacts, fn)
    fn, tangential, burgers_fields = with_burgers(scene, state, contacts, old, vs, fn, tangential)
    shear, applied, sliding, trial = tangential
    force = fn[:, None] * normal + applied[:, None] * tangent
    rolling = rolling_moments(scene, state, contacts, burgers)
    return ContactForces(contacts=contacts, velocity_i=velocity_i, velocity_j=velocity_j, normal_velocity=vn,
                         shear_velocity=vs, normal_force=fn, shear=shear, shear_trial=trial,
                         shear_applied=applied, sliding=sliding, force=force, **rolling, **burgers_fields, **cohesive)


def sum_with_bonds(count: int, contacts: Contacts, value_i, value_j, bonds: BondTerms | None, bond_value_i,
                   bond_value_j, start: np.ndarray | None = None) -> np.ndarray:
    """Per-disc sums in the loop order of stage 2: `start` (a per-disc value the sum starts from: the applied loads,
    docs/model-decisions.md "Bodies"), then the acting bonds' terms in bond order (for a bond: i's term, then j's),
    then `sum_per_disc`'s contact terms, in one sequential sum."""
    if bonds is None and start is None:
        return sum_per_disc(count, contacts, value_i, value_j)
    p = contacts.pair_count
    first_index, first_value = np.zeros(0, np.int64), np.zeros(0)
    if start is not None:  # F_p = F_load before any other term is added
        first_index, first_value = np.arange(count, dtype=np.int64), start
    bond_index, bond_value = np.zeros(0, np.int64), np.zeros(0)
    if bonds is not None:
        bond_index = np.stack([bonds.i, bonds.j], axis=1).reshape(-1)
        bond_value = np.stack([bond_value_i, bond_value_j], axis=1).reshape(-1)
    index = np.concatenate([first_index, bond_index,
                            np.stack([contacts.i[:p], contacts.j[:p]], axis=1).reshape(-1), contacts.i[p:]])
    value = np.concatenate([first_value, bond_value,
                            np.stack([value_i[:p], value_j[:p]], axis=1).reshape(-1), value_i[p:]])
    return np.bincount(index, weights=value, minlength=count)[:count].astype(np.float64)


def sum_loads(scene: Scene, state: State, forces: ContactForces, bonds: BondTerms | None = None) -> Loads:
    """Force on j = f, on i = -f; torque on k = cross(x_c - x_k, force on k) (physics.md eq. 36), written
    -(R_k - delta/2) F_s_applied; the acting bonds' forces and moments (docs/model-decisions.md "Bonds") come first,
    as their loop runs first. With applied loads (docs "Bodies") each free disc's force sum starts at F_load, so the
    force of a disc is F_contact + F_load (+ the bonds'), for local damping, the ratio, the guards and the
    integration alike."""
    contacts = forces.contacts
    p = contacts.pair_count
    count = scene.particle_count
    f = forces.force
    j_disc = np.where(contacts.j >= 0, contacts.j, 0)
    # a bond's force on j, on i its opposite, and its moments on i and j (zeros-size placeholders without bonds)
    bond_f = bonds.force if bonds is not None else np.zeros((0, 2))
    bond_torque_i = bonds.torque_i if bonds is not None else None
    bond_torque_j = bonds.torque_j if bonds is not None else None
    load = applied_loads(scene)
    force = np.stack([sum_with_bonds(count, contacts, -f[:, 0], f[:, 0], bonds, -bond_f[:, 0], bond_f[:, 0],
                                     None if load is None else load[:, 0]),
                      sum_with_bonds(count, contacts, -f[:, 1], f[:, 1], bonds, -bond_f[:, 1], bond_f[:, 1],
                                     None if load is None else load[:, 1])], axis=1)
    # torque on k = cross(x_c - x_k, force on k) in its exact 2D form -(R_k - delta/2) F_s (F_s the applied shear):
    # x_c - x_k is parallel to n, so the normal force has no moment (docs/model-decisions.md "One step", stage 2; a
    # literal cross product leaves round-off moments whose sign local damping would read)
    delta = contacts.overlap
    applied = forces.shear_applied
    torque_i = -(scene.radius[contacts.i] - delta / 2.0) * applied
    torque_j = np.where(contacts.j >= 0, -(scene.radius[j_disc] - delta / 2.0) * applied, 0.0)
    torque_i, torque_j = with_rolling_torques(forces, torque_i, torque_j)  # -M_r on i, +M_r on j (rolling)
    moment = sum_with_bonds(count, contacts, torque_i, torque_j, bonds, bond_torque_i, bond_torque_j)
    walls = scene.wall_count
    wall = contacts.w[p:]
    wall_force = np.stack([np.bincount(wall, weights=f[p:, 0], minlength=walls)[:walls],
                           np.bincount(wall, weights=f[p:, 1], minlength=walls)[:walls]], axis=1)
    return Loads(force=force, moment=moment, wall_force=wall_force)


