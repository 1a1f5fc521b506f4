// The benchmark keeps running (issue 5: CI keeps a short smoke version): a 1,000-disc bed for 100 steps, the
// table printed with a positive speed, the contacts identical to brute force, and the exponent line. Speed itself is measured by `npm run bench`, not here.
import { spawnSync } from 'node:child_process';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';

const root = new URL('..', import.meta.url).pathname;

describe('npm run bench (smoke)', () => {
  it('settles and measures a 1,000-disc bed and prints its table', () => {
    const r = spawnSync(join(root, 'node_modules', '.bin', 'tsx'), ['bench/bench.ts', '--sizes', '1000', '--steps', '100', '--no-poly'], { cwd: root, encoding: 'utf8' });
    expect(r.status).toBe(0);
    const row = r.stdout.split('\n').find((l) => l.startsWith('1000 '));
    expect(row).toBeDefined();
    const rate = Number(/([\d.]+) M/.exec(row!)![1]);
    expect(rate).toBeGreaterThan(0);
    expect(r.stdout).toMatch(/bytes\/disc/);
    // issue 5's bar, printed by the bench: the last step's contacts against brute force over all pairs
    expect(row).toMatch(/ identical \(\d+ contacts of all discs\)/);
  }, 120_000);
});

describe('bench/page-bench.ts (smoke)', () => {
  // The page's benchmark builds the page, plays a small pile in Chromium, then runs the page's worker bundle alone
  // against Node; both tables print with positive rates. (Chromium: see tests/page/serve.ts.)
  it('measures the page and the worker alone and prints both tables', () => {
    const r = spawnSync(join(root, 'node_modules', '.bin', 'tsx'), ['bench/page-bench.ts', '--sizes', '400', '--seconds', '1', '--rounds', '1', '--pairs', '2'], { cwd: root, encoding: 'utf8' });
    expect(r.stderr).not.toMatch(/Error/);
    expect(r.status).toBe(0);
    const lines = r.stdout.split('\n');
    const page = lines.findIndex((l) => l.startsWith('the page in headless Chromium'));
    const alone = lines.findIndex((l) => l.startsWith("the engine in Chromium's worker alone"));
    expect(page).toBeGreaterThanOrEqual(0);
    expect(alone).toBeGreaterThan(page);
    const pageRow = lines.slice(page).find((l) => l.startsWith('400 '))!.trim().split(/\s+/);
    expect(Number(pageRow[2])).toBeGreaterThan(0); // frames/s
    const aloneRow = lines.slice(alone).find((l) => l.startsWith('400 '))!.trim().split(/\s+/);
    expect(Number(aloneRow[1])).toBeGreaterThan(0); // worker steps/s
    expect(Number(aloneRow[2])).toBeGreaterThan(0); // Node steps/s
    expect(aloneRow.at(-1)).toBe('(2)'); // two pairs
  }, 240_000);
});
