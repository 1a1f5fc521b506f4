/**
 * `npx tsx bench/cores.ts`: what this machine gives two copies of the serial engine at once, the ceiling of a
 * 2-thread team's speed-up (issue 17). The benchmark's settled bed (bench/bench.ts, bench/beds.ts) of N discs is
 * stepped by one process alone, then by two processes at the same time, each its own serial Simulation of the same
 * bed, alternating for --rounds rounds. "two at once / one alone" is the throughput of both copies together over one
 * copy's: 2.0 when the two cores are whole and independent; below that, what the copies take from each other (the
 * shared cache and memory bandwidth, a hypervisor's share). A team of 2 threads shares the same hardware and does
 * more (barriers, partner sums), so its speed-up is at most this ratio.
 * Options: --sizes 10000,100000  --steps N (default 2e7 / N, at least 200)  --rounds 3
 */
import { spawn } from 'node:child_process';
import { parseScene } from '../src/scenes/load.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { measurementScene, settle } from './beds.ts';
import { option } from './options.ts';

const child = process.argv.indexOf('--child');
if (child >= 0) {
  // One copy: N discs, `steps` steps after a 200-step warm-up; prints its particle-steps per second.
  const [count, steps] = [Number(process.argv[child + 1]), Number(process.argv[child + 2])];
  const sim = new Simulation(parseScene(measurementScene(settle(count), 0.2, { spatialOrder: true })), { ledger: false });
  for (let n = 0; n < 200; n++) sim.step();
  process.stdout.write('ready\n');
  // start on the parent's word, so that two copies step at the same time (not one while the other loads)
  process.stdin.once('data', () => {
    const t0 = performance.now();
    for (let n = 0; n < steps; n++) sim.step();
    process.stdout.write(`${(count * steps) / ((performance.now() - t0) / 1000)}\n`);
    process.exit(0);
  });
} else {
  const sizes = option('--sizes', '10000,100000').split(',').map(Number);
  const rounds = Number(option('--rounds', '3'));
  const copies = async (n: number, count: number, steps: number): Promise<number[]> => {
    const runs = Array.from({ length: n }, () => spawn(process.execPath, [...process.execArgv, import.meta.filename, '--child', String(count), String(steps)], { stdio: ['pipe', 'pipe', 'inherit'] }));
    const lines = runs.map((p) => {
      let text = '';
      const ready = new Promise<void>((resolve) => p.stdout.on('data', (c) => { text += c; if (text.includes('ready\n')) resolve(); }));
      const done = new Promise<number>((resolve, reject) => p.on('exit', (code) => (code === 0 ? resolve(Number(text.split('\n')[1])) : reject(new Error(`a copy exited with ${code}`)))));
      return { ready, done };
    });
    await Promise.all(lines.map((l) => l.ready));
    for (const p of runs) p.stdin.write('go\n');
    return Promise.all(lines.map((l) => l.done));
  };
  console.log('the serial engine, one copy alone and two copies at once (separate processes, the same settled bed), alternating');
  console.log('discs     steps   round   one alone (M/s)   two at once, each (M/s)   two at once / one alone');
  for (const count of sizes) {
    settle(count); // the bed's cache made before the copies read it
    const steps = Number(option('--steps', String(Math.max(200, Math.round(2e7 / count)))));
    const ratios: number[] = [];
    for (let round = 0; round < rounds; round++) {
      const [one] = await copies(1, count, steps);
      const two = await copies(2, count, steps);
      ratios.push((two[0] + two[1]) / one);
      console.log(`${String(count).padEnd(9)} ${String(steps).padEnd(7)} ${String(round + 1).padEnd(7)} ${(one / 1e6).toFixed(2).padEnd(17)} ${two.map((r) => (r / 1e6).toFixed(2)).join(', ').padEnd(25)} ${ratios.at(-1)!.toFixed(2)}`);
    }
    const sorted = [...ratios].sort((a, b) => a - b);
    console.log(`${count} discs: two at once / one alone, median ${sorted[Math.floor(sorted.length / 2)].toFixed(2)} (least ${sorted[0].toFixed(2)}, most ${sorted.at(-1)!.toFixed(2)})`);
  }
}
