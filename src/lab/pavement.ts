/**
 * The seed's flexible pavement (issue 7, scene 9; seed section 4, Dondi et al. 2007), in 2D: asphalt 0.23 m
 * (Burgers contacts and parallel bonds: seed table 1's model, its stiffnesses scaled to table 3's 2200 MPa), a
 * granular base 0.30 m (graded 2-4 cm) and a subgrade 0.05 m (two rows of 2.5 cm discs; linear contacts; 800 and
 * 150 MPa), 2 m wide, loaded by a twin tyre: two strips of pressure 0.8 MPa, 0.218 m wide and 0.10 m apart. Built as
 * a lab builds it: the layers placed, grown and settled under a lid, relaxed, then the asphalt bonded and settled.
 *
 * The tyres: each strip's pressure as loads on the surface grains under it (scene `load`), a flexible tyre; one rigid
 * wall per tyre touched only the highest grain under it (174 kN on one grain at the tyre's edge). The circles under
 * the tyres and between them give the page's depth profiles beside the elastic half-plane (src/scenes/strip-load.ts);
 * tests/validation/scene-pavement.test.ts checks the statics and
 * the mean of two roads (bench/pavement-ensemble.ts of more; other placement seeds) against the half-plane: one road is one draw of its force chains (19 to 54 % RMS from it).
 * Build: about 25 s, 1,875 discs, 1,568 parallel bonds.
 */
import type { BondInput, MaterialInput, SceneInput } from '../scenes/schema.ts';
import type { Simulation } from '../engine/simulation.ts';
import { settle } from './settle.ts';
import { sceneOfState } from '../io/save-scene.ts';
import { stripVerticalStressInCircle } from '../scenes/strip-load.ts';

/** Depths (m below the surface) of the measurement circles' centres: under each tyre (radius 8 cm, about 40
 * grains: smaller circles hold a force chain or none) and between the tyres (5 cm, the gap is 10 cm); the first
 * below the loaded surface grains. */
export const PROFILE_DEPTHS = [0.12, 0.2, 0.28, 0.36, 0.44];
const UNDER_RADIUS = 0.08, BETWEEN_RADIUS = 0.05;

export const PAVEMENT = {
  width: 2, subgrade: 0.05, base: 0.3, asphalt: 0.23,
  tyre: { width: 0.218, gap: 0.1, pressure: 8e5 },
};

/** Per-body stiffnesses (N/m; a contact takes half, in series) giving 2D moduli near table 3's: E ~ k_n / t. */
export const MATERIALS: Record<'asphalt' | 'base' | 'subgrade' | 'steel', MaterialInput> = {
  asphalt: {
    density: 2400, normalStiffness: 4.4e9, shearStiffness: 1.5e9, friction: 0.8, restitution: 0.5,
    // seed table 1's Burgers parameters in the ratios it gives (K_0 : c_inf : K_1 : C_1 = 1 : 5e-2 s : 0.1 : 5e-3 s),
    // scaled to this contact stiffness
    burgers: {
      normal: { maxwellStiffness: 2.2e9, maxwellViscosity: 1.1e8, kelvinStiffness: 2.2e8, kelvinViscosity: 1.1e7 },
      shear: { maxwellStiffness: 7.5e8, maxwellViscosity: 3.75e7, kelvinStiffness: 7.5e7, kelvinViscosity: 3.75e6 },
    },
  },
  base: { density: 2300, normalStiffness: 1.6e9, shearStiffness: 1.4e8, friction: 0.8, restitution: 0.5 },
  subgrade: { density: 4000, normalStiffness: 3e8, shearStiffness: 5.4e7, friction: 0.8, restitution: 0.5 },
  steel: { density: 7800, normalStiffness: 2e10, shearStiffness: 2e9, friction: 0.8, restitution: 0.5 },
};

/** The base grows at most this times the subgrade's k_n (settledLayers): the preset's ratio, 1.6e9 / 3e8. */
const BASE_GROWTH = (MATERIALS.base.normalStiffness as number) / (MATERIALS.subgrade.normalStiffness as number);

/** The asphalt's parallel bonds. */
export const ASPHALT_BOND: BondInput = { kind: 'parallel', gap: 1e-4, radiusMultiplier: 0.8, normalStiffness: 2e11, shearStiffness: 7e10, tensileStrength: 8e6, shearStrength: 1.6e7 };

/** A road's materials: the preset's, or calibrated ones (npm run calibrate; docs/calibration.md). */
export interface RoadMaterials { materials: Record<string, MaterialInput>; bond: BondInput }
const PRESET: RoadMaterials = { materials: MATERIALS, bond: ASPHALT_BOND };

