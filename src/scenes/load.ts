/**
 * Reading a scene: text or a parsed object in, a validated `Scene` (defaults filled) out, or a `SceneError`
 * whose message names each offending field by its path and says why. Nothing else escapes: JSON syntax errors,
 * non-finite numbers (JSON.parse reads 1e999 as Infinity) and oversize input all become SceneErrors.
 */
import type { z } from 'zod';
import { sceneSchema, type Scene } from './schema.ts';
import { checkPhysicalBounds } from './bounds.ts';
import { modelScene } from './scaling.ts';
import { SceneError, type SceneIssue } from './errors.ts';

/** Scene files above this size are refused before parsing (a 1,000,000-disc explicit list fits in it). */
export const MAX_SCENE_BYTES = 128 * 1024 * 1024;

function pathOf(path: readonly PropertyKey[]): string {
  return path.map((p) => String(p)).join('.');
}

/** zod's message without its generic "Invalid input: " opening (the path and the rest say it). */
function plain(message: string): string {
  return message.replace(/^Invalid input: /, '');
}

function describe(issue: z.core.$ZodIssue): string {
  if (issue.code === 'unrecognized_keys') return `unknown key${issue.keys.length > 1 ? 's' : ''} ${issue.keys.map((k) => `"${k}"`).join(', ')}`;
  if (issue.code === 'invalid_type' && / received undefined$/.test(issue.message)) return `required (a ${issue.expected}), missing`;
  if (issue.code === 'invalid_type' && issue.expected === 'number') return `${plain(issue.message)} (numbers must be finite)`;
  return plain(issue.message);
}

/**
 * zod's issues as messages with paths. A union that no form matches says only "Invalid input": its messages are
 * those of the form it came nearest to (fewest issues; the first on a tie), under the union's path.
 */
export function issuesOf(issues: readonly z.core.$ZodIssue[], prefix: readonly PropertyKey[] = []): SceneIssue[] {
  const out: SceneIssue[] = [];
  for (const issue of issues) {
    const path = [...prefix, ...issue.path];
    if (issue.code === 'invalid_union' && issue.errors.length > 0) {
      let nearest = issue.errors[0];
      for (const branch of issue.errors) if (branch.length < nearest.length) nearest = branch;
      out.push(...issuesOf(nearest, path));
    } else if (issue.code === 'invalid_union') {
      out.push({ path: pathOf(path), message: issue.message === 'Invalid input' ? 'matches none of the allowed forms' : plain(issue.message) });
    } else {
      out.push({ path: pathOf(path), message: describe(issue) });
    }
  }
  return out;
}

/** Validates a parsed JSON value as a scene: the schema, then the physical bounds. */
export function parseScene(value: unknown): Scene {
  if (typeof value === 'object' && value !== null && !Array.isArray(value)) {
    const version = (value as Record<string, unknown>).version;
    if (version !== undefined && version !== 1) {
      throw SceneError.at('version', `unknown version ${JSON.stringify(version)}: this program reads version 1`);
    }
  }
  const result = sceneSchema.safeParse(value);
  if (!result.success) {
    throw new SceneError(issuesOf(result.error.issues));
  }
  // Then what the engine will compute from it (docs/scene-format.md "Physical bounds"). An engine test that needs
  // a state the loader refuses (a disc of 1e-80 m for the non-finite guard) builds its Simulation from a Scene
  // object past this point.
  // A staged run ends by its stages (docs/model-decisions.md "Staged runs"); the default run cannot be told apart
  // from a given one after parsing, so the file's own keys are read.
  if (result.data.stages !== undefined && Object.hasOwn(value as object, 'run')) {
    throw SceneError.at('run', 'a scene with stages ends by its stages: remove run (a stage\'s until and maxSteps say when each ends)');
  }
  // The bounds are those of the numbers the engine computes with (`scaling` applied).
  checkPhysicalBounds(modelScene(result.data));
  return result.data;
}

/** Parses JSON text (a file, a shared link's payload) and validates it as a scene. */
export function parseSceneText(text: string): Scene {
  if (text.length > MAX_SCENE_BYTES) throw SceneError.at('', `the scene is ${text.length} characters: more than the cap of ${MAX_SCENE_BYTES}`);
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch (error) {
    throw SceneError.at('', `not valid JSON: ${(error as Error).message}`);
  }
  checkJsonText(text);
  return parseScene(value);
}

/**
 * A scene file's bytes as text: UTF-8 only (an invalid byte is refused with its offset, never replaced by U+FFFD),
 * a leading byte-order mark dropped.
 */
