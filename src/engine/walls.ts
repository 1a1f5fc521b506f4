/**
 * Walls: segments moved as rigid bodies by a prescribed velocity (of the pivot) and spin about the pivot
 * (physics.md "Bodies"). Their geometry at time t is exact, not integrated: pivot p(t) = p0 + v t, each end
 * p(t) + Rot(w t)(end0 - p0). The discs' force on each wall and its moment about the pivot are summed per step.
 */
import type { Wall } from '../scenes/schema.ts';

export class WallState {
  readonly count: number;
  readonly startX: Float64Array;
  readonly startY: Float64Array;
  readonly endX: Float64Array;
  readonly endY: Float64Array;
  readonly pivotX: Float64Array;
  readonly pivotY: Float64Array;
  readonly velX: Float64Array;
  readonly velY: Float64Array;
  readonly spin: Float64Array;
  readonly material: Int32Array;
  /** Force the discs put on the wall (N) and its moment about the current pivot (N m), this step. */
  readonly forceX: Float64Array;
  readonly forceY: Float64Array;
  readonly moment: Float64Array;
  private readonly start0X: Float64Array;
  private readonly start0Y: Float64Array;
  private readonly end0X: Float64Array;
  private readonly end0Y: Float64Array;
  private readonly pivot0X: Float64Array;
  private readonly pivot0Y: Float64Array;
  readonly moving: boolean;

  constructor(walls: readonly Wall[], material: Int32Array) {
    const n = walls.length;
    this.count = n;
    const f = () => new Float64Array(n);
    this.startX = f(); this.startY = f(); this.endX = f(); this.endY = f();
    this.pivotX = f(); this.pivotY = f(); this.velX = f(); this.velY = f(); this.spin = f();
    this.forceX = f(); this.forceY = f(); this.moment = f();
    this.start0X = f(); this.start0Y = f(); this.end0X = f(); this.end0Y = f(); this.pivot0X = f(); this.pivot0Y = f();
    this.material = Int32Array.from(material);
    let moving = false;
    walls.forEach((w, k) => {
      this.start0X[k] = w.from[0]; this.start0Y[k] = w.from[1];
      this.end0X[k] = w.to[0]; this.end0Y[k] = w.to[1];
      this.pivot0X[k] = w.pivot ? w.pivot[0] : (w.from[0] + w.to[0]) / 2;
      this.pivot0Y[k] = w.pivot ? w.pivot[1] : (w.from[1] + w.to[1]) / 2;
      this.velX[k] = w.velocity[0]; this.velY[k] = w.velocity[1]; this.spin[k] = w.spin;
      if (w.velocity[0] !== 0 || w.velocity[1] !== 0 || w.spin !== 0) moving = true;
    });
    this.moving = moving;
    this.moveTo(0);
  }

  /** Writes the current end points, stride 4 (x1, y1, x2, y2), into `out`. */
  copyEndpoints(out: Float64Array | Float32Array): void {
    for (let k = 0; k < this.count; k++) {
      out[4 * k] = this.startX[k];
      out[4 * k + 1] = this.startY[k];
      out[4 * k + 2] = this.endX[k];
      out[4 * k + 3] = this.endY[k];
    }
  }

  /** Places every wall at its geometry at time t (s). */
  moveTo(time: number): void {
    for (let k = 0; k < this.count; k++) {
      const px = this.pivot0X[k] + this.velX[k] * time;
      const py = this.pivot0Y[k] + this.velY[k] * time;
      this.pivotX[k] = px;
      this.pivotY[k] = py;
      const rotation = this.spin[k] * time;
      if (rotation === 0) {
        this.startX[k] = px + (this.start0X[k] - this.pivot0X[k]);
        this.startY[k] = py + (this.start0Y[k] - this.pivot0Y[k]);
        this.endX[k] = px + (this.end0X[k] - this.pivot0X[k]);
        this.endY[k] = py + (this.end0Y[k] - this.pivot0Y[k]);
      } else {
        const c = Math.cos(rotation);
        const s = Math.sin(rotation);
        const sx = this.start0X[k] - this.pivot0X[k];
        const sy = this.start0Y[k] - this.pivot0Y[k];
        const ex = this.end0X[k] - this.pivot0X[k];
        const ey = this.end0Y[k] - this.pivot0Y[k];
        this.startX[k] = px + (c * sx - s * sy);
        this.startY[k] = py + (s * sx + c * sy);
        this.endX[k] = px + (c * ex - s * ey);
        this.endY[k] = py + (s * ex + c * ey);
      }
    }
  }
}
