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

/** FNV-1a over the bytes of the state arrays: equal hashes mean bit-identical states. */
export function stateHash(sim: Simulation): string {
  const d = sim.discs;
  let h = 0x811c9dc5;
  for (const a of [d.posX, d.posY, d.velX, d.velY, d.angle, d.angVel]) {
    const bytes = new Uint8Array(a.buffer, a.byteOffset, a.byteLength);
    for (let k = 0; k < bytes.length; k++) h = Math.imul(h ^ bytes[k], 0x01000193);
  }
  return (h >>> 0).toString(16);
}
