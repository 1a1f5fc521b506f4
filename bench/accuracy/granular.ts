/**
 * The granular questions: the load a settled column puts on its floor (Janssen), the angle of repose of a heap,
 * the discharge rate of a silo (Beverloo). Each is one draw from a random packing, so each is run over 5 seeds at
 * the reference. The specimens are smaller than the presets (said per question) to keep the study near a quarter
 * of an hour on one core.
 */
import type { SceneInput } from '../../src/scenes/schema.ts';
import { parseScene } from '../../src/scenes/load.ts';
import { Simulation } from '../../src/engine/simulation.ts';
import { MOTION_FREE } from '../../src/scenes/motion.ts';
import { reposeAngle } from '../../src/lab/repose.ts';
import { sceneOfState } from '../../src/io/save-scene.ts';
import { DEFAULT, measureRun, toEquilibrium, type Answer, type Question, type Setting } from './study.ts';

const SEEDS = [1, 2, 3, 4, 5];
/** The reference and the sweeps of the questions that settle to equilibrium (the column, the heap). */
const SETTLING = {
  reference: { ...DEFAULT, fraction: 0.1, damping: 0.1, ratio: 1e-6 },
  knobs: { fraction: [0.2, 0.5, 1], stiffness: [0.3, 0.1, 0.03], mass: [10, 100], damping: [0.3, 0.7], ratio: [1e-4, 1e-2], upscale: [1.5, 2] },
  seeds: SEEDS,
};
const GRAIN = { density: 2650, normalStiffness: 2e6, shearStiffness: 1e6, friction: 0.5, restitution: 0.3 };
const STEEL = { ...GRAIN, density: 7800 };
const CONTACTS = { normal: 'linear', tangential: 'coulomb', damping: 'viscous' } as const;

/** The true weight of the free discs (N): the model's mass times the model's gravity (mass scaling cancels). */
function weight(sim: Simulation): number {
  let w = 0;
  for (let i = 0; i < sim.discs.count; i++) if (sim.discs.motion[i] === MOTION_FREE) w += sim.discs.mass[i];
  return w * Math.hypot(sim.gravityX, sim.gravityY);
}

// ---------------------------------------------------------------- the settled column (Janssen)
const COLUMN = { width: 0.04, count: 240, radius: [0.002, 0.003] as [number, number] };
function columnScene(seed: number, u: number): SceneInput {
  const W = COLUMN.width;
  return {
    version: 1, name: 'settled column', gravity: [0, -9.81],
    materials: { grain: GRAIN, steel: STEEL },
    contactModel: { ...CONTACTS, localDamping: 0 },
    particles: [{ kind: 'random', material: 'grain', count: Math.round(COLUMN.count / (u * u)), seed, box: [0, 0, W, 0.3], radius: [COLUMN.radius[0] * u, COLUMN.radius[1] * u] }],
    walls: [
      { from: [0, 0], to: [W, 0], material: 'steel' },
      { from: [0, 0.6], to: [0, 0], material: 'steel' },
      { from: [W, 0], to: [W, 0.6], material: 'steel' },
    ],
    neighbor: { skin: 0.0005 * u },
    run: { untilEquilibrium: true, ratio: 1e-5, maxSteps: 2_000_000 },
  };
}
/**
 * A column is only in Janssen's state when its grains have slid down along the walls: a fill that lands as a
 * block rebounds and wedges itself with the wall friction pointing down (the floor then carries up to 1.6 times the
 * weight). So the run is Janssen's protocol in three stages: deposit to equilibrium, lower the floor by 1 mm
 * (a fifth of a grain) at 10 mm/s so that the wall friction is mobilised upward everywhere, hold it and come to
 * equilibrium again. (Lowered by 0.1 mm the seeds' floor shares still spread from 0.64 to 0.97; by 1 mm, 0.39 to
 * 0.56, around Janssen's (1 - exp(-x)) / x = 0.46 for x = 2 mu_w K H / D = 1.85 with K = 0.5, H / D = 3.7.)
 */
