/**
 * Repeated loading of the pavement (issue 15, part 5; `npm run bench:cycles`): the page's road (public/scenes/
 * pavement.json, built by npm run scenes) under hundreds of passes of its twin tyre, each a pulse of the tyres'
 * loads and a rest (src/lab/repeated-load.ts runCycles: the classroom preset's staged protocol, driven between
 * steps); the loaded grains' settlement under load and after each rest, the surface's profile, and the energy
 * ledger at every rest's end. Writes docs/pavement-cycles.md and docs/plots/pavement-cycles-*.svg.
 * Options: --cycles N (200)  --load T (s, 0.007)  --rest T (s, 0.010)  --scene FILE  --out DIR (docs/).
 * About 8 s a pass on this machine (1,875 discs, 10,000 steps).
 */
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseScene } from '../src/scenes/load.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { BENCH_CYCLES, runCycles, sceneLoads, withoutLoads, type CycleRecord } from '../src/lab/repeated-load.ts';
import { surfaceGrains } from '../src/lab/pavement.ts';
import { option } from './options.ts';
import { svgLines } from './svg-plot.ts';

const root = new URL('..', import.meta.url).pathname;
const sceneFile = option('--scene', join(root, 'public/scenes/pavement.json'));
const spec = {
  cycles: Number(option('--cycles', String(BENCH_CYCLES.cycles))),
  loadTime: Number(option('--load', String(BENCH_CYCLES.loadTime))),
  restTime: Number(option('--rest', String(BENCH_CYCLES.restTime))),
};
const outDir = option('--out', join(root, 'docs'));
/** The passes whose numbers the report's table lists (and the smoke test reproduces the first). */
const LISTED = [1, 2, 3, 5, 10, 20, 50, 100, 200, 300, 500, 1000];

const mm = (v: number) => (v * 1e3).toFixed(4);

function main(): void {
  const scene: SceneInput = JSON.parse(readFileSync(sceneFile, 'utf8'));
  const loads = sceneLoads(scene);
  // the road at rest, unloaded: the scene's loads are the passes'
  const unloaded: SceneInput = { ...withoutLoads(scene), record: { ...scene.record, energy: true } };
  const sim = new Simulation(parseScene(unloaded));
  const surface = scene.profiles?.[0]?.surface ?? Math.max(...Array.from(sim.discs.posY));
  const top = surfaceGrains(sim, surface);
  const topX = top.map((i) => sim.discs.posX[i]), topY0 = top.map((i) => sim.discs.posY[i]);
  const profiles = new Map<number, number[]>();
  const t0 = performance.now();
  const wall: number[] = [], done: CycleRecord[] = [];
  runCycles(sim, loads, spec, (r) => {
    wall.push((performance.now() - t0) / 1000);
    done.push(r);
    if (LISTED.includes(r.cycle) || r.cycle === spec.cycles) profiles.set(r.cycle, top.map((i, k) => sim.discs.posY[i] - topY0[k]));
    // the report so far every 20 passes (a long run leaves its numbers if it is stopped)
    if (r.cycle % 20 === 0 && r.cycle < spec.cycles) write(done, profiles, topX, loads.length, sim.discs.count, wall[wall.length - 1], wall, true);
    if (r.cycle <= 3 || r.cycle % 10 === 0) console.log(`pass ${r.cycle}: under load ${mm(r.loaded)} mm, after the rest ${mm(r.permanent)} mm, residual ${r.residual.toExponential(3)} J of ${r.boundaryWork.toExponential(3)} J work (${wall[wall.length - 1].toFixed(0)} s)`);
  });
  const seconds = (performance.now() - t0) / 1000;
  write(done, profiles, topX, loads.length, sim.discs.count, seconds, wall);
}

