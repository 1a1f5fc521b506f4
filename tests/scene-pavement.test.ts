// The seed's flexible pavement (issue 7, scene 9; seed section 4, Dondi et al. 2007): public/scenes/pavement.json,
// built by src/scenes/builders/pavement.ts. Loaded by a twin tyre (two strips of 0.8 MPa as loads on the surface
// grains), the layers carry the load down; the vertical stress in the circles is compared with the elastic
// half-plane (src/scenes/strip-load.ts).
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { parseScene } from '../src/scenes/load.ts';
import type { Scene } from '../src/scenes/schema.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { measureCircles, type Measurement } from '../src/engine/measure.ts';
import { PAVEMENT, PROFILE_DEPTHS } from '../src/scenes/builders/pavement.ts';
import { stripVerticalStress } from '../src/scenes/strip-load.ts';

const scene: Scene = parseScene(JSON.parse(readFileSync(new URL('../public/scenes/pavement.json', import.meta.url), 'utf8')));
const G = 9.81;
/** Steps of loading: 0.034 s, three times the slowest layer's settling under the load (the circles change by
 * under 1 % from here to 60,000 steps). */
const STEPS = 20_000;

let sim: Simulation;
let before: Measurement[];
let after: Measurement[];
beforeAll(() => {
  sim = new Simulation(scene);
  before = measureCircles(sim);
  for (let n = 0; n < STEPS; n++) sim.step();
  after = measureCircles(sim);
}, 120_000);

/** The load's change of sigma_yy (Pa) in the circles of a profile point: their mean. */
function loadStress(names: string[]): number {
  const at = (m: Measurement[], n: string) => m.find((c) => c.name === n)!.stress[3];
  return names.reduce((s, n) => s + at(after, n) - at(before, n), 0) / names.length;
}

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

  it('spreads the load more than a homogeneous half-plane: the stiff bonded asphalt on a granular base', () => {
    // Layered elastic theory (Burmister 1943; Odemark's equivalent thickness): a stiff top layer spreads a surface
    // load over a wider area, so the layers below see less vertical stress under the load than the homogeneous
    // half-plane gives, and the profile across the twin tyre is flatter (the middle, between the tyres, carries
    // relatively more). Asserted in the base and subgrade (the points at 0.28 m and deeper, below the 0.23 m
    // asphalt): the mean under the tyres below the half-plane's sigma_z over the same circles, and the ratio
    // between / under above the half-plane's. Measured: under the tyres 0.35 to 0.45 of the half-plane's, the
    // ratio between / under 2.8 to 5.3 against the half-plane's 1.05 to 1.10.
    const [under, between] = scene.profiles;
    const deep = PROFILE_DEPTHS.map((z, k) => k).filter((k) => PROFILE_DEPTHS[k] > PAVEMENT.asphalt);
    expect(deep.length).toBeGreaterThanOrEqual(3);
    let dem = 0, elastic = 0, demBetween = 0, elasticBetween = 0;
    for (const k of deep) {
      dem += loadStress(under.points[k]);
      elastic += under.reference!.values[k];
      demBetween += loadStress(between.points[k]);
      elasticBetween += between.reference!.values[k];
    }
    expect(dem).toBeGreaterThan(0); // compressive: the load reaches the base
    expect(dem / elastic).toBeLessThan(0.8);
    expect(demBetween / dem).toBeGreaterThan(1.2 * (elasticBetween / elastic));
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
