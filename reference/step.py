"""One step of the model, in the order of docs/model-decisions.md ("One step"): state in, state out.

  0.   graded assemblies with a target porosity: this step's radii and masses -> grown_scene
       periodic boundaries: positions wrapped into the period, image counters  -> wrap_state
  1-2. contacts at t and their forces (velocities at t - dt/2)      -> find_contacts, contact_forces
       sums per disc, wall and driven disc                           -> sum_loads
  3.   local damping of the free discs                              -> local_damping
  4.   integrate: v(t + dt/2), then x(t + dt)                       -> integrate_velocities, advance positions
  5.   ledger and sample at t (positions at t, velocity at t = mean of the half steps)
  2b.  servo walls get this step's velocity from the wall force      -> servo_velocity
  6.   walls move to their geometry at t + dt; t += dt              -> wall_geometry (servo: wall_move_servo)
  7.   auto mode: every `every` steps, dt = fraction * dt_crit of this step's contacts

Bonds (docs/model-decisions.md "Bonds"): in stage 2, before the contact loops, every bond intact at the start of the
step is computed in bond order (bonds.bond_forces) and tested with its forces: one that reaches its strength breaks
and does not act (its strain is released); the others add their forces and moments (summed per disc before the
contacts' terms). The contact loops then skip the pairs of the contact bonds still intact; a contact bond broken at
this step leaves its pair an ordinary contact already at this step, with the shear history F_h it hands over.

Torques: -(R_k - delta/2) F_s on each disc of a contact (the exact 2D form of the cross product; a normal force has
no moment). Burgers contacts (burgers_update): their own trapezoid update replaces the linear law's forces; their
history rides in the contact history; their dissipation goes to `dashpot`.

Applied loads (docs/model-decisions.md "Bodies"; `Scene.load`, None without loads): a free disc's force sum starts at
its F_load (sum_loads), before the bonds' and the contacts' terms, so local damping, the ratio's numerator, the guards
and the integration see F_contact + F_load; the ratio's denominator is the contacts' (and bonds') forces only. Their
work F_load . v(t + dt/2) dt joins the step's boundary work (step_work).

Measurement circles (measure.measure_circles) read the step after stage 2. With a radius expansion the ledger of a
step before N_e is all 0 and nothing of it is booked (ledger_started).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .bonds import BondForces, bond_break_records, bond_forces, contact_bond_keys, initial_bond_state
from .contacts import Contacts, find_contacts, rolling_parameters, sum_per_disc
from .cohesion import cohesion_energy, cohesion_pull, contact_cohesion
from .laws import (burgers_coefficients, burgers_energy, burgers_force, burgers_kelvin, damping_ratio_from_restitution,
                   dashpot_coefficient, normal_force, normal_linear, rolling_resistance, rolling_stiffness,
                   tangential_coulomb, tangential_coulomb_capped, tangential_none)
from .measure import measure_circles
from .periodic import separation_rows, wrap
from .laws import mass_and_inertia
from .ledger import (Ledger, StepWork, book_work, gravitational_energy, kinetic_energy, strain_energy,
                     take_ledger, unbalanced_ratio)
from .state import SimulationError, ContactHistory, LedgerTotals, Scene, State
from .timestep import critical_time_step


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


def perp_times(spin: np.ndarray, arm: np.ndarray) -> np.ndarray:
    """w perp(a) with perp(a_x, a_y) = (-a_y, a_x): the velocity of a point at arm a of a body spinning at w."""
    return np.stack([-spin * arm[:, 1], spin * arm[:, 0]], axis=1)


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a_x b_y - a_y b_x, row by row."""
    return a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]


def previous_shear(old_i, old_j, old_shear, new_i, new_j, stride: int) -> np.ndarray:
    """The stored F_s of each new contact found among the old ones by its ordered key (i, j); 0 if new.
    `old_shear` may also be 2D (one row per old contact): then the rows, rows of 0 for new contacts."""
    tail = old_shear.shape[1:]
    if old_i.size == 0 or new_i.size == 0:
        return np.zeros((new_i.size,) + tail)
    old_key = old_i * stride + old_j  # both lists are sorted by (i, j), hence by key
    new_key = new_i * stride + new_j
    position = np.searchsorted(old_key, new_key)
    clipped = np.minimum(position, old_key.size - 1)
    found = (position < old_key.size) & (old_key[clipped] == new_key)
    found = found.reshape((-1,) + (1,) * len(tail))
    return np.where(found, old_shear[clipped], 0.0)


