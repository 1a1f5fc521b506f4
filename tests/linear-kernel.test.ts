// The linear kernel (src/engine/kernels.generated.ts discDiscLinear, generated from src/laws/: the common case's disc-disc contacts, with per-slot
// constants filled at each rebuild) against the general contact loop: the same scene run both ways gives the same
// bits at every step — positions, velocities, every slot's forces, shear history and flags, the energy ledger and
// the unbalanced force ratio — through rebuilds, a change of materials, a disc driven and freed, and a radius
// expansion (which runs the general loop until the radii are final).
import { describe, expect, it } from 'vitest';
import { Mulberry32 } from '../src/scenes/rng.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import type { Simulation } from '../src/engine/simulation.ts';
import { simulate, stateHash } from './support/run.ts';

/** A polydisperse box of two materials falling and colliding, one fixed and one prescribed disc. */
function box(seed: number, grading: boolean): SceneInput {
  const rng = new Mulberry32(seed);
  const discs = Array.from({ length: 120 }, (_, k) => ({
    x: 0.004 + 0.072 * rng.next(), y: 0.004 + 0.15 * rng.next(), radius: 0.0015 + 0.002 * rng.next(),
    vx: 0.4 * (rng.next() - 0.5), vy: 0.4 * (rng.next() - 0.5), spin: 20 * (rng.next() - 0.5),
    ...(k === 7 ? { motion: 'fixed' as const } : k === 11 ? { motion: 'prescribed' as const, vx: 0.05 } : {}),
  }));
  return {
    version: 1,
    name: 'kernel-box',
    gravity: [0, -9.81],
    materials: {
      glass: { density: 2500, normalStiffness: 4e5, shearStiffness: 1.5e5, friction: 0.4, restitution: 0.6 },
      rubber: { density: 1200, normalStiffness: 1e5, shearStiffness: 5e4, friction: 0.9, restitution: 0.3 },
    },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0.05 },
    particles: [
      { kind: 'list', material: 'glass', discs: discs.slice(0, 60) },
      { kind: 'list', material: 'rubber', discs: discs.slice(60) },
      ...(grading ? [{
        kind: 'grading' as const, material: 'rubber', seed: seed + 1, box: [0.002, 0.16, 0.078, 0.22] as [number, number, number, number],
        curve: [[0.003, 0], [0.004, 50], [0.005, 100]] as [number, number][], porosity: 0.3, expansionSteps: 150,
      }] : []),
    ],
    walls: [
      { from: [0, 0], to: [0.08, 0], material: 'glass' },
      { from: [0, 0.25], to: [0, 0], material: 'rubber' },
      { from: [0.08, 0], to: [0.08, 0.25], material: 'glass', velocity: [-0.002, 0] },
    ],
    neighbor: { skin: 0.0004 },
    guards: { initialOverlap: 'relax' },
    timeStep: { mode: 'auto', fraction: 0.3, every: 7 },
    record: { energy: true },
  };
}

function expectSameContacts(a: Simulation, b: Simulation): void {
  const p = a.neighbors.discPairs, q = b.neighbors.discPairs;
  const slots = p.rowStart[a.discs.count];
  expect(q.rowStart[b.discs.count]).toBe(slots);
  for (const field of ['partner', 'active', 'sliding', 'normalForce', 'shearForce'] as const) {
    expect(Array.from(q[field].subarray(0, slots)), field).toEqual(Array.from(p[field].subarray(0, slots)));
  }
  expect(Array.from(q.history.subarray(0, slots * q.layout.stride)), 'history').toEqual(Array.from(p.history.subarray(0, slots * p.layout.stride)));
  for (const field of ['forceX', 'forceY', 'torque'] as const) {
    expect(Array.from(b.discs[field]), field).toEqual(Array.from(a.discs[field]));
  }
}

describe('the linear kernel', () => {
  it('applies to the common case only', () => {
    const plain = simulate(box(1, false));
    expect(plain.contactKernel).toBe('Linear');
    const general = simulate(box(1, false), { generalKernel: true });
    expect(general.contactKernel).toBe('general');
    const hertz = box(1, false);
    hertz.contactModel = { normal: 'hertz', tangential: 'coulomb', damping: 'viscous' };
    hertz.materials = { glass: { density: 2500, shearModulus: 1e8, poissonRatio: 0.25, friction: 0.4, restitution: 0.6 }, rubber: { density: 1200, shearModulus: 1e7, poissonRatio: 0.3, friction: 0.9, restitution: 0.3 } };
    expect(simulate(hertz).contactKernel).toBe('general');
    const frictionless = box(1, false);
    frictionless.contactModel = { normal: 'linear', tangential: 'none', damping: 'viscous' };
    expect(simulate(frictionless).contactKernel).toBe('general');
  });

  for (const grading of [false, true]) {
    it(`gives the general loop's bits at every step${grading ? ' (with a radius expansion)' : ''}`, () => {
      const a = simulate(box(3, grading), { generalKernel: true });
      const b = simulate(box(3, grading));
      const request = { particles: false, energy: true, walls: true };
      for (let n = 0; n < 1200; n++) {
        if (n === 400) for (const s of [a, b]) s.setParameters({ materials: { rubber: { normalStiffness: 2e5, friction: 0.5, restitution: 0.5 } } });
        if (n === 600) for (const s of [a, b]) s.drive(20, [0.1, 0]);
        if (n === 800) for (const s of [a, b]) s.drive(20, null);
        // the ratio (the sum of |F_c|) is read at some steps only
        const sampleNow = n % 5 === 0;
        const sa = a.step(request, sampleNow), sb = b.step(request, sampleNow);
        expect(stateHash(b), `step ${n}`).toBe(stateHash(a));
        expect(sb).toEqual(sa);
        expect(b.energy).toEqual(a.energy);
        expect(b.ratio).toBe(a.ratio);
        if (n % 50 === 0) expectSameContacts(a, b);
      }
      expect(b.neighbors.stats.builds).toBeGreaterThan(5);
      expectSameContacts(a, b);
    });
  }
});
