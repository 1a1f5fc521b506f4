/**
 * The seed's comparison (issue 15, part 3; `npm run bench:pavement`): DEM roads built with calibrated materials
 * (src/lab/pavement.ts; the materials and their measured plane-strain moduli from a calibration file, npm run
 * calibrate) loaded by the twin tyre, against the layered elastic solution of the same box with those moduli
 * (tools/pavement-reference.py, reference/elastic/layered.py). Measurement circles across planes aa (below the
 * surface), bb (asphalt/base) and cc (base/subgrade) and along the axis of tyre A and the twin's centre line; the
 * change of stress the load makes, mean and spread over the roads; the surface's deflection bowl. Writes
 * docs/pavement.md and docs/plots/pavement-*.svg.
 * Options: --calibration FILE (tools/calibration/table3.calibrated.json: the layers calibrated to table 3 as far as
 * they go, docs/calibration.md; the preset's materials, measured: public/scenes/reference/pavement.preset-moduli.json)  --roads N (5; base seeds 11, 21,
 * ..., asphalt seed base + 1)  --bases LIST (the base seeds instead: 11,21,31,41,61)  --time T (s of loading, 0.034)  --steps S (instead of --time)  --out DIR (docs/)
 * --built FILE (the first road read as built, not built: tests/fixtures/built/pavement-table3-road.json).
 * About 2 min per road on this machine (its build and its loading).
 */
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pavementScene, PAVEMENT } from '../src/lab/pavement.ts';
import { TABLE3_ROAD } from '../src/lab/index.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { agreement, AXES, AXIS_DEPTHS, calibratedRoad, CHECKPOINT, COMPONENTS, kPa, mean, percent, PLANE_X, PLANES, sd, stats, TYRE_A, type Calibration, type Road, runRoad } from './pavement-road.ts';
import { option } from './options.ts';
import { svgLines } from './svg-plot.ts';

const root = new URL('..', import.meta.url).pathname;
const calibrationFile = option('--calibration', join(root, 'tools/calibration/table3.calibrated.json'));
const roadCount = Number(option('--roads', '5'));
/** The roads' base placement seeds (each road's asphalt seed is base + 1): --bases LIST, default 11, 21, ... (--roads of them). */
const baseSeeds = option('--bases', '') === '' ? Array.from({ length: roadCount }, (_, k) => 11 + 10 * k) : option('--bases', '').split(',').map(Number);
/** Loading: for `--time` seconds (default 0.034 s, the preset's 20,000 steps; the asphalt's Burgers modulus is
 * calibrated at this loading time), or for `--steps` steps when given. */
const loadingTime = Number(option('--time', '0.034'));
const fixedSteps = option('--steps', '') === '' ? null : Number(option('--steps', ''));
const outDir = option('--out', join(root, 'docs'));
/** --built FILE: the first road as built already (tests/fixtures/built/pavement-table3-road.json, `npm run scenes`:
 * base seed 11 with the default calibration's materials), read instead of built again; the report's smoke uses it. */
const builtFirst = option('--built', '');
// the built road is the fixture's (its calibration, its seeds): refused for other roads rather than run as theirs
if (builtFirst !== '' && (calibrationFile !== join(root, TABLE3_ROAD.calibration) || baseSeeds[0] !== TABLE3_ROAD.seeds.base)) {
  throw new Error(`--built: the built road is base ${TABLE3_ROAD.seeds.base} of ${TABLE3_ROAD.calibration}; it needs that calibration and ${TABLE3_ROAD.seeds.base} as the first base seed`);
}

