"""One step of the model, in the order of docs/model-decisions.md ("One step"): state in, state out.

State at the start: positions and angles at t, velocities and spins at t - dt/2, wall geometry at t.

  0.   the bodies of this step: radii of a radius expansion (growth.py), discs leaving the domain removed
       (guards.py), periodic wrap (periodic.py)
  1-2. bonds first (bonds.py), then the contacts at t and their forces by the scene's laws (contacts.py,
       forces.py, laws.py), summed per disc, wall and driven disc; the guards (guards.py); servo walls take
       this step's velocity from the wall force (walls.py)
  3.   local damping of the free discs:   F_d = -alpha sign(v) |F + m g|,  M_d = -alpha sign(w) |M|
  4.   integrate:   v(t + dt/2) = v(t - dt/2) + ((F + F_d)/m + g) dt,   w likewise with (M + M_d)/I,
                    x(t + dt) = x(t) + v(t + dt/2) dt   (after the ledger has read x(t))
  5.   ledger and sample at t (ledger.py; velocity at t = the mean of the half steps; measure.py)
  6.   walls to their geometry at t + dt (walls.py), clumps by V' dt and w' dt, their members from them; t += dt
  7.   auto mode: every `every` steps, dt = fraction * dt_crit of this step's contacts (timestep.py)

Each optional feature lives in its own module and does nothing in a scene without it: applied loads
(applied_loads.py), bonds, Burgers contacts (burgers.py), clumps (clumps.py: the bodies' stages 3-4 and 6),
cohesion (cohesion.py), rolling resistance (rolling.py), servo walls (walls.py), periodic boundaries, radius
expansion, removal of discs outside the domain, measurement circles.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .bonds import acting_bonds, bond_pass, handed_over, initial_bond_state, skipped_pairs, step_breaks
from .clumps import body_pass, initial_clump_state, move_clumps, with_member_velocities
from .contacts import find_contacts
from .forces import ContactForces, Loads, contact_forces, sum_loads
from .growth import grown_scene
from .guards import check_guards, effective_scene, remove_outside
from .history import new_history
from .laws import local_damping
from .ledger import Ledger, step_ledger, unbalanced_ratio
from .measure import measure_circles
from .periodic import wrap_state
from .state import ContactHistory, LedgerTotals, Scene, State
from .timestep import critical_time_step
from .walls import move_walls, servo_velocity, with_servo_velocity


@dataclass(frozen=True)
class StepResult:
    """What a step saw at time t: enough for a trace sample and the run's stopping rule."""

    step: int
    time: float
    dt: float
    dt_critical: float
    position: np.ndarray  # (N, 2) at t
    angle: np.ndarray
    velocity: np.ndarray  # (N, 2) at t (mean of the half steps)
    spin: np.ndarray
    contact_count: int
    ratio: float | None
    ledger: Ledger
    wall_force: np.ndarray  # (W, 2)
    driven_force: np.ndarray  # (D, 3): fx, fy, moment on each driven disc, in id order
    bond_count: int | None = None  # bonds intact at t (those that acted this step); None without bonds
    # per measurement circle (docs/model-decisions.md "Measurement circles"), in list order; None without circles
    measurements: tuple[dict, ...] | None = None
    # periodic scenes: the image counters (N, 2) at t (after this step's wrap); None without `periodic`
    images: np.ndarray | None = None


