/**
 * Measurement circles (docs/model-decisions.md "Measurement circles", PFC's measure logic): porosity, coordination
 * number, sliding fraction and the average stress tensor in a circle, from the positions at t and the forces of
 * the step. Cold path: called only when a sample is taken; it allocates its result.
 */
import type { Scene } from '../scenes/schema.ts';
import type { BondState } from './bonds.ts';
import type { PairList } from './contacts.ts';
import type { DiscState } from './discs.ts';
import type { WallState } from './walls.ts';
import { MOTION_REMOVED } from '../scenes/motion.ts';
import { BOND_CONTACT } from './bonds.ts';
import { minimumImage } from './discs.ts';

export interface Measurement {
  name: string;
  porosity: number;
  coordination: number | null;
  slidingFraction: number | null;
  /** [s_xx, s_xy, s_yx, s_yy] (Pa, compression positive). */
  stress: [number, number, number, number];
}

/** Area (m^2) of the intersection of a disc (radius R, centre at distance D from the circle's) and a circle r. */
export function lensArea(D: number, R: number, r: number): number {
  if (D >= R + r) return 0;
  if (D <= Math.abs(r - R)) {
    const small = Math.min(R, r);
    return Math.PI * small * small;
  }
  const clamp = (v: number) => (v < -1 ? -1 : v > 1 ? 1 : v);
  const a = R * R * Math.acos(clamp((D * D + R * R - r * r) / (2 * D * R)));
  const b = r * r * Math.acos(clamp((D * D + r * r - R * R) / (2 * D * r)));
  const c = 0.5 * Math.sqrt((-D + R + r) * (D + R - r) * (D - R + r) * (D + R + r));
  return a + b - c;
}

/** What a measurement reads of a run (a Simulation is one). */
export interface MeasuredState {
  readonly scene: Scene;
  readonly discs: DiscState;
  readonly walls: WallState;
  readonly neighbors: { readonly discPairs: PairList; readonly wallPairs: PairList };
  readonly bonds: BondState | null;
}

export function measureCircles(sim: MeasuredState): Measurement[] {
  const circles = sim.scene.measure;
  if (circles.length === 0) return [];
  const d = sim.discs;
  const { posX, posY, radius, motion, count } = d;
  const thickness = sim.scene.thickness;
  const dp = sim.neighbors.discPairs;
  const wp = sim.neighbors.wallPairs;
  const walls = sim.walls;
  const bonds = sim.bonds;
  // The normal n and contact point x_c of a disc pair (or bond) i, j, into `point`: [n_x, n_y, x_c, y_c].
  const point = new Float64Array(4);
  const pairPoint = (i: number, j: number) => {
    const dx = minimumImage(posX[j] - posX[i], d.periodX), dy = minimumImage(posY[j] - posY[i], d.periodY);
    const dist = Math.sqrt(dx * dx + dy * dy);
    let nx = 1, ny = 0;
    if (dist > 0) { nx = dx / dist; ny = dy / dist; }
    const ai = radius[i] - 0.5 * (radius[i] + radius[j] - dist);
    point[0] = nx; point[1] = ny; point[2] = posX[i] + ai * nx; point[3] = posY[i] + ai * ny;
  };
  return circles.map((circle) => {
    const [cx, cy] = circle.centre;
    const r = circle.radius;
    const r2 = r * r;
    const inside = (x: number, y: number) => (x - cx) * (x - cx) + (y - cy) * (y - cy) <= r2;
    let solid = 0, volume = 0, discsInside = 0, contactsOfInside = 0;
    const inCircle = new Uint8Array(count);
    for (let i = 0; i < count; i++) {
      if (motion[i] === MOTION_REMOVED) continue;
      solid += lensArea(Math.hypot(posX[i] - cx, posY[i] - cy), radius[i], r);
      if (inside(posX[i], posY[i])) {
        inCircle[i] = 1;
        discsInside++;
        volume += Math.PI * radius[i] * radius[i] * thickness;
      }
    }
    const porosity = 1 - solid / (Math.PI * r2);
    let sxx = 0, sxy = 0, syx = 0, syy = 0;
    let contactsInside = 0, slidingInside = 0;
    // A force (fx, fy) on disc p at the point (qx, qy) adds (x_c - x_p)_a F_b.
    const add = (p: number, qx: number, qy: number, fx: number, fy: number) => {
      // the arm x_c - x_p, its minimum image across a periodic boundary
      const lx = minimumImage(qx - posX[p], d.periodX), ly = minimumImage(qy - posY[p], d.periodY);
      sxx += lx * fx;
      sxy += lx * fy;
      syx += ly * fx;
      syy += ly * fy;
    };
    for (let i = 0; i < count; i++) {
      for (let k = dp.rowStart[i]; k < dp.rowStart[i + 1]; k++) {
        if (dp.active[k] === 0) continue;
        const j = dp.partner[k];
        pairPoint(i, j);
        const [nx, ny, qx, qy] = point;
        const fn = dp.normalForce[k], fs = dp.shearForce[k];
        const fx = fn * nx - fs * ny, fy = fn * ny + fs * nx;
        if (inCircle[i]) { contactsOfInside++; add(i, qx, qy, -fx, -fy); }
        if (inCircle[j]) { contactsOfInside++; add(j, qx, qy, fx, fy); }
        if (inside(qx, qy)) { contactsInside++; slidingInside += dp.sliding[k]; }
      }
      for (let k = wp.rowStart[i]; k < wp.rowStart[i + 1]; k++) {
        if (wp.active[k] === 0) continue;
        walls.contactGeometry(wp.partner[k], posX[i], posY[i], point);
        const nx = point[0], ny = point[1], dist = point[2];
        const ai = radius[i] - 0.5 * (radius[i] - dist);
        const qx = posX[i] + ai * nx, qy = posY[i] + ai * ny;
        const fn = wp.normalForce[k], fs = wp.shearForce[k];
        if (inCircle[i]) { contactsOfInside++; add(i, qx, qy, -(fn * nx - fs * ny), -(fn * ny + fs * nx)); }
        if (inside(qx, qy)) { contactsInside++; slidingInside += wp.sliding[k]; }
      }
    }
    if (bonds !== null) {
      for (let b = 0; b < bonds.count; b++) {
        if (bonds.intact[b] === 0) continue; // broken bonds did not act at this step
        const i = bonds.first[b], j = bonds.second[b];
        if (!inCircle[i] && !inCircle[j]) continue;
        pairPoint(i, j);
        const [nx, ny, qx, qy] = point;
        const fn = bonds.appliedN[b], fs = bonds.appliedS[b];
        const fx = fn * nx - fs * ny, fy = fn * ny + fs * nx;
        const counts = bonds.kind[b] === BOND_CONTACT ? 1 : 0;
        if (inCircle[i]) { contactsOfInside += counts; add(i, qx, qy, -fx, -fy); }
        if (inCircle[j]) { contactsOfInside += counts; add(j, qx, qy, fx, fy); }
      }
    }
    const scale = volume > 0 ? -(1 - porosity) / volume : 0;
    return {
      name: circle.name,
      porosity,
      coordination: discsInside > 0 ? contactsOfInside / discsInside : null,
      slidingFraction: contactsInside > 0 ? slidingInside / contactsInside : null,
      stress: [scale * sxx, scale * sxy, scale * syx, scale * syy],
    };
  });
}
