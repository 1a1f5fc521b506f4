/**
 * The library for Node scripts (issue 18 part 3; what FISH is to PFC users and the Python module to LAMMPS
 * users): `import { loadSceneFile, Simulation, run, discs, contacts } from 'dem2d'`. A scene is read and checked
 * as the CLI and the page read it; the simulation is the engine itself; the readers give its state as typed arrays
 * (live views: copy what you keep) or plain objects; the setters change it between steps. docs/api.md has the
 * whole surface and examples/ three worked scripts.
 */
import { readFileSync } from 'node:fs';
import { decodeSceneBytes, parseScene, parseSceneText } from './scenes/load.ts';
import { discBounds, discsMiddle, wallLabels } from './scenes/wall-roles.ts';
import type { Scene, SceneInput } from './scenes/schema.ts';
import { Simulation } from './engine/simulation.ts';
import { SimulationError } from './engine/errors.ts';
import { BOND_CONTACT } from './engine/bonds.ts';
import { measureCircles, type Measurement } from './engine/measure.ts';
import type { EnergyLedger } from './engine/ledger.ts';
import type { ParameterChange } from './engine/parameters.ts';
import type { Sample, SampleRequest } from './engine/sample.ts';
import { sceneOfState } from './io/save-scene.ts';

export { Simulation, type SimulationOptions } from './engine/simulation.ts';
export { SimulationError } from './engine/errors.ts';
export { SceneError, type SceneIssue } from './scenes/errors.ts';
export type { Bond, Material, ParticleGroup, Scene, SceneInput, Wall } from './scenes/schema.ts';
export type { EnergyLedger, Measurement, ParameterChange, Sample };
export { MOTION_FIXED, MOTION_FREE, MOTION_PRESCRIBED, MOTION_REMOVED } from './scenes/motion.ts';
export { reposeAngle } from './lab/repose.ts';

/** A scene from its JSON text, its file's bytes or a parsed object, checked (a SceneError names each bad field). */
export function loadScene(source: string | Uint8Array | SceneInput): Scene {
  if (typeof source === 'string') return parseSceneText(source);
  if (source instanceof Uint8Array) return parseSceneText(decodeSceneBytes(source));
  return parseScene(source);
}

/** A scene file (UTF-8 JSON) read as the CLI reads it. */
export function loadSceneFile(path: string): Scene {
  return loadScene(new Uint8Array(readFileSync(path)));
}

/** When `run` stops: the first of these reached. `time` is the simulation's time (s), `ratio` the unbalanced ratio. */
export interface RunUntil {
  steps?: number;
  time?: number;
  ratio?: number;
}

export interface RunOptions {
  until: RunUntil;
  /** A cap on the steps whatever `until` says (default 10^7): a condition never met does not run forever. */
  maxSteps?: number;
  /** Call `onSample` every this many steps (default 1 when onSample is given). */
  every?: number;
  /** What a sample holds (default: the scene's record settings). */
  record?: Partial<SampleRequest>;
  onSample?: (sample: Sample, simulation: Simulation) => void;
}

export interface RunResult {
  /** Steps done by this call. */
  steps: number;
  /** The simulation's time when it stopped (s). */
  time: number;
  stoppedBy: 'steps' | 'time' | 'ratio' | 'maxSteps' | 'guard';
  /** The guard's message when a guard stopped it. */
  message?: string;
}

/** Steps the simulation until a condition of `until` holds; a guard's stop is returned, not thrown. */
export function run(simulation: Simulation, options: RunOptions): RunResult {
  const { steps, time, ratio } = options.until;
  if (steps === undefined && time === undefined && ratio === undefined) throw new RangeError('run: until needs steps, time or ratio');
  for (const [name, v] of Object.entries({ steps, time, ratio, maxSteps: options.maxSteps, every: options.every })) {
    if (v !== undefined && !(Number.isFinite(v) && v >= 0)) throw new RangeError(`run: ${name} must be a finite number >= 0, not ${v}`);
  }
  const cap = Math.min(options.maxSteps ?? 1e7, steps ?? Infinity);
  const every = Math.max(1, Math.floor(options.every ?? 1));
  const scene = simulation.scene.record;
  const request: SampleRequest | null = options.onSample
    ? { particles: options.record?.particles ?? scene.particles, energy: options.record?.energy ?? scene.energy, walls: options.record?.walls ?? scene.walls }
    : null;
  let n = 0;
  try {
    while (n < cap) {
      if (time !== undefined && simulation.time >= time) return { steps: n, time: simulation.time, stoppedBy: 'time' };
      const sample = simulation.step(request, request !== null && n % every === 0, ratio ?? 0);
      n++;
      if (sample) options.onSample!(sample, simulation);
      if (ratio !== undefined && simulation.ratio !== null && simulation.ratio < ratio) return { steps: n, time: simulation.time, stoppedBy: 'ratio' };
    }
  } catch (error) {
    if (!(error instanceof SimulationError)) throw error;
    return { steps: n, time: simulation.time, stoppedBy: 'guard', message: error.message };
  }
  if (time !== undefined && simulation.time >= time) return { steps: n, time: simulation.time, stoppedBy: 'time' };
  return { steps: n, time: simulation.time, stoppedBy: n === steps ? 'steps' : 'maxSteps' };
}