function janssenFloorShare(s: Setting, seed: number): Answer {
  const stages: Answer[] = [];
  let sim: Simulation | null = null;
  const stage = (scene: SceneInput, advance: (sim: Simulation) => void) => {
    stages.push(measureRun(scene, s, (next) => { advance(next); sim = next; return -next.walls.forceY[0] / weight(next); }));
    return stages.at(-1)!.failed === null;
  };
  const lowered = (state: Simulation, vy: number): SceneInput => {
    const scene = sceneOfState(state);
    return { ...scene, walls: scene.walls!.map((w, k) => (k === 0 ? { ...w, velocity: [0, vy] as [number, number] } : w)) };
  };
  const ok = stage(columnScene(seed, s.upscale), (x) => toEquilibrium(x, s.ratio, 2_000_000))
    && stage(lowered(sim!, -0.01), (x) => { while (x.time < 0.1) x.step(); })
    && stage(lowered(sim!, 0), (x) => toEquilibrium(x, s.ratio, 2_000_000));
  const last = stages.at(-1)!;
  const sum = (f: (a: Answer) => number) => stages.reduce((t, a) => t + f(a), 0);
  return { ...last, value: ok ? last.value : NaN, steps: sum((a) => a.steps), simulated: sum((a) => a.simulated), wall: sum((a) => a.wall) };
}

const column: Question = {
  id: 'settled-column',
  title: 'wall load of a settled column (Janssen)',
  what: `${COLUMN.count} grains (d = 4-6 mm, mu = 0.5 on grains and walls) rain into a bin ${COLUMN.width * 100} cm wide and settle; the floor is lowered by 1 mm (Janssen's state: the wall friction mobilised upward) and the column comes to rest again: the fraction of its weight the floor carries (the side walls carry the rest by friction)`,
  unit: '(of the weight)',
  presets: ['pile.json'],
  smaller: 'pile.json pours 600 grains into a 20 cm box; this column is 8 grains wide, about 4 widths high, where Janssen\'s saturation shows',
  ...SETTLING,
  run: janssenFloorShare,
};

// ---------------------------------------------------------------- the angle of repose
const HEAP = { count: 150, radius: [0.004, 0.006] as [number, number], box: [0.25, 0.01, 0.35, 0.45] as [number, number, number, number] };
function heapScene(seed: number, u: number): SceneInput {
  const sand = { ...GRAIN, normalStiffness: 1e6, shearStiffness: 5e5, friction: 0.6, restitution: 0.2, rollingFriction: 0.3 };
  return {
    version: 1, name: 'heap', gravity: [0, -9.81],
    materials: { sand, steel: { ...sand, density: 7800, normalStiffness: 1e7, shearStiffness: 5e6 } },
    contactModel: { ...CONTACTS, localDamping: 0, rolling: 'linear' },
    particles: [{ kind: 'random', material: 'sand', count: Math.round(HEAP.count / (u * u)), seed, box: HEAP.box, radius: [HEAP.radius[0] * u, HEAP.radius[1] * u] }],
    walls: [{ from: [-0.1, 0], to: [0.7, 0], material: 'steel' }],
    neighbor: { skin: 0.001 * u },
    guards: { domain: [-0.2, -0.1, 0.8, 1.0], outside: 'remove' },
    run: { untilEquilibrium: true, ratio: 1e-5, maxSteps: 1_000_000 },
  };
}
const repose: Question = {
  id: 'angle-of-repose',
  title: 'angle of repose of a heap',
  what: `${HEAP.count} grains (d = 8-12 mm, mu = 0.6, rolling friction 0.3) dropped as a column on a floor spread into a heap and come to rest: the angle of its flanks`,
  unit: 'degrees',
  presets: ['heap.json'],
  smaller: 'heap.json drops 300 grains; this heap has 150',
  ...SETTLING,
  run: (s, seed) => measureRun(heapScene(seed, s.upscale), s, (sim) => {
    toEquilibrium(sim, s.ratio, 1_000_000);
    return reposeAngle(sim, 0.012 * s.upscale);
  }),
};

