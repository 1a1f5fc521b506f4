// The scenes made by code (src/lab/, `npm run scenes`) are the files in public/scenes/: their lock
// (src/lab/built.lock.json, tools/built-lock.ts) holds the hash of every source the builders reach and of each
// file written; one scene is rebuilt in full to show that a build gives those bits here too.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { BUILT_SCENES } from '../../src/lab/index.ts';
import { builtTargets, LOCK_PATH, sha256, sourcesHash, type BuiltLock } from '../../tools/built-lock.ts';

const lock = JSON.parse(readFileSync(LOCK_PATH, 'utf8')) as BuiltLock;
const committed = (file: string) => readFileSync(new URL(file.startsWith('fixtures/') ? `../fixtures/built/${file.slice(9)}` : `../../public/scenes/${file}`, import.meta.url), 'utf8');
const ALL = builtTargets().map((t) => t.key);

describe('built scenes', () => {
  it('were built from the sources in the tree (else: npm run scenes)', () => {
    const now = sourcesHash();
    expect(now.count).toBeGreaterThan(20); // the builders, the engine and the loader
    expect({ sources: lock.sources, count: lock.sourceFiles }).toEqual({ sources: now.hash, count: now.count });
  });

  it('are the files that build wrote, every one of them (none edited by hand)', () => {
    expect(Object.keys(lock.files).sort()).toEqual([...ALL].sort());
    for (const file of ALL) expect(sha256(committed(file)), file).toBe(lock.files[file]);
  });

  it('public/scenes/silo.json is what its builder makes here, to the bit', () => {
    expect(JSON.stringify(BUILT_SCENES['silo.json'](), null, 1) + '\n').toBe(committed('silo.json'));
  });
});
