// The pavement against the elastic half-plane (issue 7, scene 9): a small ensemble of roads built the same way
// from other placement seeds (the full ensemble: `npx tsx bench/pavement-ensemble.ts`). A tyre's footprint is
// about nine asphalt grains wide, so in one road the load goes down a few force chains and a circle's stress is
// one draw of them: point by point one road departs from the elastic solution by 19 to 57 % (RMS over the
// profiles' ten points; the page's road 54-57 %). The mean over roads is what an elastic solution describes.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { parseScene } from '../../src/scenes/load.ts';
import { loadRoad, type LoadedRoad } from '../support/pavement.ts';

/**
 * Steps of loading for the ensemble: bench/pavement-ensemble.ts measured the RMS deviations at 5,000, 10,000 and
 * 20,000 steps: each road's within 0.03 of its value at 20,000, the four-road mean's 0.199 / 0.201 / 0.198.
 */
const ENSEMBLE_STEPS = 5000;

const roads: LoadedRoad[] = [];
beforeAll(() => {
  roads.push(loadRoad(parseScene(JSON.parse(readFileSync(new URL('../../public/scenes/pavement.json', import.meta.url), 'utf8'))), ENSEMBLE_STEPS));
  // the second road (pavementScene({ base: 11, asphalt: 12 })), built by npm run scenes into its fixture
  roads.push(loadRoad(parseScene(JSON.parse(readFileSync(new URL('../fixtures/built/pavement-road2.json', import.meta.url), 'utf8'))), ENSEMBLE_STEPS));
}, 600_000);

/** RMS over the profiles' points of (mean of the roads' values) / (mean of their references) - 1. */
function rmsDeviation(set: LoadedRoad[]): number {
  let sum = 0, count = 0;
  set[0].profiles.forEach((profile, q) => profile.forEach((_, k) => {
    const dem = set.reduce((s, r) => s + r.profiles[q][k], 0);
    const elastic = set.reduce((s, r) => s + r.references[q][k], 0);
    sum += (dem / elastic - 1) ** 2;
    count++;
  }));
  return Math.sqrt(sum / count);
}

describe('the pavement, two roads', () => {
  it('the mean over roads follows the half-plane under and between the tyres (RMS within 30 %)', () => {
    // Expected: Flamant's strip solution (src/scenes/strip-load.ts) averaged over each circle. Tolerance 30 % RMS
    // over the ten points: the half-plane leaves out the layers (a stiff top layer spreads the load: Burmister,
    // Odemark; 10 to 20 % lower under the load at these depths) and the rigid floor 0.58 m down, about 15 %, and
    // two roads leave a sampling error of about 18 % per point (the roads' spread, about 25 % per point, over
    // sqrt 2): together sqrt(15^2 + 18^2) = 23 %. Measured: 23 % (bench/pavement-ensemble.ts; four roads 20 %,
    // seven 17 %).
    const ensemble = rmsDeviation(roads);
    expect(ensemble).toBeLessThan(0.3);
    // and averaging is what brings it there: the roads one by one depart further, on average (measured 0.39:
    // 0.565 and 0.220)
    const single = roads.map((r) => rmsDeviation([r]));
    expect(single.reduce((a, b) => a + b) / single.length).toBeGreaterThan(ensemble);
  });
});