def step(scene: Scene, state: State, no_pull: bool = True) -> tuple[State, StepResult]:
    """Advance one step from t to t + dt. `no_pull=False` (tests only) lets unbonded contacts pull."""
    original = scene
    # 0. this step's bodies: grown radii, removals, the periodic wrap (after removals and growth)
    scene = grown_scene(scene, state.step)
    state = remove_outside(scene, state)
    state = wrap_state(scene, state)
    scene = effective_scene(scene, state)
    # 1-2. bonds (a bond whose strength is reached breaks and does not act), then the contacts at t, which skip the
    # pairs of the contact bonds still intact (a contact bond broken now hands its pair its shear history)
    bonds = bond_pass(scene, state)
    breaks = step_breaks(bonds, state.step, state.time)
    contacts = find_contacts(scene, state.position, state.wall_from, state.wall_to,
                             skip_pairs=skipped_pairs(scene, bonds))
    forces = contact_forces(scene, handed_over(scene, state, bonds), contacts, no_pull=no_pull)
    loads = sum_loads(scene, state, forces, acting_bonds(bonds))
    check_guards(scene, state, contacts, loads, bond_breaks=breaks)  # the breaks of a stopping step stay booked
    # 2b. servo walls: this step's velocity from this step's wall force, for the boundary work and the move (the
    # contact forces above used the previous one)
    wall_velocity = servo_velocity(scene, state, loads)
    # 3. local damping
    damping_force, damping_moment = local_damping_of_free_discs(scene, state, loads)
    # 4. integrate: velocities now, positions after the ledger has read x(t)
    velocity, spin = integrate_velocities(scene, state, loads, damping_force, damping_moment)
    # 3-4 for the clumps, after the discs' pass: the members' forces summed to each body, its local damping and
    # integration; the members' velocities from the body's (docs "Clumps")
    clump_step = body_pass(scene, state, loads.force, loads.moment)
    velocity, spin = with_member_velocities(scene, clump_step, velocity, spin)
    mean_velocity = 0.5 * (state.velocity + velocity)
    mean_spin = 0.5 * (state.spin + spin)
    position = state.position + velocity * state.dt
    angle = state.angle + spin * state.dt
    # 5. ledger and sample at t
    ledger, totals = step_ledger(scene, state, forces, with_servo_velocity(scene, forces, wall_velocity), bonds,
                                 damping_force, damping_moment, mean_velocity, mean_spin, velocity, clump_step)
    result = sample(original, scene, state, forces, loads, bonds, ledger, mean_velocity, mean_spin, clump_step)
    # 6. walls to t + dt
    time = state.time + state.dt
    wall_from, wall_to, wall_pivot = move_walls(scene, state, time, wall_velocity)
    position, angle, velocity, spin, clumps = move_clumps(scene, state, clump_step, position, angle, velocity, spin)
    # 7. time step (auto mode)
    dt_next, dt_critical = next_time_step(scene, state, forces, bonds)
    new_state = State(step=state.step + 1, time=time, dt=dt_next, dt_critical=dt_critical, position=position,
                      angle=angle, velocity=velocity, spin=spin, wall_from=wall_from, wall_to=wall_to,
                      wall_pivot=wall_pivot, history=new_history(scene, forces), ledger=totals,
                      removed=state.removed, removals=state.removals, wall_velocity=wall_velocity,
                      bonds=bonds.state if bonds is not None else None, bond_breaks=state.bond_breaks + breaks,
                      images=state.images, clumps=clumps)
    return new_state, result


def local_damping_of_free_discs(scene: Scene, state: State, loads: Loads) -> tuple[np.ndarray, np.ndarray]:
    """Stage 3 (seed eq. 54-59; `laws.local_damping`): F_d = -alpha sign(v) |F + m g| per component,
    M_d = -alpha sign(w) |M|, with v, w at t - dt/2 and sign(0) = 0; zero for driven discs and when alpha = 0."""
    alpha = scene.local_damping
    count = scene.particle_count
    if alpha == 0.0:
        return np.zeros((count, 2)), np.zeros(count)
    body_force = loads.force + scene.mass[:, None] * scene.gravity[None, :]
    damping_force, damping_moment = local_damping(state.velocity, state.spin, body_force, loads.moment, alpha)
    free = scene.free
    return np.where(free[:, None], damping_force, 0.0), np.where(free, damping_moment, 0.0)


