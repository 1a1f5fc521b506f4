/**
 * Repeated loading (issue 15, part 5; the seed: "the deterioration of pavements as a function of the size, speed and
 * number of load repetitions, e.g. rutting"): a scene's applied loads (its discs' `load`, the pavement's tyres) put
 * on and taken off N times, each pass of the tyre a pulse of `loadTime` followed by a rest of `restTime`, and the
 * surface's settlement measured at the end of each pulse (under load) and of each rest (the permanent part).
 *
 * Two ways to run the same protocol, and a test holds them to the same bits (tests/validation/repeated-load.test.ts):
 * - `cycledScene`: the scene as a staged run (scene `stages`, docs/model-decisions.md "Staged runs"): stage 2k sets
 *   the loads ("pass k + 1"), stage 2k + 1 sets them to zero ("rest k + 1"), each ending after its time. The page's
 *   classroom preset (a few passes; at most 50, the stages' limit of 100) and any CLI run.
 * - `runCycles`: the same changes made through the engine's own setter between steps (what a stage's `loads` does),
 *   with the same end test, for the bench's hundreds of passes (bench/pavement-cycles.ts).
 * The ledger (docs/model-decisions.md "Energy ledger") books each load's work step by step, so it closes over the
 * cycles as over any run; its residual is reported at each rest's end.
 */
import type { SceneInput, StageInput } from '../scenes/schema.ts';
import type { Simulation } from '../engine/simulation.ts';
import { sceneOfState } from '../io/save-scene.ts';
import { settle } from './settle.ts';
import { loadStrip } from './pavement.ts';

/** A pass of the load: on for `loadTime` (s), off for `restTime` (s); `cycles` passes. */
export interface CycleSpec { cycles: number; loadTime: number; restTime: number }

/** The classroom preset's passes (public/scenes/pavement-cycles.json: about 40,000 steps, a minute in the page) and the
 * bench's (bench/pavement-cycles.ts). A pulse of 7 ms is the tyres' 0.22 m footprint passing at about 110 km/h; the
 * 10 ms rest lets the road's vibration die down (its kinetic energy falls from tens of J to below 1 J/m). */
export const CLASSROOM_CYCLES: CycleSpec = { cycles: 4, loadTime: 0.007, restTime: 0.01 };
export const BENCH_CYCLES: CycleSpec = { cycles: 200, loadTime: 0.007, restTime: 0.01 };

/** A disc's applied load (N). */
export interface AppliedLoad { disc: number; force: [number, number] }

/** The loads a scene's discs carry (list groups only: where a scene file gives `load`), in disc order. */
export function sceneLoads(scene: SceneInput): AppliedLoad[] {
  const out: AppliedLoad[] = [];
  let id = 0;
  for (const group of scene.particles) {
    if (group.kind !== 'list') throw new Error('repeated loading needs a scene of listed discs (a saved state)');
    for (const disc of group.discs) {
      if (disc.load !== undefined && (disc.load[0] !== 0 || disc.load[1] !== 0)) out.push({ disc: id, force: [disc.load[0], disc.load[1]] });
      id++;
    }
  }
  if (out.length === 0) throw new Error('the scene carries no load to repeat');
  return out;
}

/** The stage names of pass k (from 1): the page and the trace show them. */
export const passName = (k: number) => `pass ${k}`;
export const restName = (k: number) => `rest ${k}`;

/**
 * The scene as a staged run of `spec.cycles` passes: its discs' loads taken off at t = 0 and applied by the stages
 * (2 stages a pass; at most 50 passes). `record.every` is kept; the run's `run` goes (stages end it).
 */
export function cycledScene(scene: SceneInput, spec: CycleSpec): SceneInput {
  if (!(spec.cycles >= 1 && spec.cycles <= 50 && Number.isInteger(spec.cycles))) throw new Error(`cycles: ${spec.cycles} is not a whole number from 1 to 50 (two stages a pass, at most 100 stages)`);
  const loads = sceneLoads(scene);
  const off = loads.map((l) => ({ disc: l.disc, force: [0, 0] as [number, number] }));
  const stages: StageInput[] = [];
  for (let k = 1; k <= spec.cycles; k++) {
    stages.push({ name: passName(k), loads, until: { time: spec.loadTime } });
    stages.push({ name: restName(k), loads: off, until: { time: spec.restTime } });
  }
  const { run: _run, ...rest } = withoutLoads(scene);
  return { ...rest, stages };
}

/** The scene with its discs' loads taken off (the road at rest, before the first pass). */
export function withoutLoads(scene: SceneInput): SceneInput {
  return { ...scene, particles: scene.particles.map((g) => (g.kind === 'list' ? { ...g, discs: g.discs.map(({ load: _load, ...d }) => d) } : g)) };
}

/** One pass's measurements: the loaded discs' mean vertical displacement since the start (m, up positive) at the end
 * of the pulse and of the rest; the ledger at the rest's end (J per metre of thickness). */
export interface CycleRecord {
  cycle: number;
  loaded: number;
  permanent: number;
  /** Work of the loads (and walls) on the discs since the start. */
  boundaryWork: number;
  /** Dashpots (the Burgers elements' included), slip, local damping and broken bonds since the start. */
  dissipated: number;
  residual: number;
  steps: number;
  time: number;
}

/** The mean vertical displacement (m) of the given discs from their heights `y0`. */
export function meanSettlement(sim: Simulation, discs: readonly number[], y0: readonly number[]): number {
  let s = 0;
  for (let k = 0; k < discs.length; k++) s += sim.discs.posY[discs[k]] - y0[k];
  return s / discs.length;
}

