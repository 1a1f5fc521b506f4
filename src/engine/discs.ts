/**
 * Disc state, structure of arrays (STYLE: one Float64Array per field). Hot fields (positions, velocities,
 * forces, radius, inverse mass and inertia) apart from cold ones (material, motion). Units: m, m/s, rad, rad/s,
 * kg, kg m^2, N, N m. Velocities live at t - dt/2 between steps (central differences, physics.md eq. 48-52).
 */
import type { DiscSpec } from '../scenes/build.ts';
import { MOTION_FREE } from '../scenes/motion.ts';
import { f64From, HEAP, i32From, u8From, type Allocator } from './memory.ts';

export type MassModel = 'disc' | 'sphere';

export class DiscState {
  readonly count: number;
  readonly posX: Float64Array;
  readonly posY: Float64Array;
  readonly velX: Float64Array;
  readonly velY: Float64Array;
  readonly angle: Float64Array;
  readonly angVel: Float64Array;
  readonly radius: Float64Array;
  readonly mass: Float64Array;
  readonly inertia: Float64Array;
  /** 1/m for free discs, 0 for driven (fixed or prescribed) ones: they act as infinite masses in contacts. */
  readonly invMass: Float64Array;
  readonly invInertia: Float64Array;
  /** Contact force and moment sums of the current step. */
  readonly forceX: Float64Array;
  readonly forceY: Float64Array;
  readonly torque: Float64Array;
  readonly material: Int32Array;
  /** MOTION_FREE, MOTION_FIXED or MOTION_PRESCRIBED. */
  readonly motion: Uint8Array;
  readonly largestRadius: number;
  freeCount: number;
  /** Applied loads (docs/model-decisions.md "Bodies", `load`): the scene's, and the acting ones (the scene's on a
   *  free disc, 0 on a driven or removed one), where each step's force sums start. Empty in a scene without loads. */
  hasLoads: boolean;
  sceneLoadX: Float64Array;
  sceneLoadY: Float64Array;
  loadX: Float64Array;
  loadY: Float64Array;
  /** Periodic boundaries (docs/model-decisions.md "Periodic boundaries"): the period in x and y (0: none), the
   *  lower bounds, and per disc how many periods it has crossed (for the unwrapped positions). */
  periodX = 0;
  periodY = 0;
  lowX = 0;
  lowY = 0;
  imageX = new Int32Array(0);
  imageY = new Int32Array(0);

  /** Where the arrays live (SHARED for a team of threads: src/engine/team.ts). */
  readonly alloc: Allocator;

  constructor(spec: DiscSpec, densities: ArrayLike<number>, massModel: MassModel, thickness: number, alloc: Allocator = HEAP) {
    const n = spec.count;
    this.count = n;
    this.alloc = alloc;
    this.posX = f64From(alloc, spec.x);
    this.posY = f64From(alloc, spec.y);
    this.velX = f64From(alloc, spec.vx);
    this.velY = f64From(alloc, spec.vy);
    this.angle = f64From(alloc, spec.angle);
    this.angVel = f64From(alloc, spec.spin);
    this.radius = f64From(alloc, spec.radius);
    this.material = i32From(alloc, spec.material);
    this.motion = u8From(alloc, spec.motion);
    this.mass = alloc.f64(n);
    this.inertia = alloc.f64(n);
    this.invMass = alloc.f64(n);
    this.invInertia = alloc.f64(n);
    this.forceX = alloc.f64(n);
    this.forceY = alloc.f64(n);
    this.torque = alloc.f64(n);
    this.densities = densities;
    this.massModel = massModel;
    this.thickness = thickness;
    let rmax = 0;
    let free = 0;
    for (let i = 0; i < n; i++) {
      this.setRadius(i, this.radius[i]);
      if (this.motion[i] === MOTION_FREE) free++;
      if (this.radius[i] > rmax) rmax = this.radius[i];
    }
    this.largestRadius = rmax;
    this.freeCount = free;
    this.hasLoads = spec.load !== null;
    this.sceneLoadX = spec.load === null ? new Float64Array(0) : f64From(alloc, spec.load.x);
    this.sceneLoadY = spec.load === null ? new Float64Array(0) : f64From(alloc, spec.load.y);
    this.loadX = alloc.f64(this.sceneLoadX.length);
    this.loadY = alloc.f64(this.sceneLoadY.length);
    for (let i = 0; i < this.loadX.length; i++) this.actLoad(i);
  }

