/**
 * Whether the road builds with a calibration file's materials (issue 15; docs/calibration.md "The road with these
 * materials"): src/lab/pavement.ts's pavementScene for each base placement seed (the asphalt's seed + 1), each
 * build stage's steps and unbalanced-force ratio, or the guard's message where a build stops.
 *
 *   npx tsx bench/road-build.ts CALIBRATION.json SEED [...]
 */
import { readFileSync } from 'node:fs';
import { calibratedRoad } from './pavement-road.ts';
import { pavementScene, type BuildStage } from '../src/lab/pavement.ts';

const [file, ...seeds] = process.argv.slice(2);
const { road } = calibratedRoad(JSON.parse(readFileSync(file, 'utf8')));
for (const base of seeds.map(Number)) {
  const log: BuildStage[] = [], t0 = performance.now();
  try {
    const scene = pavementScene({ base, asphalt: base + 1 }, road, { log });
    const discs = scene.particles[0].kind === 'list' ? scene.particles[0].discs.length : 0;
    console.log(`base ${base}: built, ${discs} discs, ${((performance.now() - t0) / 1000).toFixed(0)} s; ${log.map((s) => `${s.stage} ${s.steps} steps (ratio ${s.ratio?.toExponential(1)})`).join(', ')}`);
  } catch (e) {
    console.log(`base ${base}: failed after ${((performance.now() - t0) / 1000).toFixed(0)} s: ${(e as Error).message}`);
  }
}
