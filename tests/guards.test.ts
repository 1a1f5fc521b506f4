// Hard cases and guard rails (issue 6): the stability limit of the time step, the step guards (non-finite
// values, deep overlaps, steps too long to resolve a contact, leaving the domain) with the state kept, initial
// overlaps listed or refused, very stiff contacts.
import { describe, expect, it } from 'vitest';
import { sceneOfState } from '../src/io/save-scene.ts';
import { SceneError } from '../src/scenes/errors.ts';
import { SimulationError } from '../src/engine/errors.ts';
import { dampingRatioFromRestitution } from '../src/laws/damping-viscous.ts';
import { runSimulation } from '../src/engine/run.ts';
import { GLASS, discOnFloor, headOnPair, pileInBox } from '../src/scenes/library.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { schemaOnly, simulate, stateHash } from './support/run.ts';

const M = 2500 * Math.PI * 1e-4; // GLASS disc of radius 0.01 m
const K = 5e5; // disc-floor contact, both GLASS: series of 1e6 and 1e6

function stopOf(sim: Simulation, steps: number): SimulationError | null {
  try {
    for (let n = 0; n < steps; n++) sim.step();
  } catch (error) {
    if (error instanceof SimulationError) return error;
    throw error;
  }
  return null;
}

/** A disc resting on a floor under gravity, pressed 10 % deeper than its static overlap: a 1-DOF oscillator. */
function restingDisc(restitution: number, dt: number): SceneInput {
  const scene = discOnFloor({ restitution, speed: 0 });
  scene.gravity = [0, -9.81];
  const group = scene.particles[0];
  if (group.kind !== 'list') throw new Error('discOnFloor gives a list');
  group.discs[0].y = 0.01 - (1.1 * M * 9.81) / K;
  scene.timeStep = { mode: 'fixed', dt, aboveCritical: 'warn' };
  return scene;
}

describe('time step near and above the stability limit', () => {
  // The true limit of this oscillator under central differences with the dashpot at t - dt/2 (physics.md,
  // "Time step"): omega dt < 2 (sqrt(1 + beta^2) - beta), omega = sqrt(K/m).
  const trueLimit = (e: number) => {
    const beta = dampingRatioFromRestitution(e);
    return (2 / Math.sqrt(K / M)) * (Math.sqrt(1 + beta * beta) - beta);
  };

  it.each([
    [1, 1.01],
    [0.5, 1.05],
  ])('e = %s: bounded at 0.99 of the limit; above it (x %s) the blow-up is caught with dt and the limit named', (e, above) => {
    const stable = simulate(restingDisc(e, 0.99 * trueLimit(e)));
    expect(stopOf(stable, 20_000)).toBeNull();
    const staticOverlap = (M * 9.81) / K;
    expect(0.01 - stable.discs.posY[0]).toBeLessThan(2.5 * staticOverlap); // still resting, amplitude bounded
    const unstable = simulate(restingDisc(e, above * trueLimit(e)));
    expect(unstable.warnings.join()).toMatch(/exceeds the critical time step/);
    const stop = stopOf(unstable, 20_000);
    expect(stop).not.toBeNull();
    expect(stop!.message).toMatch(/dt = .* critical .* \(physics\.md eq\. 65\)/);
  });

  it('the estimate covers the damped normal mode and the rotational mode with a margin', () => {
    // Lone disc on a floor (one contact). Normal mode: 2/omega_n (sqrt(1+beta^2) - beta). Tangential mode of a
    // sticking contact: omega_t^2 = K_s (1/m + R^2/I). The estimate (eq. 65 with the damping factor) must be
    // below both, for soft and stiff shear and both mass models.
    for (const massModel of ['disc', 'sphere'] as const) {
      for (const ratio of [0.1, 1, 4]) {
        for (const e of [1, 0.5, 0.1]) {
          const scene = discOnFloor({ restitution: e, tangential: 'coulomb', speed: 0 });
          scene.massModel = massModel;
          scene.materials = { glass: { ...GLASS, shearStiffness: ratio * GLASS.normalStiffness, restitution: e } };
          const sim = simulate(scene);
          const m = sim.discs.mass[0], inertia = sim.discs.inertia[0], r = 0.01;
          const kn = K, ks = ratio * K;
          const beta = dampingRatioFromRestitution(e);
          const normal = (2 / Math.sqrt(kn / m)) * (Math.sqrt(1 + beta * beta) - beta);
          const tangential = 2 / Math.sqrt(ks * (1 / m + (r * r) / inertia));
          expect(sim.dtCritical).toBeLessThan(Math.min(normal, tangential));
        }
      }
    }
  });
});

