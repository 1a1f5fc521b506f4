/**
 * The builders' preparation run (an assembly grown, consolidated or relaxed before it is saved as a scene): the
 * scene run as it says, recording nothing, and the state returned. A run that a guard stopped is an error naming
 * the stage (a scene built from it would be a broken state).
 */
import { parseScene } from '../scenes/load.ts';
import type { SceneInput } from '../scenes/schema.ts';
import { Simulation } from '../engine/simulation.ts';
import { runSimulation } from '../engine/run.ts';

export function settle(scene: SceneInput, stage: string): Simulation {
  const sim = new Simulation(parseScene({ ...scene, record: { every: 1_000_000, particles: false, energy: false, walls: false } }));
  const trace = runSimulation(sim);
  if (trace.summary.stoppedBy === 'guard') throw new Error(`${stage} did not settle: ${trace.summary.error}`);
  return sim;
}