  /**
   * Sets disc i's applied load (N) from now on, as if the scene had given it (a library script's or a stage's
   * change, between steps); a scene without loads gets its load arrays here.
   */
  setLoad(i: number, fx: number, fy: number): void {
    if (!Number.isInteger(i) || i < 0 || i >= this.count) throw new RangeError(`no disc ${i}`);
    if (!Number.isFinite(fx) || !Number.isFinite(fy)) throw new RangeError('the load must be finite');
    if (!this.hasLoads) {
      const n = this.count;
      this.sceneLoadX = new Float64Array(n);
      this.sceneLoadY = new Float64Array(n);
      this.loadX = this.alloc.f64(n);
      this.loadY = this.alloc.f64(n);
      this.hasLoads = true;
    }
    this.sceneLoadX[i] = fx;
    this.sceneLoadY[i] = fy;
    this.actLoad(i);
  }

  private actLoad(i: number): void {
    const free = this.motion[i] === MOTION_FREE;
    this.loadX[i] = free ? this.sceneLoadX[i] : 0;
    this.loadY[i] = free ? this.sceneLoadY[i] : 0;
  }

  private readonly densities: ArrayLike<number>;
  private readonly massModel: MassModel;
  private readonly thickness: number;

  /** Sets disc i's radius, with its mass and moment of inertia from it (density fixed): the radius expansion. */
  setRadius(i: number, r: number): void {
    this.radius[i] = r;
    const rho = this.densities[this.material[i]];
    // physics.md "Bodies": disc m = rho pi R^2 t, I = m R^2/2; sphere m = 4/3 pi rho R^3, I = 2/5 m R^2.
    const m = this.massModel === 'disc' ? rho * Math.PI * r * r * this.thickness : (4 / 3) * Math.PI * rho * r * r * r;
    const inertia = this.massModel === 'disc' ? (m * r * r) / 2 : (2 / 5) * m * r * r;
    this.mass[i] = m;
    this.inertia[i] = inertia;
    const free = this.motion[i] === MOTION_FREE;
    this.invMass[i] = free ? 1 / m : 0;
    this.invInertia[i] = free ? 1 / inertia : 0;
  }

  /** Makes the discs periodic in x and/or y (period 0: not in that direction). */
  setPeriodic(lowX: number, periodX: number, lowY: number, periodY: number): void {
    this.lowX = lowX;
    this.periodX = periodX;
    this.lowY = lowY;
    this.periodY = periodY;
    this.imageX = new Int32Array(this.count);
    this.imageY = new Int32Array(this.count);
  }

  /** Stage 0 of a periodic step: a centre that left the period comes back at the other side (once per step). */
  wrap(): void {
    const { posX, posY, count } = this;
    if (this.periodX > 0) {
      const lo = this.lowX, L = this.periodX, hi = lo + L;
      for (let i = 0; i < count; i++) {
        if (posX[i] >= hi) { posX[i] -= L; this.imageX[i]++; } else if (posX[i] < lo) { posX[i] += L; this.imageX[i]--; }
      }
    }
    if (this.periodY > 0) {
      const lo = this.lowY, L = this.periodY, hi = lo + L;
      for (let i = 0; i < count; i++) {
        if (posY[i] >= hi) { posY[i] -= L; this.imageY[i]++; } else if (posY[i] < lo) { posY[i] += L; this.imageY[i]--; }
      }
    }
  }

  /** Changes how disc i moves (MOTION_FREE, MOTION_FIXED or MOTION_PRESCRIBED), between steps. */
  setMotion(i: number, motion: number): void {
    const wasFree = this.motion[i] === MOTION_FREE;
    this.motion[i] = motion;
    const free = motion === MOTION_FREE;
    this.invMass[i] = free ? 1 / this.mass[i] : 0;
    this.invInertia[i] = free ? 1 / this.inertia[i] : 0;
    if (wasFree !== free) this.freeCount += free ? 1 : -1;
    if (this.hasLoads) this.actLoad(i);
  }
}

/** The minimum image of a separation d along a direction of period L (0: not periodic): d - L if d > L/2, d + L if
 *  d < -L/2 (docs/model-decisions.md "Periodic boundaries"). */
export function minimumImage(d: number, L: number): number {
  if (L > 0) {
    if (d > 0.5 * L) return d - L;
    if (d < -0.5 * L) return d + L;
  }
  return d;
}
