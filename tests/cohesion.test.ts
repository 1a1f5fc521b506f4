// Constant cohesion (src/laws/cohesion-constant.ts, docs/model-decisions.md "Cohesion"): the kernel against hand
// values, and scenes against the closed forms of a constant pull F_c on a linear spring K_n.
import { describe, expect, it } from 'vitest';
import { cohesionPull } from '../src/laws/cohesion-constant.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { simulate } from './support/run.ts';

const R = 0.01;
const K = 2e6; // per body: K_n = K K / (K + K) = 1e6 N/m between two discs, and against a wall of the same material
const FC = 0.5; // N

function pair(delta0: number, damping: 'viscous' | 'none'): SceneInput {
  return {
    version: 1, name: 'wet pair', gravity: [0, 0],
    materials: { wet: { density: 2500, normalStiffness: K, shearStiffness: K / 3, friction: 0.5, restitution: 0.3, cohesion: FC } },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping, cohesion: 'constant' },
    particles: [{ kind: 'list', material: 'wet', discs: [{ x: 0, y: 0, radius: R }, { x: 2 * R - delta0, y: 0, radius: R }] }],
    timeStep: { mode: 'auto', fraction: 0.2 },
    record: { energy: true },
  };
}

describe('constant cohesion', () => {
  it('the kernel pulls by F_c and books its potential -F_c delta', () => {
    const out = { fn: 5, strainEnergy: 1 };
    cohesionPull(2, 1e-3, true, out);
    expect(out.fn).toBe(3);
    expect(out.strainEnergy).toBeCloseTo(1 - 2e-3, 15);
    cohesionPull(2, 1e-3, false, out);
    expect(out.fn).toBe(1);
  });

  it('a damped wet pair settles at the overlap F_c / K_n', () => {
    // K_n = K K/(K + K) = 1e6 N/m, so delta = 0.5 / 1e6 = 5e-7 m. Tolerance 1e-8 relative: the damped oscillation
    // (e = 0.3) has decayed below round-off after 3,000 steps (~60 periods); delta = 2R - d carries the round-off of
    // d (2e-18 m, 4e-12 of delta).
    const sim = simulate(pair(0, 'viscous'));
    expect(sim.contactKernel).toBe('general');
    for (let n = 0; n < 3000; n++) sim.step();
    const delta = 2 * R - (sim.discs.posX[1] - sim.discs.posX[0]);
    expect(Math.abs(delta / (FC / 1e6) - 1)).toBeLessThan(1e-8);
    expect(sim.neighbors.discPairs.normalForce[0]).toBeCloseTo(0, 9); // the spring holds the pull: F_n = 0
  });

  it('holds a disc under a ceiling when F_c > m g, at the overlap (F_c - m g) / K_n, and drops it otherwise', () => {
    // m = 2500 pi R^2 = 0.785 kg, m g = 7.70 N; the wall's material is the disc's: K_n = 1e6 N/m again.
    const hanging = (fc: number): SceneInput => ({
      version: 1, name: 'ceiling', gravity: [0, -9.81],
      materials: { wet: { density: 2500, normalStiffness: K, shearStiffness: K / 3, friction: 0.5, restitution: 0.3, cohesion: fc } },
      contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', cohesion: 'constant' },
      particles: [{ kind: 'list', material: 'wet', discs: [{ x: 0, y: -R, radius: R }] }],
      walls: [{ from: [-1, 0], to: [1, 0], material: 'wet' }],
      timeStep: { mode: 'auto', fraction: 0.2 },
    });
    const mg = 2500 * Math.PI * R * R * 9.81;
    const held = simulate(hanging(10));
    for (let n = 0; n < 3000; n++) held.step();
    const delta = R + held.discs.posY[0];
    expect(Math.abs(delta / ((10 - mg) / 1e6) - 1)).toBeLessThan(1e-6);
    const dropped = simulate(hanging(5));
    for (let n = 0; n < 3000; n++) dropped.step();
    expect(dropped.discs.posY[0]).toBeLessThan(-2 * R);
  });

  it('conserves energy with its potential in the ledger: the residual of an undamped pair is second order in dt', () => {
    // From delta = delta_eq / 2 at rest the pair oscillates between delta_eq / 2 and 3 delta_eq / 2 (never opens);
    // E_k + 1/2 K_n delta^2 - F_c delta is conserved by the model, and the ledger's residual is the central
    // differences' shadow energy, O(dt^2): halving dt quarters it (a potential booked wrong would not shrink).
    // Measured: 1.50 % of the oscillation's energy 1/2 K_n (delta_eq / 2)^2 at fraction 0.2, 0.375 % at 0.1.
    const eq = FC / 1e6;
    const worst = (fraction: number) => {
      const scene = pair(eq / 2, 'none');
      scene.timeStep = { mode: 'auto', fraction };
      const sim = simulate(scene);
      let residual = 0, lowest = Infinity, highest = -Infinity;
      for (let n = 0; n < Math.round(400 / fraction); n++) {
        sim.step();
        residual = Math.max(residual, Math.abs(sim.energy!.residual));
        const delta = 2 * R - (sim.discs.posX[1] - sim.discs.posX[0]);
        lowest = Math.min(lowest, delta);
        highest = Math.max(highest, delta);
      }
      return { residual: residual / (0.5 * 1e6 * (eq / 2) ** 2), lowest: lowest / eq, highest: highest / eq };
    };
    const coarse = worst(0.2), fine = worst(0.1);
    expect(fine.residual / coarse.residual).toBeGreaterThan(0.2);
    expect(fine.residual / coarse.residual).toBeLessThan(0.3);
    expect(fine.residual).toBeLessThan(0.005);
    expect(fine.lowest).toBeCloseTo(0.5, 2);
    expect(fine.highest).toBeCloseTo(1.5, 2);
  });
});
