/**
 * JSON Merge Patch (RFC 7386): the changes that turn one JSON document into another, as a document of their own.
 * A share link of a preset carries only these ("the preset, with friction 0.3"), so every preset shares within a
 * link's limit however large its file (the road: 285 kB of discs). Objects merge key by key, `null` deletes, any
 * other value (arrays included) replaces. Pure functions over plain JSON values.
 */
export type Json = null | boolean | number | string | Json[] | { [key: string]: Json };

const isObject = (v: unknown): v is { [key: string]: Json } => typeof v === 'object' && v !== null && !Array.isArray(v);

function equal(a: Json, b: Json): boolean {
  if (a === b) return true;
  if (Array.isArray(a) && Array.isArray(b)) return a.length === b.length && a.every((v, k) => equal(v, b[k]));
  if (isObject(a) && isObject(b)) {
    const ka = Object.keys(a), kb = Object.keys(b);
    return ka.length === kb.length && ka.every((k) => Object.hasOwn(b, k) && equal(a[k], b[k]));
  }
  return false;
}

/** The patch that `applyMergePatch(from, patch)` turns into `to`; undefined when they are equal. A `null` in `to`
 *  cannot be told from a deletion (RFC 7386's one limit); scene files hold none. */
export function mergePatch(from: Json, to: Json): Json | undefined {
  if (equal(from, to)) return undefined;
  if (!isObject(from) || !isObject(to)) return to;
  const patch: { [key: string]: Json } = {};
  for (const k of Object.keys(from)) if (!Object.hasOwn(to, k)) patch[k] = null;
  for (const k of Object.keys(to)) {
    if (!Object.hasOwn(from, k)) { patch[k] = to[k]; continue; }
    const p = mergePatch(from[k], to[k]);
    if (p !== undefined) patch[k] = p;
  }
  return patch;
}

/** RFC 7386 section 2: the target with the patch applied (a new value; the target is not changed). */
export function applyMergePatch(target: Json, patch: Json): Json {
  if (!isObject(patch)) return patch;
  const out: { [key: string]: Json } = isObject(target) ? { ...target } : {};
  for (const k of Object.keys(patch)) {
    if (k === '__proto__') continue; // a plain key in JSON, never a prototype here
    const v = patch[k];
    if (v === null) delete out[k];
    else out[k] = applyMergePatch(out[k] ?? null, v);
  }
  return out;
}
