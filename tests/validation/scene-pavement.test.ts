// The seed's flexible pavement (issue 7, scene 9; seed section 4, Dondi et al. 2007): public/scenes/pavement.json,
// built by src/scenes/builders/pavement.ts. Loaded by a twin tyre (two strips of 0.8 MPa as loads on the surface
// grains), the layers carry the load down; the vertical stress in the circles is compared with the elastic
// half-plane (src/scenes/strip-load.ts); and two roads, their mean against it (the ensemble test below, which reads
// the page's road at 5,000 steps of the same loading run).
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { parseScene } from '../../src/scenes/load.ts';
import type { Scene } from '../../src/scenes/schema.ts';
import { Simulation } from '../../src/engine/simulation.ts';
import { loadRoad, loadRoadAt, LOADING_STEPS, type LoadedRoad } from '../support/pavement.ts';
import { PAVEMENT } from '../../src/lab/pavement.ts';
import { stripVerticalStress } from '../../src/scenes/strip-load.ts';

const scene: Scene = parseScene(JSON.parse(readFileSync(new URL('../../public/scenes/pavement.json', import.meta.url), 'utf8')));
const G = 9.81;

/**
 * Steps of loading for the ensemble: bench/pavement-ensemble.ts measured the RMS deviations at 5,000, 10,000 and
 * 20,000 steps: each road's within 0.03 of its value at 20,000, the four-road mean's 0.199 / 0.201 / 0.198.
 */
const ENSEMBLE_STEPS = 5000;

let road: LoadedRoad;
let sim: Simulation;
/** The ensemble: the page's road at ENSEMBLE_STEPS and the second road (its fixture) loaded as long. */
const roads: LoadedRoad[] = [];
beforeAll(() => {
  const [early, late] = loadRoadAt(scene, [ENSEMBLE_STEPS, LOADING_STEPS]);
  road = late;
  sim = road.sim;
  roads.push(early);
  // the second road (pavementScene({ base: 11, asphalt: 12 })), built by npm run scenes into its fixture
  roads.push(loadRoad(parseScene(JSON.parse(readFileSync(new URL('../fixtures/built/pavement-road2.json', import.meta.url), 'utf8'))), ENSEMBLE_STEPS));
}, 600_000);

/**
 * The vertical force (N) the discs and bonds below a horizontal cut at y0 put on the discs above it, and the vertical
 * force the walls put on the discs above it.
 */
function acrossCut(y0: number): { below: number; walls: number; weight: number; load: number } {
  const d = sim.discs;
  let below = 0, walls = 0, weight = 0, load = 0;
  const pair = (i: number, j: number, fn: number, fs: number) => {
    const dx = d.posX[j] - d.posX[i], dy = d.posY[j] - d.posY[i];
    const L = Math.sqrt(dx * dx + dy * dy);
    const fy = (fn * dy + fs * dx) / L; // on j
    if (d.posY[i] < y0 && d.posY[j] >= y0) below += fy;
    else if (d.posY[j] < y0 && d.posY[i] >= y0) below -= fy;
  };
  const dp = sim.neighbors.discPairs;
  for (let i = 0; i < d.count; i++) {
    for (let k = dp.rowStart[i]; k < dp.rowStart[i + 1]; k++) if (dp.active[k]) pair(i, dp.partner[k], dp.normalForce[k], dp.shearForce[k]);
  }
  const b = sim.bonds!;
  for (let q = 0; q < b.count; q++) if (b.intact[q]) pair(b.first[q], b.second[q], b.appliedN[q], b.appliedS[q]);
  const wp = sim.neighbors.wallPairs;
  const geometry = new Float64Array(4);
  for (let i = 0; i < d.count; i++) {
    if (d.posY[i] < y0) continue;
    weight += d.mass[i] * G;
    load -= d.loadY[i];
    for (let k = wp.rowStart[i]; k < wp.rowStart[i + 1]; k++) {
      if (!wp.active[k]) continue;
      sim.walls.contactGeometry(wp.partner[k], d.posX[i], d.posY[i], geometry);
      walls -= wp.normalForce[k] * geometry[1] + wp.shearForce[k] * geometry[0]; // on the disc: -(F_n n + F_s t)
    }
  }
  return { below, walls, weight, load };
}

describe('the pavement scene', () => {
  it('carries two strips of 0.8 MPa, 0.218 m wide: the loads on the surface grains add up to 2 p w', () => {
    const { pressure, width } = PAVEMENT.tyre;
    let total = 0, loaded = 0;
    for (let i = 0; i < sim.discs.count; i++) if (sim.discs.loadY[i] !== 0) { total -= sim.discs.loadY[i]; loaded++; }
    expect(total / (2 * pressure * width * scene.thickness) - 1).toBeCloseTo(0, 12);
    expect(loaded).toBeGreaterThanOrEqual(16); // spread over the grains of both footprints, not one grain
  });

  it('holds the tyres in equilibrium: across every horizontal cut the layers below carry the load and the weight', () => {
    // Statics of the discs above a cut: what the layers below and the walls give them balances their weight and
    // the tyres' load. At 0.034 s the layers still move a little (the Burgers asphalt creeps): the unbalance is
    // the inertia of the layers above, measured 0.2 % of the load. Tolerance 1 %.
    const surface = scene.profiles[0].surface;
    for (const z of [0.1, 0.2, 0.3, 0.4, 0.5]) {
      const cut = acrossCut(surface - z);
      expect(Math.abs(cut.below + cut.walls - cut.weight - cut.load) / cut.load).toBeLessThan(0.01);
    }
    // the asphalt holds: almost every bond intact under the tyres
    const b = sim.bonds!;
    let broken = 0;
    for (let q = 0; q < b.count; q++) if (!b.intact[q]) broken++;
    expect(broken / b.count).toBeLessThan(0.01);
  });

  it('puts the load into the base: the vertical stress under and between the tyres is compressive at every depth', () => {
    // Statics again, point by point: the load's stress is compression wherever it goes down (a tensile change would
    // mean grains pulled off the base). How close one road comes to the elastic solution is the ensemble test's
    // business (below): one road is one realization of its force chains.
    for (const profile of road.profiles) for (const value of profile) expect(value).toBeGreaterThan(0);
  });

  it("compares with the half-plane's strip solution: p at the surface, Flamant's closed form under the middle", () => {
    // Flamant's strip solution: p just under the middle of a strip; under the middle of a strip of width B = 2b at
    // depth z, sigma_z = (p/pi)(alpha + sin alpha) with alpha = 2 atan(b/z) (Poulos & Davis 1974, eq. 2.3a).
    const strip = [{ from: -0.109, to: 0.109, pressure: 8e5 }];
    expect(stripVerticalStress(strip, 0, 1e-9) / 8e5).toBeCloseTo(1, 9);
    const z = 0.2, alpha = 2 * Math.atan(0.109 / z);
    expect(stripVerticalStress(strip, 0, z) / ((8e5 / Math.PI) * (alpha + Math.sin(alpha)))).toBeCloseTo(1, 12);
  });
});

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

// The pavement against the elastic half-plane (issue 7, scene 9): a small ensemble of roads built the same way
// from other placement seeds (the full ensemble: `npx tsx bench/pavement-ensemble.ts`). A tyre's footprint is
// about nine asphalt grains wide, so in one road the load goes down a few force chains and a circle's stress is
// one draw of them: point by point one road departs from the elastic solution by 19 to 57 % (RMS over the
// profiles' ten points; the page's road 54-57 %). The mean over roads is what an elastic solution describes.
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
