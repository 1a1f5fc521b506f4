// Rolling resistance (issue 3, item 4; PFC's rrlinear, docs/model-decisions.md "Rolling resistance").
import { rollingLinear } from '../src/laws/rolling-linear.ts';
import { describe, expect, it } from 'vitest';
import { SceneError } from '../src/scenes/errors.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { GLASS } from '../src/scenes/library.ts';
import { simulate } from './support/run.ts';

const R = 0.01;
const M = 2500 * Math.PI * R * R;
const K = 5e5; // disc-floor, series of two 1e6 N/m

function rollingDisc(rollingFriction: number, rolling: 'none' | 'linear'): SceneInput {
  return {
    version: 1, name: 'rolling', gravity: [0, -9.81],
    materials: { glass: { ...GLASS, friction: 0.5, rollingFriction } },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'none', rolling },
    // resting at its static overlap m g / K, rolling to +x without slip (spin = -v/R)
    particles: [{ kind: 'list', material: 'glass', discs: [{ x: 0, y: R - (M * 9.81) / K, radius: R, vx: 0.5, spin: -0.5 / R }] }],
    walls: [{ from: [-1, 0], to: [3, 0], material: 'glass' }],
    timeStep: { mode: 'auto', fraction: 0.2 },
  };
}

describe('rolling resistance', () => {
  it('a disc rolling on a floor stops after 3 v0^2 / (4 mu_r g); without the law it keeps rolling', () => {
    // Fully mobilised moment M = mu_r R m g opposes the rolling: (I + m R^2) a = M R, a = 2/3 mu_r g for a disc.
    const muR = 0.05;
    const expected = (3 * 0.5 * 0.5) / (4 * muR * 9.81); // 0.3823 m
    const sim = simulate(rollingDisc(muR, 'linear'));
    let stoppedAt = NaN;
    for (let n = 0; n < 200_000; n++) {
      sim.step();
      if (sim.discs.velX[0] <= 0) { stoppedAt = sim.discs.posX[0]; break; }
    }
    // Tolerance 1 %: the lever arm is R - delta/2 (0.08 % shorter) and the rolling spring winds up elastically
    // before the moment reaches its cap (a few steps of the 1.5 s roll).
    expect(Math.abs(stoppedAt - expected) / expected).toBeLessThan(0.01);
    const free = simulate(rollingDisc(muR, 'none'));
    for (let n = 0; n < 8000; n++) free.step();
    expect(free.discs.velX[0]).toBeGreaterThan(0.49);
  });

  it('the moment opposes the relative rotation and stops at mu_r Rbar F_n; i and j feel it opposite', () => {
    // Two discs pressed together (overlap 1e-4 m: F_n about 50 N), j spinning: M_r = -k_r dtheta, capped at
    // mu_r Rbar F_n (Rbar = R/2 for equal discs), with F_n the step's elastic normal force.
    const scene: SceneInput = {
      version: 1, name: 'pair', gravity: [0, 0],
      materials: { glass: { ...GLASS, friction: 10, rollingFriction: 0.1 } },
      contactModel: { normal: 'linear', tangential: 'coulomb', rolling: 'linear' },
      particles: [{ kind: 'list', material: 'glass', discs: [{ x: 0, y: 0, radius: R, motion: 'fixed' }, { x: 0.0199, y: 0, radius: R, spin: 1000 }] }],
      timeStep: { mode: 'fixed', dt: 1e-6 },
    };
    const sim = simulate(scene);
    for (let n = 0; n < 200; n++) sim.step();
    const pairs = sim.neighbors.discPairs;
    const moment = pairs.historyValue(rollingLinear, 0);
    expect(moment).toBeLessThan(0); // opposing j's positive spin
    expect(Math.abs(moment)).toBeCloseTo(0.1 * (R / 2) * pairs.normalForce[0], 12);
    // The moment on j is M_r plus the shear force's moment -a_j F_s; on i, -M_r - a_i F_s (a = R - delta/2).
    expect(sim.discs.torque[1] - sim.discs.torque[0]).toBeCloseTo(2 * moment, 9);
  });

  it('needs tangential "coulomb"', () => {
    const scene = rollingDisc(0.05, 'linear');
    scene.contactModel = { normal: 'linear', tangential: 'none', rolling: 'linear' };
    expect(() => simulate(scene)).toThrow(SceneError);
    expect(() => simulate(scene)).toThrow(/contactModel\.rolling: rolling resistance needs tangential "coulomb"/);
  });
});
