// Invariants: momentum and angular momentum to round-off in a wall-free gas; energy bounded without damping;
// a settled column's walls carry its weight; the energy ledger closes on a damped frictional pile.
import { describe, expect, it } from 'vitest';
import { discGas, pileInBox } from '../src/scenes/library.ts';
import type { Simulation } from '../src/engine/simulation.ts';
import { runSimulation } from '../src/engine/run.ts';
import { energyBand, simulate } from './support/run.ts';

function momentum(sim: Simulation): [number, number, number, number] {
  const d = sim.discs;
  let px = 0, py = 0, l = 0, scale = 0;
  for (let i = 0; i < d.count; i++) {
    px += d.mass[i] * d.velX[i];
    py += d.mass[i] * d.velY[i];
    l += d.inertia[i] * d.angVel[i] + d.mass[i] * (d.posX[i] * d.velY[i] - d.posY[i] * d.velX[i]);
    scale += d.mass[i] * Math.hypot(d.velX[i], d.velY[i]);
  }
  return [px, py, l, scale];
}

describe('wall-free gas of 100 discs, no gravity', () => {
  it.each(['none', 'coulomb'] as const)('tangential %s: linear and angular momentum conserved to round-off', (tangential) => {
    const sim = simulate(discGas({ count: 100, tangential }));
    const [px0, py0, l0, scale] = momentum(sim);
    let contacts = 0;
    for (let n = 0; n < 10_000; n++) {
      sim.step();
      contacts += sim.lastContacts;
    }
    const [px, py, l] = momentum(sim);
    expect(contacts).toBeGreaterThan(1000); // collisions did happen
    // Pairwise equal and opposite forces at one contact point: every step's change is round-off only, about
    // 1e-16 of the momentum scale per step; 1e-12 leaves room for 10^4 steps of accumulation.
    expect(Math.abs(px - px0)).toBeLessThan(1e-12 * scale);
    expect(Math.abs(py - py0)).toBeLessThan(1e-12 * scale);
    const lever = 0.2; // the box size: angular momentum scale = lever * linear scale
    expect(Math.abs(l - l0)).toBeLessThan(1e-12 * scale * lever);
  });

  it('elastic and frictionless: kinetic + strain energy stays within 1 % over 20,000 steps', () => {
    // Central differences conserve a shadow energy: the error is O(dt^2) and bounded, with no drift. At
    // dt = 0.2 dt_crit the measured band is 0.5 %.
    const sim = simulate(discGas({ count: 100, tangential: 'none', fraction: 0.2 }));
    const [below, above] = energyBand(sim, 20_000);
    expect(above).toBeLessThan(0.01);
    expect(below).toBeLessThan(0.01);
  });
});

describe('a settled column (150 discs in a box, local damping 0.7)', () => {
  it('reaches the equilibrium ratio 1e-5 and its walls carry its weight', () => {
    const scene = pileInBox({ count: 150, localDamping: 0.7, fraction: 0.5, restitution: 0.5 });
    scene.run = { untilEquilibrium: true, ratio: 1e-5, maxSteps: 100_000 };
    scene.record = { every: 1_000_000 };
    const sim = simulate(scene);
    const trace = runSimulation(sim);
    expect(trace.summary.stoppedBy).toBe('equilibrium');
    expect(sim.ratio).not.toBeNull();
    expect(sim.ratio!).toBeLessThan(1e-5);
    let weight = 0;
    for (let i = 0; i < sim.discs.count; i++) weight += sim.discs.mass[i] * 9.81;
    let fx = 0, fy = 0;
    for (let k = 0; k < sim.walls.count; k++) { fx += sim.walls.forceX[k]; fy += sim.walls.forceY[k]; }
    // Newton for the whole column: walls' load + sum of unbalanced forces = weight. The unbalanced sum is at most
    // ratio * N * (mean contact force); the mean contact force is below the weight, so the bound is ratio N W.
    const bound = sim.ratio! * sim.discs.count * weight;
    expect(Math.abs(-fy - weight)).toBeLessThan(bound);
    expect(Math.abs(fx)).toBeLessThan(bound);
    // The floor alone carries most of it; the side walls hold the rest by friction.
    expect(-sim.walls.forceY[0]).toBeGreaterThan(0.9 * weight);
  });
});

describe('energy ledger of a damped, frictional pile (tests/validation/ledger-order.test.ts: its O(dt) closure over 1 s)', () => {
  it('books the work of a moving wall and of local damping', () => {
    const scene = pileInBox({ count: 100, fraction: 0.3, localDamping: 0.3, restitution: 0.7 });
    scene.walls![2].velocity = [-0.02, 0]; // the right wall pushes in
    const sim = simulate(scene);
    for (let n = 0; n < 6000; n++) sim.step();
    const e = sim.energy!;
    expect(e.localDamping).toBeGreaterThan(0);
    expect(e.boundaryWork).toBeGreaterThan(0); // the wall does work on the discs
    const budget = Math.abs(e.gravitational) + e.boundaryWork + e.dashpot + e.slip + e.localDamping;
    expect(Math.abs(e.residual)).toBeLessThan(0.03 * budget);
  });
});
