/**
 * The guards (docs/model-decisions.md "Guards"): what a step checks before anything moves, the messages a guard
 * stops the run with (a SimulationError naming the step, the disc and what to change), and the overlaps at t = 0
 * that a scene is loaded with. Messages are built only when a guard speaks (formatting numbers every step would
 * cost 40 % at 1,000 discs).
 */
import { MOTION_FREE, MOTION_REMOVED } from '../scenes/motion.ts';
import type { Scene } from '../scenes/schema.ts';
import { SceneError } from '../scenes/errors.ts';
import type { DiscState } from './discs.ts';
import { minimumImage } from './discs.ts';
import type { NeighborSearch } from './contacts.ts';
import type { ContactTotals } from './contact-model.ts';
import { SimulationError } from './errors.ts';
import type { WallState } from './walls.ts';
import { normalHertz } from '../laws/hertz-mindlin.ts';

/** The limits of the guards of `preflight`, for integrateVelocities to test in its own pass. */
export interface GuardLimits {
  maxTravel: number;
  warnTravel: number;
  domain: readonly number[] | null;
  /** Whether a travel above warnTravel still matters (the warning is given once). */
  warnOpen: boolean;
}


/** What `preflight` found: the first disc that stops the step, and the first that deserves a warning. */
export interface PreflightReport {
  /** The first disc (in id order) with a non-finite force, moment, predicted velocity or spin, position or angle,
   *  or -1. */
  nonFiniteDisc: number;
  /** The first disc that would move more than maxTravel of its radius, and that distance over its radius. */
  travelDisc: number;
  travel: number;
  /** The first disc outside the domain, or -1. */
  domainDisc: number;
  /** A disc moving more than the warning fraction of its radius this step, or -1. */
  warnDisc: number;
  warnTravel: number;
}

/**
 * The step's guards before anything moves (docs/model-decisions.md "Guards"): a force, moment, velocity, spin,
 * position or angle that is not finite, a disc that would move more than `maxTravel` of its radius (it could pass through a
 * wall or another disc), a disc outside the domain. The predicted velocity leaves out local damping, which only
 * lowers it. Cost: one pass over the discs.
 */
export function preflight(
  discs: DiscState,
  gx: number,
  gy: number,
  dt: number,
  maxTravel: number,
  warnTravel: number,
  domain: readonly number[] | null,
  report: PreflightReport,
): void {
  const { posX, posY, velX, velY, angVel, angle, radius, invMass, invInertia, forceX, forceY, torque, motion, count } = discs;
  report.nonFiniteDisc = -1;
  report.travelDisc = -1;
  report.travel = 0;
  report.domainDisc = -1;
  report.warnDisc = -1;
  report.warnTravel = 0;
  const stop2 = maxTravel * maxTravel;
  const warn2 = warnTravel * warnTravel;
  const dt2 = dt * dt;
  const hasDomain = domain !== null;
  const x0 = hasDomain ? domain[0] : 0, y0 = hasDomain ? domain[1] : 0;
  const x1 = hasDomain ? domain[2] : 0, y1 = hasDomain ? domain[3] : 0;
  for (let i = 0; i < count; i++) {
    const m = motion[i];
    if (m === MOTION_REMOVED) continue;
    const fx = forceX[i], fy = forceY[i], mz = torque[i];
    let vx = velX[i], vy = velY[i], w = angVel[i];
    if (m === MOTION_FREE) {
      vx += (fx * invMass[i] + gx) * dt;
      vy += (fy * invMass[i] + gy) * dt;
      w += mz * invInertia[i] * dt;
    }
    const x = posX[i], y = posY[i], a = angle[i];
    // a - a is 0 for every finite a and NaN for NaN and +-Infinity; one sum covers all nine values (a sum of
    // finite values that overflows is told apart by testing them one by one, only then).
    const sum = fx + fy + mz + vx + vy + w + x + y + a;
    if (sum - sum !== 0 && (fx - fx) + (fy - fy) + (mz - mz) + (vx - vx) + (vy - vy) + (w - w) + (x - x) + (y - y) + (a - a) !== 0) {
      report.nonFiniteDisc = i;
      return;
    }
    const r = radius[i];
    const travel2 = (vx * vx + vy * vy) * dt2;
    const r2 = r * r;
    if (travel2 > warn2 * r2) {
      if (travel2 > stop2 * r2) {
        if (report.travelDisc < 0) {
          report.travelDisc = i;
          report.travel = Math.sqrt(travel2) / r;
        }
      } else if (report.warnDisc < 0) {
        report.warnDisc = i;
        report.warnTravel = Math.sqrt(travel2) / r;
      }
    }
    if (hasDomain) {
      if ((x < x0 || x > x1 || y < y0 || y > y1) && report.domainDisc < 0) report.domainDisc = i;
    }
  }
}

