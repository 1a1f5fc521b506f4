/**
 * The upscaling claim, measured (issue 15, part 4; `npm run bench:upscaling`): the seed's "upscaling the grains
 * greatly reduces the computing time without the numerical results getting worse" (Dondi et al. 2007). The same
 * road (src/lab/pavement.ts, the preset's materials: one k_n per layer) built at several grain scales (every grain
 * size times `grain` = FINEST x scale; scale 1 the finest, about 20,000 discs), and at each scale:
 * - the layers' moduli measured by the calibration's elastic test on packings of that scale (src/lab/calibrate.ts
 *   runTrial at the preset's parameters, the packings of tools/calibration/pavement.json scaled): in 2D a linear
 *   contact's assembly modulus depends on k_n and the packing, not on the grain size, and this checks it;
 * - the road loaded by the twin tyre for 0.034 s, its stress changes at bb and cc and along tyre A's axis against
 *   the layered elastic solution with that scale's moduli (bench/pavement-road.ts, as bench:pavement);
 * - the cost: the loading's particle-steps and wall time, and the build's.
 * The seed's density scaling of the subgrade (`--subgrade-density F`: its density times F, weight included, as the
 * seed's "as if the subgrade's level carried a constant vertical pressure") is one more row set.
 * Writes docs/upscaling.md and docs/plots/upscaling-*.svg.
 *
 * Options: --scales 1,1.5,2,3,5  --seeds N (packings per elastic test, 1)  --no-elastic (the preset's measured
 * moduli at every scale, public/scenes/reference/pavement.preset-moduli.json)  --time T (0.034)  --steps S
 * --settle F (the fraction of the builder's settling caps, STUDY_SETTLE)  --subgrade-density F (1)
 * --checkpoint K (the step of the checkpoint columns, CHECKPOINT)  --out DIR (docs/)
 * --cache DIR (built roads kept there and reused, keyed by the builders' sources and the road's inputs)
 * --part elastic|road (one half of a scale's work: the moduli, or the road built and loaded; default both)
 * --save FILE (the rows as JSON after each scale, not the report)  --merge A,B,... (the report of saved parts; a
 * scale's elastic and road parts are joined, the layered solution computed here).
 */
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { createHash } from 'node:crypto';
import { join } from 'node:path';
import { loadavg } from 'node:os';
import { pavementScene, PAVEMENT, type BuildStage, type RoadMaterials } from '../src/lab/pavement.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { parseCalibrationSpec, planeStrainTarget, runTrial, type CalibrationSpec } from '../src/lab/calibrate.ts';
import { agreement, AXIS_DEPTHS, calibratedRoad, fromPlaneStrain, PLANE_X, runRoad, withReference, type Calibration, type Road } from './pavement-road.ts';
import { sourcesHash } from '../tools/built-lock.ts';
import { flag, option } from './options.ts';
import { svgPlot } from './svg-plot.ts';

const root = new URL('..', import.meta.url).pathname;
/** Grain sizes of scale 1, as a multiple of the page's road's (its base graded 2-4 cm): about 20,000 discs. */
export const FINEST = 0.3;
/** The study's settling: a quarter of the builder's step caps (docs/upscaling.md "The build": the page's protocol
 * ends its stages at the cap, their ratio still above 1e-3, and a quarter of it gives the same loaded answer at
 * the coarse scales within one road's scatter). */
export const STUDY_SETTLE = 0.25;
/** The step of the checkpoint columns (sigma_yy under tyre A at bb and cc): what the smoke test reproduces. */
export const CHECKPOINT = 300;
const scales = option('--scales', '1,1.5,2,3,5').split(',').map(Number);
const seeds = Number(option('--seeds', '1'));
const elastic = !flag('--no-elastic');
const loadingTime = Number(option('--time', '0.034'));
const fixedSteps = option('--steps', '') === '' ? null : Number(option('--steps', ''));
const settleFraction = Number(option('--settle', String(STUDY_SETTLE)));
const density = Number(option('--subgrade-density', '1'));
const checkpointStep = Number(option('--checkpoint', String(CHECKPOINT)));
const outDir = option('--out', join(root, 'docs'));
const cacheDir = option('--cache', '');
const part = option('--part', 'all');
const saveFile = option('--save', '');
const mergeFiles = option('--merge', '');
const LAYERS = ['asphalt', 'base', 'subgrade'] as const;
type Moduli = Record<string, { modulus: number; poisson: number }>;

