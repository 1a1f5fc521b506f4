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
  // against Node; both tables print with positive rates. (Chromium: see tests/page/serve.ts.) 1,200 discs: a count
  // the page's stats write with a thousands separator, as the bench's 10,000 (a 400 let a bench reading the text pass).
  it('measures the page and the worker alone and prints both tables', () => {
    const r = tsx(['bench/page-bench.ts', '--sizes', '1200', '--seconds', '1', '--rounds', '1', '--pairs', '2', '--thread-discs', '1200', '--thread-seconds', '0.25']);
    expect(r.stderr).not.toMatch(/Error/);
    expect(r.status).toBe(0);
    const lines = r.stdout.split('\n');
    const page = lines.findIndex((l) => l.startsWith('the page in headless Chromium'));
    const alone = lines.findIndex((l) => l.startsWith("the engine in Chromium's worker alone"));
    expect(page).toBeGreaterThanOrEqual(0);
    expect(alone).toBeGreaterThan(page);
    const pageRow = lines.slice(page).find((l) => l.startsWith('1200 '))!.trim().split(/\s+/);
    expect(Number(pageRow[2])).toBeGreaterThan(0); // frames/s
    const aloneRow = lines.slice(alone).find((l) => l.startsWith('1200 '))!.trim().split(/\s+/);
    expect(Number(aloneRow[1])).toBeGreaterThan(0); // worker steps/s
    expect(Number(aloneRow[2])).toBeGreaterThan(0); // Node steps/s
    expect(aloneRow.at(-1)).toBe('(2)'); // two pairs
  }, 240_000);
});

/** A report's answer cells: question (section title) -> "knob = value" -> the "answer" cell as printed. */
function reportAnswers(markdown: string): Map<string, Map<string, string>> {
  const out = new Map<string, Map<string, string>>();
  let section: Map<string, string> | null = null;
  for (const line of markdown.split('\n')) {
    if (line.startsWith('## ')) { section = new Map(); out.set(line.slice(3), section); continue; }
    const cells = line.split('|').map((c) => c.trim());
    if (section && cells.length > 10 && /^(reference|f|s_k|s_m|alpha|ratio|u)$/.test(cells[1])) section.set(`${cells[1]} = ${cells[2]}`, cells[3]);
  }
  return out;
}

describe('bench/accuracy.ts (smoke)', () => {
  // The committed study (docs/speed-vs-error.md, written by npm run bench:accuracy) is what the code computes: the
  // smoke questions (the two impacts and the chain, the smallest scenes), each at its reference and the first value
  // of every knob, run afresh give the same answers to the six printed digits (the answers are deterministic: the
  // same scene and setting give the same bits; only the costs are timings).
  it("reproduces the committed report's answers at the reference and one value per knob", () => {
    const dir = mkdtempSync(join(tmpdir(), 'dem2d-accuracy-'));
    try {
      const r = tsx(['bench/accuracy.ts', '--smoke', '--out', dir]);
      expect(r.stderr).toBe('');
      expect(r.status).toBe(0);
      const fresh = reportAnswers(readFileSync(join(dir, 'speed-vs-error.md'), 'utf8'));
      const committed = reportAnswers(readFileSync(join(root, 'docs', 'speed-vs-error.md'), 'utf8'));
      const questions = [...fresh.entries()].filter(([, rows]) => rows.size > 0);
      expect(questions.map(([q]) => q)).toEqual(['head-on impact', 'oblique impact', 'wave speed in a chain']);
      for (const [question, rows] of questions) {
        // the reference and two settings per knob at least: the reference and the first of each sweep
        expect(rows.size, question).toBeGreaterThanOrEqual(4);
        for (const [setting, answer] of rows) expect(`${question}, ${setting}: ${answer}`).toBe(`${question}, ${setting}: ${committed.get(question)?.get(setting)}`);
      }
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
    // discs, steps, ours "M", granular "M", ratio, hooke "M", ratio, as poured ratio, hooke on 2 ranks "M", ours on
    // 2 threads "M", ratio
    const cells = row!.replace(/ M/g, '').trim().split(/\s+/).map(Number);
    expect(cells).toHaveLength(11);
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