describe('step guards stop the run with the state kept', () => {
  it('a non-finite velocity is caught at the next step, naming the disc; nothing moves', () => {
    const sim = simulate(pileInBox({ count: 50 }));
    for (let n = 0; n < 10; n++) sim.step();
    sim.discs.velX[7] = NaN; // what a bug would leave
    const x = Float64Array.from(sim.discs.posX);
    const stop = stopOf(sim, 1);
    expect(stop?.kind).toBe('non-finite');
    expect(stop?.disc).toBe(7);
    expect(stop?.message).toMatch(/disc 7 is not finite/);
    expect(sim.discs.posX).toEqual(x);
    expect(Number.isNaN(sim.discs.posX[7])).toBe(false); // the NaN did not spread into a position
  });

  it('a non-finite spin or angle is caught too (issue 19: a disc of radius 1e-80 m has 1/I = Infinity)', () => {
    // I = m R^2/2 = 3.9e-317 kg m^2 (m = 2500 pi 1e-160 kg), so 1/I overflows and the spin 0 * Infinity is NaN.
    // the loader refuses such a disc (docs/scene-format.md "Physical bounds"); the guard is the line behind it, so the
    // scene goes in past the loader's bounds (schema only)
    const tiny = new Simulation(schemaOnly({ ...pileInBox({ count: 1 }), particles: [{ kind: 'list', material: 'sand', discs: [{ x: 0.05, y: 0.05, radius: 1e-80 }] }] }));
    expect(tiny.discs.invInertia[0]).toBe(Infinity);
    const stop = stopOf(tiny, 1);
    expect(stop?.kind).toBe('non-finite');
    expect(stop?.message).toMatch(/spin, position or angle of disc 0 is not finite/);
    for (const field of ['angVel', 'angle'] as const) {
      const sim = simulate(pileInBox({ count: 50 }));
      for (let n = 0; n < 10; n++) sim.step();
      sim.discs[field][3] = field === 'angle' ? Infinity : NaN;
      const caught = stopOf(sim, 1);
      expect(caught?.kind, field).toBe('non-finite');
      expect(caught?.disc, field).toBe(3);
    }
  });

  it('an overlap deeper than guards.maxOverlap stops the run, naming both bodies and the time step', () => {
    // A soft disc shot into a floor at 5 m/s: peak overlap v sqrt(m/K) = 5 * 0.00125 = 0.0063 m, 0.63 R.
    const sim = simulate(discOnFloor({ speed: 5, fraction: 0.05 }));
    const stop = stopOf(sim, 10_000);
    expect(stop?.kind).toBe('overlap');
    expect(stop?.message).toMatch(/disc 0 and wall 0 overlap by 0\.5\d* of the smaller radius/);
    expect(stop?.message).toMatch(/guards\.maxOverlap = 0\.5/);
    // state kept: the same state as a run stopped one step earlier
    const again = simulate(discOnFloor({ speed: 5, fraction: 0.05 }));
    for (let n = 0; n < stop!.step; n++) again.step();
    expect(stateHash(sim)).toBe(stateHash(again));
  });

  it('a step longer than guards.maxTravel of a radius stops the run; above warnTravel it warns once', () => {
    const fast = discOnFloor({ speed: 0, tangentialSpeed: 0 });
    fast.gravity = [0, 0];
    const group = fast.particles[0];
    if (group.kind !== 'list') throw new Error('list');
    group.discs[0].y = 0.5; // far above the floor
    group.discs[0].vx = 0.3 * 0.01 / 1e-4; // 0.3 R per step at dt = 1e-4 s
    fast.timeStep = { mode: 'fixed', dt: 1e-4 };
    const warned = simulate(fast);
    expect(stopOf(warned, 10)).toBeNull();
    expect(warned.warnings.filter((w) => /moves 0\.300 of its radius/.test(w))).toHaveLength(1);
    group.discs[0].vx = 0.6 * 0.01 / 1e-4; // 0.6 R per step: could jump a thin wall
    const stopped = simulate(fast);
    const stop = stopOf(stopped, 10);
    expect(stop?.kind).toBe('travel');
    expect(stop?.step).toBe(0);
    expect(stop?.message).toMatch(/would move 0\.600 of its radius/);
  });

  it('a disc leaving guards.domain stops the run, naming it; the runner keeps the samples and says why', () => {
    const scene = discOnFloor({ speed: 0 });
    scene.gravity = [0, 0];
    const group = scene.particles[0];
    if (group.kind !== 'list') throw new Error('list');
    group.discs[0].y = 0.5;
    group.discs[0].vx = 1;
    scene.guards = { domain: [-1, -1, 1, 1] };
    scene.timeStep = { mode: 'fixed', dt: 1e-4 };
    scene.run = { steps: 20_000 };
    scene.record = { every: 1000 };
    const sim = simulate(scene);
    const trace = runSimulation(sim);
    expect(trace.summary.stoppedBy).toBe('guard');
    expect(trace.summary.error).toMatch(/disc 0 left the domain \[-1, -1, 1, 1\]/);
    expect(sim.discs.posX[0]).toBeGreaterThan(1);
    expect(sim.discs.posX[0]).toBeLessThan(1 + 1e-4 + 1e-12); // stopped at the first step outside
    expect(trace.samples.length).toBe(11);
  });
});

