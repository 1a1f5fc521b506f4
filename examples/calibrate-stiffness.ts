/**
 * A calibration loop: the normal stiffness k_n (and k_s = k_n / 2) for which a settled column of discs has a
 * mean overlap of 0.5 % of the mean radius, the rule of thumb that keeps a DEM packing stiff enough to behave as
 * rigid grains and soft enough for a long time step. The overlap of a column under its own weight is inversely
 * about proportional to k_n (each packing settles a little differently: the mean over a few seeds is calibrated,
 * and the calibration can come no closer than that mean's scatter): the first step
 * assumes overlap ~ 1 / k_n, the next ones are secant steps on log overlap against log k_n, until within 5 %.
 * `npx tsx examples/calibrate-stiffness.ts [--quick]`. Prints each trial, then the calibrated stiffness.
 */
import { contacts, discs, loadScene, run, Simulation, type SceneInput } from 'dem2d';

const quick = process.argv.includes('--quick');
const target = 0.005;

function column(kn: number, seed: number): SceneInput {
  return {
    version: 1,
    name: 'calibration column',
    gravity: [0, -9.81],
    materials: { grain: { density: 2650, normalStiffness: kn, shearStiffness: kn / 2, friction: 0.5, restitution: 0.3 } },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0.7 },
    particles: [{ kind: 'random', material: 'grain', count: quick ? 40 : 120, seed, box: [0, 0, 0.06, 0.3], radius: [0.0025, 0.0035] }],
    walls: [
      { from: [0, 0], to: [0.06, 0], material: 'grain' },
      { from: [0, 0.4], to: [0, 0], material: 'grain' },
      { from: [0.06, 0], to: [0.06, 0.4], material: 'grain' },
    ],
    timeStep: { mode: 'auto', fraction: 0.5 },
  };
}

/** The mean overlap of the disc-disc contacts over the mean radius, after settling, averaged over packings. */
function meanOverlap(kn: number): number {
  const seeds = quick ? [3, 4] : [3, 4, 5, 6];
  return seeds.reduce((sum, seed) => sum + packingOverlap(kn, seed), 0) / seeds.length;
}

/** One packing's: a random pour settles differently for each seed (and for each k_n: the pour is chaotic). */
function packingOverlap(kn: number, seed: number): number {
  const sim = new Simulation(loadScene(column(kn, seed)));
  const settled = run(sim, { until: { ratio: 1e-3 }, maxSteps: 200_000 });
  if (settled.stoppedBy === 'guard') throw new Error(settled.message);
  const d = discs(sim);
  let sum = 0, n = 0, radius = 0;
  for (const c of contacts(sim)) {
    if (c.j === null) continue;
    sum += d.radius[c.i] + d.radius[c.j] - Math.hypot(d.x[c.j] - d.x[c.i], d.y[c.j] - d.y[c.i]);
    n++;
  }
  for (let i = 0; i < d.count; i++) radius += d.radius[i];
  return sum / n / (radius / d.count);
}

console.log('trial  k_n_N_per_m  mean_overlap_over_radius');
const trials: [number, number][] = [];
let k = 1e5;
for (let trial = 1; trial <= (quick ? 4 : 8); trial++) {
  const overlap = meanOverlap(k);
  trials.push([Math.log(k), Math.log(overlap)]);
  console.log(`${String(trial).padStart(5)}  ${k.toExponential(3).padStart(11)}  ${overlap.toExponential(3)}`);
  if (Math.abs(overlap / target - 1) < 0.05) break;
  const [a, b] = trials.slice(-2);
  // the slope of log overlap against log k_n: -1 until two trials measure it (kept between -2 and -0.5)
  const slope = b && b[0] !== a[0] ? Math.min(-0.5, Math.max(-2, (b[1] - a[1]) / (b[0] - a[0]))) : -1;
  k = Math.exp(Math.log(k) + (Math.log(target) - Math.log(overlap)) / slope);
}
const [bestK, bestOverlap] = trials.reduce((best, t) => (Math.abs(t[1] - Math.log(target)) < Math.abs(best[1] - Math.log(target)) ? t : best));
console.log(`calibrated: normalStiffness ${Math.exp(bestK).toExponential(3)} N/m gives a mean overlap of ${(100 * Math.exp(bestOverlap)).toFixed(3)} % of the mean radius (target ${100 * target} %)`);
