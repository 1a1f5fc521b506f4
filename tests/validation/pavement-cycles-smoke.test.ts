// docs/pavement-cycles.md is what the code computes (issue 15, part 5): the bench's first pass of the tyre on the
// page's road, run again, gives the committed row of pass 1 to the printed digit (the run is deterministic: the
// same bits on every machine with the same scene), all but its wall time.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';

const root = new URL('../..', import.meta.url).pathname;

/** The report's row of pass 1: its cells but the last (wall time). */
function firstPass(markdown: string): string[] {
  const row = markdown.split('\n').find((l) => l.startsWith('| 1 |'));
  if (row === undefined) throw new Error('no row of pass 1');
  return row.split('|').map((s) => s.trim()).slice(1, -2);
}

describe('bench/pavement-cycles.ts (smoke)', () => {
  it('reproduces the committed report\'s first pass', () => {
    const dir = mkdtempSync(join(tmpdir(), 'dem2d-cycles-smoke-'));
    try {
      const r = spawnSync(join(root, 'node_modules', '.bin', 'tsx'), ['bench/pavement-cycles.ts', '--cycles', '1', '--out', dir], { cwd: root, encoding: 'utf8' });
      expect(r.status, r.stderr).toBe(0);
      const fresh = firstPass(readFileSync(join(dir, 'pavement-cycles.md'), 'utf8'));
      expect(fresh).toEqual(firstPass(readFileSync(join(root, 'docs', 'pavement-cycles.md'), 'utf8')));
      expect(Number(fresh[1])).toBeLessThan(0); // under load the grains are below where they started
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  }, 600_000);
});
