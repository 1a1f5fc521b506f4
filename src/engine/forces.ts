/**
 * Contact forces (physics.md "Kinematics of a contact" and "Contact laws"): for every candidate pair, the exact
 * contact test, then the kinematics at the contact point and the scene's laws, summed into the discs' forces and
 * moments and the walls' reactions. Positions at t, velocities at t - dt/2.
 *
 * Conventions: n from i to j (from the disc to the wall), t = (-n_y, n_x), overlap delta > 0 in compression,
 * v_n > 0 opening; the force on j is F_n n + F_s t, on i its opposite. With a_k = R_k - delta/2 the contact point
 * is x_i + a_i n = x_j - a_j n, so v_s = (v_j - v_i).t - w_i a_i - w_j a_j and the moment on each body is
 * -a_k F_s (the general cross(x_c - x_k, F_k) of eq. 36 written out for this geometry).
 *
 * The loop allocates nothing and branches only on the scene's model flags, which are constant in a run.
 * The disc-disc and disc-wall loops repeat the law block on purpose: a shared law function (tried, with the
 * slot's results passed back through the pair arrays) cost 15 to 25 % of the benchmark's speed (9.5 -> 7.3 M
 * particle-steps/s at 1,000 discs, 8.7 -> 6.6 M at 10,000), since V8 does not inline a body that size.
 */
import { coulombCap, shearTrial } from '../laws/tangential-coulomb.ts';
import { clippedNormalForce } from '../laws/normal-linear.ts';
import { hertzRadius } from '../laws/hertz-mindlin.ts';
import { dashpotCoefficient } from '../laws/damping-viscous.ts';
import { burgersStep } from '../laws/burgers.ts';

/** Scratch of a Burgers step's results (F_n, F_s, strain, dissipated, slid): see burgersStep. */
const burgersOut = new Float64Array(5);
import type { DiscState } from './discs.ts';
import type { MaterialTable } from './materials.ts';
import type { PairList } from './contacts.ts';
import type { WallState } from './walls.ts';

/** What the scene's contact model turns on. */
export interface ModelFlags {
  shear: boolean;
  viscous: boolean;
  /** Lets unbonded contacts pull (no clip at F_n = 0). Not a scene option: only tests that measure the unclipped
   * spring-dashpot of physics.md's restitution check use it. */
  pull: boolean;
  /** The overlap guard: an overlap above this fraction of the smaller radius is reported (guards.maxOverlap). */
  overlapLimit: number;
  /** The Hertz-Mindlin law instead of the linear one (contactModel.normal "hertz"). */
  hertz: boolean;
  /** Rolling resistance (contactModel.rolling "linear"). */
  rolling: boolean;
}

/** Sums of one step's contact pass; reset by the caller. */
export interface ContactTotals {
  contacts: number;
  /** Sum over contacts of |F_c| (N), for the unbalanced force ratio. */
  forceMagnitude: number;
  /** Energy of this step (J): dashpot and slip dissipation, strain energy at t. */
  dashpotWork: number;
  slipWork: number;
  strainEnergy: number;
  /** The first contact whose overlap broke the guard: disc, partner (a disc, or -1 - wall), overlap (m). */
  overlapDisc: number;
  overlapPartner: number;
  overlapDepth: number;
}

export function resetTotals(t: ContactTotals): void {
  t.overlapDisc = -1;
  t.overlapPartner = -1;
  t.overlapDepth = 0;
  t.contacts = 0;
  t.forceMagnitude = 0;
  t.dashpotWork = 0;
  t.slipWork = 0;
  t.strainEnergy = 0;
}

