/**
 * `npm run bench`: particle-steps per second of the engine on a dense, settled, frictional bed (issue 2's speed
 * bar: >= 6 million at 10,000 discs, one core), for 1,000, 10,000 and 100,000 discs, dt = 0.2 dt_crit, skin 0.2
 * of the mean radius. Settled beds are cached in bench/.cache (the pour is not what is measured); beds above
 * 10,000 discs are tiles of the settled 10,000-disc bed side by side (a pour of 100,000 takes hours), so they
 * stay as deep and as dense, only wider.
 * The beds' discs are listed in spatial order (src/scenes/spatial-order.ts, as `--save-scene FILE --spatial-order`
 * writes a relaxed assembly); `--order poured` lists them in the order they were poured in: a bed of 1,000 discs
 * at random (placement order), the 10,000-disc bed (and its tiles) in the spatial order its random group was
 * numbered in at load (docs/model-decisions.md "Numbering of large generated groups"), which a pour then shuffles
 * only locally.
 * After each timed run, one more step's contacts are compared with brute force (`bruteForceCheck`); a difference
 * is printed and fails the run (exit code 1).
 * Options: --sizes 1000,10000  --steps N  --skin F (fraction of the mean radius; 0 rebuilds every step)  --order spatial|poured
 * --threads 1,2  --rounds 2  --poll US (a team's barrier poll before it sleeps at most, microseconds)  --fixed-poll.
 */
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { parseScene } from '../src/scenes/load.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { measurementScene, settle } from './beds.ts';
import { flag, option } from './options.ts';
import { nodeTeam } from '../worker/team-node.ts';
import type { ThreadTeam } from '../src/engine/team.ts';

const sizes = option('--sizes', '1000,10000,100000').split(',').map(Number);
const skinFraction = Number(option('--skin', '0.2'));
const stepsOverride = option('--steps', '');
const order = option('--order', 'spatial');
// --threads 1,2: each size on 1 thread (no team) and on teams of 2, ... threads, alternating --rounds times (best kept)
const threadCounts = option('--threads', '1,2').split(',').map(Number);
const rounds = Number(option('--rounds', '2'));
const teams = new Map<number, ThreadTeam>();
for (const n of threadCounts) if (n > 1) teams.set(n, await nodeTeam(n));
// --poll US: how long a team's thread polls at a barrier before it sleeps (default: the team's, src/engine/team-program.ts SPIN_US)
const poll = option('--poll', '');
if (poll !== '') for (const team of teams.values()) team.pollMicroseconds = Number(poll);
// --fixed-poll: a barrier polls its whole poll each time (default: twice what the same wait took lately, at most the poll)
for (const team of teams.values()) team.fixedPoll = flag('--fixed-poll');
if (order !== 'spatial' && order !== 'poured') throw new Error(`--order: spatial or poured, not ${order}`);

console.log(`engine speed on a dense settled frictional bed (Node), dt = 0.2 dt_crit, discs in ${order === 'spatial' ? 'spatial order' : 'the order poured'}, on ${threadCounts.join(', ')} threads (best of ${rounds} alternating runs; a team's barrier polls ${[...teams.values()][0]?.pollMicroseconds ?? 0} us before it sleeps); parallel efficiency = rate / (threads x the 1-thread rate)`);
/**
 * Issue 5's bar "contacts identical to brute force", on the benchmark's bed after the timed run: one more step, and
 * its contacts (the active disc-disc and disc-wall slots) against every pair that overlaps at the positions that
 * step's contact pass read (time t, copied before it). Up to 10,000 discs every disc against every disc; above,
 * 1,000 discs spread over the ids, each against all N. Returns the contacts compared and the ones that differ.
 */
