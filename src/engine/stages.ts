/**
 * A staged run (docs/model-decisions.md "Staged runs"; PFC's FISH workflow as data): the scene's `stages` in
 * order, each applying its changes when it starts (live parameters, walls, loads, bonds, the sampling interval)
 * and ending at the first of its conditions, tested at every step on the values that step measured at its time t.
 * `StageRunner` wraps `Simulation.step`: the run loop (run.ts) and the page's worker call `step` in its place.
 * Nothing here is evaluated from text: every condition is a field of the validated scene.
 */
import { DEFAULT_STAGE_MAX_STEPS, peakWallIndex, wallIndex, type Stage } from '../scenes/schema.ts';
import { measureCircles } from './measure.ts';
import type { ParameterChange } from './parameters.ts';
import type { Sample, SampleRequest, Simulation } from './simulation.ts';

/** Why a stage ended (the trace summary's `endedBy`). */
export type StageEnd = 'steps' | 'time' | 'ratio' | 'wallForce' | 'wallDisplacement' | 'stress' | 'porosity' | 'bondsBroken' | 'peakDrop'
  | 'maxSteps' | 'instant' | 'skipped' | 'guard' | 'interrupted' | 'runSteps';

/** A stage that started: its run steps start..end-1, its times (s), why it ended (null while it runs). */
export interface StageRecord {
  name: string;
  start: number;
  end: number;
  startTime: number;
  endTime: number;
  endedBy: StageEnd | null;
}

/** A stage's wall references resolved to indices, and the checks that need the built scene (disc ids). */
interface Resolved {
  stage: Stage;
  walls: { k: number; velocity?: [number, number]; spin?: number; servo?: { stress: number; gain: number; maxSpeed: number } | null }[];
  forceWall: number;
  displacementWall: number;
  peakWall: number;
  circle: number;
  maxSteps: number;
  instant: boolean;
}

const norm = (x: number, y: number) => Math.sqrt(x * x + y * y);

export class StageRunner {
  readonly simulation: Simulation;
  readonly stages: readonly Stage[];
  readonly records: StageRecord[] = [];
  /** The stage running (or about to start); stages.length once all ended. */
  index = 0;
  /** The trace's sampling interval in force (record.every, or the last stage's `record.every`). */
  every: number;
  /** Called when a stage ends, before the next starts (the CLI's --save-stages). */
  onStageEnd: ((record: StageRecord, stage: Stage) => void) | null = null;
  private readonly resolved: Resolved[];
  private started = false;
  private steps = 0;
  private startTime = 0;
  private pivotX = 0;
  private pivotY = 0;
  private breaks = 0;
  private peak = 0;
  private endedBy: StageEnd | null = null;

  constructor(simulation: Simulation) {
    this.simulation = simulation;
    this.stages = simulation.scene.stages ?? [];
    this.every = simulation.scene.record.every;
    const walls = simulation.scene.walls;
    const circles = simulation.scene.measure.map((c) => c.name);
    this.resolved = this.stages.map((stage) => {
      const until = stage.until;
      const changes = Object.entries(stage.walls ?? {}).map(([ref, change]) => ({ k: wallIndex(walls, ref), ...change }));
      changes.sort((a, b) => a.k - b.k);
      const circle = until?.stress?.circle ?? until?.porosity?.circle;
      return {
        stage,
        walls: changes,
        forceWall: until?.wallForce ? wallIndex(walls, until.wallForce.wall) : -1,
        displacementWall: until?.wallDisplacement ? wallIndex(walls, until.wallDisplacement.wall) : -1,
        peakWall: until?.peakDrop !== undefined ? peakWallIndex(walls, stage) : -1,
        circle: circle === undefined ? -1 : circles.indexOf(circle),
        maxSteps: stage.maxSteps ?? DEFAULT_STAGE_MAX_STEPS,
        instant: until === undefined && stage.maxSteps === undefined,
      };
    });
  }

  get done(): boolean {
    return this.index >= this.stages.length;
  }

  /** The stage running, or null once all ended. */
  get current(): Stage | null {
    return this.done ? null : this.stages[this.index];
  }

  /**
   * One step of the current stage (started first if it has not, and any instant stages run through): the
   * simulation's step with the stage's end test; false in place of a step when every stage has ended.
   */
  step(request: SampleRequest | null, sampleNow: boolean): { sample: Sample | null } | false {
    this.startPending();
    if (this.done) return false;
    const sample = this.simulation.step(request, sampleNow || this.simulation.stepIndex % this.every === 0, 0, this.endTest);
    if (sample !== null) sample.stage = this.index;
    this.steps++;
    if (this.endedBy !== null) this.finish(this.endedBy);
    return { sample };
  }

  /** Ends the current stage between steps (the page's "next stage"); the next starts before the next step. */
  skip(): void {
    this.startPending();
    if (!this.done) this.finish('skipped');
  }

  /** A run stopped inside a stage (a guard, a signal, the CLI's --steps): the stage's record says so. */
  stopped(reason: 'guard' | 'interrupted' | 'runSteps'): void {
    if (this.done || !this.started) return;
    const record = this.records[this.records.length - 1];
    record.end = this.simulation.stepIndex;
    record.endTime = this.simulation.time;
    record.endedBy = reason;
  }