export function discDiscForces(
  discs: DiscState,
  pairs: PairList,
  table: MaterialTable,
  flags: ModelFlags,
  dt: number,
  ledger: boolean,
  totals: ContactTotals,
): void {
  const { posX, posY, velX, velY, angVel, radius, invMass, material, forceX, forceY, torque, count } = discs;
  const { rowStart, partner, shear, normalForce, shearForce, active, sliding } = pairs;
  const kTable = table.pairNormalStiffness;
  const ksTable = table.pairShearStiffness;
  const muTable = table.pairFriction;
  const betaTable = table.pairDampingRatio;
  const m = table.count;
  const hasShear = flags.shear;
  const viscous = flags.viscous;
  const pull = flags.pull;
  const hertz = flags.hertz;
  const hertzTable = table.pairHertz;
  const mindlinTable = table.pairMindlin;
  const overlap = pairs.overlap;
  const hasRolling = flags.rolling;
  const rollingMoment = pairs.rolling;
  const rollingTable = table.pairRollingFriction;
  const burgers = pairs.hasBurgers;
  const burgersPair = table.pairBurgers;
  const burgersPar = table.burgersParameters;
  const overlapLimit = flags.overlapLimit;
  const px = discs.periodX, py = discs.periodY, halfX = 0.5 * px, halfY = 0.5 * py;
  // Slots of intact contact bonds are skipped (the bond loop computes the bonded contact).
  const bonded = pairs.bonded;
  const skipBonded = bonded.length > 0;
  let contacts = 0, forceMagnitude = 0, dashpotWork = 0, slipWork = 0, strainEnergy = 0;
  let badDisc = -1, badPartner = -1, badDepth = 0;

  for (let i = 0; i < count; i++) {
    const xi = posX[i], yi = posY[i], ri = radius[i];
    const vxi = velX[i], vyi = velY[i], wi = angVel[i];
    const rowMaterial = material[i] * m;
    let fxi = 0, fyi = 0, mi = 0;
    for (let k = rowStart[i], end = rowStart[i + 1]; k < end; k++) {
      if (skipBonded && bonded[k] !== 0) continue;
      const j = partner[k];
      let dx = posX[j] - xi;
      let dy = posY[j] - yi;
      // minimum image across a periodic boundary (docs/model-decisions.md "Periodic boundaries")
      if (px > 0) { if (dx > halfX) dx -= px; else if (dx < -halfX) dx += px; }
      if (py > 0) { if (dy > halfY) dy -= py; else if (dy < -halfY) dy += py; }
      const rj = radius[j];
      const sum = ri + rj;
      const d2 = dx * dx + dy * dy;
      if (d2 > sum * sum) {
        if (active[k] !== 0) {
          active[k] = 0;
          normalForce[k] = 0;
          shearForce[k] = 0;
          sliding[k] = 0;
          if (hasShear) shear[k] = 0;
          if (hasRolling) rollingMoment[k] = 0;
          if (burgers) { pairs.burgersForce[k] = 0; pairs.kelvinN[k] = 0; pairs.kelvinS[k] = 0; pairs.lastOverlap[k] = 0; }
        }
        continue;
      }
      active[k] = 1;
      contacts++;
      const d = Math.sqrt(d2);
      let nx = 1, ny = 0;
      if (d > 0) { nx = dx / d; ny = dy / d; }
      const delta = sum - d;
      if (delta > overlapLimit * (ri < rj ? ri : rj)) {
        if (badDisc < 0) { badDisc = i; badPartner = j; badDepth = delta; }
      }
      const ai = ri - 0.5 * delta;
      const aj = rj - 0.5 * delta;
      const dvx = velX[j] - vxi;
      const dvy = velY[j] - vyi;
      const vn = dvx * nx + dvy * ny;
      const vs = -dvx * ny + dvy * nx - wi * ai - angVel[j] * aj;
      const p = rowMaterial + material[j];
      if (burgers && burgersPair[p] !== 0) {
        // A Burgers contact (docs/model-decisions.md "Burgers contacts"): its own dashpots, no rolling resistance.
        burgersStep(pairs, k, burgersPar, 8 * p, delta, vs, dt, hasShear, muTable[p], ledger, burgersOut);
        const bn = burgersOut[0], bs = burgersOut[1];
        normalForce[k] = bn;
        shearForce[k] = bs;
        sliding[k] = burgersOut[4];
        const bx = bn * nx - bs * ny;
        const by = bn * ny + bs * nx;
        fxi -= bx;
        fyi -= by;
        mi -= ai * bs;
        forceX[j] += bx;
        forceY[j] += by;
        torque[j] -= aj * bs;
        if (ledger) { strainEnergy += burgersOut[2]; dashpotWork += burgersOut[3]; }
        forceMagnitude += Math.sqrt(bx * bx + by * by);
        continue;
      }
      // The normal law: elastic force, the stiffness its dashpot and cap use, the shear stiffness.
      let elasticNormal: number, dampStiffness: number, ks = 0;
      if (hertz) {
        const rStar = hertzRadius(ri, rj);
        const a = hertzTable[p] * Math.sqrt(2 * rStar);
        const root = Math.sqrt(delta);
        elasticNormal = a * delta * root;
        dampStiffness = 1.5 * a * root;
        if (hasShear) ks = mindlinTable[p] * Math.cbrt(rStar * elasticNormal);
        overlap[k] = delta;
      } else {
        const kn = kTable[p];
        elasticNormal = kn * delta;
        dampStiffness = kn;
        if (hasShear) ks = ksTable[p];
      }
      let cn = 0;
      let effectiveMass = 0;
      if (viscous) {
        effectiveMass = 1 / (invMass[i] + invMass[j]);
        cn = dashpotCoefficient(betaTable[p], dampStiffness, effectiveMass);
      }
      const fn = pull ? elasticNormal - cn * vn : clippedNormalForce(elasticNormal, cn, vn);
      let fs = 0;
      if (hasShear) {
        const trial = shearTrial(shear[k], ks, vs * dt);
        const elastic = coulombCap(trial, hertz ? muTable[p] * elasticNormal : muTable[p] * kTable[p] * delta);
        shear[k] = elastic;
        const slides = elastic !== trial;
        sliding[k] = slides ? 1 : 0;
        fs = elastic;
        if (!slides && viscous) fs = elastic - dashpotCoefficient(betaTable[p], ks, effectiveMass) * vs;
        if (ledger && ks > 0) {
          strainEnergy += (elastic * elastic) / (2 * ks);
          dashpotWork += (elastic - fs) * vs * dt;
          if (slides) slipWork += (Math.abs(elastic) * Math.abs(trial - elastic)) / ks;
        }
      }
      normalForce[k] = fn;
      shearForce[k] = fs;
      const fx = fn * nx - fs * ny;
      const fy = fn * ny + fs * nx;
      fxi -= fx;
      fyi -= fy;
      mi -= ai * fs;
      forceX[j] += fx;
      forceY[j] += fy;
      torque[j] -= aj * fs;
      if (hasRolling) {
        // Rolling resistance (docs/model-decisions.md): M_r on j, -M_r on i, k_r = K_s Rbar^2, cap mu_r Rbar F_el.
        const rbar = (ri * rj) / (ri + rj);
        const kr = ks * rbar * rbar;
        const trialM = rollingMoment[k] - kr * (angVel[j] - wi) * dt;
        const moment = coulombCap(trialM, rollingTable[p] * rbar * elasticNormal);
        rollingMoment[k] = moment;
        torque[j] += moment;
        mi -= moment;
        if (ledger && kr > 0) {
          strainEnergy += (moment * moment) / (2 * kr);
          if (moment !== trialM) slipWork += (Math.abs(moment) * Math.abs(trialM - moment)) / kr;
        }
      }
      if (ledger) {
        // strain: the integral of the elastic force, 1/2 K_n delta^2 (linear) or 2/5 F_el delta (Hertz)
        strainEnergy += hertz ? 0.4 * elasticNormal * delta : 0.5 * elasticNormal * delta;
        dashpotWork += (elasticNormal - fn) * vn * dt;
      }
      forceMagnitude += Math.sqrt(fx * fx + fy * fy);
    }
    forceX[i] += fxi;
    forceY[i] += fyi;
    torque[i] += mi;
  }
  totals.contacts += contacts;
  totals.forceMagnitude += forceMagnitude;
  totals.dashpotWork += dashpotWork;
  totals.slipWork += slipWork;
  totals.strainEnergy += strainEnergy;
  if (badDisc >= 0 && totals.overlapDisc < 0) {
    totals.overlapDisc = badDisc;
    totals.overlapPartner = badPartner;
    totals.overlapDepth = badDepth;
  }
}

