/**
 * The elastic biaxial test of a material (issue 15, part 2; docs/calibration.md): a consolidated specimen
 * (src/lab/biaxial.ts) between a fixed floor and left wall and two servo walls (right: sigma_3, the lid: sigma_1),
 * loaded by raising the lid's stress, and its plane-strain constants read off:
 *
 *   E' = (sigma_1,C - sigma_1,B) / (eps_1,C - eps_1,B),   nu' = -(eps_3,C - eps_3,B) / (eps_1,C - eps_1,B)
 *
 * between two states B and C (sigma_3 held; solved with the measured change of sigma_3 too, plane-strain Hooke's
 * law eps_1 = (s_1 - nu' s_3)/E', eps_3 = (s_3 - nu' s_1)/E', so that the servo's lag does not enter). A linear material (`loadingTime` null): B and C are equilibria at lid
 * stresses sigma_3 + s_B and sigma_3 + s_C (small steps, as the response of a contact packing stays elastic only
 * while few contacts open or slide). A viscoelastic one (Burgers contacts): B is the isotropic equilibrium and C
 * the state `loadingTime` after the lid's stress is stepped to sigma_3 + s_C:
 * the secant creep modulus at that time (the pavement's tyre is a step load read at its loading time).
 *
 * Stresses: the servo walls' (force over length; compression positive). Strains: the affine fit (least squares) of
 * the displacements of the discs more than two largest diameters inside the walls, compression positive, so that
 * the wall contacts and the looser layer along a wall stay out of it.
 */
import { parseScene } from '../scenes/load.ts';
import type { BondInput, MaterialInput, SceneInput } from '../scenes/schema.ts';
import { Simulation } from '../engine/simulation.ts';
import { consolidatedSpecimen, type SpecimenSpec } from './biaxial.ts';

/** A specimen at rest: its discs and its box 0 <= x <= width, 0 <= y <= height (m). */
export interface Specimen {
  discs: { x: number; y: number; radius: number }[];
  width: number;
  height: number;
}

/** A square packing of touching discs of one radius (m), `rows` x `columns`, its box the walls touching it. */
export function squareSpecimen(radius: number, rows: number, columns: number): Specimen {
  const discs = [];
  for (let r = 0; r < rows; r++) for (let c = 0; c < columns; c++) discs.push({ x: radius * (2 * c + 1), y: radius * (2 * r + 1), radius });
  return { discs, width: 2 * radius * columns, height: 2 * radius * rows };
}

export interface ElasticTestOptions {
  /** sigma_3 (Pa, > 0). */
  confining: number;
  /** The target plane-strain modulus E'_t (Pa): it sets the servo gain. */
  targetModulus: number;
  /** The lid's stress steps over sigma_3 at B and C (Pa), B < C. */
  stressSteps: [number, number];
  /** Null: read at equilibrium (linear material); else the creep time (s) after the step at which C is read. */
  loadingTime: number | null;
  /** Equilibrium: mean unbalanced force ratio below this, and the servo walls within 0.2 % of the stress step of
   *  their targets (creeping: within 5 % of sigma_3); at most maxSteps steps per stage. */
  ratio: number;
  maxSteps: number;
  /** A linear material only: read E', nu' on the reload of an unload-reload cycle (B, C, back to B, C again: a
   *  resilient modulus, as a PFC user reads one), not on the first loading B to C (which it reports beside). */
  cycle?: boolean;
}

/** What the contact network did in the measuring step (B to C, or the reload's B to C): whether the test read
 *  elasticity (no bond broken, few contacts made, lost or slid) or damage and rearrangement. */
export interface StepCensus {
  /** Disc-disc contacts at B, and the coordination number 2 C / N over the discs with a disc contact. */
  contacts: number;
  coordination: number;
  /** Contacts made and lost between B and C (pairs in contact at one and not the other). */
  made: number;
  lost: number;
  /** Distinct disc-disc contacts that slid at some step between B and C, and those sliding at C. */
  slid: number;
  slidingAtC: number;
  /** Bonds intact at B and broken between B and C (0 and 0 without bonds). */
  bonds: number;
  broken: number;
}

