// Deep initial overlaps (issue 6, case 4): listed on load; refused, or relaxed in a labelled phase with capped
// moves (docs/model-decisions.md "Relaxing initial overlaps"); a disc inside another feels a finite force.
import { describe, expect, it } from 'vitest';
import type { SceneInput } from '../src/scenes/schema.ts';
import { SceneError } from '../src/scenes/errors.ts';
import { runSimulation } from '../src/engine/run.ts';
import { simulate } from './support/run.ts';

const R = 0.01;
function overlapping(initialOverlap: 'allow' | 'error' | 'relax', extra: Partial<SceneInput['guards']> = {}): SceneInput {
  return {
    version: 1, name: 'deep-overlaps', gravity: [0, 0],
    materials: { glass: { density: 2500, normalStiffness: 1e6, shearStiffness: 5e5, friction: 0.3 } },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'none' },
    particles: [{ kind: 'list', material: 'glass', discs: [
      { x: 0, y: 0.05, radius: R }, { x: 0, y: 0.05, radius: 0.5 * R }, // a disc inside another (same centre)
      { x: 0.015, y: 0.05, radius: R }, // half overlapping the first
      { x: 0.05, y: 0.002, radius: R }, // deep into the floor
      { x: 0.08, y: 0.05, radius: R, vx: 0.1, spin: 2 }, // untouched, moving
    ] }],
    walls: [{ from: [-0.1, 0], to: [0.2, 0], material: 'glass' }],
    guards: { initialOverlap, ...extra },
    timeStep: { mode: 'auto', fraction: 0.5 },
  };
}

describe('deep initial overlaps', () => {
  it('are relaxed before t = 0 when the scene says so: no overlap left, velocities kept, nothing launched', () => {
    const sim = simulate(overlapping('relax'));
    expect(sim.relax!.before).toBeGreaterThanOrEqual(1); // the inner disc is wholly inside: delta >= its radius
    expect(sim.relax!.after).toBe(0);
    expect(sim.relax!.iterations).toBeGreaterThan(1);
    expect(sim.initialOverlaps.count).toBe(0);
    expect(sim.discs.velX[4]).toBe(0.1);
    expect(sim.discs.angVel[4]).toBe(2);
    const trace = runSimulation(sim, { steps: 2000 });
    expect(trace.summary.stoppedBy).toBe('steps');
    expect(trace.summary.relax).toEqual(sim.relax);
    // Relaxed to within 1e-9 R: the leftover overlaps hold at most K_n 1e-9 R = 1e-5 N, which can give the
    // 0.2-0.8 g discs at most ~1e-5 m/s over the run; nothing is launched.
    for (let i = 0; i < 4; i++) expect(Math.hypot(sim.discs.velX[i], sim.discs.velY[i])).toBeLessThan(1e-4);
  });

  it('are refused with "error", and stop the run at once with "allow" (the overlap guard)', () => {
    expect(() => simulate(overlapping('error'))).toThrow(SceneError);
    const sim = simulate(overlapping('allow'));
    expect(sim.initialOverlaps.count).toBe(3); // 0-1 (inside), 0-2, 3-floor; 1-2 just touch
    expect(sim.initialOverlaps.deepest[0].fraction).toBeGreaterThanOrEqual(1);
    expect(runSimulation(sim, { steps: 10 }).summary.stoppedBy).toBe('guard');
  });

  it('give a disc inside another a finite repulsion K_n delta', () => {
    const sim = simulate(overlapping('allow', { maxOverlap: 100, maxTravel: 100, warnTravel: 100 }));
    sim.step();
    // disc 1 (inside disc 0, same centre): n = (1, 0), delta = 1.5 R, force K_n delta along -x on disc 0's partner
    const dp = sim.neighbors.discPairs;
    let k = dp.rowStart[0];
    while (dp.partner[k] !== 1) k++;
    expect(dp.normalForce[k]).toBeCloseTo(5e5 * 1.5 * R, 9);
    expect(Number.isFinite(sim.discs.forceX[1])).toBe(true);
  });
});
