// Applied loads (docs/model-decisions.md "Bodies", `load`; PFC's force-app): a constant force on a free disc, seen by
// the contacts' statics, local damping and the integration, and booked in the ledger as boundary work.
import { describe, expect, it } from 'vitest';
import type { SceneInput } from '../src/scenes/schema.ts';
import { parseScene } from '../src/scenes/load.ts';
import { SceneError } from '../src/scenes/errors.ts';
import { sceneOfState } from '../src/io/save-scene.ts';
import { simulate } from './support/run.ts';

const R = 0.01;
const M = 2500 * Math.PI * R * R; // disc mass, thickness 1
const G = 9.81;

function onFloor(load: [number, number], extra: Partial<SceneInput> = {}): SceneInput {
  return {
    version: 1, name: 'loaded', gravity: [0, -G],
    materials: { glass: { density: 2500, normalStiffness: 2e6, shearStiffness: 1e6, friction: 0.3 } },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'none', localDamping: 0.7 },
    particles: [{ kind: 'list', material: 'glass', discs: [{ x: 0, y: R, radius: R, load }] }],
    walls: [{ from: [-1, 0], to: [1, 0], material: 'glass' }],
    timeStep: { mode: 'auto', fraction: 0.5, every: 10 },
    ...extra,
  };
}

describe('applied loads', () => {
  it('press a disc into the floor: the settled overlap is (m g + F) / K_n', () => {
    // Statics: the floor carries the weight and the load; K_n = 1e6 N/m (two 2e6 bodies in series).
    const F = 50 * M * G;
    const sim = simulate(onFloor([0, -F]));
    for (let n = 0; n < 20_000; n++) sim.step();
    const overlap = R - sim.discs.posY[0];
    expect(overlap / ((M * G + F) / 1e6) - 1).toBeCloseTo(0, 6);
    // the floor's reaction is the weight plus the load
    expect(-sim.walls.forceY[0] / (M * G + F) - 1).toBeCloseTo(0, 6);
  });

  it('accelerate a free disc exactly as central differences do: x_n = x_0 + a dt^2 n(n+1)/2, the ledger closed', () => {
    // From rest with constant a = F/m: v_{n+1/2} = a dt (n+1), x_{n+1} = x_n + v_{n+1/2} dt, so
    // x_n = x_0 + a dt^2 n(n+1)/2. The kinetic energy equals the load's work: the residual is round-off.
    const F: [number, number] = [3, -4];
    const scene = onFloor(F, { gravity: [0, 0], walls: [], timeStep: { mode: 'fixed', dt: 1e-4 }, contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'none', localDamping: 0 } });
    const sim = simulate(scene);
    const dt = 1e-4, n = 1000;
    for (let k = 0; k < n; k++) sim.step();
    const ax = F[0] / M, ay = F[1] / M;
    expect(sim.discs.posX[0]).toBeCloseTo((ax * dt * dt * n * (n + 1)) / 2, 12);
    expect(sim.discs.posY[0] - R).toBeCloseTo((ay * dt * dt * n * (n + 1)) / 2, 12);
    const e = sim.energy!;
    expect(e.boundaryWork).toBeGreaterThan(0);
    expect(Math.abs(e.residual)).toBeLessThan(1e-12 * e.boundaryWork);
  });

  it('are balanced by the contacts at rest: a disc loaded sideways into a wall settles with the wall carrying the load', () => {
    // Pushed down and sideways into a wall, frictionless (with friction the floor and wall would share the sideways
    // load, a statically indeterminate split): statics, the wall carries exactly the sideways load.
    const scene = onFloor([-0.5 * M * G, -2 * M * G], { walls: [{ from: [-1, 0], to: [1, 0], material: 'glass' }, { from: [-R, 1], to: [-R, -1], material: 'glass' }] });
    scene.particles = [{ kind: 'list', material: 'glass', discs: [{ x: 0, y: R, radius: R, load: [-0.5 * M * G, -2 * M * G] }] }];
    scene.materials.glass.friction = 0;
    const sim = simulate(scene);
    for (let n = 0; n < 60_000; n++) sim.step();
    const side = sim.walls.forceX[1];
    expect(side / (-0.5 * M * G) - 1).toBeCloseTo(0, 6);
    expect(-sim.walls.forceY[0] / (3 * M * G) - 1).toBeCloseTo(0, 6);
  });

  it('are refused on a driven disc, naming the field', () => {
    const scene = onFloor([0, -1]);
    scene.particles = [{ kind: 'list', material: 'glass', discs: [{ x: 0, y: R, radius: R, motion: 'fixed', load: [0, -1] }] }];
    expect(() => parseScene(scene)).toThrow(SceneError);
    expect(() => parseScene(scene)).toThrow(/particles\.0\.discs\.0\.load.*driven disc may not carry a load/);
  });

  it('stop acting while the mouse drives the disc and act again when it lets go', () => {
    const sim = simulate(onFloor([0, 5], { gravity: [0, 0], walls: [], timeStep: { mode: 'fixed', dt: 1e-4 } }));
    sim.drive(0, [0, 0]);
    for (let n = 0; n < 100; n++) sim.step();
    expect(sim.discs.posY[0]).toBe(R);
    sim.drive(0, null);
    for (let n = 0; n < 100; n++) sim.step();
    expect(sim.discs.velY[0]).toBeGreaterThan(0);
  });

  it('are saved with the scene', () => {
    const sim = simulate(onFloor([1.5, -2]));
    for (let n = 0; n < 10; n++) sim.step();
    const saved = sceneOfState(sim);
    const group = saved.particles[0];
    expect(group.kind === 'list' && group.discs[0].load).toEqual([1.5, -2]);
  });

  it('cost nothing in a scene without them: no load arrays', () => {
    const scene = onFloor([0, 0]);
    scene.particles = [{ kind: 'list', material: 'glass', discs: [{ x: 0, y: R, radius: R }] }];
    const sim = simulate(scene);
    expect(sim.discs.hasLoads).toBe(false);
    expect(sim.discs.loadX.length).toBe(0);
  });
});
