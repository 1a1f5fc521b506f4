/**
 * The time step the page's road needs with a calibration file's materials (issue 15, the calibration's cost;
 * docs/calibration.md "The time step"): public/scenes/pavement.json with its materials and its asphalt bond replaced
 * by the file's (the steel walls kept), the auto time step (fraction 0.5 of dt_crit, re-estimated every 20 steps from
 * the contacts) read after 40 steps, against the preset's; and the steps a loading of 0.034 s takes at each.
 *
 *   npx tsx tools/calibration/road-timestep.ts CALIBRATION.json [...]
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { Simulation } from '../../src/engine/simulation.ts';
import { parseScene } from '../../src/scenes/load.ts';
import type { SceneInput } from '../../src/scenes/schema.ts';

const root = new URL('../..', import.meta.url).pathname;
const preset: SceneInput = JSON.parse(readFileSync(join(root, 'public/scenes/pavement.json'), 'utf8'));

function timeStep(scene: SceneInput): { dt: number; discs: number } {
  const sim = new Simulation(parseScene(scene));
  for (let k = 0; k < 40; k++) sim.step();
  return { dt: sim.dt, discs: sim.discs.count };
}

function withCalibration(file: string): SceneInput {
  const cal = JSON.parse(readFileSync(file, 'utf8'));
  const scene: SceneInput = structuredClone(preset);
  scene.materials = { ...scene.materials, ...cal.materials };
  if (cal.bonds?.asphalt) scene.bonds = [{ ...cal.bonds.asphalt, materials: ['asphalt'] }];
  return scene;
}

const base = timeStep(preset);
const loading = 0.034;
console.log(`preset: dt ${base.dt.toExponential(3)} s, ${base.discs} discs, 0.034 s of loading = ${Math.ceil(loading / base.dt)} steps`);
for (const file of process.argv.slice(2)) {
  const r = timeStep(withCalibration(file));
  console.log(`${file}: dt ${r.dt.toExponential(3)} s (${(base.dt / r.dt).toFixed(2)} times smaller), 0.034 s of loading = ${Math.ceil(loading / r.dt)} steps`);
}
