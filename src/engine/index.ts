/** The engine's public surface: load a scene, make a simulation, run it, write its trace. */
export { parseScene, parseSceneText, SceneError } from '../scenes/load.ts';
export type { Scene, SceneInput } from '../scenes/schema.ts';
export { Simulation } from './simulation.ts';
export type { EnergyLedger, Sample } from './simulation.ts';
export { runScene } from './run.ts';
