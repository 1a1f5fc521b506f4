/**
 * Bonds (physics.md "Contact bond" and "Parallel bond", seed 3.2.3; docs/model-decisions.md "Bonds"): a list of
 * bonded disc pairs made once at load, each a contact bond (the bonded contact itself: it pulls and does not slip)
 * or a parallel bond (a beam of half-width Rb in parallel with the ordinary contact), both breaking for good.
 *
 * The bonds live in their own structure of arrays, numbered in (i, j) order, so a bonded pair acts at any distance
 * (it need not be a contact candidate) and a scene without bonds pays nothing. While a contact bond is intact the
 * contact loop skips its pair: `markContactBonds` flags the pair's slot after every rebuild of the candidate list,
 * by merging the sorted rows (no lookup in the hot loop).
 */
import type { Bond } from '../scenes/schema.ts';
import { dashpotCoefficient } from '../laws/damping-viscous.ts';
import { BOND_BREAKS, BOND_DASHPOT, BOND_ENERGY, BOND_FN, BOND_FS, BOND_OLD_SHEAR, contactBondForces } from '../laws/bond-contact.ts';
import { BOND_MOMENT, parallelBondForces } from '../laws/bond-parallel.ts';
import { tangentialCoulomb } from '../laws/tangential-coulomb.ts';
import { minimumImage, type DiscState } from './discs.ts';
import type { MaterialTable } from './materials.ts';
import type { PairList } from './contacts.ts';
import type { ModelFlags } from './contact-model.ts';

export const BOND_CONTACT = 0;
export const BOND_PARALLEL = 1;

/** A bond that broke: its number, discs, when, why, and where (the contact point). */
export interface BondBreak {
  bond: number;
  i: number;
  j: number;
  step: number;
  time: number;
  mode: 'tension' | 'shear';
  x: number;
  y: number;
}

/** Sums of one step's bond pass; reset by the caller. */
export interface BondTotals {
  intact: number;
  forceMagnitude: number;
  strainEnergy: number;
  dashpotWork: number;
  /** Energy released by this step's breaks (J). */
  released: number;
}

/** A bonded pair as made at load: discs i < j, its spec, the overlap at t = 0 and min(R_i, R_j). */
export interface BondPair {
  i: number;
  j: number;
  spec: Bond;
  delta: number;
  rmin: number;
}

export class BondState {
  readonly count: number;
  /** The two discs, i < j. */
  readonly first: Int32Array;
  readonly second: Int32Array;
  /** BOND_CONTACT or BOND_PARALLEL. */
  readonly kind: Uint8Array;
  /** 1 while intact. */
  readonly intact: Uint8Array;
  intactCount: number;
  /** Contact bonds: tensile and shear strength (N), and delta_0 = min(overlap at t = 0, 0) (m). */
  readonly strengthN: Float64Array;
  readonly strengthS: Float64Array;
  readonly delta0: Float64Array;
  /** Parallel bonds: A = 2 Rb T, Ib = 2/3 Rb^3 T, Rb, kb_n, kb_s, sigma_c, tau_c. */
  readonly area: Float64Array;
  readonly inertia: Float64Array;
  readonly halfWidth: Float64Array;
  readonly stiffN: Float64Array;
  readonly stiffS: Float64Array;
  /** Stored forces: the contact bond's shear F_s; the parallel bond's Fb_n, Fb_s (N) and Mb (N m). */
  readonly shear: Float64Array;
  readonly normal: Float64Array;
  readonly moment: Float64Array;
  /** Applied normal and shear force of the last step (N; the force on j is F_n n + F_s t), for measurements. */
  readonly appliedN: Float64Array;
  readonly appliedS: Float64Array;
  /** Whether any contact bond exists (the contact loop then checks its skip flags). */
  readonly hasContactBonds: boolean;
  /** Contact bonds by their first disc (CSR over disc ids; bonds are in (i, j) order): for marking slots. */
  readonly rowStart: Int32Array;
  readonly breaks: BondBreak[] = [];

