/**
 * A running scene: the state, and one step as its outline (docs/model-decisions.md "One step"):
 * find candidate pairs -> contact forces -> local damping and velocities -> ledger and sample at t ->
 * positions -> walls -> next time step. Pure engine: no DOM, no timers, no clock; runs unchanged in the worker,
 * in vitest and in the Node CLI.
 */
import { buildScene, MOTION_FIXED, MOTION_PRESCRIBED } from '../scenes/build.ts';
import { SceneError } from '../scenes/load.ts';
import { materialSchema, type Material, type Scene } from '../scenes/schema.ts';
import { NeighborSearch } from './contacts.ts';
import { DiscState } from './discs.ts';
import { discDiscForces, discWallForces, resetTotals, type ContactTotals, type ModelFlags } from './forces.ts';
import { integrateVelocities, integratePositions, type MotionTotals, resetMotionTotals } from './integrate.ts';
import { MaterialTable } from './materials.ts';
import { CriticalStep } from './timestep.ts';
import { WallState } from './walls.ts';

/** The energy ledger at one time (J; per metre of thickness in the disc model's units). */
export interface EnergyLedger {
  kinetic: number;
  gravitational: number;
  strain: number;
  dashpot: number;
  slip: number;
  localDamping: number;
  boundaryWork: number;
  /** (E_k + E_g + E_s) - (the same at step 0) - boundaryWork + dissipated: an O(dt) error measure. */
  residual: number;
}

/** The state at time t of one step, taken before the positions move (velocities are the mean of the halves). */
export interface Sample {
  step: number;
  time: number;
  dt: number;
  dtCritical: number;
  contacts: number;
  ratio: number | null;
  x?: Float64Array;
  y?: Float64Array;
  angle?: Float64Array;
  vx?: Float64Array;
  vy?: Float64Array;
  spin?: Float64Array;
  energy?: EnergyLedger;
  wallForces?: [number, number][];
  drivenForces?: [number, number, number][];
}

export interface SampleRequest {
  particles: boolean;
  energy: boolean;
  walls: boolean;
}

/** What `setParameters` may change while a scene runs. */
export interface ParameterChange {
  materials?: Record<string, Partial<Material>>;
  gravity?: [number, number];
  localDamping?: number;
  fraction?: number;
}

export interface SimulationOptions {
  /** Keep the energy ledger (costs a few flops per contact). Default: the scene's record.energy. */
  ledger?: boolean;
  /** Tests only: unbonded contacts may pull (the unclipped spring-dashpot). */
  allowPull?: boolean;
}

export class Simulation {
  readonly scene: Scene;
  readonly discs: DiscState;
  readonly walls: WallState;
  materials: MaterialTable;
  readonly neighbors: NeighborSearch;
  readonly flags: ModelFlags;
  gravityX: number;
  gravityY: number;
  localDamping: number;
  readonly ledgerOn: boolean;
  readonly warnings: string[] = [];
  drivenIds: Int32Array;

  time = 0;
  stepIndex = 0;
  dt: number;
  dtCritical: number;
  /** The mean unbalanced force ratio of the last step that computed it; null when undefined (no contacts). */
  ratio: number | null = null;

  private critical: CriticalStep;
  private materialList: Material[];
  private readonly materialNames: string[];
  private fraction: number;
  private readonly initialMotion: Uint8Array;
  private readonly contactTotals: ContactTotals = { contacts: 0, forceMagnitude: 0, dashpotWork: 0, slipWork: 0, strainEnergy: 0 };
  private readonly motionTotals: MotionTotals = { kinetic: 0, gravitational: 0, localDampingWork: 0, drivenWork: 0, unbalanced: 0 };
  private readonly oldVelX: Float64Array;
  private readonly oldVelY: Float64Array;
  private readonly oldAngVel: Float64Array;
  private dashpotTotal = 0;
  private slipTotal = 0;
  private localTotal = 0;
  private boundaryTotal = 0;
  private initialEnergy: number | null = null;
  private lastLedger: EnergyLedger | null = null;
  lastContacts = 0;

