// Saving an assembly in spatial order (src/scenes/spatial-order.ts; `--save-scene FILE --spatial-order`): a
// renumbering that puts neighbours close in id, with the same physics.
import { describe, expect, it } from 'vitest';
import { spatialOrder } from '../src/scenes/spatial-order.ts';
import { sceneOfState } from '../src/io/save-scene.ts';
import { pileInBox } from '../src/scenes/library.ts';
import { simulate } from './support/run.ts';

/** Mean |id_i - id_j| over the pairs closer than `reach` (the pairs a contact list holds). */
function meanGap(x: number[], y: number[], reach: number): number {
  let sum = 0, pairs = 0;
  for (let i = 0; i < x.length; i++) for (let j = i + 1; j < x.length; j++) {
    if ((x[i] - x[j]) ** 2 + (y[i] - y[j]) ** 2 < reach * reach) { sum += j - i; pairs++; }
  }
  return sum / pairs;
}

describe('spatial order', () => {
  it('is a permutation that brings neighbours close in id', () => {
    // 2,000 points at random in a 4 x 1 box, radius 0.01: in random order a neighbour is N/3 ids away on average;
    // in strips of two diameters along the long side, about the number of discs in a strip (~ 2 x 0.04 x 4 / area).
    let seed = 7;
    const random = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
    const n = 2000;
    const x = Array.from({ length: n }, () => 4 * random()), y = Array.from({ length: n }, () => random());
    const r = x.map(() => 0.01);
    const order = spatialOrder(x, y, r);
    expect([...order].sort((a, b) => a - b)).toEqual(Array.from({ length: n }, (_, i) => i));
    const before = meanGap(x, y, 0.06);
    const after = meanGap([...order].map((i) => x[i]), [...order].map((i) => y[i]), 0.06);
    expect(before).toBeGreaterThan(500);
    expect(after).toBeLessThan(before / 8);
  });

  it('saves the same assembly: the same discs, and the same run up to the order of sums', () => {
    const sim = simulate(pileInBox({ count: 150 }));
    for (let n = 0; n < 3000; n++) sim.step();
    const plain = simulate(sceneOfState(sim));
    const sorted = simulate(sceneOfState(sim, { spatialOrder: true }));
    const key = (s: typeof plain) => Array.from({ length: s.discs.count }, (_, i) => [s.discs.posX[i], s.discs.posY[i], s.discs.radius[i]].join(',')).sort();
    expect(key(sorted)).toEqual(key(plain));
    for (let n = 0; n < 300; n++) { plain.step(); sorted.step(); }
    // a resting pile: the kinetic and strain energy agree to round-off (chaos has not amplified it in 300 steps)
    const e1 = plain.energy!, e2 = sorted.energy!;
    expect(Math.abs(e1.strain - e2.strain)).toBeLessThan(1e-9 * e1.strain);
    expect(Math.abs(e1.kinetic + e1.strain - e2.kinetic - e2.strain)).toBeLessThan(1e-9 * (e1.kinetic + e1.strain));
  });
});
