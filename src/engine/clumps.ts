/**
 * Clumps (docs/model-decisions.md "Clumps"): rigid bodies made of member discs. The members are discs of the disc
 * state (motion MOTION_MEMBER: in contacts they count as free, with their clump's mass); the clumps are a second,
 * small structure of arrays integrated here with the discs' central differences (physics.md eq. 48-52) and PFC's
 * local damping, and the members' positions and velocities are set from them. Only a scene with clumps has a
 * ClumpState, so the disc-only step runs exactly as before.
 */
import type { ClumpSpec } from '../scenes/build.ts';
import type { DiscState } from './discs.ts';
import { integratePositions, integrateVelocities, type IntegratedBodies, type MotionTotals } from './integrate.ts';

export class ClumpState {
  readonly count: number;
  /** Clump b's members are the discs first[b] .. first[b] + size[b] - 1. */
  readonly first: Int32Array;
  readonly size: Int32Array;
  /**
   * The clumps as rigid bodies, in the fields the discs' integration passes read (integrate.ts IntegratedBodies):
   * centre of mass and angle at t (m, rad), velocity and spin at t - dt/2 (m/s, rad/s), mass and moment of
   * inertia (kg, kg m^2: rho T A and rho T J of the members' union) and their inverses, the step's force and moment
   * sums (N, N m; contacts only, as a disc's F); every clump free, no load, not periodic; `radius` (read only by
   * the pass's guards, which clumps do not use) each clump's reach.
   */
  readonly body: IntegratedBodies;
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
    const f = () => new Float64Array(n);
    const body: IntegratedBodies = {
      count: n, posX: spec.x.slice(0, n), posY: spec.y.slice(0, n), angle: spec.angle.slice(0, n),
      velX: spec.vx.slice(0, n), velY: spec.vy.slice(0, n), angVel: spec.spin.slice(0, n),
      mass: f(), inertia: f(), invMass: f(), invInertia: f(), forceX: f(), forceY: f(), torque: f(),
      motion: new Uint8Array(n), radius: f(), hasLoads: false, loadX: new Float64Array(0), loadY: new Float64Array(0),
      periodX: 0, periodY: 0, imageX: new Int32Array(0), imageY: new Int32Array(0),
    };
    this.body = body;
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
      body.mass[b] = m;
      body.inertia[b] = inertia;
      body.invMass[b] = 1 / m;
      body.invInertia[b] = 1 / inertia;
      // In its contacts a member has its clump's mass (the effective mass of the dashpots).
      for (let i = this.first[b], e = i + this.size[b]; i < e; i++) {
        if (this.reach[i] > body.radius[b]) body.radius[b] = this.reach[i];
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
    const body = this.body;
    for (let b = 0; b < this.count; b++) {
      const theta = body.angle[b];
      const co = Math.cos(theta), si = Math.sin(theta);
      const x = body.posX[b], y = body.posY[b], vx = body.velX[b], vy = body.velY[b], w = body.angVel[b];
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
    const { first, size, armX, armY, body } = this;
    const { velX, velY, angVel } = body;
    for (let b = 0; b < this.count; b++) {
      let fx = 0, fy = 0, mz = 0;
      for (let i = first[b], e = i + size[b]; i < e; i++) {
        fx += memberFx[i];
        fy += memberFy[i];
        mz += memberM[i] + (armX[i] * memberFy[i] - armY[i] * memberFx[i]);
      }
      body.forceX[b] = fx;
      body.forceY[b] = fy;
      body.torque[b] = mz;
    }
    integrateVelocities(body, gx, gy, alpha, dt, ledger, unbalanced, totals);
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
    integratePositions(this.body, dt);
    this.placeMembers(discs);
  }
}
