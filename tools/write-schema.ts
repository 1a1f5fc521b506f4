/**
 * Writes public/scene.schema.json, the JSON Schema (2020-12) of the scene file, from the zod schema. The
 * cross-field rules (material names exist, particle cap, box size, distinct wall ends) are in the loaders, not in
 * the JSON Schema. `tests/schema.test.ts` fails when the committed file is stale.
 */
import { writeFileSync } from 'node:fs';
import { sceneJsonSchema } from '../src/scenes/json-schema.ts';

const path = new URL('../public/scene.schema.json', import.meta.url);
writeFileSync(path, sceneJsonSchema());
process.stdout.write(`wrote ${path.pathname}\n`);
