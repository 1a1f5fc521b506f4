// Bond breakage cascades (issue 6, case 8): the outcome does not depend on the order of the particle ids.
import { describe, expect, it } from 'vitest';
import type { SceneInput } from '../src/scenes/schema.ts';
import { simulate } from './support/run.ts';
import { Mulberry32 } from '../src/scenes/rng.ts';

const R = 0.005;

/** A bonded hexagonal plate hit by a free projectile; `order` permutes the plate's discs in the file. */
function plate(kind: 'contact' | 'parallel', order: number[]): SceneInput {
  const cells: { x: number; y: number }[] = [];
  for (let a = 0; a < 8; a++) for (let b = 0; b < 14; b++) cells.push({ x: 2 * R * b + (a % 2 ? R : 0), y: R + Math.sqrt(3) * R * a });
  const bond = kind === 'contact'
    ? { kind: 'contact' as const, gap: 1e-7, normalStrength: 150, shearStrength: 300, materials: ['rock'] }
    : { kind: 'parallel' as const, gap: 1e-7, normalStiffness: 2e9, shearStiffness: 1e9, tensileStrength: 6e4, shearStrength: 1.2e5, materials: ['rock'] };
  return {
    version: 1, name: `cascade-${kind}`, gravity: [0, -9.81],
    materials: {
      rock: { density: 2600, normalStiffness: 2e7, shearStiffness: 1e7, friction: 0.5, restitution: 0.5 },
      steel: { density: 7800, normalStiffness: 2e7, shearStiffness: 1e7, friction: 0.3, restitution: 0.5 },
    },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous' },
    particles: [
      { kind: 'list', material: 'rock', discs: order.map((k) => ({ ...cells[k], radius: R })) },
      { kind: 'list', material: 'steel', discs: [{ x: 0.07, y: 0.12, radius: 3 * R, vy: -2 }] },
    ],
    walls: [{ from: [-0.05, 0], to: [0.2, 0], material: 'steel' }],
    bonds: [bond],
    timeStep: { mode: 'auto', fraction: 0.5, every: 1_000_000 },
  };
}

/** The broken bonds as pairs of cell numbers (order-free) with their step, sorted. */
function cascade(kind: 'contact' | 'parallel', order: number[], steps: number): string[] {
  const sim = simulate(plate(kind, order));
  for (let n = 0; n < steps; n++) sim.step();
  const cellOf = (id: number) => (id < order.length ? order[id] : -1);
  return sim.bonds!.breaks.map((b) => {
    const [p, q] = [cellOf(b.i), cellOf(b.j)].sort((u, v) => u - v);
    return `${p}-${q}@${b.step}:${b.mode}`;
  }).sort();
}

describe('bond cascades', () => {
  for (const kind of ['contact', 'parallel'] as const) {
    it(`${kind} bonds: shuffling the ids gives the same broken bonds at the same steps`, () => {
      const n = 8 * 14;
      const identity = Array.from({ length: n }, (_, k) => k);
      const rng = new Mulberry32(11);
      const shuffled = identity.slice();
      for (let k = n - 1; k > 0; k--) {
        const j = Math.floor(rng.next() * (k + 1));
        [shuffled[k], shuffled[j]] = [shuffled[j], shuffled[k]];
      }
      const reversed = identity.slice().reverse();
      const base = cascade(kind, identity, 3000);
      // a partial cascade (147 of 293 contact bonds, 86 parallel ones): many breaks decided near their threshold,
      // where an order-dependent force sum would show
      expect(base.length).toBeGreaterThan(50);
      expect(base.length).toBeLessThan(250);
      expect(cascade(kind, shuffled, 3000)).toEqual(base);
      expect(cascade(kind, reversed, 3000)).toEqual(base);
    });
  }
});
