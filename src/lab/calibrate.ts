/**
 * Calibration of a material's micro-parameters to macro targets (issue 15, part 2; docs/calibration.md): the
 * contact stiffness k_n (the material's `normalStiffness`, per body) and the ratio r = K_s/K_n, so that the elastic
 * biaxial test (src/lab/elastic-test.ts) of the material, averaged over packings of several seeds, gives a target
 * plane-strain modulus E' and Poisson's ratio nu'. The spec file is validated here (zod), each bad field named.
 *
 * The update is Newton's in (ln k_n, ln r) -> (ln E', nu') with the known part of the Jacobian exact and the
 * rest estimated from the trials: in a linear elastic packing E' scales with k_n and nu' does not depend on it
 * (d ln E'/d ln k_n = 1, d nu'/d ln k_n = 0), so only a = d ln E'/d ln r and b = d nu'/d ln r are estimated (secant,
 * from the last two trials whose r differ; before that the guesses A_GUESS, B_GUESS).
 * One stiffness scale s applies to k_n, to a parallel bond's kb_n and to every Burgers element (its viscosities
 * too, so its time constants are kept); r sets every shear/normal pair alike (k_s, kb_s, the Burgers shear
 * elements). A target nu' outside what r in `ratioRange` reaches is reported unreachable, with the closest value.
 */
import { z } from 'zod';
import { bondSchema, materialSchema, type BondInput, type MaterialInput } from '../scenes/schema.ts';
import { issuesOf } from '../scenes/load.ts';
import type { SceneIssue } from '../scenes/errors.ts';
import { elasticTest, type ElasticResult, type SpecimenSource, type StepCensus } from './elastic-test.ts';

const positive = (what: string) => z.number().gt(0).lte(1e100).describe(what);

const gradingPacking = z.strictObject({
  kind: z.literal('grading'),
  curve: z.array(z.tuple([positive('diameter (m)'), z.number().gte(0).lte(100)])).min(2).describe('sieve curve [[diameter m, percent passing], ...]'),
  porosity: z.number().gt(0).lt(1).describe('target porosity of the radius expansion (-)'),
  width: positive('specimen width (m)'),
  height: positive('specimen height (m)'),
  friction: z.number().gte(0).lte(10).describe('friction coefficient during consolidation (-)'),
  expansionSteps: z.number().int().gte(1).lte(1_000_000).default(2000),
  maxSteps: z.number().int().gte(1).lte(10_000_000).default(60_000).describe('steps of consolidation at most'),
});
const squarePacking = z.strictObject({
  kind: z.literal('square'),
  radius: positive('disc radius (m)'),
  rows: z.number().int().gte(4).lte(1000),
  columns: z.number().int().gte(4).lte(1000),
});

const targetSchema = z.strictObject({
  modulus: positive('Young\'s modulus (Pa)'),
  poisson: z.number().gte(0).lt(1).describe('Poisson\'s ratio (-)'),
  constants: z.enum(['3d', 'plane-strain']).describe('"3d": E, nu of the material, converted to plane strain E\' = E/(1 - nu^2), nu\' = nu/(1 - nu); "plane-strain": E\', nu\' given'),
});

const materialSpec = z.strictObject({
  target: targetSchema,
  material: materialSchema.describe('the starting material (a scene material with normalStiffness and shearStiffness)'),
  bond: bondSchema.optional().describe('a parallel bond between the grains, scaled with the contacts'),
  packing: z.discriminatedUnion('kind', [gradingPacking, squarePacking]),
  confining: positive('sigma_3 of the test (Pa)'),
  stressSteps: z.tuple([z.number().gte(0).describe('B: Delta sigma_1 / sigma_3 (-)'), positive('C: Delta sigma_1 / sigma_3 (-)')]).refine(([a, b]) => a < b && b <= 1000, 'B < C <= 1000').default([0.02, 0.1]).describe('the lid\'s stress steps over sigma_3 at B and C, fractions of sigma_3'),
  loadingTime: positive('creep time (s) of a viscoelastic material').optional(),
  cycle: z.boolean().default(false).describe('a linear material: E\', nu\' read on the reload of an unload-reload cycle between B and C (a resilient modulus)'),
  ratioRange: z.tuple([positive('r min'), positive('r max')]).refine(([a, b]) => a < b, 'min < max').optional().describe('this material\'s range of K_s/K_n (default the spec\'s)'),
  maxTrials: z.number().int().gte(1).lte(50).optional().describe('this material\'s trials at most (default the spec\'s)'),
});

