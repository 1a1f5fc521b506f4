/**
 * `npm run export:lammps -- SCENE.json DIR [--steps N] [--every K]`: writes DIR/data.dem2d and DIR/in.dem2d, the
 * scene as a LAMMPS deck (src/io/lammps.ts), with the time step our engine chose at load. Run it with
 * `lmp -in in.dem2d` in DIR, or on N cores with `mpirun -np N lmp -in in.dem2d`. Exit code 2 for a scene that
 * does not load or cannot be expressed in LAMMPS (the message names the field).
 */
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseSceneText } from '../scenes/load.ts';
import { SceneError } from '../scenes/errors.ts';
import { Simulation } from '../engine/simulation.ts';
import { lammpsDeck, LammpsExportError } from '../io/lammps.ts';

const USAGE = 'usage: npm run export:lammps -- SCENE.json DIR [--steps N] [--every K]';
const fail = (message: string): never => { process.stderr.write(`${message}\n`); process.exit(2); };

const args = process.argv.slice(2);
const positional: string[] = [];
let steps: number | undefined, every: number | undefined;
for (let k = 0; k < args.length; k++) {
  if (args[k] === '--steps' || args[k] === '--every') {
    const v = Number(args[k + 1]);
    if (!Number.isInteger(v) || v < 1) fail(`${args[k]}: expected a whole number >= 1\n${USAGE}`);
    if (args[k] === '--steps') steps = v; else every = v;
    k++;
  } else if (args[k].startsWith('--')) fail(`unknown option ${args[k]}\n${USAGE}`);
  else positional.push(args[k]);
}
if (positional.length !== 2) fail(USAGE);
const [file, dir] = positional;
let sim: Simulation;
try {
  sim = new Simulation(parseSceneText(readFileSync(file, 'utf8')));
} catch (error) {
  if (error instanceof SceneError) fail(`${file}: invalid scene\n${error.message}`);
  throw error;
}
const run = sim.scene.run;
try {
  const deck = lammpsDeck(sim, steps ?? ('steps' in run ? run.steps : run.maxSteps), every ?? sim.scene.record.every);
  mkdirSync(dir, { recursive: true });
  writeFileSync(join(dir, 'data.dem2d'), deck.data);
  writeFileSync(join(dir, 'in.dem2d'), deck.input);
  process.stdout.write(`wrote ${join(dir, 'data.dem2d')} and ${join(dir, 'in.dem2d')}: ${sim.discs.count} discs, dt = ${deck.dt} s, ${deck.steps} steps\n` +
    `run: cd ${dir} && lmp -in in.dem2d   (on N cores: mpirun -np N lmp -in in.dem2d)\n`);
} catch (error) {
  if (error instanceof LammpsExportError) fail(`${file}: cannot be exported to LAMMPS\n${error.message}`);
  throw error;
}
