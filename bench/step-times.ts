/**
 * `npx tsx bench/step-times.ts --size 10000 --threads 1 [--team] [--steps 2000]`: the wall time of each step on the
 * benchmark's dense settled bed (as bench.ts), and its quantiles: on a machine other processes load, a step's time
 * is its work plus the times its threads waited for a core, so a mean (bench.ts) scatters with the load while the
 * fastest tenth of the steps (p10) is what the code takes when its threads have their cores. Run configurations in
 * separate processes, alternating (the JIT order effect), and compare their p10 (and min, median) within one run.
 * `--threads 1` without `--team` is the serial engine; `--team` a team even of one thread.
 */
import { parseScene } from '../src/scenes/load.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { measurementScene, settle } from './beds.ts';
import { flag, option } from './options.ts';
import { nodeTeam } from '../worker/team-node.ts';

const count = Number(option('--size', '10000'));
const threads = Number(option('--threads', '1'));
const steps = Number(option('--steps', String(Math.max(300, Math.round(2e7 / count)))));
const team = threads > 1 || flag('--team') ? await nodeTeam(threads) : undefined;
const poll = option('--poll', '');
if (team && poll !== '') team.pollMicroseconds = Number(poll);
// --fixed-poll: a barrier polls its whole poll each time (default: twice its recent wait, at most the poll)
if (team) team.fixedPoll = flag('--fixed-poll');
const sim = new Simulation(parseScene(measurementScene(settle(count), 0.2, { spatialOrder: true })), { ledger: false, team });
for (let n = 0; n < 200; n++) sim.step();
const times = new Float64Array(steps);
const t0 = performance.now();
let last = t0;
for (let n = 0; n < steps; n++) {
  sim.step();
  const now = performance.now();
  times[n] = now - last;
  last = now;
}
const total = last - t0;
const sorted = times.slice().sort();
const at = (q: number) => sorted[Math.min(steps - 1, Math.floor(q * steps))];
const ns = (ms: number) => ((ms * 1e6) / count).toFixed(1).padStart(6);
console.log(`${count} discs, ${threads} thread${threads > 1 ? 's' : ''}${team ? ' (team)' : ''}, ${steps} steps: ns per particle-step: min ${ns(sorted[0])}  p10 ${ns(at(0.1))}  median ${ns(at(0.5))}  mean ${ns(total / steps)}  (${((count * steps) / total / 1e3).toFixed(2)} M particle-steps/s)`);
team?.close();