export const calibrationSpecSchema = z.strictObject({
  name: z.string().max(200),
  seeds: z.array(z.number().int().gte(0).lte(2 ** 32 - 1)).min(1).max(50),
  maxTrials: z.number().int().gte(1).lte(50).default(8),
  tolerance: z.strictObject({ modulus: z.number().gt(0).lt(1), poisson: z.number().gt(0).lt(1) }),
  ratioRange: z.tuple([positive('r min'), positive('r max')]).refine(([a, b]) => a < b, 'min < max').default([0.01, 1]),
  equilibrium: z.strictObject({ ratio: z.number().gt(0).lt(1), maxSteps: z.number().int().gte(1).lte(10_000_000) }).default({ ratio: 1e-5, maxSteps: 200_000 }),
  materials: z.record(z.string().regex(/^[A-Za-z0-9_-]{1,64}$/), materialSpec).refine((m) => Object.keys(m).length > 0, 'at least one material'),
}).superRefine((spec, ctx) => {
  for (const [name, m] of Object.entries(spec.materials)) {
    if (m.material.normalStiffness === undefined || m.material.shearStiffness === undefined) {
      ctx.addIssue({ code: 'custom', path: ['materials', name, 'material'], message: 'needs normalStiffness and shearStiffness (the linear law)' });
    }
    if (m.material.burgers && m.loadingTime === undefined) {
      ctx.addIssue({ code: 'custom', path: ['materials', name, 'loadingTime'], message: 'required with Burgers contacts (the creep time at which the modulus is read)' });
    }
    if (m.cycle && m.material.burgers) ctx.addIssue({ code: 'custom', path: ['materials', name, 'cycle'], message: 'the unload-reload cycle is for linear materials (a Burgers material is read at its loading time)' });
    if (m.bond && m.bond.kind !== 'parallel') ctx.addIssue({ code: 'custom', path: ['materials', name, 'bond', 'kind'], message: 'only "parallel" bonds are calibrated' });
  }
});

export type CalibrationSpec = z.output<typeof calibrationSpecSchema>;
export type MaterialSpec = CalibrationSpec['materials'][string];

/** A spec that fails validation: each offending field by its dotted path. */
export class CalibrationSpecError extends Error {
  constructor(readonly issues: SceneIssue[]) {
    super(issues.map((i) => `${i.path || '(spec)'}: ${i.message}`).join('\n'));
    this.name = 'CalibrationSpecError';
  }
}

export function parseCalibrationSpec(value: unknown): CalibrationSpec {
  const result = calibrationSpecSchema.safeParse(value);
  if (!result.success) throw new CalibrationSpecError(issuesOf(result.error.issues));
  return result.data;
}

/** The plane-strain constants of a target: E' = E/(1 - nu^2), nu' = nu/(1 - nu) from 3D ones. */
export function planeStrainTarget(t: MaterialSpec['target']): { modulus: number; poisson: number } {
  if (t.constants === 'plane-strain') return { modulus: t.modulus, poisson: t.poisson };
  return { modulus: t.modulus / (1 - t.poisson ** 2), poisson: t.poisson / (1 - t.poisson) };
}

/** The trial's parameters: the body normal stiffness k_n (N/m) and r = K_s/K_n. */
export interface TrialParameters { normalStiffness: number; ratio: number }

/** The material and bond of a trial: the start's scaled by s = k_n / k_n,0, every shear/normal pair set to r. */
export function trialMaterial(spec: MaterialSpec, p: TrialParameters): { material: MaterialInput; bond: BondInput | null } {
  const m = spec.material, s = p.normalStiffness / m.normalStiffness!;
  const element = (e: NonNullable<MaterialInput['burgers']>['normal'], f: number) => ({
    maxwellStiffness: e.maxwellStiffness * f, maxwellViscosity: e.maxwellViscosity * f,
    kelvinStiffness: e.kelvinStiffness * f, kelvinViscosity: e.kelvinViscosity * f,
  });
  const material: MaterialInput = {
    ...m, normalStiffness: p.normalStiffness, shearStiffness: p.ratio * p.normalStiffness,
    ...(m.burgers ? { burgers: { normal: element(m.burgers.normal, s), shear: element(m.burgers.normal, s * p.ratio) } } : {}),
  };
  const b = spec.bond;
  const bond = b && b.kind === 'parallel' ? { ...b, normalStiffness: b.normalStiffness * s, shearStiffness: b.normalStiffness * s * p.ratio } : null;
  return { material, bond };
}