export interface ElasticResult {
  /** E' (Pa) and nu' (-) as defined above. */
  modulus: number;
  poisson: number;
  /** The axial and lateral strains of C against B (interior fit; compression positive), and by the walls. */
  strain: { axial: number; lateral: number };
  wallStrain: { axial: number; lateral: number };
  /** Steps run (all stages) and discs. */
  steps: number;
  discs: number;
  /** The network's census over the measuring step. */
  census: StepCensus;
  /** With `cycle`: E' and nu' of the first loading B to C (the reported ones are the reload's); else null. */
  firstLoading: { modulus: number; poisson: number } | null;
}

/** The trial material of the test: the grains' (and walls') material, and a parallel bond between its grains. */
export interface TestMaterial {
  material: MaterialInput;
  bond: BondInput | null;
}

/** The walls' order (floor, right, lid, left) and the material's name: consolidatedSpecimen's. */
const RIGHT = 1, LID = 2, MATERIAL = 'sand';

/** The test's scene of a specimen at rest: four walls of its material, frictionless (so that the walls hold only
 *  normal stresses, as a biaxial test's membranes and platens are meant to), the right one and the lid servos. */
export function elasticTestScene(specimen: Specimen, trial: TestMaterial, options: ElasticTestOptions): SceneInput {
  const { width: W, height: H } = specimen;
  const servo = { stress: options.confining, gain: servoGain(trial, options), maxSpeed: 1 };
  return {
    version: 1, name: 'elastic biaxial test', gravity: [0, 0],
    materials: { [MATERIAL]: trial.material },
    contactTypes: { discWall: { friction: 0 } },
    // rolling resistance (PFC's rrlinear) where the material has a rolling friction
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0.7, rolling: (trial.material.rollingFriction ?? 0) > 0 ? 'linear' : 'none' },
    particles: [{ kind: 'list', material: MATERIAL, discs: specimen.discs }],
    walls: [
      { from: [0, 0], to: [W, 0], material: MATERIAL },
      { from: [W, 0], to: [W, H], material: MATERIAL, servo },
      { from: [W, H], to: [0, H], material: MATERIAL, servo },
      { from: [0, H], to: [0, 0], material: MATERIAL },
    ],
    ...(trial.bond ? { bonds: [{ ...trial.bond, materials: [MATERIAL] }] } : {}),
    neighbor: { skin: 0.1 * Math.min(...specimen.discs.map((d) => d.radius)) },
    guards: { initialOverlap: 'settled' },
    timeStep: { mode: 'auto', fraction: 0.5, every: 20 },
    run: { steps: 1 },
    record: { every: 1_000_000, particles: false, energy: false, walls: false },
  };
}

/**
 * Where the test's specimen comes from: a graded assembly (`spec`) consolidated to `spec.confining` at the friction
 * `friction` with `material`'s stiffnesses (default the trial's), or a square lattice.
 */
export type SpecimenSource =
  | { kind: 'grading'; spec: Omit<SpecimenSpec, 'material' | 'gain'>; friction: number; material?: MaterialInput }
  | { kind: 'square'; radius: number; rows: number; columns: number };

/**
 * The test's simulation: a graded specimen consolidated (src/lab/biaxial.ts), or a square lattice as placed. With
 * linear contacts the test goes on in the consolidation's run, its contact histories (the shear forces) kept, at
 * the trial's shear stiffness and friction; its normal stiffness must be the consolidation's (a packing
 * consolidated at one k_n and tested at another first loads or unloads itself: its contact network depends on
 * sigma_3 / k_n). Bonds are made only at a scene's start, and a Burgers contact's force is its history: then a new
 * scene of the consolidated discs, settled again under sigma_3 (as the pavement's asphalt is bonded at rest).
 */