  constructor(scene: Scene, options: SimulationOptions = {}) {
    this.scene = scene;
    const built = buildScene(scene);
    this.materialList = built.materials.map((m) => ({ ...m }));
    this.materialNames = built.materialNames;
    this.materials = new MaterialTable(this.materialList);
    this.discs = new DiscState(built.discs, this.materials.density, scene.massModel, scene.thickness);
    this.walls = new WallState(scene.walls, built.wallMaterial);
    const model = scene.contactModel;
    this.flags = { shear: model.tangential === 'coulomb', viscous: model.damping === 'viscous', pull: options.allowPull ?? false };
    this.localDamping = model.localDamping;
    this.gravityX = scene.gravity[0];
    this.gravityY = scene.gravity[1];
    this.ledgerOn = options.ledger ?? scene.record.energy;
    this.neighbors = new NeighborSearch(this.discs, this.walls, scene.neighbor.skin, this.flags.shear);
    this.critical = new CriticalStep(this.discs, this.walls, this.materials, this.flags.shear);
    const n = this.discs.count;
    this.oldVelX = new Float64Array(n);
    this.oldVelY = new Float64Array(n);
    this.oldAngVel = new Float64Array(n);
    const ids: number[] = [];
    for (let i = 0; i < n; i++) if (this.discs.motion[i] !== 0) ids.push(i);
    this.drivenIds = Int32Array.from(ids);
    this.initialMotion = Uint8Array.from(this.discs.motion);

    this.neighbors.rebuild();
    this.markInitialContacts();
    this.dtCritical = this.estimateCritical();
    const step = scene.timeStep;
    this.fraction = step.mode === 'auto' ? step.fraction : 1;
    if (step.mode === 'auto') {
      if (!Number.isFinite(this.dtCritical)) throw SceneError.at('timeStep', 'an automatic time step needs at least one free disc');
      this.dt = step.fraction * this.dtCritical;
    } else {
      this.dt = step.dt;
      if (step.dt > this.dtCritical) {
        const message = `fixed dt = ${step.dt} s exceeds the critical time step ${this.dtCritical} s (physics.md eq. 65): lower it, or use {"mode": "auto"}`;
        if (step.aboveCritical === 'error') throw SceneError.at('timeStep.dt', message);
        this.warnings.push(message);
      }
    }
  }

  /** Contacts of the initial positions (geometry only), for the first dt_crit. */
  private markInitialContacts(): void {
    // A zero-length pass of the force loop would book forces; the geometric test is all that is needed here.
    const { posX, posY, radius, count } = this.discs;
    const dp = this.neighbors.discPairs;
    for (let i = 0; i < count; i++) {
      for (let k = dp.rowStart[i]; k < dp.rowStart[i + 1]; k++) {
        const j = dp.partner[k];
        const dx = posX[j] - posX[i], dy = posY[j] - posY[i], s = radius[i] + radius[j];
        dp.active[k] = dx * dx + dy * dy <= s * s ? 1 : 0;
      }
    }
    const wp = this.neighbors.wallPairs;
    const w = this.walls;
    for (let i = 0; i < count; i++) {
      for (let k = wp.rowStart[i]; k < wp.rowStart[i + 1]; k++) {
        const q = wp.partner[k];
        const ax = w.startX[q], ay = w.startY[q], ex = w.endX[q] - ax, ey = w.endY[q] - ay;
        const px = posX[i] - ax, py = posY[i] - ay;
        let u = (px * ex + py * ey) / (ex * ex + ey * ey);
        if (u < 0) u = 0; else if (u > 1) u = 1;
        const dx = ax + u * ex - posX[i], dy = ay + u * ey - posY[i];
        wp.active[k] = dx * dx + dy * dy <= radius[i] * radius[i] ? 1 : 0;
      }
    }
  }

  private estimateCritical(): number {
    return this.critical.estimate(this.discs, this.neighbors.discPairs, this.neighbors.wallPairs, this.walls);
  }

