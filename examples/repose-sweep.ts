/**
 * A parameter sweep (what a PFC user writes in FISH): the heap of public/scenes/heap.json poured again for each
 * friction coefficient, its angle of repose measured after the pour. `npx tsx examples/repose-sweep.ts [--quick]`.
 * Prints a table: friction, rolling friction, angle (degrees), steps, simulated time (s).
 */
import { loadSceneFile, reposeAngle, run, setParameters, Simulation } from 'dem2d';

const quick = process.argv.includes('--quick');
const file = new URL('../public/scenes/heap.json', import.meta.url).pathname;
const frictions = quick ? [0.1, 0.6] : [0.1, 0.2, 0.4, 0.6, 0.8];
const rolling = 0.3;

console.log('friction  rollingFriction  angle_deg  steps  time_s');
for (const friction of frictions) {
  const sim = new Simulation(loadSceneFile(file));
  // every material of the scene gets the friction of this run
  const materials = Object.fromEntries(Object.keys(sim.scene.materials).map((name) => [name, { friction, rollingFriction: rolling }]));
  setParameters(sim, { materials });
  const result = run(sim, { until: { steps: 40_000 } });
  if (result.stoppedBy === 'guard') throw new Error(`friction ${friction}: ${result.message}`);
  console.log(`${friction.toFixed(2).padStart(8)}  ${rolling.toFixed(2).padStart(15)}  ${reposeAngle(sim, 0.012).toFixed(1).padStart(9)}  ${result.steps}  ${result.time.toFixed(3)}`);
}
