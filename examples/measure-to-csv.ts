/**
 * A custom measurement written to CSV: the pile of public/scenes/pile.json, every 500 steps the coordination
 * number (2 contacts per free disc), the fraction of sliding contacts, the kinetic energy and the floor's load.
 * `npx tsx examples/measure-to-csv.ts [--quick] [OUT.csv]` (stdout without OUT).
 */
import { writeFileSync } from 'node:fs';
import { contacts, discs, ledger, loadSceneFile, MOTION_FREE, run, Simulation, walls } from 'dem2d';

const args = process.argv.slice(2);
const quick = args.includes('--quick');
const out = args.find((a) => !a.startsWith('--'));
const sim = new Simulation(loadSceneFile(new URL('../public/scenes/pile.json', import.meta.url).pathname), { ledger: true });
const rows = ['time_s,coordination,sliding_fraction,kinetic_J,floor_load_N'];

for (let block = 0; block < (quick ? 8 : 40); block++) {
  const result = run(sim, { until: { steps: 500 } });
  if (result.stoppedBy === 'guard') throw new Error(result.message);
  const d = discs(sim);
  let free = 0;
  for (let i = 0; i < d.count; i++) if (d.motion[i] === MOTION_FREE) free++;
  const all = contacts(sim);
  const pairs = all.filter((c) => c.j !== null);
  const sliding = all.filter((c) => c.sliding).length;
  const floor = walls(sim).find((w) => w.name === 'floor');
  rows.push([sim.time, (2 * pairs.length) / free, all.length > 0 ? sliding / all.length : 0, ledger(sim)!.kinetic, floor ? -floor.force[1] : 0].map((v) => v.toPrecision(6)).join(','));
}
const text = rows.join('\n') + '\n';
if (out) writeFileSync(out, text);
else process.stdout.write(text);