describe('discs leaving the domain with guards.outside "remove"', () => {
  it('when the last free disc is removed, dt_crit is infinite and the step keeps its dt (not dt = time = Infinity)', () => {
    // docs/model-decisions.md "Critical time step": both discs start outside the domain and leave the run at step 0;
    // the re-estimate at step 10 sees no free disc; after 20 steps the time is 20 dt, dt the one set at load.
    const scene = headOnPair();
    scene.guards = { domain: [10, 10, 11, 11], outside: 'remove' };
    scene.timeStep = { mode: 'auto', fraction: 0.5, every: 10 };
    const sim = simulate(scene);
    const dt = sim.dt;
    const trace = runSimulation(sim, { steps: 20, every: 1 });
    expect(trace.summary).toMatchObject({ stoppedBy: 'steps', steps: 20 });
    expect(trace.summary.removed.length).toBe(2);
    expect(trace.samples.map((s) => s.dt)).toEqual(new Array(20).fill(dt));
    expect(trace.samples.at(-1)!.dtCritical).toBe(Infinity);
    expect(sim.time).toBeCloseTo(20 * dt, 15);
  });

  it('are taken out of the run and counted; the others go on; the ledger books the energy they took', () => {
    // A pile in an open box whose right wall is missing: discs roll off the floor's edge and fall out of the domain.
    const scene = pileInBox({ count: 120, restitution: 0.5, fraction: 0.2 });
    scene.walls = scene.walls!.slice(0, 2); // floor and left wall only
    scene.guards = { domain: [-0.05, -0.05, 0.25, 1], outside: 'remove' };
    scene.run = { steps: 30_000 };
    scene.record = { every: 1000 };
    const sim = simulate(scene);
    const trace = runSimulation(sim);
    expect(trace.summary.stoppedBy).toBe('steps');
    expect(trace.summary.removed.length).toBeGreaterThan(5);
    expect(sim.removed.length).toBe(trace.summary.removed.length);
    const gone = new Set(sim.removed.map((r) => r.id));
    for (const id of gone) {
      expect(sim.discs.motion[id]).toBe(3);
      expect(sim.discs.posY[id] < -0.05 || sim.discs.posX[id] > 0.25 || sim.discs.posX[id] < -0.05).toBe(true);
    }
    // no pair with a removed disc is in contact
    const dp = sim.neighbors.discPairs;
    for (let i = 0; i < sim.discs.count; i++) {
      for (let k = dp.rowStart[i]; k < dp.rowStart[i + 1]; k++) {
        if (dp.active[k]) expect(gone.has(i) || gone.has(dp.partner[k])).toBe(false);
      }
    }
    // removed discs leave with their energy (falling: large kinetic, negative potential); the ledger still closes
    // to its O(dt) residual: 1.3 % of the energy moved at f = 0.2 without removal (conservation.test.ts)
    const e = sim.energy!;
    expect(e.removed).not.toBe(0);
    expect(Math.abs(e.residual)).toBeLessThan(0.02 * (e.dashpot + e.slip + Math.abs(e.removed)));
  });
});