/** The calibration spec's packings with every grain size times `grain` (the specimens keep their size; a square
 * lattice keeps at least its rows and columns: its modulus does not depend on them, and the test needs ten discs inside). */
function scaledSpec(spec: CalibrationSpec, grain: number): CalibrationSpec {
  const materials = Object.fromEntries(Object.entries(spec.materials).map(([name, m]) => {
    const p = m.packing;
    const packing = p.kind === 'square'
      ? { ...p, radius: p.radius * grain, rows: Math.max(p.rows, Math.round(p.rows / grain)), columns: Math.max(p.columns, Math.round(p.columns / grain)) }
      : { ...p, curve: p.curve.map(([d, q]) => [d * grain, q] as [number, number]), maxSteps: Math.round(p.maxSteps / grain) };
    return [name, { ...m, packing }];
  }));
  return { ...spec, seeds: spec.seeds.slice(0, seeds), materials };
}

/** A scale's results: the moduli (elastic part), the loaded road and its build (road part). */
interface Row {
  scale: number; grain: number; density: number; settle: number;
  moduli?: Moduli; elasticSeconds?: number;
  road?: Road; scene?: SceneInput; discs?: number; build?: { stages: BuildStage[]; seconds: number; cached: boolean };
  load: string;
}
const key = (r: { scale: number; density: number; settle: number }) => `${r.scale}|${r.density}|${r.settle}`;
const loadNow = () => `load average ${loadavg().map((v) => v.toFixed(1)).join(' ')}`;

/** sigma_yy's agreement along a line of the road's circles (one road: no spread). */
function line(road: Road, names: string[]): { bias: number; rms: number } {
  const a = agreement(names.map((n) => ({ dem: road.dem.get(n)![3], ref: road.reference.get(n)![3], spread: 0 })));
  return { bias: a.bias!, rms: a.rms };
}

/** The road's materials with the subgrade's density times `density`. */
function withDensity(road: RoadMaterials, factor: number): RoadMaterials {
  const sub = road.materials.subgrade;
  return { ...road, materials: { ...road.materials, subgrade: { ...sub, density: sub.density * factor } } };
}

/** A built road, from the cache when it holds one built from the same sources and inputs. */
function buildRoad(road: RoadMaterials, grain: number): { scene: SceneInput; stages: BuildStage[]; seconds: number; cached: boolean } {
  const inputs = JSON.stringify({ seeds: { base: 11, asphalt: 12 }, road, grain, settle: settleFraction, sources: sourcesHash().hash });
  const file = cacheDir === '' ? '' : join(cacheDir, `road-${createHash('sha256').update(inputs).digest('hex').slice(0, 16)}.json`);
  if (file !== '' && existsSync(file)) return { ...JSON.parse(readFileSync(file, 'utf8')), cached: true };
  const t0 = performance.now(), stages: BuildStage[] = [];
  const scene = pavementScene({ base: 11, asphalt: 12 }, road, { grain, settle: settleFraction, log: stages });
  const built = { scene, stages, seconds: (performance.now() - t0) / 1000 };
  if (file !== '') { mkdirSync(cacheDir, { recursive: true }); writeFileSync(file, JSON.stringify(built)); }
  return { ...built, cached: false };
}

type MapKeys = 'checkpoint' | 'dem' | 'reference';
const MAPS: MapKeys[] = ['checkpoint', 'dem', 'reference'];
const toJson = (r: Row) => ({ ...r, road: r.road && { ...r.road, ...Object.fromEntries(MAPS.map((k) => [k, Object.fromEntries(r.road![k])])) } });
const fromJson = (r: ReturnType<typeof toJson>): Row => ({ ...r, road: r.road && ({ ...r.road, ...Object.fromEntries(MAPS.map((k) => [k, new Map(Object.entries(r.road![k] as unknown as Record<string, number[]>))])) } as Road) });

