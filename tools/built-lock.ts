/**
 * The lock of the scenes made by code (src/lab/built.lock.json, written by `npm run scenes`): a hash of every
 * source file the builders reach (src/lab/index.ts's import closure: the builders, the engine, the loader) and a
 * hash of each file written. tests/validation/built-scenes.test.ts compares them with the tree, so a stale scene
 * is caught without rebuilding all of them (the pavement alone takes about 25 s); it rebuilds one in full.
 */
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { closureOf, importGraph, ROOT } from './import-graph.ts';

export const LOCK_PATH = join(ROOT, 'src', 'lab', 'built.lock.json');
export const BUILDERS = 'src/lab/index.ts';

export interface BuiltLock {
  /** sha256 over the builders' sources: each file's path, a NUL, its bytes, a NUL, in path order. */
  sources: string;
  /** How many source files that hash covers. */
  sourceFiles: number;
  /** sha256 of each file written into public/scenes/. */
  files: Record<string, string>;
}

export function sha256(data: string | Uint8Array): string {
  return createHash('sha256').update(data).digest('hex');
}

export function sourcesHash(): { hash: string; count: number } {
  const files = closureOf(importGraph(), BUILDERS);
  const h = createHash('sha256');
  for (const f of files) h.update(f).update('\0').update(readFileSync(join(ROOT, f))).update('\0');
  return { hash: h.digest('hex'), count: files.length };
}
