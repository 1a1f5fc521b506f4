// Parameters per contact type (issue 3, item 9; physics.md "Contact laws": "a scene may instead give K_n, K_s per
// contact type (particle-particle, particle-wall)"; docs/model-decisions.md "Contacts").
import { describe, expect, it } from 'vitest';
import type { SceneInput } from '../src/scenes/schema.ts';
import { SceneError } from '../src/scenes/errors.ts';
import { simulate } from './support/run.ts';

const R = 0.01;
const M = 2500 * Math.PI * R * R;

function resting(contactTypes: SceneInput['contactTypes'] = {}): SceneInput {
  return {
    version: 1, name: 'types', gravity: [0, -9.81],
    materials: { glass: { density: 2500, normalStiffness: 2e6, shearStiffness: 1e6, friction: 0.3 } },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'none', localDamping: 0.7 },
    contactTypes,
    // a column of two discs on a floor
    particles: [{ kind: 'list', material: 'glass', discs: [{ x: 0, y: R, radius: R }, { x: 0, y: 3 * R, radius: R }] }],
    walls: [{ from: [-1, 0], to: [1, 0], material: 'glass' }],
    timeStep: { mode: 'auto', fraction: 0.5, every: 10 },
  };
}

function settle(scene: SceneInput) {
  const sim = simulate(scene);
  for (let n = 0; n < 20_000; n++) sim.step();
  return sim;
}

describe('contact types', () => {
  it('give each type its own stiffness: the settled overlaps are its loads over its K_n', () => {
    // Statics: the floor carries 2 m g, the disc-disc contact m g; overlap = load / K_n of its type.
    const sim = settle(resting({ discDisc: { normalStiffness: 5e5 }, discWall: { normalStiffness: 4e6 } }));
    const g = 9.81;
    const floorOverlap = R - sim.discs.posY[0];
    const pairOverlap = 2 * R - (sim.discs.posY[1] - sim.discs.posY[0]);
    expect(floorOverlap / ((2 * M * g) / 4e6) - 1).toBeCloseTo(0, 4);
    expect(pairOverlap / ((M * g) / 5e5) - 1).toBeCloseTo(0, 4);
    // without contactTypes: the series value 1e6 N/m for both
    const plain = settle(resting());
    expect((R - plain.discs.posY[0]) / ((2 * M * g) / 1e6) - 1).toBeCloseTo(0, 4);
  });

  it('enter the critical time step: a stiffer wall contact lowers dt_crit as sqrt(m / k)', () => {
    const soft = simulate(resting());
    const stiff = simulate(resting({ discWall: { normalStiffness: 1e8, shearStiffness: 1e6 } }));
    // disc 0 touches the floor (1e8 + 1e6) and disc 1 (1e6 + 5e5): k_tran = 1.015e8
    expect(stiff.dtCritical).toBeCloseTo(Math.sqrt(M / (1e8 + 1e6 + 1e6 + 5e5)), 12);
    expect(stiff.dtCritical).toBeLessThan(soft.dtCritical);
  });

  it('set the friction of a type: a disc slides on the floor with its own mu', () => {
    // A disc launched along the floor without spin slides until rolling: the friction decelerates it at mu g.
    const scene = (mu: number): SceneInput => ({
      ...resting({ discWall: { friction: mu } }),
      contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'none', localDamping: 0 },
      particles: [{ kind: 'list', material: 'glass', discs: [{ x: 0, y: R - (M * 9.81) / 1e6, radius: R, vx: 1 }] }],
    });
    const a = simulate(scene(0.1)), b = simulate(scene(0.4));
    for (let n = 0; n < 200; n++) { a.step(); b.step(); }
    // v = 1 - mu g t while sliding (t = 200 dt, well before the rolling point)
    expect(Math.abs((1 - a.discs.velX[0]) / (0.1 * 9.81 * a.time) - 1)).toBeLessThan(0.02);
    expect(Math.abs((1 - b.discs.velX[0]) / (0.4 * 9.81 * b.time) - 1)).toBeLessThan(0.02);
  });

  it('refuse stiffnesses with the Hertz law, naming the field', () => {
    const scene = { ...resting({ discWall: { normalStiffness: 1e6 } }), contactModel: { normal: 'hertz' as const } };
    scene.materials = { glass: { density: 2500, friction: 0.3, shearModulus: 1e9, poissonRatio: 0.2 } };
    try { simulate(scene); throw new Error('not refused'); } catch (e) {
      expect(e).toBeInstanceOf(SceneError);
      expect((e as SceneError).issues.map((i) => i.path)).toContain('contactTypes.discWall.normalStiffness');
    }
  });
});