function bruteForceCheck(sim: Simulation): { compared: number; differ: number } {
  const d = sim.discs, n = d.count, w = sim.walls;
  const x = d.posX.slice(0, n), y = d.posY.slice(0, n), r = d.radius, motion = d.motion;
  sim.step();
  const sample = n <= 10_000 ? Int32Array.from({ length: n }, (_, i) => i) : Int32Array.from({ length: 1000 }, (_, k) => Math.floor((k * n) / 1000));
  const inSample = new Uint8Array(n);
  for (const i of sample) inSample[i] = 1;
  // The engine's contacts of the sampled discs, as "i-j" (i < j) and "i-wall k".
  const engine = new Set<string>();
  const dp = sim.neighbors.discPairs, wp = sim.neighbors.wallPairs;
  for (let i = 0; i < n; i++) {
    for (let k = dp.rowStart[i]; k < dp.rowStart[i + 1]; k++) {
      if (dp.active[k] && (inSample[i] || inSample[dp.partner[k]])) engine.add(`${i}-${dp.partner[k]}`);
    }
    if (!inSample[i]) continue;
    for (let k = wp.rowStart[i]; k < wp.rowStart[i + 1]; k++) if (wp.active[k]) engine.add(`${i}-wall ${wp.partner[k]}`);
  }
  const brute = new Set<string>();
  for (const i of sample) {
    for (let j = 0; j < n; j++) {
      if (j === i || (motion[i] !== 0 && motion[j] !== 0)) continue;
      const dx = x[j] - x[i], dy = y[j] - y[i], sum = r[i] + r[j];
      if (dx * dx + dy * dy <= sum * sum) brute.add(i < j ? `${i}-${j}` : `${j}-${i}`);
    }
    for (let q = 0; q < w.count; q++) {
      const ax = w.startX[q], ay = w.startY[q], ex = w.endX[q] - ax, ey = w.endY[q] - ay;
      const u = w.closestParameter(q, x[i], y[i]);
      const dx = ax + u * ex - x[i], dy = ay + u * ey - y[i];
      if (dx * dx + dy * dy <= r[i] * r[i]) brute.add(`${i}-wall ${q}`);
    }
  }
  let differ = 0;
  for (const c of brute) if (!engine.has(c)) differ++;
  for (const c of engine) if (!brute.has(c)) differ++;
  return { compared: brute.size, differ };
}

console.log('discs      threads   steps   contacts/disc   builds   dangerous   wall s   particle-steps/s   efficiency   bytes/disc   contacts against brute force');
const perStep: [number, number][] = [];
for (const count of sizes) {
  const bed = settle(count);
  const scene = parseScene(measurementScene(bed, skinFraction, { spatialOrder: order === 'spatial' }));
  const steps = stepsOverride ? Number(stepsOverride) : Math.max(200, Math.round(2e7 / count));
  const runs = threadCounts.map((threads) => {
    const before = process.memoryUsage().arrayBuffers;
    const sim = new Simulation(scene, { ledger: false, team: teams.get(threads) });
    for (let n = 0; n < Math.min(200, steps); n++) sim.step(); // warm-up (JIT)
    // after the warm-up: a team's per-slot forces and partner index are made at its first step (shared buffers count)
    const bytesPerDisc = (process.memoryUsage().arrayBuffers - before) / count;
    return { threads, sim, bytesPerDisc, seconds: Infinity, builds: 0 };
  });
  for (let round = 0; round < rounds; round++) {
    for (const run of runs) {
      const builds0 = run.sim.neighbors.stats.builds;
      const t0 = performance.now();
      for (let n = 0; n < steps; n++) run.sim.step();
      const seconds = (performance.now() - t0) / 1000;
      if (seconds < run.seconds) { run.seconds = seconds; run.builds = run.sim.neighbors.stats.builds - builds0; }
    }
  }
  const single = runs.find((r) => r.threads === 1);
  for (const run of runs) {
    const { sim, seconds, threads } = run;
    const rate = (count * steps) / seconds;
    if (threads === 1) perStep.push([count, seconds / steps]);
    const check = bruteForceCheck(sim);
    const checked = `${check.differ === 0 ? 'identical' : `${check.differ} DIFFER`} (${check.compared} contacts of ${count <= 10_000 ? 'all discs' : '1,000 discs'})`;
    const efficiency = single ? (steps / seconds) / (threads * (steps / single.seconds)) : NaN;
    console.log(
      `${String(count).padEnd(10)} ${String(threads).padEnd(9)} ${String(steps).padEnd(7)} ${(sim.lastContacts / count).toFixed(2).padEnd(15)} ${String(run.builds).padEnd(8)} ${String(sim.neighbors.stats.dangerous).padEnd(11)} ${seconds.toFixed(2).padEnd(8)} ${((rate / 1e6).toFixed(2) + ' M').padEnd(18)} ${efficiency.toFixed(2).padEnd(12)} ${run.bytesPerDisc.toFixed(0).padEnd(12)} ${checked}`,
    );
    if (check.differ > 0) process.exitCode = 1;
  }
}
for (const team of teams.values()) team.close();
if (perStep.length >= 2) {
  // Least-squares slope of log(time per step) against log(N): issue 5's bar is at most 1.1.
  const xs = perStep.map(([n]) => Math.log(n)), ys = perStep.map(([, t]) => Math.log(t));
  const mx = xs.reduce((a, b) => a + b, 0) / xs.length, my = ys.reduce((a, b) => a + b, 0) / ys.length;
  const slope = xs.reduce((a, x, k) => a + (x - mx) * (ys[k] - my), 0) / xs.reduce((a, x) => a + (x - mx) ** 2, 0);
  console.log(`time per step grows as N^${slope.toFixed(3)} from ${perStep[0][0]} to ${perStep[perStep.length - 1][0]} discs`);
}