/**
 * Runs `spec.cycles` passes of `loads` on a simulation whose scene carries none of them yet (a `cycledScene` without
 * its stages, or any scene: the loads are set, not added), exactly as the staged scene does: the loads set between
 * steps, each phase ending after the step at which its own time reaches its length (the stages' `until.time` test).
 * The ledger must be on (the scene's `record.energy`). `onCycle` sees each pass as it ends.
 */
export function runCycles(sim: Simulation, loads: readonly AppliedLoad[], spec: CycleSpec, onCycle: (r: CycleRecord) => void = () => {}): CycleRecord[] {
  if (!sim.ledgerOn) throw new Error('repeated loading reports the ledger: the scene must record energy');
  const discs = loads.map((l) => l.disc), y0 = discs.map((i) => sim.discs.posY[i]);
  const phase = (on: boolean, length: number) => {
    for (const l of loads) sim.discs.setLoad(l.disc, on ? l.force[0] : 0, on ? l.force[1] : 0);
    const start = sim.time;
    do sim.step(); while (sim.time - start < length);
  };
  const out: CycleRecord[] = [];
  for (let cycle = 1; cycle <= spec.cycles; cycle++) {
    phase(true, spec.loadTime);
    const loaded = meanSettlement(sim, discs, y0);
    phase(false, spec.restTime);
    const e = sim.energy!;
    const record: CycleRecord = {
      cycle, loaded, permanent: meanSettlement(sim, discs, y0), boundaryWork: e.boundaryWork,
      dissipated: e.dashpot + e.slip + e.localDamping + e.bondBreak, residual: e.residual, steps: sim.stepIndex, time: sim.time,
    };
    out.push(record);
    onCycle(record);
  }
  return out;
}

/**
 * The tests' bed (tests/fixtures/built/repeated-load-bed.json, built by npm run scenes; tests/validation/
 * repeated-load.test.ts): 300 discs of 4-6 mm poured into a 0.2 m box (a fall without local damping, then local
 * damping 0.7 to equilibrium at a ratio of 1e-5), with a strip load of `pressure` (Pa) over the middle 6 cm of its
 * surface (src/lab/pavement.ts loadStrip, as the road's tyres): a pavement's tyre on a
 * granular layer in miniature, seconds a pass instead of the road's minutes.
 */
export function repeatedLoadBed(pressure = 5e3): SceneInput {
  const width = 0.2, strip = 0.06;
  const scene: SceneInput = {
    version: 1, name: 'repeated-load bed', gravity: [0, -9.81],
    materials: { grain: { density: 2600, normalStiffness: 2e8, shearStiffness: 1e8, friction: 0.5, restitution: 0.5 } },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0.7 },
    particles: [{ kind: 'random', material: 'grain', count: 300, seed: 15, box: [0, 0, width, 0.28], radius: [0.004, 0.006] }],
    walls: [{ from: [0, 0], to: [width, 0], material: 'grain' }, { from: [0, 0.4], to: [0, 0], material: 'grain' }, { from: [width, 0], to: [width, 0.4], material: 'grain' }],
    neighbor: { skin: 0.0005 },
    timeStep: { mode: 'auto', fraction: 0.5, every: 20 },
    stages: [
      { name: 'pour', localDamping: 0, until: { steps: 30_000 } },
      { name: 'settle', localDamping: 0.7, until: { ratio: 1e-5 }, maxSteps: 200_000 },
    ],
  };
  const saved = sceneOfState(settle(scene, 'the bed'));
  const group = saved.particles[0];
  if (group.kind !== 'list') throw new Error('the saved state is a list');
  for (const d of group.discs) { d.x = Math.round(d.x * 1e9) / 1e9; d.y = Math.round(d.y * 1e9) / 1e9; d.vx = 0; d.vy = 0; d.spin = 0; d.angle = 0; }
  loadStrip(group.discs, width / 2 - strip / 2, width / 2 + strip / 2, pressure);
  const { stages: _stages, ...rest } = saved;
  return { ...rest, run: { steps: 1 }, record: { every: 1_000_000, particles: false, energy: true, walls: false } };
}

/** The page's classroom preset (public/scenes/pavement-cycles.json): the page's road under CLASSROOM_CYCLES passes of
 * its twin tyre, as stages; the "cycles" plot shows the loaded grains' settlement at each stage's end. */
export function pavementCyclesScene(road: SceneInput, spec: CycleSpec = CLASSROOM_CYCLES): SceneInput {
  const scene = cycledScene(road, spec);
  return {
    ...scene,
    name: 'a road under repeated passes of a tyre',
    description:
      `The page's road (bonded asphalt over a granular base) under ${spec.cycles} passes of its twin tyre: each pass puts the tyres' ` +
      `0.8 MPa on the surface grains for ${spec.loadTime * 1e3} ms (a tyre passing at about 110 km/h), then takes it off for ` +
      `${spec.restTime * 1e3} ms. The plot shows where the loaded grains stand at the end of each pass and of each rest: ` +
      'what the road keeps after the tyre has gone is the permanent deformation, the start of a rut.',
    view: { eventDuration: spec.cycles * (spec.loadTime + spec.restTime), plots: ['cycles', 'energy', 'profiles'] },
    record: { every: 1000, particles: false, energy: true, walls: true },
  };
}