function testSimulation(source: SpecimenSource, trial: TestMaterial, options: ElasticTestOptions): Simulation {
  if (source.kind === 'square') return new Simulation(parseScene(elasticTestScene(squareSpecimen(source.radius, source.rows, source.columns), trial, options)));
  const { burgers: _, ...linear } = source.material ?? trial.material; // consolidation is geometry: linear contacts
  const sim = consolidatedSpecimen({ ...source.spec, wallFriction: 0, material: { ...linear, friction: source.friction }, gain: servoGain(trial, options) });
  if (!trial.bond && !trial.material.burgers) {
    if (trial.material.normalStiffness !== linear.normalStiffness || options.confining !== source.spec.confining) throw new Error(`the test's normal stiffness and sigma_3 (${trial.material.normalStiffness} N/m, ${options.confining} Pa) are not the consolidation's (${linear.normalStiffness} N/m, ${source.spec.confining} Pa)`);
    sim.setParameters({ materials: { [MATERIAL]: { shearStiffness: trial.material.shearStiffness, friction: trial.material.friction } } });
    return sim;
  }
  const d = sim.discs;
  const discs = Array.from({ length: d.count }, (_, i) => ({ x: d.posX[i], y: d.posY[i], radius: d.radius[i] }));
  return new Simulation(parseScene(elasticTestScene({ discs, width: sim.walls.startX[RIGHT], height: sim.walls.startY[LID] }, trial, options)));
}

/**
 * Servo gain: the wall's speed per Pa of error closes the error in about two wave transits of the specimen,
 * G = 1/(2 sqrt(E' rho)) (c/E' = 1/sqrt(E' rho)); far below the stability bound of one step (d t/(K_n dt)).
 */
function servoGain(trial: TestMaterial, options: ElasticTestOptions): number {
  return 0.5 / Math.sqrt(options.targetModulus * trial.material.density);
}

