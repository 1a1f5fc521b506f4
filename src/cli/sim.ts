/**
 * Headless runs: `npm run sim -- SCENE.json [--steps N] [--every K] [--out FILE] [--csv FILE] [--history FILE] [--vtk DIR]`.
 * Runs the scene in Node, prints a summary (steps, dt and dt_crit, contacts, unbalanced ratio, energy ledger and
 * its residual, wall forces) and writes the trace. `--save-scene FILE` writes the final state as a scene file
 * (src/scenes/save.ts: relax an assembly, then load it as a test's specimen). `--history` and `--vtk` write the
 * page's exports (src/io/) from the run's samples: the plotted histories as CSV, and a VTK series (a .vtp of
 * discs, of contacts and of walls per sample, tied by dem2d.pvd) for ParaView.
 *
 * Every output is opened (created, writable) before the scene is built, and written as the run goes
 * (docs/trace-format.md): memory stays flat whatever the run's length. SIGINT and SIGTERM end the run between
 * steps and close every file, so the trace is a complete document up to the last sample.
 *
 * Exit codes: 0 done (steps or equilibrium), 1 an internal error (a bug: one line on stderr), 2 a bad scene, option
 * or output path, 3 a guard stopped the run, 130 interrupted by SIGINT, 143 by SIGTERM.
 */