def wall_velocity_at(scene: Scene, wall: np.ndarray, pivot: np.ndarray, point: np.ndarray,
                     wall_velocity: np.ndarray | None = None) -> np.ndarray:
    """v_w + w_w perp(x_c - p_w) of walls `wall` at points `point`; p_w the pivots at t; v_w the scene's velocity
    unless `wall_velocity` (the state's, with servo walls) is given."""
    velocity = scene.wall_velocity if wall_velocity is None else wall_velocity
    return velocity[wall] + perp_times(scene.wall_spin[wall], point - pivot[wall])


def previous_history(scene: Scene, history, pair_values, wall_values, i, j_disc, wall, p: int) -> np.ndarray:
    """The stored values (shear force or rolling moment) of this step's contacts in contact order: disc pairs
    (the first p) then disc-wall contacts; 0 for a contact new this step."""
    return np.concatenate([
        previous_shear(history.pair_i, history.pair_j, pair_values, i[:p], j_disc, max(scene.particle_count, 1)),
        previous_shear(history.wall_i, history.wall_w, wall_values, i[p:], wall, max(scene.wall_count, 1)),
    ])


def contact_forces(scene: Scene, state: State, contacts: Contacts, no_pull: bool = True) -> ContactForces:
    """Stage 2: v_rel, v_n, v_s and the laws of the scene for every contact (physics.md, "Contact laws")."""
    p = contacts.pair_count
    i = contacts.i
    j_disc = contacts.j[:p]
    wall = contacts.w[p:]
    point = contacts.point
    position, velocity, spin = state.position, state.velocity, state.spin

    velocity_i = velocity[i] + perp_times(spin[i], point - position[i])
    velocity_j = np.concatenate([
        # x_c - x_j: the minimum image in a periodic direction (docs "Periodic boundaries")
        velocity[j_disc] + perp_times(spin[j_disc], separation_rows(scene.periodic, point[:p] - position[j_disc])),
        wall_velocity_at(scene, wall, state.wall_pivot, point[p:], state.wall_velocity),
    ])
    relative = velocity_j - velocity_i
    normal = contacts.normal
    tangent = np.stack([-normal[:, 1], normal[:, 0]], axis=1)
    vn = relative[:, 0] * normal[:, 0] + relative[:, 1] * normal[:, 1]
    vs = relative[:, 0] * tangent[:, 0] + relative[:, 1] * tangent[:, 1]

    # contacts.kn is K_n (linear) or the tangent K_t (hertz): c_n = 2 beta sqrt(K m) either way
    burgers = contacts.burgers if contacts.burgers is not None and contacts.burgers.any() else None
    if scene.damping == "viscous":
        beta = damping_ratio_from_restitution(contacts.restitution)
        cn = dashpot_coefficient(beta, contacts.kn, contacts.mass)
        cs = dashpot_coefficient(beta, contacts.ks, contacts.mass)
        if burgers is not None:  # a Burgers contact has no viscous damping: its dashpots are its damping
            cn = np.where(burgers, 0.0, cn)
            cs = np.where(burgers, 0.0, cs)
    else:
        cn = np.zeros(contacts.count)
        cs = np.zeros(contacts.count)

    hertz = scene.normal == "hertz"
    if hertz:
        fn = normal_force(contacts.elastic, cn, vn, no_pull=no_pull)
    else:
        fn = normal_linear(contacts.kn, cn, contacts.overlap, vn, no_pull=no_pull)
    if scene.tangential == "coulomb":
        old = previous_history(scene, state.history, state.history.pair_shear, state.history.wall_shear,
                               i, j_disc, wall, p)
        if hertz:  # cap mu F_el
            shear, applied, sliding, trial = tangential_coulomb_capped(
                contacts.ks, cs, contacts.friction * contacts.elastic, vs, old, state.dt)
        else:  # cap mu K_n delta
            shear, applied, sliding, trial = tangential_coulomb(contacts.ks, cs, contacts.friction, contacts.kn,
                                                                contacts.overlap, vs, old, state.dt)
    else:
        shear, applied, sliding, trial = tangential_none(contacts.count)

    cohesive = {}
    if scene.cohesion == "constant":  # reference/cohesion.py; a wall's material counts as the disc's partner
        material_i = scene.disc_material[i]
        material_j = np.concatenate([scene.disc_material[j_disc], scene.wall_material[wall]])
        pull = contact_cohesion(scene, material_i, material_j)
        fn = cohesion_pull(fn, pull)
        cohesive = dict(cohesion=pull)

    burgers_fields = {}
    if contacts.burgers is not None:
        old_rows = previous_history(scene, state.history, state.history.pair_burgers, state.history.wall_burgers,
                                    i, j_disc, wall, p)
        new_rows = np.zeros((contacts.count, 4))
        burgers_strain = np.zeros(contacts.count)
        burgers_dashpot = np.zeros(contacts.count)
        if burgers is not None:
            values = burgers_update(scene, contacts, burgers, old_rows[burgers],
                                    old[burgers] if scene.tangential == "coulomb" else None, vs[burgers], state.dt)
            b_fn, b_shear, b_sliding, b_trial, b_rows, b_strain, b_dashpot = values
            fn = fn.copy()
            fn[burgers] = b_fn
            if scene.tangential == "coulomb":
                shear, applied, sliding, trial = shear.copy(), applied.copy(), sliding.copy(), trial.copy()
                shear[burgers] = b_shear
                applied[burgers] = b_shear  # the applied shear force is the stored F_s
                sliding[burgers] = b_sliding
                trial[burgers] = b_trial
            new_rows[burgers] = b_rows
            burgers_strain[burgers] = b_strain
            burgers_dashpot[burgers] = b_dashpot
        burgers_fields = dict(burgers_state=new_rows, burgers_strain=burgers_strain, burgers_dashpot=burgers_dashpot)

    force = fn[:, None] * normal + applied[:, None] * tangent
    rolling = {}
    if scene.rolling == "linear":  # docs/model-decisions.md "Rolling resistance"; needs coulomb (history exists)
        old_moment = previous_history(scene, state.history, state.history.pair_rolling, state.history.wall_rolling,
                                      i, j_disc, wall, p)
        mu_r, rbar = rolling_parameters(scene, contacts)
        kr = rolling_stiffness(contacts.ks, rbar)
        spin_i = spin[i]
        spin_j = np.concatenate([spin[j_disc], scene.wall_spin[wall]])
        if burgers is not None:  # a Burgers contact has no rolling resistance
            kr = np.where(burgers, 0.0, kr)
            mu_r = np.where(burgers, 0.0, mu_r)
        moment, slipping, moment_trial = rolling_resistance(kr, mu_r * rbar * contacts.elastic,
                                                            (spin_j - spin_i) * state.dt, old_moment)
        rolling = dict(spin_i=spin_i, spin_j=spin_j, rolling_stiffness=kr, rolling_moment=moment,
                       rolling_trial=moment_trial, rolling_slipping=slipping)
    return ContactForces(contacts=contacts, velocity_i=velocity_i, velocity_j=velocity_j, normal_velocity=vn,
                         shear_velocity=vs, normal_force=fn, shear=shear, shear_trial=trial,
                         shear_applied=applied, sliding=sliding, force=force, **rolling, **burgers_fields, **cohesive)