export interface Trial {
  parameters: TrialParameters;
  /** The round (from 0) and the parameters its packings were consolidated at (src/lab/calibrate.ts rounds). */
  round: number;
  network: TrialParameters;
  /** Mean and sample standard deviation over the seeds, and each seed's value. */
  modulus: { mean: number; spread: number; values: number[] };
  poisson: { mean: number; spread: number; values: number[] };
  /** Discs per specimen (mean). */
  discs: number;
  /** Each packing's census of the measuring step (src/lab/elastic-test.ts StepCensus). */
  census: StepCensus[];
  /** With the spec's `cycle`: the first loading's E' (scaled as E') and nu', mean over the packings; else null. */
  firstLoading: { modulus: number; poisson: number } | null;
  seconds: number;
}

export interface MaterialCalibration {
  name: string;
  target: { modulus: number; poisson: number };
  trials: Trial[];
  /** The trial chosen (the last), whether it meets both tolerances, and why not when it does not. */
  best: Trial;
  converged: boolean;
  poissonReachable: boolean;
  note: string;
  material: MaterialInput;
  bond: BondInput | null;
}

/**
 * The Jacobian d(ln E', nu')/d(ln k_n, ln r) at the start: E' ~ k_n (a linear packing at a fixed contact network),
 * nu' independent of k_n; d ln E'/d ln r and d nu'/d ln r those measured on a loose graded packing
 * (docs/calibration.md). Broyden's update corrects it trial by trial, within BOUNDS (the measured values are noisy:
 * one trial's mean over packings is a draw of their spread).
 */
const J0 = [[1, 0.6], [0, -0.1]];
const BOUNDS = [[[0.3, 1.5], [0, 1.5]], [[-0.3, 0.3], [-1, -0.01]]];
/** The largest change in one trial of ln k_n and of ln r (factors 3 and 4). */
const MAX_STEP = [Math.log(3), Math.log(4)];

const mean = (v: number[]) => v.reduce((a, b) => a + b, 0) / v.length;
const spread = (v: number[]) => (v.length < 2 ? 0 : Math.sqrt(v.reduce((a, b) => a + (b - mean(v)) ** 2, 0) / (v.length - 1)));

/** The specimens of a material, one per seed (a square lattice: one, the seeds would give the same). */
/**
 * The specimens of a material, one per seed (a square lattice: one, the seeds would give the same), consolidated
 * with `network`'s stiffnesses (an unbonded material) or the spec's starting material (a bonded one).
 */
export function specimenSources(spec: CalibrationSpec, m: MaterialSpec, network: TrialParameters): SpecimenSource[] {
  const p = m.packing;
  if (p.kind === 'square') return [{ kind: 'square', radius: p.radius, rows: p.rows, columns: p.columns }];
  const material = m.bond ? m.material : trialMaterial(m, network).material;
  return spec.seeds.map((seed) => ({
    kind: 'grading', friction: p.friction, material,
    spec: { width: p.width, height: p.height, curve: p.curve, porosity: p.porosity, seed, confining: m.confining, maxSpeed: 1, skin: 0.05 * p.curve[0][0], ratio: 1e-4, maxSteps: p.maxSteps, expansionSteps: p.expansionSteps },
  }));
}

/** Whether a material's contact network is the same at every trial (bonds made once; a lattice), so that its E'
 *  scales with k_n exactly, rather than made anew by each round's consolidation. */
const fixedNetwork = (m: MaterialSpec) => m.bond !== undefined || m.packing.kind === 'square';

/**
 * One trial at p, on the packings of `network`. An unbonded material is tested at the network's k_n and p's r, and
 * its E' scaled by k_n / k_n,network: exact for linear contacts at a fixed contact network (forces, stresses and
 * stiffness all scale with k_n at sigma_3 / k_n fixed), so that the trials of a round differ only where r does.
 * A bonded graded material is tested at p on the packings consolidated at the start's k_n,0, under
 * sigma_3 k_n / k_n,0: its contacts start as they were consolidated (sigma_3 / k_n fixed), none opens or closes
 * when the bonds are made, and the stress steps (sigma_3 s_B, sigma_3 s_C of the spec's sigma_3) load the same
 * network at every trial.
 */