/** Values per disc-disc slot that the linear kernel reads instead of the tables, the masses and the radii. */
export const PAIR_CONSTANTS = 8;

/**
 * The linear kernel's per-slot constants, filled after each rebuild of the candidate list (and after anything
 * that changes a pair's materials, masses or radii): per slot k at 8 k, K_n, c_n, K_s, c_s, mu K_n, the overlap
 * guard's limit overlapLimit min(R_i, R_j), R_j and R_i + R_j. Each is the very expression the general loop
 * evaluates per contact and step (c = 2 beta sqrt(K m_eff): a sqrt and a division per contact per step there), so
 * the kernel's results are the same bits.
 */
export class PairConstants {
  values = new Float64Array(0);
  /** The neighbour build (NeighborStats.builds) the values are for; -1: stale. */
  build = -1;

  fill(discs: DiscState, pairs: PairList, table: MaterialTable, overlapLimit: number, build: number): void {
    if (this.values.length < PAIR_CONSTANTS * pairs.capacity) this.values = new Float64Array(PAIR_CONSTANTS * pairs.capacity);
    const c = this.values;
    const { radius, invMass, material, count } = discs;
    const { rowStart, partner } = pairs;
    const m = table.count;
    for (let i = 0; i < count; i++) {
      const ri = radius[i];
      const rowMaterial = material[i] * m;
      for (let k = rowStart[i], end = rowStart[i + 1]; k < end; k++) {
        const j = partner[k];
        const rj = radius[j];
        const p = rowMaterial + material[j];
        const kn = table.pairNormalStiffness[p];
        const ks = table.pairShearStiffness[p];
        const effectiveMass = 1 / (invMass[i] + invMass[j]);
        const q = PAIR_CONSTANTS * k;
        c[q] = kn;
        c[q + 1] = dashpotCoefficient(table.pairDampingRatio[p], kn, effectiveMass);
        c[q + 2] = ks;
        c[q + 3] = dashpotCoefficient(table.pairDampingRatio[p], ks, effectiveMass);
        c[q + 4] = table.pairFriction[p] * kn;
        c[q + 5] = overlapLimit * (ri < rj ? ri : rj);
        c[q + 6] = rj;
        c[q + 7] = ri + rj;
      }
    }
    this.build = build;
  }
}