/** Where and when a step's guards speak, for their messages. */
export interface GuardContext {
  step: number;
  time: number;
  dt: number;
  dtCritical: number;
  guards: Scene['guards'];
  discs: DiscState;
}

/**
 * Throws the SimulationError of the first guard that stops the step (non-finite, overlap, travel, domain, in this
 * order); returns a warning for a step longer than guards.warnTravel of a radius when `warnOpen`, else null.
 */
export function guardVerdict(c: GuardContext, report: PreflightReport, contacts: ContactTotals, warnOpen: boolean): string | null {
  const g = c.guards;
  const at = `step ${c.step} (t = ${c.time.toPrecision(6)} s)`;
  const stepAdvice = `dt = ${c.dt.toExponential(3)} s, critical ${c.dtCritical.toExponential(3)} s (physics.md eq. 65)`;
  if (report.nonFiniteDisc >= 0) {
    throw new SimulationError('non-finite', c.step, report.nonFiniteDisc,
      `${at}: the force, velocity, spin, position or angle of disc ${report.nonFiniteDisc} is not finite; the run stopped and the state of this step is kept.`);
  }
  if (contacts.overlapDisc >= 0) {
    const i = contacts.overlapDisc, j = contacts.overlapPartner;
    const partner = j >= 0 ? `disc ${j}` : `wall ${-1 - j}`;
    const r = j >= 0 ? Math.min(c.discs.radius[i], c.discs.radius[j]) : c.discs.radius[i];
    throw new SimulationError('overlap', c.step, i,
      `${at}: disc ${i} and ${partner} overlap by ${(contacts.overlapDepth / r).toFixed(3)} of the smaller radius (guards.maxOverlap = ${g.maxOverlap}). ` +
      `The contacts are too soft for these speeds, or the motion is unstable: ${stepAdvice}. Lower timeStep.fraction, stiffen the materials or slow the discs.`, j);
  }
  if (report.travelDisc >= 0) {
    throw new SimulationError('travel', c.step, report.travelDisc,
      `${at}: disc ${report.travelDisc} would move ${report.travel.toFixed(3)} of its radius in one step (guards.maxTravel = ${g.maxTravel}), ` +
      `enough to pass through a wall or another disc: ${stepAdvice}. Lower the time step or the speeds.`);
  }
  if (report.domainDisc >= 0) {
    const i = report.domainDisc;
    throw new SimulationError('domain', c.step, i, `${at}: disc ${i} left the domain [${g.domain!.join(', ')}] at (${c.discs.posX[i]}, ${c.discs.posY[i]}) m.`);
  }
  if (report.warnDisc >= 0 && warnOpen) {
    return `${at}: disc ${report.warnDisc} moves ${report.warnTravel.toFixed(3)} of its radius in one step (more than guards.warnTravel = ${g.warnTravel}): contacts are poorly resolved; ${stepAdvice}.`;
  }
  return null;
}

/** Whether the preflight found anything to report (so that guardVerdict has something to say). */
export function guardsSpeak(report: PreflightReport, contacts: ContactTotals, warnOpen: boolean): boolean {
  return report.nonFiniteDisc >= 0 || contacts.overlapDisc >= 0 || report.travelDisc >= 0 || report.domainDisc >= 0 || (report.warnDisc >= 0 && warnOpen);
}

/** An overlap at t = 0: disc, partner (a disc, or -1 - wall index), depth over the smaller radius. */
export interface InitialOverlap {
  disc: number;
  partner: number;
  fraction: number;
}

export interface InitialOverlaps {
  count: number;
  /** The deepest 20, deepest first. */
  deepest: InitialOverlap[];
}

/** Initial overlaps up to this fraction of the smaller radius are a settled assembly's contacts: not warned. */
export const SHALLOW_OVERLAP = 0.01;

export function describeOverlaps(o: InitialOverlaps): string {
  const list = o.deepest.slice(0, 5).map((x) => `disc ${x.disc} and ${x.partner >= 0 ? `disc ${x.partner}` : `wall ${-1 - x.partner}`} by ${x.fraction.toPrecision(3)}`);
  return `${o.count} overlap${o.count > 1 ? 's' : ''} at t = 0 (deepest, as a fraction of the smaller radius: ${list.join('; ')}${o.count > 5 ? '; ...' : ''})`;
}