function main(): void {
  const cal: Calibration = JSON.parse(readFileSync(calibrationFile, 'utf8'));
  const { road, moduli } = calibratedRoad(cal);
  const roads: Road[] = [];
  for (const base of baseSeeds) {
    const t0 = performance.now();
    const built = base === baseSeeds[0] && builtFirst !== '' ? (JSON.parse(readFileSync(builtFirst, 'utf8')) as SceneInput) : pavementScene({ base, asphalt: base + 1 }, road);
    const r = runRoad(`base ${base}, asphalt ${base + 1}`, built, moduli, { time: loadingTime, steps: fixedSteps, checkpoint: CHECKPOINT });
    console.log(`road ${r.name}: built and loaded in ${((performance.now() - t0) / 1000).toFixed(0)} s`);
    roads.push(r);
  }
  mkdirSync(join(outDir, 'plots'), { recursive: true });
  const md: string[] = [];
  const p = PAVEMENT.tyre.pressure;
  md.push('# The pavement against the layered elastic solution (issue 15, part 3)', '',
    `Written by \`npm run bench:pavement\` (bench/pavement-compare.ts; ${roads.length} roads, loaded ${fixedSteps === null ? `for ${loadingTime} s` : `${fixedSteps} steps`}: ${roads[0].steps} steps, ${roads[0].time.toFixed(4)} s in the first road). ` +
    'The seed\'s question (Dondi et al. 2007, seed section 4): how do the DEM results and layered elastic theory relate? ' +
    'Here in 2D: DEM roads built by src/lab/pavement.ts with the materials of `' + calibrationFile.replace(root, '') + '` (their moduli measured by the calibration\'s elastic biaxial test, npm run calibrate; docs/calibration.md), ' +
    'each loaded by the twin tyre (two strips of 0.8 MPa, 0.218 m wide, 0.10 m apart); the change of stress the load makes in measurement circles, ' +
    'against the layered solution of the same box (rigid floor, side rollers; reference/elastic/layered.py) with those moduli, ' +
    'averaged over the same circles. Stresses compression positive, y up; sigma_xy = -tau_xz of the layered module.', '',
    '## The moduli', '', '| layer | target E\', nu\' (table 3, plane strain) | measured E\' (MPa) | nu\' | the reference\'s E (MPa), nu |', '|---|---|---|---|---|');
  for (const n of ['asphalt', 'base', 'subgrade']) {
    const c = cal.calibration[n];
    md.push(`| ${n} | ${(c.targetPlaneStrain.modulus / 1e6).toFixed(0)} MPa, ${c.targetPlaneStrain.poisson.toFixed(3)} | ${(c.achieved.modulus / 1e6).toFixed(0)} +- ${(c.achieved.modulusSpread / 1e6).toFixed(0)} | ${c.achieved.poisson.toFixed(3)} +- ${c.achieved.poissonSpread.toFixed(3)} | ${(moduli[n][0] / 1e6).toFixed(0)}, ${moduli[n][1].toFixed(3)} |`);
  }
  // why nu' above 1/3 is reachable (issue 15's calibration; the numbers from docs/calibration.md's "Table 3" and the runs of tools/calibration/)
  md.push('', '**Is table 3\'s nu\' out of reach?** A reading went: an isotropic packing of linear contacts deforming uniformly (the affine, Voigt estimate: every contact displaced as the mean strain says, no rotation) has, in plane strain, nu\' = (k_n - k_s)/(3 k_n + k_s) = (1 - r)/(3 + r) <= 1/3 (r = K_s/K_n), so table 3\'s nu\' of 0.54-0.89 (nu of 0.35-0.47) would be unreachable. The formula is right but it bounds the affine estimate, not the packing: Agnolin & Kruyt (2008, "On the elastic moduli of two-dimensional assemblies of disks: relevance and modeling of fluctuations in particle displacements and rotations", Int. J. Solids Struct.; arXiv:0711.2894) measure 2D disc assemblies of constant k_n, k_t and find the uniform-strain moduli inaccurate because of large fluctuations of the grains\' displacements and rotations, which relax the assembly (its shear modulus most, the more so at few contacts per grain and small k_t/k_n); Elias ("Elastic properties of isotropic discrete systems: connections between geometric structure and Poisson\'s ratio", Int. J. Solids Struct.; arXiv:1907.05777) derives the affine limits of isotropic discrete models and finds the real restriction less severe than derived. In 2D nu\' = (K - G)/(K + G) with K, G the area bulk and shear moduli: the only bound is -1 < nu\' < 1, and nu\' tends to 1 as G/K falls. Measured here (the calibration\'s elastic test, docs/calibration.md "Table 3"): nu\' rises as r falls, 0.686 +- 0.067 for the preset\'s base at r = 0.0875 (affine 0.296), 0.804 +- 0.079 at r = 0.005 (affine 0.331), and table 3\'s 0.818 is met at r = 0.005, k_n 8e9 N/m: 0.819 +- 0.056 over 5 packings (tools/calibration/probe-8e9.json). The reading is refuted for the granular layers. What is out of reach there is E\' with it: 53.6 +- 22 MPa at that k_n, and on packings consolidated at their own k_n E\' grows only as k_n^0.56 (21.6 MPa at 1.6e9) while nu\' rises further, so table 3\'s 1003 MPa and 0.818 are not had together this way. The bonded asphalt (bonds within 1.5 mm, read under a 0.1 MPa step that breaks none) reaches both on its five calibration packings (2508 +- 332 MPa, 0.521 +- 0.080 at r = 0.042) and E\' on five others (2398 +- 171 MPa, -4.3 %), not nu\' there (0.585 +- 0.060, +0.046; docs/calibration.md). The reading holds only where the packing has no such freedom: the subgrade, two rows of a square lattice, has nu\' = 0 whatever r (a lattice loaded along its axes: no isotropic formula applies, tests/validation/calibrate.test.ts).');
  md.push('', '## Across the planes', '', `Circles every 0.1 m from x = 0.4 to 1.6 m (tyres at ${TYRE_A.toFixed(3)} and ${(PAVEMENT.width - TYRE_A).toFixed(3)} m). ` +
    '"mean/ref - 1": the DEM\'s mean over roads summed over the loaded points (where the reference exceeds 10 % of its peak on the line) against the reference\'s; ' +
    '"RMS": the RMS of (DEM mean - reference) over all points, "spread": the mean standard deviation over the roads (one road\'s scatter; the mean\'s is this over sqrt ' + roads.length + '), both as fractions of the reference\'s peak on the line (at least 0.05 p). ' +
    'The shear changes sign along a line: its sum means nothing, its RMS does.', '',
    '| plane | component | mean/ref - 1 | RMS / peak | spread / peak | reference peak (kPa) |', '|---|---|---|---|---|---|');
  const summary: string[] = [];
  for (const plane of PLANES) {
    for (const [label, j, what] of COMPONENTS) {
      const pts = PLANE_X.map((_, k) => stats(roads, `${plane.name}${k}`, j));
      const a = agreement(pts, label === 'sigma_xy');
      md.push(`| ${plane.name} (${plane.what}) | ${label} (${what}) | ${percent(a.bias)} | ${percent(a.rms)} | ${percent(a.spread)} | ${kPa(Math.max(...pts.map((q) => Math.abs(q.ref))))} |`);
      if (label === 'sigma_yy') summary.push(`${plane.name}: ${percent(a.bias)} (RMS ${percent(a.rms)})`);
      if (label !== 'sigma_xy') {
        const file = `plots/pavement-${plane.name}-${label}.svg`;
        writeFileSync(join(outDir, file), svgLines(`${label} across ${plane.name}`, 'x (m)', PLANE_X, [
          { label: `DEM (${roads.length} roads)`, colour: '#1f77b4', y: pts.map((q) => q.dem / 1e3), spread: pts.map((q) => q.spread / 1e3) },
          { label: 'layered elastic', colour: '#d62728', y: pts.map((q) => q.ref / 1e3), dashed: true },
        ]));
      }
    }
  }
  for (const plane of PLANES) md.push('', `![sigma_yy across ${plane.name}](plots/pavement-${plane.name}-sigma_yy.svg) ![sigma_xx across ${plane.name}](plots/pavement-${plane.name}-sigma_xx.svg)`);
  md.push('', '## Along the axes', '', 'Circles every 5 cm of depth from 5 cm to 0.50 m, radius 4 cm.', '', '| axis | component | mean/ref - 1 | RMS / peak | spread / peak | reference peak (kPa) |', '|---|---|---|---|---|---|');
  for (const axis of AXES) {
    for (const [label, j, what] of COMPONENTS) {
      const pts = AXIS_DEPTHS.map((_, k) => stats(roads, `${axis.key}${k}`, j));
      const a = agreement(pts, label === 'sigma_xy');
      md.push(`| ${axis.name} (x = ${axis.x.toFixed(3)} m) | ${label} (${what}) | ${percent(a.bias)} | ${percent(a.rms)} | ${percent(a.spread)} | ${kPa(Math.max(...pts.map((q) => Math.abs(q.ref))))} |`);
      const file = `plots/pavement-${axis.key}-${label}.svg`;
      writeFileSync(join(outDir, file), svgLines(`${label} along the ${axis.name}`, 'depth (m)', AXIS_DEPTHS, [
        { label: `DEM (${roads.length} roads)`, colour: '#1f77b4', y: pts.map((q) => q.dem / 1e3), spread: pts.map((q) => q.spread / 1e3) },
        { label: 'layered elastic', colour: '#d62728', y: pts.map((q) => q.ref / 1e3), dashed: true },
      ]));
    }
    md.push('', ...COMPONENTS.map(([label]) => `![${label} along the ${axis.name}](plots/pavement-${axis.key}-${label}.svg)`));
  }
  // the deflection bowl: each road's surface grains binned at 5 cm
  const bins = new Map<number, { dem: number[]; ref: number[] }>();
  for (const r of roads) for (const b of r.bowl) {
    const k = Math.round(b.x / 0.05);
    const e = bins.get(k) ?? { dem: [], ref: [] };
    e.dem.push(b.dem); e.ref.push(b.reference); bins.set(k, e);
  }
  const bx = [...bins.keys()].sort((a, b) => a - b);
  const bowlDem = bx.map((k) => mean(bins.get(k)!.dem) * 1e3), bowlRef = bx.map((k) => mean(bins.get(k)!.ref) * 1e3);
  writeFileSync(join(outDir, 'plots/pavement-bowl.svg'), svgLines('surface deflection bowl', 'x (m)', bx.map((k) => k * 0.05), [
    { label: `DEM (${roads.length} roads)`, colour: '#1f77b4', y: bowlDem, spread: bx.map((k) => sd(bins.get(k)!.dem) * 1e3) },
    { label: 'layered elastic', colour: '#d62728', y: bowlRef, dashed: true },
  ], 'u_y (mm)'));
  const under = bx.map((k, q) => ({ x: k * 0.05, q })).filter(({ x }) => Math.abs(x - TYRE_A) < 0.1 || Math.abs(x - (PAVEMENT.width - TYRE_A)) < 0.1);
  const bowlRatio = under.reduce((s, { q }) => s + bowlDem[q], 0) / under.reduce((s, { q }) => s + bowlRef[q], 0);
  md.push('', '## Surface deflection bowl', '', `The settlement of the highest asphalt grain of each 5 cm column (mean over roads) against u_y at the surface. ` +
    `Under the tyres (within 0.1 m of their centres) the DEM settles ${bowlRatio.toFixed(2)} times the layered solution's ` +
    `(${(-mean(under.map(({ q }) => bowlDem[q]))).toFixed(3)} mm against ${(-mean(under.map(({ q }) => bowlRef[q]))).toFixed(3)} mm).`, '', '![deflection bowl](plots/pavement-bowl.svg)');
  md.push('', '## Per road', '', `The vertical stress change at the circle under tyre A at bb and cc (kPa), each road (the draw of force chains one road is), after the loading and after ${CHECKPOINT} steps (deterministic: tests/validation/pavement-bench-smoke.test.ts loads the first road, as npm run scenes built it into tests/fixtures/built/, and checks these to the printed digit).`, '', `| road | bb under tyre A | cc under tyre A | bb at ${CHECKPOINT} steps | cc at ${CHECKPOINT} steps | s of loading |`, '|---|---|---|---|---|---|');
  const kA = PLANE_X.findIndex((x) => Math.abs(x - TYRE_A) < 0.05);
  const at = (m: Map<string, number[]>, name: string) => (m.has(name) ? kPa(m.get(name)![3]) : '-');
  for (const r of roads) md.push(`| ${r.name} | ${at(r.dem, `bb${kA}`)} | ${at(r.dem, `cc${kA}`)} | ${at(r.checkpoint, `bb${kA}`)} | ${at(r.checkpoint, `cc${kA}`)} | ${r.seconds.toFixed(0)} |`);
  const spreadOf = (plane: string) => agreement(PLANE_X.map((_, k) => stats(roads, `${plane}${k}`, 3))).spread;
  const bias = (plane: string) => Math.abs(agreement(PLANE_X.map((_, k) => stats(roads, `${plane}${k}`, 3))).bias!);
  md.push('', '## The seed\'s finding', '', `Summary (sigma_yy, mean/ref - 1 over the loaded points): ${summary.join('; ')}. p = ${p / 1e6} MPa. ` +
    `The seed (Dondi et al. 2007) found the best agreement at bb and a worse one at cc: here the vertical stress agrees ${bias('bb') < bias('cc') ? 'better at bb than at cc, as in the seed' : 'better at cc than at bb, unlike the seed'} ` +
    `(${(100 * bias('bb')).toFixed(0)} % against ${(100 * bias('cc')).toFixed(0)} %). But one road scatters by ${percent(spreadOf('bb'))} of the peak at bb and ${percent(spreadOf('cc'))} at cc ` +
    `(the base's force chains: a tyre is about seven base grains wide), so the mean of ${roads.length} roads is known to about ${percent(spreadOf('bb') / Math.sqrt(roads.length))} and ${percent(spreadOf('cc') / Math.sqrt(roads.length))}: ` +
    'the ranking is within that scatter; what does hold is the seed\'s reason, the scatter of the granular layers growing with depth.', '');
  writeFileSync(join(outDir, 'pavement.md'), md.join('\n'));
  console.log(md.join('\n'));
}

main();
