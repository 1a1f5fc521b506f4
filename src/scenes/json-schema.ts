/** The scene file's JSON Schema, generated from the zod schema (one source of truth). */
import { z } from 'zod';
import { sceneSchema } from './schema.ts';

export function sceneJsonSchema(): string {
  const schema = z.toJSONSchema(sceneSchema, { io: 'input', unrepresentable: 'any' });
  const document = {
    $id: 'https://dem2d.invalid/scene.schema.json',
    title: 'dem2d scene file, version 1',
    description: 'A 2D disc DEM scene (SI units). Prose: docs/scene-format.md. Cross-field rules are checked by the loaders.',
    ...schema,
  };
  return JSON.stringify(document, null, 2) + '\n';
}
