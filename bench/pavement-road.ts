/**
 * The pavement's comparison with the layered elastic solution, shared by the benches that load roads (issue 15:
 * bench/pavement-compare.ts, part 3; bench/upscaling.ts, part 4): the measurement circles across planes aa, bb, cc
 * and along the axes, one road loaded and its stress changes against tools/pavement-reference.py's solution with
 * given moduli, and the agreement of a line of circles.
 */
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { parseScene } from '../src/scenes/load.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { calibratedMaterials, PAVEMENT, surfaceGrains, type Calibration, type RoadMaterials } from '../src/lab/pavement.ts';

export type { Calibration };
import { measureCircles } from '../src/engine/measure.ts';
import { Simulation } from '../src/engine/simulation.ts';

const root = new URL('..', import.meta.url).pathname;

/** How long a road is loaded: `time` seconds (the asphalt's Burgers modulus is read at its loading time), or `steps`. */
export interface Loading { time: number; steps: number | null; checkpoint: number }

/** The comparison's circles: planes across x = 0.4 ... 1.6 m, axes every 5 cm of depth. */
export const PLANE_X = Array.from({ length: 13 }, (_, k) => 0.4 + 0.1 * k);
export const PLANES = [
  { name: 'aa', what: 'below the surface (depth 5 cm)', depth: 0.05, radius: 0.04 },
  { name: 'bb', what: 'asphalt/base (depth 0.23 m)', depth: PAVEMENT.asphalt, radius: 0.04 },
  { name: 'cc', what: 'base/subgrade (depth 0.53 m)', depth: PAVEMENT.asphalt + PAVEMENT.base, radius: 0.04 },
];
export const AXIS_DEPTHS = Array.from({ length: 10 }, (_, k) => 0.05 + 0.05 * k);
export const TYRE_A = PAVEMENT.width / 2 - PAVEMENT.tyre.gap / 2 - PAVEMENT.tyre.width / 2, CENTRE = PAVEMENT.width / 2;
export const AXES = [{ name: 'tyre A', key: 'axA', x: TYRE_A }, { name: 'centre line', key: 'axC', x: CENTRE }];
export const AXIS_RADIUS = 0.04;
/** Steps at which each road's values under tyre A are also printed: what the smoke test
 * (tests/validation/pavement-bench-smoke.test.ts) reproduces with `--roads 1 --steps 2000`. */
export const CHECKPOINT = 2000;
export const COMPONENTS = [['sigma_yy', 3, 'vertical'], ['sigma_xx', 0, 'horizontal'], ['sigma_xy', 1, 'shear']] as const;

/** Per circle: the change of [s_xx, s_xy, s_yx, s_yy] the load made (Pa); the reference's mean over it. */
export interface Road { name: string; checkpoint: Map<string, number[]>; dem: Map<string, number[]>; reference: Map<string, number[]>; bowl: { x: number; dem: number; reference: number }[]; steps: number; time: number; seconds: number }

export function circlesOf(surface: number) {
  const c: { name: string; centre: [number, number]; radius: number }[] = [];
  for (const p of PLANES) PLANE_X.forEach((x, k) => c.push({ name: `${p.name}${k}`, centre: [x, surface - p.depth], radius: p.radius }));
  for (const a of AXES) AXIS_DEPTHS.forEach((z, k) => c.push({ name: `${a.key}${k}`, centre: [a.x, surface - z], radius: AXIS_RADIUS }));
  return c;
}

/** The layered reference of a road's scene (tools/pavement-reference.py with the calibrated moduli). */
export function reference(scene: SceneInput, moduli: Record<string, [number, number]>): { circles: { name: string; mean: Record<string, number> }[]; planes: { name: string; u_y: number[]; y: number }[]; box: { left: number } } {
  const dir = mkdtempSync(join(tmpdir(), 'dem2d-pav-'));
  try {
    writeFileSync(join(dir, 'scene.json'), JSON.stringify(scene));
    const r = spawnSync(join(root, '.venv/bin/python'), [join(root, 'tools/pavement-reference.py'), '--scene', join(dir, 'scene.json'), '--out', join(dir, 'ref.json'), '--moduli', JSON.stringify(moduli), '--moduli-source', 'calibrated'], { encoding: 'utf8' });
    if (r.status !== 0) throw new Error(`tools/pavement-reference.py failed: ${r.stderr}`);
    return JSON.parse(readFileSync(join(dir, 'ref.json'), 'utf8'));
  } finally { rmSync(dir, { recursive: true, force: true }); }
}

/** E, nu (3D, what the layered module takes) from plane-strain E', nu': nu = nu'/(1 + nu'), E = E'(1 - nu^2). */
export const fromPlaneStrain = (E2: number, nu2: number): [number, number] => { const nu = nu2 / (1 + nu2); return [E2 * (1 - nu * nu), nu]; };

/** One road loaded as `loading` says, its stress changes in the circles and its surface's settlement; with the layered
 * reference when `moduli` are given (else withReference adds it). */
