/**
 * A running scene: the state, and one step as its outline (docs/model-decisions.md "One step"):
 * find candidate pairs -> contact forces -> local damping and velocities -> ledger and sample at t ->
 * positions -> walls -> next time step. Pure engine: no DOM, no timers, no clock; runs unchanged in the worker,
 * in vitest and in the Node CLI.
 */
import { buildScene, MOTION_FIXED, MOTION_PRESCRIBED, MOTION_REMOVED, type Growth } from '../scenes/build.ts';
import { SceneError } from '../scenes/load.ts';
import { MIN_TIME_STEP } from '../scenes/bounds.ts';
import type { AssemblyReport } from '../scenes/grading.ts';
import { materialSchema, type Material, type Scene } from '../scenes/schema.ts';
import { NeighborSearch } from './contacts.ts';
import { DiscState, minimumImage } from './discs.ts';
import { discDiscForces, discDiscLinear, discDiscLinearLedger, discWallForces, linearKernelApplies, PairConstants, resetTotals, type ContactTotals, type ModelFlags } from './forces.ts';
import { integrateVelocities, integratePositions, preflight, type GuardLimits, type MotionTotals, type PreflightReport, resetMotionTotals } from './integrate.ts';
import { SimulationError } from './errors.ts';
import { MaterialTable } from './materials.ts';
import { CriticalStep } from './timestep.ts';
import { WallState } from './walls.ts';
import { bondForces, markContactBonds, resetBondTotals, type BondState, type BondTotals } from './bonds.ts';
import { makeBonds } from './bond-make.ts';
import { measureCircles, type Measurement } from './measure.ts';
import { relaxOverlaps, type RelaxReport } from './relax.ts';

/** The energy ledger at one time (J; per metre of thickness in the disc model's units). */
export interface EnergyLedger {
  kinetic: number;
  gravitational: number;
  strain: number;
  dashpot: number;
  slip: number;
  localDamping: number;
  boundaryWork: number;
  /** Kinetic and gravitational energy the removed discs took out of the run (guards.outside "remove"). */
  removed: number;
  /** Strain energy released by broken bonds. */
  bondBreak: number;
  /** (E_k + E_g + E_s) - (the same at step 0) - boundaryWork + dissipated + removed: an O(dt) error measure. */
  residual: number;
}

/** The state at time t of one step, taken before the positions move (velocities are the mean of the halves). */
export interface Sample {
  step: number;
  time: number;
  dt: number;
  dtCritical: number;
  contacts: number;
  /** Bonds that acted at t (intact after the step's breaks); only in a scene with bonds. */
  bonds?: number;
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
  /** One per measurement circle of the scene. */
  measurements?: Measurement[];
}

export interface SampleRequest {
  particles: boolean;
  energy: boolean;
  walls: boolean;
}

/** An overlap at t = 0: disc, partner (a disc, or -1 - wall index), depth over the smaller radius. */
export interface InitialOverlap {
  disc: number;
  partner: number;
  fraction: number;
}

export interface InitialOverlaps {
  count: number;
  /** The deepest 20, deepest first. */
  deepest: InitialOverlap[];
}

/** Initial overlaps up to this fraction of the smaller radius are a settled assembly's contacts: not warned. */
export const SHALLOW_OVERLAP = 0.01;

function describeOverlaps(o: InitialOverlaps): string {
  const list = o.deepest.slice(0, 5).map((x) => `disc ${x.disc} and ${x.partner >= 0 ? `disc ${x.partner}` : `wall ${-1 - x.partner}`} by ${x.fraction.toPrecision(3)}`);
  return `${o.count} overlap${o.count > 1 ? 's' : ''} at t = 0 (deepest, as a fraction of the smaller radius: ${list.join('; ')}${o.count > 5 ? '; ...' : ''})`;
}

const MOTION_FREE_ID = 0;