export function runTrial(spec: CalibrationSpec, m: MaterialSpec, p: TrialParameters, network: TrialParameters, round: number): Trial {
  const t0 = performance.now();
  const target = planeStrainTarget(m.target);
  const tested = fixedNetwork(m) ? p : { normalStiffness: network.normalStiffness, ratio: p.ratio };
  const scale = p.normalStiffness / tested.normalStiffness;
  const confining = m.bond && m.packing.kind === 'grading' ? (m.confining * p.normalStiffness) / m.material.normalStiffness! : m.confining;
  const results: ElasticResult[] = specimenSources(spec, m, network).map((source) => elasticTest(source, trialMaterial(m, tested), {
    confining, targetModulus: target.modulus, stressSteps: [m.stressSteps[0] * m.confining, m.stressSteps[1] * m.confining],
    loadingTime: m.loadingTime ?? null, ratio: spec.equilibrium.ratio, maxSteps: spec.equilibrium.maxSteps, cycle: m.cycle,
  }));
  const first = results.map((r) => r.firstLoading).filter((f) => f !== null);
  const E = results.map((r) => r.modulus * scale), nu = results.map((r) => r.poisson);
  return {
    parameters: p, round, network,
    modulus: { mean: mean(E), spread: spread(E), values: E },
    poisson: { mean: mean(nu), spread: spread(nu), values: nu },
    discs: mean(results.map((r) => r.discs)),
    census: results.map((r) => r.census),
    firstLoading: first.length === results.length ? { modulus: mean(first.map((f) => f.modulus * scale)), poisson: mean(first.map((f) => f.poisson)) } : null,
    seconds: (performance.now() - t0) / 1000,
  };
}

/** A trial on the same packings and r as `last`, at p's k_n: E' scaled by k_n / k_n,last (runTrial's scaling). */
function scaledTrial(last: Trial, p: TrialParameters): Trial {
  const f = p.normalStiffness / last.parameters.normalStiffness;
  const values = last.modulus.values.map((v) => v * f);
  const firstLoading = last.firstLoading && { ...last.firstLoading, modulus: last.firstLoading.modulus * f };
  return { ...last, parameters: p, modulus: { mean: last.modulus.mean * f, spread: last.modulus.spread * f, values }, firstLoading, seconds: 0 };
}

/** A trial's census in words: per packing, E' and nu', the bonds broken, the contacts that slid, were made and were lost in
 *  the measuring step, of the contacts at its start, and the coordination number. */
export function censusLine(t: Trial): string {
  const each = (f: (c: StepCensus) => number) => t.census.map(f).join('/');
  const z = mean(t.census.map((c) => c.coordination));
  const bonds = t.census.some((c) => c.bonds > 0) ? `bonds broken ${each((c) => c.broken)} of ${each((c) => c.bonds)}, ` : '';
  return `per packing E' ${t.modulus.values.map((v) => (v / 1e6).toPrecision(3)).join('/')} MPa, nu' ${t.poisson.values.map((v) => v.toFixed(2)).join('/')}; ${bonds}contacts slid ${each((c) => c.slid)}, made ${each((c) => c.made)}, lost ${each((c) => c.lost)} of ${each((c) => c.contacts)}, z ${z.toFixed(2)}` +
    (t.firstLoading ? `; first loading E' ${(t.firstLoading.modulus / 1e6).toPrecision(4)} MPa, nu' ${t.firstLoading.poisson.toFixed(3)}` : '');
}

/**
 * Calibrates one material of the spec; `log` gets a line per trial. Rounds: within a round the packings are those
 * consolidated at the round's parameters, and Newton's steps run on them; a round whose trial meets the targets at
 * parameters other than its own starts the next round at them (new packings, consolidated at the calibrated
 * stiffness, as the road's layer would be built): its first trial checks the result on them.
 */