/**
 * The common case's disc-disc kernel ("model only what a scene needs"): linear normal law, Coulomb shear, viscous
 * dashpots, no pull, no Hertz, no rolling resistance, no Burgers materials, no contact bonds, not periodic
 * (`linearKernelApplies`), radii and masses fixed since `constants` were filled. The same arithmetic as
 * discDiscForces in the same order, so the same bits; it repeats that loop's law block without the branches on
 * the model flags and with the per-slot constants in place of the tables (measured on the benchmark's 10,000-disc
 * bed, contact pass alone: 88 ns per disc for discDiscForces, 61 for this kernel). Neither the energy ledger nor
 * the sum of |F_c|: the steps that read them run discDiscLinearLedger.
 */
export function discDiscLinear(
  discs: DiscState,
  pairs: PairList,
  constants: PairConstants,
  dt: number,
  totals: ContactTotals,
): void {
  const { posX, posY, velX, velY, angVel, radius, forceX, forceY, torque, count } = discs;
  const { rowStart, partner, shear, normalForce, shearForce, active, sliding } = pairs;
  const c = constants.values;
  let contacts = 0;
  let badDisc = -1, badPartner = -1, badDepth = 0;

  for (let i = 0; i < count; i++) {
    const xi = posX[i], yi = posY[i], ri = radius[i];
    const vxi = velX[i], vyi = velY[i], wi = angVel[i];
    let fxi = 0, fyi = 0, mi = 0;
    for (let k = rowStart[i], end = rowStart[i + 1]; k < end; k++) {
      const j = partner[k];
      const q = PAIR_CONSTANTS * k;
      const dx = posX[j] - xi;
      const dy = posY[j] - yi;
      const sum = c[q + 7];
      const d2 = dx * dx + dy * dy;
      if (d2 > sum * sum) {
        if (active[k] !== 0) {
          active[k] = 0;
          normalForce[k] = 0;
          shearForce[k] = 0;
          sliding[k] = 0;
          shear[k] = 0;
        }
        continue;
      }
      const kn = c[q], cn = c[q + 1], ks = c[q + 2], cs = c[q + 3], capPerOverlap = c[q + 4], limit = c[q + 5], rj = c[q + 6];
      active[k] = 1;
      contacts++;
      const d = Math.sqrt(d2);
      let nx = 1, ny = 0;
      if (d > 0) { nx = dx / d; ny = dy / d; }
      const delta = sum - d;
      if (delta > limit) {
        if (badDisc < 0) { badDisc = i; badPartner = j; badDepth = delta; }
      }
      const ai = ri - 0.5 * delta;
      const aj = rj - 0.5 * delta;
      const dvx = velX[j] - vxi;
      const dvy = velY[j] - vyi;
      const vn = dvx * nx + dvy * ny;
      const vs = -dvx * ny + dvy * nx - wi * ai - angVel[j] * aj;
      const elasticNormal = kn * delta;
      const trialN = elasticNormal - cn * vn;
      const fn = trialN > 0 ? trialN : 0;
      const trial = shear[k] - ks * (vs * dt);
      const cap = capPerOverlap * delta;
      const elastic = trial > cap ? cap : trial < -cap ? -cap : trial;
      shear[k] = elastic;
      const slides = elastic !== trial;
      sliding[k] = slides ? 1 : 0;
      const fs = slides ? elastic : elastic - cs * vs;
      normalForce[k] = fn;
      shearForce[k] = fs;
      const fx = fn * nx - fs * ny;
      const fy = fn * ny + fs * nx;
      fxi -= fx;
      fyi -= fy;
      mi -= ai * fs;
      forceX[j] += fx;
      forceY[j] += fy;
      torque[j] -= aj * fs;
    }
    forceX[i] += fxi;
    forceY[i] += fyi;
    torque[i] += mi;
  }
  totals.contacts += contacts;
  if (badDisc >= 0 && totals.overlapDisc < 0) {
    totals.overlapDisc = badDisc;
    totals.overlapPartner = badPartner;
    totals.overlapDepth = badDepth;
  }
}