/** Ids of the fixed and prescribed discs (removed ones are neither). */
function drivenOf(motion: Uint8Array): Int32Array {
  const ids: number[] = [];
  for (let i = 0; i < motion.length; i++) if (motion[i] === MOTION_FIXED || motion[i] === MOTION_PRESCRIBED) ids.push(i);
  return Int32Array.from(ids);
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
  /** Tests only: the general contact loop even where the linear kernel applies (they must agree bit for bit). */
  generalKernel?: boolean;
}

export class Simulation {
  readonly scene: Scene;
  readonly discs: DiscState;
  readonly walls: WallState;
  materials: MaterialTable;
  /** The pair tables of disc-wall contacts (the materials' values, or contactTypes.discWall's). */
  wallMaterials: MaterialTable;
  readonly neighbors: NeighborSearch;
  /** The scene's bonds (null without any). */
  readonly bonds: BondState | null;
  readonly flags: ModelFlags;
  /** The scene's disc-disc contacts are the common case that discDiscLinear computes (fixed for the run). */
  private readonly linearKernel: boolean;
  /** Its per-slot constants (stale after a rebuild, a change of materials and while radii grow). */
  private readonly pairConstants = new PairConstants();
  gravityX: number;
  gravityY: number;
  localDamping: number;
  readonly ledgerOn: boolean;
  readonly warnings: string[] = [];
  /** What each grading group achieved (docs/model-decisions.md "Graded assemblies"). */
  readonly assemblies: AssemblyReport[];
  /** The true radii: those the discs have once the radius expansion is over. */
  readonly finalRadius: Float64Array;
  /** Radius expansions, and the step from which every disc has its true radius (0 without any). */
  private readonly growth: Growth[];
  readonly growthEnd: number;
  /** The relax phase's report (guards.initialOverlap "relax"), else null. */
  readonly relax: RelaxReport | null;
  /** Overlaps at t = 0, listed on load (guards.initialOverlap: "error" refuses the scene instead). */
  readonly initialOverlaps: InitialOverlaps;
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
  private readonly contactTotals: ContactTotals = {
    contacts: 0, forceMagnitude: 0, dashpotWork: 0, slipWork: 0, strainEnergy: 0, overlapDisc: -1, overlapPartner: -1, overlapDepth: 0,
  };
  private readonly preflightReport: PreflightReport = { nonFiniteDisc: -1, travelDisc: -1, travel: 0, domainDisc: -1, warnDisc: -1, warnTravel: 0 };
  private warnedTravel = false;
  private readonly guardLimits: GuardLimits;
  private readonly domain: readonly number[] | null;
  private readonly removeOutside: boolean;
  private readonly motionTotals: MotionTotals = { kinetic: 0, gravitational: 0, localDampingWork: 0, drivenWork: 0, loadWork: 0, unbalanced: 0 };
  private readonly oldVelX: Float64Array;
  private readonly oldVelY: Float64Array;
  private readonly oldAngVel: Float64Array;
  private dashpotTotal = 0;
  private slipTotal = 0;
  private localTotal = 0;
  private boundaryTotal = 0;
  private removedEnergy = 0;
  private bondBreakTotal = 0;
  private readonly bondTotals: BondTotals = { intact: 0, forceMagnitude: 0, strainEnergy: 0, dashpotWork: 0, released: 0 };
  /** Discs taken out of the run (guards.outside "remove"), in order: id, step and time of removal. */
  readonly removed: { id: number; step: number; time: number }[] = [];
  private initialEnergy: number | null = null;
  private lastLedger: EnergyLedger | null = null;
  lastContacts = 0;