export function runRoad(name: string, built: SceneInput, moduli: Record<string, [number, number]> | null, loading: Loading): Road {
  const t0 = performance.now();
  const surface = built.profiles![0].surface;
  const scene: SceneInput = { ...built, measure: [...(built.measure ?? []), ...circlesOf(surface)] };
  const sim = new Simulation(parseScene(scene));
  const top = surfaceGrains(sim, surface);
  const y0 = top.map((i) => sim.discs.posY[i]);
  const before = measureCircles(sim);
  const change = () => new Map(measureCircles(sim).map((c, k) => [c.name, c.stress.map((s, j) => s - before[k].stress[j])]));
  let checkpoint = new Map<string, number[]>();
  for (let n = 1; loading.steps === null ? sim.time < loading.time : n <= loading.steps; n++) {
    sim.step();
    if (n === loading.checkpoint) checkpoint = change();
  }
  const dem = change();
  const bowl = top.map((i, k) => ({ x: sim.discs.posX[i], dem: sim.discs.posY[i] - y0[k], reference: NaN }));
  const road: Road = { name, checkpoint, dem, reference: new Map(), bowl, steps: sim.stepIndex, time: sim.time, seconds: (performance.now() - t0) / 1000 };
  return moduli === null ? road : withReference(road, built, moduli);
}

/** A loaded road with the layered solution of its scene (`built`, as runRoad took it) with `moduli`: the circles'
 * means and the deflection bowl's reference (a road loaded with no moduli gets them here, later). */
export function withReference(road: Road, built: SceneInput, moduli: Record<string, [number, number]>): Road {
  const scene: SceneInput = { ...built, measure: [...(built.measure ?? []), ...circlesOf(built.profiles![0].surface)] };
  const ref = reference(scene, moduli);
  const refMap = new Map(ref.circles.map((c) => [c.name, [c.mean.sigma_xx, c.mean.sigma_xy, c.mean.sigma_xy, c.mean.sigma_yy]]));
  const aa = ref.planes.find((p) => p.name === 'aa')!;
  const bowl = road.bowl.map(({ x, dem }) => ({ x, dem, reference: aa.u_y[Math.min(aa.u_y.length - 1, Math.max(0, Math.round((x - ref.box.left - 0.01) / 0.01)))] }));
  return { ...road, reference: refMap, bowl };
}

export const mean = (v: number[]) => v.reduce((a, b) => a + b, 0) / v.length;
export const sd = (v: number[]) => (v.length < 2 ? 0 : Math.sqrt(v.reduce((a, b) => a + (b - mean(v)) ** 2, 0) / (v.length - 1)));
export const kPa = (v: number) => (v / 1e3).toFixed(1);

/** Per circle name and component: mean and spread over the roads of the DEM, mean of the references. */
export function stats(roads: Road[], name: string, j: number) {
  const dem = roads.map((r) => r.dem.get(name)![j]), ref = roads.map((r) => r.reference.get(name)![j]);
  return { dem: mean(dem), spread: sd(dem), ref: mean(ref) };
}

/** A line's agreement: the sum of the DEM's means over the sum of the reference's, minus 1, over the points where
 * the reference exceeds 10 % of its largest value on the line (the loaded part; null for the shear, which changes
 * sign along a line); the RMS of (DEM mean - reference) over all points and the mean road-to-road standard
 * deviation, both as fractions of the reference's largest value on the line, floored at 0.05 p (the shear on the
 * centre line is zero by symmetry). */
export function agreement(points: { dem: number; ref: number; spread: number }[], signed = false): { bias: number | null; rms: number; spread: number; scale: number } {
  const peak = Math.max(...points.map((p) => Math.abs(p.ref)));
  const scale = Math.max(peak, 0.05 * PAVEMENT.tyre.pressure);
  const loaded = points.filter((p) => Math.abs(p.ref) > 0.1 * peak);
  const bias = signed ? null : loaded.reduce((s, p) => s + p.dem, 0) / loaded.reduce((s, p) => s + p.ref, 0) - 1;
  const rms = Math.sqrt(mean(points.map((p) => ((p.dem - p.ref) / scale) ** 2)));
  return { bias, rms, spread: mean(points.map((p) => p.spread)) / scale, scale };
}
export const percent = (v: number | null) => (v === null ? '-' : `${(100 * v).toFixed(0)} %`);

/** A calibration file's road materials (with the walls' steel) and its layers' moduli as the layered module takes them. */
export function calibratedRoad(cal: Calibration): { road: RoadMaterials; moduli: Record<string, [number, number]> } {
  const moduli = Object.fromEntries(['asphalt', 'base', 'subgrade'].map((n) => [n, fromPlaneStrain(cal.calibration[n].achieved.modulus, cal.calibration[n].achieved.poisson)])) as Record<string, [number, number]>;
  return { road: calibratedMaterials(cal), moduli };
}
