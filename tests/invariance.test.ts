// Invariance (issue 6, item 9): a rotated, translated or renumbered scene gives the rotated, translated or
// renumbered result (the long elastic run of item 11: tests/validation/long-run.test.ts).
import { describe, expect, it } from 'vitest';
import { discGas } from '../src/scenes/library.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import type { Simulation } from '../src/engine/simulation.ts';
import { energyBand, simulate } from './support/run.ts';

interface Disc { x: number; y: number; radius: number; vx: number; vy: number; spin: number }

function gas(transform: (d: Disc) => Disc, order?: number[]): SceneInput {
  const scene = discGas({ count: 100, tangential: 'coulomb', friction: 0.3, restitution: 0.7, damping: 'viscous' });
  scene.gravity = [0, -2]; // a body force too, so the rotation must carry it
  const group = scene.particles[0];
  if (group.kind !== 'list') throw new Error('list');
  let discs = group.discs.map((d) => transform(d as Disc));
  if (order) discs = order.map((k) => discs[k]);
  group.discs = discs;
  return scene;
}

function run(scene: SceneInput, steps: number): Simulation {
  const sim = simulate(scene);
  for (let n = 0; n < steps; n++) sim.step();
  return sim;
}

describe('invariance', () => {
  it('a quarter turn gives the quarter-turned state, bit for bit', () => {
    // (x, y) -> (-y, x) is exact in floating point, and every expression of the contact law maps onto itself
    // with its terms commuted (IEEE addition and multiplication commute exactly).
    const a = run(gas((d) => d), 2000);
    const scene = gas((d) => ({ ...d, x: -d.y, y: d.x, vx: -d.vy, vy: d.vx }));
    scene.gravity = [2, 0];
    const b = run(scene, 2000);
    expect(a.lastContacts).toBeGreaterThan(0);
    expect(b.discs.posX).toEqual(a.discs.posY.map((v) => -v));
    expect(b.discs.posY).toEqual(a.discs.posX);
    expect(b.discs.angVel).toEqual(a.discs.angVel);
  });

  it('a translation by (3.7, -1.3) m gives the translated state to round-off of the coordinates', () => {
    const a = run(gas((d) => d), 1000);
    const b = run(gas((d) => ({ ...d, x: d.x + 3.7, y: d.y - 1.3 })), 1000);
    // Positions near 4 m carry an ulp of 4.4e-16 m; 1,000 steps with a few collisions each amplify it mildly.
    for (let i = 0; i < 100; i++) {
      expect(Math.abs(b.discs.posX[i] - 3.7 - a.discs.posX[i])).toBeLessThan(1e-9);
      expect(Math.abs(b.discs.posY[i] + 1.3 - a.discs.posY[i])).toBeLessThan(1e-9);
    }
  });

  it('renumbering the discs gives the renumbered state to round-off (sums in another order)', () => {
    const order = Array.from({ length: 100 }, (_, k) => (k * 37) % 100); // a permutation (37 and 100 coprime)
    const a = run(gas((d) => d), 1000);
    const b = run(gas((d) => d, order), 1000);
    for (let k = 0; k < 100; k++) {
      const i = order[k]; // disc k of b is disc i of a
      expect(Math.abs(b.discs.posX[k] - a.discs.posX[i])).toBeLessThan(1e-9);
      expect(Math.abs(b.discs.velY[k] - a.discs.velY[i])).toBeLessThan(1e-6);
    }
  });
});