  /** Starts the current stage if it has not started, then runs through the stages that take no step. */
  private startPending(): void {
    while (!this.done && !this.started) {
      this.start(this.resolved[this.index]);
      if (this.resolved[this.index].instant) this.finish('instant');
    }
  }

  /** The stage's changes, in the documented order: parameters, walls (index order), loads, bonds, record. */
  private start(r: Resolved): void {
    const sim = this.simulation, stage = r.stage;
    const change: ParameterChange = {};
    if (stage.materials) change.materials = stage.materials;
    if (stage.gravity) change.gravity = stage.gravity;
    if (stage.localDamping !== undefined) change.localDamping = stage.localDamping;
    if (stage.fraction !== undefined) change.fraction = stage.fraction;
    const reestimate = Object.keys(change).length > 0 || stage.bonds === 'make';
    if (Object.keys(change).length > 0) sim.setParameters(change);
    const w = sim.walls;
    for (const c of r.walls) {
      if (c.servo !== undefined) w.setServo(c.k, c.servo);
      if (c.servo === null) w.setMotion(c.k, sim.time, c.velocity ?? [0, 0], c.spin ?? 0);
      else if (c.velocity !== undefined || c.spin !== undefined) w.setMotion(c.k, sim.time, c.velocity ?? [w.velX[c.k], w.velY[c.k]], c.spin ?? w.spin[c.k]);
    }
    for (const load of stage.loads ?? []) sim.discs.setLoad(load.disc, load.force[0], load.force[1]);
    if (stage.bonds === 'make') sim.makeBondsNow();
    if (reestimate) sim.reestimate();
    if (stage.record) this.every = stage.record.every;
    this.started = true;
    this.steps = 0;
    this.startTime = sim.time;
    this.endedBy = null;
    this.peak = 0;
    this.breaks = sim.bonds?.breaks.length ?? 0;
    if (r.displacementWall >= 0) { this.pivotX = w.pivotX[r.displacementWall]; this.pivotY = w.pivotY[r.displacementWall]; }
    this.records.push({ name: stage.name, start: sim.stepIndex, end: sim.stepIndex, startTime: sim.time, endTime: sim.time, endedBy: null });
  }

  private finish(endedBy: StageEnd): void {
    const sim = this.simulation;
    const record = this.records[this.records.length - 1];
    record.end = sim.stepIndex;
    record.endTime = sim.time;
    record.endedBy = endedBy;
    this.onStageEnd?.(record, this.stages[this.index]);
    this.index++;
    this.started = false;
  }

  /** The end test at t of the step (inside Simulation.step, after the ledger, before the move). */
  private readonly endTest = (): boolean => {
    const r = this.resolved[this.index], until = r.stage.until, sim = this.simulation, w = sim.walls;
    const s = this.steps + 1;
    let ended: StageEnd | null = null;
    if (until !== undefined) {
      const force = (k: number) => norm(w.forceX[k], w.forceY[k]);
      if (until.steps !== undefined && s >= until.steps) ended = 'steps';
      else if (until.time !== undefined && sim.time + sim.dt - this.startTime >= until.time) ended = 'time';
      else if (until.ratio !== undefined && sim.ratio !== null && sim.ratio < until.ratio && sim.stepIndex >= sim.growthEnd) ended = 'ratio';
      else if (until.wallForce !== undefined && crosses(force(r.forceWall), until.wallForce)) ended = 'wallForce';
      else if (until.wallDisplacement !== undefined && norm(w.pivotX[r.displacementWall] - this.pivotX, w.pivotY[r.displacementWall] - this.pivotY) > until.wallDisplacement.above) ended = 'wallDisplacement';
      if (ended === null && r.circle >= 0) {
        const m = measureCircles(sim)[r.circle];
        const stress = until.stress;
        if (stress !== undefined) {
          const [xx, xy, , yy] = m.stress;
          const value = stress.component === 'xx' ? xx : stress.component === 'yy' ? yy : stress.component === 'xy' ? xy : (xx + yy) / 2;
          if (crosses(value, stress)) ended = 'stress';
        }
        if (ended === null && until.porosity !== undefined && crosses(m.porosity, until.porosity)) ended = 'porosity';
      }
      if (ended === null && until.bondsBroken !== undefined && (sim.bonds?.breaks.length ?? 0) - this.breaks >= until.bondsBroken) ended = 'bondsBroken';
      if (until.peakDrop !== undefined) {
        const load = force(r.peakWall);
        if (load > this.peak) this.peak = load;
        if (ended === null && this.peak > 0 && load < (1 - until.peakDrop) * this.peak) ended = 'peakDrop';
      }
    }
    if (ended === null && s >= r.maxSteps) ended = 'maxSteps';
    this.endedBy = ended;
    return ended !== null;
  };
}

/** A threshold `{ above }` (value > above) or `{ below }` (value < below). */
function crosses(value: number, t: { above: number } | { below: number }): boolean {
  return 'above' in t ? value > t.above : value < t.below;
}
