// Bodies and generators: mass models, the packings, seeded random placement, driven (fixed and prescribed)
// discs, moving walls, the critical time step by hand, and determinism.
import { describe, expect, it } from 'vitest';
import { parseScene } from '../src/scenes/load.ts';
import { buildScene } from '../src/scenes/build.ts';
import { Mulberry32 } from '../src/scenes/rng.ts';
import { GLASS, pileInBox } from '../src/scenes/library.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { simulate, stateHash } from './support/run.ts';

const material = { m: { ...GLASS } };

function scene(particles: SceneInput['particles'], extra: Partial<SceneInput> = {}): SceneInput {
  return { version: 1, name: 't', materials: material, particles, gravity: [0, 0], ...extra };
}

describe('mulberry32', () => {
  it('matches an independent BigInt formulation of the recurrence (four seeds, five outputs each)', () => {
    // The recurrence of docs/model-decisions.md in unbounded integers with explicit mod 2^32, against the
    // 32-bit-integer implementation.
    const bigStep = (state: bigint): [bigint, bigint] => {
      const M = 1n << 32n;
      const imul = (a: bigint, b: bigint) => (a * b) % M;
      const a = (state + 0x6d2b79f5n) % M;
      let t = imul(a ^ (a >> 15n), a | 1n);
      t = ((t + imul(t ^ (t >> 7n), t | 61n)) % M) ^ t;
      return [a, (t ^ (t >> 14n)) % M];
    };
    for (const seed of [0, 1, 123456789, 0xffffffff]) {
      const rng = new Mulberry32(seed);
      let s = BigInt(seed);
      for (let k = 0; k < 5; k++) {
        const [next, out] = bigStep(s);
        s = next;
        expect(rng.next()).toBe(Number(out) / 2 ** 32);
      }
    }
  });
});

describe('generators', () => {
  it('hexagonal packing: touching neighbours, rows sqrt(3) R apart, odd rows shifted by R', () => {
    const b = buildScene(parseScene(scene([{ kind: 'hexagonal', material: 'm', origin: [1, 2], rows: 3, columns: 4, radius: 0.5 }])));
    expect(b.discs.count).toBe(12);
    expect([b.discs.x[0], b.discs.y[0]]).toEqual([1, 2]);
    expect(b.discs.x[1] - b.discs.x[0]).toBeCloseTo(1, 14);
    expect(b.discs.x[4] - b.discs.x[0]).toBeCloseTo(0.5, 14);
    expect(b.discs.y[4] - b.discs.y[0]).toBeCloseTo(Math.sqrt(3) * 0.5, 14);
    // disc 4 (row 1) touches discs 0 and 1 of row 0
    expect(Math.hypot(b.discs.x[4] - b.discs.x[1], b.discs.y[4] - b.discs.y[1])).toBeCloseTo(1, 14);
  });

  it('square packing: spacing 2R both ways', () => {
    const b = buildScene(parseScene(scene([{ kind: 'square', material: 'm', origin: [0, 0], rows: 2, columns: 2, radius: 0.25 }])));
    expect(Array.from(b.discs.x)).toEqual([0, 0.5, 0, 0.5]);
    expect(Array.from(b.discs.y)).toEqual([0, 0, 0.5, 0.5]);
  });

  it('random placement: inside the box, no overlap with any earlier disc, radii in range, reproducible', () => {
    const s = scene([
      { kind: 'list', material: 'm', discs: [{ x: 0.5, y: 0.5, radius: 0.1 }] },
      { kind: 'random', material: 'm', count: 200, seed: 42, box: [0, 0, 1, 1], radius: [0.01, 0.03] },
    ]);
    const a = buildScene(parseScene(s));
    const b = buildScene(parseScene(s));
    expect(a.discs.x).toEqual(b.discs.x);
    const { x, y, radius, count } = a.discs;
    for (let i = 1; i < count; i++) {
      expect(radius[i]).toBeGreaterThanOrEqual(0.01);
      expect(radius[i]).toBeLessThanOrEqual(0.03);
      expect(x[i] - radius[i]).toBeGreaterThanOrEqual(0);
      expect(x[i] + radius[i]).toBeLessThanOrEqual(1);
      for (let j = 0; j < i; j++) {
        expect((x[i] - x[j]) ** 2 + (y[i] - y[j]) ** 2).toBeGreaterThanOrEqual((radius[i] + radius[j]) ** 2);
      }
    }
    // The first disc follows the documented draws: r from u1, then x from u2, y from u3 (if it fits there).
    const rng = new Mulberry32(42);
    const r = 0.01 + (0.03 - 0.01) * rng.next();
    expect(radius[1]).toBe(r);
  });
});