def integrate_velocities(scene: Scene, state: State, loads: Loads, damping_force: np.ndarray,
                         damping_moment: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Stage 4, velocities (seed eq. 50-51): v += ((F + F_d)/m + g) dt, w += (M + M_d)/I dt for free discs.

    Driven discs keep their prescribed velocity and spin (zero when fixed).
    """
    dt = state.dt
    free = scene.free
    mass = np.where(free, scene.mass, 1.0)
    inertia = np.where(free, scene.inertia, 1.0)
    velocity = state.velocity + ((loads.force + damping_force) / mass[:, None] + scene.gravity[None, :]) * dt
    spin = state.spin + (loads.moment + damping_moment) / inertia * dt
    velocity = np.where(free[:, None], velocity, state.velocity)
    spin = np.where(free, spin, state.spin)
    return velocity, spin


def sample(original: Scene, scene: Scene, state: State, forces: ContactForces, loads: Loads, bonds,
           ledger: Ledger, mean_velocity: np.ndarray, mean_spin: np.ndarray, clump_step=None) -> StepResult:
    """Stage 5's sample at t: positions at t, velocities at t, the ratio, the wall and driven-disc forces (the
    driven discs of the scene as loaded, `original`, less the removed ones), the bonds that acted, the measurement
    circles."""
    contacts = forces.contacts
    driven = original.driven & ~state.removed if state.removed is not None else original.driven
    driven_ids = np.flatnonzero(driven)
    acting = acting_bonds(bonds)
    return StepResult(
        step=state.step, time=state.time, dt=state.dt, dt_critical=state.dt_critical,
        position=state.position, angle=state.angle, velocity=mean_velocity, spin=mean_spin,
        contact_count=contacts.count,
        ratio=unbalanced_ratio(scene, loads.force, forces.force, acting.force if acting is not None else None,
                               clump_step),
        ledger=ledger, wall_force=loads.wall_force,
        driven_force=np.column_stack([loads.force[driven_ids], loads.moment[driven_ids]]),
        bond_count=bonds.count if bonds is not None else None,
        measurements=measure_circles(scene, state.position, contacts, forces, bonds) if scene.has_measure else None,
        images=state.images,
    )


def next_time_step(scene: Scene, state: State, forces: ContactForces, bonds) -> tuple[float, float]:
    """Stage 7: (dt of the next step, dt_crit). In auto mode, when (n + 1) % every == 0, dt = fraction * dt_crit of
    this step's contacts and the bonds intact after its breaks; the step keeps its dt when no free disc is left
    (dt_crit infinite: all removed; docs "Time step")."""
    settings = scene.time_step
    if settings.mode != "auto" or (state.step + 1) % settings.every != 0:
        return state.dt, state.dt_critical
    dt_critical = critical_time_step(scene, forces.contacts, bonds.state.intact if bonds is not None else None)
    if not math.isfinite(dt_critical):
        return state.dt, dt_critical
    return settings.fraction * dt_critical, dt_critical


def initial_state(scene: Scene) -> State:
    """The state at t = 0: positions from the scene, velocities taken as v(-dt/2), walls as given."""
    settings = scene.time_step
    if settings.mode == "auto":
        dt = settings.fraction * scene.dt_critical0
    else:
        dt = settings.dt
    return State(step=0, time=0.0, dt=dt, dt_critical=scene.dt_critical0, position=scene.position0.copy(),
                 angle=scene.angle0.copy(), velocity=scene.velocity0.copy(), spin=scene.spin0.copy(),
                 wall_from=scene.wall_from0.copy(), wall_to=scene.wall_to0.copy(),
                 wall_pivot=scene.wall_pivot0.copy(), history=ContactHistory(), ledger=LedgerTotals(),
                 wall_velocity=scene.wall_velocity.copy() if scene.has_servo else None,
                 bonds=initial_bond_state(scene.bonds) if scene.bonds is not None else None,
                 images=np.zeros((scene.particle_count, 2), np.int64) if scene.periodic is not None else None,
                 clumps=initial_clump_state(scene))