/**
 * discDiscLinear with the energy ledger and the sum of |F_c| (for the unbalanced force ratio), for the steps that
 * read them (`magnitude`: whether this one does; its sqrt per contact is skipped otherwise). A copy of that kernel
 * plus the ledger's lines, on purpose: the ledger's branches and accumulators in the kernel itself cost 7 % of its
 * time (contact pass alone on the 10,000-disc bed: 61 ns per disc without them, 66 with them, ledger off).
 */
export function discDiscLinearLedger(
  discs: DiscState,
  pairs: PairList,
  constants: PairConstants,
  dt: number,
  ledger: boolean,
  magnitude: boolean,
  totals: ContactTotals,
): void {
  const { posX, posY, velX, velY, angVel, radius, forceX, forceY, torque, count } = discs;
  const { rowStart, partner, shear, normalForce, shearForce, active, sliding } = pairs;
  const c = constants.values;
  let contacts = 0, forceMagnitude = 0, dashpotWork = 0, slipWork = 0, strainEnergy = 0;
  let badDisc = -1, badPartner = -1, badDepth = 0;

  for (let i = 0; i < count; i++) {
    const xi = posX[i], yi = posY[i], ri = radius[i];
    const vxi = velX[i], vyi = velY[i], wi = angVel[i];
    let fxi = 0, fyi = 0, mi = 0;
    for (let k = rowStart[i], end = rowStart[i + 1]; k < end; k++) {
      const j = partner[k];
      const q = PAIR_CONSTANTS * k;
      const dx = posX[j] - xi;
      const dy = posY[j] - yi;
      const sum = c[q + 7];
      const d2 = dx * dx + dy * dy;
      if (d2 > sum * sum) {
        if (active[k] !== 0) {
          active[k] = 0;
          normalForce[k] = 0;
          shearForce[k] = 0;
          sliding[k] = 0;
          shear[k] = 0;
        }
        continue;
      }
      const kn = c[q], cn = c[q + 1], ks = c[q + 2], cs = c[q + 3], capPerOverlap = c[q + 4], limit = c[q + 5], rj = c[q + 6];
      active[k] = 1;
      contacts++;
      const d = Math.sqrt(d2);
      let nx = 1, ny = 0;
      if (d > 0) { nx = dx / d; ny = dy / d; }
      const delta = sum - d;
      if (delta > limit) {
        if (badDisc < 0) { badDisc = i; badPartner = j; badDepth = delta; }
      }
      const ai = ri - 0.5 * delta;
      const aj = rj - 0.5 * delta;
      const dvx = velX[j] - vxi;
      const dvy = velY[j] - vyi;
      const vn = dvx * nx + dvy * ny;
      const vs = -dvx * ny + dvy * nx - wi * ai - angVel[j] * aj;
      const elasticNormal = kn * delta;
      const trialN = elasticNormal - cn * vn;
      const fn = trialN > 0 ? trialN : 0;
      const trial = shear[k] - ks * (vs * dt);
      const cap = capPerOverlap * delta;
      const elastic = trial > cap ? cap : trial < -cap ? -cap : trial;
      shear[k] = elastic;
      const slides = elastic !== trial;
      sliding[k] = slides ? 1 : 0;
      const fs = slides ? elastic : elastic - cs * vs;
      if (ledger && ks > 0) {
        strainEnergy += (elastic * elastic) / (2 * ks);
        dashpotWork += (elastic - fs) * vs * dt;
        if (slides) slipWork += (Math.abs(elastic) * Math.abs(trial - elastic)) / ks;
      }
      normalForce[k] = fn;
      shearForce[k] = fs;
      const fx = fn * nx - fs * ny;
      const fy = fn * ny + fs * nx;
      fxi -= fx;
      fyi -= fy;
      mi -= ai * fs;
      forceX[j] += fx;
      forceY[j] += fy;
      torque[j] -= aj * fs;
      if (ledger) {
        strainEnergy += 0.5 * elasticNormal * delta;
        dashpotWork += (elasticNormal - fn) * vn * dt;
      }
      if (magnitude) forceMagnitude += Math.sqrt(fx * fx + fy * fy);
    }
    forceX[i] += fxi;
    forceY[i] += fyi;
    torque[i] += mi;
  }
  totals.contacts += contacts;
  totals.forceMagnitude += forceMagnitude;
  totals.dashpotWork += dashpotWork;
  totals.slipWork += slipWork;
  totals.strainEnergy += strainEnergy;
  if (badDisc >= 0 && totals.overlapDisc < 0) {
    totals.overlapDisc = badDisc;
    totals.overlapPartner = badPartner;
    totals.overlapDepth = badDepth;
  }
}

