// The benchmark keeps running (issue 5: CI keeps a short smoke version): a 1,000-disc bed for 100 steps, the
// table printed with a positive speed, the contacts identical to brute force, and the exponent line. Speed itself is measured by `npm run bench`, not here.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';

const root = new URL('../..', import.meta.url).pathname;
/** A bench script run from source as `npm run bench` runs it (tsx, in the project root). */
const tsx = (args: string[]) => spawnSync(join(root, 'node_modules', '.bin', 'tsx'), args, { cwd: root, encoding: 'utf8' });

describe('npm run bench (smoke)', () => {
  it('settles and measures a 1,000-disc bed and prints its table', () => {
    const r = tsx(['bench/bench.ts', '--sizes', '1000', '--steps', '100', '--no-poly']);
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
    const r = tsx(['bench/page-bench.ts', '--sizes', '400', '--seconds', '1', '--rounds', '1', '--pairs', '2']);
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

/** The report's error cells: scene name -> time-step fraction -> the "relative error" cell as printed. */
function reportErrors(markdown: string): Map<string, Map<string, string>> {
  const out = new Map<string, Map<string, string>>();
  let scene: Map<string, string> | null = null;
  for (const line of markdown.split('\n')) {
    if (line.startsWith('## ')) { scene = new Map(); out.set(line.slice(3), scene); continue; }
    const cells = line.split('|').map((c) => c.trim());
    if (scene && cells.length > 3 && /^[\d.]+$/.test(cells[1])) scene.set(cells[1], cells[2]);
  }
  return out;
}

describe('bench/speed-vs-error.ts (smoke)', () => {
  // The committed report (docs/speed-vs-error.md, written by npm run bench) is what the code computes: a part of
  // the sweep, run once per point, gives the same error in every scene to the printed digit (the errors are
  // deterministic: the same scene and dt give the same bits; only the costs are timings).
  it('reproduces the committed report\'s errors at f = 0.6, 1 and 3 (stable, at the limit, unstable)', () => {
    const dir = mkdtempSync(join(tmpdir(), 'dem2d-sve-'));
    try {
      const r = tsx(['bench/speed-vs-error.ts', '--fractions', '0.6,1,3', '--once', '--out', dir]);
      expect(r.status).toBe(0);
      const fresh = reportErrors(readFileSync(join(dir, 'speed-vs-error.md'), 'utf8'));
      const committed = reportErrors(readFileSync(join(root, 'docs', 'speed-vs-error.md'), 'utf8'));
      expect([...fresh.keys()]).toEqual([...committed.keys()]);
      expect(fresh.size).toBeGreaterThanOrEqual(5);
      for (const [scene, errors] of fresh) {
        expect([...errors.keys()]).toEqual(['0.6', '1', '3']);
        for (const [f, cell] of errors) expect(`${scene}, f = ${f}: ${cell}`).toBe(`${scene}, f = ${f}: ${committed.get(scene)!.get(f)}`);
      }
      expect([...fresh.values()].some((e) => e.get('3')!.startsWith('unstable'))).toBe(true);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  }, 120_000);
});

describe('bench/lammps-bench.ts (smoke)', () => {
  // `npm test` installs LAMMPS into .venv before vitest (tools/run-tests.mjs); a bare `npx vitest` without it skips.
  it.skipIf(!existsSync(join(root, '.venv', 'bin', 'lmp')))('runs both engines on the 1,000-disc bed and prints their speeds and ratios', () => {
    const r = tsx(['bench/lammps-bench.ts', '--sizes', '1000', '--particle-steps', '2e5', '--rounds', '1']);
    expect(r.status).toBe(0);
    const row = r.stdout.split('\n').find((l) => l.startsWith('1000 '));
    expect(row).toBeDefined();
    // discs, steps, ours "M", granular "M", ratio, hooke "M", ratio, as poured ratio, hooke on 2 ranks "M", ratio
    const cells = row!.replace(/ M/g, '').trim().split(/\s+/).map(Number);
    expect(cells).toHaveLength(10);
    expect(cells[1]).toBe(200);
    for (const v of cells.slice(2)) expect(v).toBeGreaterThan(0);
  }, 120_000);
});

describe('bench/robustness-bench.ts (smoke)', () => {
  // issue 19's bars at CI size: a small rain recorded by both CLIs, each trace complete and under the RSS bar.
  it('records a small rain in both engines and checks each streamed trace', () => {
    const r = tsx(['bench/robustness-bench.ts', '--discs', '500', '--steps', '200', '--reference-steps', '30', '--no-fuzz']);
    expect(r.status).toBe(0);
    const ts = r.stdout.split('\n').find((l) => l.startsWith('typescript '))!.trim().split(/\s+/);
    expect(ts.slice(1, 3)).toEqual(['200', '21']); // steps, samples (0, 10, ..., 190 and the last, 199)
    expect(Number(ts[4])).toBeGreaterThan(0); // peak RSS, MB
    expect(r.stdout).toMatch(/typescript .* complete, under the 500 MB bar/);
    expect(r.stdout).toMatch(/numpy +30 +4 .* complete/);
  }, 120_000);
});
