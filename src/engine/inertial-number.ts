/**
 * The inertial number of a strain-controlled test (docs/model-decisions.md "Mass scaling and stiffness
 * softening"): I = gamma_dot d sqrt(rho / p) (GDR MiDi 2004; da Cruz et al. 2005), the ratio of the time a grain
 * takes to rearrange under the confining pressure to the time the imposed strain takes. Below about 1e-3 the
 * response is quasi-static (independent of I, and so of mass scaling); above about 1e-2 inertia shows in it.
 * Defined for a scene with at least one servo wall (the confinement p) and at least one platen (a moving wall
 * without a servo, not spinning): at t = 0, gamma_dot = |v . n| / H for the platen with the largest normal speed
 * (n its unit normal, H the extent of the free discs along n), d = the free discs' mean diameter, rho their mean
 * density as the engine computes with it (mass scaling included), p the mean of the servo walls' target stresses.
 */
import { MOTION_FREE } from '../scenes/motion.ts';
import type { DiscState } from './discs.ts';
import type { WallState } from './walls.ts';

/** The inertial number at t = 0, or null where it is not defined (no servo wall, no platen or no free disc). */
export function inertialNumber(discs: DiscState, radius: Float64Array, density: ArrayLike<number>, walls: WallState): number | null {
  let stress = 0, servos = 0;
  for (let k = 0; k < walls.count; k++) if (walls.servo[k]) { stress += walls.servoStress[k]; servos++; }
  if (servos === 0) return null;
  let rate = 0;
  for (let k = 0; k < walls.count; k++) {
    if (walls.servo[k] || walls.spin[k] !== 0) continue;
    const ex = walls.endX[k] - walls.startX[k], ey = walls.endY[k] - walls.startY[k];
    const length = Math.hypot(ex, ey);
    const nx = -ey / length, ny = ex / length;
    const speed = Math.abs(walls.velX[k] * nx + walls.velY[k] * ny);
    if (speed === 0) continue;
    let lo = Infinity, hi = -Infinity;
    for (let i = 0; i < discs.count; i++) {
      if (discs.motion[i] !== MOTION_FREE) continue;
      const along = discs.posX[i] * nx + discs.posY[i] * ny;
      lo = Math.min(lo, along - radius[i]);
      hi = Math.max(hi, along + radius[i]);
    }
    if (hi > lo) rate = Math.max(rate, speed / (hi - lo));
  }
  let free = 0, diameter = 0, rho = 0;
  for (let i = 0; i < discs.count; i++) {
    if (discs.motion[i] !== MOTION_FREE) continue;
    free++;
    diameter += 2 * radius[i];
    rho += density[discs.material[i]];
  }
  if (rate === 0 || free === 0) return null;
  return rate * (diameter / free) * Math.sqrt(rho / free / (stress / servos));
}
