// Mass scaling and stiffness softening (`scaling`; docs/model-decisions.md "Mass scaling and stiffness softening"):
// applied once at load, so a scaled scene is, bit for bit, the unscaled scene with the scaled numbers written in;
// dt_crit grows as sqrt(s_m / s_k); weights are kept; the page's parameters are the user's values; the inertial
// number is the closed form of its definition.
import { describe, expect, it } from 'vitest';
import { parseScene } from '../src/scenes/load.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { stateHash } from '../src/engine/hash.ts';
import { SceneError } from '../src/scenes/errors.ts';
import { discOnFloor, pileInBox } from '../src/scenes/library.ts';
import { traceHeader } from '../src/engine/run.ts';

const S_M = 25, S_K = 0.25;

function run(scene: SceneInput, steps: number): Simulation {
  const sim = new Simulation(parseScene(scene));
  for (let n = 0; n < steps; n++) sim.step();
  return sim;
}

describe('scaling', () => {
  it('is the unscaled scene with the scaled densities, gravity and stiffnesses written in (same state hash)', () => {
    const base = pileInBox({ count: 40, localDamping: 0.3 });
    base.contactTypes = { discWall: { normalStiffness: 2e6, shearStiffness: 1e6 } };
    const scaled: SceneInput = { ...base, scaling: { mass: S_M, stiffness: S_K } };
    const written: SceneInput = structuredClone(base);
    for (const m of Object.values(written.materials)) {
      m.density *= S_M; m.normalStiffness! *= S_K; m.shearStiffness! *= S_K;
    }
    written.gravity = [0, -9.81 / S_M];
    written.contactTypes = { discWall: { normalStiffness: 2e6 * S_K, shearStiffness: 1e6 * S_K } };
    const a = run(scaled, 4000), b = run(written, 4000);
    expect(a.lastContacts).toBeGreaterThan(0);
    expect(stateHash(a)).toBe(stateHash(b));
  });

  it('multiplies dt_crit by sqrt(s_m / s_k) exactly (a lone disc: dt_crit = sqrt(m / k))', () => {
    const scene = discOnFloor({});
    const plain = new Simulation(parseScene(scene));
    const scaled = new Simulation(parseScene({ ...scene, scaling: { mass: S_M, stiffness: S_K } }));
    expect(scaled.dtCritical / plain.dtCritical).toBeCloseTo(Math.sqrt(S_M / S_K), 12);
  });

  it('keeps the weight: a disc at rest on a floor presses it with m g whatever the mass scaling', () => {
    // statics: the floor's load at rest is the true weight m g = rho pi R^2 t g (to the equilibrium run's residual,
    // the unbalanced ratio 1e-9 of the contact force)
    const scene = discOnFloor({ speed: 0 });
    scene.gravity = [0, -9.81];
    scene.contactModel = { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0.7 };
    for (const mass of [1, 100]) {
      const sim = new Simulation(parseScene({ ...scene, scaling: { mass, stiffness: 1 } }));
      for (let n = 0; n < 200_000; n++) { sim.step(null, false, 1e-9); if (sim.ratio !== null && sim.ratio < 1e-9) break; }
      const weight = (sim.discs.mass[0] / mass) * 9.81;
      expect(-sim.walls.forceY[0] / weight).toBeCloseTo(1, 8);
    }
  });

  it('reports the scene\'s own values as its parameters and takes changes in them', () => {
    const scene: SceneInput = { ...pileInBox({ count: 10 }), scaling: { mass: S_M, stiffness: S_K } };
    const sim = new Simulation(parseScene(scene));
    const p = sim.parameters();
    expect(p.materials.sand.density).toBeCloseTo(2650, 9);
    expect(p.materials.sand.normalStiffness).toBeCloseTo(1e6, 3);
    expect(p.gravity[1]).toBeCloseTo(-9.81, 12);
    const dt = sim.dtCritical;
    sim.setParameters({ materials: { sand: { normalStiffness: 4e6, shearStiffness: 2e6 } } });
    expect(sim.parameters().materials.sand.normalStiffness).toBeCloseTo(4e6, 3);
    expect(sim.dtCritical).toBeLessThan(dt); // the stiffer sand, scaled, is stiffer in the model too
  });

  it('refuses a factor out of range, naming the field', () => {
    const scene = pileInBox({ count: 5 });
    expect(() => parseScene({ ...scene, scaling: { mass: 0.5 } })).toThrow(SceneError);
    expect(() => parseScene({ ...scene, scaling: { mass: 0.5 } })).toThrow(/scaling\.mass/);
    expect(() => parseScene({ ...scene, scaling: { stiffness: 2 } })).toThrow(/scaling\.stiffness/);
    expect(() => parseScene({ ...scene, scaling: { stiffness: 0 } })).toThrow(/scaling\.stiffness/);
  });

  it('writes the scaling and the inertial number I = (v / H) d sqrt(rho s_m / p) in the trace header', () => {
    // a 4 x 4 square packing of R = 5 mm (H = 0.04 m, d = 0.01 m), a lid at 0.002 m/s, a servo wall at 1e4 Pa
    const scene: SceneInput = {
      version: 1, name: 'inertial', gravity: [0, 0], scaling: { mass: S_M },
      materials: { glass: { density: 2500, normalStiffness: 1e7, shearStiffness: 5e6, friction: 0.3 } },
      contactModel: { normal: 'linear', tangential: 'coulomb' },
      particles: [{ kind: 'square', material: 'glass', origin: [0.005, 0.005], rows: 4, columns: 4, radius: 0.005 }],
      walls: [
        { from: [0, 0], to: [0.05, 0], material: 'glass' },
        { from: [0.04, 0], to: [0.04, 0.05], material: 'glass', servo: { stress: 1e4, gain: 1e-6, maxSpeed: 0.01 } },
        { from: [0.05, 0.04], to: [0, 0.04], material: 'glass', velocity: [0, -0.002] },
      ],
    };
    const header = traceHeader(new Simulation(parseScene(scene)));
    expect(header.scaling).toEqual({ mass: S_M, stiffness: 1 });
    expect(header.inertialNumber).toBeCloseTo((0.002 / 0.04) * 0.01 * Math.sqrt((2500 * S_M) / 1e4), 14);
    expect(traceHeader(new Simulation(parseScene(pileInBox({ count: 5 })))).inertialNumber).toBeUndefined();
  });
});
