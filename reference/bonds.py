"""Bonds (docs/model-decisions.md "Bonds"; physics.md "Contact bond" and "Parallel bond", seed 3.2.3).

Made at load (`make_bonds`): every pair i < j of free discs with d - (R_i + R_j) <= g at the initial positions gets
the bond of the first spec (in list order) whose gap it satisfies and whose `materials` hold both discs' materials.
Bonds are numbered in (i, j) order, at most MAX_BONDS of them.

Every step, in stage 2 *before* the contact loops (`bond_forces`), each bond intact at the start of the step, in
bond order (a bond whose strength its forces reach breaks at this step and does not act: nothing of it is applied,
its strain at t is released):
  kinematics as a contact's: d, n ((1, 0) if d = 0), t, delta = R_i + R_j - d, a_k = R_k - delta/2,
  x_c = x_i + a_i n, v_n, v_s from the velocities at t - dt/2;
  contact bond:  F_el = K_n (delta - delta_0), F_n = F_el - c_n v_n (may pull), F_s = F_s_old - K_s v_s dt (no cap),
                 applied shear F_s - c_s v_s; force on j F_n n + F_sapplied t, moment -a_k F_sapplied on each;
                 strain K_n (delta - delta_0)^2/2 + F_s^2/(2 K_s); dashpot ((F_el - F_n) v_n + (F_s - F_sa) v_s) dt;
                 breaks ("tension") when -F_el >= F_nc, else ("shear") when |F_s| >= F_sc; then the pair is an
                 ordinary contact already at this step (the contact loop runs after the bonds), its history (old
                 shear) F_h = clamp(F_s_old, +-mu K_n delta) if delta >= 0; released energy: its strain minus
                 K_n delta^2/2 + F_h^2/(2 K_s) (nothing subtracted if delta < 0);
  parallel bond: Fb_n += kb_n A (-v_n dt), Fb_s -= kb_s A (v_s dt), Mb -= kb_n Ib (w_j - w_i) dt;
                 force on j Fb_n n + Fb_s t, moment -a_k Fb_s on each, plus Mb on j and -Mb on i;
                 strain Fb_n^2/(2 kb_n A) + Fb_s^2/(2 kb_s A) + Mb^2/(2 kb_n Ib);
                 breaks ("tension") when sigma = -Fb_n/A + |Mb| Rb/Ib >= sigma_c, else ("shear") when
                 tau = |Fb_s|/A >= tau_c; released energy: its strain.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .contacts import burgers_parameters, linear_pair_parameters, viscous_dashpots
from .laws import bond_contact, bond_contact_breaks, bond_parallel, bond_parallel_breaks, effective_mass
from .periodic import periodic_candidate_pairs, separation, separation_rows
from .state import Bonds, BondState, ContactHistory, Periodic, Scene, State

MAX_BONDS = 6_000_000
CANDIDATE_CHUNK = 2_000_000  # candidate pairs examined at a time while making bonds (bounds the memory)
MAX_CELLS_PER_AXIS = 2 ** 30  # cell indices stay small integers; a wider scene gets larger cells (still exact)


class BondLimitError(ValueError):
    """More than MAX_BONDS bonds would be made."""


# ---------------------------------------------------------------- making bonds at load

def _candidate_chunks(position: np.ndarray, radius: np.ndarray, discs: np.ndarray, reach: float):
    """Chunks (i, j) of pairs i < j among `discs` (ids, ascending) that lie in the same or adjacent cells of a grid
    of cells wider than `reach` (>= the largest R_i + R_j + g): every pair with d <= R_i + R_j + g is among them."""
    if discs.size < 2:
        return
    pos = position[discs]
    origin = pos.min(axis=0)
    span = float(np.max(pos.max(axis=0) - origin))
    cell_size = max(reach, span / MAX_CELLS_PER_AXIS) * (1.0 + 1e-6)
    cell = np.floor((pos - origin) / cell_size).astype(np.int64)
    columns = int(cell[:, 0].max()) + 2
    key = cell[:, 1] * columns + cell[:, 0]
    order = np.argsort(key, kind="stable")
    sorted_key = key[order]
    count = discs.size
    for offset_x, offset_y in ((0, 0), (1, 0), (-1, 1), (0, 1), (1, 1)):
        neighbour_x = cell[:, 0] + offset_x
        valid = neighbour_x >= 0
        neighbour_key = (cell[:, 1] + offset_y) * columns + neighbour_x
        low = np.searchsorted(sorted_key, neighbour_key, side="left")
        high = np.searchsorted(sorted_key, neighbour_key, side="right")
        counts = np.where(valid, high - low, 0)
        start = 0
        while start < count:
            # owners [start, stop) with at most CANDIDATE_CHUNK candidates (at least one owner)
            cumulative = np.cumsum(counts[start:])
            stop = start + max(1, int(np.searchsorted(cumulative, CANDIDATE_CHUNK, side="right")))
            part = counts[start:stop]
            total = int(part.sum())
            if total:
                owner = np.repeat(np.arange(start, stop), part)
                run_start = np.repeat(np.cumsum(part) - part, part)
                other = order[np.repeat(low[start:stop], part) + (np.arange(total) - run_start)]
                if offset_x == 0 and offset_y == 0:
                    keep = owner < other
                    owner, other = owner[keep], other[keep]
                a, b = discs[owner], discs[other]
                yield np.minimum(a, b), np.maximum(a, b)
            start = stop


def _periodic_candidate_chunks(position: np.ndarray, discs: np.ndarray, reach: float, periodic: Periodic):
    """The candidates of a periodic scene (docs "Periodic boundaries"): the wrapped cell grid, in chunks of at most
    CANDIDATE_CHUNK pairs."""
    i, j = periodic_candidate_pairs(position, reach, periodic, discs)
    for start in range(0, i.size, CANDIDATE_CHUNK):
        yield i[start:start + CANDIDATE_CHUNK], j[start:start + CANDIDATE_CHUNK]


def make_bonds(specs: list[dict], position: np.ndarray, radius: np.ndarray, driven: np.ndarray,
               disc_material: np.ndarray, material_names: tuple[str, ...], thickness: float,
               periodic: Periodic | None = None) -> Bonds:
    """The bonds of the initial positions (see the module docstring); raises BondLimitError above MAX_BONDS.
    periodic: the scene's periodic boundaries; d is then the minimum-image distance (docs "Periodic boundaries")."""
    material_count = len(material_names)
    allowed = np.zeros((len(specs), material_count), dtype=bool)
    for s, spec in enumerate(specs):
        names = spec.get("materials")
        if names is None:
            allowed[s, :] = True
        else:
            allowed[s, [material_names.index(n) for n in names]] = True
    gaps = np.array([spec["gap"] for spec in specs], dtype=np.float64)
    eligible = ~driven & allowed.any(axis=0)[disc_material]
    discs = np.flatnonzero(eligible)
    found_i, found_j, found_spec = [], [], []
    total = 0
    if discs.size >= 2 and len(specs):
        reach = 2.0 * float(radius[discs].max()) + float(gaps.max())
        chunks = (_candidate_chunks(position, radius, discs, reach) if periodic is None
                  else _periodic_candidate_chunks(position, discs, reach, periodic))
        for i, j in chunks:
            dx = position[j, 0] - position[i, 0]
            dy = position[j, 1] - position[i, 1]
            dx, dy = separation(periodic, dx, dy)
            surface_gap = np.sqrt(dx * dx + dy * dy) - (radius[i] + radius[j])
            spec_of = np.full(i.shape[0], -1, np.int64)
            mat_i, mat_j = disc_material[i], disc_material[j]
            for s in range(len(specs)):
                match = (spec_of < 0) & (surface_gap <= gaps[s]) & allowed[s, mat_i] & allowed[s, mat_j]
                spec_of[match] = s
            keep = spec_of >= 0
            total += int(keep.sum())
            if total > MAX_BONDS:
                raise BondLimitError(f"more than {MAX_BONDS} bonds (at most {MAX_BONDS} in a scene)")
            found_i.append(i[keep])
            found_j.append(j[keep])
            found_spec.append(spec_of[keep])
    if found_i:
        i, j, spec_of = np.concatenate(found_i), np.concatenate(found_j), np.concatenate(found_spec)
    else:
        i, j, spec_of = np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0, np.int64)
    order = np.lexsort((j, i))
    i, j, spec_of = i[order].astype(np.int64), j[order].astype(np.int64), spec_of[order]
    return _bond_constants(specs, spec_of, i, j, position, radius, thickness, periodic)