/** Whether discDiscLinear computes this scene's disc-disc contacts (see there). */
export function linearKernelApplies(flags: ModelFlags, pairs: PairList, periodic: boolean): boolean {
  return flags.shear && flags.viscous && !flags.pull && !flags.hertz && !flags.rolling && !pairs.hasBurgers && !pairs.hasBondFlags && !periodic;
}

export function discWallForces(
  discs: DiscState,
  walls: WallState,
  pairs: PairList,
  table: MaterialTable,
  flags: ModelFlags,
  dt: number,
  ledger: boolean,
  totals: ContactTotals,
): void {
  const { posX, posY, velX, velY, angVel, radius, mass, material, forceX, forceY, torque, count } = discs;
  const { rowStart, partner, shear, normalForce, shearForce, active, sliding } = pairs;
  const kTable = table.pairNormalStiffness;
  const ksTable = table.pairShearStiffness;
  const muTable = table.pairFriction;
  const betaTable = table.pairDampingRatio;
  const m = table.count;
  const hasShear = flags.shear;
  const viscous = flags.viscous;
  const pull = flags.pull;
  const hertz = flags.hertz;
  const hertzTable = table.pairHertz;
  const mindlinTable = table.pairMindlin;
  const overlap = pairs.overlap;
  const hasRolling = flags.rolling;
  const rollingMoment = pairs.rolling;
  const rollingTable = table.pairRollingFriction;
  const burgers = pairs.hasBurgers;
  const burgersPair = table.pairBurgers;
  const burgersPar = table.burgersParameters;
  const { startX, startY, endX, endY, pivotX, pivotY, velX: wallVX, velY: wallVY, spin, material: wallMaterial } = walls;
  const wallFX = walls.forceX, wallFY = walls.forceY, wallMoment = walls.moment;
  const overlapLimit = flags.overlapLimit;
  let contacts = 0, forceMagnitude = 0, dashpotWork = 0, slipWork = 0, strainEnergy = 0;
  let badDisc = -1, badPartner = -1, badDepth = 0;

  const rows = pairs.rows;
  for (let n = 0, rowCount = pairs.rowCount; n < rowCount; n++) {
    const i = rows[n];
    const begin = rowStart[i], end = rowStart[i + 1];
    const xi = posX[i], yi = posY[i], ri = radius[i];
    const rowMaterial = material[i] * m;
    for (let k = begin; k < end; k++) {
      const w = partner[k];
      const ax = startX[w], ay = startY[w];
      const ex = endX[w] - ax, ey = endY[w] - ay;
      const px = xi - ax, py = yi - ay;
      const length2 = ex * ex + ey * ey;
      let u = (px * ex + py * ey) / length2;
      if (u < 0) u = 0; else if (u > 1) u = 1;
      const dx = ax + u * ex - xi;
      const dy = ay + u * ey - yi;
      const d2 = dx * dx + dy * dy;
      if (d2 > ri * ri) {
        if (active[k] !== 0) {
          active[k] = 0;
          normalForce[k] = 0;
          shearForce[k] = 0;
          sliding[k] = 0;
          if (hasShear) shear[k] = 0;
          if (hasRolling) rollingMoment[k] = 0;
          if (burgers) { pairs.burgersForce[k] = 0; pairs.kelvinN[k] = 0; pairs.kelvinS[k] = 0; pairs.lastOverlap[k] = 0; }
        }
        continue;
      }
      active[k] = 1;
      contacts++;
      const d = Math.sqrt(d2);
      let nx: number, ny: number;
      if (d > 0) { nx = dx / d; ny = dy / d; }
      else { const l = Math.sqrt(length2); nx = ey / l; ny = -ex / l; }
      const delta = ri - d;
      if (delta > overlapLimit * ri) {
        if (badDisc < 0) { badDisc = i; badPartner = -1 - w; badDepth = delta; }
      }
      const ai = ri - 0.5 * delta;
      const cx = xi + ai * nx, cy = yi + ai * ny;
      const ws = spin[w];
      const rx = cx - pivotX[w], ry = cy - pivotY[w];
      const dvx = wallVX[w] - ws * ry - velX[i];
      const dvy = wallVY[w] + ws * rx - velY[i];
      const vn = dvx * nx + dvy * ny;
      const vs = -dvx * ny + dvy * nx - angVel[i] * ai;
      const p = rowMaterial + wallMaterial[w];
      if (burgers && burgersPair[p] !== 0) {
        burgersStep(pairs, k, burgersPar, 8 * p, delta, vs, dt, hasShear, muTable[p], ledger, burgersOut);
        const bn = burgersOut[0], bs = burgersOut[1];
        normalForce[k] = bn;
        shearForce[k] = bs;
        sliding[k] = burgersOut[4];
        const bx = bn * nx - bs * ny;
        const by = bn * ny + bs * nx;
        forceX[i] -= bx;
        forceY[i] -= by;
        torque[i] -= ai * bs;
        wallFX[w] += bx;
        wallFY[w] += by;
        wallMoment[w] += rx * by - ry * bx;
        if (ledger) { strainEnergy += burgersOut[2]; dashpotWork += burgersOut[3]; }
        forceMagnitude += Math.sqrt(bx * bx + by * by);
        continue;
      }
      let elasticNormal: number, dampStiffness: number, ks = 0;
      if (hertz) {
        const rStar = 2 * ri; // a wall is a disc of infinite radius: 2 R_i R_w / (R_i + R_w) -> 2 R_i
        const a = hertzTable[p] * Math.sqrt(2 * rStar);
        const root = Math.sqrt(delta);
        elasticNormal = a * delta * root;
        dampStiffness = 1.5 * a * root;
        if (hasShear) ks = mindlinTable[p] * Math.cbrt(rStar * elasticNormal);
        overlap[k] = delta;
      } else {
        const kn = kTable[p];
        elasticNormal = kn * delta;
        dampStiffness = kn;
        if (hasShear) ks = ksTable[p];
      }
      let cn = 0;
      if (viscous) cn = dashpotCoefficient(betaTable[p], dampStiffness, mass[i]);
      const fn = pull ? elasticNormal - cn * vn : clippedNormalForce(elasticNormal, cn, vn);
      let fs = 0;
      if (hasShear) {
        const trial = shearTrial(shear[k], ks, vs * dt);
        const elastic = coulombCap(trial, hertz ? muTable[p] * elasticNormal : muTable[p] * kTable[p] * delta);
        shear[k] = elastic;
        const slides = elastic !== trial;
        sliding[k] = slides ? 1 : 0;
        fs = elastic;
        if (!slides && viscous) fs = elastic - dashpotCoefficient(betaTable[p], ks, mass[i]) * vs;
        if (ledger && ks > 0) {
          strainEnergy += (elastic * elastic) / (2 * ks);
          dashpotWork += (elastic - fs) * vs * dt;
          if (slides) slipWork += (Math.abs(elastic) * Math.abs(trial - elastic)) / ks;
        }
      }
      normalForce[k] = fn;
      shearForce[k] = fs;
      const fx = fn * nx - fs * ny;
      const fy = fn * ny + fs * nx;
      forceX[i] -= fx;
      forceY[i] -= fy;
      torque[i] -= ai * fs;
      wallFX[w] += fx;
      wallFY[w] += fy;
      wallMoment[w] += rx * fy - ry * fx;
      if (hasRolling) {
        const kr = ks * ri * ri; // Rbar = R_i against a wall
        const trialM = rollingMoment[k] - kr * (ws - angVel[i]) * dt;
        const moment = coulombCap(trialM, rollingTable[p] * ri * elasticNormal);
        rollingMoment[k] = moment;
        torque[i] -= moment;
        wallMoment[w] += moment;
        if (ledger && kr > 0) {
          strainEnergy += (moment * moment) / (2 * kr);
          if (moment !== trialM) slipWork += (Math.abs(moment) * Math.abs(trialM - moment)) / kr;
        }
      }
      if (ledger) {
        strainEnergy += hertz ? 0.4 * elasticNormal * delta : 0.5 * elasticNormal * delta;
        dashpotWork += (elasticNormal - fn) * vn * dt;
      }
      forceMagnitude += Math.sqrt(fx * fx + fy * fy);
    }
  }
  totals.contacts += contacts;
  totals.forceMagnitude += forceMagnitude;
  totals.dashpotWork += dashpotWork;
  totals.slipWork += slipWork;
  totals.strainEnergy += strainEnergy;
  if (badDisc >= 0 && totals.overlapDisc < 0) {
    totals.overlapDisc = badDisc;
    totals.overlapPartner = badPartner;
    totals.overlapDepth = badDepth;
  }
}