  constructor(scene: Scene, options: SimulationOptions = {}) {
    this.scene = scene;
    const built = buildScene(scene);
    this.assemblies = built.assemblies;
    this.materialList = built.materials.map((m) => ({ ...m }));
    this.materialNames = built.materialNames;
    this.materials = new MaterialTable(this.materialList, scene.contactTypes.discDisc);
    this.wallMaterials = new MaterialTable(this.materialList, scene.contactTypes.discWall);
    this.discs = new DiscState(built.discs, this.materials.density, scene.massModel, scene.thickness);
    this.walls = new WallState(scene.walls, built.wallMaterial);
    const model = scene.contactModel;
    this.flags = {
      shear: model.tangential === 'coulomb',
      viscous: model.damping === 'viscous',
      pull: options.allowPull ?? false,
      overlapLimit: scene.guards.maxOverlap,
      hertz: model.normal === 'hertz',
      rolling: model.rolling === 'linear',
    };
    this.localDamping = model.localDamping;
    this.gravityX = scene.gravity[0];
    this.gravityY = scene.gravity[1];
    this.ledgerOn = options.ledger ?? scene.record.energy;
    this.domain = scene.guards.domain ?? null;
    this.removeOutside = this.domain !== null && scene.guards.outside === 'remove';
    this.guardLimits = { maxTravel: scene.guards.maxTravel, warnTravel: scene.guards.warnTravel, domain: this.domain, warnOpen: true };
    if (scene.periodic) this.makePeriodic(scene);
    // A labelled phase before t = 0: overlapping discs pushed apart (guards.initialOverlap "relax").
    this.relax = scene.guards.initialOverlap === 'relax' ? relaxOverlaps(this.discs, this.walls, scene.guards.relaxIterations) : null;
    if (this.relax && this.relax.after > 0) {
      this.warnings.push(`the relax phase stopped after ${this.relax.iterations} iterations with an overlap of ${this.relax.after.toPrecision(3)} of the smaller radius left (it began at ${this.relax.before.toPrecision(3)}); raise guards.relaxIterations`);
    }
    this.bonds = makeBonds(scene, this.discs, this.walls, this.materialNames);
    this.growth = built.growth;
    this.growthEnd = built.growth.reduce((e, g) => Math.max(e, g.steps), 0);
    this.finalRadius = Float64Array.from(this.discs.radius);
    for (const g of built.growth) this.finalRadius.set(g.to, g.first);
    this.neighbors = new NeighborSearch(this.discs, this.walls, scene.neighbor.skin, this.flags.shear, this.flags.hertz, this.flags.rolling, this.bonds, this.finalRadius, this.materials.hasBurgers || this.wallMaterials.hasBurgers);
    if (this.growthEnd > 0) this.neighbors.trackGrowth(true);
    this.linearKernel = !options.generalKernel && linearKernelApplies(this.flags, this.neighbors.discPairs, this.discs.periodX > 0 || this.discs.periodY > 0);
    this.critical = new CriticalStep(this.discs, this.walls, this.materials, this.flags, this.wallMaterials);
    const n = this.discs.count;
    this.oldVelX = new Float64Array(n);
    this.oldVelY = new Float64Array(n);
    this.oldAngVel = new Float64Array(n);
    this.drivenIds = drivenOf(this.discs.motion);
    this.initialMotion = Uint8Array.from(this.discs.motion);

    this.neighbors.rebuild();
    this.markInitialContacts();
    this.initialOverlaps = this.findInitialOverlaps();
    if (scene.guards.initialOverlap === 'error' && this.initialOverlaps.count > 0) {
      throw SceneError.at('particles', `${describeOverlaps(this.initialOverlaps)}; set guards.initialOverlap to "allow" to run anyway`);
    }
    // Warned only when one is deeper than a contact's ordinary deformation: a saved, settled assembly has thousands
    // of shallow ones (docs/model-decisions.md "Guards").
    // "settled": the scene says they are a settled assembly's contacts, however deep (a saved state).
    const deepest = this.initialOverlaps.deepest[0]?.fraction ?? 0;
    if (deepest > SHALLOW_OVERLAP && scene.guards.initialOverlap !== 'settled') this.warnings.push(describeOverlaps(this.initialOverlaps));
    // A bonded pair is not a contact (the geometric marking above saw it as one).
    if (this.bonds !== null && this.bonds.hasContactBonds) markContactBonds(this.neighbors.discPairs, this.bonds);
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
    // docs/scene-format.md "Physical bounds": a step float64 can take (m / K may underflow to 0)
    if (!(this.dt >= MIN_TIME_STEP && this.dt < Infinity)) throw SceneError.at('timeStep', `the time step would be ${this.dt} s (dt_crit ${this.dtCritical} s): at least ${MIN_TIME_STEP} s and finite; the masses are too small for the stiffnesses (change the units)`);
  }

