/**
 * Central-difference integration (physics.md "Integration", seed eq. 48-52) with PFC's local damping:
 * v(t+dt/2) = v(t-dt/2) + ((F + F_d)/m + g) dt, w likewise without gravity (eq. 51's g is a typo), then
 * x(t+dt) = x(t) + v(t+dt/2) dt. Driven discs keep their velocity and move with it. While at it, the pass books
 * what only it sees: kinetic and gravitational energy at t, local-damping work, the work of driven discs and the
 * unbalanced force sum.
 */
import { localDampingForce } from '../laws/local-damping.ts';
import type { DiscState } from './discs.ts';
import type { GuardLimits } from './guards.ts';
import { MOTION_FREE, MOTION_MEMBER, MOTION_REMOVED } from '../scenes/motion.ts';

export interface MotionTotals {
  /** Kinetic and gravitational energy at t of the free discs (J). */
  kinetic: number;
  gravitational: number;
  /** Work removed by local damping this step (J, >= 0 up to the half-step lag of sign(v)). */
  localDampingWork: number;
  /** Work done on the free discs by driven discs this step (J). */
  drivenWork: number;
  /** Work of the applied loads this step, F_load . v(t + dt/2) dt (J). */
  loadWork: number;
  /** Sum over free discs of |F_contact + m g| (N). */
  unbalanced: number;
}

export function resetMotionTotals(t: MotionTotals): void {
  t.kinetic = 0;
  t.gravitational = 0;
  t.localDampingWork = 0;
  t.drivenWork = 0;
  t.loadWork = 0;
  t.unbalanced = 0;
}

/**
 * With `guards`, the pass first tests each disc as `preflight` does (the same predicted velocity, the same
 * tests, a little wider: a sum of finite values that overflows counts too) and returns false at the first disc
 * that preflight could report, with discs before it already moved: the caller then restores the velocities and
 * runs preflight and this pass again without `guards`. One pass instead of two over the discs (on the 10,000-disc
 * bed, guards and velocities 16.4 -> 11.8 ns per disc, the caller's copy of the velocities included).
 * With `keep` (a team's thread: src/engine/team-program.ts), the pass keeps each disc's velocities at t - dt/2 in
 * it as it goes (the copy a guard that speaks on another thread needs, without a pass of its own), and a guard
 * that stops it puts back the velocities of the discs it already took, so that it returns false with the
 * velocities as it found them.
 */
/** Velocities at t - dt/2, kept by the velocity pass (`keep`). */
export interface KeptVelocities { x: Float64Array; y: Float64Array; spin: Float64Array }
/** Positions and angles at t, kept by the position pass (`keep`). */
export interface KeptPositions { x: Float64Array; y: Float64Array; angle: Float64Array }
/** What the pass reads and writes of its bodies: the discs, or the clumps as rigid bodies (src/engine/clumps.ts). */
export type IntegratedBodies = Pick<DiscState, 'count' | 'posX' | 'posY' | 'velX' | 'velY' | 'angle' | 'angVel' | 'radius' | 'mass' | 'inertia'
  | 'invMass' | 'invInertia' | 'forceX' | 'forceY' | 'torque' | 'motion' | 'hasLoads' | 'loadX' | 'loadY' | 'periodX' | 'periodY' | 'imageX' | 'imageY'>;

