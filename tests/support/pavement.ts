/** The pavement's loading run, shared by its tests: a road's scene loaded for `steps` steps, and the change of
 * sigma_yy (Pa, compression positive) the load made in each point of its depth profiles. */
import type { Scene } from '../../src/scenes/schema.ts';
import { Simulation } from '../../src/engine/simulation.ts';
import { measureCircles } from '../../src/engine/measure.ts';

export interface LoadedRoad {
  sim: Simulation;
  /** Per profile, per point: the mean over its circles of sigma_yy after the loading minus before (Pa). */
  profiles: number[][];
  /** Per profile, per point: the half-plane's sigma_z averaged over the same circles (Pa). */
  references: number[][];
}

export function loadRoad(scene: Scene, steps: number): LoadedRoad {
  return loadRoadAt(scene, [steps])[0];
}

/** One loading run, read at each of `checkpoints` (steps, ascending): the road at each (its `sim` the last). */
export function loadRoadAt(scene: Scene, checkpoints: number[]): LoadedRoad[] {
  const sim = new Simulation(scene);
  const before = measureCircles(sim);
  const out: LoadedRoad[] = [];
  let n = 0;
  for (const checkpoint of checkpoints) {
    for (; n < checkpoint; n++) sim.step();
    const after = measureCircles(sim);
    const change = (name: string) => after.find((c) => c.name === name)!.stress[3] - before.find((c) => c.name === name)!.stress[3];
    out.push({
      sim,
      profiles: scene.profiles.map((p) => p.points.map((names) => names.reduce((s, m) => s + change(m), 0) / names.length)),
      references: scene.profiles.map((p) => p.reference!.values),
    });
  }
  return out;
}

/** Steps of loading: 0.034 s; the circles change by under 1 % from here to 60,000 steps. */
export const LOADING_STEPS = 20_000;