  /**
   * The guards between the force pass and the first write of the step: throws a SimulationError, with the
   * state of this step's start kept, on a non-finite force, a too-deep overlap, a too-long step or a disc outside
   * the domain; records a warning (once) for a step longer than guards.warnTravel of a radius.
   */
  private checkGuards(): void {
    const t = this.contactTotals;
    const g = this.scene.guards;
    const report = this.preflightReport;
    preflight(this.discs, this.gravityX, this.gravityY, this.dt, g.maxTravel, g.warnTravel, this.domain, report);
    if (report.nonFiniteDisc < 0 && t.overlapDisc < 0 && report.travelDisc < 0 && report.domainDisc < 0 && (report.warnDisc < 0 || this.warnedTravel)) return;
    // Messages are built only when a guard speaks (formatting numbers every step would cost 40 % at 1,000 discs).
    const at = `step ${this.stepIndex} (t = ${this.time.toPrecision(6)} s)`;
    const stepAdvice = `dt = ${this.dt.toExponential(3)} s, critical ${this.dtCritical.toExponential(3)} s (physics.md eq. 65)`;
    if (report.nonFiniteDisc >= 0) {
      throw new SimulationError('non-finite', this.stepIndex, report.nonFiniteDisc,
        `${at}: the force, velocity or position of disc ${report.nonFiniteDisc} is not finite; the run stopped and the state of this step is kept.`);
    }
    if (t.overlapDisc >= 0) {
      const i = t.overlapDisc, j = t.overlapPartner;
      const partner = j >= 0 ? `disc ${j}` : `wall ${-1 - j}`;
      const r = j >= 0 ? Math.min(this.discs.radius[i], this.discs.radius[j]) : this.discs.radius[i];
      throw new SimulationError('overlap', this.stepIndex, i,
        `${at}: disc ${i} and ${partner} overlap by ${(t.overlapDepth / r).toFixed(3)} of the smaller radius (guards.maxOverlap = ${g.maxOverlap}). ` +
        `The contacts are too soft for these speeds, or the motion is unstable: ${stepAdvice}. Lower timeStep.fraction, stiffen the materials or slow the discs.`, j);
    }
    if (report.travelDisc >= 0) {
      throw new SimulationError('travel', this.stepIndex, report.travelDisc,
        `${at}: disc ${report.travelDisc} would move ${report.travel.toFixed(3)} of its radius in one step (guards.maxTravel = ${g.maxTravel}), ` +
        `enough to pass through a wall or another disc: ${stepAdvice}. Lower the time step or the speeds.`);
    }
    if (report.domainDisc >= 0) {
      const d = this.discs;
      const i = report.domainDisc;
      throw new SimulationError('domain', this.stepIndex, i,
        `${at}: disc ${i} left the domain [${g.domain!.join(', ')}] at (${d.posX[i]}, ${d.posY[i]}) m.`);
    }
    if (report.warnDisc >= 0 && !this.warnedTravel) {
      this.warnedTravel = true;
      this.warnings.push(`${at}: disc ${report.warnDisc} moves ${report.warnTravel.toFixed(3)} of its radius in one step (more than guards.warnTravel = ${g.warnTravel}): contacts are poorly resolved; ${stepAdvice}.`);
    }
  }

