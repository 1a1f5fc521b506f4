/**
 * The pavement against the elastic half-plane over an ensemble of roads (issue 7, scene 9; the test
 * tests/validation/scene-pavement.test.ts runs a smaller ensemble): the page's road and roads built the
 * same way from other placement seeds, each loaded LOADING_STEPS steps; printed per road and for the mean over
 * roads, the RMS over the profiles' ten points of (DEM / half-plane - 1), also at checkpoints of the loading run.
 * Options: --bases 11,21,31,41,51,61 (one road per base seed, asphalt seed base + 1)  --checkpoints 5000,10000,20000
 * Takes about 40 s per built road on this machine.
 */
import { readFileSync } from 'node:fs';
import { parseScene } from '../src/scenes/load.ts';
import { pavementScene } from '../src/lab/pavement.ts';
import { measureCircles } from '../src/engine/measure.ts';
import { Simulation } from '../src/engine/simulation.ts';
import type { Scene } from '../src/scenes/schema.ts';
import { option } from './options.ts';

const bases = option('--bases', '11,21,31,41,51,61').split(',').filter((s) => s !== '').map(Number);
const checkpoints = option('--checkpoints', '5000,10000,20000').split(',').map(Number);

interface Road { name: string; profiles: number[][][]; references: number[][] }

/** A road's sigma_yy change per profile point at each checkpoint (Pa), and the half-plane's. */
function load(name: string, scene: Scene): Road {
  const sim = new Simulation(scene);
  const before = measureCircles(sim);
  const profiles: number[][][] = [];
  for (let n = 1; n <= checkpoints[checkpoints.length - 1]; n++) {
    sim.step();
    if (!checkpoints.includes(n)) continue;
    const after = measureCircles(sim);
    const change = (c: string) => after.find((m) => m.name === c)!.stress[3] - before.find((m) => m.name === c)!.stress[3];
    profiles.push(scene.profiles.map((p) => p.points.map((names) => names.reduce((s, c) => s + change(c), 0) / names.length)));
  }
  return { name, profiles, references: scene.profiles.map((p) => p.reference!.values) };
}

function rms(set: Road[], checkpoint: number): number {
  let sum = 0, count = 0;
  set[0].references.forEach((profile, q) => profile.forEach((_, k) => {
    const dem = set.reduce((s, r) => s + r.profiles[checkpoint][q][k], 0);
    const elastic = set.reduce((s, r) => s + r.references[q][k], 0);
    sum += (dem / elastic - 1) ** 2;
    count++;
  }));
  return Math.sqrt(sum / count);
}

const roads: Road[] = [];
const page = parseScene(JSON.parse(readFileSync(new URL('../public/scenes/pavement.json', import.meta.url), 'utf8')));
let t0 = performance.now();
roads.push(load('page (2007, 2014)', page));
console.log(`road page loaded in ${((performance.now() - t0) / 1000).toFixed(0)} s`);
for (const base of bases) {
  t0 = performance.now();
  roads.push(load(`base ${base}, asphalt ${base + 1}`, parseScene(pavementScene({ base, asphalt: base + 1 }))));
  console.log(`road ${base} built and loaded in ${((performance.now() - t0) / 1000).toFixed(0)} s`);
}
console.log(`\nRMS over the ten profile points of (DEM / half-plane - 1), at ${checkpoints.join(' / ')} steps of loading`);
for (const r of roads) console.log(`${r.name.padEnd(24)} ${checkpoints.map((_, c) => rms([r], c).toFixed(3)).join('  ')}`);
for (let n = 2; n <= roads.length; n++) {
  console.log(`mean of the first ${String(n).padEnd(2)}     ${checkpoints.map((_, c) => rms(roads.slice(0, n), c).toFixed(3)).join('  ')}`);
}
