/** Scenes made by code (an assembly relaxed, then cut and bonded): file name in public/scenes/ -> builder. */
import type { SceneInput } from '../scenes/schema.ts';
import { brazilianScene } from './brazilian.ts';
import { biaxialDense, biaxialLoose } from './biaxial.ts';
import { siloScene } from './silo.ts';
import { pavementScene } from './pavement.ts';

export const BUILT_SCENES: Record<string, () => SceneInput> = {
  'brazilian.json': brazilianScene,
  'biaxial-dense.json': biaxialDense,
  'biaxial-loose.json': biaxialLoose,
  'silo.json': () => siloScene(),
  'pavement.json': () => pavementScene(),
};

/** Scenes made by code for the tests only (tests/fixtures/built/, written by `npm run scenes` with the presets and
 *  in the same lock): the pavement ensemble's second road, whose build (settling the layers) took 25-50 s a run. */
export const BUILT_FIXTURES: Record<string, () => SceneInput> = {
  'pavement-road2.json': () => pavementScene({ base: 11, asphalt: 12 }),
};
