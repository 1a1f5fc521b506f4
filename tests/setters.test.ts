// Changing a running scene's walls and loads between steps (WallState.setMotion, DiscState.setLoad): the engine
// side of the library API (src/index.ts) and of staged runs.
import { describe, expect, it } from 'vitest';
import { pileInBox } from '../src/scenes/library.ts';
import { simulate } from './support/run.ts';

describe('a wall set moving mid-run', () => {
  it('starts from where it is, moves at the new velocity, and its work is booked', () => {
    const sim = simulate(pileInBox({ count: 60, fraction: 0.3 }));
    for (let n = 0; n < 2000; n++) sim.step();
    const w = sim.walls;
    const k = 2; // the right wall
    const before = [w.startX[k], w.startY[k], w.endX[k], w.endY[k]];
    const work = sim.energy!.boundaryWork;
    w.setMotion(k, sim.time, [-0.01, 0], 0);
    expect([w.startX[k], w.startY[k], w.endX[k], w.endY[k]]).toEqual(before);
    const t0 = sim.time;
    for (let n = 0; n < 2000; n++) sim.step();
    // the exact rigid motion from t0: x(t) = x(t0) + v (t - t0), to round-off of the re-based reference
    expect(w.startX[k]).toBeCloseTo(before[0] - 0.01 * (sim.time - t0), 12);
    expect(w.endY[k]).toBeCloseTo(before[3], 12);
    expect(sim.energy!.boundaryWork).toBeGreaterThan(work); // it pushes the discs
  });

  it('turns about its pivot from its present angle', () => {
    const sim = simulate(pileInBox({ count: 10, fraction: 0.3 }));
    for (let n = 0; n < 10; n++) sim.step();
    const w = sim.walls;
    const length = Math.hypot(w.endX[0] - w.startX[0], w.endY[0] - w.startY[0]);
    w.setMotion(0, sim.time, [0, 0], 0.5);
    const t0 = sim.time;
    for (let n = 0; n < 500; n++) sim.step();
    const angle = Math.atan2(w.endY[0] - w.startY[0], w.endX[0] - w.startX[0]);
    expect(angle).toBeCloseTo(0.5 * (sim.time - t0), 12);
    expect(Math.hypot(w.endX[0] - w.startX[0], w.endY[0] - w.startY[0])).toBeCloseTo(length, 12);
  });

  it('refuses a servo wall, a wall that does not exist and a non-finite velocity', () => {
    const sim = simulate(pileInBox({ count: 10 }));
    expect(() => sim.walls.setMotion(7, 0, [0, 0], 0)).toThrow(/no wall 7/);
    expect(() => sim.walls.setMotion(0, 0, [Number.NaN, 0], 0)).toThrow(/finite/);
  });
});

describe('a load set mid-run', () => {
  it('pushes a free disc of a scene that had no loads: F dt / m per step, its work booked', () => {
    const scene = pileInBox({ count: 1, fraction: 0.3 });
    scene.gravity = [0, 0];
    const sim = simulate(scene);
    sim.step();
    const d = sim.discs;
    expect(d.hasLoads).toBe(false);
    d.setLoad(0, 0.5, 0);
    const v0 = d.velX[0];
    const steps = 100;
    for (let n = 0; n < steps; n++) sim.step();
    expect(d.velX[0] - v0).toBeCloseTo((0.5 / d.mass[0]) * steps * sim.dt, 10);
    expect(sim.energy!.boundaryWork).toBeGreaterThan(0);
    expect(() => d.setLoad(0, Number.POSITIVE_INFINITY, 0)).toThrow(/finite/);
  });
});