  /**
   * Advances one step. With a `request`, returns the state at the step's start time t (positions at t,
   * velocities at t as the mean of the two half steps) when `sampleNow`, or when `stopRatio` > 0 and the step's
   * unbalanced force ratio falls below it (the step an equilibrium run stops at); otherwise null.
   */
  step(request: SampleRequest | null = null, sampleNow = request !== null, stopRatio = 0): Sample | null {
    const discs = this.discs;
    const walls = this.walls;
    const dt = this.dt;
    const ledger = this.ledgerOn;
    const wantRatio = sampleNow || stopRatio > 0;
    const keepOld = request !== null && (sampleNow || stopRatio > 0);

    // 1. Candidates.
    this.neighbors.update();

    // 2. Contact forces at t.
    discs.forceX.fill(0);
    discs.forceY.fill(0);
    discs.torque.fill(0);
    walls.forceX.fill(0);
    walls.forceY.fill(0);
    walls.moment.fill(0);
    const totals = this.contactTotals;
    resetTotals(totals);
    discDiscForces(discs, this.neighbors.discPairs, this.materials, this.flags, dt, ledger, totals);
    if (walls.count > 0) discWallForces(discs, walls, this.neighbors.wallPairs, this.materials, this.flags, dt, ledger, totals);
    this.lastContacts = totals.contacts;

    // 3-4. Local damping and velocities to t + dt/2.
    if (keepOld) {
      this.oldVelX.set(discs.velX);
      this.oldVelY.set(discs.velY);
      this.oldAngVel.set(discs.angVel);
    }
    const motion = this.motionTotals;
    resetMotionTotals(motion);
    integrateVelocities(discs, this.gravityX, this.gravityY, this.localDamping, dt, ledger, wantRatio, motion);
    let boundary = motion.drivenWork;
    if (ledger && walls.moving) {
      for (let k = 0; k < walls.count; k++) {
        boundary -= (walls.forceX[k] * walls.velX[k] + walls.forceY[k] * walls.velY[k] + walls.spin[k] * walls.moment[k]) * dt;
      }
    }
    if (wantRatio) {
      // Undefined (null) without contacts, free discs or any contact force: never NaN or Infinity.
      this.ratio = totals.contacts > 0 && discs.freeCount > 0 && totals.forceMagnitude > 0
        ? motion.unbalanced / discs.freeCount / (totals.forceMagnitude / totals.contacts)
        : null;
    }

    // 5. Ledger at t (work of steps before this one), then book this step's work.
    let result: Sample | null = null;
    if (ledger) {
      const stored = motion.kinetic + motion.gravitational + totals.strainEnergy;
      if (this.initialEnergy === null) this.initialEnergy = stored;
      this.lastLedger = {
        kinetic: motion.kinetic,
        gravitational: motion.gravitational,
        strain: totals.strainEnergy,
        dashpot: this.dashpotTotal,
        slip: this.slipTotal,
        localDamping: this.localTotal,
        boundaryWork: this.boundaryTotal,
        residual: stored - this.initialEnergy - this.boundaryTotal + this.dashpotTotal + this.slipTotal + this.localTotal,
      };
      this.dashpotTotal += totals.dashpotWork;
      this.slipTotal += totals.slipWork;
      this.localTotal += motion.localDampingWork;
      this.boundaryTotal += boundary;
    }
    const settled = stopRatio > 0 && this.ratio !== null && this.ratio < stopRatio;
    if (request && (sampleNow || settled)) result = this.takeSample(request);

    // 6. Positions to t + dt, walls to their geometry at t + dt.
    integratePositions(discs, dt);
    this.time += dt;
    this.stepIndex++;
    if (walls.moving) walls.moveTo(this.time);

    // 7. Next time step from this step's contacts.
    const ts = this.scene.timeStep;
    if (ts.mode === 'auto' && this.stepIndex % ts.every === 0) {
      this.dtCritical = this.estimateCritical();
      this.dt = this.fraction * this.dtCritical;
    }
    return result;
  }

  /**
   * Changes parameters of the running scene between steps, keeping its state (the page's live controls).
   * Everything is validated first: on a bad value a SceneError names the field and nothing changes.
   * A change of stiffness re-estimates dt_crit at once (auto mode); a fixed dt that the change makes
   * unstable is refused like a scene file's.
   */
  setParameters(change: ParameterChange): void {
    const issues: { path: string; message: string }[] = [];
    const next = this.materialList.map((m) => ({ ...m }));
    for (const [name, partial] of Object.entries(change.materials ?? {})) {
      const index = this.materialNames.indexOf(name);
      if (index < 0) { issues.push({ path: `materials.${name}`, message: `unknown material "${name}"` }); continue; }
      const merged = materialSchema.safeParse({ ...next[index], ...partial });
      if (!merged.success) {
        for (const issue of merged.error.issues) issues.push({ path: ['materials', name, ...issue.path].join('.'), message: issue.message });
      } else next[index] = merged.data;
    }
    const finite = (v: unknown) => typeof v === 'number' && Number.isFinite(v);
    if (change.gravity !== undefined && !(Array.isArray(change.gravity) && change.gravity.length === 2 && change.gravity.every(finite))) {
      issues.push({ path: 'gravity', message: 'expected two finite numbers (m/s^2)' });
    }
    if (change.localDamping !== undefined && !(finite(change.localDamping) && change.localDamping >= 0 && change.localDamping < 1)) {
      issues.push({ path: 'contactModel.localDamping', message: 'expected a number in [0, 1)' });
    }
    if (change.fraction !== undefined) {
      if (this.scene.timeStep.mode !== 'auto') issues.push({ path: 'timeStep.fraction', message: 'the scene has a fixed time step' });
      else if (!(finite(change.fraction) && change.fraction > 0 && change.fraction <= 1)) issues.push({ path: 'timeStep.fraction', message: 'expected a number in (0, 1]' });
    }
    if (issues.length > 0) throw new SceneError(issues);
    const table = new MaterialTable(next);
    const critical = new CriticalStep(this.discs, this.walls, table, this.flags.shear);
    const dtCritical = critical.estimate(this.discs, this.neighbors.discPairs, this.neighbors.wallPairs, this.walls);
    if (this.scene.timeStep.mode === 'fixed' && this.dt > dtCritical) {
      throw SceneError.at('materials', `with these stiffnesses the critical time step is ${dtCritical} s, below the scene's fixed dt ${this.dt} s`);
    }
    this.materialList = next;
    this.materials = table;
    this.critical = critical;
    this.dtCritical = dtCritical;
    if (change.gravity) { this.gravityX = change.gravity[0]; this.gravityY = change.gravity[1]; }
    if (change.localDamping !== undefined) this.localDamping = change.localDamping;
    if (change.fraction !== undefined) this.fraction = change.fraction;
    if (this.scene.timeStep.mode === 'auto') this.dt = this.fraction * dtCritical;
  }