/** A calibration file's contents (npm run calibrate; tools/calibration/table3.calibrated.json): each layer's
 *  materials, the asphalt's bond, and each layer's measured plane-strain moduli. */
export interface Calibration {
  materials: RoadMaterials['materials'];
  bonds: Record<string, RoadMaterials['bond']>;
  calibration: Record<string, { achieved: { modulus: number; poisson: number; modulusSpread: number; poissonSpread: number }; targetPlaneStrain: { modulus: number; poisson: number } }>;
}

/** A road's materials from a calibration file: its layers and asphalt bond, and the preset's steel tyres. */
export function calibratedMaterials(cal: Calibration): RoadMaterials {
  return { materials: { ...cal.materials, steel: MATERIALS.steel }, bond: cal.bonds.asphalt };
}

/** A build's stages as they ran (the upscaling study's cost): discs, steps, and whether equilibrium ended it. */
export interface BuildStage { stage: string; discs: number; steps: number; equilibrium: boolean; ratio: number | null }
function logged(sim: Simulation, stage: string, log: BuildStage[] | undefined): Simulation {
  log?.push({ stage, discs: sim.discs.count, steps: sim.stepIndex, equilibrium: sim.ratio !== null && sim.ratio < 1e-3, ratio: sim.ratio });
  return sim;
}

/** The placement seeds of the base's and the asphalt's grains: one road of many (the page's: 2007 and 2014). */
export interface RoadSeeds { base: number; asphalt: number }
const PAGE_ROAD: RoadSeeds = { base: 2007, asphalt: 2014 };

/** How a road is built beyond its seeds and materials (issue 15 part 4, the upscaling study): `grain` (see
 * settledLayers), `settle` the fraction of each settling stage's step cap it may run (1, the page's protocol: the
 * stages end at the cap, their unbalanced-force ratio still above 1e-3: docs/upscaling.md), `log` gets each stage. */
export interface BuildOptions { grain?: number; settle?: number; log?: BuildStage[] }

/**
 * `grain` scales every grain size (the grading curves, the subgrade's discs, the Verlet skin; issue 15 part 4, the
 * upscaling study): 1 is the page's road, 0.3 about 20,000 discs. The layers' thicknesses stay; the subgrade keeps
 * its 5 cm in rows of discs of 2.5 cm times `grain`; the settling's step cap grows as the time step shrinks (dt is
 * proportional to the grain size at one stiffness and density).
 */
function settledLayers(seeds: RoadSeeds, road: RoadMaterials, { grain = 1, settle: fraction = 1, log }: BuildOptions): Simulation {
  const { width: W, subgrade, base, asphalt } = PAVEMENT;
  const top = subgrade + base + asphalt;
  const R = 0.0125 * grain;
  const size = (curve: [number, number][]) => curve.map(([d, p]) => [d * grain, p] as [number, number]);
  // built with little friction (0.2), so the grown layers pack densely without locking in high stresses
  const materials: Record<string, MaterialInput> = Object.fromEntries(Object.entries(road.materials).map(([k, m]) => [k, { ...m, friction: 0.2 }]));
  // The base grows against the subgrade's lattice, which lies on the floor: the growth's pressure is the base's
  // stiffness times its grains' overlaps, and a base much stiffer than the lattice crushes it (table 3's base at
  // k_n 8e9 on the lattice at 3.9e8: two lattice discs overlapped by half a radius, seeds 51 and 61). So the base
  // grows at most BASE_GROWTH times the subgrade's k_n (the preset's ratio, so the preset grows as it always has;
  // its K_s/K_n kept), then the layers settle again at its own stiffness.
  const baseMaterial = road.materials.base, cap = BASE_GROWTH * road.materials.subgrade.normalStiffness!;
  const softer = baseMaterial.normalStiffness! > cap * (1 + 1e-12);
  if (softer) materials.base = { ...materials.base, normalStiffness: cap, shearStiffness: (baseMaterial.shearStiffness! * cap) / baseMaterial.normalStiffness! };
  const maxSteps = Math.round((fraction * 40_000) / grain);
  const scene: SceneInput = {
    version: 1, name: 'pavement-layers', gravity: [0, -9.81],
    materials,
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0.7 },
    particles: [
      { kind: 'square', material: 'subgrade', origin: [R, R], rows: Math.round(subgrade / (2 * R)), columns: Math.floor(W / (2 * R)), radius: R },
      { kind: 'grading', material: 'base', seed: seeds.base, box: [0, subgrade, W, subgrade + base], curve: size([[0.02, 0], [0.03, 50], [0.04, 100]]), porosity: 0.21, expansionSteps: 4000 },
      { kind: 'grading', material: 'asphalt', seed: seeds.asphalt, box: [0, subgrade + base, W, top], curve: size([[0.015, 0], [0.022, 50], [0.03, 100]]), porosity: 0.21, expansionSteps: 4000 },
    ],
    walls: [
      { from: [0, 0], to: [W, 0], material: 'steel' },
      { from: [0, top + 0.2], to: [0, 0], material: 'steel' },
      { from: [W, 0], to: [W, top + 0.2], material: 'steel' },
      // a lid while the layers grow (else the asphalt's expansion throws grains out of the top), then a servo lid
      // at a low stress (20 kPa) lets the layers relax so that little strain is locked in; left off after
      { from: [W, top], to: [0, top], material: 'steel', servo: { stress: 2e4, gain: 2e-7, maxSpeed: 0.05 } },
    ],
    neighbor: { skin: 0.002 * grain },
    ...(softer
      ? { stages: [
        { name: 'grown', until: { ratio: 1e-3 }, maxSteps },
        { name: 'the base at its stiffness', materials: { base: { normalStiffness: baseMaterial.normalStiffness!, shearStiffness: baseMaterial.shearStiffness! } }, until: { ratio: 1e-3 }, maxSteps },
      ] }
      : { run: { untilEquilibrium: true, ratio: 1e-3, maxSteps } }),
  };
  return logged(settle(scene, 'the layers'), 'the layers', log);
}

