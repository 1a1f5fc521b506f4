/**
 * `npm run bench` (last part): our engine against LAMMPS (issue 5) on the benchmark's dense settled frictional bed,
 * the same scene exported by src/io/lammps.ts (pair_style granular: hooke, linear_history, coeff_restitution,
 * limit_damping; fix nve/sphere disc; the walls as wall/gran planes), the same dt and steps, one core each, in the
 * same run. Prints both speeds and their ratio. Needs LAMMPS in .venv (`npm test` installs it; or
 * `.venv/bin/python -m pip install -r tools/lammps-requirements.txt`); skipped with a message otherwise.
 */
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { parseScene } from '../src/scenes/load.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { lammpsDeck } from '../src/io/lammps.ts';
import { measurementScene, settle } from './beds.ts';
import { option } from './options.ts';
import { nodeTeam } from '../worker/team-node.ts';

const lmp = new URL('../.venv/bin/lmp', import.meta.url).pathname;
// LAMMPS on 2 MPI ranks (the pip package's MPICH), the way a LAMMPS user uses a second core: its spatial
// decomposition splits the bed in two
const mpirun = new URL('../.venv/bin/mpirun', import.meta.url).pathname;
if (!existsSync(lmp)) {
  console.log('\nLAMMPS side by side: skipped (no .venv/bin/lmp; pip install -r tools/lammps-requirements.txt into .venv)');
  process.exit(0);
}
// --sizes 1000,10000  --particle-steps 2e7 (per run)  --rounds 5 (alternating runs; the best of them is printed)
const sizes = option('--sizes', '1000,10000').split(',').map(Number);
const particleSteps = Number(option('--particle-steps', '2e7'));
const ROUNDS = Number(option('--rounds', '5'));
if (!(particleSteps > 0) || !(ROUNDS >= 1)) throw new Error('--particle-steps: a positive number; --rounds: at least 1');