describe('mass models and the critical time step (physics.md eq. 38-39, 65)', () => {
  it('disc: m = rho pi R^2 t, I = m R^2/2; sphere: m = 4/3 pi rho R^3, I = 2/5 m R^2', () => {
    const d = simulate(scene([{ kind: 'list', material: 'm', discs: [{ x: 0, y: 0, radius: 0.1 }] }], { thickness: 0.5 }));
    expect(d.discs.mass[0]).toBeCloseTo(2500 * Math.PI * 0.01 * 0.5, 10);
    expect(d.discs.inertia[0]).toBeCloseTo((d.discs.mass[0] * 0.01) / 2, 12);
    const s = simulate(scene([{ kind: 'list', material: 'm', discs: [{ x: 0, y: 0, radius: 0.1 }] }], { massModel: 'sphere' }));
    expect(s.discs.mass[0]).toBeCloseTo((4 / 3) * Math.PI * 2500 * 0.001, 10);
    expect(s.discs.inertia[0]).toBeCloseTo(0.4 * s.discs.mass[0] * 0.01, 12);
  });

  it('a lone disc counts one contact with a like disc: dt_crit = min(sqrt(m/(K_n+K_s)), sqrt(I/(K_s R^2)))', () => {
    const sim = simulate(scene([{ kind: 'list', material: 'm', discs: [{ x: 0, y: 0, radius: 0.01 }] }], {
      contactModel: { tangential: 'coulomb' }, timeStep: { mode: 'auto', fraction: 0.8 },
    }));
    const m = 2500 * Math.PI * 1e-4;
    const kn = 1e6 / 2, ks = 1e6 / 3 / 2; // like disc: series of two equal bodies
    const expected = Math.min(Math.sqrt(m / (kn + ks)), Math.sqrt((m * 1e-4) / 2 / (ks * 1e-4)));
    expect(sim.dtCritical).toBeCloseTo(expected, 15);
    expect(sim.dt).toBeCloseTo(0.8 * expected, 15);
  });

  it('without a shear law K_s does not count; with contacts the sum of stiffnesses does', () => {
    // Three discs in a row, touching: the middle one has two contacts, k_tran = 2 K_n.
    const sim = simulate(scene([{ kind: 'list', material: 'm', discs: [{ x: 0, y: 0, radius: 0.01 }, { x: 0.02, y: 0, radius: 0.01 }, { x: 0.04, y: 0, radius: 0.01 }] }]));
    const m = 2500 * Math.PI * 1e-4;
    expect(sim.dtCritical).toBeCloseTo(Math.sqrt(m / (2 * 5e5)), 15);
  });
});

describe('driven discs and moving walls', () => {
  it('a fixed disc does not move and reports the force on it; a prescribed disc moves at its velocity', () => {
    const sim = simulate(scene([{ kind: 'list', material: 'm', discs: [
      { x: 0, y: 0, radius: 0.01, motion: 'fixed', vx: 5 },
      { x: 0.0199, y: 0, radius: 0.01 },
      { x: 1, y: 1, radius: 0.01, motion: 'prescribed', vx: 0.5, spin: 2 },
    ] }], { gravity: [0, -9.81], timeStep: { mode: 'fixed', dt: 1e-5 } }));
    const sample = sim.step({ particles: true, energy: true, walls: true })!;
    // overlap 1e-4 m, K_n = 5e5 N/m: 50 N on the fixed disc in -x
    expect(sample.drivenForces![0][0]).toBeCloseTo(-50, 9);
    for (let n = 0; n < 99; n++) sim.step();
    expect([sim.discs.posX[0], sim.discs.posY[0]]).toEqual([0, 0]);
    expect(sim.discs.posX[2]).toBeCloseTo(1 + 0.5 * 100 * 1e-5, 12);
    expect(sim.discs.posY[2]).toBe(1); // no gravity on driven discs
    expect(sim.discs.angle[2]).toBeCloseTo(2 * 100 * 1e-5, 12);
    expect(sim.discs.velX[1]).toBeGreaterThan(0); // pushed away
  });

  it('a spinning wall follows its exact rigid motion about the pivot', () => {
    const sim = simulate(scene([{ kind: 'list', material: 'm', discs: [{ x: 5, y: 5, radius: 0.01 }] }], {
      walls: [{ from: [0, 0], to: [1, 0], material: 'm', spin: Math.PI / 2, pivot: [0, 0], velocity: [0.1, 0] }],
      timeStep: { mode: 'fixed', dt: 1e-3 },
    }));
    for (let n = 0; n < 1000; n++) sim.step();
    // after t = 1 s: rotated by pi/2 about the pivot, which moved to (0.1, 0)
    expect(sim.walls.endX[0]).toBeCloseTo(0.1, 9);
    expect(sim.walls.endY[0]).toBeCloseTo(1, 9);
  });
});

describe('determinism', () => {
  it('the same scene run twice gives the identical state hash', () => {
    const hashes = [0, 1].map(() => {
      const sim = simulate(pileInBox({ count: 150, steps: 1500 }));
      for (let n = 0; n < 1500; n++) sim.step();
      return stateHash(sim);
    });
    expect(hashes[0]).toBe(hashes[1]);
  });
  it('a different seed gives a different state (the hash sees the state)', () => {
    const a = simulate(pileInBox({ count: 50, seed: 1 }));
    const b = simulate(pileInBox({ count: 50, seed: 2 }));
    expect(stateHash(a)).not.toBe(stateHash(b));
  });
});