function write(records: CycleRecord[], profiles: Map<number, number[]>, topX: number[], loaded: number, discs: number, seconds: number, wallTimes: number[], partial = false): void {
  mkdirSync(join(outDir, 'plots'), { recursive: true });
  const last = records[records.length - 1], first = records[0];
  const cycles = records.map((r) => r.cycle);
  writeFileSync(join(outDir, 'plots/pavement-cycles-settlement.svg'), svgLines('the loaded grains against the passes', 'pass', cycles, [
    { label: 'under load', colour: '#d62728', y: records.map((r) => r.loaded * 1e3) },
    { label: 'after the rest (permanent)', colour: '#1f77b4', y: records.map((r) => r.permanent * 1e3) },
  ], 'u_y (mm)'));
  const increments = records.map((r, k) => (r.permanent - (k === 0 ? 0 : records[k - 1].permanent)) * 1e3);
  writeFileSync(join(outDir, 'plots/pavement-cycles-increment.svg'), svgLines('permanent displacement per pass', 'pass', cycles, [
    { label: 'increment', colour: '#1f77b4', y: increments },
  ], 'mm per pass'));
  const shown = [...profiles.keys()].sort((a, b) => a - b).filter((c, k, all) => k === 0 || k === all.length - 1 || [10, 100].includes(c));
  writeFileSync(join(outDir, 'plots/pavement-cycles-surface.svg'), svgLines('the surface after the rest', 'x (m)', topX, shown.map((c, k) => ({
    label: `after pass ${c}`, colour: ['#1f77b4', '#2ca02c', '#9467bd', '#d62728'][k % 4], y: profiles.get(c)!.map((v) => v * 1e3),
  })), 'u_y (mm)'));
  const md: string[] = [
    '# The pavement under repeated loading (issue 15, part 5)', '',
    `Written by \`npm run bench:cycles\` (bench/pavement-cycles.ts; ${records.length} passes, ${seconds.toFixed(0)} s of wall time, ${discs} discs, ${last.steps} steps). ` +
    'The seed asks for "the deterioration of pavements as a function of the size, speed and number of load repetitions, e.g. rutting". ' +
    'Here the page\'s road (public/scenes/pavement.json: bonded Burgers asphalt over a granular base and subgrade) under its twin tyre ' +
    `(${loaded} surface grains carrying two strips of 0.8 MPa, 0.218 m wide), put on for ${spec.loadTime} s and taken off for ${spec.restTime} s, ` +
    `${records.length} times (a pulse of ${spec.loadTime} s is a 0.22 m footprint passing at about ${(0.218 / spec.loadTime * 3.6).toFixed(0)} km/h; the rest lets the road's ` +
    'vibration die down under its local damping, 0.7). The loads are step changes (PFC\'s applied forces set and cleared), the protocol the page\'s classroom preset runs as stages ' +
    '(src/lab/repeated-load.ts; tests/validation/repeated-load.test.ts holds the two to the same bits). u_y is the loaded grains\' mean vertical displacement since the start, up positive.', '',
    '## Settlement against the passes', '',
    '| pass | under load (mm) | after the rest (mm) | permanent per pass (mm) | load work (J/m) | dissipated (J/m) | residual (J/m) | residual / work | wall time (s) |',
    '|---|---|---|---|---|---|---|---|---|',
  ];
  for (const r of records) {
    if (!LISTED.includes(r.cycle) && r !== last) continue;
    const k = r.cycle - 1;
    md.push(`| ${r.cycle} | ${mm(r.loaded)} | ${mm(r.permanent)} | ${increments[k].toFixed(4)} | ${r.boundaryWork.toFixed(2)} | ${r.dissipated.toFixed(2)} | ${r.residual.toFixed(3)} | ${(r.residual / r.boundaryWork).toExponential(2)} | ${wallTimes[k]?.toFixed(0) ?? '-'} |`);
  }
  const worst = Math.max(...records.map((r) => Math.abs(r.residual / r.boundaryWork)));
  const tail = records.slice(Math.floor(records.length / 2));
  const lateRate = tail.length > 1 ? (tail[tail.length - 1].permanent - tail[0].permanent) / (tail[tail.length - 1].cycle - tail[0].cycle) : NaN;
  md.push('', '![the loaded grains against the passes](plots/pavement-cycles-settlement.svg)', '', '![permanent displacement per pass](plots/pavement-cycles-increment.svg)', '',
    '## The surface', '', 'The highest grain of each 5 cm column after the rest of some passes (tyres centred at 0.841 and 1.159 m).', '', '![the surface after the rest](plots/pavement-cycles-surface.svg)', '',
    '## What it shows', '',
    `After the first pass the loaded grains stand ${mm(first.permanent)} mm from where they started (${mm(first.loaded)} mm under load); after ${last.cycle} passes ${mm(last.permanent)} mm ` +
    `(${mm(last.loaded)} mm under load). Over the second half of the passes the permanent displacement changes by ${(lateRate * 1e6).toFixed(3)} µm a pass. ` +
    `The ledger closes: its residual stays within ${worst.toExponential(2)} of the loads' work at every rest's end (an O(dt) error, docs/model-decisions.md "Energy ledger"; ` +
    'the work of the loads is booked step by step, so setting and clearing them changes nothing in its bookkeeping).', '');
  writeFileSync(join(outDir, 'pavement-cycles.md'), md.join('\n'));
  if (!partial) console.log(md.join('\n'));
}

main();
