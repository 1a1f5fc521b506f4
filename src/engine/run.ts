/**
 * Running a scene to its end (its `run`: N steps, or until equilibrium) and collecting the trace that
 * docs/trace-format.md describes: samples every `record.every` steps and at the last step.
 *
 * `RunLoop` is the run as a stepper: `advance(k)` does up to k steps and hands each sample to `onSample` as it is
 * taken, keeping none, so a caller that writes them out (the CLI's streamed trace) holds one sample at a time
 * whatever the run's length; `stop()` ends it between steps (the CLI's SIGINT). `runSimulation` keeps every
 * sample in memory and returns the whole trace (tests, builders).
 */
import type { Scene } from '../scenes/schema.ts';
import { Simulation, type Sample, type SampleRequest } from './simulation.ts';
import { SimulationError } from './errors.ts';
import type { BondBreak } from './bonds.ts';
import type { AssemblyReport } from '../scenes/grading.ts';
import { StageRunner, type StageRecord } from './stages.ts';

/** What the trace says before its samples (docs/trace-format.md "Header"). */
export interface TraceHeader {
  format: 'dem2d-trace';
  version: 1;
  engine: 'typescript';
  scene: string;
  particleCount: number;
  wallCount: number;
  radius: Float64Array;
  /** The driven (fixed or prescribed) discs at t = 0. */
  driven: Int32Array;
  /** Only with clumps: each disc's clump id, -1 for a disc that is no member (docs/model-decisions.md "Clumps"). */
  clump?: Int32Array;
  /** Only with grading groups: what each achieved beside its targets. */
  assemblies?: AssemblyReport[];
  /** Only in a scene with `scaling`: its mass scaling and stiffness softening. */
  scaling?: { mass: number; stiffness: number };
  /** Only where it is defined (a servo wall and a platen): the inertial number at t = 0. */
  inertialNumber?: number;
}

export type StoppedBy = 'steps' | 'equilibrium' | 'stages' | 'guard' | 'interrupted';

/** stoppedBy "guard": a guard stopped the run; "interrupted": a signal did (`error` says which and when). */
export interface TraceSummary {
  steps: number;
  time: number;
  stoppedBy: StoppedBy;
  error?: string;
  /** Discs taken out of the run (guards.outside "remove"): id, step, time. */
  removed: { id: number; step: number; time: number }[];
  /** Bonds that broke, in order (only in a scene with bonds). */
  bondBreaks?: BondBreak[];
  /** Periodic scenes: per disc how many periods it crossed, in x and y. */
  images?: [number, number][];
  /** The relax phase before t = 0 (guards.initialOverlap "relax"). */
  relax?: { iterations: number; before: number; after: number };
  /** A staged run: each stage that started, its steps and times and why it ended. */
  stages?: StageRecord[];
}

export interface Trace extends TraceHeader {
  samples: Sample[];
  summary: TraceSummary;
}

export interface RunOptions {
  /** Overrides the scene's run with a plain run of this many steps. */
  steps?: number;
  /** Overrides record.every. */
  every?: number;
  /** Called with each sample right after its step (the contact store then holds that step's forces). */
  onSample?: (sample: Sample, simulation: Simulation) => void;
  /** A staged run: called at the end of each stage, before the next starts (the CLI's --save-stages). */
  onStageEnd?: StageRunner['onStageEnd'];
}

export function traceHeader(simulation: Simulation): TraceHeader {
  return {
    format: 'dem2d-trace',
    version: 1,
    engine: 'typescript',
    scene: simulation.scene.name,
    particleCount: simulation.discs.count,
    wallCount: simulation.walls.count,
    radius: Float64Array.from(simulation.finalRadius),
    driven: Int32Array.from(simulation.drivenIds),
    ...(simulation.clumps !== null ? { clump: Int32Array.from(simulation.clumps.clump) } : {}),
    ...(simulation.assemblies.length > 0 ? { assemblies: simulation.assemblies } : {}),
    ...(simulation.scene.scaling ? { scaling: { mass: simulation.scaling.mass, stiffness: simulation.scaling.stiffness } } : {}),
    ...(simulation.inertialNumber !== null ? { inertialNumber: simulation.inertialNumber } : {}),
  };
}

export class RunLoop {
  readonly simulation: Simulation;
  private readonly request: SampleRequest;
  private readonly every: number;
  private readonly maxSteps: number;
  private readonly threshold: number;
  private readonly equilibrium: boolean;
  private readonly onSample?: RunOptions['onSample'];
  private n = 0;
  private stoppedBy: StoppedBy | null = null;
  private error: string | undefined;

