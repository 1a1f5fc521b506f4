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