  /** Overlaps at t = 0 deeper than 1e-9 of the smaller radius (round-off of a packing is not an overlap). */
  private findInitialOverlaps(): InitialOverlaps {
    const { posX, posY, radius, count } = this.discs;
    const found: InitialOverlap[] = [];
    let total = 0;
    const dp = this.neighbors.discPairs;
    for (let i = 0; i < count; i++) {
      for (let k = dp.rowStart[i]; k < dp.rowStart[i + 1]; k++) {
        if (!dp.active[k]) continue;
        const j = dp.partner[k];
        const depth = radius[i] + radius[j] - Math.hypot(minimumImage(posX[j] - posX[i], this.discs.periodX), minimumImage(posY[j] - posY[i], this.discs.periodY));
        const fraction = depth / Math.min(radius[i], radius[j]);
        if (fraction > 1e-9) { total++; found.push({ disc: i, partner: j, fraction }); }
      }
    }
    const wp = this.neighbors.wallPairs;
    const w = this.walls;
    for (let i = 0; i < count; i++) {
      for (let k = wp.rowStart[i]; k < wp.rowStart[i + 1]; k++) {
        if (!wp.active[k]) continue;
        const q = wp.partner[k];
        const ax = w.startX[q], ay = w.startY[q], ex = w.endX[q] - ax, ey = w.endY[q] - ay;
        const u = w.closestParameter(q, posX[i], posY[i]);
        const fraction = (radius[i] - Math.hypot(ax + u * ex - posX[i], ay + u * ey - posY[i])) / radius[i];
        if (fraction > 1e-9) { total++; found.push({ disc: i, partner: -1 - q, fraction }); }
      }
    }
    found.sort((a, b) => b.fraction - a.fraction);
    return { count: total, deepest: found.slice(0, 20) };
  }

  /**
   * Takes every disc outside the domain out of the run, at the start of a step (positions at t): it is in no
   * contact from now on and never moves; its kinetic (at t - dt/2) and gravitational energy are booked as removed.
   */
  private removeDiscsOutside(): void {
    const d = this.discs;
    const [x0, y0, x1, y1] = this.domain!;
    let any = false;
    for (let i = 0; i < d.count; i++) {
      if (d.motion[i] === MOTION_REMOVED) continue;
      const x = d.posX[i], y = d.posY[i];
      if (x >= x0 && x <= x1 && y >= y0 && y <= y1) continue;
      // (the ledger starts when the radius expansion is over: nothing is booked before)
      if (d.motion[i] === MOTION_FREE_ID && this.ledgerOn && this.stepIndex >= this.growthEnd) {
        const v2 = d.velX[i] * d.velX[i] + d.velY[i] * d.velY[i];
        this.removedEnergy += 0.5 * d.mass[i] * v2 + 0.5 * d.inertia[i] * d.angVel[i] * d.angVel[i]
          - d.mass[i] * (this.gravityX * x + this.gravityY * y);
      }
      d.setMotion(i, MOTION_REMOVED);
      d.velX[i] = 0;
      d.velY[i] = 0;
      d.angVel[i] = 0;
      this.removed.push({ id: i, step: this.stepIndex, time: this.time });
      any = true;
    }
    if (any) {
      this.drivenIds = drivenOf(d.motion);
      this.neighbors.invalidate();
    }
  }

  /**
   * The radius expansion at the start of step n: R = r' + (r - r') n / N_e before N_e, exactly r from N_e on,
   * with mass and inertia from R.
   */
  private grow(): void {
    const n = this.stepIndex;
    const d = this.discs;
    for (const g of this.growth) {
      if (n > g.steps) continue;
      for (let k = 0; k < g.to.length; k++) {
        d.setRadius(g.first + k, n < g.steps ? g.from[k] + ((g.to[k] - g.from[k]) * n) / g.steps : g.to[k]);
      }
    }
    if (n === this.growthEnd) {
      // the growth since the last build is not covered by the plain half-skin rule: rebuild once, then stop tracking
      this.neighbors.invalidate();
      this.neighbors.trackGrowth(false);
    }
  }

