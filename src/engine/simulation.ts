/**
 * A running scene: the state, and one step as its named stages (docs/model-decisions.md "One step";
 * docs/implementation-notes.md "The step"): updateCandidates -> contactForces (bonds first, then the contact
 * loops) -> guards and integrate (local damping, velocities to t + dt/2) -> bookLedger (the ledger and the
 * ratio at t, a sample) -> move (positions, walls) -> nextTimeStep. Pure engine: no DOM, no timers, no clock;
 * runs unchanged in the worker, in vitest and in the Node CLI.
 */
import { buildScene, type Growth } from '../scenes/build.ts';
import { SceneError } from '../scenes/errors.ts';
import { MOTION_FREE } from '../scenes/motion.ts';
import { MIN_TIME_STEP } from '../scenes/bounds.ts';
import type { AssemblyReport } from '../scenes/grading.ts';
import type { Material, Scene } from '../scenes/schema.ts';
import { modelScene, scaleGravity, scaleMaterial, scalingOf, type Scaling } from '../scenes/scaling.ts';
import { contactLayout } from '../laws/registry.ts';
import { NeighborSearch, type PairList } from './contacts.ts';
import { DiscState } from './discs.ts';
import { discDiscGeneral, discWallGeneral, specialisedKernel, type SpecialisedKernel } from './forces.ts';
import { modelFlags, PairConstants, resetTotals, type ContactTotals, type ModelFlags } from './contact-model.ts';
import { integrateVelocities, integratePositions, integratePositionsMoved, type MotionTotals, resetMotionTotals } from './integrate.ts';
import { findInitialOverlaps, guardsSpeak, guardVerdict, initialOverlapWarning, markInitialContacts, preflight, type GuardLimits, type InitialOverlaps, type PreflightReport } from './guards.ts';
import { addWallWork, bookWork, emptyLedger, LedgerTotals, takeLedger, unbalancedRatio, type EnergyLedger } from './ledger.ts';
import { MaterialTable } from './materials.ts';
import { CriticalStep, firstTimeStep } from './timestep.ts';
import { WallState } from './walls.ts';
import { BondState, bondForces, markContactBonds, resetBondTotals, type BondTotals } from './bonds.ts';
import { makeBonds } from './bond-make.ts';
import { relaxOverlaps, type RelaxReport } from './relax.ts';
import { driveDisc, drivenOf, growRadii, makePeriodic, placeRefusal, removeOutside, type PlaceRefusal } from './bodies.ts';
import { planParameterChange, type ParameterChange } from './parameters.ts';
import { inertialNumber } from './inertial-number.ts';
import { takeSample, type Sample, type SampleRequest } from './sample.ts';
import { ClumpState } from './clumps.ts';
import { HEAP, SHARED } from './memory.ts';
import { TeamStepper, type TeamStepInput, type ThreadTeam } from './team.ts';
import { BASE_HELD, BASE_LOADS, BASE_ZERO } from './gather.ts';

export type { EnergyLedger } from './ledger.ts';
export type { Sample, SampleRequest } from './sample.ts';
export type { ParameterChange } from './parameters.ts';
export { SHALLOW_OVERLAP, type InitialOverlap, type InitialOverlaps } from './guards.ts';

export interface SimulationOptions {
  /** Keep the energy ledger (costs a few flops per contact). Default: the scene's record.energy. */
  ledger?: boolean;
  /** Tests only: unbonded contacts may pull (the unclipped spring-dashpot). */
  allowPull?: boolean;
  /** Tests only: the general contact loop even where a specialised one applies (they must agree bit for bit). */
  generalKernel?: boolean;
  /**
   * A team of threads (src/engine/team.ts) for the steps that can run in parallel: the arrays are then allocated
   * in shared memory. The results are the same bits with any team or none (docs/implementation-notes.md "Threads").
   */
  team?: ThreadTeam;
  /** The arrays in shared memory without a team yet (a team can then be given later: `useTeam`). */
  shared?: boolean;
}

