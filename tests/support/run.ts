/** Small helpers for the physics tests: build a simulation from a scene object, step until a condition. */
import { parseScene } from '../../src/scenes/load.ts';
import type { SceneInput } from '../../src/scenes/schema.ts';
import { Simulation, type SimulationOptions } from '../../src/engine/simulation.ts';

export function simulate(scene: SceneInput, options: SimulationOptions = {}): Simulation {
  return new Simulation(parseScene(scene), options);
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