def _bond_constants(specs, spec_of, i, j, position, radius, thickness, periodic=None) -> Bonds:
    count = i.shape[0]
    parallel = np.array([specs[s]["kind"] == "parallel" for s in spec_of], dtype=bool).reshape(count)

    def per_bond(key_contact, key_parallel, default=0.0):
        values = np.zeros(count)
        for s, spec in enumerate(specs):
            key = key_parallel if spec["kind"] == "parallel" else key_contact
            if key is not None:
                values[spec_of == s] = spec.get(key, default)
        return values

    dx = position[j, 0] - position[i, 0]
    dy = position[j, 1] - position[i, 1]
    dx, dy = separation(periodic, dx, dy)
    delta = radius[i] + radius[j] - np.sqrt(dx * dx + dy * dy)
    delta0 = np.where(parallel, 0.0, np.minimum(delta, 0.0))  # a bond made across a gap is unstressed at t = 0
    multiplier = per_bond(None, "radiusMultiplier", 1.0)
    rb = np.where(parallel, multiplier * np.minimum(radius[i], radius[j]), 0.0)
    return Bonds(
        i=i, j=j, parallel=parallel, delta0=delta0,
        normal_strength=per_bond("normalStrength", "tensileStrength"),
        shear_strength=per_bond("shearStrength", "shearStrength"),
        normal_stiffness=per_bond(None, "normalStiffness"),
        shear_stiffness=per_bond(None, "shearStiffness"),
        radius=rb,
        area=np.where(parallel, 2.0 * rb * thickness, 0.0),
        inertia=np.where(parallel, 2.0 / 3.0 * rb ** 3 * thickness, 0.0),
    )


