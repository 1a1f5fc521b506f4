/**
 * `npx tsx bench/profile.ts [--sizes 10000] [--steps 2000] [--threads 1]`: where a step's time goes on the benchmark's
 * dense settled bed (issue 17 part 3), per stage of Simulation.step: the candidate update (the half-skin test and,
 * shown apart, the rebuilds of the Verlet list with the history carried over), the contact pass (bonds and contact
 * loops; with a team, the whole parallel part: contacts, sums, velocities and positions), the integration with the
 * guards, the move (positions, walls), the time step's re-estimate. Each stage is timed by wrapping the method
 * (two clock reads per call, ~0.1 us, against ~1 ms for a step of 10,000 discs); ns per disc and step.
 * With a team (`--threads 2`), the team's opt-in timing mode (ThreadTeam.timing) adds, per thread, each stage of
 * the parallel part and the waits (a band's for the earlier threads' contacts, thread 0's for the workers), and a worker's wait for the step to start (thread 0's serial part);
 * the serial fraction f is thread 0's time outside its stages and waits over that plus every thread's stage work
 * (Amdahl: the speed-up on T threads is at most 1 / (f + (1 - f) / T)).
 * `--team`: a team even of one thread (the team's loops and passes without a worker). `--clock cpu`: every time is
 * the thread's own time on a core (worker/cpu-clock.ts, Linux), so that a stage's time leaves out the time its
 * thread waited for a core held by another process (on a loaded machine most of the spread); a wait's time then
 * is only its poll.
 */
import { parseScene } from '../src/scenes/load.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { measurementScene, settle } from './beds.ts';
import { flag, option } from './options.ts';
import { nodeTeam } from '../worker/team-node.ts';
import { T_CONTACT, T_MOTION, TIME_NAMES, TIMES, teamClock } from '../src/engine/team-program.ts';
import { cpuClock, CPU_CLOCK_ENV } from '../worker/cpu-clock.ts';

const sizes = option('--sizes', '10000').split(',').map(Number);
const stepsOption = option('--steps', '');
const threads = Number(option('--threads', '1'));
const clockName = option('--clock', 'wall');
if (clockName !== 'wall' && clockName !== 'cpu') throw new Error(`--clock: wall or cpu, not ${clockName}`);
if (clockName === 'cpu') {
  const cpu = cpuClock();
  if (cpu === null) throw new Error('--clock cpu: no /proc/thread-self/schedstat here (Linux only)');
  teamClock.now = cpu;
  process.env[CPU_CLOCK_ENV] = 'cpu';
}
const clock = teamClock.now;
const team = threads > 1 || flag('--team') ? await nodeTeam(threads) : undefined;
const STAGES = ['updateCandidates', 'contactForces', 'integrate', 'move', 'nextTimeStep', 'teamStep'] as const;

console.log(`time per stage, dense settled bed, skin 0.2 R, ${threads} thread${threads > 1 ? 's' : ''}${team ? ' (a team)' : ''}, ${clockName === 'cpu' ? 'time on a core' : 'wall time'}: ns per disc and step (share of the step)`);
for (const count of sizes) {
  const sim = new Simulation(parseScene(measurementScene(settle(count), 0.2, { spatialOrder: true })), { ledger: false, team });
  const steps = stepsOption ? Number(stepsOption) : Math.max(200, Math.round(2e7 / count));
  for (let n = 0; n < 200; n++) sim.step();
  const spent = new Map<string, number>();
  const wrap = (target: Record<string, unknown>, name: string, label = name) => {
    const f = target[name] as (...a: unknown[]) => unknown;
    target[name] = function (this: unknown, ...a: unknown[]) {
      const t0 = clock();
      const r = f.apply(this, a);
      spent.set(label, (spent.get(label) ?? 0) + clock() - t0);
      return r;
    };
  };
  for (const s of STAGES) wrap(sim as unknown as Record<string, unknown>, s);
  wrap(sim.neighbors as unknown as Record<string, unknown>, 'rebuild', 'of which rebuild');
  const stepper = (sim as unknown as { stepper: Record<string, unknown> | null }).stepper;
  if (stepper) {
    wrap(stepper, 'run', 'of which parallel');
    wrap(stepper, 'prepare', '  its prepare');
    wrap(stepper, 'collect', '  its merge, wall sums');
  }
  const builds0 = sim.neighbors.stats.builds;
  team?.timing(true);
  const t0 = clock();
  for (let n = 0; n < steps; n++) sim.step();
  const total = clock() - t0;
  team?.timing(false);
  const ns = (ms: number) => ((ms * 1e6) / (steps * count)).toFixed(1);
  const share = (ms: number) => `${((100 * ms) / total).toFixed(1).padStart(5)} %`;
  console.log(`${count} discs, ${steps} steps, ${sim.neighbors.stats.builds - builds0} rebuilds: ${ns(total)} ns per particle-step (${((count * steps) / total / 1e3).toFixed(2)} M particle-steps/s)`);
  for (const [label, ms] of spent) console.log(`  ${label.padEnd(22)} ${ns(ms).padStart(7)}  ${share(ms)}`);
  if (team) {
    console.log(`  per thread (ns per particle-step, share of the step): ${Array.from({ length: threads }, (_, t) => `thread ${t}`.padStart(17)).join('')}`);
    for (let slot = 0; slot < TIMES; slot++) {
      const cells = Array.from({ length: threads }, (_, t) => team.times[t * TIMES + slot]);
      console.log(`    ${TIME_NAMES[slot].padEnd(22)} ${cells.map((ms) => `${ns(ms).padStart(7)} ${share(ms)}`.padStart(17)).join('')}`);
    }
    // thread 0's stages and waits are the parallel part; the rest of its step (the candidate update, the bonds,
    // the walls' reactions, dt's re-estimate, the merge of results) is serial: the workers wait for it
    const at = (t: number, slot: number) => team.times[t * TIMES + slot];
    let inTeam = 0;
    for (let slot = 0; slot < TIMES; slot++) inTeam += at(0, slot);
    const serial = total - inTeam;
    let work = 0;
    for (let t = 0; t < threads; t++) work += at(t, T_CONTACT) + at(t, T_MOTION);
    const f = serial / (serial + work);
    console.log(`  serial part (thread 0 outside its stages and barriers): ${ns(serial)} ns per particle-step, ${share(serial)} of this step`);
    console.log(`  serial fraction of the work (serial / (serial + every thread's stage work)): f = ${f.toFixed(3)}; Amdahl's bound: ${(1 / (f + (1 - f) / threads)).toFixed(2)}x on ${threads} threads, ${(1 / (f + (1 - f) / 8)).toFixed(2)}x on 8`);
  }
}
team?.close();