export function integrateVelocities(
  discs: IntegratedBodies,
  gx: number,
  gy: number,
  alpha: number,
  dt: number,
  ledger: boolean,
  unbalanced: boolean,
  totals: MotionTotals,
  guards: GuardLimits | null = null,
  first = 0,
  last = discs.count,
  keep: KeptVelocities | null = null,
): boolean {
  const { posX, posY, velX, velY, angVel, angle, radius, mass, inertia, invMass, invInertia, forceX, forceY, torque, motion } = discs;
  let kinetic = 0, gravitational = 0, localWork = 0, drivenWork = 0, loadWork = 0, unbalancedSum = 0;
  const loads = ledger && discs.hasLoads;
  const loadX = discs.loadX, loadY = discs.loadY;
  // the gravitational energy of a periodic scene from the unwrapped positions
  const periodic = discs.periodX > 0 || discs.periodY > 0;
  const imageX = discs.imageX, imageY = discs.imageY;
  const guarded = guards !== null;
  const stop2 = guarded ? guards.maxTravel * guards.maxTravel : 0;
  const warn2 = guarded ? guards.warnTravel * guards.warnTravel : 0;
  const warnOpen = guarded && guards.warnOpen;
  const dt2 = dt * dt;
  const domain = guarded ? guards.domain : null;
  const hasDomain = domain !== null;
  const x0 = hasDomain ? domain[0] : 0, y0 = hasDomain ? domain[1] : 0;
  const x1 = hasDomain ? domain[2] : 0, y1 = hasDomain ? domain[3] : 0;
  const keeps = keep !== null;
  const keptX = keeps ? keep.x : velX, keptY = keeps ? keep.y : velY, keptSpin = keeps ? keep.spin : angVel;
  for (let i = first; i < last; i++) {
    const fx = forceX[i], fy = forceY[i], mz = torque[i];
    const vx = velX[i], vy = velY[i], w = angVel[i];
    const mo = motion[i];
    if (keeps) { keptX[i] = vx; keptY[i] = vy; keptSpin[i] = w; }
    if (guarded && mo !== MOTION_REMOVED) {
      let px = vx, py = vy;
      if (mo === MOTION_FREE) {
        px += (fx * invMass[i] + gx) * dt;
        py += (fy * invMass[i] + gy) * dt;
      }
      // the spin and the angle too: a tiny disc's moment of inertia can underflow to 0 (issue 19: radius 1e-80)
      const pw = mo === MOTION_FREE ? w + mz * invInertia[i] * dt : w;
      const x = posX[i], y = posY[i];
      const sum = fx + fy + mz + px + py + x + y + pw + angle[i];
      const r = radius[i];
      const travel2 = (px * px + py * py) * dt2;
      const r2 = r * r;
      if (sum - sum !== 0 || (travel2 > warn2 * r2 && (warnOpen || travel2 > stop2 * r2)) || (hasDomain && (x < x0 || x > x1 || y < y0 || y > y1))) {
        if (keeps) for (let k = first; k < i; k++) { velX[k] = keptX[k]; velY[k] = keptY[k]; angVel[k] = keptSpin[k]; }
        return false;
      }
    }
    if (mo !== MOTION_FREE) {
      // a clump's member is integrated with its clump (src/engine/clumps.ts), and does no boundary work
      if (ledger && mo !== MOTION_MEMBER) drivenWork -= (fx * vx + fy * vy + mz * w) * dt;
      continue;
    }
    const m = mass[i];
    let dampX = 0, dampY = 0, dampM = 0;
    if (alpha > 0 || unbalanced) {
      const totalX = fx + m * gx;
      const totalY = fy + m * gy;
      if (unbalanced) unbalancedSum += Math.sqrt(totalX * totalX + totalY * totalY);
      if (alpha > 0) {
        dampX = localDampingForce(alpha, totalX, vx);
        dampY = localDampingForce(alpha, totalY, vy);
        dampM = localDampingForce(alpha, mz, w);
      }
    }
    const nvx = vx + ((fx + dampX) * invMass[i] + gx) * dt;
    const nvy = vy + ((fy + dampY) * invMass[i] + gy) * dt;
    const nw = w + (mz + dampM) * invInertia[i] * dt;
    velX[i] = nvx;
    velY[i] = nvy;
    angVel[i] = nw;
    if (ledger) {
      const mx = 0.5 * (vx + nvx), my = 0.5 * (vy + nvy), mw = 0.5 * (w + nw);
      kinetic += 0.5 * m * (mx * mx + my * my) + 0.5 * inertia[i] * mw * mw;
      gravitational -= m * (gx * (periodic ? posX[i] + imageX[i] * discs.periodX : posX[i]) + gy * (periodic ? posY[i] + imageY[i] * discs.periodY : posY[i]));
      localWork -= (dampX * mx + dampY * my + dampM * mw) * dt;
      if (loads) loadWork += (loadX[i] * nvx + loadY[i] * nvy) * dt;
    }
  }
  totals.kinetic += kinetic;
  totals.gravitational += gravitational;
  totals.localDampingWork += localWork;
  totals.drivenWork += drivenWork;
  totals.loadWork += loadWork;
  totals.unbalanced += unbalancedSum;
  return true;
}

/** Positions to t + dt; a team's thread moves discs first..last-1 (src/engine/team.ts). */
export function integratePositions(discs: Pick<DiscState, 'posX' | 'posY' | 'velX' | 'velY' | 'angle' | 'angVel' | 'count'>, dt: number, first = 0, last = discs.count): void {
  const { posX, posY, velX, velY, angle, angVel } = discs;
  for (let i = first; i < last; i++) {
    posX[i] += velX[i] * dt;
    posY[i] += velY[i] * dt;
    angle[i] += angVel[i] * dt;
  }
}

/**
 * integratePositions with the half-skin rule's test of the new positions (contacts.ts movedTooFar, the same
 * test): true when some disc moved more than `limit` = (skin/2)^2, squared, from its place at the last build
 * (refX, refY). One pass instead of two (the serial step's move and a team's velocity stage). With `keep` (a
 * team's thread), the positions and angles at t kept in it as the pass goes, for a guard that speaks on another
 * thread (team.ts TeamStepper.restore).
 */
export function integratePositionsMoved(
  discs: Pick<DiscState, 'posX' | 'posY' | 'velX' | 'velY' | 'angle' | 'angVel' | 'count'>, dt: number,
  refX: Float64Array, refY: Float64Array, limit: number, first = 0, last = discs.count, keep: KeptPositions | null = null,
): boolean {
  const { posX, posY, velX, velY, angle, angVel } = discs;
  let moved = false;
  const keeps = keep !== null;
  const keptX = keeps ? keep.x : posX, keptY = keeps ? keep.y : posY, keptAngle = keeps ? keep.angle : angle;
  for (let i = first; i < last; i++) {
    const x0 = posX[i], y0 = posY[i], a0 = angle[i];
    if (keeps) { keptX[i] = x0; keptY[i] = y0; keptAngle[i] = a0; }
    const x = x0 + velX[i] * dt, y = y0 + velY[i] * dt;
    posX[i] = x;
    posY[i] = y;
    angle[i] = a0 + angVel[i] * dt;
    const dx = x - refX[i], dy = y - refY[i];
    if (dx * dx + dy * dy > limit) moved = true;
  }
  return moved;
}