def initial_bond_state(bonds: Bonds) -> BondState:
    count = bonds.count
    return BondState(intact=np.ones(count, dtype=bool), shear=np.zeros(count), normal=np.zeros(count),
                     moment=np.zeros(count))


def contact_bond_keys(scene: Scene, bond_state: BondState) -> np.ndarray:
    """Sorted keys i N + j of the intact contact bonds: the disc-disc contact loop skips these pairs."""
    bonds = scene.bonds
    chosen = bond_state.intact & ~bonds.parallel
    return bonds.i[chosen] * max(scene.particle_count, 1) + bonds.j[chosen]


# ---------------------------------------------------------------- the bonds of one step

@dataclass(frozen=True)
class BondForces:
    """Stage 2's bond pass (before the contact loops) over the bonds intact at the start of the step, in bond order.

    Per evaluated bond (`evaluated`, E ids): its kinematics and the forces it would apply at t, and whether its
    strength is reached (`broken`). A broken bond does not act at this step: nothing of it is applied or booked but
    `released`. The bonds that act (`acting` = ~broken: intact after this step's breaks) give the per-disc terms,
    the strain and the dashpot work; `acting_*` are the evaluated arrays restricted to them.
    """

    evaluated: np.ndarray  # int64 bond ids intact at the start of the step
    i: np.ndarray
    j: np.ndarray
    parallel: np.ndarray  # bool
    point: np.ndarray  # (E, 2) x_c
    force: np.ndarray  # (E, 2) force on j (F_n n + F_sapplied t, or Fb_n n + Fb_s t)
    torque_i: np.ndarray  # moment on i (N m)
    torque_j: np.ndarray  # moment on j
    strain: np.ndarray  # J, at t (from the forces just computed)
    dashpot: np.ndarray  # J, this step's dashpot work if it acts (contact bonds)
    broken: np.ndarray  # bool: its strength is reached at this step (it breaks and does not act)
    tension: np.ndarray  # bool: mode "tension" (else "shear") where broken
    released: np.ndarray  # J: energy released by a break (0 where not broken)
    state: BondState  # the stored forces after this step, broken bonds no longer intact
    # the contact history a broken contact bond with delta >= 0 leaves to its pair (coulomb only), for this step's
    # contact loop: the pair and F_h = clamp(F_s_old, -mu K_n delta, mu K_n delta)
    handover_i: np.ndarray
    handover_j: np.ndarray
    handover_shear: np.ndarray

    @property
    def acting(self) -> np.ndarray:
        return ~self.broken

    @property
    def count(self) -> int:
        """The bonds that acted at this step (intact after its breaks)."""
        return int(np.count_nonzero(~self.broken))

    def acting_values(self, name: str) -> np.ndarray:
        return getattr(self, name)[~self.broken]


