// Why real sand stands steeper (issue 18): a pile of two-disc clumps stands at a higher angle of repose than round
// discs of the same grading, both without rolling resistance (a round disc on a slope rolls; a clump must lift its
// other member to turn). Each pile: particles rained into a column against a left wall, collapsing onto a rough
// floor (a dam break); the angle is the slope of the free surface, fitted where the surface lies between 20 % and
// 80 % of the pile's height. Five seeds each; the expected result is the ordering, asserted against the
// seed-to-seed spread. The collapse is chaotic: a change at round-off (x / m against x * (1/m)) moves one clump
// pile's angle by several degrees, so a single pile says little and the spread is the measure.
import { describe, expect, it } from 'vitest';
import { parseScene } from '../../src/scenes/load.ts';
import { clumpGeometry } from '../../src/scenes/clump.ts';
import { Simulation } from '../../src/engine/simulation.ts';
import type { SceneInput } from '../../src/scenes/schema.ts';

const R = 0.0025;
/** Two members of radius R with centres R apart (a lens-shaped overlap: an elongated grain of aspect 1.5). */
const TEMPLATE = [{ x: -0.5 * R, y: 0, radius: R }, { x: 0.5 * R, y: 0, radius: R }];
/** The round discs' radius of equal area: the same grading by area (mass), scaled by [0.8, 1.2] in both. */
const EQUAL_AREA = Math.sqrt(clumpGeometry(TEMPLATE).area / Math.PI);
const COUNT = 120;
/** Steps of the run: the clump piles stand (unbalanced ratio below 1e-3) by about 8,000; round discs go on
 *  spreading, so stopping them early can only overstate their angle (the comparison is conservative). */
const STEPS = 12_000;

function pile(kind: 'clump' | 'disc', seed: number): SceneInput {
  const box: [number, number, number, number] = [0, 0, 0.06, 0.3];
  const group = kind === 'clump'
    ? { kind: 'randomClump' as const, material: 'sand', template: TEMPLATE, count: COUNT, seed, box, scale: [0.8, 1.2] as [number, number] }
    : { kind: 'random' as const, material: 'sand', count: COUNT, seed, box, radius: [0.8 * EQUAL_AREA, 1.2 * EQUAL_AREA] as [number, number] };
  return {
    version: 1, name: `repose-${kind}-${seed}`, gravity: [0, -9.81],
    materials: { sand: { density: 2650, normalStiffness: 2e5, shearStiffness: 1e5, friction: 0.5, restitution: 0.3 } },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0.2 },
    particles: [group],
    neighbor: { skin: 0.0008 },
    walls: [
      { from: [0, 0.4], to: [0, 0], material: 'sand' },
      { from: [0, 0], to: [0.4, 0], material: 'sand' },
      { from: [0.4, 0], to: [0.4, 0.1], material: 'sand' },
    ],
    timeStep: { mode: 'auto', fraction: 0.8, every: 10 },
    run: { steps: STEPS },
    record: { every: STEPS, energy: false },
  };
}

/** The angle (degrees) of the pile's free surface: the highest particle top in columns two diameters wide, fitted
 *  by least squares where it lies between 20 % and 80 % of the highest. */
function reposeAngle(sim: Simulation): number {
  const d = sim.discs;
  let right = 0;
  for (let i = 0; i < d.count; i++) right = Math.max(right, d.posX[i] + d.radius[i]);
  const width = 2 * EQUAL_AREA, bins = Math.ceil(right / width);
  const top = new Float64Array(bins);
  for (let i = 0; i < d.count; i++) {
    const b = Math.min(bins - 1, Math.floor(d.posX[i] / width));
    top[b] = Math.max(top[b], d.posY[i] + d.radius[i]);
  }
  const highest = Math.max(...top);
  const xs: number[] = [], ys: number[] = [];
  top.forEach((h, b) => { if (h > 0.2 * highest && h < 0.8 * highest) { xs.push((b + 0.5) * width); ys.push(h); } });
  const mx = xs.reduce((a, b) => a + b, 0) / xs.length, my = ys.reduce((a, b) => a + b, 0) / ys.length;
  let sxy = 0, sxx = 0;
  xs.forEach((x, k) => { sxy += (x - mx) * (ys[k] - my); sxx += (x - mx) ** 2; });
  return (Math.atan(-sxy / sxx) * 180) / Math.PI;
}

function angleOf(kind: 'clump' | 'disc', seed: number): number {
  const sim = new Simulation(parseScene(pile(kind, seed)));
  for (let n = 0; n < STEPS; n++) sim.step();
  return reposeAngle(sim);
}

const meanAndSpread = (v: number[]) => {
  const mean = v.reduce((a, b) => a + b, 0) / v.length;
  return { mean, spread: Math.sqrt(v.reduce((a, b) => a + (b - mean) ** 2, 0) / (v.length - 1)) };
};

describe('angle of repose: clumps against round discs of the same grading, no rolling resistance', () => {
  it('the clumps stand steeper: every clump pile above every disc pile, the means apart by over 3 standard errors', () => {
    const seeds = [1, 2, 3, 4, 5];
    const clumps = seeds.map((s) => angleOf('clump', s));
    const discs = seeds.map((s) => angleOf('disc', s));
    const c = meanAndSpread(clumps), d = meanAndSpread(discs);
    console.log(`angle of repose (degrees), seeds ${seeds.join(', ')}: clumps ${clumps.map((a) => a.toFixed(1)).join(', ')} (mean ${c.mean.toFixed(1)}, sd ${c.spread.toFixed(1)}); round discs ${discs.map((a) => a.toFixed(1)).join(', ')} (mean ${d.mean.toFixed(1)}, sd ${d.spread.toFixed(1)})`);
    expect(Math.min(...clumps)).toBeGreaterThan(Math.max(...discs));
    // the standard error of the difference of the two means, from each set's seed-to-seed spread
    const standardError = Math.sqrt((c.spread ** 2 + d.spread ** 2) / seeds.length);
    expect(c.mean - d.mean).toBeGreaterThan(3 * standardError);
    // a pile, neither a heap of loose grains nor a tower: a plausibility band around sand's 25-35 degrees (2D
    // elongated grains without rolling resistance stand a little lower), not a measured value
    expect(c.mean).toBeGreaterThan(15);
    expect(c.mean).toBeLessThan(40);
  }, 180_000);
});