export function decodeSceneBytes(bytes: Uint8Array): string {
  if (bytes.length > MAX_SCENE_BYTES) throw SceneError.at('', `the file is ${bytes.length} bytes: more than the cap of ${MAX_SCENE_BYTES}`);
  const bad = firstInvalidUtf8(bytes);
  if (bad >= 0) throw SceneError.at('', `not UTF-8: invalid byte 0x${bytes[bad].toString(16).padStart(2, '0')} at byte offset ${bad}`);
  const text = new TextDecoder('utf-8').decode(bytes);
  return text.charCodeAt(0) === 0xfeff ? text.slice(1) : text;
}

/**
 * The offset of the first sequence that breaks UTF-8 (RFC 3629: no overlongs, no surrogates, <= U+10FFFF), or -1;
 * the offset of its first byte, as Python's decoder gives it.
 */
export function firstInvalidUtf8(b: Uint8Array): number {
  const n = b.length;
  let i = 0;
  while (i < n) {
    const c = b[i];
    if (c < 0x80) { i++; continue; }
    let need: number;
    let lo = 0x80;
    let hi = 0xbf;
    if (c >= 0xc2 && c <= 0xdf) need = 1;
    else if (c >= 0xe0 && c <= 0xef) { need = 2; if (c === 0xe0) lo = 0xa0; if (c === 0xed) hi = 0x9f; }
    else if (c >= 0xf0 && c <= 0xf4) { need = 3; if (c === 0xf0) lo = 0x90; if (c === 0xf4) hi = 0x8f; }
    else return i;
    for (let k = 1; k <= need; k++) {
      const d = b[i + k];
      if (i + k >= n || d < (k === 1 ? lo : 0x80) || d > (k === 1 ? hi : 0xbf)) return i;
    }
    i += need + 1;
  }
  return -1;
}

/** JSON nesting deeper than this is refused (a scene is at most 6 deep). */
export const MAX_JSON_DEPTH = 64;

/**
 * What JSON.parse lets through silently, refused here over text it has already accepted: a key given twice in
 * one object (JSON.parse keeps the last one), the key "__proto__", a string holding a lone surrogate (\ud800 without its pair: not
 * Unicode, so no file or terminal can hold it) and nesting deeper than MAX_JSON_DEPTH. Each names its path.
 */
export function checkJsonText(text: string): void {
  interface Frame { object: boolean; keys: Set<string> | null; path: string; key: string; index: number; expectKey: boolean }
  const stack: Frame[] = [];
  const at = (f: Frame | undefined) => (f === undefined ? '' : f.object ? join(f.path, f.key) : join(f.path, String(f.index)));
  const n = text.length;
  for (let i = 0; i < n; i++) {
    const c = text.charCodeAt(i);
    if (c === 0x7b /* { */ || c === 0x5b /* [ */) {
      if (stack.length >= MAX_JSON_DEPTH) throw SceneError.at('', `nested more than ${MAX_JSON_DEPTH} deep (at character ${i})`);
      const path = at(stack.at(-1));
      stack.push({ object: c === 0x7b, keys: c === 0x7b ? new Set() : null, path, key: '', index: 0, expectKey: c === 0x7b });
    } else if (c === 0x7d || c === 0x5d) {
      stack.pop();
    } else if (c === 0x2c /* , */) {
      const top = stack.at(-1);
      if (top?.object) top.expectKey = true;
      else if (top) top.index++;
    } else if (c === 0x22 /* " */) {
      let j = i + 1;
      let escaped = false;
      while (text.charCodeAt(j) !== 0x22) {
        if (text.charCodeAt(j) === 0x5c) { escaped = true; j++; }
        j++;
      }
      const raw = text.slice(i, j + 1);
      const value = escaped ? (JSON.parse(raw) as string) : raw.slice(1, -1);
      const top = stack.at(-1);
      if (top?.object && top.expectKey) {
        // JSON.parse makes "__proto__" an own key, but an object built from it would drop it (zod's records do)
        if (value === '__proto__') throw SceneError.at(join(top.path, value), 'a reserved name (__proto__, constructor, prototype)');
        if (top.keys!.has(value)) throw SceneError.at(join(top.path, value), `duplicate key "${value}" (a key is given once per object)`);
        top.keys!.add(value);
        top.key = value;
        top.expectKey = false;
      }
      if (LONE_SURROGATE.test(value)) throw SceneError.at(at(top), 'a string holding a lone surrogate (\\ud800-\\udfff without its pair) is not Unicode text');
      i = j;
    }
  }
}

const LONE_SURROGATE = /[\uD800-\uDBFF](?![\uDC00-\uDFFF])|(?<![\uD800-\uDBFF])[\uDC00-\uDFFF]/;

function join(path: string, key: string): string {
  return path === '' ? key : `${path}.${key}`;
}