export class Simulation {
  /** The scene as the user wrote it (its `scaling` not applied: the engine computes with `modelScene(scene)`). */
  readonly scene: Scene;
  /** The scene's mass scaling and stiffness softening (1 and 1 when it has none). */
  readonly scaling: Scaling;
  /** The inertial number of a strain-controlled test at t = 0, null where undefined (src/engine/inertial-number.ts). */
  readonly inertialNumber: number | null;
  readonly discs: DiscState;
  readonly walls: WallState;
  materials: MaterialTable;
  /** The pair tables of disc-wall contacts (the materials' values, or contactTypes.discWall's). */
  wallMaterials: MaterialTable;
  readonly neighbors: NeighborSearch;
  /** The scene's bonds (null without any; none until their stage with a staged `bonds: "make"`). */
  bonds: BondState | null;
  /** The scene's clumps (null without any): rigid bodies whose members are discs (docs/model-decisions.md "Clumps"). */
  readonly clumps: ClumpState | null;
  readonly flags: ModelFlags;
  gravityX: number;
  gravityY: number;
  localDamping: number;
  readonly ledgerOn: boolean;
  readonly warnings: string[] = [];
  /** What each grading group achieved (docs/model-decisions.md "Graded assemblies"). */
  readonly assemblies: AssemblyReport[];
  /** The true radii: those the discs have once the radius expansion is over. */
  readonly finalRadius: Float64Array;
  /** The step from which every disc has its true radius (0 without a radius expansion). */
  readonly growthEnd: number;
  /** The relax phase's report (guards.initialOverlap "relax"), else null. */
  readonly relax: RelaxReport | null;
  /** Overlaps at t = 0, listed on load (guards.initialOverlap: "error" refuses the scene instead). */
  readonly initialOverlaps: InitialOverlaps;
  drivenIds: Int32Array;
  /** Discs taken out of the run (guards.outside "remove"), in order: id, step and time of removal. */
  readonly removed: { id: number; step: number; time: number }[] = [];
  time = 0;
  stepIndex = 0;
  dt: number;
  dtCritical: number;
  /** The mean unbalanced force ratio of the last step that computed it; null when undefined (no contacts). */
  ratio: number | null = null;
  lastContacts = 0;

  /** The generated loops of the scene's combination of laws (fixed for the run); null: the general loop. */
  private readonly specialised: SpecialisedKernel | null;
  /** Their per-slot constants (stale after a rebuild, a change of materials and while radii grow). */
  private readonly pairConstants: PairConstants;
  /** The thread team's binding to this run's arrays, or null (one thread). */
  private stepper: TeamStepper | null;
  /** The half-skin test of the last step's position pass (serial or the team's) for the next candidate update, or
   *  null (not tested: a clump, a periodic wrap or growing radii move discs after it). */
  private discsMoved: boolean | null = null;
  /** The team's per-step inputs, filled in place (the step allocates nothing). */
  private readonly teamInput: TeamStepInput = { dt: 0, gx: 0, gy: 0, alpha: 0, maxTravel: 0, warnTravel: 0, warnOpen: true, domain: null, base: 0, kernel: null, estimate: false };
  private readonly growth: Growth[];
  private critical: CriticalStep;
  private materialList: Material[];
  private readonly materialNames: string[];
  private fraction: number;
  private readonly initialMotion: Uint8Array;
  private readonly contactTotals: ContactTotals = { contacts: 0, forceMagnitude: 0, dashpotWork: 0, slipWork: 0, strainEnergy: 0, overlapDisc: -1, overlapPartner: -1, overlapDepth: 0 };
  private readonly bondTotals: BondTotals = { intact: 0, forceMagnitude: 0, strainEnergy: 0, dashpotWork: 0, released: 0 };
  private readonly motionTotals: MotionTotals = { kinetic: 0, gravitational: 0, localDampingWork: 0, drivenWork: 0, loadWork: 0, unbalanced: 0 };
  private readonly preflightReport: PreflightReport = { nonFiniteDisc: -1, travelDisc: -1, travel: 0, domainDisc: -1, warnDisc: -1, warnTravel: 0 };
  private readonly guardLimits: GuardLimits;
  private warnedTravel = false;
  /** The velocities at t - dt/2, for the fused guard pass to restore and for a sample's mean velocity at t. */
  private readonly old: { x: Float64Array; y: Float64Array; spin: Float64Array };
  private readonly ledgerTotals = new LedgerTotals();
  private lastLedger: EnergyLedger | null = null;
  /** The strain energy of the last ledger when a disc was placed by hand since (place), else null. */
  private placedStrain: number | null = null;