console.log(`\nLAMMPS (22 Jul 2025, PyPI) against dem2d on the same bed, one fixed dt = 0.2 dt_crit at load in both, skin 0.2 R, one core, best of ${ROUNDS} alternating runs of ${particleSteps.toExponential(0)} particle-steps`);
console.log('The bed\'s discs are listed in spatial order (serpentine strips, as --save-scene FILE --spatial-order writes them), the file both engines read; LAMMPS also sorts its atoms itself (atom_modify sort, on by default). Last column: ours on the same bed listed in the order it was poured (a group of 4,096 discs or more is numbered in spatial order at load, so the 10,000-disc bed was poured from that order).');
console.log('The LAMMPS deck is the export (npm run export:lammps), walls as a LAMMPS user writes them: the floor one fix wall/gran yplane, the two side walls one fix wall/gran xplane lo hi (one loop over the discs for both); the hooke/history deck swaps pair_style granular for gran/hooke/history with the same K_n, K_s, damping and friction.');
console.log('Last columns: LAMMPS gran/hooke/history on 2 MPI ranks (mpirun -np 2, its own spatial decomposition), our engine on 2 threads (a thread team over shared memory, src/engine/team.ts: the same bits as one thread), and the ratio of the two.');
console.log('discs      steps   dem2d particle-steps/s   LAMMPS granular   dem2d / granular   LAMMPS gran/hooke/history   dem2d / hooke   dem2d, as poured / hooke   hooke, 2 ranks   dem2d, 2 threads   2 threads / 2 ranks');
const team = await nodeTeam(2);
for (const count of sizes) {
  const steps = Math.max(200, Math.round(particleSteps / count));
  // Both engines at one fixed dt, 0.2 of dt_crit at load (LAMMPS has no re-estimate; ours in auto mode would
  // re-estimate dt_crit every 10 steps, 4 % of its time on this bed, for a dt that does not change here).
  const fixed = (input: ReturnType<typeof measurementScene>) => {
    const dt = new Simulation(parseScene(input), { ledger: false }).dt;
    return parseScene({ ...input, timeStep: { mode: 'fixed', dt } });
  };
  const scene = fixed(measurementScene(settle(count), 0.2, { spatialOrder: true }));
  const poured = new Simulation(fixed(measurementScene(settle(count), 0.2)), { ledger: false });
  for (let n = 0; n < 200; n++) poured.step();
  // ours: warm-up, then the measured steps (the same dt is written into the deck below: our dt at load)
  const sim = new Simulation(scene, { ledger: false });
  const deck = lammpsDeck(new Simulation(scene, { ledger: false }), steps, steps);
  for (let n = 0; n < 200; n++) sim.step();
  const threaded = new Simulation(scene, { ledger: false, team });
  for (let n = 0; n < 200; n++) threaded.step();
  // Best of five, alternating with LAMMPS's runs below: the machine's speed drifts by 20-40 % (compare only
  // within one run).
  const oursOnce = (s: Simulation = sim) => {
    const t0 = performance.now();
    for (let n = 0; n < steps; n++) s.step();
    return (count * steps) / ((performance.now() - t0) / 1000);
  };
  const dir = mkdtempSync(join(tmpdir(), 'dem2d-lammps-'));
  writeFileSync(join(dir, 'data.dem2d'), deck.data);
  // the deck as exported, with LAMMPS's fixed dt at our load-time value (our engine re-estimates every 10 steps:
  // on a settled bed it does not change)
  writeFileSync(join(dir, 'in.dem2d'), deck.input);
  // LAMMPS's fastest granular style: gran/hooke/history, one global damping rate gamma_n = c_n / m_eff (exact
  // for the mean pair only; the bed is one material, so K_n, K_s and mu are the same for all pairs)
  const m = sim.materials;
  const mean = sim.discs.mass.reduce((a, b) => a + b, 0) / count;
  const beta = m.dampingRatio[0];
  const gamma = 2 * beta * Math.sqrt(m.normalStiffness[0] / (mean / 2));
  const hooke = deck.input.split('\n').filter((line) => !line.startsWith('pair_coeff') && !line.startsWith('fix wall')).map((line) =>
    line === 'pair_style granular'
      ? `pair_style gran/hooke/history ${m.normalStiffness[0]} ${m.shearStiffness[0]} ${gamma} ${gamma * Math.sqrt(m.shearStiffness[0] / m.normalStiffness[0])} ${m.friction[0]} 1\npair_coeff * *`
      : line);
  // its walls: fix wall/gran granular as exported (the 2025 build's wall/gran hooke/history is wrong in shear)
  const walls = deck.input.split('\n').filter((line) => line.startsWith('fix wall'));
  const at = hooke.findIndex((line) => line.startsWith('fix gravity'));
  hooke.splice(at, 0, ...walls);
  writeFileSync(join(dir, 'in.hooke'), hooke.join('\n'));
  const loopRate = (input: string, ranks = 1) => {
    if (ranks === 1) execFileSync(lmp, ['-in', input, '-screen', 'none', '-log', `log.${input}`], { cwd: dir, encoding: 'utf8' });
    else execFileSync(mpirun, ['-np', String(ranks), lmp, '-in', input, '-screen', 'none', '-log', `log.${input}.${ranks}`], { cwd: dir, encoding: 'utf8' });
    const loop = new RegExp(`Loop time of ([0-9.eE+-]+) on ${ranks} procs for (\\d+) steps`).exec(readFileSync(join(dir, ranks === 1 ? `log.${input}` : `log.${input}.${ranks}`), 'utf8'));
    return loop ? (count * Number(loop[2])) / Number(loop[1]) : NaN;
  };
  let ours = 0, granular = 0, history = 0, asPoured = 0, history2 = 0, ours2 = 0;
  for (let round = 0; round < ROUNDS; round++) {
    ours = Math.max(ours, oursOnce());
    asPoured = Math.max(asPoured, oursOnce(poured));
    ours2 = Math.max(ours2, oursOnce(threaded));
    granular = Math.max(granular, loopRate('in.dem2d'));
    history = Math.max(history, loopRate('in.hooke'));
    if (existsSync(mpirun)) history2 = Math.max(history2, loopRate('in.hooke', 2));
  }
  const M = (v: number) => (v / 1e6).toFixed(2) + ' M';
  console.log(`${String(count).padEnd(10)} ${String(steps).padEnd(7)} ${M(ours).padEnd(24)} ${M(granular).padEnd(17)} ${(ours / granular).toFixed(2).padEnd(18)} ${M(history).padEnd(27)} ${(ours / history).toFixed(2).padEnd(15)} ${(asPoured / history).toFixed(2).padEnd(26)} ${history2 > 0 ? M(history2).padEnd(16) : '-'.padEnd(16)} ${M(ours2).padEnd(18)} ${history2 > 0 ? (ours2 / history2).toFixed(2) : '-'}`);
}
team.close();