/** The discs' state as the engine holds it (float64, SI units; velocities at t - dt/2 between steps). Live views. */
export function discs(simulation: Simulation) {
  const d = simulation.discs;
  return {
    count: d.count,
    x: d.posX, y: d.posY, angle: d.angle, vx: d.velX, vy: d.velY, spin: d.angVel,
    radius: d.radius, mass: d.mass, inertia: d.inertia,
    /** The force and moment of the last step (N, N m). */
    fx: d.forceX, fy: d.forceY, torque: d.torque,
    /** MOTION_FREE, MOTION_FIXED, MOTION_PRESCRIBED or MOTION_REMOVED per disc. */
    motion: d.motion,
    /** Index into `materials`. */
    material: d.material,
    /** The material names, in the order `material` indexes. */
    materials: Object.keys(simulation.scene.materials),
  };
}

export interface ContactRecord {
  /** The disc, and its partner: a disc id, or null for a wall (then `wall` is its index). */
  i: number;
  j: number | null;
  wall: number | null;
  /** Normal force (N; compression positive) and shear force (N) of the last step. */
  normalForce: number;
  shearForce: number;
  sliding: boolean;
}

/** The contacts carrying force at the last step (disc-disc, then disc-wall), in the engine's order. */
export function contacts(simulation: Simulation): ContactRecord[] {
  const out: ContactRecord[] = [];
  const { discPairs, wallPairs } = simulation.neighbors;
  const count = simulation.discs.count;
  for (const [list, wall] of [[discPairs, false], [wallPairs, true]] as const) {
    for (let i = 0; i < count; i++) {
      for (let k = list.rowStart[i]; k < list.rowStart[i + 1]; k++) {
        if (!list.active[k]) continue;
        const partner = list.partner[k];
        out.push({ i, j: wall ? null : partner, wall: wall ? partner : null, normalForce: list.normalForce[k], shearForce: list.shearForce[k], sliding: list.sliding[k] === 1 });
      }
    }
  }
  return out;
}

export interface WallRecord {
  index: number;
  /** The scene file's name, else its role from where it is (floor, left, right, lid, ...). */
  name: string;
  from: [number, number];
  to: [number, number];
  velocity: [number, number];
  spin: number;
  /** The discs' force on it at the last step (N). */
  force: [number, number];
}

export function walls(simulation: Simulation): WallRecord[] {
  const w = simulation.walls;
  const scene = simulation.scene;
  const [cx, cy] = discsMiddle(discBounds(simulation.discs));
  const labels = wallLabels(scene.walls, cx, cy);
  return Array.from({ length: w.count }, (_, k) => ({
    index: k,
    name: labels[k].name ?? (labels[k].ordinal > 0 ? `${labels[k].role} ${labels[k].ordinal}` : labels[k].role),
    from: [w.startX[k], w.startY[k]],
    to: [w.endX[k], w.endY[k]],
    velocity: [w.velX[k], w.velY[k]],
    spin: w.spin[k],
    force: [w.forceX[k], w.forceY[k]],
  }));
}

export interface BondRecord {
  i: number;
  j: number;
  kind: 'contact' | 'parallel';
  intact: boolean;
}

export function bonds(simulation: Simulation): BondRecord[] {
  const b = simulation.bonds;
  if (b === null) return [];
  return Array.from({ length: b.count }, (_, k) => ({ i: b.first[k], j: b.second[k], kind: b.kind[k] === BOND_CONTACT ? 'contact' : 'parallel', intact: b.intact[k] === 1 }));
}

/** The scene's measurement circles now: porosity, coordination, sliding fraction, mean stress (Love). */
export function measurements(simulation: Simulation): Measurement[] {
  return measureCircles(simulation);
}

/** The energy ledger of the last step, or null (the ledger off: `new Simulation(scene, { ledger: true })`). */
export function ledger(simulation: Simulation): EnergyLedger | null {
  return simulation.energy;
}

/** Live parameters (materials, gravity, local damping, the time-step fraction); a bad value throws a SceneError. */
export function setParameters(simulation: Simulation, change: ParameterChange): void {
  simulation.setParameters(change);
}

/** Wall `wall` (its index or its name, as `walls()` gives it) moves from now on at `velocity` (m/s) and `spin` (rad/s). */
export function setWallVelocity(simulation: Simulation, wall: number | string, velocity: [number, number], spin = 0): void {
  const k = typeof wall === 'number' ? wall : walls(simulation).findIndex((w) => w.name === wall);
  if (k < 0) throw new RangeError(`no wall named "${wall}" (the walls are ${walls(simulation).map((w) => `"${w.name}"`).join(', ')})`);
  simulation.walls.setMotion(k, simulation.time, velocity, spin);
}

/** Disc `disc`'s applied load from now on (N). */
export function setLoad(simulation: Simulation, disc: number, force: [number, number]): void {
  simulation.discs.setLoad(disc, force[0], force[1]);
}

/** The state as a scene file (discs where they are now, with their velocities): save it, load it again. */
export function saveScene(simulation: Simulation): SceneInput {
  return sceneOfState(simulation);
}
