/**
 * Reading a scene: text or a parsed object in, a validated `Scene` (defaults filled) out, or a `SceneError`
 * whose message names each offending field by its path and says why. Nothing else escapes: JSON syntax errors,
 * non-finite numbers (JSON.parse reads 1e999 as Infinity) and oversize input all become SceneErrors.
 */
import type { z } from 'zod';
import { sceneSchema, type Scene } from './schema.ts';

/** Scene files above this size are refused before parsing (a 1,000,000-disc explicit list fits in it). */
export const MAX_SCENE_BYTES = 128 * 1024 * 1024;

export interface SceneIssue {
  /** Dotted path of the field, e.g. `materials.glass.density` or `particles.0.discs.3.radius`. */
  path: string;
  message: string;
}

export class SceneError extends Error {
  readonly issues: SceneIssue[];

  constructor(issues: SceneIssue[]) {
    super(issues.map((i) => (i.path ? `${i.path}: ${i.message}` : i.message)).join('\n'));
    this.name = 'SceneError';
    this.issues = issues;
  }

  static at(path: string, message: string): SceneError {
    return new SceneError([{ path, message }]);
  }
}

function pathOf(path: readonly PropertyKey[]): string {
  return path.map((p) => String(p)).join('.');
}

function describe(issue: z.core.$ZodIssue): string {
  if (issue.code === 'unrecognized_keys') return `unknown key${issue.keys.length > 1 ? 's' : ''} ${issue.keys.map((k) => `"${k}"`).join(', ')}`;
  if (issue.code === 'invalid_type' && issue.expected === 'number') return `${issue.message} (numbers must be finite)`;
  return issue.message;
}

/** Validates a parsed JSON value as a scene. */
export function parseScene(value: unknown): Scene {
  if (typeof value === 'object' && value !== null && !Array.isArray(value)) {
    const version = (value as Record<string, unknown>).version;
    if (version !== undefined && version !== 1) {
      throw SceneError.at('version', `unknown version ${JSON.stringify(version)}: this program reads version 1`);
    }
  }
  const result = sceneSchema.safeParse(value);
  if (!result.success) {
    throw new SceneError(result.error.issues.map((issue) => ({ path: pathOf(issue.path), message: describe(issue) })));
  }
  return result.data;
}

/** Parses JSON text (a file, a shared link's payload) and validates it as a scene. */
export function parseSceneText(text: string): Scene {
  if (text.length > MAX_SCENE_BYTES) throw SceneError.at('', `the scene is ${text.length} bytes: more than the cap of ${MAX_SCENE_BYTES}`);
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch (error) {
    throw SceneError.at('', `not valid JSON: ${(error as Error).message}`);
  }
  return parseScene(value);
}
