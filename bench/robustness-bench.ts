/**
 * `npx tsx bench/robustness-bench.ts`: issue 19's bars, at the sizes too slow for CI.
 * 1. The streamed trace: a scene of N discs raining into a box (public/scenes/pile.json's materials, radii 0.8 to
 *    1.2 mm), recorded every K steps for S steps, run by each CLI with --out; the peak RSS of the process (from
 *    getrusage of a Python parent that runs only it), the time, the trace's size, and the file checked line by line
 *    (docs/trace-format.md). The bar: 20,000 discs, every 10 steps, 5,000 steps, under 500 MB. The reference steps
 *    20,000 discs a few times a second, so it runs --reference-steps (default 500) of the same scene.
 * 2. The fuzzers at ten times their CI cases (DEM2D_FUZZ_SCALE=10): the TypeScript loader's (13,000 cases), the
 *    reference's (10,000) and both loaders over 10,000 mutated presets (tests/crosscheck/test_hostile_corpus.py).
 * Options: --discs 20000 --every 10 --steps 5000 --reference-steps 500 --fuzz-scale 10 --no-fuzz --no-reference
 * Exit code 1 when a bar is missed or a check fails.
 */
import { spawnSync } from 'node:child_process';
import { createReadStream, mkdtempSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { createInterface } from 'node:readline';
import { flag, option } from './options.ts';

const root = new URL('..', import.meta.url).pathname;
const python = join(root, '.venv', 'bin', 'python');
const discs = Number(option('--discs', '20000'));
const every = Number(option('--every', '10'));
const steps = Number(option('--steps', '5000'));
const referenceSteps = Number(option('--reference-steps', '500'));
const fuzzScale = option('--fuzz-scale', '10');
const RSS_BAR_MB = 500;

function rainScene(count: number): unknown {
  const pile = JSON.parse(readFileSync(join(root, 'public/scenes/pile.json'), 'utf8'));
  Object.assign(pile.particles[0], { count, radius: [0.0008, 0.0012], box: [0, 0.02, 0.3, 0.9] });
  for (const wall of pile.walls) for (const end of ['from', 'to']) if (wall[end][1] === 0.5) wall[end][1] = 1.0;
  return { ...pile, neighbor: { skin: 0.0002 }, run: { steps }, record: { every } };
}

/** Runs `command` as the only child of a Python process: its peak RSS (MB), wall time (s), exit code, stderr. */
function measured(command: string[]): { rss: number; seconds: number; code: number; stderr: string } {
  const probe = 'import json, resource, subprocess, sys, time; t = time.time(); '
    + 'r = subprocess.run(sys.argv[1:], capture_output=True, text=True); '
    + 'print(json.dumps([resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, time.time() - t, r.returncode, r.stderr[-2000:]]))';
  const r = spawnSync(python, ['-c', probe, ...command], { cwd: root, encoding: 'utf8' });
  const [kb, seconds, code, stderr] = JSON.parse(r.stdout) as [number, number, number, string];
  return { rss: Math.round(kb / 1024), seconds, code, stderr };
}

/** The trace's samples, read line by line (a trace of gigabytes is not parsed whole), and its summary. */
async function readStreamed(path: string): Promise<{ samples: number; lastStep: number; summary: { steps: number; stoppedBy: string } }> {
  const lines = createInterface({ input: createReadStream(path), crlfDelay: Infinity });
  let n = -1;
  let lastStep = -1;
  for await (const line of lines) {
    if (n === -1) {
      if (!line.startsWith('{"format":"dem2d-trace"') || !line.endsWith('"samples":[')) throw new Error(`${path}: not a streamed trace header`);
    } else if (line.startsWith('],')) {
      return { samples: n, lastStep, summary: JSON.parse(`{${line.slice(2)}`).summary };
    } else {
      lastStep = JSON.parse(n === 0 ? line : line.slice(1)).step;
    }
    n++;
  }
  throw new Error(`${path}: the trace has no end`);
}

let failed = false;
const dir = mkdtempSync(join(tmpdir(), 'dem2d-robust-'));
try {
  const scene = join(dir, 'rain.json');
  writeFileSync(scene, JSON.stringify(rainScene(discs)));
  const engines: [string, string[], number][] = [['typescript', ['node', '--import', 'tsx', 'src/cli/sim.ts'], steps]];
  if (!flag('--no-reference')) engines.push(['numpy', [python, '-m', 'reference.sim'], referenceSteps]);
  console.log(`streamed trace: ${discs} discs raining into a box, a sample every ${every} steps`);
  console.log('engine      steps  samples  trace MB  peak RSS MB  seconds  check');
  for (const [engine, command, n] of engines) {
    const out = join(dir, `${engine}.json`);
    const r = measured([...command, scene, '--steps', String(n), '--out', out]);
    const size = statSync(out).size / 1e6;
    const got = await readStreamed(out);
    const samples = Math.ceil(n / every) + ((n - 1) % every === 0 ? 0 : 1); // steps 0, K, 2K, ... and the last
    const ok = r.code === 0 && got.summary.stoppedBy === 'steps' && got.summary.steps === n && got.lastStep === n - 1 && got.samples === samples;
    const bar = engine === 'typescript' ? (r.rss < RSS_BAR_MB ? `, under the ${RSS_BAR_MB} MB bar` : `, OVER the ${RSS_BAR_MB} MB bar`) : '';
    console.log(`${engine.padEnd(10)} ${String(n).padStart(6)} ${String(got.samples).padStart(8)} ${size.toFixed(0).padStart(9)} ${String(r.rss).padStart(12)} ${r.seconds.toFixed(1).padStart(8)}  ${ok ? 'complete' : `BROKEN (rc ${r.code}) ${r.stderr}`}${bar}`);
    if (!ok || (engine === 'typescript' && discs >= 20_000 && r.rss >= RSS_BAR_MB)) failed = true;
    rmSync(out);
  }
  if (!flag('--no-fuzz')) {
    console.log(`\nfuzzers at DEM2D_FUZZ_SCALE=${fuzzScale}`);
    const env = { ...process.env, DEM2D_FUZZ_SCALE: fuzzScale };
    const runs: [string, string, string[]][] = [
      ['TypeScript loader (tests/fuzz-loader.test.ts)', join(root, 'node_modules/.bin/vitest'), ['run', 'tests/fuzz-loader.test.ts']],
      ['reference loader (tests/reference/test_fuzz.py)', python, ['-m', 'pytest', '-q', 'tests/reference/test_fuzz.py']],
      ['both loaders, mutated presets (test_hostile_corpus.py)', python, ['-m', 'pytest', '-q', '-s', 'tests/crosscheck/test_hostile_corpus.py', '-k', 'fuzzed']],
    ];
    for (const [what, bin, args] of runs) {
      const started = Date.now();
      const r = spawnSync(bin, args, { cwd: root, encoding: 'utf8', env });
      const summary = /(\d+ fuzzed presets: .*)/.exec(r.stdout)?.[1] ?? '';
      console.log(`${what}: ${r.status === 0 ? 'passed' : 'FAILED'} in ${((Date.now() - started) / 1000).toFixed(0)} s${summary ? ` (${summary})` : ''}`);
      if (r.status !== 0) {
        failed = true;
        console.log(r.stdout.slice(-3000), r.stderr.slice(-2000));
      }
    }
  }
} finally {
  rmSync(dir, { recursive: true, force: true });
}
process.exitCode = failed ? 1 : 0;
