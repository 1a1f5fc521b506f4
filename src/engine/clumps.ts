/**
 * Clumps (docs/model-decisions.md "Clumps"): rigid bodies made of member discs. The members are discs of the disc
 * state (motion MOTION_MEMBER: in contacts they count as free, with their clump's mass); the clumps are a second,
 * small structure of arrays integrated here with the discs' central differences (physics.md eq. 48-52) and PFC's
 * local damping, and the members' positions and velocities are set from them. Only a scene with clumps has a
 * ClumpState, so the disc-only step runs exactly as before.
 */
import type { ClumpSpec } from '../scenes/build.ts';
import type { DiscState } from './discs.ts';
import { integratePositions, integrateVelocities, type MotionTotals } from './integrate.ts';

export class ClumpState {
  readonly count: number;
  /** Clump b's members are the discs first[b] .. first[b] + size[b] - 1. */
  readonly first: Int32Array;
  readonly size: Int32Array;
  /** Centre of mass and angle at t (m, rad); velocity and spin at t - dt/2 (m/s, rad/s). */
  readonly posX: Float64Array;
  readonly posY: Float64Array;
  readonly angle: Float64Array;
  readonly velX: Float64Array;
  readonly velY: Float64Array;
  readonly angVel: Float64Array;
  /** kg, kg m^2 (rho T A, rho T J of the members' union). */
  readonly mass: Float64Array;
  readonly inertia: Float64Array;
  readonly invMass: Float64Array;
  readonly invInertia: Float64Array;
  /** The body's force and moment sums of the step (N, N m; contacts only, as a disc's F). */
  readonly forceX: Float64Array;
  readonly forceY: Float64Array;
  readonly torque: Float64Array;
  /** What the discs' integration pass reads besides (integrate.ts IntegratedBodies): every clump free, no load,
   *  not periodic; `radius` (read only by its guards, which clumps do not use) each clump's reach. */
  readonly motion: Uint8Array;
  readonly radius: Float64Array;
  readonly hasLoads = false;
  readonly loadX = new Float64Array(0);
  readonly loadY = new Float64Array(0);
  readonly periodX = 0;
  readonly periodY = 0;
  readonly imageX = new Int32Array(0);
  readonly imageY = new Int32Array(0);
  /** Per disc: its clump (-1: none), its offset from the centre of mass in the body frame, its arm R(theta) o at
   *  t (m), and its reach |o| + r (m, for the critical time step). */
  readonly clump: Int32Array;
  readonly offsetX: Float64Array;
  readonly offsetY: Float64Array;
  readonly armX: Float64Array;
  readonly armY: Float64Array;
  readonly reach: Float64Array;

  constructor(spec: ClumpSpec, discs: DiscState, densities: ArrayLike<number>, thickness: number) {
    const n = spec.count;
    this.count = n;
    this.first = spec.first.slice(0, n);
    this.size = spec.size.slice(0, n);
    this.posX = spec.x.slice(0, n);
    this.posY = spec.y.slice(0, n);
    this.angle = spec.angle.slice(0, n);
    this.velX = spec.vx.slice(0, n);
    this.velY = spec.vy.slice(0, n);
    this.angVel = spec.spin.slice(0, n);
    this.mass = new Float64Array(n);
    this.inertia = new Float64Array(n);
    this.invMass = new Float64Array(n);
    this.invInertia = new Float64Array(n);
    this.motion = new Uint8Array(n);
    this.radius = new Float64Array(n);
    this.forceX = new Float64Array(n);
    this.forceY = new Float64Array(n);
    this.torque = new Float64Array(n);
    this.clump = Int32Array.from(spec.clump);
    this.offsetX = Float64Array.from(spec.offsetX);
    this.offsetY = Float64Array.from(spec.offsetY);
    this.armX = new Float64Array(discs.count);
    this.armY = new Float64Array(discs.count);
    this.reach = Float64Array.from(spec.reach);
    for (let b = 0; b < n; b++) {
      const rho = densities[discs.material[this.first[b]]];
      const m = rho * thickness * spec.area[b];
      const inertia = rho * thickness * spec.polar[b];
      this.mass[b] = m;
      this.inertia[b] = inertia;
      this.invMass[b] = 1 / m;
      this.invInertia[b] = 1 / inertia;
      // In its contacts a member has its clump's mass (the effective mass of the dashpots).
      for (let i = this.first[b], e = i + this.size[b]; i < e; i++) {
        if (this.reach[i] > this.radius[b]) this.radius[b] = this.reach[i];
        discs.mass[i] = m;
        discs.inertia[i] = inertia;
        discs.invMass[i] = 1 / m;
        discs.invInertia[i] = 1 / inertia;
      }
    }
    this.placeMembers(discs);
  }

  /** The members' disc state from the bodies' (docs "Members"): positions and angle at t, velocities at t - dt/2. */
  placeMembers(discs: DiscState): void {
    const { posX, posY, velX, velY, angle, angVel } = discs;
    const { first, size, offsetX, offsetY, armX, armY } = this;
    for (let b = 0; b < this.count; b++) {
      const theta = this.angle[b];
      const co = Math.cos(theta), si = Math.sin(theta);
      const x = this.posX[b], y = this.posY[b], vx = this.velX[b], vy = this.velY[b], w = this.angVel[b];
      for (let i = first[b], e = i + size[b]; i < e; i++) {
        const ox = offsetX[i], oy = offsetY[i];
        const rx = co * ox - si * oy;
        const ry = si * ox + co * oy;
        armX[i] = rx;
        armY[i] = ry;
        posX[i] = x + rx;
        posY[i] = y + ry;
        angle[i] = theta;
        velX[i] = vx - w * ry;
        velY[i] = vy + w * rx;
        angVel[i] = w;
      }
    }
  }

  /**
   * Stages 3-4 for the clumps: each body's force and moment from its members' (members in id order, the moment
   * about the centre of mass with the arm at t), then the discs' own pass over the bodies (local damping,
   * velocities to t + dt/2, and what it books for a free disc: kinetic and gravitational energy at t, local damping
   * work, |F + m g|), then the members' velocities from them (arm at t, so a sample's mean is the rigid body's
   * velocity at t).
   */
  integrate(discs: DiscState, gx: number, gy: number, alpha: number, dt: number, ledger: boolean, unbalanced: boolean, totals: MotionTotals): void {
    const { forceX: memberFx, forceY: memberFy, torque: memberM, velX: memberVx, velY: memberVy, angVel: memberW } = discs;
    const { first, size, armX, armY, velX, velY, angVel } = this;
    for (let b = 0; b < this.count; b++) {
      let fx = 0, fy = 0, mz = 0;
      for (let i = first[b], e = i + size[b]; i < e; i++) {
        fx += memberFx[i];
        fy += memberFy[i];
        mz += memberM[i] + (armX[i] * memberFy[i] - armY[i] * memberFx[i]);
      }
      this.forceX[b] = fx;
      this.forceY[b] = fy;
      this.torque[b] = mz;
    }
    integrateVelocities(this, gx, gy, alpha, dt, ledger, unbalanced, totals);
    for (let b = 0; b < this.count; b++) {
      const vx = velX[b], vy = velY[b], w = angVel[b];
      for (let i = first[b], e = i + size[b]; i < e; i++) {
        memberVx[i] = vx - w * armY[i];
        memberVy[i] = vy + w * armX[i];
        memberW[i] = w;
      }
    }
  }

  /** Stage 6: the bodies to t + dt (the discs' pass), then their members (docs "Members"). */
  move(discs: DiscState, dt: number): void {
    integratePositions(this, dt);
    this.placeMembers(discs);
  }
}