export function calibrateMaterial(spec: CalibrationSpec, name: string, log: (line: string) => void = () => {}): MaterialCalibration {
  const m = spec.materials[name];
  const target = planeStrainTarget(m.target);
  const [rMin, rMax] = m.ratioRange ?? spec.ratioRange;
  const clampRatio = (r: number) => Math.min(rMax, Math.max(rMin, r));
  let p: TrialParameters = { normalStiffness: m.material.normalStiffness!, ratio: clampRatio(m.material.shearStiffness! / m.material.normalStiffness!) };
  let network = p, round = 0;
  const trials: Trial[] = [];
  const J = J0.map((row) => [...row]);
  let poissonReachable = true, converged = false;
  const clamp = (v: number, [lo, hi]: number[]) => Math.min(hi, Math.max(lo, v));
  const own = (t: Trial) => fixedNetwork(m) || (t.parameters.normalStiffness === t.network.normalStiffness && t.parameters.ratio === t.network.ratio);
  for (let k = 0; k < (m.maxTrials ?? spec.maxTrials); k++) {
    // on one round's packings a step in k_n alone is exact scaling: the last trial's E' times the ratio, nothing run
    const last = trials.at(-1);
    const trial = !fixedNetwork(m) && last && last.round === round && last.parameters.ratio === p.ratio
      ? scaledTrial(last, p)
      : runTrial(spec, m, p, network, round);
    trials.push(trial);
    log(`${name} trial ${k + 1} (round ${round + 1}${own(trial) ? '' : ', on its packings'}): k_n ${p.normalStiffness.toPrecision(4)} N/m, K_s/K_n ${p.ratio.toPrecision(3)} -> E' ${(trial.modulus.mean / 1e6).toPrecision(4)} +- ${(trial.modulus.spread / 1e6).toPrecision(2)} MPa (target ${(target.modulus / 1e6).toPrecision(4)}), nu' ${trial.poisson.mean.toFixed(3)} +- ${trial.poisson.spread.toFixed(3)} (target ${target.poisson.toFixed(3)}), ${trial.modulus.values.length} packings, ${trial.seconds.toFixed(1)} s; ${censusLine(trial)}`);
    const prev = k > 0 && trials[k - 1].round === round ? trials[k - 1] : null;
    if (prev) {
      // Broyden: J += (df - J dx) dx^T / (dx^T dx), from the last two trials on the same packings
      const dx = [Math.log(p.normalStiffness / prev.parameters.normalStiffness), Math.log(p.ratio / prev.parameters.ratio)];
      const df = [Math.log(trial.modulus.mean / prev.modulus.mean), trial.poisson.mean - prev.poisson.mean];
      const norm = dx[0] ** 2 + dx[1] ** 2;
      if (norm > 1e-12) for (let i = 0; i < 2; i++) {
        const miss = df[i] - J[i][0] * dx[0] - J[i][1] * dx[1];
        for (let j = 0; j < 2; j++) J[i][j] = clamp(J[i][j] + (miss * dx[j]) / norm, BOUNDS[i][j]);
      }
    }
    const modulusOk = Math.abs(trial.modulus.mean / target.modulus - 1) <= spec.tolerance.modulus;
    const poissonOk = Math.abs(trial.poisson.mean - target.poisson) <= spec.tolerance.poisson;
    const fE = Math.log(target.modulus / trial.modulus.mean), fNu = target.poisson - trial.poisson.mean;
    // nu' first (it hangs on r alone): the step in ln r, then ln k_n for what is left of E'
    let dlnr = poissonOk || !poissonReachable ? 0 : clamp(fNu / J[1][1], [-MAX_STEP[1], MAX_STEP[1]]);
    const ratio = clampRatio(p.ratio * Math.exp(dlnr));
    const atBound = ratio !== p.ratio * Math.exp(dlnr) && Math.abs(Math.log(ratio / p.ratio)) < 1e-9;
    if (!poissonOk && atBound) poissonReachable = false;
    dlnr = Math.log(ratio / p.ratio);
    if (modulusOk && (poissonOk || !poissonReachable)) {
      if (own(trial)) { converged = poissonOk; break; }
      network = p; round++; // the check on packings consolidated at p
      continue;
    }
    const dlnk = clamp((fE - J[0][1] * dlnr) / J[0][0], [-MAX_STEP[0], MAX_STEP[0]]);
    p = { normalStiffness: p.normalStiffness * Math.exp(dlnk), ratio };
  }
  // the result: the last trial on packings consolidated at its own parameters (the others are scaled from them)
  const best = [...trials].reverse().find(own) ?? trials[trials.length - 1];
  const modulusOk = Math.abs(best.modulus.mean / target.modulus - 1) <= spec.tolerance.modulus;
  const note = converged ? 'both within tolerance'
    : !poissonReachable ? `nu' ${target.poisson.toFixed(3)} is out of reach: K_s/K_n at the end of its range (${best.parameters.ratio}) and nu' still ${best.poisson.mean.toFixed(3)}, the closest${modulusOk ? '' : `; E' not within tolerance after ${trials.length} trials`}`
      : `not within tolerance after ${trials.length} trials`;
  return { name, target, trials, best, converged, poissonReachable, note, ...trialMaterial(m, best.parameters) };
}