  /**
   * Periodic boundaries (docs/model-decisions.md "Periodic boundaries"): every centre inside the period, and a
   * period of at least three contact ranges 2 R_max + skin.
   */
  private makePeriodic(scene: Scene): void {
    const d = this.discs;
    const [x0, x1] = scene.periodic!.x ?? [0, 0];
    const [y0, y1] = scene.periodic!.y ?? [0, 0];
    let rmax = 0;
    for (let i = 0; i < d.count; i++) rmax = Math.max(rmax, d.radius[i]); // no growth: grading groups are refused
    const need = 3 * (2 * rmax + scene.neighbor.skin);
    for (const [axis, L] of [['x', x1 - x0], ['y', y1 - y0]] as const) {
      if (L > 0 && L < need) throw SceneError.at(`periodic.${axis}`, `a period of ${L} m is shorter than three contact ranges 3 (2 R_max + skin) = ${need} m`);
    }
    for (let i = 0; i < d.count; i++) {
      const outX = x1 > x0 && !(d.posX[i] >= x0 && d.posX[i] < x1);
      const outY = y1 > y0 && !(d.posY[i] >= y0 && d.posY[i] < y1);
      if (outX || outY) throw SceneError.at('particles', `disc ${i} at (${d.posX[i]}, ${d.posY[i]}) m is outside the period [${scene.periodic!.x ?? '-'}] x [${scene.periodic!.y ?? '-'}]`);
    }
    d.setPeriodic(x0, x1 - x0, y0, y1 - y0);
  }

  /** Contacts of the initial positions (geometry only), for the first dt_crit. */
  private markInitialContacts(): void {
    // The geometric test only (the force pass would book forces); the overlaps too where the Hertz law's
    // critical time step needs them.
    const { posX, posY, radius, count } = this.discs;
    const dp = this.neighbors.discPairs;
    const keep = dp.keepOverlap;
    for (let i = 0; i < count; i++) {
      for (let k = dp.rowStart[i]; k < dp.rowStart[i + 1]; k++) {
        const j = dp.partner[k];
        const dx = minimumImage(posX[j] - posX[i], this.discs.periodX), dy = minimumImage(posY[j] - posY[i], this.discs.periodY), s = radius[i] + radius[j];
        const d2 = dx * dx + dy * dy;
        dp.active[k] = d2 <= s * s ? 1 : 0;
        if (keep) dp.overlap[k] = dp.active[k] ? s - Math.sqrt(d2) : 0;
      }
    }
    const wp = this.neighbors.wallPairs;
    const w = this.walls;
    for (let i = 0; i < count; i++) {
      for (let k = wp.rowStart[i]; k < wp.rowStart[i + 1]; k++) {
        const q = wp.partner[k];
        const ax = w.startX[q], ay = w.startY[q], ex = w.endX[q] - ax, ey = w.endY[q] - ay;
        const u = w.closestParameter(q, posX[i], posY[i]);
        const dx = ax + u * ex - posX[i], dy = ay + u * ey - posY[i];
        const d2 = dx * dx + dy * dy;
        wp.active[k] = d2 <= radius[i] * radius[i] ? 1 : 0;
        if (wp.keepOverlap) wp.overlap[k] = wp.active[k] ? radius[i] - Math.sqrt(d2) : 0;
      }
    }
  }