/**
 * Polydispersity (issue 6): a loose bimodal assembly, 99 % of the discs of radius r and 1 % of radius ratio r
 * (the big ones placed first), packing fraction 0.3, at rest in a box (no gravity), candidates rebuilt every step
 * (skin 0): the broad phase is what is measured. With one grid sized to the big discs, every cell would hold
 * hundreds of small ones; near-linear cost means constant nanoseconds per particle-step as N grows.
 */
function polydisperse(count: number, ratio: number): SceneInput {
  const r = 0.001;
  const big = Math.max(1, Math.round(count / 100));
  const area = Math.PI * r * r * (count - big + big * ratio * ratio);
  const side = Math.sqrt(area / 0.3);
  return {
    version: 1, name: `poly-${ratio}-${count}`, gravity: [0, 0],
    materials: { sand: { density: 2650, normalStiffness: 1e5, shearStiffness: 5e4, friction: 0.5, restitution: 0.5 } },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous' },
    particles: [
      { kind: 'random', material: 'sand', count: big, seed: 5, box: [0, 0, side, side], radius: [ratio * r, ratio * r], maxAttempts: 100000 },
      { kind: 'random', material: 'sand', count: count - big, seed: 6, box: [0, 0, side, side], radius: [r, r], maxAttempts: 100000 },
    ],
    walls: [{ from: [0, 0], to: [side, 0], material: 'sand' }, { from: [0, 2 * side], to: [0, 0], material: 'sand' }, { from: [side, 0], to: [side, 2 * side], material: 'sand' }],
    timeStep: { mode: 'auto', fraction: 0.2 },
    record: { every: 1_000_000, particles: false, energy: false, walls: false },
  };
}

if (!flag('--no-poly')) {
  console.log('\npolydisperse assemblies, candidates rebuilt every step (skin 0): cost per particle-step against N');
  console.log('ratio  discs     steps   ns/particle-step');
  for (const ratio of [10, 50]) {
    for (const count of [2000, 8000, 32000]) {
      const sim = new Simulation(parseScene(polydisperse(count, ratio)), { ledger: false });
      for (let n = 0; n < 20; n++) sim.step();
      const steps = Math.max(20, Math.round(2e6 / count));
      const t0 = performance.now();
      for (let n = 0; n < steps; n++) sim.step();
      const ns = ((performance.now() - t0) * 1e6) / (steps * count);
      console.log(`1:${String(ratio).padEnd(4)} ${String(count).padEnd(9)} ${String(steps).padEnd(7)} ${ns.toFixed(0)}`);
    }
  }
}