  constructor(scene: Scene, options: SimulationOptions = {}) {
    this.scene = scene;
    this.scaling = scalingOf(scene);
    // `scaling` applied once, here, to the numbers read from the scene (src/scenes/scaling.ts): the step never sees it
    const model = modelScene(scene);
    const built = buildScene(model);
    const alloc = options.team || options.shared ? SHARED : HEAP;
    this.pairConstants = new PairConstants(alloc);
    this.assemblies = built.assemblies;
    this.materialList = built.materials.map((m) => ({ ...m }));
    this.materialNames = built.materialNames;
    this.materials = new MaterialTable(this.materialList, model.contactTypes.discDisc);
    this.wallMaterials = new MaterialTable(this.materialList, model.contactTypes.discWall);
    this.discs = new DiscState(built.discs, this.materials.density, scene.massModel, scene.thickness, alloc);
    this.clumps = built.clumps === null ? null : new ClumpState(built.clumps, this.discs, this.materials.density, scene.thickness);
    this.walls = new WallState(scene.walls, built.wallMaterial, alloc);
    this.flags = modelFlags(scene, options.allowPull ?? false, this.materials.hasBurgers || this.wallMaterials.hasBurgers);
    this.localDamping = scene.contactModel.localDamping;
    this.gravityX = model.gravity[0];
    this.gravityY = model.gravity[1];
    this.ledgerOn = options.ledger ?? scene.record.energy;
    this.guardLimits = { maxTravel: scene.guards.maxTravel, warnTravel: scene.guards.warnTravel, domain: scene.guards.domain ?? null, warnOpen: true };
    if (scene.periodic) makePeriodic(this.discs, scene);
    // A labelled phase before t = 0: overlapping discs pushed apart (guards.initialOverlap "relax").
    this.relax = scene.guards.initialOverlap === 'relax' ? relaxOverlaps(this.discs, this.walls, scene.guards.relaxIterations) : null;
    if (this.relax && this.relax.after > 0) {
      this.warnings.push(`the relax phase stopped after ${this.relax.iterations} iterations with an overlap of ${this.relax.after.toPrecision(3)} of the smaller radius left (it began at ${this.relax.before.toPrecision(3)}); raise guards.relaxIterations`);
    }
    if (scene.stages) checkStageLoads(scene.stages, this.discs);
    // A staged run may make the bonds later (docs/model-decisions.md "Staged runs"): none until then.
    const deferred = scene.stages?.some((s) => s.bonds === 'make') ?? false;
    this.bonds = deferred ? new BondState([], this.discs.count, scene.thickness) : makeBonds(model, this.discs, this.walls, this.materialNames);
    this.growth = built.growth;
    this.growthEnd = built.growth.reduce((e, g) => Math.max(e, g.steps), 0);
    this.finalRadius = Float64Array.from(this.discs.radius);
    for (const g of built.growth) this.finalRadius.set(g.to, g.first);
    const layout = contactLayout(this.flags);
    const contactBonds = deferred ? scene.bonds.some((b) => b.kind === 'contact') : this.bonds !== null && this.bonds.hasContactBonds;
    const markBonded = contactBonds ? (pairs: PairList) => { if (this.bonds !== null) markContactBonds(pairs, this.bonds); } : null;
    this.neighbors = new NeighborSearch(this.discs, this.walls, scene.neighbor.skin, layout, markBonded, this.finalRadius);
    if (this.clumps !== null) this.neighbors.clumpOf = this.clumps.clump;
    if (this.growthEnd > 0) this.neighbors.trackGrowth(true);
    this.specialised = options.generalKernel ? null : specialisedKernel(this.flags, this.neighbors.discPairs, this.discs.periodX > 0 || this.discs.periodY > 0);
    this.inertialNumber = inertialNumber(this.discs, this.finalRadius, this.materials.density, this.walls);
    this.critical = new CriticalStep(this.discs, this.walls, this.materials, this.flags, this.wallMaterials);
    const n = this.discs.count;
    this.old = { x: alloc.f64(n), y: alloc.f64(n), spin: alloc.f64(n) };
    this.stepper = null;
    if (options.team) this.useTeam(options.team);
    this.drivenIds = drivenOf(this.discs.motion);
    this.initialMotion = Uint8Array.from(this.discs.motion);

    this.neighbors.rebuild();
    markInitialContacts(this.discs, this.walls, this.neighbors);
    this.initialOverlaps = findInitialOverlaps(this.discs, this.walls, this.neighbors);
    const warning = initialOverlapWarning(this.initialOverlaps, scene.guards.initialOverlap);
    if (warning !== null) this.warnings.push(warning);
    // A bonded pair is not a contact (the geometric marking above saw it as one).
    if (this.bonds !== null && this.bonds.hasContactBonds) markContactBonds(this.neighbors.discPairs, this.bonds);
    this.dtCritical = this.estimateCritical();
    this.fraction = scene.timeStep.mode === 'auto' ? scene.timeStep.fraction : 1;
    this.dt = firstTimeStep(scene.timeStep, this.dtCritical, this.warnings);
    // docs/scene-format.md "Physical bounds": a step float64 can take (m / K may underflow to 0)
    if (!(this.dt >= MIN_TIME_STEP && this.dt < Infinity)) throw SceneError.at('timeStep', `the time step would be ${this.dt} s (dt_crit ${this.dtCritical} s): at least ${MIN_TIME_STEP} s and finite; the masses are too small for the stiffnesses (change the units)`);
  }

