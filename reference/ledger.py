"""Energy ledger and mean unbalanced force ratio (docs/model-decisions.md, same-named sections).

Energies are J per unit of the disc model (per metre of thickness t for `disc`), taken at time t:
  kinetic       E_k = sum over free discs 1/2 m |vbar|^2 + 1/2 I wbar^2   (vbar, wbar: mean of the half steps)
  gravitational E_g = - sum over free discs m g . x   (periodic scenes: x + n_x L, the unwrapped position)
  strain        E_s = sum over contacts K_n delta^2/2 + F_s^2/(2 K_s)    (second term only with coulomb)
                Hertz-Mindlin: 2/5 F_el delta + F_s^2/(2 K_s), the second term 0 where K_s = 0
Work accumulated per step and contact (v_n, v_s at t - dt/2, forces as applied):
  dashpot       D_dash += ((F_el - F_n) v_n + (F_s - F_s_applied) v_s) dt   (F_el = K_n delta, or A delta^(3/2))
  slip          D_slip += |F_s| |F_s* - F_s| / K_s   while sliding
                (+ |M_r| |M_r* - M_r| / k_r while the rolling moment slips; and the strain gains M_r^2/(2 k_r))
  local damping D_local += -sum (F_d . vbar + M_d wbar) dt
  boundary work W_b += sum over contacts with a wall or driven disc (-force on that body) . (its velocity at x_c) dt
                + sum over loaded free discs F_load . v(t + dt/2) dt   (applied loads, docs "Bodies" and "Energy
                ledger": booked with step n's other work, so the ledger of step n holds F_load . (x(t_n) - x(t_0)))
Bonds (docs/model-decisions.md "Bonds"): the intact bonds add their strain to E_s and a contact bond its dashpot
work to D_dash; E_bondBreak accumulates the strain energy released by the breaks, those of step n already in the
ledger of step n (whose E_s no longer holds the broken bonds).
residual = (E_k + E_g + E_s) - (same at step 0) - W_b + D_dash + D_slip + D_local + E_removed + E_bondBreak; the
accumulators hold the work of steps 0..n-1 when the ledger of step n is taken. It is O(dt), reported, not forced
to zero. `bondBreak` is 0 in a scene without bonds.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .applied_loads import with_load_work
from .burgers import with_burgers_work
from .clumps import clump_energies, clump_out_of_balance
from .growth import ledger_started
from .laws import cohesion_energy
from .periodic import unwrapped
from .rolling import with_rolling_power, with_rolling_slip
from .state import LedgerTotals, Scene, State


@dataclass(frozen=True)
class Ledger:
    kinetic: float
    gravitational: float
    strain: float
    dashpot: float
    slip: float
    local_damping: float
    boundary_work: float
    removed: float
    residual: float
    bond_break: float = 0.0

    def as_trace(self) -> dict:
        return {
            "kinetic": self.kinetic,
            "gravitational": self.gravitational,
            "strain": self.strain,
            "dashpot": self.dashpot,
            "slip": self.slip,
            "localDamping": self.local_damping,
            "boundaryWork": self.boundary_work,
            "removed": self.removed,
            "bondBreak": self.bond_break,
            "residual": self.residual,
        }


@dataclass(frozen=True)
class StepWork:
    """Work booked by one step (J)."""

    dashpot: float
    slip: float
    local_damping: float
    boundary_work: float
    bond_break: float = 0.0  # unused: the step books its breaks' energy before its ledger (step.py)


def kinetic_energy(scene: Scene, mean_velocity: np.ndarray, mean_spin: np.ndarray) -> float:
    free = scene.free
    v = mean_velocity[free]
    w = mean_spin[free]
    return float(np.sum(0.5 * scene.mass[free] * (v[:, 0] * v[:, 0] + v[:, 1] * v[:, 1])
                        + 0.5 * scene.inertia[free] * w * w))


def gravitational_energy(scene: Scene, position: np.ndarray, images: np.ndarray | None = None) -> float:
    """-sum m g . x over the free discs; in a periodic scene x is the unwrapped position x + n_x L (docs "Periodic
    boundaries": a disc falling down a periodic chute loses potential energy for good)."""
    free = scene.free
    x = unwrapped(scene.periodic, position, images)[free]
    g = scene.gravity
    return float(-np.sum(scene.mass[free] * (g[0] * x[:, 0] + g[1] * x[:, 1])))


def strain_energy(scene: Scene, kn, ks, overlap, shear, elastic=None, rolling_moment=None,
                  rolling_stiffness=None, burgers=None, burgers_strain=None) -> float:
    """Per contact: linear K_n delta^2/2; Hertz-Mindlin 2/5 F_el delta (the integral of A delta^(3/2)); plus
    F_s^2/(2 K_s) with coulomb (0 where K_s = 0, a Hertz contact at zero overlap); plus M_r^2/(2 k_r) with rolling
    resistance (0 where k_r = 0). `elastic` (F_el) is needed for Hertz only; the rolling arguments only with
    rolling "linear". A Burgers contact (`burgers` mask) stores `burgers_strain` instead: F_n^2/(2 K_m) +
    K_k u_kn^2/2 and the shear's (docs/model-decisions.md "Burgers contacts")."""
    if scene.normal == "hertz":
        energy = 2.0 / 5.0 * elastic * overlap
    else:
        energy = kn * overlap * overlap / 2.0
    if scene.tangential == "coulomb":
        stiff = ks > 0
        energy = energy + np.where(stiff, shear * shear / (2.0 * np.where(stiff, ks, 1.0)), 0.0)
    if rolling_moment is not None:
        stiff = rolling_stiffness > 0
        energy = energy + np.where(stiff, rolling_moment * rolling_moment
                                   / (2.0 * np.where(stiff, rolling_stiffness, 1.0)), 0.0)
    if burgers is not None:
        energy = np.where(burgers, burgers_strain, energy)
    return float(np.sum(energy))


def take_ledger(scene: Scene, totals: LedgerTotals, kinetic: float, gravitational: float,
                strain: float) -> tuple[Ledger, LedgerTotals]:
    """The ledger at t from the energies at t and the work of the steps before; fixes E(step 0) the first time."""
    energy = kinetic + gravitational + strain
    if totals.initial_energy is None:
        totals = replace(totals, initial_energy=energy)
    residual = (energy - totals.initial_energy - totals.boundary_work + totals.dashpot + totals.slip
                + totals.local_damping + totals.removed + totals.bond_break)
    ledger = Ledger(kinetic=kinetic, gravitational=gravitational, strain=strain, dashpot=totals.dashpot,
                    slip=totals.slip, local_damping=totals.local_damping, boundary_work=totals.boundary_work,
                    removed=totals.removed, residual=residual, bond_break=totals.bond_break)
    return ledger, totals


def book_work(totals: LedgerTotals, work: StepWork) -> LedgerTotals:
    return replace(totals, dashpot=totals.dashpot + work.dashpot, slip=totals.slip + work.slip,
                   local_damping=totals.local_damping + work.local_damping,
                   boundary_work=totals.boundary_work + work.boundary_work,
                   bond_break=totals.bond_break + work.bond_break)


def unbalanced_ratio(scene: Scene, contact_force_sum: np.ndarray, contact_force: np.ndarray,
                     bond_force: np.ndarray | None = None, clump_step=None) -> float | None:
    """ratio = mean over free discs |F_p + m_p g| / mean over contacts |F_n n + F_s t| (applied shear).

    F_p is the contact force sum at t (local damping excluded; with bonds it includes their forces, with applied
    loads the disc's F_load; the denominator has neither load nor weight in it). With bonds the
    denominator averages |force on j| over the contacts and the bonds that acted this step together
    (`bond_force`, in bond order after the contacts). None (undefined) without a contact (or bond), without a
    free disc, or when every such force is zero. With clumps (`clump_step`, docs "Clumps") the numerator averages
    over the free discs and the clumps, |F + m g| of a clump's force sum F.
    """
    free = scene.free
    if bond_force is not None and bond_force.shape[0]:
        contact_force = np.concatenate([contact_force, bond_force])
    bodies = clump_out_of_balance(scene, clump_step)
    if contact_force.shape[0] == 0 or not (free.any() or (bodies is not None and bodies.size)):
        return None
    out_of_balance = contact_force_sum[free] + scene.mass[free][:, None] * scene.gravity[None, :]
    magnitudes = np.sqrt(out_of_balance[:, 0] ** 2 + out_of_balance[:, 1] ** 2)
    numerator = np.mean(magnitudes if bodies is None else np.concatenate([magnitudes, bodies]))
    denominator = np.mean(np.sqrt(contact_force[:, 0] ** 2 + contact_force[:, 1] ** 2))
    if denominator == 0.0:
        return None
    return float(numerator / denominator)


def step_work(scene: Scene, forces, damping_force, damping_moment, mean_velocity, mean_spin,
              dt: float, new_velocity: np.ndarray | None = None) -> StepWork:
    """The work one step books into the ledger (the formulas above), from stage 2's ContactForces `forces`.
    `new_velocity` (v(t + dt/2)) is needed with applied loads: their work F_load . v(t + dt/2) dt joins the boundary
    work."""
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
    dashpot_each, slip_each = with_burgers_work(forces, dashpot_each, slip_each)
    dashpot = np.sum(dashpot_each)
    slip = np.sum(with_rolling_slip(forces, slip_each))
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
    dot_i, dot_j = with_rolling_power(forces, dot_i, dot_j)  # the moment on a driven body times its spin
    boundary = np.sum(np.where(i_driven, dot_i * dt, 0.0) + np.where(j_driven, dot_j * dt, 0.0))
    boundary = with_load_work(scene, boundary, new_velocity, dt)  # W_b += sum F_load . v(t + dt/2) dt
    return StepWork(dashpot=float(dashpot), slip=float(slip), local_damping=float(local),
                    boundary_work=float(boundary))


def step_ledger(scene: Scene, state: State, forces, work_forces, bonds, damping_force, damping_moment,
                mean_velocity, mean_spin, new_velocity, clump_step=None) -> tuple[Ledger, LedgerTotals]:
    """Stage 5: the ledger at t (energies at t, the work of the steps before), then this step's work booked.

    `forces`: stage 2's ContactForces; `work_forces` the same as the boundary work reads them (a servo wall's
    velocity of this step); `bonds` the step's BondForces (None without bonds): the acting bonds' strain and dashpot
    work, and the energy released by this step's breaks, already in the ledger of this step (its strain no longer
    holds the broken bonds). With a radius expansion every term is 0 before step N_e and nothing is booked (the
    removed energy included). With clumps (`clump_step`) their bodies' kinetic and gravitational energy and local
    damping join the free discs' (docs "Clumps", "Energy ledger"; the members add nothing themselves)."""
    contacts = forces.contacts
    strain = strain_energy(scene, contacts.kn, contacts.ks, contacts.overlap, forces.shear, contacts.elastic,
                           forces.rolling_moment, forces.rolling_stiffness, contacts.burgers, forces.burgers_strain)
    if forces.cohesion is not None:  # the pull's potential -F_c delta (docs "Cohesion")
        strain = strain + cohesion_energy(forces.cohesion, contacts.overlap)
    totals = state.ledger
    if bonds is not None:  # the bonds that acted (intact after this step's breaks)
        strain = strain + float(np.sum(bonds.acting_values("strain")))
        totals = replace(totals, bond_break=totals.bond_break + float(np.sum(bonds.released)))
    clump_kinetic, clump_gravitational, clump_local = clump_energies(scene, state, clump_step)
    ledger, totals = take_ledger(
        scene, totals,
        kinetic_energy(scene, mean_velocity, mean_spin) + clump_kinetic,
        gravitational_energy(scene, state.position, state.images) + clump_gravitational,
        strain,
    )
    work = step_work(scene, work_forces, damping_force, damping_moment, mean_velocity, mean_spin, state.dt,
                     new_velocity)
    if clump_step is not None:
        work = replace(work, local_damping=work.local_damping + clump_local)
    if bonds is not None:
        work = replace(work, dashpot=work.dashpot + float(np.sum(bonds.acting_values("dashpot"))))
    totals = book_work(totals, work)
    if not ledger_started(scene, state.step):
        return Ledger(*([0.0] * 9)), LedgerTotals()
    return ledger, totals
