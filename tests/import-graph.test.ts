/**
 * One-way dependencies (docs/implementation-notes.md "Layers"): each layer imports only layers below it, no
 * file cycles (type-only imports included), and the page's main thread does not pull in the scene loader's
 * schema library (zod) through the exporters or the frame reader.
 */
import { describe, expect, it } from 'vitest';
import { cycles, importGraph, valuePath } from '../tools/import-graph.ts';

/** Layers from the bottom: a file may import its own layer and those with a lower rank. */
const RANK: Record<string, number> = {
  'src/laws': 0,
  'src/scenes': 1,
  'src/engine': 2,
  'src/io': 3,
  'src/verify': 3,
  'src/lab': 4,
  'src/cli': 5,
  'src/index.ts': 5,
  worker: 5,
  'src/app': 6,
  tools: 7,
  bench: 8,
};

function layerOf(path: string): string | null {
  const parts = path.split('/');
  const key = parts[0] === 'src' ? `src/${parts[1]}` : parts[0];
  return key in RANK ? key : null;
}

const edges = importGraph();
const local = edges.filter((e) => layerOf(e.to) !== null || e.to.startsWith('tests/'));

describe('the import graph', () => {
  it('is read: every layer has files and imports', () => {
    for (const layer of Object.keys(RANK)) expect(edges.some((e) => layerOf(e.from) === layer), layer).toBe(true);
    expect(edges.filter((e) => e.typeOnly).length).toBeGreaterThan(10);
  });

  it('has no cycles, type-only imports included', () => {
    expect(cycles(local)).toEqual([]);
  });

  it('points down the layers only (laws < scenes < engine < io, verify < lab < cli, worker < app < tools < bench)', () => {
    const upward = local
      .filter((e) => {
        const a = layerOf(e.from)!;
        const b = layerOf(e.to);
        return b === null || (a !== b && RANK[b] >= RANK[a]);
      })
      .map((e) => `${e.from} -> ${e.to}${e.typeOnly ? ' (type)' : ''}`);
    expect(upward).toEqual([]);
  });

  it('keeps the scene files data: no Scenes -> Engine import at all', () => {
    expect(local.filter((e) => e.from.startsWith('src/scenes/') && e.to.startsWith('src/engine/'))).toEqual([]);
  });

  it('keeps zod out of the page thread (the worker, bundled apart, loads scenes)', () => {
    expect(valuePath(edges, 'src/app/main.ts', 'zod')).toBeNull();
    // The check can fail: the worker's own bundle does reach zod.
    expect(valuePath(edges, 'worker/engine.worker.ts', 'zod')).not.toBeNull();
  });

  it('keeps the benches off the tests', () => {
    expect(edges.filter((e) => (e.from.startsWith('bench/') || e.from.startsWith('tools/')) && e.to.startsWith('tests/'))).toEqual([]);
  });
});