  /**
   * Advances one step. With a `request`, returns the state at the step's start time t (positions at t,
   * velocities at t as the mean of the two half steps) when `sampleNow`, or when `stopRatio` > 0 and the step's
   * unbalanced force ratio falls below it (the step an equilibrium run stops at), or when `endsHere` (a staged
   * run's end test, src/engine/stages.ts: asked at t, after the ledger and before the move, with the ratio
   * computed at every step) says the step ends its stage; otherwise null.
   */
  step(request: SampleRequest | null = null, sampleNow = request !== null, stopRatio = 0, endsHere: (() => boolean) | null = null): Sample | null {
    // The ledger starts when the radius expansion is over (docs/model-decisions.md "Graded assemblies").
    const ledger = this.ledgerOn && this.stepIndex >= this.growthEnd;
    const wantRatio = sampleNow || stopRatio > 0 || endsHere !== null;
    if (this.stepper !== null && !ledger && !wantRatio && this.clumps === null && (this.growthEnd === 0 || this.stepIndex > this.growthEnd)) {
      this.teamStep();
      return null;
    }
    this.updateCandidates();
    this.contactForces(ledger, wantRatio);
    this.integrate(ledger, wantRatio, request !== null && wantRatio);
    this.bookLedger(ledger, wantRatio);
    const settled = stopRatio > 0 && this.ratio !== null && this.ratio < stopRatio && this.stepIndex >= this.growthEnd;
    const ends = endsHere !== null && endsHere();
    const result = request && (sampleNow || settled || ends) ? takeSample(this, request, this.old, this.contactTotals.contacts, this.bondTotals.intact) : null;
    this.move();
    this.nextTimeStep();
    return result;
  }

  /** Discs outside the domain leave the run; growing discs take this step's radius; the candidate list. */
  private updateCandidates(): void {
    const d = this.discs;
    if (this.guardLimits.domain !== null && this.scene.guards.outside === 'remove') {
      const book = this.ledgerOn && this.stepIndex >= this.growthEnd;
      const out = removeOutside(d, this.guardLimits.domain, this.gravityX, this.gravityY, book, this.stepIndex, this.time, this.removed, this.ledgerTotals.removed);
      this.ledgerTotals.removed = out.energy;
      if (out.changed) this.motionChanged();
    }
    if (this.stepIndex <= this.growthEnd && this.growthEnd > 0) {
      growRadii(d, this.growth, this.stepIndex);
      // the growth since the last build is not covered by the plain half-skin rule: rebuild once, then stop tracking
      if (this.stepIndex === this.growthEnd) { this.neighbors.invalidate(); this.neighbors.trackGrowth(false); }
    }
    if (d.periodX > 0 || d.periodY > 0) d.wrap();
    this.neighbors.update(this.discsMoved);
    this.discsMoved = null;
  }