  /** A scene with stages runs them (src/engine/stages.ts); null otherwise. */
  readonly stages: StageRunner | null;

  constructor(simulation: Simulation, options: RunOptions = {}) {
    const scene = simulation.scene;
    this.stages = scene.stages ? new StageRunner(simulation) : null;
    if (this.stages && options.onStageEnd) this.stages.onStageEnd = options.onStageEnd;
    if (this.stages && options.every !== undefined) this.stages.every = options.every;
    // a staged run's steps are its stages'; --steps caps them
    const run = options.steps !== undefined ? { steps: options.steps } : this.stages ? { steps: Number.POSITIVE_INFINITY } : scene.run;
    this.simulation = simulation;
    this.every = options.every ?? scene.record.every;
    this.request = { particles: scene.record.particles, energy: scene.record.energy, walls: scene.record.walls };
    this.equilibrium = 'untilEquilibrium' in run;
    this.maxSteps = 'untilEquilibrium' in run ? run.maxSteps : run.steps;
    this.threshold = 'untilEquilibrium' in run ? run.ratio : 0;
    this.onSample = options.onSample;
  }

  get done(): boolean {
    return this.stoppedBy !== null;
  }

  /** Does up to `count` steps; false once the run has ended (its steps done, equilibrium, a guard, `stop`). */
  advance(count: number): boolean {
    const simulation = this.simulation;
    try {
      for (let k = 0; k < count && this.stoppedBy === null; k++) {
        const n = this.n;
        const last = n === this.maxSteps - 1;
        if (this.stages) {
          const done = this.stages.step(this.request, last);
          if (done === false) { this.stoppedBy = 'stages'; break; }
          this.n = n + 1;
          if (done.sample) this.onSample?.(done.sample, simulation);
          if (this.stages.done) this.stoppedBy = 'stages';
          else if (last) { this.stoppedBy = 'steps'; this.stages.stopped('runSteps'); }
          continue;
        }
        const sample = simulation.step(this.request, n % this.every === 0 || last, this.threshold);
        this.n = n + 1;
        if (sample) this.onSample?.(sample, simulation);
        if (this.equilibrium && simulation.ratio !== null && simulation.ratio < this.threshold && n >= simulation.growthEnd) this.stoppedBy = 'equilibrium';
        else if (last) this.stoppedBy = 'steps';
      }
    } catch (e) {
      if (!(e instanceof SimulationError)) throw e;
      this.stoppedBy = 'guard';
      this.error = e.message;
      this.stages?.stopped('guard');
    }
    return this.stoppedBy === null;
  }

  /** Ends the run between steps: `reason` (e.g. "SIGINT") goes into the summary's message. */
  stop(reason: string): void {
    if (this.stoppedBy !== null) return;
    this.stoppedBy = 'interrupted';
    this.error = `interrupted at step ${this.simulation.stepIndex} (${reason})`;
    this.stages?.stopped('interrupted');
  }

  summary(): TraceSummary {
    const simulation = this.simulation;
    return {
      steps: simulation.stepIndex, time: simulation.time, stoppedBy: this.stoppedBy ?? 'interrupted',
      ...(this.error === undefined ? {} : { error: this.error }), removed: [...simulation.removed],
      ...(simulation.bonds !== null ? { bondBreaks: simulation.bonds.breaks } : {}),
      ...(simulation.relax !== null ? { relax: { ...simulation.relax } } : {}),
      ...(this.stages ? { stages: this.stages.records.map((r) => ({ ...r })) } : {}),
      ...(simulation.scene.periodic ? { images: Array.from(simulation.discs.imageX, (n, i) => [n, simulation.discs.imageY[i]] as [number, number]) } : {}),
    };
  }
}

export function runScene(scene: Scene, options: RunOptions = {}): { simulation: Simulation; trace: Trace } {
  const simulation = new Simulation(scene);
  const trace = runSimulation(simulation, options);
  return { simulation, trace };
}

/** The whole run, every sample kept in memory. */
export function runSimulation(simulation: Simulation, options: RunOptions = {}): Trace {
  const samples: Sample[] = [];
  const header = traceHeader(simulation);
  const loop = new RunLoop(simulation, {
    ...options,
    onSample: (sample, sim) => {
      samples.push(sample);
      options.onSample?.(sample, sim);
    },
  });
  while (loop.advance(Number.POSITIVE_INFINITY));
  const summary = loop.summary();
  if (summary.bondBreaks) summary.bondBreaks = [...summary.bondBreaks];
  return { ...header, samples, summary };
}