// ---------------------------------------------------------------- the silo's discharge (Beverloo)
/** A bin: its width (m), its grains (count before upscaling), their radii (m). */
interface Bin { width: number; count: number; radius: [number, number] }
const SILO = { width: 0.04, count: 300, radius: [0.0015, 0.0025] as [number, number], orifice: 0.02 };
const fills = new Map<string, Simulation>();
/** The settled fill of a bin, a seed and a grain size (made once, at the reference's settings, and kept). */
function siloFill(bin: Bin, seed: number, u: number): Simulation {
  const key = `${bin.width} ${bin.count} ${seed} ${u}`;
  const made = fills.get(key);
  if (made) return made;
  const W = bin.width;
  const scene: SceneInput = {
    version: 1, name: 'silo fill', gravity: [0, -9.81],
    materials: { grain: GRAIN, steel: STEEL },
    contactModel: { ...CONTACTS, localDamping: 0.3 },
    particles: [{ kind: 'random', material: 'grain', count: Math.round(bin.count / (u * u)), seed, box: [0, 0, W, 0.5], radius: [bin.radius[0] * u, bin.radius[1] * u] }],
    walls: [{ from: [0, 0], to: [W, 0], material: 'steel' }, { from: [0, 0.6], to: [0, 0], material: 'steel' }, { from: [W, 0], to: [W, 0.6], material: 'steel' }],
    neighbor: { skin: 0.0005 },
    timeStep: { mode: 'auto', fraction: 0.5 },
    record: { every: 1_000_000, particles: false, energy: false, walls: false },
  };
  const sim = new Simulation(parseScene(scene), { ledger: false });
  toEquilibrium(sim, 1e-3, 200_000);
  fills.set(key, sim);
  return sim;
}
function siloScene(bin: Bin, orifice: number, seed: number, u: number): SceneInput {
  const W = bin.width, D = orifice;
  const d = siloFill(bin, seed, u).discs;
  return {
    version: 1, name: 'silo discharge', gravity: [0, -9.81],
    materials: { grain: GRAIN, steel: STEEL },
    contactModel: { ...CONTACTS, localDamping: 0 },
    particles: [{ kind: 'list', material: 'grain', discs: Array.from({ length: d.count }, (_, i) => ({ x: d.posX[i], y: d.posY[i], radius: d.radius[i] })) }],
    walls: [
      { from: [0, 0], to: [(W - D) / 2, 0], material: 'steel' },
      { from: [(W + D) / 2, 0], to: [W, 0], material: 'steel' },
      { from: [0, 0.6], to: [0, 0], material: 'steel' },
      { from: [W, 0], to: [W, 0.6], material: 'steel' },
    ],
    neighbor: { skin: 0.0005 },
    guards: { domain: [-0.1, -0.05, W + 0.1, 1], outside: 'remove', initialOverlap: 'settled' },
  };
}
/** Mass flow (kg/s per m of thickness) between the fractions `window` of the grains out; NaN if it clogs. */
function dischargeRate(sim: Simulation, maxTime: number, window: [number, number] = [0.15, 0.5]): number {
  const n = sim.discs.count, first = Math.round(window[0] * n), last = Math.round(window[1] * n);
  while (sim.removed.length < last && sim.time < maxTime) sim.step();
  if (sim.removed.length < last) return NaN;
  const out = sim.removed;
  let mass = 0;
  for (let k = first; k < last; k++) mass += sim.discs.mass[out[k].id];
  // the true mass (mass scaling multiplies the model's) over the model's time
  return mass / sim.scaling.mass / (out[last - 1].time - out[first - 1].time);
}
const silo: Question = {
  id: 'silo-discharge',
  title: 'discharge rate of a silo (Beverloo)',
  what: `${SILO.count} grains (d = 3-5 mm) settled in a bin ${SILO.width * 100} cm wide flow out of a ${SILO.orifice * 100} cm orifice (5 mean diameters): the mass flow between 15 % and 50 % of the grains out`,
  unit: 'kg/s per m',
  presets: ['silo.json'],
  smaller: 'silo.json holds 800 grains in 6 cm; this one 300 in 4 cm; each seed\'s fill is settled once (local damping 0.3, ratio 1e-3) and every knob applies to the discharge',
  reference: { ...DEFAULT, fraction: 0.1 },
  knobs: { fraction: [0.2, 0.5, 1], stiffness: [0.3, 0.1, 0.03], mass: [4], damping: [0.1, 0.3], upscale: [1.1] },
  seeds: SEEDS,
  run: (s: Setting, seed: number) => measureRun(siloScene(SILO, SILO.orifice, seed, s.upscale), s, (sim) => dischargeRate(sim, 5 * Math.sqrt(s.mass))),
};

export const GRANULAR_QUESTIONS: Question[] = [column, repose, silo];

// ---------------------------------------------------------------- Beverloo's law: C and k fitted over orifice widths
/**
 * A wider bin for the fit (Mankoc et al. 2007 after Nedderman: the rate is free of the bin's width when it is more
 * than 2.5 D and D + 30 d; this bin meets the first for every width, not the second, so its C and k include the
 * walls' share), filled 1.2 widths high (Janssen's saturation), emptied through orifices of 5 to 8 mean diameters
 * (narrower ones clog in 2D); the rate between 10 % and 35 % of the grains out.
 */
export const BEVERLOO = { width: 0.08, count: 600, radius: SILO.radius, diameters: [5, 6, 7, 8], window: [0.1, 0.35] as [number, number] };
const MEAN_D = SILO.radius[0] + SILO.radius[1];