  /**
   * A step on the thread team (src/engine/team.ts), the same stages with the same results as `step` without a
   * ledger or a sample: the candidate list and the bonds here, then contacts, forces, velocities and positions
   * by all threads; a guard that could speak takes the serial path from the velocities on, as in `integrate`.
   */
  private teamStep(): void {
    const { discs, walls, dt } = this;
    this.updateCandidates();
    const totals = this.contactTotals;
    resetTotals(totals);
    resetBondTotals(this.bondTotals);
    let base = discs.hasLoads ? BASE_LOADS : BASE_ZERO;
    if (this.bonds !== null) {
      if (discs.hasLoads) { discs.forceX.set(discs.loadX); discs.forceY.set(discs.loadY); }
      else { discs.forceX.fill(0); discs.forceY.fill(0); }
      discs.torque.fill(0);
      bondForces(discs, this.bonds, this.neighbors.discPairs, this.materials, this.flags, dt, false, this.stepIndex, this.time, this.bondTotals);
      base = BASE_HELD;
    }
    const kernel = this.specialised;
    if (kernel !== null) {
      const constants = this.pairConstants, build = this.neighbors.stats.builds;
      if (constants.build !== build) constants.fill(kernel, discs, this.neighbors.discPairs, this.materials, this.flags.overlapLimit, build);
    } else this.pairConstants.build = -1;
    const g = this.guardLimits;
    g.warnOpen = !this.warnedTravel;
    const ts = this.scene.timeStep;
    const estimate = ts.mode === 'auto' && (this.stepIndex + 1) % ts.every === 0 && this.critical.teamCanEstimate(this.bonds, this.clumps);
    const input = this.teamInput;
    input.dt = dt; input.gx = this.gravityX; input.gy = this.gravityY; input.alpha = this.localDamping;
    input.maxTravel = g.maxTravel; input.warnTravel = g.warnTravel; input.warnOpen = g.warnOpen; input.domain = g.domain;
    input.base = base; input.kernel = kernel; input.estimate = estimate;
    const r = this.stepper!.run(input, this.pairConstants, this.materials, this.wallMaterials, this.critical);
    totals.contacts = r.contacts;
    totals.overlapDisc = r.overlapDisc;
    totals.overlapPartner = r.overlapPartner;
    totals.overlapDepth = r.overlapDepth;
    this.lastContacts = r.contacts;
    const motion = this.motionTotals;
    resetMotionTotals(motion);
    if (!r.done) {
      // as `integrate`: the velocities and positions restored where a fused pass went through, the guards' own
      // pass, then the velocities
      this.stepper!.restore();
      this.guards();
    }
    if (walls.hasServo) walls.updateServo(this.scene.thickness);
    if (!r.done) {
      resetMotionTotals(motion);
      integrateVelocities(discs, this.gravityX, this.gravityY, this.localDamping, dt, false, false, motion);
      integratePositions(discs, dt);
    }
    this.bookLedger(false, false);
    this.time += dt;
    this.stepIndex++;
    if (walls.moving) walls.moveTo(this.time, dt);
    this.discsMoved = r.done && discs.periodX === 0 && discs.periodY === 0 && !this.neighbors.tracksGrowth ? r.moved : null;
    this.nextTimeStep(estimate ? r.least : null);
  }

  /** Bond forces, then contact forces at t (a bond that breaks at this step hands its pair to the contact loop). */
  private contactForces(ledger: boolean, wantRatio: boolean): void {
    const { discs, walls, dt } = this;
    if (discs.hasLoads) { discs.forceX.set(discs.loadX); discs.forceY.set(discs.loadY); }
    else { discs.forceX.fill(0); discs.forceY.fill(0); }
    discs.torque.fill(0);
    walls.forceX.fill(0);
    walls.forceY.fill(0);
    walls.moment.fill(0);
    const totals = this.contactTotals;
    resetTotals(totals);
    resetBondTotals(this.bondTotals);
    if (this.bonds !== null) bondForces(discs, this.bonds, this.neighbors.discPairs, this.materials, this.flags, dt, ledger, this.stepIndex, this.time, this.bondTotals);
    // A specialised loop once the radii are final (growing discs change their masses and radii every step).
    const kernel = this.specialised;
    const pairs = this.neighbors.discPairs;
    if (kernel !== null && (this.growthEnd === 0 || this.stepIndex > this.growthEnd)) {
      const constants = this.pairConstants, build = this.neighbors.stats.builds;
      if (constants.build !== build) constants.fill(kernel, discs, pairs, this.materials, this.flags.overlapLimit, build);
      if (ledger || wantRatio) kernel.stepLedger(discs, pairs, constants, dt, ledger, wantRatio, totals);
      else kernel.step(discs, pairs, constants, dt, totals);
    } else {
      this.pairConstants.build = -1;
      discDiscGeneral(discs, pairs, this.materials, this.flags, dt, ledger, totals);
    }
    if (walls.count > 0) discWallGeneral(discs, walls, this.neighbors.wallPairs, this.wallMaterials, this.flags, dt, ledger, totals);
    this.lastContacts = totals.contacts;
  }