/** The scene without tyres: the settled layers, the asphalt bonded, the lid off, brought to rest again. */
function bondedAtRest(seeds: RoadSeeds, road: RoadMaterials, options: BuildOptions): SceneInput {
  const { grain = 1, settle: fraction = 1, log } = options;
  const scene = loaded(sceneOfState(settledLayers(seeds, road, options)), false, road, grain);
  scene.run = { untilEquilibrium: true, ratio: 1e-3, maxSteps: Math.round((fraction * 40_000) / grain) };
  // the bonds stand (saved with the scene, remade between the same grains at their new places)
  return sceneOfState(logged(settle(scene, 'the bonded layers'), 'the bonded layers', log));
}

/** A road: the page's by default; other placement seeds, materials (calibrated), or build options (BuildOptions). */
export function pavementScene(seeds: RoadSeeds = PAGE_ROAD, road: RoadMaterials = PRESET, options: BuildOptions = {}): SceneInput {
  return loaded(bondedAtRest(seeds, road, options), true, road, options.grain ?? 1);
}

/**
 * A strip's pressure (Pa, on a thickness of 1 m) from x = `from` to `to` (m) as loads on the discs first hit by
 * vertical rays 0.5 mm apart coming down from above, each carrying the pressure times the rays' spacing (added to any
 * load it has).
 */
export function loadStrip(discs: { x: number; y: number; radius: number; load?: [number, number] }[], from: number, to: number, pressure: number): void {
  const rays = Math.ceil((to - from) / 5e-4), h = (to - from) / rays;
  for (let k = 0; k < rays; k++) {
    const x = from + (k + 0.5) * h;
    let top = -Infinity, hit: (typeof discs)[number] | null = null;
    for (const disc of discs) {
      const dx = x - disc.x;
      if (Math.abs(dx) >= disc.radius) continue;
      const y = disc.y + Math.sqrt(disc.radius * disc.radius - dx * dx);
      if (y > top) { top = y; hit = disc; }
    }
    if (hit === null) throw new Error(`no grain under the strip at x = ${x}`);
    const load = hit.load ?? [0, 0];
    hit.load = [0, load[1] - pressure * h];
  }
}

/** The highest grain of each 5 cm column reaching within 3 cm of the surface (m): the surface's grains, whose
 * settlement is the deflection bowl (bench/pavement-compare.ts) and the rut (bench/pavement-cycles.ts). */
export function surfaceGrains(sim: Simulation, surface: number): number[] {
  const d = sim.discs, best = new Map<number, number>();
  for (let i = 0; i < d.count; i++) {
    if (d.posY[i] + d.radius[i] < surface - 0.03) continue;
    const c = Math.floor(d.posX[i] / 0.05), j = best.get(c);
    if (j === undefined || d.posY[i] + d.radius[i] > d.posY[j] + d.radius[j]) best.set(c, i);
  }
  return [...best.entries()].sort((a, b) => a[0] - b[0]).map(([, i]) => i);
}