def burgers_update(scene: Scene, contacts: Contacts, chosen: np.ndarray, old_rows: np.ndarray,
                   old_shear: np.ndarray | None, vs: np.ndarray, dt: float):
    """One step of the Burgers contacts `chosen` (docs/model-decisions.md "Burgers contacts"), from their history
    old_rows (F_n, u_kn, delta_prev, u_ks) and stored F_s (None without coulomb), v_s at t - dt/2.

    Normal: du = delta - delta_prev, F' from F_n, u_kn; F_n = max(F', 0) (no pull), u_kn' with that F_n,
    delta_prev = delta. Shear (coulomb), for G = -F_s: du = v_s dt, G' from G, u_ks; F_s = -G' capped at mu F_n
    (the new F_n; sliding when capped), u_ks' with the capped G' = -F_s. Energies F^2/(2 K_m) + K_k u_k^2/2 per
    direction; dissipation per direction (F_old + F_new)/2 du - (E_new - E_old).

    Returns (F_n, F_s, sliding, trial F_s = -G' before the cap, new rows (K, 4), strain (K,), dissipation (K,))."""
    params = contacts.burgers_params[chosen]
    fn_old, ukn_old, delta_old, uks_old = old_rows[:, 0], old_rows[:, 1], old_rows[:, 2], old_rows[:, 3]
    delta = contacts.overlap[chosen]
    km, cm, kk, ck = params[:, 0], params[:, 1], params[:, 2], params[:, 3]
    a, b, cc, dd = burgers_coefficients(km, cm, kk, ck, dt)
    du = delta - delta_old
    fn = np.maximum(burgers_force(du, fn_old, ukn_old, a, b, cc, dd), 0.0)
    ukn = burgers_kelvin(ukn_old, fn, fn_old, a, b, ck, dt)
    energy_old = burgers_energy(fn_old, ukn_old, km, kk)
    strain = burgers_energy(fn, ukn, km, kk)
    dashpot = (fn_old + fn) / 2.0 * du - (strain - energy_old)
    count = delta.size
    shear, sliding, trial, uks = np.zeros(count), np.zeros(count, dtype=bool), np.zeros(count), np.zeros(count)
    if old_shear is not None:
        km, cm, kk, ck = params[:, 4], params[:, 5], params[:, 6], params[:, 7]
        a, b, cc, dd = burgers_coefficients(km, cm, kk, ck, dt)
        g_old = -old_shear
        du = vs * dt
        trial = -burgers_force(du, g_old, uks_old, a, b, cc, dd)
        cap = contacts.friction[chosen] * fn
        sliding = np.abs(trial) > cap
        shear = np.where(sliding, np.sign(trial) * cap, trial)
        g_new = -shear
        uks = burgers_kelvin(uks_old, g_new, g_old, a, b, ck, dt)
        energy_old = burgers_energy(g_old, uks_old, km, kk)
        energy_new = burgers_energy(g_new, uks, km, kk)
        strain = strain + energy_new
        dashpot = dashpot + ((g_old + g_new) / 2.0 * du - (energy_new - energy_old))
    rows = np.stack([fn, ukn, delta, uks], axis=1)
    return fn, shear, sliding, trial, rows, strain, dashpot