  /**
   * Local damping and velocities to t + dt/2, with the guards in the same pass when no contact broke the overlap
   * guard: it stops at a disc the guards could report, and then the velocities are restored and the step goes the
   * long way, the guards' own pass (which stops the run or warns), then the velocities'. Servo walls take this
   * step's velocity from the stress the discs put on them (they move in `move`).
   */
  private integrate(ledger: boolean, wantRatio: boolean, keepOld: boolean): void {
    const { discs, dt, old, motionTotals: motion } = this;
    const fused = this.contactTotals.overlapDisc < 0;
    if (fused || keepOld) { old.x.set(discs.velX); old.y.set(discs.velY); old.spin.set(discs.angVel); }
    let done = false;
    if (fused) {
      this.guardLimits.warnOpen = !this.warnedTravel;
      resetMotionTotals(motion);
      done = integrateVelocities(discs, this.gravityX, this.gravityY, this.localDamping, dt, ledger, wantRatio, motion, this.guardLimits);
      if (!done) { discs.velX.set(old.x); discs.velY.set(old.y); discs.angVel.set(old.spin); }
    }
    if (!done) this.guards();
    if (this.walls.hasServo) this.walls.updateServo(this.scene.thickness);
    if (!done) {
      resetMotionTotals(motion);
      integrateVelocities(discs, this.gravityX, this.gravityY, this.localDamping, dt, ledger, wantRatio, motion);
    }
    if (this.clumps !== null) this.clumps.integrate(discs, this.gravityX, this.gravityY, this.localDamping, dt, ledger, wantRatio, motion);
  }

  /** The guards between the force pass and the first write of the step (src/engine/guards.ts). */
  private guards(): void {
    const g = this.scene.guards, report = this.preflightReport;
    preflight(this.discs, this.gravityX, this.gravityY, this.dt, g.maxTravel, g.warnTravel, this.guardLimits.domain, report);
    if (!guardsSpeak(report, this.contactTotals, !this.warnedTravel)) return;
    const warning = guardVerdict({ step: this.stepIndex, time: this.time, dt: this.dt, dtCritical: this.dtCritical, guards: g, discs: this.discs }, report, this.contactTotals, !this.warnedTravel);
    if (warning !== null) { this.warnedTravel = true; this.warnings.push(warning); }
  }

  /** The ratio and the ledger at t (the work of the steps before this one), then this step's work booked. */
  private bookLedger(ledger: boolean, wantRatio: boolean): void {
    const { discs, walls, contactTotals: totals, bondTotals: bonds, motionTotals: motion } = this;
    let boundary = motion.drivenWork + motion.loadWork;
    if (ledger && walls.moving) boundary = addWallWork(boundary, walls, this.dt);
    if (wantRatio) this.ratio = unbalancedRatio(motion.unbalanced, discs.freeCount + (this.clumps?.count ?? 0), totals.forceMagnitude + bonds.forceMagnitude, totals.contacts + bonds.intact);
    if (this.ledgerOn && !ledger) this.lastLedger = emptyLedger();
    if (!ledger) return;
    // This step's breaks are booked in its own ledger: its strain no longer holds the broken bonds.
    this.ledgerTotals.bondBreak += bonds.released;
    // A disc placed by hand since the last ledger (place): the strain its move changed is the hand's work.
    if (this.placedStrain !== null) {
      this.ledgerTotals.boundaryWork += totals.strainEnergy + bonds.strainEnergy - this.placedStrain;
      this.placedStrain = null;
    }
    this.lastLedger = takeLedger(this.ledgerTotals, motion.kinetic, motion.gravitational, totals.strainEnergy + bonds.strainEnergy);
    bookWork(this.ledgerTotals, { dashpot: totals.dashpotWork + bonds.dashpotWork, slip: totals.slipWork, localDamping: motion.localDampingWork, boundaryWork: boundary });
  }