import { accessSync, closeSync, constants, mkdirSync, openSync, readFileSync, realpathSync, statSync, unlinkSync, writeSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { collectContacts } from '../engine/frame.ts';
import { historyHeader, historyRow } from '../io/csv.ts';
import { snapshotFromSample } from '../io/from-engine.ts';
import { pvd, vtkFrame } from '../io/vtk.ts';
import { decodeSceneBytes, MAX_SCENE_BYTES, parseSceneText } from '../scenes/load.ts';
import { SceneError } from '../scenes/errors.ts';
import { Simulation, type Sample } from '../engine/simulation.ts';
import { RunLoop, traceHeader } from '../engine/run.ts';
import { csvHeader, sampleToCsv, TraceWriter } from '../engine/trace.ts';
import { sceneOfStage, sceneOfState } from '../io/save-scene.ts';
import type { StageRecord } from '../engine/stages.ts';
import type { Stage } from '../scenes/schema.ts';

const USAGE = 'usage: npm run sim -- SCENE.json [--steps N] [--every K] [--out FILE] [--csv FILE] [--history FILE] [--vtk DIR] [--save-scene FILE [--spatial-order]] [--save-stages DIR]';

/** A refusal the user can mend (exit 2 unless said): printed as is, no stack. */
class CliError extends Error {
  constructor(message: string, readonly code = 2) {
    super(message);
  }
}

function fail(message: string, code = 2): never {
  throw new CliError(message, code);
}

function positiveInteger(flag: string, text: string | undefined): number {
  const value = Number(text);
  if (text === undefined || !Number.isInteger(value) || value < 1) fail(`${flag}: expected a whole number >= 1, got ${JSON.stringify(text)}\n${USAGE}`);
  return value;
}

/** An output file opened for writing now (created or truncated), so a bad path is found before the run. */
class Output {
  readonly fd: number;
  constructor(readonly flag: string, readonly path: string) {
    try {
      this.fd = openSync(path, 'w');
    } catch (error) {
      fail(`${flag} ${path}: cannot write there (${(error as NodeJS.ErrnoException).code ?? (error as Error).message})`);
    }
  }

  write(text: string): void {
    writeSync(this.fd, text);
  }

  close(): void {
    closeSync(this.fd);
  }
}

function readScene(file: string): string {
  let bytes: Buffer;
  try {
    const size = statSync(file).size;
    if (size > MAX_SCENE_BYTES) fail(`${file}: invalid scene\nthe file is ${size} bytes: more than the cap of ${MAX_SCENE_BYTES}`);
    bytes = readFileSync(file);
  } catch (error) {
    if (error instanceof CliError) throw error;
    fail(`${file}: cannot read (${(error as NodeJS.ErrnoException).code ?? (error as Error).message})`);
  }
  try {
    return decodeSceneBytes(bytes);
  } catch (error) {
    if (error instanceof SceneError) fail(`${file}: invalid scene\n${error.message}`);
    throw error;
  }
}

export async function main(argv: string[]): Promise<number> {
  let file: string | undefined;
  let steps: number | undefined;
  let every: number | undefined;
  let out: string | undefined;
  let csv: string | undefined;
  let history: string | undefined;
  let vtk: string | undefined;
  let save: string | undefined;
  let spatial = false;
  let saveStages: string | undefined;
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
    else if (a === '--save-stages') saveStages = argv[++k] ?? fail(`--save-stages needs a directory\n${USAGE}`);
    else if (a === '--help' || a === '-h') { process.stdout.write(`${USAGE}\n`); return 0; }
    else if (a.startsWith('--')) fail(`unknown option ${a}\n${USAGE}`);
    else if (file === undefined) file = a;
    else fail(`one scene file only\n${USAGE}`);
  }
  if (!file) fail(USAGE);
  if (spatial && !save) fail(`--spatial-order goes with --save-scene FILE\n${USAGE}`);
  const text = readScene(file);
  let scene;
  try {
    scene = parseSceneText(text);
  } catch (error) {
    if (error instanceof SceneError) fail(`${file}: invalid scene\n${error.message}`);
    throw error;
  }
  if (saveStages && !scene.stages) fail(`--save-stages goes with a scene that has stages\n${USAGE}`);
  if (vtk && !scene.record.particles) fail(`--vtk needs the particle state in the samples; the scene has record.particles false`);

  // Every output is opened before the build (which may take seconds) and the first step.
  const outputs: Output[] = [];
  const open = (flag: string, path: string | undefined) => {
    if (path === undefined) return undefined;
    const o = new Output(flag, path);
    outputs.push(o);
    return o;
  };
  let simulation: Simulation;
  let traceOut, csvOut, historyOut, saveOut;
  try {
    traceOut = open('--out', out);
    csvOut = open('--csv', csv);
    historyOut = open('--history', history);
    saveOut = open('--save-scene', save);
    for (const [flag, dir] of [['--vtk', vtk], ['--save-stages', saveStages]] as const) {
      if (!dir) continue;
      try {
        mkdirSync(dir, { recursive: true });
        accessSync(dir, constants.W_OK);
      } catch (error) {
        fail(`${flag} ${dir}: cannot write there (${(error as NodeJS.ErrnoException).code ?? (error as Error).message})`);
      }
    }
    try {
      simulation = new Simulation(scene);
    } catch (error) {
      if (error instanceof SceneError) fail(`${file}: invalid scene\n${error.message}`);
      throw error;
    }
  } catch (error) {
    // Nothing was run: no output file is left behind.
    for (const o of outputs) {
      o.close();
      unlinkSync(o.path);
    }
    throw error;
  }
  for (const w of simulation.warnings) process.stderr.write(`warning: ${w}\n`);
  const loadWarnings = simulation.warnings.length;

  const header = traceHeader(simulation);
  const trace = traceOut ? new TraceWriter((t) => traceOut.write(t), header) : null;
  csvOut?.write(csvHeader(header.clump));
  historyOut?.write(historyHeader(header.wallCount).join(',') + '\n');
  const vtkEntries: { time: number; files: string[] }[] = [];
  const radius = Float64Array.from(simulation.discs.radius);
  const material = Float64Array.from(simulation.discs.material);
  let last: Sample | null = null;
  const onSample = (sample: Sample, sim: Simulation) => {
    last = sample;
    trace?.sample(sample);
    if (csvOut) csvOut.write(sampleToCsv(sample, header.particleCount, header.clump));
    historyOut?.write(historyRow({
      step: sample.step, time: sample.time, dt: sample.dt, dtCritical: sample.dtCritical, contacts: sample.contacts,
      ratio: sample.ratio, energy: sample.energy ?? null, wallForces: (sample.wallForces ?? []).flat(),
    }, header.wallCount) + '\n');
    if (vtk) {
      // The contacts are not part of a trace sample: take them right after each sampled step (its forces).
      const ends = new Float64Array(4 * sim.walls.count);
      sim.walls.copyEndpoints(ends);
      const files = vtkFrame(snapshotFromSample(sample, radius, collectContacts(sim), ends, sim.walls.count, material, header.clump), vtkEntries.length);
      for (const f of files) writeWhole(join(vtk, f.name), f.text);
      vtkEntries.push({ time: sample.time, files: files.map((f) => f.name) });
    }
  };

  // A stage's `save` (docs/model-decisions.md "Staged runs"): its end state, written when the stage ends.
  const stagesMakingBonds = scene.stages?.findIndex((s) => s.bonds === 'make') ?? -1;
  const onStageEnd = (record: StageRecord, stage: Stage) => {
    if (!saveStages || stage.save === undefined) return;
    const made = stagesMakingBonds < 0 || (loop.stages !== null && loop.stages.index >= stagesMakingBonds);
    writeWhole(join(saveStages, `${stage.save}.json`), JSON.stringify(sceneOfStage(simulation, made), null, 1) + '\n');
    process.stderr.write(`stage ${record.name}: saved ${join(saveStages, `${stage.save}.json`)} (step ${record.end})\n`);
  };
  const loop = new RunLoop(simulation, { steps, every, onSample, onStageEnd });
  let signal: NodeJS.Signals | null = null;
  const onSignal = (name: NodeJS.Signals) => {
    signal = name;
    loop.stop(name);
  };
  process.on('SIGINT', onSignal);
  process.on('SIGTERM', onSignal);
  // The run goes in slices of about 50 ms, with a turn of the event loop between them for the signals.
  let slice = 1;
  for (;;) {
    const started = Date.now();
    if (!loop.advance(slice)) break;
    const took = Date.now() - started;
    if (took < 25 && slice < 1 << 20) slice *= 2;
    else if (took > 100 && slice > 1) slice = Math.max(1, slice >> 1);
    await new Promise<void>((resolve) => setImmediate(resolve));
  }
  process.off('SIGINT', onSignal);
  process.off('SIGTERM', onSignal);

  const summary = loop.summary();
  trace?.close(summary);
  if (vtk) writeWhole(join(vtk, 'dem2d.pvd'), pvd(vtkEntries));
  if (saveOut) saveOut.write(JSON.stringify(sceneOfState(simulation, { spatialOrder: spatial }), null, 1) + '\n');
  for (const o of outputs) o.close();

  const s = simulation;
  const e = s.energy;
  const lines = [
    `scene      ${s.scene.name}: ${s.discs.count} discs, ${s.walls.count} walls`,
    `steps      ${summary.steps} (stopped by ${summary.stoppedBy}), t = ${s.time.toPrecision(6)} s`,
    `dt         ${s.dt.toExponential(4)} s, dt_crit ${s.dtCritical.toExponential(4)} s, ${(1 / s.dt).toPrecision(4)} steps per simulated second`,
    `contacts   ${s.lastContacts}`,
    `ratio      ${s.ratio === null ? 'undefined (no contacts)' : s.ratio.toExponential(3)}`,
  ];
  for (const r of summary.stages ?? []) {
    lines.push(`stage      ${r.name}: steps ${r.start}-${r.end} (${r.end - r.start}), t ${r.startTime.toPrecision(4)}-${r.endTime.toPrecision(4)} s, ended by ${r.endedBy}`);
  }
  // a scaled run says so (docs/model-decisions.md "Mass scaling and stiffness softening")
  if (s.scene.scaling) lines.push(`scaling    masses x${s.scaling.mass} (gravity / ${s.scaling.mass}, weights kept), contact stiffnesses x${s.scaling.stiffness}`);
  if (s.inertialNumber !== null) lines.push(`inertial   I = ${s.inertialNumber.toExponential(3)} at t = 0 (quasi-static below about 1e-3)`);
  if (e) {
    lines.push(
      `energy     kinetic ${e.kinetic.toExponential(4)}  gravitational ${e.gravitational.toExponential(4)}  strain ${e.strain.toExponential(4)} J`,
      `dissipated dashpot ${e.dashpot.toExponential(4)}  slip ${e.slip.toExponential(4)}  local ${e.localDamping.toExponential(4)} J; boundary work ${e.boundaryWork.toExponential(4)} J`,
      `residual   ${e.residual.toExponential(4)} J`,
    );
  }
  if (s.bonds !== null) {
    const breaks = s.bonds.breaks;
    let tension = 0;
    for (const b of breaks) if (b.mode === 'tension') tension++;
    lines.push(`bonds      ${s.bonds.intactCount} of ${s.bonds.count} intact; ${breaks.length} broken (${tension} in tension, ${breaks.length - tension} in shear)${e ? `, ${e.bondBreak.toExponential(4)} J released` : ''}`);
  }
  for (const a of s.assemblies) {
    lines.push(`assembly   group ${a.group}: ${a.count} discs, porosity ${a.porosity.toFixed(4)}${a.targetPorosity === null ? '' : ` (target ${a.targetPorosity})`}; ` +
      `passing ${a.grading.map(([d, p, got]) => `${d} m: ${got === null ? "-" : got.toFixed(1)} % (${p})`).join(', ')}`);
  }
  for (const m of (last as Sample | null)?.measurements ?? []) {
    lines.push(`circle     ${m.name}: porosity ${m.porosity.toFixed(4)}, coordination ${m.coordination === null ? '-' : m.coordination.toFixed(3)}, ` +
      `sliding ${m.slidingFraction === null ? '-' : m.slidingFraction.toFixed(3)}, stress xx ${m.stress[0].toExponential(4)} yy ${m.stress[3].toExponential(4)} xy ${m.stress[1].toExponential(4)} Pa`);
  }
  for (let k = 0; k < s.walls.count; k++) {
    lines.push(`wall ${k}     F = (${s.walls.forceX[k].toExponential(4)}, ${s.walls.forceY[k].toExponential(4)}) N`);
  }
  process.stdout.write(lines.join('\n') + '\n');
  for (const w of s.warnings.slice(loadWarnings)) process.stderr.write(`warning: ${w}\n`);
  if (summary.stoppedBy === 'interrupted') {
    process.stderr.write(`stopped: ${summary.error}; the outputs hold the samples up to it\n`);
    return signal === 'SIGTERM' ? 143 : 130;
  }
  if (summary.error) {
    // The trace up to the stop is written; the exit code tells a script the run did not finish.
    process.stderr.write(`stopped: ${summary.error}\n`);
    return 3;
  }
  return 0;
}

function writeWhole(path: string, text: string): void {
  const fd = openSync(path, 'w');
  try {
    writeSync(fd, text);
  } finally {
    closeSync(fd);
  }
}

/**
 * `main` under the one top-level handler: a refusal prints its message, anything else one line; never a stack
 * trace. Resolves to the exit code.
 */
export function runCli(argv: string[]): Promise<number> {
  return main(argv).then(
    (code) => code,
    (error: unknown) => {
      if (error instanceof CliError) {
        process.stderr.write(`${error.message}\n`);
        return error.code;
      }
      process.stderr.write(`internal error: ${error instanceof Error ? `${error.name}: ${error.message}` : String(error)}\n`);
      return 1;
    },
  );
}

// Run when started as a program (`tsx src/cli/sim.ts`), not when imported (tests/support/run-traces.ts runs many
// scenes in one process through runCli).
if (process.argv[1] !== undefined && import.meta.url === pathToFileURL(realpathSync(process.argv[1])).href) {
  runCli(process.argv.slice(2)).then((code) => { process.exitCode = code; });
}
