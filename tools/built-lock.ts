/**
 * The lock of the scenes made by code (src/lab/built.lock.json, written by `npm run scenes`): a hash of every
 * source file the builders reach (src/lab/index.ts's import closure: the builders, the engine, the loader) and a
 * hash of each file written (and of the calibration files some fixtures are built from). tests/validation/built-scenes.test.ts compares them with the tree, so a stale scene
 * is caught without rebuilding all of them (the pavement alone takes about 25 s); it rebuilds one in full.
 */
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { CALIBRATED_FIXTURES, BUILT_FIXTURES, BUILT_SCENES } from '../src/lab/index.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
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

/** Every file `npm run scenes` writes: its key in the lock, its path, and its build. */
export interface BuiltTarget { key: string; path: string; build: () => SceneInput }
export function builtTargets(): BuiltTarget[] {
  return [
    ...Object.entries(BUILT_SCENES).map(([file, build]) => ({ key: file, path: join(ROOT, 'public', 'scenes', file), build })),
    ...Object.entries(BUILT_FIXTURES).map(([file, build]) => ({ key: `fixtures/${file}`, path: join(ROOT, 'tests', 'fixtures', 'built', file), build })),
    ...Object.entries(CALIBRATED_FIXTURES).map(([file, { calibration, build }]) => ({
      key: `fixtures/${file}`, path: join(ROOT, 'tests', 'fixtures', 'built', file), build: () => build(JSON.parse(readFileSync(join(ROOT, calibration), 'utf8'))),
    })),
  ];
}

export function sourcesHash(): { hash: string; count: number } {
  const data = Object.values(CALIBRATED_FIXTURES).map((f) => f.calibration);
  const files = [...closureOf(importGraph(), BUILDERS), ...new Set(data)].sort();
  const h = createHash('sha256');
  for (const f of files) h.update(f).update('\0').update(readFileSync(join(ROOT, f))).update('\0');
  return { hash: h.digest('hex'), count: files.length };
}