  /** Positions to t + dt (with the half-skin test where it holds until the next update), walls at t + dt. */
  private move(): void {
    const d = this.discs, skin = this.neighbors.skin;
    if (this.clumps === null && d.periodX === 0 && d.periodY === 0 && !this.neighbors.tracksGrowth && skin > 0) {
      this.discsMoved = integratePositionsMoved(d, this.dt, this.neighbors.refX, this.neighbors.refY, (skin / 2) * (skin / 2));
    } else integratePositions(d, this.dt);
    if (this.clumps !== null) this.clumps.move(this.discs, this.dt);
    this.time += this.dt;
    this.stepIndex++;
    if (this.walls.moving) this.walls.moveTo(this.time, this.dt);
  }

  /** dt from this step's contacts, every timeStep.every steps (auto mode); `least`: the team computed its m/k. */
  private nextTimeStep(least: number | null = null): void {
    const ts = this.scene.timeStep;
    if (ts.mode === 'auto' && this.stepIndex % ts.every === 0) {
      this.dtCritical = least === null ? this.estimateCritical() : this.critical.fromLeast(least);
      // no free disc left (all removed): dt_crit is infinite, the step keeps its dt (docs/model-decisions.md)
      if (this.dtCritical < Infinity) this.dt = this.fraction * this.dtCritical;
    }
  }

  private estimateCritical(): number {
    return this.critical.estimate(this.discs, this.neighbors.discPairs, this.neighbors.wallPairs, this.walls, this.bonds, this.clumps);
  }

  /** A disc changed between free, driven and removed: the driven list and the candidates follow. */
  private motionChanged(): void {
    this.drivenIds = drivenOf(this.discs.motion);
    this.neighbors.invalidate();
  }

  /**
   * Changes parameters of the running scene between steps, keeping its state (the page's live controls); on a
   * bad value a SceneError names the field and nothing changes (src/engine/parameters.ts).
   */
  setParameters(change: ParameterChange): void {
    const { scene, materialList, materialNames, discs, walls, neighbors, bonds, clumps, flags, dt, scaling } = this;
    const plan = planParameterChange({ scene, materialList, materialNames, discs, walls, neighbors, bonds, clumps, flags, dt, scaling }, change);
    this.materialList = plan.materialList;
    this.materials = plan.table;
    this.pairConstants.build = -1;
    this.wallMaterials = plan.wallTable;
    this.critical = plan.critical;
    this.dtCritical = plan.dtCritical;
    if (change.gravity) [this.gravityX, this.gravityY] = scaleGravity(change.gravity, scaling);
    if (change.localDamping !== undefined) this.localDamping = change.localDamping;
    if (change.fraction !== undefined) this.fraction = change.fraction;
    if (this.scene.timeStep.mode === 'auto') this.dt = this.fraction * plan.dtCritical;
  }

  /**
   * Makes the scene's bonds now, at the present positions, as they are made at load (a stage's `bonds: "make"`,
   * docs/model-decisions.md "Staged runs"); then dt_crit is re-estimated with them (`reestimate`).
   */
  makeBondsNow(): void {
    this.bonds = makeBonds(modelScene(this.scene), this.discs, this.walls, this.materialNames); // the scaled numbers, as at load
    if (this.bonds !== null && this.bonds.hasContactBonds) markContactBonds(this.neighbors.discPairs, this.bonds);
  }

  /** dt_crit from the contacts of the last step (and the intact bonds); in auto mode dt = fraction dt_crit. */
  reestimate(): void {
    this.dtCritical = this.estimateCritical();
    if (this.scene.timeStep.mode === 'auto' && this.dtCritical < Infinity) this.dt = this.fraction * this.dtCritical;
  }

  /**
   * The current parameters (what setParameters changes), in the scene's own values (`scaling` undone);
   * `rolling` says whether rollingFriction is in use.
   */
  parameters(): { materials: Record<string, Material>; gravity: [number, number]; localDamping: number; fraction: number | null; rolling: boolean } {
    return {
      rolling: this.flags.rolling,
      materials: Object.fromEntries(this.materialNames.map((n, i) => [n, scaleMaterial(this.materialList[i], this.scaling, true)])),
      gravity: scaleGravity([this.gravityX, this.gravityY], this.scaling, true),
      localDamping: this.localDamping,
      fraction: this.scene.timeStep.mode === 'auto' ? this.fraction : null,
    };
  }

