/**
 * The work-precision study's core (issue 14 part 1, `npm run bench:accuracy`): a question is a scene and a number
 * it answers; a setting is one value of each knob; the study runs the question at its strictest setting (the
 * reference), at every knob's sweep one knob at a time, at the next-strictest setting of all knobs together (to show
 * the reference converged), over the seeds at the reference (the packing's own scatter) and at the combinations
 * the dial offers. Cost is counted in steps and particle-steps (deterministic) and measured in wall seconds.
 */
import { parseScene } from '../../src/scenes/load.ts';
import type { SceneInput } from '../../src/scenes/schema.ts';
import { Simulation } from '../../src/engine/simulation.ts';
import { SimulationError } from '../../src/engine/errors.ts';
import { MOTION_FREE } from '../../src/scenes/motion.ts';

/** One value of each knob. */
export interface Setting {
  /** f = dt / dt_crit (auto time step). */
  fraction: number;
  /** s_k of `scaling.stiffness`. */
  stiffness: number;
  /** s_m of `scaling.mass`. */
  mass: number;
  /** alpha of local damping. */
  damping: number;
  /** The unbalanced-force ratio an equilibrium run stops at (where the question has one). */
  ratio: number;
  /** Grain size x u at the same grading shape, count / u^2 (where the question has a grading). */
  upscale: number;
}
export type KnobName = keyof Setting;
export const KNOBS: { name: KnobName; label: string; symbol: string }[] = [
  { name: 'fraction', label: 'time step dt/dt_crit', symbol: 'f' },
  { name: 'stiffness', label: 'stiffness softening s_k', symbol: 's_k' },
  { name: 'mass', label: 'mass scaling s_m', symbol: 's_m' },
  { name: 'damping', label: 'local damping alpha', symbol: 'alpha' },
  { name: 'ratio', label: 'equilibrium ratio', symbol: 'ratio' },
  { name: 'upscale', label: 'grain upscaling u', symbol: 'u' },
];
/** The knobs the page's dial can set on a running scene (the others change the scene's making). */
export const DIAL_KNOBS: KnobName[] = ['fraction', 'stiffness', 'mass', 'damping'];
/** The knobs whose strictest value converges to the model's answer (the rest change the model). */
export const CONVERGENCE_KNOBS: KnobName[] = ['fraction', 'ratio'];

/** What one run gives: the answer, and what it cost. */
export interface Answer {
  value: number;
  steps: number;
  /** Free discs of the run (the particles of particle-steps). */
  discs: number;
  simulated: number;
  wall: number;
  /** Why the run did not give an answer (a guard stopped it), else null. */
  failed: string | null;
  /** The run's inertial number at t = 0 where the scene defines one (src/engine/inertial-number.ts), else null. */
  inertial: number | null;
}

export interface Question {
  id: string;
  title: string;
  /** The scene and the number, in a sentence. */
  what: string;
  unit: string;
  /** The preset files of public/scenes/ this question stands for (the page's dial), and how the study's is smaller. */
  presets: string[];
  smaller?: string;
  closedForm?: { value: number; source: string };
  /** The strictest setting: the reference. */
  reference: Setting;
  /** Each knob's sweep, from the strictest to the loosest, without the reference's own value. */
  knobs: Partial<Record<KnobName, number[]>>;
  /** Seeds: seeds[0] is the sweeps' one; at least 5 for a granular answer; [0] for a deterministic one. */
  seeds: number[];
  /** In the CI smoke (a small, fast question). */
  smoke?: boolean;
  run(setting: Setting, seed: number): Answer;
}

export const DEFAULT: Setting = { fraction: 0.5, stiffness: 1, mass: 1, damping: 0, ratio: 1e-5, upscale: 1 };

/** The scene with the setting's time step, scaling, local damping and equilibrium ratio. */
export function withSetting(scene: SceneInput, s: Setting): SceneInput {
  const every = scene.timeStep?.mode === 'auto' ? scene.timeStep.every : undefined;
  const out: SceneInput = {
    ...scene,
    timeStep: { mode: 'auto', fraction: s.fraction, ...(every !== undefined ? { every } : {}) },
    contactModel: { ...scene.contactModel, localDamping: s.damping },
  };
  if (s.mass !== 1 || s.stiffness !== 1) out.scaling = { mass: s.mass, stiffness: s.stiffness };
  if (scene.run && 'untilEquilibrium' in scene.run) out.run = { ...scene.run, ratio: s.ratio };
  return out;
}

/** Builds the scene's Simulation (no ledger: the study reads no energy), runs `advance`, times it. */
export function measureRun(scene: SceneInput, s: Setting, advance: (sim: Simulation) => number): Answer {
  const sim = new Simulation(parseScene(withSetting(scene, s)), { ledger: false });
  let free = 0;
  for (let i = 0; i < sim.discs.count; i++) if (sim.discs.motion[i] === MOTION_FREE) free++;
  const t0 = performance.now();
  try {
    const value = advance(sim);
    return { value, steps: sim.stepIndex, discs: free, simulated: sim.time, wall: (performance.now() - t0) / 1000, failed: null, inertial: sim.inertialNumber };
  } catch (e) {
    if (!(e instanceof SimulationError)) throw e;
    return { value: NaN, steps: sim.stepIndex, discs: free, simulated: sim.time, wall: (performance.now() - t0) / 1000, failed: `${e.kind} guard at step ${e.step}`, inertial: sim.inertialNumber };
  }
}

/** Steps to the first step whose unbalanced ratio is below `ratio`, or `maxSteps`. */
export function toEquilibrium(sim: Simulation, ratio: number, maxSteps: number): void {
  for (let n = 0; n < maxSteps; n++) {
    sim.step(null, false, ratio);
    if (sim.ratio !== null && sim.ratio < ratio && sim.stepIndex >= sim.growthEnd) return;
  }
}