def bond_forces(scene: Scene, state: State) -> BondForces:
    """The bond pass of stage 2 (before the contact loops): the forces at t (velocities at t - dt/2) of the bonds
    intact at the start of the step, their strength test, energies, and the handover of broken contact bonds."""
    bonds, store, dt = scene.bonds, state.bonds, state.dt
    active = np.flatnonzero(store.intact)
    i, j = bonds.i[active], bonds.j[active]
    parallel = bonds.parallel[active]
    position, velocity, spin, radius = state.position, state.velocity, state.spin, scene.radius
    # kinematics: exactly a contact's (the minimum-image separation in a periodic direction)
    dx = position[j, 0] - position[i, 0]
    dy = position[j, 1] - position[i, 1]
    dx, dy = separation(scene.periodic, dx, dy)
    distance = np.sqrt(dx * dx + dy * dy)
    coincident = distance == 0.0
    safe = np.where(coincident, 1.0, distance)
    normal = np.stack([np.where(coincident, 1.0, dx / safe), np.where(coincident, 0.0, dy / safe)], axis=1)
    tangent = np.stack([-normal[:, 1], normal[:, 0]], axis=1)
    delta = radius[i] + radius[j] - distance
    arm_length_i = radius[i] - delta / 2.0
    arm_length_j = radius[j] - delta / 2.0
    point = position[i] + arm_length_i[:, None] * normal
    # x_c - x_j is a separation too: its minimum image (x_c may lie outside the period, x_j at the other side)
    arm_i, arm_j = point - position[i], separation_rows(scene.periodic, point - position[j])
    velocity_i = velocity[i] + np.stack([-spin[i] * arm_i[:, 1], spin[i] * arm_i[:, 0]], axis=1)
    velocity_j = velocity[j] + np.stack([-spin[j] * arm_j[:, 1], spin[j] * arm_j[:, 0]], axis=1)
    relative = velocity_j - velocity_i
    vn = relative[:, 0] * normal[:, 0] + relative[:, 1] * normal[:, 1]
    vs = relative[:, 0] * tangent[:, 0] + relative[:, 1] * tangent[:, 1]

    # ---- contact bonds: the pair's K_n, K_s, c_n, c_s, mu as for a disc-disc contact (bond_pair_parameters)
    mat_i, mat_j = scene.disc_material[i], scene.disc_material[j]
    coulomb = scene.tangential == "coulomb"
    kn, ks, mu, restitution, burgers = bond_pair_parameters(scene, mat_i, mat_j)
    cn, cs = viscous_dashpots(scene, restitution, kn, ks, effective_mass(scene.inv_mass[i], scene.inv_mass[j]),
                              burgers)
    shear_old = store.shear[active]
    elastic, fn, fs, fs_applied, contact_strain, contact_dashpot = bond_contact(
        shear_old, delta - bonds.delta0[active], vn, vs, dt, kn, ks, cn, cs, coulomb)

    # ---- parallel bonds: incremental Fb_n, Fb_s, Mb
    fbn, fbs, mb, parallel_strain, sigma, tau = bond_parallel(
        store.normal[active], store.shear[active], store.moment[active], vn, vs, spin[j] - spin[i], dt,
        bonds.normal_stiffness[active], bonds.shear_stiffness[active], bonds.area[active], bonds.inertia[active],
        bonds.radius[active])

    # ---- forces and moments (as they would be applied this step)
    normal_part = np.where(parallel, fbn, fn)
    shear_part = np.where(parallel, fbs, fs_applied)
    force = normal_part[:, None] * normal + shear_part[:, None] * tangent
    moment = np.where(parallel, mb, 0.0)
    torque_i = -arm_length_i * shear_part - moment
    torque_j = -arm_length_j * shear_part + moment
    strain = np.where(parallel, parallel_strain, contact_strain)
    dashpot = np.where(parallel, 0.0, contact_dashpot)

    # ---- the strength test with the forces just computed: a bond that reaches it breaks and does not act
    normal_strength, shear_strength = bonds.normal_strength[active], bonds.shear_strength[active]
    contact_tension, contact_shear = bond_contact_breaks(elastic, fs, normal_strength, shear_strength)
    parallel_tension, parallel_shear = bond_parallel_breaks(sigma, tau, normal_strength, shear_strength)
    tension = np.where(parallel, parallel_tension, contact_tension)
    broken = tension | np.where(parallel, parallel_shear, contact_shear)
    # the ordinary contact a broken contact bond leaves at this step: shear history F_h if delta >= 0
    touching = delta >= 0.0
    handed = np.clip(shear_old, -(mu * kn * delta), mu * kn * delta) if coulomb else np.zeros(active.size)
    with np.errstate(divide="ignore", invalid="ignore"):
        left_behind = kn * delta * delta / 2.0
        if coulomb:
            left_behind = left_behind + handed * handed / (2.0 * ks)
    left_behind = np.where(touching, left_behind, 0.0)
    released = np.where(broken, np.where(parallel, parallel_strain, contact_strain - left_behind), 0.0)
    handover = broken & ~parallel & touching & coulomb

    shear_store, normal_store, moment_store = store.shear.copy(), store.normal.copy(), store.moment.copy()
    shear_store[active] = np.where(parallel, fbs, fs)
    normal_store[active] = np.where(parallel, fbn, 0.0)
    moment_store[active] = moment
    intact = store.intact.copy()
    intact[active[broken]] = False
    return BondForces(
        evaluated=active, i=i, j=j, parallel=parallel, point=point, force=force, torque_i=torque_i,
        torque_j=torque_j, strain=strain, dashpot=dashpot, broken=broken, tension=tension, released=released,
        state=BondState(intact=intact, shear=shear_store, normal=normal_store, moment=moment_store),
        handover_i=i[handover], handover_j=j[handover], handover_shear=handed[handover],
    )