  /**
   * Drives disc i at a velocity (m/s) from now on (the page's mouse drag), or frees it again (`null`). A driven
   * disc moves as told, has infinite mass in its contacts, and the work it does is booked as boundary work.
   */
  drive(i: number, velocity: [number, number] | null): void {
    if (this.clumps !== null && this.clumps.clump[i] >= 0) return; // a clump's member moves with its clump
    if (driveDisc(this.discs, this.initialMotion, i, velocity)) this.motionChanged();
  }

  /**
   * Puts free disc i at rest at (x, y) between steps (the page's drag while paused and its arrow keys), where it
   * overlaps nothing by more than bodies.ts PLACE_OVERLAP (`placeRefusal`; the refusal is returned and nothing
   * changes). The hand's work is booked as
   * boundary work, like a drag while running: at once the disc's kinetic energy taken out and its change of
   * gravitational energy; the strain energy its contacts changed (those that open have their history zeroed by
   * the contact loop, as any contact that opens) at the next ledger, as the change of strain energy over that step
   * (docs/model-decisions.md "Energy ledger": which also holds that one step's own change, an O(dt) share).
   */
  place(i: number, x: number, y: number): PlaceRefusal | null {
    const d = this.discs;
    const refusal = this.placeRefusal(i, x, y);
    if (refusal !== null) return refusal;
    if (this.ledgerOn && this.lastLedger !== null) {
      const m = d.mass[i];
      const kinetic = 0.5 * m * (d.velX[i] * d.velX[i] + d.velY[i] * d.velY[i]) + 0.5 * d.inertia[i] * d.angVel[i] * d.angVel[i];
      const gravitational = -m * (this.gravityX * (x - d.posX[i]) + this.gravityY * (y - d.posY[i]));
      this.ledgerTotals.boundaryWork += gravitational - kinetic;
      if (this.placedStrain === null) this.placedStrain = this.lastLedger.strain;
    }
    d.posX[i] = x;
    d.posY[i] = y;
    d.velX[i] = 0;
    d.velY[i] = 0;
    d.angVel[i] = 0;
    this.neighbors.invalidate();
    return null;
  }

  /** Why `place(i, x, y)` would refuse, or null; changes nothing. */
  placeRefusal(i: number, x: number, y: number): PlaceRefusal | null {
    return placeRefusal(this.discs, this.walls, this.guardLimits.domain, i, x, y) ?? this.bondedRefusal(i);
  }

  /** A disc held by an intact bond is not placed by hand (the jump would tear the bond as no load does). */
  private bondedRefusal(i: number): PlaceRefusal | null {
    const b = this.bonds;
    if (b === null) return null;
    for (let k = 0; k < b.count; k++) if (b.intact[k] === 1 && (b.first[k] === i || b.second[k] === i)) return 'bonded';
    return null;
  }

  /**
   * Steps from now on with a thread team, or with none (null); the state goes on unchanged, and so do the results
   * (the same bits on any team). The simulation's arrays must be shared (options `team` or `shared`).
   */
  useTeam(team: ThreadTeam | null): void {
    if (team !== null && !this.discs.alloc.shared) throw new Error('useTeam: the simulation was made without shared memory (options.shared)');
    this.stepper = team === null ? null : new TeamStepper(team, this.discs, this.walls, this.neighbors, this.old, this.flags);
    this.discsMoved = null;
  }

  /** How many threads step this run (1 without a team). */
  get threads(): number {
    return this.stepper?.team.threads ?? 1;
  }

  /** Which disc-disc loop runs: a combination's name (kernels.generated.ts SPECIALISED) or 'general'. */
  get contactKernel(): string {
    return this.specialised?.name ?? 'general';
  }

  /** The ledger of the last step (null before the first step or with the ledger off). */
  get energy(): EnergyLedger | null {
    return this.lastLedger;
  }
}

/** What only the built scene can tell (the Simulation checks it at load): a stage's load is on a free disc. */
function checkStageLoads(stages: NonNullable<Scene['stages']>, discs: DiscState): void {
  stages.forEach((stage, s) => stage.loads?.forEach((load, j) => {
    if (load.disc >= discs.count || discs.motion[load.disc] !== MOTION_FREE) throw SceneError.at(`stages.${s}.loads.${j}.disc`, `disc ${load.disc} is not a free disc of the scene (${discs.count} discs)`);
  }));
}