function measureModuli(spec: CalibrationSpec, materials: RoadMaterials, grain: number, scale: number): Moduli {
  const moduli: Moduli = {};
  const s = scaledSpec(spec, grain);
  for (const name of LAYERS) {
    const m = s.materials[name], start = materials.materials[name];
    const p = { normalStiffness: start.normalStiffness!, ratio: start.shearStiffness! / start.normalStiffness! };
    const trial = runTrial(s, m, p, p, 0);
    moduli[name] = { modulus: trial.modulus.mean, poisson: trial.poisson.mean };
    console.log(`scale ${scale}: ${name} E' ${(trial.modulus.mean / 1e6).toFixed(0)} MPa, nu' ${trial.poisson.mean.toFixed(3)} (${trial.discs.toFixed(0)} discs, ${trial.seconds.toFixed(0)} s; target ${(planeStrainTarget(m.target).modulus / 1e6).toFixed(0)}; ${loadNow()})`);
  }
  return moduli;
}

function main(): void {
  const preset: Calibration = JSON.parse(readFileSync(join(root, 'public/scenes/reference/pavement.preset-moduli.json'), 'utf8'));
  if (mergeFiles !== '') {
    const parts = mergeFiles.split(',').flatMap((f) => (JSON.parse(readFileSync(f, 'utf8')) as ReturnType<typeof toJson>[]).map(fromJson));
    const rows = new Map<string, Row>();
    for (const r of parts) rows.set(key(r), { ...rows.get(key(r)), ...Object.fromEntries(Object.entries(r).filter(([, v]) => v !== undefined)) } as Row);
    write([...rows.values()], preset);
    return;
  }
  const materials = withDensity(calibratedRoad(preset).road, density);
  const spec = parseCalibrationSpec(JSON.parse(readFileSync(join(root, 'tools/calibration/pavement.json'), 'utf8')));
  const rows: Row[] = [];
  for (const scale of scales) {
    const grain = FINEST * scale;
    const row: Row = { scale, grain, density, settle: settleFraction, load: '' };
    if (part !== 'road' && elastic) {
      const t0 = performance.now();
      row.moduli = measureModuli(spec, materials, grain, scale);
      row.elasticSeconds = (performance.now() - t0) / 1000;
    }
    if (part !== 'elastic') {
      const built = buildRoad(materials, grain);
      const road = runRoad(`scale ${scale}`, built.scene, null, { time: loadingTime, steps: fixedSteps, checkpoint: checkpointStep });
      const group = built.scene.particles[0];
      Object.assign(row, { road, scene: built.scene, discs: group.kind === 'list' ? group.discs.length : 0, build: { stages: built.stages, seconds: built.seconds, cached: built.cached } });
      console.log(`scale ${scale}: ${row.discs} discs, built in ${built.seconds.toFixed(0)} s${built.cached ? ' (cached)' : ''} (${built.stages.map((s) => `${s.stage} ${s.steps} steps, ratio ${s.ratio?.toPrecision(2)}`).join('; ')}), loaded ${road.steps} steps in ${road.seconds.toFixed(0)} s; ${loadNow()}`);
    }
    row.load = loadNow();
    rows.push(row);
    if (saveFile !== '') writeFileSync(saveFile, JSON.stringify(rows.map(toJson)));
  }
  if (saveFile === '') write(rows, preset);
}

const pct = (v: number) => `${(100 * v).toFixed(0)} %`;
const kPa = (v: number) => (v / 1e3).toFixed(1);
const buildSteps = (r: Row) => r.build!.stages.reduce((s, t) => s + t.steps * t.discs, 0);

type Lines = (r: Row) => Record<'bb' | 'cc' | 'axis', { bias: number; rms: number }>;
/** One road's scatter of sigma_yy along each line at the page's scale, as a fraction of the line's peak (bb, cc and tyre A's axis): the preset's
 * roads, docs/pavement.md as it was before table 3's layers (git 9e6df3b; now `npm run bench:pavement -- --calibration public/scenes/reference/pavement.preset-moduli.json`). */
const SCATTER = { bb: 0.24, cc: 0.45, axis: 0.18 } as const;
const signed = (v: number) => `${v >= 0 ? '+' : ''}${(100 * v).toFixed(0)} %`;

/** The study's line in the work-precision report (docs/speed-vs-error.md, after the pavement's question; bench/accuracy.ts
 * reads it from docs/plots/upscaling.json): the finest road's answers as the reference, and per bar the cheapest scale
 * whose bb, cc and axis biases all lie within it of the finest's. One road a scale: no seed spread. */
