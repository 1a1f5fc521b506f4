// The pavement against the elastic half-plane (issue 7, scene 9): an ensemble of roads built the same way from
// other placement seeds. A tyre's footprint is about nine asphalt grains wide, so in one road the load goes down a
// few force chains and a circle's stress is one draw of them: point by point one road departs from the elastic
// solution by 19 to 54 % (RMS over the profiles' ten points; the page's road 54 %). The mean over roads is what an elastic solution describes.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { parseScene } from '../src/scenes/load.ts';
import { pavementScene } from '../src/scenes/builders/pavement.ts';
import { loadRoad, LOADING_STEPS, type LoadedRoad } from './support/pavement.ts';

const roads: LoadedRoad[] = [];
beforeAll(() => {
  roads.push(loadRoad(parseScene(JSON.parse(readFileSync(new URL('../public/scenes/pavement.json', import.meta.url), 'utf8'))), LOADING_STEPS));
  for (const base of [11, 21, 31]) roads.push(loadRoad(parseScene(pavementScene({ base, asphalt: base + 1 })), LOADING_STEPS));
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

describe('the pavement, four roads', () => {
  it('the mean over roads follows the half-plane under and between the tyres (RMS within 30 %)', () => {
    // Expected: Flamant's strip solution (src/scenes/strip-load.ts) averaged over each circle. Tolerance 30 % RMS
    // over the ten points: the half-plane leaves out the layers (a stiff top layer spreads the load: Burmister,
    // Odemark; 10 to 20 % lower under the load at these depths) and the rigid floor 0.58 m down, and four roads
    // leave a sampling error of about 12 % per point (the roads' spread, about 25 % per point, over sqrt 4).
    // Measured: 20 % (seven roads: 17 %; under the tyres 0.78 to 0.93 of the half-plane, between 0.72 to 1.15).
    const ensemble = rmsDeviation(roads);
    expect(ensemble).toBeLessThan(0.3);
    // and averaging is what brings it there: the roads one by one depart further, on average (measured 0.32:
    // 0.54, 0.22, 0.19, 0.32)
    const single = roads.map((r) => rmsDeviation([r]));
    expect(single.reduce((a, b) => a + b) / single.length).toBeGreaterThan(ensemble);
  });
});
