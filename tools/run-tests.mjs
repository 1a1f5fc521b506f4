#!/usr/bin/env node
// Runs every test: vitest (the engine, the scene loader, the CLI) and pytest (the NumPy reference and the
// TypeScript-against-NumPy cross-checks). Creates the Python venv (.venv, reference/requirements.txt: numpy, pytest,
// jsonschema, hypothesis, scipy, scikit-fem) when it is missing or incomplete, so a fresh machine needs nothing but
// Node 20 and Python 3.11.
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { spawn } from 'node:child_process';

const root = new URL('..', import.meta.url).pathname;
const venv = join(root, '.venv');
const venvPython = join(venv, 'bin', 'python');
const pythonOnly = process.argv.includes('--python-only');
// `--fast` (npm run test:fast) leaves out the slow tier: tests/validation/ (the presets run long against their
// published or analytic values), tests/page/ (Chromium), tests/lammps/ and the pytest tests marked `slow`.
const fast = process.argv.includes('--fast');

function run(cmd, args, opts = {}) {
  const result = spawnSync(cmd, args, { stdio: 'inherit', cwd: root, ...opts });
  if (result.error) throw result.error;
  return result.status ?? 1;
}

/** Each side-by-side run's wall time, printed at the end (which run the suite waits for). */
const walls = [];
const started = performance.now();
function timed(name, promise) {
  const t0 = performance.now();
  return promise.then((result) => { walls.push(`${name} ${((performance.now() - t0) / 1000).toFixed(0)} s`); return result; });
}

/** A run's name in the wall-time line: "vitest", "vitest (page tests)", "pytest tests/crosscheck tests/lammps", "tsc",
 *  "venv and LAMMPS check". */
function label(cmd, args) {
  if (args.includes('--setup-python')) return 'venv and LAMMPS check';
  if (args.includes('pytest')) return `pytest ${args.filter((a) => a.startsWith('tests')).join(' ')}`;
  return `${args[0]}${args.includes('tests/page/') ? ' (page tests)' : ''}`;
}

/** `run` without waiting: resolves to the exit status (output goes straight to the terminal, interleaved). */
function runAsync(cmd, args) {
  return timed(label(cmd, args), new Promise((resolve) => {
    const child = spawn(cmd, args, { stdio: 'inherit', cwd: root });
    child.on('error', () => resolve(1));
    child.on('exit', (code) => resolve(code ?? 1));
  }));
}

/** `runAsync` with the output held, for a run whose log would interleave with another's. */
function runHeld(cmd, args) {
  return timed(label(cmd, args), new Promise((resolve) => {
    const child = spawn(cmd, args, { cwd: root, stdio: ['ignore', 'pipe', 'pipe'] });
    const chunks = [];
    child.stdout.on('data', (c) => chunks.push(c));
    child.stderr.on('data', (c) => chunks.push(c));
    child.on('error', (e) => resolve({ status: 1, output: `${cmd} could not start: ${e.message}\n` }));
    child.on('close', (code) => resolve({ status: code ?? 1, output: Buffer.concat(chunks).toString() }));
  }));
}

/** The type check (tsc --noEmit), its output held and printed when it ends; resolves to its exit status. */
async function typeCheck() {
  const { status, output } = await runHeld('npx', ['tsc', '--noEmit']);
  if (status !== 0) process.stdout.write(`\n---- typecheck failed ----\n${output}`);
  return status;
}

function ensureVenv() {
  const probe = existsSync(venvPython)
    ? spawnSync(venvPython, ['-c', 'import numpy, pytest, jsonschema, hypothesis, scipy, skfem'], { cwd: root })
    : { status: 1 };
  if (probe.status === 0) return;
  const python = process.env.PYTHON ?? 'python3';
  if (!existsSync(venvPython) && run(python, ['-m', 'venv', venv]) !== 0) {
    throw new Error(`could not create the Python venv at ${venv} with ${python}`);
  }
  const requirements = join(root, 'reference', 'requirements.txt');
  if (run(venvPython, ['-m', 'pip', 'install', '--quiet', '--disable-pip-version-check', '-r', requirements]) !== 0) {
    throw new Error('pip install -r reference/requirements.txt failed');
  }
}

/** LAMMPS (PyPI, with MPI) in the same venv, for tests/lammps: `.venv/bin/lmp` and `.venv/bin/mpirun`. */
function ensureLammps() {
  if (existsSync(join(venv, 'bin', 'lmp')) && existsSync(join(venv, 'bin', 'mpirun'))) return;
  const requirements = join(root, 'tools', 'lammps-requirements.txt');
  if (run(venvPython, ['-m', 'pip', 'install', '--quiet', '--disable-pip-version-check', '-r', requirements]) !== 0) {
    throw new Error('pip install -r tools/lammps-requirements.txt failed');
  }
}

/**
 * The page tests (tests/page) drive Debian's Chromium through playwright-core, which downloads no browser. Where
 * /usr/bin/chromium is missing (a fresh CI container runs as root on Debian), install it with apt-get.
 */
