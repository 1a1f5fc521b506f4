// Servo-controlled walls (issue 3, item 6; docs/model-decisions.md "Servo-controlled walls"): a lid that moves
// to hold a compressive stress on an assembly, as in the oedometer and biaxial tests.
import { describe, expect, it } from 'vitest';
import { SceneError } from '../src/scenes/errors.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { GLASS } from '../src/scenes/library.ts';
import { simulate } from './support/run.ts';

const R = 0.005;
const TARGET = 2e4; // Pa on a lid 0.06 m long, thickness 1 m: 1,200 N

function servoBox(): SceneInput {
  // A 6 x 6 square packing in a box 0.06 m wide; the lid runs right to left so its left normal points down.
  return {
    version: 1, name: 'servo-box', gravity: [0, 0],
    materials: { glass: { ...GLASS, normalStiffness: 1e7, shearStiffness: 5e6, friction: 0.3, restitution: 0.5 } },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0.3 },
    particles: [{ kind: 'square', material: 'glass', origin: [R, R], rows: 6, columns: 6, radius: R }],
    walls: [
      { from: [0, 0], to: [0.06, 0], material: 'glass' },
      { from: [0, 0.1], to: [0, 0], material: 'glass' },
      { from: [0.06, 0], to: [0.06, 0.1], material: 'glass' },
      { from: [0.06, 0.062], to: [0, 0.062], material: 'glass', servo: { stress: TARGET, gain: 2e-6, maxSpeed: 0.05 } },
    ],
    timeStep: { mode: 'auto', fraction: 0.5 },
  };
}

describe('servo-controlled walls', () => {
  it('a lid reaches its target stress and holds it; its speed never passes the cap', () => {
    const sim = simulate(servoBox());
    const stresses: number[] = [];
    let fastest = 0;
    for (let n = 0; n < 12_000; n++) {
      sim.step();
      fastest = Math.max(fastest, Math.hypot(sim.walls.velX[3], sim.walls.velY[3]));
      // sigma = -(F . n)/(L t) with n = (0, -1): the discs push the lid up, sigma = F_y / 0.06 m
      if (n >= 9_000) stresses.push(sim.walls.forceY[3] / 0.06);
    }
    const mean = stresses.reduce((a, b) => a + b, 0) / stresses.length;
    // At steady state the lid stops where sigma = s; the remainder is the assembly's slow creep under local
    // damping, a fraction of a per cent after 9,000 steps. Tolerance 1 %.
    expect(Math.abs(mean - TARGET) / TARGET).toBeLessThan(0.01);
    expect(fastest).toBeLessThanOrEqual(0.05);
    expect(sim.walls.startY[3]).toBeLessThan(0.06); // it advanced onto the discs (it started 2 mm above them)
    // the floor carries the same load (no gravity, frictional side walls carry little)
    expect(Math.abs(-sim.walls.forceY[0] - TARGET * 0.06) / (TARGET * 0.06)).toBeLessThan(0.05);
  });

  it('a servo wall may not spin', () => {
    const scene = servoBox();
    scene.walls![3].spin = 1;
    expect(() => simulate(scene)).toThrow(SceneError);
    expect(() => simulate(scene)).toThrow(/walls\.3\.spin: a servo wall may not spin/);
  });
});