export function elasticTest(source: SpecimenSource, trial: TestMaterial, options: ElasticTestOptions): ElasticResult {
  const sim = testSimulation(source, trial, options);
  const w = sim.walls, thickness = sim.scene.thickness;
  const length = (k: number) => Math.hypot(w.endX[k] - w.startX[k], w.endY[k] - w.startY[k]);
  const stress = (k: number) => (k === LID ? w.forceY[k] : w.forceX[k]) / (length(k) * thickness);
  const [stepB, stepC] = options.stressSteps;
  // The servo walls' lag only has to be small: the constants are solved from both measured stress changes. A
  // creeping specimen never stops (its walls follow the creep at a steady lag v/G): under sigma_3 its walls are
  // held to 5 % of sigma_3 (of a stress step 10 to 100 times larger).
  const tolerance = options.loadingTime === null ? 0.05 * (stepC - stepB) : 0.05 * options.confining;
  let steps = 0;
  const state = () => ({ x: Float64Array.from(sim.discs.posX), y: Float64Array.from(sim.discs.posY), right: w.startX[RIGHT], lid: w.startY[LID], sigma1: stress(LID), sigma3: stress(RIGHT) });
  const n = sim.discs.count;
  // the pair list is read anew each time: a rebuild of the neighbour lists swaps it for its double buffer
  const contactKeys = () => {
    const dp = sim.neighbors.discPairs, keys = new Set<number>();
    for (let i = 0; i < n; i++) for (let k = dp.rowStart[i]; k < dp.rowStart[i + 1]; k++) if (dp.active[k]) keys.add(i * n + dp.partner[k]);
    return keys;
  };
  const intactBonds = () => { const b = sim.bonds; if (!b) return 0; let m = 0; for (let k = 0; k < b.count; k++) m += b.intact[k]; return m; };
  // the measuring step's census: its start (the contacts and bonds at B), every step's sliding contacts, its end
  let slid: Set<number> | null = null;
  const watch = () => {
    if (slid === null) return;
    const dp = sim.neighbors.discPairs;
    for (let i = 0; i < n; i++) for (let k = dp.rowStart[i]; k < dp.rowStart[i + 1]; k++) if (dp.active[k] && dp.sliding[k]) slid.add(i * n + dp.partner[k]);
  };
  const settle = (stage: string) => {
    for (let k = 0; ; k++) {
      sim.step(null, false, options.ratio);
      steps++;
      watch();
      const servoOk = Math.abs(stress(RIGHT) - w.servoStress[RIGHT]) < tolerance && Math.abs(stress(LID) - w.servoStress[LID]) < tolerance;
      if (servoOk && sim.ratio !== null && sim.ratio < options.ratio) return;
      if (k >= options.maxSteps) throw new Error(`the elastic test did not reach equilibrium ${stage} in ${options.maxSteps} steps (ratio ${sim.ratio}, walls ${stress(RIGHT)} and ${stress(LID)} Pa against ${w.servoStress[RIGHT]} and ${w.servoStress[LID]})`);
    }
  };
  let atB = { keys: new Set<number>(), bonds: 0 };
  const startCensus = () => { atB = { keys: contactKeys(), bonds: intactBonds() }; slid = new Set(); };
  const endCensus = (): StepCensus => {
    const keys = contactKeys();
    const dp = sim.neighbors.discPairs;
    let made = 0, lost = 0, sliding = 0;
    for (const key of keys) if (!atB.keys.has(key)) made++;
    for (const key of atB.keys) if (!keys.has(key)) lost++;
    for (let i = 0; i < n; i++) for (let k = dp.rowStart[i]; k < dp.rowStart[i + 1]; k++) sliding += dp.active[k] & dp.sliding[k];
    const touching = new Set<number>();
    for (const key of atB.keys) { touching.add(Math.floor(key / n)); touching.add(key % n); }
    return {
      contacts: atB.keys.size, coordination: touching.size > 0 ? (2 * atB.keys.size) / touching.size : 0,
      made, lost, slid: slid!.size, slidingAtC: sliding, bonds: atB.bonds, broken: atB.bonds - intactBonds(),
    };
  };
  settle('under sigma_3');
  let b = state();
  let firstLoading: { modulus: number; poisson: number } | null = null;
  if (options.loadingTime === null) {
    // B, then C with the census between them: the first loading, and with a cycle the reload after unloading to B
    const load = (toB: string, toC: string) => {
      w.servoStress[LID] = options.confining + stepB;
      settle(toB);
      b = state();
      startCensus();
      w.servoStress[LID] = options.confining + stepC;
      settle(toC);
    };
    load('at the first stress step', 'at the second stress step');
    if (options.cycle) {
      firstLoading = constants(sim, b, state());
      load('unloaded to the first stress step', 'reloaded to the second stress step');
    }
  } else {
    if (options.cycle) throw new Error('the unload-reload cycle is for linear materials (a creeping one is read at its loading time)');
    startCensus();
    w.servoStress[LID] = options.confining + stepC;
    const end = sim.time + options.loadingTime;
    while (sim.time < end) { sim.step(); steps++; watch(); }
  }
  const c = state();
  const { modulus, poisson, strain } = constants(sim, b, c);
  return {
    modulus, poisson, strain,
    wallStrain: { axial: (b.lid - c.lid) / b.lid, lateral: (b.right - c.right) / b.right },
    steps,
    discs: sim.discs.count,
    census: endCensus(),
    firstLoading,
  };
}

interface TestState { x: Float64Array; y: Float64Array; right: number; lid: number; sigma1: number; sigma3: number }