function ensureChromium() {
  if (existsSync('/usr/bin/chromium')) return;
  const root = typeof process.getuid === 'function' && process.getuid() === 0;
  const sudo = root ? [] : ['sudo'];
  const apt = (args) => (root ? run('apt-get', args) : run('sudo', ['apt-get', ...args]));
  console.log(`/usr/bin/chromium is missing: installing Debian's chromium for the page tests${sudo.length ? ' (with sudo)' : ''}`);
  if (apt(['update']) !== 0 || apt(['install', '-y', '--no-install-recommends', 'chromium']) !== 0 || !existsSync('/usr/bin/chromium')) {
    throw new Error('could not install chromium (apt-get install -y chromium); the page tests need /usr/bin/chromium');
  }
}

if (process.argv.includes('--setup-python')) {
  // the full run's Python set-up, in its own process so that the runs needing no Python start meanwhile
  ensureVenv();
  ensureLammps();
  process.exit(0);
}
const full = !fast && !pythonOnly;
if (!full) ensureVenv();
if (pythonOnly) ensureLammps();
if (full) ensureChromium();
let failed = 0;
if (fast) {
  // The fast tier: vitest and pytest side by side (one core each), the slow tier left out, and the type check beside
  // them (before them it kept one core idle for its 20-30 s).
  const [types, ...both] = await Promise.all([
    typeCheck(),
    runAsync('npx', ['vitest', 'run', '--exclude', 'tests/validation/**', '--exclude', 'tests/page/**']),
    runAsync(venvPython, ['-m', 'pytest', '-q', 'tests/reference', 'tests/crosscheck', '-m', 'not slow']),
  ]);
  failed += [types, ...both].filter((status) => status !== 0).length;
} else if (pythonOnly) {
  if (run(venvPython, ['-m', 'pytest', '-q', 'tests', '-m', 'not quick']) !== 0) failed++;
} else {
  // Everything: the type check beside four runs side by side: vitest without the page tests (in two forks), the page
  // tests (tests/page: Chromium) with three long validation files, and pytest in two runs (after the set-up below). The page tests wait on the wall clock for about half their time (a run played
  // for seconds, the clock averaged over 6 s: 120 s of CPU in 255 s, measured), which the other two fill. The page
  // tests' and pytest's outputs are held and printed when they end, so that the logs do not interleave.
  // Three long validation files join the page tests' run, so that the two vitest runs and pytest end at about the
  // same time (CI, three runs side by side: 595 s of vitest beside 316 s of page tests and 470 s of pytest before).
  const second = ['tests/page/', 'tests/validation/scene-pavement.test.ts', 'tests/validation/long-run.test.ts', 'tests/validation/scene-biaxial.test.ts'];
  // pytest in two runs of about equal CPU (the reference's own tests; the cross-checks and LAMMPS): one serial
  // pytest got only part of a core beside the others and ended last.
  // The type check and the page tests need no Python: they start at once, beside the venv's and LAMMPS's set-up
  // (on a fresh clone pip installs for about 25 s, which kept both cores idle before); the rest waits for it.
  const types = typeCheck();
  // Two forks here too: in one (vitest's default on 2 cores) the six files ran one after another, 404 s of wall
  // time in CI (the page tests' 212 s of it mostly waiting on the clock), the suite's longest run; in two, a
  // validation file computes while a page test waits.
  const pageRun = runHeld('npx', ['vitest', 'run', '--maxWorkers', '2', ...second]);
  const setup = await runAsync(process.execPath, [new URL(import.meta.url).pathname, '--setup-python']);
  if (setup !== 0) failed++;
  const [vitest, pyReference, pyCross] = await Promise.all([
    // two forks: its files (250 s of CPU, measured) would otherwise be the longest serial run
    runAsync('npx', ['vitest', 'run', '--maxWorkers', '2', ...second.flatMap((f) => ['--exclude', f.endsWith('/') ? `${f}**` : f])]),
    runHeld(venvPython, ['-m', 'pytest', '-q', 'tests/reference', '-m', 'not quick']),
    runHeld(venvPython, ['-m', 'pytest', '-q', 'tests/crosscheck', 'tests/lammps', '-m', 'not quick']),
  ]);
  const pageTests = await pageRun;
  process.stdout.write(`\n---- vitest tests/page and three validation files (run beside the others) ----\n${pageTests.output}`);
  process.stdout.write(`\n---- pytest tests/reference (run beside vitest) ----\n${pyReference.output}`);
  process.stdout.write(`\n---- pytest tests/crosscheck tests/lammps (run beside vitest) ----\n${pyCross.output}`);
  failed += [await types, vitest, pageTests.status, pyReference.status, pyCross.status].filter((status) => status !== 0).length;
}
process.stdout.write(`\nwall time: ${walls.join(', ')}; in all ${((performance.now() - started) / 1000).toFixed(0)} s\n`);
process.exit(failed === 0 ? 0 : 1);
