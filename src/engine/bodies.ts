/**
 * Changes to the discs between steps, at a step's start (positions at t): discs that leave the domain taken out
 * of the run (guards.outside "remove"), the radius expansion of graded assemblies (docs/model-decisions.md
 * "Graded assemblies"), and the periodic boundaries set up at load ("Periodic boundaries").
 */
import { type Growth } from '../scenes/build.ts';
import { MOTION_FIXED, MOTION_FREE, MOTION_PRESCRIBED, MOTION_REMOVED } from '../scenes/motion.ts';
import { SceneError } from '../scenes/errors.ts';
import type { Scene } from '../scenes/schema.ts';
import { minimumImage, type DiscState } from './discs.ts';
import type { WallState } from './walls.ts';

/** Ids of the fixed and prescribed discs (removed ones are neither). */
export function drivenOf(motion: Uint8Array): Int32Array {
  const ids: number[] = [];
  for (let i = 0; i < motion.length; i++) if (motion[i] === MOTION_FIXED || motion[i] === MOTION_PRESCRIBED) ids.push(i);
  return Int32Array.from(ids);
}

/**
 * Takes every disc outside `domain` out of the run: it is in no contact from now on and never moves. Returns
 * `energy` plus the kinetic (at t - dt/2) and gravitational energy the free ones took with them when `book` (J,
 * added disc by disc to the running total), and pushes each removal (id, step, time) to `removed`; `changed` is
 * set when any left.
 */
export function removeOutside(d: DiscState, domain: readonly number[], gx: number, gy: number, book: boolean, step: number, time: number, removed: { id: number; step: number; time: number }[], energy: number): { energy: number; changed: boolean } {
  const [x0, y0, x1, y1] = domain;
  let changed = false;
  for (let i = 0; i < d.count; i++) {
    if (d.motion[i] === MOTION_REMOVED) continue;
    const x = d.posX[i], y = d.posY[i];
    if (x >= x0 && x <= x1 && y >= y0 && y <= y1) continue;
    if (d.motion[i] === MOTION_FREE && book) {
      const v2 = d.velX[i] * d.velX[i] + d.velY[i] * d.velY[i];
      energy += 0.5 * d.mass[i] * v2 + 0.5 * d.inertia[i] * d.angVel[i] * d.angVel[i] - d.mass[i] * (gx * x + gy * y);
    }
    d.setMotion(i, MOTION_REMOVED);
    d.velX[i] = 0;
    d.velY[i] = 0;
    d.angVel[i] = 0;
    removed.push({ id: i, step, time });
    changed = true;
  }
  return { energy, changed };
}

/** The radius expansion at the start of step n: R = r' + (r - r') n / N_e before N_e, exactly r from N_e on. */
export function growRadii(d: DiscState, growth: readonly Growth[], n: number): void {
  for (const g of growth) {
    if (n > g.steps) continue;
    for (let k = 0; k < g.to.length; k++) d.setRadius(g.first + k, n < g.steps ? g.from[k] + ((g.to[k] - g.from[k]) * n) / g.steps : g.to[k]);
  }
}

/** Periodic boundaries: every centre inside the period, and a period of at least three contact ranges 2 R_max + skin. */
export function makePeriodic(d: DiscState, scene: Scene): void {
  const [x0, x1] = scene.periodic!.x ?? [0, 0];
  const [y0, y1] = scene.periodic!.y ?? [0, 0];
  let rmax = 0;
  for (let i = 0; i < d.count; i++) rmax = Math.max(rmax, d.radius[i]); // no growth: grading groups are refused
  const need = 3 * (2 * rmax + scene.neighbor.skin);
  for (const [axis, L] of [['x', x1 - x0], ['y', y1 - y0]] as const) {
    if (L > 0 && L < need) throw SceneError.at(`periodic.${axis}`, `a period of ${L} m is shorter than three contact ranges 3 (2 R_max + skin) = ${need} m`);
  }
  for (let i = 0; i < d.count; i++) {
    const outX = x1 > x0 && !(d.posX[i] >= x0 && d.posX[i] < x1);
    const outY = y1 > y0 && !(d.posY[i] >= y0 && d.posY[i] < y1);
    if (outX || outY) throw SceneError.at('particles', `disc ${i} at (${d.posX[i]}, ${d.posY[i]}) m is outside the period [${scene.periodic!.x ?? '-'}] x [${scene.periodic!.y ?? '-'}]`);
  }
  d.setPeriodic(x0, x1 - x0, y0, y1 - y0);
}