  private estimateCritical(): number {
    return this.critical.estimate(this.discs, this.neighbors.discPairs, this.neighbors.wallPairs, this.walls, this.bonds);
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
    // The ledger starts when the radius expansion is over (docs/model-decisions.md "Graded assemblies").
    const ledger = this.ledgerOn && this.stepIndex >= this.growthEnd;
    const wantRatio = sampleNow || stopRatio > 0;
    const keepOld = request !== null && (sampleNow || stopRatio > 0);

    // 0. Discs outside the domain leave the run (guards.outside "remove"); growing discs take this step's radius.
    if (this.removeOutside) this.removeDiscsOutside();
    if (this.stepIndex <= this.growthEnd && this.growthEnd > 0) this.grow();
    if (discs.periodX > 0 || discs.periodY > 0) discs.wrap();

    // 1. Candidates.
    this.neighbors.update();

    // 2. Contact forces at t.
    if (discs.hasLoads) {
      discs.forceX.set(discs.loadX);
      discs.forceY.set(discs.loadY);
    } else {
      discs.forceX.fill(0);
      discs.forceY.fill(0);
    }
    discs.torque.fill(0);
    walls.forceX.fill(0);
    walls.forceY.fill(0);
    walls.moment.fill(0);
    const totals = this.contactTotals;
    resetTotals(totals);
    // Bonds first: a bond that breaks at this step hands its pair to the contact loop as an ordinary contact.
    const bondTotals = this.bondTotals;
    resetBondTotals(bondTotals);
    if (this.bonds !== null) {
      bondForces(discs, this.bonds, this.neighbors.discPairs, this.materials, this.flags, dt, ledger, this.stepIndex, this.time, bondTotals);
    }
    // The linear kernel once the radii are final (growing discs change their masses and radii every step).
    if (this.linearKernel && (this.growthEnd === 0 || this.stepIndex > this.growthEnd)) {
      const constants = this.pairConstants;
      const build = this.neighbors.stats.builds;
      if (constants.build !== build) constants.fill(discs, this.neighbors.discPairs, this.materials, this.flags.overlapLimit, build);
      if (ledger || wantRatio) discDiscLinearLedger(discs, this.neighbors.discPairs, constants, dt, ledger, wantRatio, totals);
      else discDiscLinear(discs, this.neighbors.discPairs, constants, dt, totals);
    } else {
      this.pairConstants.build = -1;
      discDiscForces(discs, this.neighbors.discPairs, this.materials, this.flags, dt, ledger, totals);
    }
    if (walls.count > 0) discWallForces(discs, walls, this.neighbors.wallPairs, this.wallMaterials, this.flags, dt, ledger, totals);
    this.lastContacts = totals.contacts;
    const motion = this.motionTotals;
    // The guards and stages 3-4 in one pass over the discs when no contact broke the overlap guard: it stops at
    // a disc the guards could report, and then the velocities are restored and the step goes the long way, the
    // guards' pass (which stops the run or warns), then the velocities' (see integrateVelocities).
    // The velocities at t - dt/2 are kept for the fused pass to restore, and for a sample's mean velocity at t.
    let integrated = false;
    const fused = totals.overlapDisc < 0;
    if (fused || keepOld) {
      this.oldVelX.set(discs.velX);
      this.oldVelY.set(discs.velY);
      this.oldAngVel.set(discs.angVel);
    }
    if (fused) {
      const limits = this.guardLimits;
      limits.warnOpen = !this.warnedTravel;
      resetMotionTotals(motion);
      integrated = integrateVelocities(discs, this.gravityX, this.gravityY, this.localDamping, dt, ledger, wantRatio, motion, limits);
      if (!integrated) {
        discs.velX.set(this.oldVelX);
        discs.velY.set(this.oldVelY);
        discs.angVel.set(this.oldAngVel);
      }
    }
    if (!integrated) this.checkGuards();
    // Servo walls take this step's velocity from the stress the discs put on them (it moves them at stage 6).
    if (walls.hasServo) walls.updateServo(this.scene.thickness);

    // 3-4. Local damping and velocities to t + dt/2 (unless done above).
    if (!integrated) {
      resetMotionTotals(motion);
      integrateVelocities(discs, this.gravityX, this.gravityY, this.localDamping, dt, ledger, wantRatio, motion);
    }
    let boundary = motion.drivenWork + motion.loadWork;
    if (ledger && walls.moving) {
      for (let k = 0; k < walls.count; k++) {
        boundary -= (walls.forceX[k] * walls.velX[k] + walls.forceY[k] * walls.velY[k] + walls.spin[k] * walls.moment[k]) * dt;
      }
    }
    if (wantRatio) {
      // Undefined (null) without contacts, free discs or any contact force: never NaN or Infinity.
      const carriers = totals.contacts + bondTotals.intact;
      const carried = totals.forceMagnitude + bondTotals.forceMagnitude;
      this.ratio = carriers > 0 && discs.freeCount > 0 && carried > 0
        ? motion.unbalanced / discs.freeCount / (carried / carriers)
        : null;
    }

    // 5. Ledger at t (work of steps before this one), then book this step's work.
    let result: Sample | null = null;
    if (this.ledgerOn && !ledger) {
      this.lastLedger = { kinetic: 0, gravitational: 0, strain: 0, dashpot: 0, slip: 0, localDamping: 0, boundaryWork: 0, removed: 0, bondBreak: 0, residual: 0 };
    }
    if (ledger) {
      const strain = totals.strainEnergy + bondTotals.strainEnergy;
      // This step's breaks are booked in its own ledger: its strain no longer holds the broken bonds.
      this.bondBreakTotal += bondTotals.released;
      const stored = motion.kinetic + motion.gravitational + strain;
      if (this.initialEnergy === null) this.initialEnergy = stored;
      this.lastLedger = {
        kinetic: motion.kinetic,
        gravitational: motion.gravitational,
        strain,
        dashpot: this.dashpotTotal,
        slip: this.slipTotal,
        localDamping: this.localTotal,
        boundaryWork: this.boundaryTotal,
        removed: this.removedEnergy,
        bondBreak: this.bondBreakTotal,
        residual: stored - this.initialEnergy - this.boundaryTotal + this.dashpotTotal + this.slipTotal + this.localTotal + this.removedEnergy + this.bondBreakTotal,
      };
      this.dashpotTotal += totals.dashpotWork + bondTotals.dashpotWork;
      this.slipTotal += totals.slipWork;
      this.localTotal += motion.localDampingWork;
      this.boundaryTotal += boundary;
    }
    const settled = stopRatio > 0 && this.ratio !== null && this.ratio < stopRatio && this.stepIndex >= this.growthEnd;
    if (request && (sampleNow || settled)) result = this.takeSample(request);

    // 6. Positions to t + dt, walls to their geometry at t + dt.
    integratePositions(discs, dt);
    this.time += dt;
    this.stepIndex++;
    if (walls.moving) walls.moveTo(this.time, dt);

    // 7. Next time step from this step's contacts.
    const ts = this.scene.timeStep;
    if (ts.mode === 'auto' && this.stepIndex % ts.every === 0) {
      this.dtCritical = this.estimateCritical();
      // no free disc left (all removed): dt_crit is infinite, the step keeps its dt (docs/model-decisions.md)
      if (this.dtCritical < Infinity) this.dt = this.fraction * this.dtCritical;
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
    const table = new MaterialTable(next, this.scene.contactTypes.discDisc);
    const wallTable = new MaterialTable(next, this.scene.contactTypes.discWall);
    const critical = new CriticalStep(this.discs, this.walls, table, this.flags, wallTable);
    const dtCritical = critical.estimate(this.discs, this.neighbors.discPairs, this.neighbors.wallPairs, this.walls, this.bonds);
    if (this.scene.timeStep.mode === 'fixed' && this.dt > dtCritical) {
      throw SceneError.at('materials', `with these stiffnesses the critical time step is ${dtCritical} s, below the scene's fixed dt ${this.dt} s`);
    }
    this.materialList = next;
    this.materials = table;
    this.pairConstants.build = -1;
    this.wallMaterials = wallTable;
    this.critical = critical;
    this.dtCritical = dtCritical;
    if (change.gravity) { this.gravityX = change.gravity[0]; this.gravityY = change.gravity[1]; }
    if (change.localDamping !== undefined) this.localDamping = change.localDamping;
    if (change.fraction !== undefined) this.fraction = change.fraction;
    if (this.scene.timeStep.mode === 'auto') this.dt = this.fraction * dtCritical;
  }

  /** The current parameters (what setParameters changes); `rolling` says whether rollingFriction is in use. */
  parameters(): { materials: Record<string, Material>; gravity: [number, number]; localDamping: number; fraction: number | null; rolling: boolean } {
    return {
      rolling: this.flags.rolling,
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
    if (d.motion[i] === MOTION_REMOVED) throw new RangeError(`disc ${i} has left the run`);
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
    this.drivenIds = drivenOf(d.motion);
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
      ...(this.bonds !== null ? { bonds: this.bondTotals.intact } : {}),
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
    if (this.scene.measure.length > 0) s.measurements = measureCircles(this);
    if (request.walls) {
      const w = this.walls;
      s.wallForces = Array.from({ length: w.count }, (_, k) => [w.forceX[k], w.forceY[k]] as [number, number]);
      s.drivenForces = Array.from(this.drivenIds, (i) => [d.forceX[i], d.forceY[i], d.torque[i]] as [number, number, number]);
    }
    return s;
  }
}
