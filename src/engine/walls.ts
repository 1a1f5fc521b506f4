/**
 * Walls: segments moved as rigid bodies by a prescribed velocity (of the pivot) and spin about the pivot
 * (physics.md "Bodies"). Their geometry at time t is exact, not integrated: pivot p(t) = p0 + v t, each end
 * p(t) + Rot(w t)(end0 - p0). The discs' force on each wall and its moment about the pivot are summed per step.
 */
import type { Wall } from '../scenes/schema.ts';
import { HEAP, i32From, type Allocator } from './memory.ts';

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
  /** Some wall moves (a velocity, a spin or a servo): the step moves the walls and books their work. */
  moving: boolean;
  /** Servo control (docs/model-decisions.md "Servo-controlled walls"): 1 for a servo wall, its target stress (Pa),
   *  gain (m/s per Pa) and speed cap (m/s). A servo wall's geometry is integrated, not exact. */
  readonly servo: Uint8Array;
  readonly servoStress: Float64Array;
  readonly servoGain: Float64Array;
  readonly servoMaxSpeed: Float64Array;
  /** Some wall is a servo wall (a stage may make one, or end one: setServo). */
  hasServo: boolean;

  /** `alloc`: where the arrays live (SHARED for a team of threads: src/engine/team.ts). */
  constructor(walls: readonly Wall[], material: Int32Array, alloc: Allocator = HEAP) {
    const n = walls.length;
    this.count = n;
    const f = () => alloc.f64(n);
    this.startX = f(); this.startY = f(); this.endX = f(); this.endY = f();
    this.pivotX = f(); this.pivotY = f(); this.velX = f(); this.velY = f(); this.spin = f();
    this.forceX = f(); this.forceY = f(); this.moment = f();
    this.start0X = f(); this.start0Y = f(); this.end0X = f(); this.end0Y = f(); this.pivot0X = f(); this.pivot0Y = f();
    this.material = i32From(alloc, material);
    this.servo = alloc.u8(n);
    this.servoStress = f();
    this.servoGain = f();
    this.servoMaxSpeed = f();
    let moving = false;
    let servo = false;
    walls.forEach((w, k) => {
      this.start0X[k] = w.from[0]; this.start0Y[k] = w.from[1];
      this.end0X[k] = w.to[0]; this.end0Y[k] = w.to[1];
      this.pivot0X[k] = w.pivot ? w.pivot[0] : (w.from[0] + w.to[0]) / 2;
      this.pivot0Y[k] = w.pivot ? w.pivot[1] : (w.from[1] + w.to[1]) / 2;
      this.velX[k] = w.velocity[0]; this.velY[k] = w.velocity[1]; this.spin[k] = w.spin;
      if (w.velocity[0] !== 0 || w.velocity[1] !== 0 || w.spin !== 0) moving = true;
      if (w.servo) {
        this.servo[k] = 1;
        this.servoStress[k] = w.servo.stress;
        this.servoGain[k] = w.servo.gain;
        this.servoMaxSpeed[k] = w.servo.maxSpeed;
        moving = true;
        servo = true;
      }
    });
    this.moving = moving;
    this.hasServo = servo;
    this.placeAt(0);
  }

  /**
   * Sets each servo wall's velocity from the stress the discs put on it this step (forceX/forceY):
   * sigma = -(F . n)/(L t), v = clamp(G (s - sigma), +-v_max) n, n the wall's unit left normal, t the thickness.
   */
  updateServo(thickness: number): void {
    for (let k = 0; k < this.count; k++) {
      if (this.servo[k] === 0) continue;
      const ex = this.endX[k] - this.startX[k], ey = this.endY[k] - this.startY[k];
      const length = Math.hypot(ex, ey);
      const nx = -ey / length, ny = ex / length;
      const sigma = -(this.forceX[k] * nx + this.forceY[k] * ny) / (length * thickness);
      let speed = this.servoGain[k] * (this.servoStress[k] - sigma);
      const cap = this.servoMaxSpeed[k];
      if (speed > cap) speed = cap; else if (speed < -cap) speed = -cap;
      this.velX[k] = speed * nx;
      this.velY[k] = speed * ny;
    }
  }

  /** Moves every wall over one step to time t (s): the exact rigid motion, or dt of a servo wall's velocity. */
  moveTo(time: number, dt: number): void {
    if (!this.hasServo) { this.placeAt(time); return; }
    for (let k = 0; k < this.count; k++) {
      if (this.servo[k] === 0) { this.placeOne(k, time); continue; }
      const dx = this.velX[k] * dt, dy = this.velY[k] * dt;
      this.pivotX[k] += dx; this.pivotY[k] += dy;
      this.startX[k] += dx; this.startY[k] += dy;
      this.endX[k] += dx; this.endY[k] += dy;
    }
  }

  /**
   * The parameter u in [0, 1] of wall k's point closest to (x, y): the point is start + u (end - start). The
   * contact loops inline the same expression; the cold paths (initial contacts, frames) call this.
   */
  closestParameter(k: number, x: number, y: number): number {
    const ax = this.startX[k], ay = this.startY[k];
    const ex = this.endX[k] - ax, ey = this.endY[k] - ay;
    const u = ((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey);
    return u < 0 ? 0 : u > 1 ? 1 : u;
  }

  /**
   * A disc centre's contact geometry with wall k (docs/model-decisions.md "Contacts"), into `out`: [n_x, n_y, d], n
   * the unit vector from the centre to the closest point of the segment at distance d, or the segment's right
   * normal when d = 0. The cold paths' one copy (measurement circles, the relax phase); the force loop inlines it.
   */
  contactGeometry(k: number, x: number, y: number, out: Float64Array): void {
    const u = this.closestParameter(k, x, y);
    const ax = this.startX[k], ay = this.startY[k], ex = this.endX[k] - ax, ey = this.endY[k] - ay;
    const dx = ax + u * ex - x, dy = ay + u * ey - y;
    const d = Math.sqrt(dx * dx + dy * dy);
    if (d > 0) { out[0] = dx / d; out[1] = dy / d; }
    else { const l = Math.sqrt(ex * ex + ey * ey); out[0] = ey / l; out[1] = -ex / l; }
    out[2] = d;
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

  /**
   * Wall k moves from time t (s) on at `velocity` (m/s, its pivot's) and `spin` (rad/s about the pivot), from where
   * it is now: its reference geometry is re-based so that the exact rigid motion of placeOne gives its present
   * geometry at t and the new motion after (a library script's or a stage's change; between steps). A servo wall
   * is refused: its velocity is the servo's.
   */
  setMotion(k: number, time: number, velocity: readonly [number, number], spin: number): void {
    if (!Number.isInteger(k) || k < 0 || k >= this.count) throw new RangeError(`no wall ${k}`);
    if (this.servo[k] === 1) throw new RangeError(`wall ${k} is a servo wall: its velocity is the servo's`);
    if (![velocity[0], velocity[1], spin, time].every(Number.isFinite)) throw new RangeError('the velocity, spin and time must be finite');
    const back = -spin * time;
    const c = Math.cos(back), s = Math.sin(back);
    const px = this.pivotX[k] - velocity[0] * time, py = this.pivotY[k] - velocity[1] * time;
    const relative = (x: number, y: number): [number, number] => {
      const dx = x - this.pivotX[k], dy = y - this.pivotY[k];
      return [px + (c * dx - s * dy), py + (s * dx + c * dy)];
    };
    [this.start0X[k], this.start0Y[k]] = relative(this.startX[k], this.startY[k]);
    [this.end0X[k], this.end0Y[k]] = relative(this.endX[k], this.endY[k]);
    this.pivot0X[k] = px;
    this.pivot0Y[k] = py;
    this.velX[k] = velocity[0];
    this.velY[k] = velocity[1];
    this.spin[k] = spin;
    if (velocity[0] !== 0 || velocity[1] !== 0 || spin !== 0) this.moving = true;
  }

  /**
   * Makes wall k a servo wall holding `servo` (its present velocity stays for the next step's contact forces; its
   * geometry is integrated from where it is), or ends its servo control (`null`: it keeps its geometry and
   * velocity until setMotion re-bases it). A stage's change (docs/model-decisions.md "Staged runs"); between steps.
   */
  setServo(k: number, servo: { stress: number; gain: number; maxSpeed: number } | null): void {
    if (!Number.isInteger(k) || k < 0 || k >= this.count) throw new RangeError(`no wall ${k}`);
    if (servo !== null && this.spin[k] !== 0) throw new RangeError(`wall ${k} spins: a servo wall may not`);
    this.servo[k] = servo === null ? 0 : 1;
    this.servoStress[k] = servo?.stress ?? 0;
    this.servoGain[k] = servo?.gain ?? 0;
    this.servoMaxSpeed[k] = servo?.maxSpeed ?? 0;
    if (servo !== null) this.moving = true;
    this.hasServo = this.servo.some((v) => v === 1);
  }

  /** Places every wall at its exact geometry at time t (s). */
  private placeAt(time: number): void {
    for (let k = 0; k < this.count; k++) this.placeOne(k, time);
  }

  private placeOne(k: number, time: number): void {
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