@dataclass(frozen=True)
class BondTerms:
    """The per-disc terms of the bonds that act at this step (intact after its breaks), in bond order."""

    i: np.ndarray
    j: np.ndarray
    force: np.ndarray  # (B, 2) force on j; on i its opposite
    torque_i: np.ndarray
    torque_j: np.ndarray

    @staticmethod
    def of(bonds: BondForces) -> "BondTerms":
        return BondTerms(i=bonds.acting_values("i"), j=bonds.acting_values("j"), force=bonds.acting_values("force"),
                         torque_i=bonds.acting_values("torque_i"), torque_j=bonds.acting_values("torque_j"))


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


def applied_loads(scene: Scene) -> np.ndarray | None:
    """The loads this step applies (docs/model-decisions.md "Bodies"): the scene's `load` on the free discs, 0 on
    the others (a driven disc never carries one; a removed disc, driven in the step's effective scene, carries none
    any more). None for a scene without loads."""
    if scene.load is None:
        return None
    return np.where(scene.free[:, None], scene.load, 0.0)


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
    if forces.rolling_moment is not None:  # the rolling moment: -M_r on i, +M_r on j (per contact, then summed)
        torque_i = torque_i - forces.rolling_moment
        torque_j = torque_j + forces.rolling_moment
    moment = sum_with_bonds(count, contacts, torque_i, torque_j, bonds, bond_torque_i, bond_torque_j)
    walls = scene.wall_count
    wall = contacts.w[p:]
    wall_force = np.stack([np.bincount(wall, weights=f[p:, 0], minlength=walls)[:walls],
                           np.bincount(wall, weights=f[p:, 1], minlength=walls)[:walls]], axis=1)
    return Loads(force=force, moment=moment, wall_force=wall_force)


