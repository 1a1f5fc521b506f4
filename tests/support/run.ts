/** Small helpers for the physics tests: build a simulation from a scene object, step until a condition. */
import { parseScene } from '../../src/scenes/load.ts';
import { sceneSchema, type Scene, type SceneInput } from '../../src/scenes/schema.ts';
import { Simulation, type SimulationOptions } from '../../src/engine/simulation.ts';

/**
 * The loader bounds guards.maxOverlap, maxTravel and warnTravel below 1 radius (docs/scene-format.md "Physical
 * bounds"). Engine tests of deep overlaps turn the guards off on purpose with values of 1 or more: those are set
 * on the validated scene, past the loader, everything else validated as usual.
 */
/**
 * A scene checked by the schema alone, past the loader's physical bounds (docs/scene-format.md): for engine tests
 * of states the loader refuses, e.g. the non-finite guard on a disc of 1e-80 m (its moment of inertia subnormal).
 */
export function schemaOnly(scene: SceneInput): Scene {
  return sceneSchema.parse(scene);
}

export function simulate(scene: SceneInput, options: SimulationOptions = {}): Simulation {
  const guards: Record<string, unknown> = { ...(scene.guards ?? {}) };
  const past: Record<string, number> = {};
  for (const key of ['maxOverlap', 'maxTravel', 'warnTravel']) {
    const v = guards[key];
    if (typeof v === 'number' && v >= 1) { past[key] = v; delete guards[key]; }
  }
  const parsed = parseScene({ ...scene, guards });
  return new Simulation({ ...parsed, guards: { ...parsed.guards, ...past } }, options);
}

export interface ImpactRecord {
  /** Time of the first step with a contact and of the first step after it without one (s). */
  contactStart: number;
  contactEnd: number;
}

/** Steps until the first contact has come and gone (or maxSteps); returns when it was seen. */
export function runThroughImpact(sim: Simulation, maxSteps = 200_000): ImpactRecord {
  let start = -1;
  for (let n = 0; n < maxSteps; n++) {
    const t = sim.time;
    sim.step();
    if (sim.lastContacts > 0 && start < 0) start = t;
    if (sim.lastContacts === 0 && start >= 0) return { contactStart: start, contactEnd: t };
  }
  throw new Error('the impact did not end');
}

/** Equal hashes mean bit-identical states (src/engine/hash.ts). */
export { stateHash } from '../../src/engine/hash.ts';

/**
 * Steps `steps` times and returns the band of kinetic + strain energy relative to its value at the first step:
 * [(E0 - min)/E0, (max - E0)/E0]. Needs the ledger on.
 */
export function energyBand(sim: Simulation, steps: number): [number, number] {
  let e0 = NaN, lo = Infinity, hi = -Infinity;
  for (let n = 0; n < steps; n++) {
    sim.step();
    const e = sim.energy!;
    const total = e.kinetic + e.strain;
    if (n === 0) e0 = total;
    if (total < lo) lo = total;
    if (total > hi) hi = total;
  }
  return [(e0 - lo) / e0, (hi - e0) / e0];
}