def bond_pair_parameters(scene: Scene, mat_i: np.ndarray, mat_j: np.ndarray):
    """(K_n, K_s, mu, e, burgers) of contact bonds between discs of these materials: "the pair's as for a contact"
    (docs/model-decisions.md "Bonds"). A linear pair: the series stiffnesses, the smaller friction and restitution,
    `contactTypes.discDisc` replacing them where given ("Contacts", "Per contact type"). A Burgers pair (both materials
    give `burgers`; "burgers" True): the Maxwell stiffnesses K_m,n and K_m,s (the instantaneous stiffnesses, those of
    its dt_crit; the type's stiffnesses do not change a Burgers pair) and no viscous damping (the caller sets
    c_n = c_s = 0); mu as a linear pair's (the type's friction applies)."""
    kn, ks, mu, restitution = linear_pair_parameters(scene, mat_i, mat_j, "discDisc")
    burgers = np.zeros(np.asarray(mat_i).size, dtype=bool)
    if scene.has_burgers:
        burgers, params = burgers_parameters(scene, mat_i, mat_j)
        kn = np.where(burgers, params[:, 0], kn)
        if scene.tangential == "coulomb":
            ks = np.where(burgers, params[:, 4], ks)
    return kn, ks, mu, restitution, burgers


def bond_break_records(forces: BondForces, step: int, time: float) -> tuple:
    """The breaks of this step in bond order: (bond, i, j, step, time, mode, x_c, y_c)."""
    return tuple(
        (int(forces.evaluated[k]), int(forces.i[k]), int(forces.j[k]), step, time,
         "tension" if forces.tension[k] else "shear", float(forces.point[k, 0]), float(forces.point[k, 1]))
        for k in np.flatnonzero(forces.broken))


