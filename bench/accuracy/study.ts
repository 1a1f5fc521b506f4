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
  /** A granular answer over its seeds (ensemble): each seed's value; `value` is their mean, the costs a seed's mean. */
  values?: number[];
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
  /** Seeds: [0] for a deterministic answer; at least 5 for a granular one, whose every setting is run over all of
   *  them (a chaotic run's answer from one packing is one draw: the answer is the seeds' mean). */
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

/** `error`: relative to the reference (of the seeds' means); `uncertainty`: its standard error over the seeds (paired:
 *  the same packings at both settings), 0 for a deterministic answer. */
export interface Row { knob: KnobName; setting: number; answer: Answer; error: number; uncertainty: number }
export interface Combo { name: 'exact' | 'classroom' | 'fast'; /** The bound each knob met alone. */ tolerance: number; setting: Setting; answer: Answer; error: number; uncertainty: number }
export interface Spread { values: number[]; mean: number; sd: number; relative: number }
export interface Result {
  question: Question;
  reference: Answer;
  /** Every knob at its next-strictest value together, and its relative difference from the reference (with the
   *  standard error of that difference over the seeds, 0 for a deterministic answer). */
  second: { setting: Setting; answer: Answer; difference: number; uncertainty: number };
  spread: Spread | null;
  rows: Row[];
  combos: Combo[];
}

export const relativeError = (value: number, reference: number) => Math.abs(value - reference) / Math.abs(reference);

/** The mean and the sample standard deviation. */
export function meanSd(values: number[]): { mean: number; sd: number } {
  const mean = values.reduce((a, b) => a + b, 0) / values.length;
  const sd = values.length > 1 ? Math.sqrt(values.reduce((a, b) => a + (b - mean) ** 2, 0) / (values.length - 1)) : 0;
  return { mean, sd };
}

/** One setting over the seeds: one run for a deterministic question; for a granular one the seeds' mean (the costs
 *  a seed's mean; failed if any seed failed). `cache` holds each (setting, seed) run once. */
export function runSeeds(q: Question, setting: Setting, seeds: number[], cache: Map<string, Answer>): Answer {
  const runs = seeds.map((seed) => {
    const key = `${JSON.stringify(setting)} ${seed}`;
    let a = cache.get(key);
    if (!a) { a = q.run(setting, seed); cache.set(key, a); }
    return a;
  });
  if (runs.length === 1) return runs[0];
  const bad = runs.findIndex((a) => a.failed !== null || !Number.isFinite(a.value));
  const mean = (f: (a: Answer) => number) => runs.reduce((t, a) => t + f(a), 0) / runs.length;
  return {
    value: bad >= 0 ? NaN : mean((a) => a.value),
    steps: Math.round(mean((a) => a.steps)), discs: Math.round(mean((a) => a.discs)),
    simulated: mean((a) => a.simulated), wall: mean((a) => a.wall),
    failed: bad >= 0 ? `${runs[bad].failed ?? 'no answer'}, seed ${seeds[bad]}` : null,
    inertial: runs[0].inertial, values: runs.map((a) => a.value),
  };
}

/** The runs of a saved result, per (setting, seed) as `runSeeds` keeps them (each seed's value; the costs the seeds'
 *  mean, which is what the report prints): a study given them runs only the settings they lack (`--resume`). */
export function savedRuns(r: Result, cache: Map<string, Answer>): void {
  const put = (setting: Setting, a: Answer) => {
    const values = a.values ?? [a.value];
    const failed = a.failed?.replace(/, seed \d+$/, '') ?? null;
    r.question.seeds.forEach((seed, k) => {
      const ok = Number.isFinite(values[k]);
      cache.set(`${JSON.stringify(setting)} ${seed}`, { ...a, values: undefined, value: values[k], failed: ok ? null : failed });
    });
  };
  put(r.question.reference, r.reference);
  for (const row of r.rows) put({ ...r.question.reference, [row.knob]: row.setting }, row.answer);
  put(r.second.setting, r.second.answer);
  for (const c of r.combos) put(c.setting, c.answer);
}

/** The relative error of `a` against the reference and its standard error over the seeds (paired differences). */
export function ensembleError(a: Answer, reference: Answer): { error: number; uncertainty: number } {
  if (a.failed) return { error: NaN, uncertainty: NaN };
  const error = relativeError(a.value, reference.value);
  if (!a.values || !reference.values) return { error, uncertainty: 0 };
  const { sd } = meanSd(a.values.map((v, k) => v - reference.values![k]));
  return { error, uncertainty: sd / Math.sqrt(a.values.length) / Math.abs(reference.value) };
}

/** Runs the whole study of one question; `smoke`: the reference and the first value of each knob, the first seed. */
export function study(q: Question, options: { smoke?: boolean; log?: (line: string) => void; cache?: Map<string, Answer> } = {}): Result {
  const log = options.log ?? (() => {});
  const seeds = options.smoke ? q.seeds.slice(0, 1) : q.seeds;
  const cache = options.cache ?? new Map<string, Answer>();
  const run = (setting: Setting) => runSeeds(q, setting, seeds, cache);
  const shown = (a: Answer) => `${a.failed ?? a.value}${a.values ? ` (seeds ${a.values.map((v) => v.toPrecision(4)).join(', ')})` : ''} (${a.steps} steps, ${a.wall.toFixed(1)} s)`;
  const reference = run(q.reference);
  if (reference.failed) throw new Error(`${q.id}: the reference run failed (${reference.failed})`);
  log(`${q.id}: reference ${shown(reference)}`);
  const rows: Row[] = [];
  for (const { name } of KNOBS) {
    const sweep = q.knobs[name];
    if (!sweep) continue;
    for (const v of options.smoke ? sweep.slice(0, 1) : sweep) {
      const answer = run({ ...q.reference, [name]: v });
      rows.push({ knob: name, setting: v, answer, ...ensembleError(answer, reference) });
      log(`  ${name} = ${v}: ${shown(answer)}`);
    }
  }
  // Convergence: the reference against its next-strictest setting of the knobs that have a limit (the time step
  // and the equilibrium threshold); the others (softening, scaling, damping, grain size) change the model itself.
  const secondSetting = { ...q.reference };
  for (const name of CONVERGENCE_KNOBS) { const sweep = q.knobs[name]; if (sweep) secondSetting[name] = sweep[0]; }
  const secondAnswer = run(secondSetting);
  const secondError = ensembleError(secondAnswer, reference);
  const second = { setting: secondSetting, answer: secondAnswer, difference: secondError.error, uncertainty: secondError.uncertainty };
  let spread: Spread | null = null;
  if (reference.values) {
    const { mean, sd } = meanSd(reference.values);
    spread = { values: reference.values, mean, sd, relative: sd / Math.abs(mean) };
    log(`  seeds at the reference: sd ${(100 * spread.relative).toFixed(2)} %; next-strictest ${shown(secondAnswer)}`);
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
      const answer = run(setting);
      const measured = ensembleError(answer, reference);
      if (measured.error <= tolerance) { combos.push({ name, tolerance, setting, answer, ...measured }); continue; }
      // the knobs together leave the bound: the best single knob
      const single = cheapest(rows.filter((r) => DIAL_KNOBS.includes(r.knob)), reference, tolerance);
      combos.push(single
        ? { name, tolerance, setting: { ...q.reference, [single.knob]: single.setting }, answer: single.answer, error: single.error, uncertainty: single.uncertainty }
        : { name, tolerance, setting: { ...q.reference }, answer: reference, error: 0, uncertainty: 0 });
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
