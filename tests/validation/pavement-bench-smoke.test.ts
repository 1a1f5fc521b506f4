// docs/pavement.md is what the code computes (issue 15, part 3): the first road of the committed report loaded for
// the report's checkpoint (2,000 steps) gives the same stresses under tyre A at bb and cc, to the printed digit (a
// road's build and loading are deterministic: the same bits on every run). The road is read as built
// (tests/fixtures/built/pavement-table3-road.json, `npm run scenes`; its lock, checked by built-scenes.test.ts,
// holds the hash of the builders' sources and of the calibration file), which saves its 25 s build.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';

const root = new URL('../..', import.meta.url).pathname;

/** The per-road table's rows: road name -> its cells. */
function roads(markdown: string): Map<string, string[]> {
  const part = markdown.slice(markdown.indexOf('## Per road'));
  const rows = part.split('\n').filter((l) => l.startsWith('| base '));
  return new Map(rows.map((l) => { const c = l.split('|').map((s) => s.trim()).slice(1, -1); return [c[0], c]; }));
}

describe('bench/pavement-compare.ts (smoke)', () => {
  it('reproduces the committed report\'s first road at its checkpoint', () => {
    const dir = mkdtempSync(join(tmpdir(), 'dem2d-pav-smoke-'));
    try {
      const r = spawnSync(join(root, 'node_modules', '.bin', 'tsx'), ['bench/pavement-compare.ts', '--roads', '1', '--steps', '2000', '--out', dir, '--built', join(root, 'tests', 'fixtures', 'built', 'pavement-table3-road.json')], { cwd: root, encoding: 'utf8' });
      expect(r.status, r.stderr).toBe(0);
      const fresh = roads(readFileSync(join(dir, 'pavement.md'), 'utf8'));
      const committed = roads(readFileSync(join(root, 'docs', 'pavement.md'), 'utf8'));
      expect(fresh.size).toBe(1);
      const [name, cells] = [...fresh][0];
      expect(committed.has(name)).toBe(true);
      // the checkpoint columns (bb, cc at 2,000 steps); the full-length columns of a 2,000-step run are its own
      expect(cells.slice(3, 5)).toEqual(committed.get(name)!.slice(3, 5));
      expect(Number(cells[3])).toBeGreaterThan(0);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  }, 600_000);
});
