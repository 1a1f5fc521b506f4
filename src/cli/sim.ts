/**
 * Headless runs: `npm run sim -- SCENE.json [--steps N] [--every K] [--out FILE] [--csv FILE]`.
 * Runs the scene in Node, prints a summary (steps, dt and dt_crit, contacts, unbalanced ratio, energy ledger and
 * its residual, wall forces) and writes the trace. A bad scene exits with code 2 and the error on stderr.
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { parseSceneText, SceneError } from '../scenes/load.ts';
import { Simulation } from '../engine/simulation.ts';
import { runSimulation } from '../engine/run.ts';
import { traceToCsv, traceToJson } from '../engine/trace.ts';

const USAGE = 'usage: npm run sim -- SCENE.json [--steps N] [--every K] [--out FILE] [--csv FILE]';

function fail(message: string, code = 2): never {
  process.stderr.write(`${message}\n`);
  process.exit(code);
}

function positiveInteger(flag: string, text: string | undefined): number {
  const value = Number(text);
  if (text === undefined || !Number.isInteger(value) || value < 1) fail(`${flag}: expected a whole number >= 1, got ${JSON.stringify(text)}\n${USAGE}`);
  return value;
}

export function main(argv: string[]): void {
  let file: string | undefined;
  let steps: number | undefined;
  let every: number | undefined;
  let out: string | undefined;
  let csv: string | undefined;
  for (let k = 0; k < argv.length; k++) {
    const a = argv[k];
    if (a === '--steps') steps = positiveInteger(a, argv[++k]);
    else if (a === '--every') every = positiveInteger(a, argv[++k]);
    else if (a === '--out') out = argv[++k] ?? fail(`--out needs a file\n${USAGE}`);
    else if (a === '--csv') csv = argv[++k] ?? fail(`--csv needs a file\n${USAGE}`);
    else if (a === '--help' || a === '-h') { process.stdout.write(`${USAGE}\n`); return; }
    else if (a.startsWith('--')) fail(`unknown option ${a}\n${USAGE}`);
    else if (file === undefined) file = a;
    else fail(`one scene file only\n${USAGE}`);
  }
  if (!file) fail(USAGE);
  let text: string;
  try {
    text = readFileSync(file, 'utf8');
  } catch (error) {
    fail(`${file}: ${(error as Error).message}`);
  }
  let simulation: Simulation;
  try {
    simulation = new Simulation(parseSceneText(text));
  } catch (error) {
    if (error instanceof SceneError) fail(`${file}: invalid scene\n${error.message}`);
    throw error;
  }
  for (const w of simulation.warnings) process.stderr.write(`warning: ${w}\n`);
  const loadWarnings = simulation.warnings.length;
  const trace = runSimulation(simulation, { steps, every });
  const s = simulation;
  const e = s.energy;
  const lines = [
    `scene      ${s.scene.name}: ${s.discs.count} discs, ${s.walls.count} walls`,
    `steps      ${trace.summary.steps} (stopped by ${trace.summary.stoppedBy}), t = ${s.time.toPrecision(6)} s`,
    `dt         ${s.dt.toExponential(4)} s, dt_crit ${s.dtCritical.toExponential(4)} s, ${(1 / s.dt).toPrecision(4)} steps per simulated second`,
    `contacts   ${s.lastContacts}`,
    `ratio      ${s.ratio === null ? 'undefined (no contacts)' : s.ratio.toExponential(3)}`,
  ];
  if (e) {
    lines.push(
      `energy     kinetic ${e.kinetic.toExponential(4)}  gravitational ${e.gravitational.toExponential(4)}  strain ${e.strain.toExponential(4)} J`,
      `dissipated dashpot ${e.dashpot.toExponential(4)}  slip ${e.slip.toExponential(4)}  local ${e.localDamping.toExponential(4)} J; boundary work ${e.boundaryWork.toExponential(4)} J`,
      `residual   ${e.residual.toExponential(4)} J`,
    );
  }
  for (let k = 0; k < s.walls.count; k++) {
    lines.push(`wall ${k}     F = (${s.walls.forceX[k].toExponential(4)}, ${s.walls.forceY[k].toExponential(4)}) N`);
  }
  process.stdout.write(lines.join('\n') + '\n');
  if (out) writeFileSync(out, traceToJson(trace));
  if (csv) writeFileSync(csv, traceToCsv(trace));
  for (const w of s.warnings.slice(loadWarnings)) process.stderr.write(`warning: ${w}\n`);
  if (trace.summary.error) {
    // The trace up to the stop is written; the exit code tells a script the run did not finish.
    process.stderr.write(`stopped: ${trace.summary.error}\n`);
    process.exitCode = 3;
  }
}

main(process.argv.slice(2));