describe('initial overlaps', () => {
  const overlapping = (policy: 'allow' | 'error'): SceneInput => ({
    version: 1, name: 'overlap', gravity: [0, 0],
    materials: { g: GLASS },
    particles: [{ kind: 'list', material: 'g', discs: [
      { x: 0, y: 0, radius: 0.01 }, { x: 0.015, y: 0, radius: 0.01 }, // overlap 0.5 R
      { x: 0.1, y: 0, radius: 0.01 }, { x: 0.1, y: 0, radius: 0.004 }, // fully inside, coincident centres
      { x: 0.2, y: 0, radius: 0.01 }, { x: 0.22, y: 0, radius: 0.01 }, // touching exactly: not an overlap
    ] }],
    guards: { initialOverlap: policy, maxOverlap: 100, maxTravel: 100, warnTravel: 100 },
    timeStep: { mode: 'auto', fraction: 0.1 },
  });

  it('are listed on load, deepest first; touching discs are not overlaps', () => {
    const sim = simulate(overlapping('allow'));
    expect(sim.initialOverlaps.count).toBe(2);
    expect(sim.initialOverlaps.deepest.map((o) => [o.disc, o.partner])).toEqual([[2, 3], [0, 1]]);
    expect(sim.initialOverlaps.deepest[0].fraction).toBeCloseTo(3.5, 12); // (0.01 + 0.004) / 0.004
    expect(sim.warnings[0]).toMatch(/2 overlaps at t = 0/);
  });

  it('shallow ones (a settled assembly\'s contacts, at most 0.01 R) are counted, not warned; "error" still refuses them', () => {
    const scene: SceneInput = { ...overlapping('allow'), particles: [{ kind: 'list', material: 'g', discs: [
      { x: 0, y: 0, radius: 0.01 }, { x: 0.01995, y: 0, radius: 0.01 }, // overlap 0.005 R: shallow
    ] }] };
    const sim = simulate(scene);
    expect(sim.initialOverlaps.count).toBe(1);
    expect(sim.warnings.filter((w) => /overlap/.test(w))).toEqual([]);
    expect(() => simulate({ ...scene, guards: { initialOverlap: 'error' } })).toThrow(/1 overlap at t = 0/);
  });

  it('"settled" runs deep ones as a settled assembly\'s contacts: counted, never warned of; a saved state says so', () => {
    const sim = simulate({ ...overlapping('allow'), guards: { initialOverlap: 'settled', maxOverlap: 100, maxTravel: 100, warnTravel: 100 } });
    expect(sim.initialOverlaps.count).toBe(2); // the same 3.5 R and 0.5 R overlaps that "allow" warns of (above)
    expect(sim.warnings.filter((w) => /overlap/.test(w))).toEqual([]);
    sim.step();
    // A scene that refused overlaps, run into contact and saved: the saved file loads (its overlaps are contacts).
    const strict = simulate({ ...overlapping('error'), particles: [{ kind: 'list', material: 'g', discs: [
      { x: 0, y: 0, radius: 0.01 }, { x: 0.021, y: 0, radius: 0.01, vx: -1 },
    ] }] });
    for (let n = 0; n < 200 && strict.lastContacts === 0; n++) strict.step();
    strict.step();
    expect(strict.lastContacts).toBe(1);
    const saved = sceneOfState(strict);
    expect(saved.guards?.initialOverlap).toBe('settled');
    const reloaded = simulate(saved);
    expect(reloaded.initialOverlaps.count).toBe(1);
    expect(reloaded.warnings.filter((w) => /overlap/.test(w))).toEqual([]);
  });

  it('are refused with guards.initialOverlap "error", naming the pairs', () => {
    let error: unknown;
    try { simulate(overlapping('error')); } catch (e) { error = e; }
    expect(error).toBeInstanceOf(SceneError);
    expect((error as SceneError).message).toMatch(/particles: 2 overlaps at t = 0 .*disc 2 and disc 3 by 3\.50/);
  });

  it('a disc fully inside another feels a finite repulsion along the fallback normal (1, 0)', () => {
    const sim = simulate(overlapping('allow'));
    sim.step();
    // K_n (R_i + R_j - 0) = 5e5 * 0.014 = 7000 N on the small disc in +x
    expect(sim.discs.forceX[3]).toBeCloseTo(7000, 6);
    expect(sim.discs.forceY[3]).toBe(0);
  });
});

describe('very stiff contacts', () => {
  it('K_n = 1e12 N/m gives a nanosecond step, used as estimated (nothing raises dt)', () => {
    const scene = discOnFloor({ speed: 0.1 });
    scene.materials = { glass: { ...GLASS, normalStiffness: 1e12, shearStiffness: 1e12 } };
    scene.timeStep = { mode: 'auto', fraction: 0.5, every: 1 };
    const sim = simulate(scene);
    const expected = Math.sqrt(M / 5e11); // lone disc against the floor: series of two 1e12 bodies
    expect(sim.dtCritical).toBeCloseTo(expected, 20);
    for (let n = 0; n < 1000; n++) sim.step();
    expect(sim.dt).toBeLessThan(1e-6);
    expect(sim.dt).toBe(0.5 * sim.dtCritical);
  });
});
