/**
 * Relaxing initial overlaps (guards.initialOverlap "relax"; docs/model-decisions.md "Relaxing initial overlaps"):
 * before step 0, Jacobi iterations push overlapping discs apart by geometry alone, each disc's move capped at a
 * tenth of its radius, so that a file with deep overlaps (even a disc inside another) starts without launching
 * anything. Velocities are not touched. Cold path: runs once at load.
 */
import { MOTION_FREE } from '../scenes/motion.ts';
import { NeighborSearch } from './contacts.ts';
import { minimumImage, type DiscState } from './discs.ts';
import type { WallState } from './walls.ts';

export interface RelaxReport {
  iterations: number;
  /** Deepest overlap before and after, as a fraction of the smaller radius (0 when none). */
  before: number;
  after: number;
}

/** The same threshold as the initial-overlap listing: a relaxed scene lists none. */
const TOLERANCE = 1e-9;
const CAP = 0.1;

export function relaxOverlaps(discs: DiscState, walls: WallState, maxIterations: number): RelaxReport {
  const search = new NeighborSearch(discs, walls, 0, { stride: 0, offset: {} });
  const n = discs.count;
  const moveX = new Float64Array(n), moveY = new Float64Array(n);
  const geometry = new Float64Array(3);
  const { posX, posY, radius, motion } = discs;
  let before = -1, deepest = 0, iterations = 0;
  for (let it = 0; it <= maxIterations; it++) {
    search.rebuild();
    moveX.fill(0);
    moveY.fill(0);
    deepest = 0;
    let found = false;
    const dp = search.discPairs;
    for (let i = 0; i < n; i++) {
      for (let k = dp.rowStart[i]; k < dp.rowStart[i + 1]; k++) {
        const j = dp.partner[k];
        const dx = minimumImage(posX[j] - posX[i], discs.periodX), dy = minimumImage(posY[j] - posY[i], discs.periodY);
        const sum = radius[i] + radius[j];
        const d2 = dx * dx + dy * dy;
        if (d2 > sum * sum) continue;
        const d = Math.sqrt(d2);
        const delta = sum - d;
        const small = radius[i] < radius[j] ? radius[i] : radius[j];
        if (delta <= TOLERANCE * small) continue;
        found = true;
        if (delta / small > deepest) deepest = delta / small;
        let nx = 1, ny = 0;
        if (d > 0) { nx = dx / d; ny = dy / d; }
        const freeI = motion[i] === MOTION_FREE, freeJ = motion[j] === MOTION_FREE;
        const wi = freeI ? (freeJ ? 0.5 : 1) : 0, wj = freeJ ? (freeI ? 0.5 : 1) : 0;
        moveX[i] -= wi * delta * nx; moveY[i] -= wi * delta * ny;
        moveX[j] += wj * delta * nx; moveY[j] += wj * delta * ny;
      }
    }
    const wp = search.wallPairs;
    for (let i = 0; i < n; i++) {
      for (let k = wp.rowStart[i]; k < wp.rowStart[i + 1]; k++) {
        walls.contactGeometry(wp.partner[k], posX[i], posY[i], geometry);
        const d = geometry[2];
        if (d > radius[i]) continue;
        const delta = radius[i] - d;
        if (delta <= TOLERANCE * radius[i]) continue;
        found = true;
        if (delta / radius[i] > deepest) deepest = delta / radius[i];
        moveX[i] -= delta * geometry[0];
        moveY[i] -= delta * geometry[1];
      }
    }
    if (before < 0) before = deepest;
    if (!found) { iterations++; break; } // the iteration that found no overlap counts
    if (it === maxIterations) break; // the limit: the overlaps just measured at the final positions
    for (let i = 0; i < n; i++) {
      if (motion[i] !== MOTION_FREE) continue;
      const length = Math.sqrt(moveX[i] * moveX[i] + moveY[i] * moveY[i]);
      const cap = CAP * radius[i];
      const scale = length > cap ? cap / length : 1;
      posX[i] += moveX[i] * scale;
      posY[i] += moveY[i] * scale;
    }
    iterations++;
  }
  return { iterations, before, after: deepest };
}