  /** The current parameters (what setParameters changes). */
  parameters(): { materials: Record<string, Material>; gravity: [number, number]; localDamping: number; fraction: number | null } {
    return {
      materials: Object.fromEntries(this.materialNames.map((n, i) => [n, { ...this.materialList[i] }])),
      gravity: [this.gravityX, this.gravityY],
      localDamping: this.localDamping,
      fraction: this.scene.timeStep.mode === 'auto' ? this.fraction : null,
    };
  }

  /**
   * Drives disc i at a velocity (m/s) from now on (the page's mouse drag), or frees it again (`null`). A driven
   * disc moves as told, has infinite mass in its contacts, and the work it does is booked as boundary work.
   */
  drive(i: number, velocity: [number, number] | null): void {
    if (!Number.isInteger(i) || i < 0 || i >= this.discs.count) throw new RangeError(`no disc ${i}`);
    const d = this.discs;
    if (velocity !== null && !(Number.isFinite(velocity[0]) && Number.isFinite(velocity[1]))) throw new RangeError('the velocity must be finite');
    const wasFree = d.motion[i] === 0;
    if (velocity === null) {
      if (this.initialMotion[i] !== 0 || wasFree) return;
      d.setMotion(i, 0);
    } else {
      if (this.initialMotion[i] === MOTION_FIXED) return; // a fixed disc stays fixed
      d.setMotion(i, MOTION_PRESCRIBED);
      d.velX[i] = velocity[0];
      d.velY[i] = velocity[1];
      d.angVel[i] = 0;
    }
    const ids: number[] = [];
    for (let k = 0; k < d.count; k++) if (d.motion[k] !== 0) ids.push(k);
    this.drivenIds = Int32Array.from(ids);
    this.neighbors.invalidate();
  }

  /** The ledger of the last step (null before the first step or with the ledger off). */
  get energy(): EnergyLedger | null {
    return this.lastLedger;
  }

  private takeSample(request: SampleRequest): Sample {
    const d = this.discs;
    const s: Sample = {
      step: this.stepIndex,
      time: this.time,
      dt: this.dt,
      dtCritical: this.dtCritical,
      contacts: this.contactTotals.contacts,
      ratio: this.ratio,
    };
    if (request.particles) {
      const mean = (a: Float64Array, b: Float64Array) => Float64Array.from(a, (v, i) => (v + b[i]) / 2);
      s.x = Float64Array.from(d.posX);
      s.y = Float64Array.from(d.posY);
      s.angle = Float64Array.from(d.angle);
      s.vx = mean(this.oldVelX, d.velX);
      s.vy = mean(this.oldVelY, d.velY);
      s.spin = mean(this.oldAngVel, d.angVel);
    }
    if (request.energy && this.lastLedger) s.energy = { ...this.lastLedger };
    if (request.walls) {
      const w = this.walls;
      s.wallForces = Array.from({ length: w.count }, (_, k) => [w.forceX[k], w.forceY[k]] as [number, number]);
      s.drivenForces = Array.from(this.drivenIds, (i) => [d.forceX[i], d.forceY[i], d.torque[i]] as [number, number, number]);
    }
    return s;
  }
}
