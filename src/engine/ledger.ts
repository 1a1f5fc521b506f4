/**
 * The energy ledger and the unbalanced force ratio (docs/model-decisions.md "Energy ledger", "Equilibrium"), as
 * reference/ledger.py computes them. Energies in J per unit of the disc model (per metre of thickness for
 * `disc`), taken at time t: kinetic and gravitational energy of the free discs (the integration pass sums them),
 * strain energy of the contacts and bonds (the contact and bond loops sum it); the work of each step (dashpots,
 * slip, local damping, the boundary: walls, driven discs and applied loads; the energy of removed discs and of
 * broken bonds) is accumulated after the ledger of that step is taken, so the ledger of step n holds the work of
 * steps 0..n-1. residual = (E_k + E_g + E_s) - (the same at step 0) - W_b + D_dash + D_slip + D_local + E_removed +
 * E_bondBreak: an O(dt) measure of the integration error, reported, never forced to zero.
 */
import type { WallState } from './walls.ts';

/** The energy ledger at one time (J; per metre of thickness in the disc model's units). */
export interface EnergyLedger {
  kinetic: number;
  gravitational: number;
  strain: number;
  dashpot: number;
  slip: number;
  localDamping: number;
  boundaryWork: number;
  /** Kinetic and gravitational energy the removed discs took out of the run (guards.outside "remove"). */
  removed: number;
  /** Strain energy released by broken bonds. */
  bondBreak: number;
  /** (E_k + E_g + E_s) - (the same at step 0) - boundaryWork + dissipated + removed: an O(dt) error measure. */
  residual: number;
}

/** The work accumulated over the steps so far (reference/state.py LedgerTotals). */
export class LedgerTotals {
  dashpot = 0;
  slip = 0;
  localDamping = 0;
  boundaryWork = 0;
  removed = 0;
  bondBreak = 0;
  /** E_k + E_g + E_s at the ledger's first step; null before it. */
  initialEnergy: number | null = null;
}

/** The work of one step (J), booked after its ledger is taken. */
export interface StepWork {
  dashpot: number;
  slip: number;
  localDamping: number;
  boundaryWork: number;
}

/** A ledger of zeros: the ledger is on but has not started (the radius expansion runs). */
export function emptyLedger(): EnergyLedger {
  return { kinetic: 0, gravitational: 0, strain: 0, dashpot: 0, slip: 0, localDamping: 0, boundaryWork: 0, removed: 0, bondBreak: 0, residual: 0 };
}

/** The ledger at t from the energies at t and the work of the steps before; fixes E(step 0) the first time. */
export function takeLedger(totals: LedgerTotals, kinetic: number, gravitational: number, strain: number): EnergyLedger {
  const stored = kinetic + gravitational + strain;
  if (totals.initialEnergy === null) totals.initialEnergy = stored;
  return {
    kinetic,
    gravitational,
    strain,
    dashpot: totals.dashpot,
    slip: totals.slip,
    localDamping: totals.localDamping,
    boundaryWork: totals.boundaryWork,
    removed: totals.removed,
    bondBreak: totals.bondBreak,
    residual: stored - totals.initialEnergy - totals.boundaryWork + totals.dashpot + totals.slip + totals.localDamping + totals.removed + totals.bondBreak,
  };
}

export function bookWork(totals: LedgerTotals, work: StepWork): void {
  totals.dashpot += work.dashpot;
  totals.slip += work.slip;
  totals.localDamping += work.localDamping;
  totals.boundaryWork += work.boundaryWork;
}

/** `work` plus the work done on the discs by the moving walls this step (J): minus their reactions times their
 *  motion, subtracted wall by wall from `work` (so the sum's rounding is that of one running total). */
export function addWallWork(work: number, walls: WallState, dt: number): number {
  for (let k = 0; k < walls.count; k++) {
    work -= (walls.forceX[k] * walls.velX[k] + walls.forceY[k] * walls.velY[k] + walls.spin[k] * walls.moment[k]) * dt;
  }
  return work;
}

/**
 * ratio = mean over free discs |F_p + m_p g| / mean over contacts and bonds |F_c|: from the sums (N) and counts;
 * null (undefined) without contacts, free discs or any contact force, never NaN or Infinity.
 */
export function unbalancedRatio(unbalancedSum: number, freeCount: number, forceSum: number, carriers: number): number | null {
  return carriers > 0 && freeCount > 0 && forceSum > 0 ? unbalancedSum / freeCount / (forceSum / carriers) : null;
}