/**
 * The initial-overlap policy (guards.initialOverlap): "error" refuses a scene with any (a SceneError); otherwise a
 * warning when one is deeper than a contact's ordinary deformation (a saved, settled assembly has thousands of
 * shallow ones), never with "settled" (the scene says they are a settled assembly's contacts); else null.
 */
export function initialOverlapWarning(o: InitialOverlaps, policy: Scene['guards']['initialOverlap']): string | null {
  if (policy === 'error' && o.count > 0) throw SceneError.at('particles', `${describeOverlaps(o)}; set guards.initialOverlap to "allow" to run anyway`);
  return (o.deepest[0]?.fraction ?? 0) > SHALLOW_OVERLAP && policy !== 'settled' ? describeOverlaps(o) : null;
}

/**
 * Contacts of the initial positions (geometry only: the force pass would book forces), for the first dt_crit;
 * the overlaps too where the Hertz law's critical time step needs them (its history).
 */
export function markInitialContacts(discs: DiscState, walls: WallState, neighbors: NeighborSearch): void {
  const { posX, posY, radius, count } = discs;
  const dp = neighbors.discPairs;
  const hertz = dp.offsetOf(normalHertz), stride = dp.layout.stride;
  for (let i = 0; i < count; i++) {
    for (let k = dp.rowStart[i]; k < dp.rowStart[i + 1]; k++) {
      const j = dp.partner[k];
      const dx = minimumImage(posX[j] - posX[i], discs.periodX), dy = minimumImage(posY[j] - posY[i], discs.periodY), s = radius[i] + radius[j];
      const d2 = dx * dx + dy * dy;
      dp.active[k] = d2 <= s * s ? 1 : 0;
      if (hertz >= 0) dp.history[k * stride + hertz] = dp.active[k] ? s - Math.sqrt(d2) : 0;
    }
  }
  const wp = neighbors.wallPairs;
  for (let i = 0; i < count; i++) {
    for (let k = wp.rowStart[i]; k < wp.rowStart[i + 1]; k++) {
      const q = wp.partner[k];
      const ax = walls.startX[q], ay = walls.startY[q], ex = walls.endX[q] - ax, ey = walls.endY[q] - ay;
      const u = walls.closestParameter(q, posX[i], posY[i]);
      const dx = ax + u * ex - posX[i], dy = ay + u * ey - posY[i];
      const d2 = dx * dx + dy * dy;
      wp.active[k] = d2 <= radius[i] * radius[i] ? 1 : 0;
      if (hertz >= 0) wp.history[k * stride + hertz] = wp.active[k] ? radius[i] - Math.sqrt(d2) : 0;
    }
  }
}

/** Overlaps at t = 0 deeper than 1e-9 of the smaller radius (round-off of a packing is not an overlap). */
export function findInitialOverlaps(discs: DiscState, walls: WallState, neighbors: NeighborSearch): InitialOverlaps {
  const { posX, posY, radius, count } = discs;
  const found: InitialOverlap[] = [];
  let total = 0;
  const dp = neighbors.discPairs;
  for (let i = 0; i < count; i++) {
    for (let k = dp.rowStart[i]; k < dp.rowStart[i + 1]; k++) {
      if (!dp.active[k]) continue;
      const j = dp.partner[k];
      const depth = radius[i] + radius[j] - Math.hypot(minimumImage(posX[j] - posX[i], discs.periodX), minimumImage(posY[j] - posY[i], discs.periodY));
      const fraction = depth / Math.min(radius[i], radius[j]);
      if (fraction > 1e-9) { total++; found.push({ disc: i, partner: j, fraction }); }
    }
  }
  const wp = neighbors.wallPairs;
  for (let i = 0; i < count; i++) {
    for (let k = wp.rowStart[i]; k < wp.rowStart[i + 1]; k++) {
      if (!wp.active[k]) continue;
      const q = wp.partner[k];
      const ax = walls.startX[q], ay = walls.startY[q], ex = walls.endX[q] - ax, ey = walls.endY[q] - ay;
      const u = walls.closestParameter(q, posX[i], posY[i]);
      const fraction = (radius[i] - Math.hypot(ax + u * ex - posX[i], ay + u * ey - posY[i])) / radius[i];
      if (fraction > 1e-9) { total++; found.push({ disc: i, partner: -1 - q, fraction }); }
    }
  }
  found.sort((a, b) => b.fraction - a.fraction);
  return { count: total, deepest: found.slice(0, 20) };
}
