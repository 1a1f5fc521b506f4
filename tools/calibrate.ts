/**
 * `npm run calibrate -- SPEC.json [--out FILE] [--only NAME,...]`: calibrates each material of the spec
 * (src/lab/calibrate.ts; the format in docs/calibration.md), prints every trial, and writes the materials block
 * (and each material's trials, targets and achieved values with their seed-to-seed spread) as JSON to FILE
 * (default: SPEC's name with .calibrated.json; an existing FILE of the same spec keeps the materials not calibrated
 * this time). A bad spec is refused with each offending field named (exit 2).
 */
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { CalibrationSpecError, calibrateMaterial, parseCalibrationSpec, type MaterialCalibration } from '../src/lab/calibrate.ts';

function main(argv: string[]): number {
  const option = (name: string) => { const k = argv.indexOf(name); return k >= 0 ? argv[k + 1] : undefined; };
  const path = argv.find((a, k) => !a.startsWith('--') && (k === 0 || !argv[k - 1].startsWith('--')));
  if (!path) { console.error('usage: npm run calibrate -- SPEC.json [--out FILE] [--only NAME,...]'); return 2; }
  let spec;
  try {
    spec = parseCalibrationSpec(JSON.parse(readFileSync(path, 'utf8')));
  } catch (e) {
    if (e instanceof CalibrationSpecError || e instanceof SyntaxError) { console.error(`${path}: the spec is refused:\n${e.message}`); return 2; }
    throw e;
  }
  const only = option('--only')?.split(',');
  const names = Object.keys(spec.materials).filter((n) => !only || only.includes(n));
  const unknown = (only ?? []).filter((n) => !(n in spec.materials));
  if (unknown.length > 0) { console.error(`--only: no material ${unknown.join(', ')} in the spec (it has ${Object.keys(spec.materials).join(', ')})`); return 2; }
  const out = option('--out') ?? path.replace(/(\.spec)?\.json$/, '') + '.calibrated.json';
  const results: MaterialCalibration[] = [];
  for (const name of names) {
    const r = calibrateMaterial(spec, name, (line) => console.log(line));
    console.log(`${name}: ${r.note}\n`);
    results.push(r);
  }
  const round = (v: number) => Number(v.toPrecision(6));
  const document = {
    format: 'dem2d-calibration', version: 1, spec: spec.name,
    method: 'elastic biaxial test (src/lab/elastic-test.ts): plane-strain E\', nu\' from the secant between two states; ' +
      'mean and sample standard deviation over the packings (docs/calibration.md)',
    materials: Object.fromEntries(results.map((r) => [r.name, r.material])),
    bonds: Object.fromEntries(results.filter((r) => r.bond).map((r) => [r.name, r.bond])),
    calibration: Object.fromEntries(results.map((r) => [r.name, {
      targetPlaneStrain: { modulus: round(r.target.modulus), poisson: round(r.target.poisson) },
      achieved: {
        modulus: round(r.best.modulus.mean), modulusSpread: round(r.best.modulus.spread),
        poisson: round(r.best.poisson.mean), poissonSpread: round(r.best.poisson.spread),
        packings: r.best.modulus.values.length, discs: Math.round(r.best.discs),
      },
      converged: r.converged, poissonReachable: r.poissonReachable, note: r.note,
      trials: r.trials.map((t) => ({
        round: t.round + 1, normalStiffness: round(t.parameters.normalStiffness), ratio: round(t.parameters.ratio),
        consolidatedAt: { normalStiffness: round(t.network.normalStiffness), ratio: round(t.network.ratio) },
        modulus: round(t.modulus.mean), modulusSpread: round(t.modulus.spread), poisson: round(t.poisson.mean), poissonSpread: round(t.poisson.spread),
        modulusValues: t.modulus.values.map(round), poissonValues: t.poisson.values.map(round), seconds: Number(t.seconds.toFixed(1)),
        census: t.census.map((c) => ({ ...c, coordination: round(c.coordination) })),
        ...(t.firstLoading ? { firstLoading: { modulus: round(t.firstLoading.modulus), poisson: round(t.firstLoading.poisson) } } : {}),
      })),
    }])),
  };
  // an existing calibration file keeps its other materials (a spec calibrated part by part with --only)
  if (existsSync(out)) {
    const old = JSON.parse(readFileSync(out, 'utf8'));
    if (old.format === document.format && old.spec === document.spec) {
      for (const key of ['materials', 'bonds', 'calibration'] as const) Object.assign(document[key], { ...old[key], ...document[key] });
    }
  }
  writeFileSync(out, JSON.stringify(document, null, 1) + '\n');
  console.log(`wrote ${out}`);
  return 0;
}

process.exitCode = main(process.argv.slice(2));