def bond_stiffness(scene: Scene, intact: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per intact bond (in bond order): (i, j, k_tran, k_rot on i, k_rot on j) for the critical time step:
    a contact bond K_n + K_s and K_s R_p^2; a parallel bond (kb_n + kb_s) A and kb_s A R_p^2 + kb_n Ib."""
    bonds = scene.bonds
    chosen = np.flatnonzero(intact)
    i, j = bonds.i[chosen], bonds.j[chosen]
    parallel = bonds.parallel[chosen]
    mat_i, mat_j = scene.disc_material[i], scene.disc_material[j]
    kn, ks, _, _, _ = bond_pair_parameters(scene, mat_i, mat_j)
    kbn, kbs = bonds.normal_stiffness[chosen], bonds.shear_stiffness[chosen]
    area, inertia = bonds.area[chosen], bonds.inertia[chosen]
    r2_i, r2_j = scene.radius[i] ** 2, scene.radius[j] ** 2
    tran = np.where(parallel, (kbn + kbs) * area, kn + ks)
    rot_i = np.where(parallel, kbs * area * r2_i + kbn * inertia, ks * r2_i)
    rot_j = np.where(parallel, kbs * area * r2_j + kbn * inertia, ks * r2_j)
    return i, j, tran, rot_i, rot_j


# ---------------------------------------------------------------- the bond pass as the step calls it (None without bonds)

def bond_pass(scene: Scene, state: State) -> BondForces | None:
    """Stage 2's bond pass (`bond_forces`), None in a scene without bonds."""
    return bond_forces(scene, state) if scene.bonds is not None else None


def skipped_pairs(scene: Scene, bonds: BondForces | None) -> np.ndarray | None:
    """The keys of the pairs the contact loop skips: the contact bonds still intact after this step's breaks."""
    return contact_bond_keys(scene, bonds.state) if bonds is not None else None


def step_breaks(bonds: BondForces | None, step: int, time: float) -> tuple:
    """The break records of this step (`bond_break_records`); () without bonds."""
    return bond_break_records(bonds, step, time) if bonds is not None else ()


@dataclass(frozen=True)
class BondTerms:
    """The per-disc terms of the bonds that act at this step (intact after its breaks), in bond order."""

    i: np.ndarray
    j: np.ndarray
    force: np.ndarray  # (B, 2) force on j; on i its opposite
    torque_i: np.ndarray
    torque_j: np.ndarray


def acting_bonds(bonds: BondForces | None) -> BondTerms | None:
    """The acting bonds' terms for the per-disc sums; None without bonds."""
    if bonds is None:
        return None
    return BondTerms(i=bonds.acting_values("i"), j=bonds.acting_values("j"), force=bonds.acting_values("force"),
                     torque_i=bonds.acting_values("torque_i"), torque_j=bonds.acting_values("torque_j"))


def handed_over(scene: Scene, state: State, bonds: BondForces | None) -> State:
    """The state this step's contact loop reads: its history with the handover of the contact bonds broken at this
    step (`with_handover`); the state itself without bonds."""
    if bonds is None:
        return state
    return replace(state, history=with_handover(scene, state.history, bonds))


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