def local_damping(scene: Scene, state: State, loads: Loads) -> tuple[np.ndarray, np.ndarray]:
    """Stage 3 (seed eq. 54-59): F_d = -alpha sign(v) |F + m g| per component, M_d = -alpha sign(w) |M|.

    v, w at t - dt/2; sign(0) = 0; zero for driven discs and when alpha = 0.
    """
    alpha = scene.local_damping
    count = scene.particle_count
    if alpha == 0.0:
        return np.zeros((count, 2)), np.zeros(count)
    body_force = loads.force + scene.mass[:, None] * scene.gravity[None, :]
    damping_force = -alpha * np.sign(state.velocity) * np.abs(body_force)
    damping_moment = -alpha * np.sign(state.spin) * np.abs(loads.moment)
    free = scene.free
    damping_force = np.where(free[:, None], damping_force, 0.0)
    damping_moment = np.where(free, damping_moment, 0.0)
    return damping_force, damping_moment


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


def wall_geometry(scene: Scene, time: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact rigid motion of the walls: p(t) = p_0 + v t; each end p(t) + Rot(w t)(end_0 - p_0)."""
    pivot = scene.wall_pivot0 + scene.wall_velocity * time
    angle = scene.wall_spin * time
    c, s = np.cos(angle), np.sin(angle)

    def moved(end0):
        arm = end0 - scene.wall_pivot0
        return pivot + np.stack([c * arm[:, 0] - s * arm[:, 1], s * arm[:, 0] + c * arm[:, 1]], axis=1)

    return moved(scene.wall_from0), moved(scene.wall_to0), pivot


def servo_velocity(scene: Scene, state: State, loads: Loads) -> np.ndarray:
    """End of stage 2 (docs/model-decisions.md "Servo-controlled walls"): the velocity of every wall for this step's
    boundary work and move. A servo wall: v = clamp(G (s - sigma), -v_max, v_max) n_w with n_w = (-e_y, e_x)/L
    (e = to - from at t, L = |e|) and sigma = -(F_w . n_w)/(L t), F_w the force the discs put on it this step and t
    the scene's thickness; the other walls keep their scene velocity."""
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


def step_work(scene: Scene, forces: ContactForces, damping_force, damping_moment, mean_velocity, mean_spin,
              dt: float, new_velocity: np.ndarray | None = None) -> StepWork:
    """The work one step books into the ledger (see ledger.py for the formulas). `new_velocity` (v(t + dt/2)) is
    needed with applied loads: their work F_load . v(t + dt/2) dt joins the boundary work."""
    contacts = forces.contacts
    p = contacts.pair_count
    # F_el = K_n delta (linear; the same floating-point product as K_n * delta) or A delta^(3/2) (hertz)
    elastic = contacts.elastic
    vn, vs = forces.normal_velocity, forces.shear_velocity
    # the dashpot's work is the spring-dashpot force's: with cohesion, F_n + F_c (docs "Cohesion")
    spring_dashpot = forces.normal_force if forces.cohesion is None else forces.normal_force + forces.cohesion
    dashpot_each = ((elastic - spring_dashpot) * vn + (forces.shear - forces.shear_applied) * vs) * dt
    with np.errstate(divide="ignore", invalid="ignore"):
        slip_each = np.abs(forces.shear) * np.abs(forces.shear_trial - forces.shear) / contacts.ks
    # K_s = 0 (a Hertz contact at zero overlap) caps F_s at 0: no slip energy is stored or lost there
    slip_each = np.where(forces.sliding & (contacts.ks > 0), slip_each, 0.0)
    if forces.burgers_dashpot is not None:  # a Burgers contact books all it dissipates (its slip too) in `dashpot`
        dashpot_each = np.where(contacts.burgers, forces.burgers_dashpot, dashpot_each)
        slip_each = np.where(contacts.burgers, 0.0, slip_each)
    dashpot = np.sum(dashpot_each)
    rolling = forces.rolling_moment is not None
    if rolling:  # rolling slip |M_r| |M_r* - M_r| / k_r (0 where k_r = 0)
        kr = forces.rolling_stiffness
        stiff = kr > 0
        rolling_slip = (np.abs(forces.rolling_moment) * np.abs(forces.rolling_trial - forces.rolling_moment)
                        / np.where(stiff, kr, 1.0))
        slip_each = slip_each + np.where(forces.rolling_slipping & stiff, rolling_slip, 0.0)
    slip = np.sum(slip_each)
    free = scene.free
    local = -np.sum((damping_force[free, 0] * mean_velocity[free, 0] + damping_force[free, 1]
                     * mean_velocity[free, 1] + damping_moment[free] * mean_spin[free]) * dt)

    f = forces.force
    driven = scene.driven
    # the body of a driven disc or wall gets `force on it`; the term is (-force on it) . (its velocity) dt
    i_driven = driven[contacts.i]
    j_driven = np.concatenate([driven[contacts.j[:p]], np.ones(contacts.count - p, dtype=bool)])
    dot_i = f[:, 0] * forces.velocity_i[:, 0] + f[:, 1] * forces.velocity_i[:, 1]  # (-(-f)) . v_i
    dot_j = -(f[:, 0] * forces.velocity_j[:, 0] + f[:, 1] * forces.velocity_j[:, 1])  # (-f) . v_j
    if rolling:  # the moment on a driven body (-M_r on i, +M_r on j or the wall) times its spin
        dot_i = dot_i + forces.rolling_moment * forces.spin_i  # (-(-M_r)) w_i
        dot_j = dot_j - forces.rolling_moment * forces.spin_j  # (-M_r) w_j
    boundary = np.sum(np.where(i_driven, dot_i * dt, 0.0) + np.where(j_driven, dot_j * dt, 0.0))
    load = applied_loads(scene)
    if load is not None:  # docs/model-decisions.md "Energy ledger": W_b += sum F_load . v(t + dt/2) dt
        loaded = scene.free & np.any(load != 0.0, axis=1)
        v = new_velocity[loaded]
        boundary = boundary + np.sum((load[loaded, 0] * v[:, 0] + load[loaded, 1] * v[:, 1]) * dt)
    return StepWork(dashpot=float(dashpot), slip=float(slip), local_damping=float(local),
                    boundary_work=float(boundary))


def new_history(scene: Scene, forces: ContactForces) -> ContactHistory:
    """Stored F_s (and M_r, Burgers state) of the contacts of this step; contacts that opened are forgotten simply
    by not being here. Without coulomb there is no history, unless the scene has Burgers contacts."""
    burgers = forces.burgers_state is not None
    if scene.tangential != "coulomb" and not burgers:
        return ContactHistory()
    contacts = forces.contacts
    p = contacts.pair_count
    extra = {}
    if forces.rolling_moment is not None:
        extra = dict(pair_rolling=forces.rolling_moment[:p], wall_rolling=forces.rolling_moment[p:])
    if burgers:
        extra.update(pair_burgers=forces.burgers_state[:p], wall_burgers=forces.burgers_state[p:])
    return ContactHistory(pair_i=contacts.i[:p], pair_j=contacts.j[:p], pair_shear=forces.shear[:p],
                          wall_i=contacts.i[p:], wall_w=contacts.w[p:], wall_shear=forces.shear[p:], **extra)


def with_handover(scene: Scene, history: ContactHistory, bonds: BondForces) -> ContactHistory:
    """The contact history this step's contact loop reads: a contact bond broken at this step with delta >= 0 leaves
    its pair the old shear F_h = clamp(F_s_old, -mu K_n delta, mu K_n delta) (rolling moment 0), to which the loop
    adds this step's increment (docs/model-decisions.md "Bonds"). The pair was skipped while bonded, so no key
    repeats."""
    if scene.tangential != "coulomb" or bonds.handover_i.size == 0:
        return history
    pair_i = np.concatenate([history.pair_i, bonds.handover_i])
    pair_j = np.concatenate([history.pair_j, bonds.handover_j])
    pair_shear = np.concatenate([history.pair_shear, bonds.handover_shear])
    order = np.lexsort((pair_j, pair_i))
    rolling = {}
    if scene.rolling == "linear":
        rolling["pair_rolling"] = np.concatenate([history.pair_rolling, np.zeros(bonds.handover_i.size)])[order]
    if scene.has_burgers:  # (a reading of ours) a Burgers pair's other history starts at 0, as a new contact's
        rolling["pair_burgers"] = np.concatenate([history.pair_burgers, np.zeros((bonds.handover_i.size, 4))])[order]
    return replace(history, pair_i=pair_i[order], pair_j=pair_j[order], pair_shear=pair_shear[order], **rolling)


def check_guards(scene: Scene, state: State, contacts: Contacts, loads: Loads) -> None:
    """The step guards, before anything moves (docs/model-decisions.md "Guards"); raises SimulationError.

    Order: per disc in id order, a non-finite force, moment, predicted velocity or spin, position or angle (a tiny
    disc's moment of inertia can underflow, 1/I = inf, and 0 * inf is NaN); then the first
    contact (in contact order) deeper than max_overlap of the smaller radius; then the first disc whose predicted
    step (v + (F/m + g) dt for free discs, its velocity for driven ones) exceeds max_travel of its radius; then the
    first disc outside the domain.
    """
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


def wrap_state(scene: Scene, state: State) -> State:
    """Stage 0 of a periodic scene (docs/model-decisions.md "Periodic boundaries"): every disc (driven ones too) with
    x >= x1 takes x - L and n_x += 1, with x < x0 takes x + L and n_x -= 1 (y likewise), once per step."""
    if scene.periodic is None:
        return state
    position, images = wrap(scene.periodic, state.position, state.images)
    return replace(state, position=position, images=images)


def ledger_started(scene: Scene, n: int) -> bool:
    """The energy ledger starts at step N_e with a radius expansion (at step 0 without one)."""
    return scene.growth is None or n >= scene.growth.ledger_start


def effective_scene(scene: Scene, state: State) -> Scene:
    """The scene as this step sees it: removed discs count as driven (never integrated, no energy) and in no
    contact."""
    if state.removed is None or not state.removed.any():
        return scene
    return replace(scene, driven=scene.driven | state.removed, removed=state.removed)


def step(scene: Scene, state: State, no_pull: bool = True) -> tuple[State, StepResult]:
    """Advance one step from t to t + dt. `no_pull=False` (tests only) lets unbonded contacts pull."""
    original = scene
    scene = grown_scene(scene, state.step)  # 0. graded assemblies: this step's radii and masses
    state = remove_outside(scene, state)
    state = wrap_state(scene, state)  # 0. periodic boundaries: wrap into the period (after removals and growth)
    scene = effective_scene(scene, state)
    dt = state.dt
    # 1-2. the bonds first (a bond whose strength is reached breaks and does not act), then the contacts and their
    # forces at t: the contact loop skips the pairs of the contact bonds still intact, and a contact bond broken now
    # leaves its pair an ordinary contact at this step, with the handed-over shear history
    bonded = scene.bonds is not None
    bonds = bond_forces(scene, state) if bonded else None
    breaks = bond_break_records(bonds, state.step, state.time) if bonded else ()
    skip = contact_bond_keys(scene, bonds.state) if bonded else None
    contacts = find_contacts(scene, state.position, state.wall_from, state.wall_to, skip_pairs=skip)
    contact_state = replace(state, history=with_handover(scene, state.history, bonds)) if bonded else state
    forces = contact_forces(scene, contact_state, contacts, no_pull=no_pull)
    acting = BondTerms.of(bonds) if bonded else None
    loads = sum_loads(scene, state, forces, acting)
    try:
        check_guards(scene, state, contacts, loads)
    except SimulationError as stop:  # the breaks of the stopping step stay booked
        stop.bond_breaks = breaks
        raise
    # 2b. servo walls: this step's velocity from this step's wall force (used by the boundary work and the move;
    # the contact forces above used the previous one)
    servo = scene.has_servo
    work_forces = forces
    if servo:
        wall_velocity = servo_velocity(scene, state, loads)
        p = contacts.pair_count
        wall = contacts.w[p:]
        moved = scene.wall_servo[wall]  # servo walls do not spin: their velocity at x_c is v_w
        velocity_j = forces.velocity_j.copy()
        velocity_j[p:] = np.where(moved[:, None], wall_velocity[wall], velocity_j[p:])
        work_forces = replace(forces, velocity_j=velocity_j)
    # 3. local damping
    damping_force, damping_moment = local_damping(scene, state, loads)
    # 4. integrate (velocities now, positions after the ledger has read x(t))
    velocity, spin = integrate_velocities(scene, state, loads, damping_force, damping_moment)
    mean_velocity = 0.5 * (state.velocity + velocity)
    mean_spin = 0.5 * (state.spin + spin)
    position = state.position + velocity * dt
    angle = state.angle + spin * dt
    # 5. ledger at t, then this step's work is booked (with a radius expansion: from step N_e on; before it every
    # term is 0 and nothing is booked, the removed energy included)
    strain = strain_energy(scene, contacts.kn, contacts.ks, contacts.overlap, forces.shear, contacts.elastic,
                           forces.rolling_moment, forces.rolling_stiffness, contacts.burgers, forces.burgers_strain)
    if forces.cohesion is not None:  # the pull's potential -F_c delta (docs "Cohesion")
        strain = strain + cohesion_energy(forces.cohesion, contacts.overlap)
    totals = state.ledger
    if bonded:  # the bonds that acted (intact after this step's breaks)
        strain = strain + float(np.sum(bonds.acting_values("strain")))
        # the breaks of step n are already in the ledger of step n (its strain no longer holds the broken bonds)
        totals = replace(totals, bond_break=totals.bond_break + float(np.sum(bonds.released)))
    ledger, totals = take_ledger(
        scene, totals,
        kinetic_energy(scene, mean_velocity, mean_spin),
        gravitational_energy(scene, state.position, state.images),
        strain,
    )
    work = step_work(scene, work_forces, damping_force, damping_moment, mean_velocity, mean_spin, dt, velocity)
    if bonded:
        work = replace(work, dashpot=work.dashpot + float(np.sum(bonds.acting_values("dashpot"))))
    totals = book_work(totals, work)
    if not ledger_started(scene, state.step):
        ledger, totals = Ledger(*([0.0] * 9)), LedgerTotals()
    driven_ids = np.flatnonzero(original.driven & ~state.removed if state.removed is not None else original.driven)
    result = StepResult(
        step=state.step, time=state.time, dt=dt, dt_critical=state.dt_critical,
        position=state.position, angle=state.angle, velocity=mean_velocity, spin=mean_spin,
        contact_count=contacts.count,
        ratio=unbalanced_ratio(scene, loads.force, forces.force, acting.force if bonded else None),
        ledger=ledger, wall_force=loads.wall_force,
        driven_force=np.column_stack([loads.force[driven_ids], loads.moment[driven_ids]]),
        bond_count=bonds.count if bonded else None,
        measurements=(measure_circles(scene, state.position, contacts, forces, bonds) if scene.has_measure
                      else None),
        images=state.images,
    )
    # 6. walls to t + dt
    time = state.time + dt
    wall_from, wall_to, wall_pivot = wall_geometry(scene, time)
    if servo:  # integrated, not exact: pivot and both ends += v dt
        keep = scene.wall_servo[:, None]
        shift = wall_velocity * dt
        wall_from = np.where(keep, state.wall_from + shift, wall_from)
        wall_to = np.where(keep, state.wall_to + shift, wall_to)
        wall_pivot = np.where(keep, state.wall_pivot + shift, wall_pivot)
    # 7. time step (auto mode)
    dt_next, dt_critical = dt, state.dt_critical
    settings = scene.time_step
    if settings.mode == "auto" and (state.step + 1) % settings.every == 0:
        # bonds broken in this step no longer count
        dt_critical = critical_time_step(scene, contacts, bonds.state.intact if bonded else None)
        if math.isfinite(dt_critical):  # no free disc left (all removed): the step keeps its dt (docs "Time step")
            dt_next = settings.fraction * dt_critical
    new_state = State(step=state.step + 1, time=time, dt=dt_next, dt_critical=dt_critical, position=position,
                      angle=angle, velocity=velocity, spin=spin, wall_from=wall_from, wall_to=wall_to,
                      wall_pivot=wall_pivot, history=new_history(scene, forces), ledger=totals,
                      removed=state.removed, removals=state.removals,
                      wall_velocity=wall_velocity if servo else None,
                      bonds=bonds.state if bonded else None, bond_breaks=state.bond_breaks + breaks,
                      images=state.images)
    return new_state, result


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
                 images=np.zeros((scene.particle_count, 2), np.int64) if scene.periodic is not None else None)
