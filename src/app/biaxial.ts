/**
 * A biaxial test's curve for the page's "deviator" plot (scene view.plots): the deviator stress q = sigma_1 - sigma_3
 * against the axial strain eps_a, read off each frame's walls as the lab reads them (src/lab/biaxial-peak.ts):
 * sigma_1 = |F_y| on the lid / (sample width x thickness), sigma_3 = |F_x| on the right wall / (sample height x
 * thickness), the width between the left and right walls, the height between the floor and the lid, and
 * eps_a = (H_0 - H) / H_0 from the first frame's height. Walls are found by role (src/scenes/wall-roles.ts: the one
 * floor, lid, left and right wall); a scene without all four has no curve. Only arithmetic on the worker's numbers.
 */
import { WALL_STRIDE } from '../../worker/protocol.ts';
import type { WallLabel } from '../scenes/wall-roles.ts';

export interface BiaxialWalls { floor: number; lid: number; left: number; right: number }

/** The walls of a biaxial test by role (the only wall of each role), or null when one is missing. */
export function biaxialWalls(labels: readonly WallLabel[]): BiaxialWalls | null {
  const one = (role: WallLabel['role']) => {
    const k = labels.findIndex((l) => l.role === role);
    return k >= 0 && labels.filter((l) => l.role === role).length === 1 ? k : -1;
  };
  const w = { floor: one('floor'), lid: one('lid'), left: one('left'), right: one('right') };
  return Object.values(w).every((k) => k >= 0) ? w : null;
}

/** The sample's height (m) and the deviator stress (Pa) of one frame: walls x1, y1, x2, y2 per wall (m), forces
 *  F_x, F_y per wall (N, the discs' push on it), thickness (m). */
export function deviatorOf(walls: ArrayLike<number>, forces: ArrayLike<number>, w: BiaxialWalls, thickness: number): { height: number; deviator: number } {
  const mid = (k: number, c: 0 | 1) => (walls[WALL_STRIDE * k + c] + walls[WALL_STRIDE * k + 2 + c]) / 2;
  const height = mid(w.lid, 1) - mid(w.floor, 1);
  const width = mid(w.right, 0) - mid(w.left, 0);
  const s1 = Math.abs(forces[2 * w.lid + 1]) / (width * thickness);
  const s3 = Math.abs(forces[2 * w.right]) / (height * thickness);
  return { height, deviator: s1 - s3 };
}

/** The curve of the run so far: axial strain (-) and deviator stress (Pa), at most MAX_POINTS (thinned by half when full). */
export class DeviatorCurve {
  static readonly MAX_POINTS = 4000;
  strain: number[] = [];
  deviator: number[] = [];
  private h0 = 0;
  private lastStep = -1;
  private walls: BiaxialWalls | null = null;
  private thickness = 1;

  /** A new scene (or a reset): the walls by role, or null when it is not a biaxial test. */
  reset(walls: BiaxialWalls | null, thickness: number): void {
    this.walls = walls;
    this.thickness = thickness;
    this.strain = [];
    this.deviator = [];
    this.h0 = 0;
    this.lastStep = -1;
  }

  get active(): boolean { return this.walls !== null; }

  push(step: number, walls: ArrayLike<number>, forces: ArrayLike<number>): void {
    if (!this.walls || step <= this.lastStep) return;
    this.lastStep = step;
    const { height, deviator } = deviatorOf(walls, forces, this.walls, this.thickness);
    if (!(height > 0) || !Number.isFinite(deviator)) return;
    if (this.h0 === 0) this.h0 = height;
    this.strain.push((this.h0 - height) / this.h0);
    this.deviator.push(deviator);
    if (this.strain.length > DeviatorCurve.MAX_POINTS) {
      this.strain = this.strain.filter((_, k) => k % 2 === 0);
      this.deviator = this.deviator.filter((_, k) => k % 2 === 0);
    }
  }
}