/** A fit of W^(2/3) = a (D - k d) over the runs' (D, W): Beverloo's C = a^(3/2) / (rho_b sqrt g) and k, their
 *  standard errors from the least squares (the residual's scatter, propagated to first order), and C at a given k. */
export interface BeverlooFit { C: number; sC: number; k: number; sk: number; residual: number }
export function fitBeverloo(points: { D: number; rate: number }[], rhoB: number, g: number): BeverlooFit {
  const n = points.length;
  const xs = points.map((p) => p.D), ys = points.map((p) => p.rate ** (2 / 3));
  const mx = xs.reduce((a, b) => a + b) / n, my = ys.reduce((a, b) => a + b) / n;
  const sxx = xs.reduce((t, x) => t + (x - mx) ** 2, 0);
  const a = xs.reduce((t, x, i) => t + (x - mx) * (ys[i] - my), 0) / sxx, b = my - a * mx;
  const s2 = ys.reduce((t, y, i) => t + (y - a * xs[i] - b) ** 2, 0) / (n - 2);
  const va = s2 / sxx, vb = s2 * (1 / n + (mx * mx) / sxx), cab = (-mx * s2) / sxx;
  const C = a ** 1.5 / (rhoB * Math.sqrt(g)), k = -b / (a * MEAN_D);
  // k = -b / (a d): dk/da = b / (a^2 d), dk/db = -1 / (a d)
  const ka = b / (a * a * MEAN_D), kb = -1 / (a * MEAN_D);
  return { C, sC: 1.5 * C * Math.sqrt(va) / a, k, sk: Math.sqrt(ka * ka * va + kb * kb * vb + 2 * ka * kb * cab), residual: Math.sqrt(s2) / my };
}
/** C with k held (one parameter: a = sum y x' / sum x'^2, x' = D - k d), and its standard error. */
export function fitBeverlooAtK(points: { D: number; rate: number }[], k: number, rhoB: number, g: number): { C: number; sC: number } {
  const xs = points.map((p) => p.D - k * MEAN_D), ys = points.map((p) => p.rate ** (2 / 3));
  const sxx = xs.reduce((t, x) => t + x * x, 0);
  const a = xs.reduce((t, x, i) => t + x * ys[i], 0) / sxx;
  const s2 = ys.reduce((t, y, i) => t + (y - a * xs[i]) ** 2, 0) / (points.length - 1);
  const C = a ** 1.5 / (rhoB * Math.sqrt(g));
  return { C, sC: 1.5 * C * Math.sqrt(s2 / sxx) / a };
}

/** The bulk density of a seed's settled fill (kg/m^3): the discs' mass in the band 1-7 cm above the floor over the band's volume. */
function bulkDensity(seed: number): number {
  const sim = siloFill(BEVERLOO, seed, 1), d = sim.discs;
  let mass = 0;
  for (let i = 0; i < d.count; i++) if (d.posY[i] >= 0.01 && d.posY[i] < 0.07) mass += d.mass[i];
  return mass / (BEVERLOO.width * 0.06 * sim.scene.thickness);
}

export interface BeverlooRun { setting: Setting; points: { D: number; seed: number; rate: number }[]; failed: number; particleSteps: number; wall: number }
/** The discharges of every orifice width and seed at one setting (the rate question's knobs apply to them). */
export function beverlooRuns(s: Setting, seeds: number[], log: (line: string) => void): BeverlooRun {
  const points: BeverlooRun['points'] = [];
  let failed = 0, particleSteps = 0, wall = 0;
  for (const n of BEVERLOO.diameters) for (const seed of seeds) {
    const D = n * MEAN_D;
    const a = measureRun(siloScene(BEVERLOO, D, seed, 1), s, (sim) => dischargeRate(sim, 5 * Math.sqrt(s.mass), BEVERLOO.window));
    particleSteps += a.discs * a.steps; wall += a.wall;
    if (a.failed || !Number.isFinite(a.value)) failed++; else points.push({ D, seed, rate: a.value });
    log(`  Beverloo D = ${n} d, seed ${seed}: ${a.failed ?? a.value} (${a.steps} steps, ${a.wall.toFixed(1)} s)`);
  }
  const runs = BEVERLOO.diameters.length * seeds.length;
  return { setting: s, points, failed, particleSteps: particleSteps / runs, wall: wall / runs };
}
export const beverlooBulkDensity = (seeds: number[]) => seeds.reduce((t, s) => t + bulkDensity(s), 0) / seeds.length;
export const SILO_QUESTION = silo;

/** Questions of the issue the study does not answer yet (none). */
export const NOT_COVERED: string[] = [];