  constructor(pairs: BondPair[], discCount: number, thickness: number) {
    const n = pairs.length;
    this.count = n;
    this.first = new Int32Array(n);
    this.second = new Int32Array(n);
    this.kind = new Uint8Array(n);
    this.intact = new Uint8Array(n).fill(1);
    this.intactCount = n;
    this.strengthN = new Float64Array(n);
    this.strengthS = new Float64Array(n);
    this.delta0 = new Float64Array(n);
    this.area = new Float64Array(n);
    this.inertia = new Float64Array(n);
    this.halfWidth = new Float64Array(n);
    this.stiffN = new Float64Array(n);
    this.stiffS = new Float64Array(n);
    this.shear = new Float64Array(n);
    this.normal = new Float64Array(n);
    this.moment = new Float64Array(n);
    this.appliedN = new Float64Array(n);
    this.appliedS = new Float64Array(n);
    this.rowStart = new Int32Array(discCount + 1);
    let contact = false;
    pairs.forEach((p, b) => {
      this.first[b] = p.i;
      this.second[b] = p.j;
      this.rowStart[p.i + 1]++;
      const s = p.spec;
      if (s.kind === 'contact') {
        contact = true;
        this.kind[b] = BOND_CONTACT;
        this.strengthN[b] = s.normalStrength;
        this.strengthS[b] = s.shearStrength;
        this.delta0[b] = Math.min(p.delta, 0);
      } else {
        this.kind[b] = BOND_PARALLEL;
        this.strengthN[b] = s.tensileStrength;
        this.strengthS[b] = s.shearStrength;
        this.stiffN[b] = s.normalStiffness;
        this.stiffS[b] = s.shearStiffness;
        this.halfWidth[b] = s.radiusMultiplier * p.rmin;
        this.area[b] = 2 * this.halfWidth[b] * thickness;
        this.inertia[b] = (2 / 3) * this.halfWidth[b] ** 3 * thickness;
      }
    });
    for (let i = 0; i < discCount; i++) this.rowStart[i + 1] += this.rowStart[i];
    this.hasContactBonds = contact;
  }
}

/**
 * Flags the candidate slots of the intact contact bonds (the contact loop skips them) and clears their contact
 * state: a bonded pair is not a contact. Called after every rebuild; rows of both are sorted by partner.
 */
export function markContactBonds(list: PairList, bonds: BondState): void {
  const flags = list.bonded;
  flags.fill(0, 0, list.slotCount);
  const { rowStart, partner, active, normalForce, shearForce, sliding } = list;
  const discCount = rowStart.length - 1;
  for (let i = 0; i < discCount; i++) {
    let k = rowStart[i];
    const end = rowStart[i + 1];
    for (let b = bonds.rowStart[i], e = bonds.rowStart[i + 1]; b < e && k < end; b++) {
      if (bonds.kind[b] !== BOND_CONTACT || bonds.intact[b] === 0) continue;
      const j = bonds.second[b];
      while (k < end && partner[k] < j) k++;
      if (k < end && partner[k] === j) {
        flags[k] = 1;
        active[k] = 0;
        normalForce[k] = 0;
        shearForce[k] = 0;
        sliding[k] = 0;
        list.clearHistory(k);
      }
    }
  }
}

/** Scratch of a bond law's results (src/laws/bond-contact.ts, bond-parallel.ts: the BOND_* indices). */
const bondOut = new Float64Array(7);

export function resetBondTotals(t: BondTotals): void {
  t.intact = 0;
  t.forceMagnitude = 0;
  t.strainEnergy = 0;
  t.dashpotWork = 0;
  t.released = 0;
}

/**
 * One step's bond forces (stage 2, before the contact loops), bond by bond in bond order, summed into the discs'
 * forces and moments; a bond whose strength its forces reach breaks instead of acting. `pairs` is the disc-disc candidate list, whose slot a broken contact bond
 * hands its shear force to.
 */
