/** Scenes made by code (an assembly relaxed, then cut and bonded): file name in public/scenes/ -> builder. */
import type { SceneInput } from '../scenes/schema.ts';
import { brazilianScene } from './brazilian.ts';
import { biaxialDense, biaxialLoose } from './biaxial.ts';
import { siloScene } from './silo.ts';
import { calibratedMaterials, pavementScene, type Calibration } from './pavement.ts';
import { pavementCyclesScene, repeatedLoadBed } from './repeated-load.ts';

/** The page's road, built once for both presets that use it. */
let road: SceneInput | null = null;
const pageRoad = () => (road ??= pavementScene());

export const BUILT_SCENES: Record<string, () => SceneInput> = {
  'brazilian.json': brazilianScene,
  'biaxial-dense.json': biaxialDense,
  'biaxial-loose.json': biaxialLoose,
  'silo.json': () => siloScene(),
  'pavement.json': () => structuredClone(pageRoad()),
  'pavement-cycles.json': () => pavementCyclesScene(structuredClone(pageRoad())),
};

/** Scenes made by code for the tests only (tests/fixtures/built/, written by `npm run scenes` with the presets and
 *  in the same lock): the pavement ensemble's second road, whose build (settling the layers) took 25-50 s a run. */
export const BUILT_FIXTURES: Record<string, () => SceneInput> = {
  'pavement-road2.json': () => pavementScene({ base: 11, asphalt: 12 }),
  'repeated-load-bed.json': () => repeatedLoadBed(),
};

/** Fixtures built from a calibration file (its path from the repository's root; `npm run scenes` reads it and the
 *  lock hashes it with the sources): the first road of docs/pavement.md (table 3's materials, base seed 11),
 *  which the report's smoke test loads instead of building it again (its build takes about 25 s). */
export const TABLE3_ROAD = { calibration: 'tools/calibration/table3.calibrated.json', seeds: { base: 11, asphalt: 12 } };
export const CALIBRATED_FIXTURES: Record<string, { calibration: string; build: (cal: Calibration) => SceneInput }> = {
  'pavement-table3-road.json': { calibration: TABLE3_ROAD.calibration, build: (cal) => pavementScene(TABLE3_ROAD.seeds, calibratedMaterials(cal)) },
};