/** E', nu' between two states (the interior strain and both walls' stress changes; compression positive). */
function constants(sim: Simulation, b: TestState, c: TestState): { modulus: number; poisson: number; strain: { axial: number; lateral: number } } {
  const strain = interiorStrain(sim, b, c);
  // plane-strain Hooke with both stress changes (compression positive): eps_1 = a s_1 - b s_3, eps_3 = a s_3 - b s_1,
  // a = 1/E', b = nu'/E' (with s_3 = 0 it is E' = s_1/eps_1, nu' = -eps_3/eps_1)
  const s1 = c.sigma1 - b.sigma1, s3 = c.sigma3 - b.sigma3, det = s3 * s3 - s1 * s1;
  const a = (s3 * strain.lateral - s1 * strain.axial) / det, bb = (s1 * strain.lateral - s3 * strain.axial) / det;
  return { modulus: 1 / a, poisson: bb / a, strain };
}

/**
 * The homogeneous strain between two states, compression positive: least squares of u = a0 + a1 x + a2 y per
 * component over the discs whose centres lie more than two largest diameters inside the box at state `from`;
 * axial eps_yy = -du_y/dy, lateral eps_xx = -du_x/dx. Rattlers (discs without contacts feel no force, so local
 * damping does not stop them: they drift by millimetres while the packing moves by microns) are left out: the
 * fit is repeated without the discs whose residual exceeds five times the median residual.
 */
export function interiorStrain(sim: Simulation, from: { x: Float64Array; y: Float64Array; right: number; lid: number }, to: { x: Float64Array; y: Float64Array }): { axial: number; lateral: number } {
  const margin = 4 * Math.max(...sim.discs.radius);
  let inside: number[] = [];
  for (let i = 0; i < from.x.length; i++) {
    if (from.x[i] > margin && from.x[i] < from.right - margin && from.y[i] > margin && from.y[i] < from.lid - margin) inside.push(i);
  }
  const ux = (i: number) => to.x[i] - from.x[i], uy = (i: number) => to.y[i] - from.y[i];
  let fx: [number, number, number] = [0, 0, 0], fy: [number, number, number] = [0, 0, 0];
  for (let pass = 0; pass < 3; pass++) {
    if (inside.length < 10) throw new Error(`the specimen is too small: ${inside.length} discs lie more than ${margin} m inside its walls (at least 10)`);
    fx = leastSquaresPlane(inside.map((i) => [from.x[i], from.y[i], ux(i)]));
    fy = leastSquaresPlane(inside.map((i) => [from.x[i], from.y[i], uy(i)]));
    const residual = (i: number) => Math.hypot(ux(i) - (fx[0] + fx[1] * from.x[i] + fx[2] * from.y[i]), uy(i) - (fy[0] + fy[1] * from.x[i] + fy[2] * from.y[i]));
    const sorted = inside.map(residual).sort((a, b) => a - b);
    const limit = 5 * sorted[Math.floor(sorted.length / 2)];
    inside = inside.filter((i) => residual(i) <= limit);
  }
  return { axial: -fy[2], lateral: -fx[1] };
}

/** [a0, a1, a2] of z = a0 + a1 x + a2 y by least squares (the normal equations, centred for conditioning). */
function leastSquaresPlane(points: number[][]): [number, number, number] {
  const n = points.length;
  const mx = points.reduce((s, p) => s + p[0], 0) / n, my = points.reduce((s, p) => s + p[1], 0) / n, mz = points.reduce((s, p) => s + p[2], 0) / n;
  let sxx = 0, sxy = 0, syy = 0, sxz = 0, syz = 0;
  for (const [x0, y0, z0] of points) {
    const x = x0 - mx, y = y0 - my, z = z0 - mz;
    sxx += x * x; sxy += x * y; syy += y * y; sxz += x * z; syz += y * z;
  }
  const det = sxx * syy - sxy * sxy;
  const a1 = (sxz * syy - syz * sxy) / det, a2 = (syz * sxx - sxz * sxy) / det;
  return [mz - a1 * mx - a2 * my, a1, a2];
}
