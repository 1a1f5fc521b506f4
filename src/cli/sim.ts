/**
 * Headless runs: `npm run sim -- SCENE.json [--steps N] [--every K] [--out FILE] [--csv FILE] [--history FILE] [--vtk DIR]`.
 * Runs the scene in Node, prints a summary (steps, dt and dt_crit, contacts, unbalanced ratio, energy ledger and
 * its residual, wall forces) and writes the trace. A bad scene exits with code 2 and the error on stderr.
 * `--save-scene FILE` writes the final state as a scene file (src/scenes/save.ts: relax an assembly, then load it
 * as a test's specimen). `--history` and `--vtk` write the page's exports (src/io/) from the run's samples: the plotted histories as CSV,
 * and a VTK series (a .vtp of discs, of contacts and of walls per sample, tied by dem2d.pvd) for ParaView.
 */
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { collectContacts } from '../engine/frame.ts';
import { historyCsv } from '../io/csv.ts';
import { snapshotFromSample } from '../io/from-engine.ts';
import type { FrameSnapshot } from '../io/snapshot.ts';
import { vtkSeries } from '../io/vtk.ts';
import { parseSceneText, SceneError } from '../scenes/load.ts';
import { Simulation, type Sample } from '../engine/simulation.ts';
import { runSimulation } from '../engine/run.ts';
import { traceToCsv, traceToJson } from '../engine/trace.ts';
import { sceneOfState } from '../scenes/save.ts';

const USAGE = 'usage: npm run sim -- SCENE.json [--steps N] [--every K] [--out FILE] [--csv FILE] [--history FILE] [--vtk DIR] [--save-scene FILE [--spatial-order]]';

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
  let history: string | undefined;
  let vtk: string | undefined;
  let save: string | undefined;
  let spatial = false;
  for (let k = 0; k < argv.length; k++) {
    const a = argv[k];
    if (a === '--steps') steps = positiveInteger(a, argv[++k]);
    else if (a === '--every') every = positiveInteger(a, argv[++k]);
    else if (a === '--out') out = argv[++k] ?? fail(`--out needs a file\n${USAGE}`);
    else if (a === '--csv') csv = argv[++k] ?? fail(`--csv needs a file\n${USAGE}`);
    else if (a === '--history') history = argv[++k] ?? fail(`--history needs a file\n${USAGE}`);
    else if (a === '--vtk') vtk = argv[++k] ?? fail(`--vtk needs a directory\n${USAGE}`);
    else if (a === '--save-scene') save = argv[++k] ?? fail(`--save-scene needs a file\n${USAGE}`);
    else if (a === '--spatial-order') spatial = true;
    else if (a === '--help' || a === '-h') { process.stdout.write(`${USAGE}\n`); return; }
    else if (a.startsWith('--')) fail(`unknown option ${a}\n${USAGE}`);
    else if (file === undefined) file = a;
    else fail(`one scene file only\n${USAGE}`);
  }
  if (!file) fail(USAGE);
  if (spatial && !save) fail(`--spatial-order goes with --save-scene FILE\n${USAGE}`);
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
  if (vtk && !simulation.scene.record.particles) fail(`--vtk needs the particle state in the samples; the scene has record.particles false`);
  const snapshots: FrameSnapshot[] = [];
  const radius = Float64Array.from(simulation.discs.radius);
  const material = Float64Array.from(simulation.discs.material);
  // The contacts are not part of a trace sample: take them right after each sampled step (its forces).
  const onSample = vtk
    ? (sample: Sample, sim: Simulation) => {
      const ends = new Float64Array(4 * sim.walls.count);
      sim.walls.copyEndpoints(ends);
      snapshots.push(snapshotFromSample(sample, radius, collectContacts(sim), ends, sim.walls.count, material));
    }
    : undefined;
  const trace = runSimulation(simulation, { steps, every, onSample });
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
  if (s.bonds !== null) {
    const breaks = s.bonds.breaks;
    const tension = breaks.filter((b) => b.mode === 'tension').length;
    lines.push(`bonds      ${s.bonds.intactCount} of ${s.bonds.count} intact; ${breaks.length} broken (${tension} in tension, ${breaks.length - tension} in shear)${e ? `, ${e.bondBreak.toExponential(4)} J released` : ''}`);
  }
  for (const a of s.assemblies) {
    lines.push(`assembly   group ${a.group}: ${a.count} discs, porosity ${a.porosity.toFixed(4)}${a.targetPorosity === null ? '' : ` (target ${a.targetPorosity})`}; ` +
      `passing ${a.grading.map(([d, p, got]) => `${d} m: ${got === null ? "-" : got.toFixed(1)} % (${p})`).join(', ')}`);
  }
  const last = trace.samples.at(-1);
  for (const m of last?.measurements ?? []) {
    lines.push(`circle     ${m.name}: porosity ${m.porosity.toFixed(4)}, coordination ${m.coordination === null ? '-' : m.coordination.toFixed(3)}, ` +
      `sliding ${m.slidingFraction === null ? '-' : m.slidingFraction.toFixed(3)}, stress xx ${m.stress[0].toExponential(4)} yy ${m.stress[3].toExponential(4)} xy ${m.stress[1].toExponential(4)} Pa`);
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
  if (history) {
    writeFileSync(history, historyCsv(trace.samples.map((sample) => ({
      step: sample.step, time: sample.time, dt: sample.dt, dtCritical: sample.dtCritical, contacts: sample.contacts,
      ratio: sample.ratio, energy: sample.energy ?? null, wallForces: (sample.wallForces ?? []).flat(),
    })), trace.wallCount));
  }
  if (save) writeFileSync(save, JSON.stringify(sceneOfState(s, { spatialOrder: spatial }), null, 1) + '\n');
  if (vtk) {
    mkdirSync(vtk, { recursive: true });
    for (const f of vtkSeries(snapshots)) writeFileSync(join(vtk, f.name), f.text);
  }
}

main(process.argv.slice(2));
