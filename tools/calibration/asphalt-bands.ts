/**
 * Where a bonded specimen of the calibration's asphalt gives (docs/calibration.md "Table 3", the weak packings): the
 * elastic test's creep step (tools/calibration/table3-check.json's asphalt: the calibrated parameters, 1 MPa for
 * 0.034 s) on the packings of the given seeds, and the vertical strain of each 5 cm band of the specimen (from the
 * mean vertical displacement of the discs in it), with the bonds intact before and after.
 *
 *   npx tsx tools/calibration/asphalt-bands.ts SEED [...]
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseCalibrationSpec, specimenSources, trialMaterial } from '../../src/lab/calibrate.ts';
import { elasticTestScene } from '../../src/lab/elastic-test.ts';
import { consolidatedSpecimen } from '../../src/lab/biaxial.ts';
import { Simulation } from '../../src/engine/simulation.ts';
import { parseScene } from '../../src/scenes/load.ts';

const root = new URL('../..', import.meta.url).pathname;
const spec = parseCalibrationSpec(JSON.parse(readFileSync(join(root, 'tools/calibration/table3-check.json'), 'utf8')));
const m = spec.materials.asphalt;
const p = { normalStiffness: m.material.normalStiffness!, ratio: m.material.shearStiffness! / m.material.normalStiffness! };
const options = { confining: m.confining, targetModulus: 2.507e9, stressSteps: [0, m.stressSteps[1] * m.confining] as [number, number], loadingTime: m.loadingTime!, ratio: 1e-5, maxSteps: 300_000 };
const BAND = 0.05, LID = 2;
for (const seed of process.argv.slice(2).map(Number)) {
  const source = specimenSources({ ...spec, seeds: [seed] }, m, p)[0];
  if (source.kind !== 'grading') throw new Error('a graded packing');
  const { burgers: _, ...linear } = source.material!;
  const con = consolidatedSpecimen({ ...source.spec, wallFriction: 0, material: { ...linear, friction: source.friction }, gain: 0.5 / Math.sqrt(options.targetModulus * m.material.density) });
  const d0 = con.discs;
  const discs = Array.from({ length: d0.count }, (_, i) => ({ x: d0.posX[i], y: d0.posY[i], radius: d0.radius[i] }));
  const sim = new Simulation(parseScene(elasticTestScene({ discs, width: con.walls.startX[1], height: con.walls.startY[LID] }, trialMaterial(m, p), options)));
  const b = sim.bonds!, d = sim.discs;
  const intact = () => { let n = 0; for (let k = 0; k < b.count; k++) n += b.intact[k]; return n; };
  for (let n = 0; n < options.maxSteps; n++) { sim.step(null, false, options.ratio); if (n > 2000 && sim.ratio !== null && sim.ratio < options.ratio) break; }
  const y0 = Float64Array.from(d.posY), before = intact();
  sim.walls.servoStress[LID] = options.confining + options.stressSteps[1];
  const end = sim.time + options.loadingTime;
  while (sim.time < end) sim.step();
  const H = sim.walls.startY[LID], bands = Math.floor(con.walls.startY[LID] / BAND);
  const sum = new Float64Array(bands), count = new Float64Array(bands);
  for (let i = 0; i < d.count; i++) { const k = Math.min(bands - 1, Math.floor(y0[i] / BAND)); sum[k] += d.posY[i] - y0[i]; count[k]++; }
  const u = Array.from(sum, (s, k) => s / count[k]);
  const strain = u.slice(1).map((v, k) => -(v - u[k]) / BAND);
  console.log(`seed ${seed}: ${d.count} discs, bonds ${before} -> ${intact()}, lid ${(H).toFixed(5)} m; vertical strain per 5 cm band from the floor up (1e-4): ${strain.map((e) => (e * 1e4).toFixed(1)).join(' ')}`);
}