/** A saved state of the layers as the scene: surface found, loose grains swept off, the tyres' loads if `tyres`. */
function loaded(saved: SceneInput, tyres: boolean, road: RoadMaterials, grain: number): SceneInput {
  const group = saved.particles[0];
  if (group.kind !== 'list') throw new Error('the saved state is a list');
  for (const disc of group.discs) {
    disc.x = Math.round(disc.x * 1e9) / 1e9;
    disc.y = Math.round(disc.y * 1e9) / 1e9;
    disc.vx = 0; disc.vy = 0; disc.spin = 0; disc.angle = 0;
  }
  const { width: W, tyre } = PAVEMENT;
  // The surface: the median over 5 cm columns of the highest asphalt grain; grains resting loose above the
  // layer are swept off.
  const columns = new Map<number, number>();
  for (const disc of group.discs) {
    if (disc.material !== 'asphalt') continue;
    const c = Math.floor(disc.x / 0.05);
    columns.set(c, Math.max(columns.get(c) ?? 0, disc.y + disc.radius));
  }
  const tops = [...columns.values()].sort((a, b) => a - b);
  const surface = tops[Math.floor(tops.length / 2)];
  group.discs = group.discs.filter((disc) => disc.y - disc.radius < surface);
  const centre = W / 2, offset = tyre.gap / 2 + tyre.width / 2;
  // Each tyre: its pressure as loads on the surface grains under it (PFC's applied forces), each grain carrying the
  // pressure times the width of the strip over which it is the first grain seen from above (vertical rays 0.5 mm
  // apart), so that the strip's pressure is uniform whatever the surface's roughness: a flexible tyre (the seed's
  // loading plates were built of grains, 17. abra). A rigid wall per tyre touches only the highest grain under it:
  // measured, one grain carried all 174 kN at the tyre's edge.
  if (tyres) for (const x of [centre - offset, centre + offset]) loadStrip(group.discs, x - tyre.width / 2, x + tyre.width / 2, tyre.pressure);
  const strips = [centre - offset, centre + offset].map((x) => ({ from: x - tyre.width / 2, to: x + tyre.width / 2, pressure: tyre.pressure }));
  const circles = PROFILE_DEPTHS.flatMap((z, k) => [
    { name: `tyreA${k}`, label: `under tyre A, ${Math.round(100 * z)} cm deep`, centre: [centre - offset, surface - z] as [number, number], radius: UNDER_RADIUS },
    { name: `tyreB${k}`, label: `under tyre B, ${Math.round(100 * z)} cm deep`, centre: [centre + offset, surface - z] as [number, number], radius: UNDER_RADIUS },
    { name: `between${k}`, label: `between the tyres, ${Math.round(100 * z)} cm deep`, centre: [centre, surface - z] as [number, number], radius: BETWEEN_RADIUS },
  ]);
  const depths = [0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5];
  return {
    version: 1,
    name: 'flexible pavement under a twin tyre',
    description:
      "The seed's pavement (Dondi et al. 2007) in 2D: asphalt 0.23 m (bonded grains, Burgers contacts: it creeps), " +
      'a granular base 0.30 m and a subgrade, loaded by a twin tyre: two strips of 0.8 MPa, 0.218 m wide, 0.10 m ' +
      'apart (loads on the surface grains). Watch the force chains spread the load with depth; the circles under the ' +
      'tyres and between them measure the vertical stress, plotted against depth beside the elastic solution for ' +
      'strip loads on a homogeneous half-plane (one road strays from it: a footprint is nine grains wide; the mean ' +
      'of several roads follows it).',
    view: { eventDuration: 0.086, plots: ['profiles', 'walls', 'energy'] },
    gravity: [0, -9.81],
    materials: road.materials,
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0.7 },
    particles: [group],
    walls: [...saved.walls!.slice(0, 3).map((w) => ({ from: w.from, to: w.to, material: w.material }))],
    bonds: [{ ...road.bond, materials: ['asphalt'] }],
    measure: circles,
    // the depth profiles of the page: the mean of both tyres' circles, and the circles between the tyres, beside the
    // half-plane's sigma_z averaged over the same circles
    profiles: [
      {
        name: 'under the tyres', stress: 'yy', surface,
        points: PROFILE_DEPTHS.map((_, k) => [`tyreA${k}`, `tyreB${k}`]),
        reference: { label: 'elastic half-plane', values: PROFILE_DEPTHS.map((z) => stripVerticalStressInCircle(strips, centre - offset, z, UNDER_RADIUS)) },
      },
      {
        name: 'between the tyres', stress: 'yy', surface,
        points: PROFILE_DEPTHS.map((_, k) => [`between${k}`]),
        reference: { label: 'elastic half-plane', values: PROFILE_DEPTHS.map((z) => stripVerticalStressInCircle(strips, centre, z, BETWEEN_RADIUS)) },
      },
    ],
    neighbor: { skin: 0.002 * grain },
    guards: { initialOverlap: 'settled' }, // the settled road's contacts
    timeStep: { mode: 'auto', fraction: 0.5, every: 20 },
    run: { steps: 50_000 },
    record: { every: 1000, particles: false, energy: true, walls: true },
  };
}
