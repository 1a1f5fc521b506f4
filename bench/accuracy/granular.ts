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
  knobs: { fraction: [0.2, 0.5, 0.8, 1], stiffness: [0.3, 0.1, 0.03], mass: [10, 100], damping: [0.3, 0.5, 0.7, 0.9], ratio: [1e-5, 1e-4, 1e-3, 1e-2], upscale: [1.5, 2] },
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
const SILO = { width: 0.04, count: 300, radius: [0.0015, 0.0025] as [number, number], orifice: 0.02 };
const fills = new Map<string, SceneInput['particles']>();
/** The settled fill of a seed and a grain size (made once, at the reference's settings, and kept). */
function siloFill(seed: number, u: number): SceneInput['particles'] {
  const key = `${seed} ${u}`;
  const made = fills.get(key);
  if (made) return made;
  const W = SILO.width;
  const scene: SceneInput = {
    version: 1, name: 'silo fill', gravity: [0, -9.81],
    materials: { grain: GRAIN, steel: STEEL },
    contactModel: { ...CONTACTS, localDamping: 0.3 },
    particles: [{ kind: 'random', material: 'grain', count: Math.round(SILO.count / (u * u)), seed, box: [0, 0, W, 0.5], radius: [SILO.radius[0] * u, SILO.radius[1] * u] }],
    walls: [{ from: [0, 0], to: [W, 0], material: 'steel' }, { from: [0, 0.6], to: [0, 0], material: 'steel' }, { from: [W, 0], to: [W, 0.6], material: 'steel' }],
    neighbor: { skin: 0.0005 },
    timeStep: { mode: 'auto', fraction: 0.5 },
    record: { every: 1_000_000, particles: false, energy: false, walls: false },
  };
  const sim = new Simulation(parseScene(scene), { ledger: false });
  toEquilibrium(sim, 1e-3, 200_000);
  const d = sim.discs;
  const particles: SceneInput['particles'] = [{ kind: 'list', material: 'grain', discs: Array.from({ length: d.count }, (_, i) => ({ x: d.posX[i], y: d.posY[i], radius: d.radius[i] })) }];
  fills.set(key, particles);
  return particles;
}
function siloScene(seed: number, u: number): SceneInput {
  const W = SILO.width, D = SILO.orifice;
  return {
    version: 1, name: 'silo discharge', gravity: [0, -9.81],
    materials: { grain: GRAIN, steel: STEEL },
    contactModel: { ...CONTACTS, localDamping: 0 },
    particles: siloFill(seed, u),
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
/** Mass flow (kg/s per m of thickness) between the 15 % and the 50 % of the grains out; NaN if it clogs. */
function dischargeRate(sim: Simulation, maxTime: number): number {
  const n = sim.discs.count, first = Math.round(0.15 * n), last = Math.round(0.5 * n);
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
  knobs: { fraction: [0.2, 0.5, 0.8, 1], stiffness: [0.3, 0.1, 0.03], mass: [4, 100], damping: [0.1, 0.3, 0.7], upscale: [1.1] },
  seeds: SEEDS,
  run: (s: Setting, seed: number) => measureRun(siloScene(seed, s.upscale), s, (sim) => dischargeRate(sim, 5 * Math.sqrt(s.mass))),
};

export const GRANULAR_QUESTIONS: Question[] = [column, repose, silo];

export const NOT_COVERED: string[] = [
  'the biaxial test\'s dilatancy and critical-state angles (the study runs to 5 % strain, before the critical state; the peak angle is covered), and the loose sample',
  'the pavement\'s vertical stress under the tyres: waits for the layered elastic reference (another issue is calibrating src/lab/pavement.ts)',
  'Beverloo\'s fitted C and k (needs three orifice widths per seed): the study measures the rate at one width',
];