/** The cost the time step alone predicts: N T / dt, T the reference's simulated time, dt the run's mean step. */
export function expectedParticleSteps(a: Answer, reference: Answer): number {
  return a.steps > 0 && a.simulated > 0 ? (a.discs * reference.simulated) / (a.simulated / a.steps) : NaN;
}

export const particleSteps = (a: Answer) => a.discs * a.steps;

export interface Row { knob: KnobName; setting: number; answer: Answer; error: number }
export interface Combo { name: 'exact' | 'classroom' | 'fast'; /** The bound each knob met alone. */ tolerance: number; setting: Setting; answer: Answer; error: number }
export interface Spread { values: number[]; mean: number; sd: number; relative: number }
export interface Result {
  question: Question;
  reference: Answer;
  /** Every knob at its next-strictest value together, and its relative difference from the reference. */
  second: { setting: Setting; answer: Answer; difference: number };
  spread: Spread | null;
  rows: Row[];
  combos: Combo[];
}

export const relativeError = (value: number, reference: number) => Math.abs(value - reference) / Math.abs(reference);

/** Runs the whole study of one question; `smoke`: the reference and the first value of each knob only. */
export function study(q: Question, options: { smoke?: boolean; log?: (line: string) => void } = {}): Result {
  const log = options.log ?? (() => {});
  const seed = q.seeds[0];
  const reference = q.run(q.reference, seed);
  if (reference.failed) throw new Error(`${q.id}: the reference run failed (${reference.failed})`);
  log(`${q.id}: reference ${reference.value} (${reference.steps} steps, ${reference.wall.toFixed(1)} s)`);
  const rows: Row[] = [];
  for (const { name } of KNOBS) {
    const sweep = q.knobs[name];
    if (!sweep) continue;
    for (const v of options.smoke ? sweep.slice(0, 1) : sweep) {
      const answer = q.run({ ...q.reference, [name]: v }, seed);
      rows.push({ knob: name, setting: v, answer, error: answer.failed ? NaN : relativeError(answer.value, reference.value) });
      log(`  ${name} = ${v}: ${answer.failed ?? answer.value} (${answer.steps} steps, ${answer.wall.toFixed(1)} s)`);
    }
  }
  // Convergence: the reference against its next-strictest setting of the knobs that have a limit (the time step
  // and the equilibrium threshold); the others (softening, scaling, damping, grain size) change the model itself.
  const secondSetting = { ...q.reference };
  for (const name of CONVERGENCE_KNOBS) { const sweep = q.knobs[name]; if (sweep) secondSetting[name] = sweep[0]; }
  const same = rows.find((r) => KNOBS.every((k) => ({ ...q.reference, [r.knob]: r.setting })[k.name] === secondSetting[k.name]));
  const secondAnswer = same ? same.answer : q.run(secondSetting, seed);
  const second = { setting: secondSetting, answer: secondAnswer, difference: relativeError(secondAnswer.value, reference.value) };
  let spread: Spread | null = null;
  if (q.seeds.length > 1 && !options.smoke) {
    const values = [reference.value, ...q.seeds.slice(1).map((s) => q.run(q.reference, s).value)];
    const mean = values.reduce((a, b) => a + b, 0) / values.length;
    const sd = Math.sqrt(values.reduce((a, b) => a + (b - mean) ** 2, 0) / (values.length - 1));
    spread = { values, mean, sd, relative: sd / Math.abs(mean) };
    log(`  seeds: ${values.map((v) => v.toPrecision(4)).join(', ')} (sd ${(100 * spread.relative).toFixed(2)} %)`);
  }
  const combos: Combo[] = [];
  if (!options.smoke) {
    // a granular answer's positions also allow the packing's own scatter (a knob within it is free)
    const scatter = spread?.relative ?? 0;
    for (const [name, tolerance] of [['exact', 0.01], ['classroom', Math.max(0.05, scatter)], ['fast', Math.max(0.1, 2 * scatter)]] as const) {
      const setting = { ...q.reference };
      for (const knob of DIAL_KNOBS) {
        const best = cheapest(rows.filter((r) => r.knob === knob), reference, tolerance);
        if (best) setting[knob] = best.setting;
      }
      const same = combos.find((c) => DIAL_KNOBS.every((k) => c.setting[k] === setting[k]));
      const answer = same ? same.answer : DIAL_KNOBS.every((k) => setting[k] === q.reference[k]) ? reference : q.run(setting, seed);
      const error = answer.failed ? NaN : relativeError(answer.value, reference.value);
      if (error <= tolerance) { combos.push({ name, tolerance, setting, answer, error }); continue; }
      // the knobs together leave the bound (granular answers: each alone was one draw): the best single knob
      const single = cheapest(rows.filter((r) => DIAL_KNOBS.includes(r.knob)), reference, tolerance);
      combos.push(single
        ? { name, tolerance, setting: { ...q.reference, [single.knob]: single.setting }, answer: single.answer, error: single.error }
        : { name, tolerance, setting: { ...q.reference }, answer: reference, error: 0 });
    }
  }
  return { question: q, reference, second, spread, rows, combos };
}

/** The row of least particle-steps within the tolerance (and cheaper than the reference), or null. */
export function cheapest(rows: Row[], reference: Answer, tolerance: number): Row | null {
  let best: Row | null = null;
  for (const r of rows) {
    if (!(r.error <= tolerance) || particleSteps(r.answer) >= particleSteps(reference)) continue;
    if (best === null || particleSteps(r.answer) < particleSteps(best.answer)) best = r;
  }
  return best;
}