/**
 * Drives disc i at a velocity (m/s), or frees it again (`null`); a fixed disc stays fixed, a removed one is
 * refused. Returns whether its motion changed (then the driven list and the candidates must follow).
 */
export function driveDisc(d: DiscState, initialMotion: Uint8Array, i: number, velocity: [number, number] | null): boolean {
  if (!Number.isInteger(i) || i < 0 || i >= d.count) throw new RangeError(`no disc ${i}`);
  if (velocity !== null && !(Number.isFinite(velocity[0]) && Number.isFinite(velocity[1]))) throw new RangeError('the velocity must be finite');
  if (d.motion[i] === MOTION_REMOVED) throw new RangeError(`disc ${i} has left the run`);
  if (velocity === null) {
    if (initialMotion[i] !== MOTION_FREE || d.motion[i] === MOTION_FREE) return false;
    d.setMotion(i, MOTION_FREE);
  } else {
    if (initialMotion[i] === MOTION_FIXED) return false;
    d.setMotion(i, MOTION_PRESCRIBED);
    d.velX[i] = velocity[0];
    d.velY[i] = velocity[1];
    d.angVel[i] = 0;
  }
  return true;
}

/** Why a place for a disc is refused (`placeRefusal`), or null. */
export type PlaceRefusal = 'not-free' | 'not-finite' | 'outside' | 'overlap' | 'bonded';

/**
 * The overlap a disc placed by hand may have with each disc or wall it touches, as a fraction of the smaller
 * radius: a disc at rest in a pile overlaps its neighbours by about 0.1-1 % of its radius (its weight over the
 * contact stiffness), so it can be moved within the pile; 2 % keeps the strain the hand puts in small.
 */
export const PLACE_OVERLAP = 0.02;

/**
 * Whether free disc i may be put at (x, y) between steps (the page's drag while paused, its arrow keys): a free
 * disc, a finite point inside the domain (guards.domain), overlapping no other disc in the run and no wall by more
 * than PLACE_OVERLAP of the smaller radius. A brute-force pass (a user's action, not a step): O(N + walls).
 * Periodic scenes wrap the distance.
 */
export function placeRefusal(d: DiscState, walls: WallState, domain: readonly number[] | null, i: number, x: number, y: number): PlaceRefusal | null {
  if (!Number.isInteger(i) || i < 0 || i >= d.count || d.motion[i] !== MOTION_FREE) return 'not-free';
  if (!Number.isFinite(x) || !Number.isFinite(y)) return 'not-finite';
  const r = d.radius[i];
  if (domain !== null && !(x >= domain[0] && x <= domain[2] && y >= domain[1] && y <= domain[3])) return 'outside';
  for (let j = 0; j < d.count; j++) {
    if (j === i || d.motion[j] === MOTION_REMOVED) continue;
    const dx = minimumImage(d.posX[j] - x, d.periodX), dy = minimumImage(d.posY[j] - y, d.periodY);
    const reach = r + d.radius[j] - PLACE_OVERLAP * Math.min(r, d.radius[j]);
    if (dx * dx + dy * dy < reach * reach) return 'overlap';
  }
  const geometry = new Float64Array(3);
  for (let k = 0; k < walls.count; k++) {
    walls.contactGeometry(k, x, y, geometry);
    if (geometry[2] < (1 - PLACE_OVERLAP) * r) return 'overlap';
  }
  return null;
}