export function bondForces(
  discs: DiscState,
  bonds: BondState,
  pairs: PairList,
  table: MaterialTable,
  flags: ModelFlags,
  dt: number,
  ledger: boolean,
  step: number,
  time: number,
  totals: BondTotals,
): void {
  const { posX, posY, velX, velY, angVel, radius, invMass, material, forceX, forceY, torque } = discs;
  const { first, second, kind, intact, strengthN, strengthS, delta0, area, inertia, halfWidth, stiffN, stiffS, shear, normal, moment } = bonds;
  const normalStiffness = table.normalStiffness;
  const shearStiffness = table.shearStiffness;
  const dampingRatio = table.dampingRatio;
  const frictionTable = table.friction;
  const m = table.count;
  const coulomb = flags.coulomb;
  const viscous = flags.viscous;
  let count = 0, forceMagnitude = 0, strainEnergy = 0, dashpotWork = 0, released = 0;
  for (let b = 0; b < bonds.count; b++) {
    if (intact[b] === 0) continue;
    const i = first[b], j = second[b];
    const inverse = invMass[i] + invMass[j];
    if (inverse === 0) continue; // both dragged in the page: two driven bodies never interact
    const ri = radius[i], rj = radius[j];
    const dx = minimumImage(posX[j] - posX[i], discs.periodX);
    const dy = minimumImage(posY[j] - posY[i], discs.periodY);
    const d = Math.sqrt(dx * dx + dy * dy);
    let nx = 1, ny = 0;
    if (d > 0) { nx = dx / d; ny = dy / d; }
    const delta = ri + rj - d;
    const ai = ri - 0.5 * delta;
    const aj = rj - 0.5 * delta;
    const wi = angVel[i], wj = angVel[j];
    const dvx = velX[j] - velX[i];
    const dvy = velY[j] - velY[i];
    const vn = dvx * nx + dvy * ny;
    const vs = -dvx * ny + dvy * nx - wi * ai - wj * aj;
    let p = 0, kn = 0, ks = 0, old = 0;
    if (kind[b] === BOND_CONTACT) {
      p = material[i] * m + material[j];
      kn = normalStiffness[p];
      let cn = 0, cs = 0;
      if (viscous) {
        const effectiveMass = 1 / inverse;
        cn = dashpotCoefficient(dampingRatio[p], kn, effectiveMass);
        if (coulomb) cs = dashpotCoefficient(dampingRatio[p], shearStiffness[p], effectiveMass);
      }
      if (coulomb) ks = shearStiffness[p];
      contactBondForces(kn, ks, cn, cs, delta - delta0[b], vn, vs, dt, coulomb, ledger, shear, b, strengthN[b], strengthS[b], bondOut);
      old = bondOut[BOND_OLD_SHEAR];
      bondOut[BOND_MOMENT] = 0;
    } else {
      parallelBondForces(normal, shear, moment, b, area[b], inertia[b], halfWidth[b], stiffN[b], stiffS[b], strengthN[b], strengthS[b], vn, vs, wj - wi, dt, ledger, bondOut);
      bondOut[BOND_DASHPOT] = 0;
    }
    const fn = bondOut[BOND_FN], fs = bondOut[BOND_FS], mb = bondOut[BOND_MOMENT], energy = bondOut[BOND_ENERGY], dashpot = bondOut[BOND_DASHPOT];
    const breaks = bondOut[BOND_BREAKS]; // 1 tension, 2 shear
    if (breaks !== 0) {
      // Broken at this step, before acting (as in PFC): nothing applied; a contact bond's pair is an ordinary
      // contact from this step on (the contact loop runs after the bonds).
      intact[b] = 0;
      bonds.intactCount--;
      bonds.appliedN[b] = 0;
      bonds.appliedS[b] = 0;
      let left = 0;
      if (kind[b] === BOND_CONTACT) left = handOver(pairs, i, j, delta, old, frictionTable[p] * kn * delta, kn, ks);
      if (ledger) released += energy - left;
      bonds.breaks.push({ bond: b, i, j, step, time, mode: breaks === 1 ? 'tension' : 'shear', x: posX[i] + ai * nx, y: posY[i] + ai * ny });
      continue;
    }
    bonds.appliedN[b] = fn;
    bonds.appliedS[b] = fs;
    const fx = fn * nx - fs * ny;
    const fy = fn * ny + fs * nx;
    forceX[i] -= fx;
    forceY[i] -= fy;
    torque[i] -= ai * fs + mb;
    forceX[j] += fx;
    forceY[j] += fy;
    torque[j] += mb - aj * fs;
    strainEnergy += energy;
    dashpotWork += dashpot;
    forceMagnitude += Math.sqrt(fx * fx + fy * fy);
    count++;
  }
  totals.intact += count;
  totals.forceMagnitude += forceMagnitude;
  totals.strainEnergy += strainEnergy;
  totals.dashpotWork += dashpotWork;
  totals.released += released;
}

/**
 * A broken contact bond becomes an ordinary contact at once: its slot is no longer skipped, and if the discs touch
 * its shear history is the bond's old shear force capped by Coulomb (the contact loop adds this step's increment).
 * Returns the strain energy K_n delta^2/2 + F_h^2/(2 K_s) that stays in that contact (J).
 */
function handOver(pairs: PairList, i: number, j: number, delta: number, shearForce: number, cap: number, kn: number, ks: number): number {
  let k = pairs.rowStart[i];
  const end = pairs.rowStart[i + 1];
  while (k < end && pairs.partner[k] !== j) k++;
  if (k < end) pairs.bonded[k] = 0;
  if (delta < 0) return 0;
  const kept = shearForce > cap ? cap : shearForce < -cap ? -cap : shearForce;
  if (k < end) {
    // The slot's history starts from zero but for the shear force the contact takes over.
    pairs.clearHistory(k);
    const o = pairs.offsetOf(tangentialCoulomb);
    if (o >= 0) pairs.history[k * pairs.layout.stride + o] = kept;
  }
  return 0.5 * kn * delta * delta + (ks > 0 ? (kept * kept) / (2 * ks) : 0);
}