function workPrecision(main: Row[], lines: Lines): { after: string; summary: string; section: string[] } {
  const sorted = [...main].sort((a, b) => a.scale - b.scale), ref = sorted[0];
  const cost = (r: Row) => r.discs! * r.road!.steps;
  const gap = (r: Row) => { const a = lines(r), b = lines(ref); return Math.max(...(['bb', 'cc', 'axis'] as const).map((k) => Math.abs(a[k].bias - b[k].bias))); };
  const cell = (tol: number) => {
    const ok = sorted.slice(1).filter((r) => gap(r) <= tol).sort((a, b) => cost(a) - cost(b))[0];
    return ok ? `u = ${ok.scale}: ${(cost(ref) / cost(ok)).toPrecision(2)}x cheaper (largest change ${pct(gap(ok))})` : 'only the finest';
  };
  const l = ref ? lines(ref) : null;
  const summary = ref && l
    ? `| grain upscaling of the pavement: sigma_yy at bb, cc and tyre A's axis against the layered solution (docs/upscaling.md; u = grain scale, ${ref.discs} discs at u = ${ref.scale}) | bb ${signed(l.bb.bias)}, cc ${signed(l.cc.bias)}, axis ${signed(l.axis.bias)} (mean/ref - 1) | - (one road a scale; one road scatters 24 % at bb, 45 % at cc at the page's scale) | ${cell(0.01)} | ${cell(0.05)} | ${cell(0.1)} | - | - |`
    : '';
  return { after: 'pavement-tyre-stress', summary, section: [] };
}

/** The report's sections after the table, their numbers from the rows. */
function prose(rows: Row[], main: Row[], lines: Lines): string[] {
  const out: string[] = [];
  const finest = main.find((r) => r.scale === Math.min(...main.map((m) => m.scale)));
  // the answer: each scale against the reference and against the finest road
  if (finest) {
    const f = lines(finest);
    const each = main.map((r) => {
      const l = lines(r);
      return `scale ${r.scale} (${r.discs} discs, ${(r.discs! * r.road!.steps / (finest.discs! * finest.road!.steps)).toPrecision(2)} of the finest's loading cost): bb ${signed(l.bb.bias)}, cc ${signed(l.cc.bias)}, axis ${signed(l.axis.bias)} (the finest's ${signed(f.bb.bias)}, ${signed(f.cc.bias)}, ${signed(f.axis.bias)})`;
    });
    const beyond = (['bb', 'cc', 'axis'] as const).filter((k) => { const v = main.map((r) => lines(r)[k].bias); return Math.max(...v) - Math.min(...v) > SCATTER[k]; });
    out.push('## Does upscaling keep the answer?', '',
      `sigma_yy's mean/ref - 1 at each scale: ${each.join('; ')}. ` +
      'The cost of a road grows as grain^-3 (discs as grain^-2, the steps of a fixed loading time as grain^-1: dt is proportional to the grain at one stiffness and density). ' +
      'One road a scale: a difference between scales is a finding only where it exceeds one road\'s scatter (24 % of the peak at bb, 45 % at cc at the page\'s scale, the preset\'s roads; smaller at finer scales, where a tyre spans more grains). ' +
      `Across the scales: ${(['bb', 'cc', 'axis'] as const).map((k) => { const v = main.map((r) => lines(r)[k].bias); return `${k} from ${signed(Math.min(...v))} to ${signed(Math.max(...v))}`; }).join(', ')}. ` +
      `So: ${(['bb', 'cc', 'axis'] as const).map((k) => { const v = main.map((r) => lines(r)[k].bias), range = Math.max(...v) - Math.min(...v), sign = v.every((x) => x < 0) ? ', the DEM low at every scale' : v.every((x) => x > 0) ? ', the DEM high at every scale' : ''; return `at ${k} the scales span ${pct(range)}, ${range <= SCATTER[k] ? 'within' : 'more than'} one road's scatter (${pct(SCATTER[k])})${sign}`; }).join('; ')}. ` +
      `${beyond.length === 0 ? 'Upscaling keeps the answer as far as one road a scale can tell' : `Upscaling moves the answer beyond one road's scatter at ${beyond.join(', ')}`}; to tell it more finely needs several roads a scale (docs/pavement.md's five at the page's scale).`, '');
  }
  // the moduli across scales
  const withModuli = main.filter((r) => r.moduli);
  if (withModuli.length > 0) {
    const list = (n: string) => withModuli.map((r) => `${(r.moduli![n].modulus / 1e6).toFixed(0)} (${r.scale})`).join(', ');
    out.push('## The moduli across scales', '',
      `E' (MPa, scale in brackets), one packing a layer: asphalt ${list('asphalt')}; base ${list('base')}; subgrade ${list('subgrade')}. ` +
      'The base and the subgrade have linear contacts only, whose assembly modulus in 2D is k_n over the thickness times a function of the packing, whatever the grain size: what changes between scales is the packing\'s draw. ' +
      'The asphalt\'s parallel bonds are not scale-free: a bond\'s normal stiffness is kb_n times its area 2 lambda R t, so at one kb_n (the preset\'s, at every scale here) the bonds\' share of E\' grows with the grain (PFC\'s rule kb_n = E_c/(R_a + R_b) would keep it); and its creep modulus at 0.034 s scatters by a factor 2 between small packings (docs/calibration.md). ' +
      'Each scale is compared with the layered solution at its own measured moduli, so a modulus that moves with the scale moves the reference with it.', '');
  }
  // the build's protocol and its convergence check
  const check = rows.filter((r) => r.density === 1 && r.settle !== STUDY_SETTLE);
  const finestBuild = finest && !finest.build!.cached ? buildSteps(finest) / finest.build!.seconds : null;
  const stageText = (r: Row) => r.build!.stages.map((t) => `${t.stage}: ${t.steps} steps, ratio ${t.ratio?.toPrecision(2)} at the end`).join('; ');
  out.push('## The build', '',
    'The builder (src/lab/pavement.ts) settles the road in two stages (the layers grown and settled under a servo lid; the asphalt bonded, the lid off), each until the unbalanced-force ratio falls below 1e-3 or 40,000 / grain steps: the same simulated time at every scale (0.17 s), since dt is proportional to the grain. ' +
    `At the page's protocol the stages end at that cap, not at equilibrium (${check.map((r) => `scale ${r.scale}: ${stageText(r)}`).join('; ') || 'no full-protocol row in this report'}), so the cap is the build's cost: at scale 1 two stages of 133,333 steps of about 20,000 discs, 5.3e9 particle-steps${finestBuild ? `, ${(5.3e9 / finestBuild / 3600).toFixed(1)} h at the rate the finest road's build ran here` : ''}. ` +
    `The study builds with ${STUDY_SETTLE} of each cap (--settle), checked against the full caps on the same road at the coarse scales (the same seeds, the same moduli):`, '');
  for (const r of check) {
    const q = main.find((m) => m.scale === r.scale);
    if (!q) continue;
    const a = lines(r), b = lines(q);
    const lastRatio = (x: Row) => x.build!.stages[x.build!.stages.length - 1]?.ratio ?? NaN;
    const moved = Math.max(...(['bb', 'cc', 'axis'] as const).map((k) => Math.abs(a[k].bias - b[k].bias)));
    out.push(`- scale ${r.scale}: full caps bb ${signed(a.bb.bias)}, cc ${signed(a.cc.bias)}, axis ${signed(a.axis.bias)}; ${STUDY_SETTLE} of them ${signed(b.bb.bias)}, ${signed(b.cc.bias)}, ${signed(b.axis.bias)} (build ${buildSteps(r).toExponential(2)} against ${buildSteps(q).toExponential(2)} particle-steps). The ${STUDY_SETTLE} road's stages: ${stageText(q)}. ` +
      `The convergence check: the bonded stage, the one the tyres load, ends at an unbalanced-force ratio of ${lastRatio(q).toPrecision(2)} after ${STUDY_SETTLE} of its cap and ${lastRatio(r).toPrecision(2)} after all of it, so the longer settling does not bring the road nearer rest by that measure (the ratio levels off at a few 1e-3); ` +
      `the loaded answers move by up to ${pct(moved)} of the layered solution between the two builds, ${moved <= 0.24 ? 'within' : 'beyond'} one road's scatter at bb (24 %): the two builds are two draws of the road's force chains, which one road a setting cannot tell from a trend.`);
  }
  out.push('', 'Mass scaling during the pour (the engine\'s `scaling.mass`, gravity divided) is not used: with every time scale the scene\'s own it is a change of the unit of time (docs/model-decisions.md), the same steps to the same state, and the stages end at a step cap; it would only move the servo lid faster per step.', '');
  out.push('Built roads are cached on disk (`--cache bench/.cache/upscaling`, what `npm run bench:upscaling` passes; keyed by the builders\' sources, the materials, the grain and the settling), so a rerun loads the finest road instead of building it again; the build columns give the cost of the build that made it.', '');
  // the seed's density scaling of the subgrade
  const dense = rows.filter((r) => r.density !== 1);
  if (dense.length > 0) {
    out.push('## The subgrade\'s density scaled (the seed\'s)', '',
      'The seed (section 4, after Dondi et al. 2007): "to reduce the computing time the subgrade\'s density was taken higher than the real one; this is the same as loading the subgrade\'s level with a constant vertical pressure". ' +
      'The preset\'s subgrade already weighs 4000 kg/m3 (about twice a soil\'s); these rows multiply it by the factor in the first column, weight included (the seed\'s literal scaling, not the engine\'s `scaling.mass`, which divides gravity).', '');
    for (const r of dense) {
      const q = main.find((m) => m.scale === r.scale);
      if (!q) continue;
      const a = lines(r), b = lines(q);
      out.push(`- scale ${r.scale}, subgrade density x ${r.density}: bb ${signed(a.bb.bias)}, cc ${signed(a.cc.bias)}, axis ${signed(a.axis.bias)} against ${signed(b.bb.bias)}, ${signed(b.cc.bias)}, ${signed(b.axis.bias)} unscaled; the loading took ${r.road!.steps} steps against ${q.road!.steps}${r.road!.steps === q.road!.steps ? ' (the same: the time step is set by the asphalt\'s small stiff grains, not by the subgrade, so a heavier subgrade saves nothing here)' : ''}.`);
    }
    out.push('');
  }
  return out;
}

function write(all: Row[], preset: Calibration): void {
  const rows = all.filter((r) => r.road !== undefined).sort((a, b) => a.density - b.density || a.settle - b.settle || a.scale - b.scale);
  // a scale's moduli are its elastic part's whatever the road's settling or subgrade density (the elastic test is
  // quasi-static: density-free), the preset's where no part measured them
  // (a scale with none of its own, e.g. an elastic part not run to its end, takes the nearest measured scale's, named
  // in its row)
  const measured = new Map(all.filter((r) => r.moduli).map((r) => [r.scale, r.moduli!]));
  const nearest = (scale: number) => [...measured.keys()].sort((a, b) => Math.abs(a - scale) - Math.abs(b - scale) || a - b)[0];
  const moduliFrom = (r: Row): number | null => (r.moduli || measured.has(r.scale) || measured.size === 0 ? null : nearest(r.scale));
  const moduliOf = (r: Row): Moduli => r.moduli ?? measured.get(r.scale) ?? measured.get(moduliFrom(r) ?? NaN) ?? Object.fromEntries(LAYERS.map((n) => [n, preset.calibration[n].achieved]));
  for (const r of rows) {
    if (r.road!.reference.size === 0) {
      const m = moduliOf(r);
      r.road = withReference(r.road!, r.scene!, Object.fromEntries(LAYERS.map((n) => [n, fromPlaneStrain(m[n].modulus, m[n].poisson)])));
    }
  }
  const kA = PLANE_X.map((_, k) => k);
  const lines = (r: Row) => ({ bb: line(r.road!, kA.map((k) => `bb${k}`)), cc: line(r.road!, kA.map((k) => `cc${k}`)), axis: line(r.road!, AXIS_DEPTHS.map((_, k) => `axA${k}`)) });
  mkdirSync(join(outDir, 'plots'), { recursive: true });
  const md = [
    '# The upscaling claim, measured (issue 15, part 4)', '',
    `Written by \`npm run bench:upscaling\` (bench/upscaling.ts; scales ${[...new Set(rows.map((r) => r.scale))].join(', ')}; moduli ${rows.every((r) => r.moduli) ? `measured at each scale by the calibration's elastic test, ${seeds} packing(s) a layer` : 'the preset\'s, measured once, where a row has none of its own'}; loaded ${fixedSteps === null ? `${loadingTime} s` : `${fixedSteps} steps`}). ` +
    `The page's road (src/lab/pavement.ts; the preset's materials, one k_n per layer at every scale) with every grain size times ${FINEST} x scale: scale 1 is the finest. ` +
    'sigma_yy\'s change under the twin tyre (p = 0.8 MPa) against the layered elastic solution with that scale\'s moduli, over the loaded points of each line (as docs/pavement.md: "mean/ref - 1", and the RMS as a fraction of the line\'s peak). One road a scale (placement seeds 11, 12): one road scatters by 24 % of the peak at bb and 45 % at cc at the page\'s scale (the preset\'s roads, whose materials this study scales: `npm run bench:pavement -- --calibration public/scenes/reference/pavement.preset-moduli.json`; docs/pavement.md now reports table 3\'s calibrated roads, a study of their own: docs/calibration.md).', '',
    '| subgrade density x | settle | scale | grain x | discs | E\' asphalt, base, subgrade (MPa) | nu\' | bb | cc | axis of tyre A | loading: particle-steps | loading (s) | build: particle-steps | build (s) | load average | bb, cc under tyre A at step ' + checkpointStep + ' (kPa) |',
    '|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|',
  ];
  for (const r of rows) {
    const m = moduliOf(r), l = lines(r);
    const e = LAYERS.map((n) => (m[n].modulus / 1e6).toFixed(0)).join(', '), nu = LAYERS.map((n) => m[n].poisson.toFixed(2)).join(', ');
    const cp = ['bb', 'cc'].map((p) => kPa(r.road!.checkpoint.get(`${p}${PLANE_X.findIndex((x) => Math.abs(x - 0.8) < 1e-9)}`)?.[3] ?? NaN)).join(', ');
    const from = moduliFrom(r);
    md.push(`| ${r.density} | ${r.settle} | ${r.scale} | ${r.grain.toFixed(2)} | ${r.discs} | ${e}${from === null ? '' : ` (scale ${from}'s)`} | ${nu} | ${pct(l.bb.bias)} (RMS ${pct(l.bb.rms)}) | ${pct(l.cc.bias)} (RMS ${pct(l.cc.rms)}) | ${pct(l.axis.bias)} (RMS ${pct(l.axis.rms)}) | ${(r.discs! * r.road!.steps).toExponential(2)} | ${r.road!.seconds.toFixed(0)} | ${buildSteps(r).toExponential(2)} | ${r.build!.seconds.toFixed(0)} | ${r.load} | ${cp} |`);
  }
  const main = rows.filter((r) => r.density === 1 && r.settle === STUDY_SETTLE);
  const borrowed = [...new Set(rows.filter((r) => moduliFrom(r) !== null).map((r) => `scale ${r.scale} (scale ${moduliFrom(r)}'s)`))];
  if (borrowed.length > 0) md.push('', `Moduli not measured at the row's own scale (its elastic part was not run to its end): ${borrowed.join(', ')}, the nearest measured scale's; its reference is the layered solution with those.`);
  md.push('', ...prose(rows, main, lines));
  const series = (k: 'bb' | 'cc' | 'axis') => ({ name: k, points: main.map((r) => ({ cost: r.discs! * r.road!.steps, error: Math.abs(lines(r)[k].bias), label: `${r.scale}` })) });
  writeFileSync(join(outDir, 'plots/upscaling-error.svg'), svgPlot('|mean/ref - 1| of sigma_yy against the cost', [series('bb'), series('cc'), series('axis')], { xLabel: 'particle-steps of the loading', yLabel: '|mean/ref - 1|' }));
  writeFileSync(join(outDir, 'plots/upscaling.json'), `${JSON.stringify(workPrecision(main, lines), null, 1)}\n`);
  md.push('', '![error against cost](plots/upscaling-error.svg)', '', `Tyre pressure ${PAVEMENT.tyre.pressure / 1e6} MPa.`, '');
  writeFileSync(join(outDir, 'upscaling.md'), md.join('\n'));
  console.log(md.join('\n'));
}

main();
