/**
 * The biaxial test (issue 7, scene 7): a sample of graded sand between a fixed floor and left wall, a servo wall on
 * the right holding the confining stress sigma_3, and a lid pushed down at a constant speed (strain control). A
 * dense sample (consolidated without friction) rises to a peak, softens and dilates; a loose one (consolidated
 * with friction) hardens and contracts; both end near the same critical-state friction angle.
 * `npm run scenes` writes public/scenes/biaxial-dense.json and biaxial-loose.json.
 */
import { parseScene } from '../scenes/load.ts';
import type { MaterialInput, SceneInput } from '../scenes/schema.ts';
import { Simulation } from '../engine/simulation.ts';
import { settle } from './settle.ts';

/** Sample width and height (m) at the start of consolidation, confining stress (Pa), lid speed (m/s). */
export const BIAXIAL = { width: 0.08, height: 0.16, confining: 1e5, lidSpeed: 0.08 };

const SAND = { density: 2650, normalStiffness: 2e7, shearStiffness: 1e7, friction: 0.5, restitution: 0.5 };

/**
 * A specimen to consolidate (the biaxial test's and the calibration's, src/lab/calibrate.ts): a graded assembly grown
 * to `porosity` in the box 0 <= x <= width, 0 <= y <= height, then brought to `confining` on all sides by two servo
 * walls (right and top; floor and left fixed), run to equilibrium.
 */
export interface SpecimenSpec {
  /** The material of the grains and the walls (a scene material); consolidated with its friction. */
  material: MaterialInput;
  /** Box (m). */
  width: number;
  height: number;
  /** Sieve curve [[diameter m, percent passing], ...] (docs/scene-format.md "Particle groups"). */
  curve: [number, number][];
  porosity: number;
  seed: number;
  /** Confining stress sigma_3 (Pa, > 0). */
  confining: number;
  /** Servo gain (m/s per Pa) and speed cap (m/s) of the consolidating walls. */
  gain: number;
  maxSpeed: number;
  /** Verlet skin (m), and the equilibrium: mean unbalanced force ratio and the step cap. */
  skin: number;
  ratio: number;
  maxSteps: number;
  expansionSteps: number;
  /** Friction of the disc-wall contacts, if not the material's (a calibration's walls are frictionless). */
  wallFriction?: number;
}

export function consolidatedSpecimen(spec: SpecimenSpec): Simulation {
  const { width: W, height: H, confining } = spec;
  const servo = { stress: confining, gain: spec.gain, maxSpeed: spec.maxSpeed };
  const scene: SceneInput = {
    version: 1, name: 'biaxial-consolidation', gravity: [0, 0],
    materials: { sand: spec.material },
    ...(spec.wallFriction === undefined ? {} : { contactTypes: { discWall: { friction: spec.wallFriction } } }),
    // rolling resistance (PFC's rrlinear) where the material has a rolling friction
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0.7, rolling: (spec.material.rollingFriction ?? 0) > 0 ? 'linear' : 'none' },
    particles: [{ kind: 'grading', material: 'sand', seed: spec.seed, box: [0, 0, W, H], curve: spec.curve, porosity: spec.porosity, expansionSteps: spec.expansionSteps }],
    walls: [
      { from: [0, 0], to: [W, 0], material: 'sand' },
      { from: [W, 0], to: [W, H], material: 'sand', servo },
      { from: [W, H], to: [0, H], material: 'sand', servo },
      { from: [0, H], to: [0, 0], material: 'sand' },
    ],
    neighbor: { skin: spec.skin },
    run: { untilEquilibrium: true, ratio: spec.ratio, maxSteps: spec.maxSteps },
  };
  return settle(scene, 'the biaxial sample');
}

/** Consolidated sample: grown to porosity 0.2 in the box, then brought to sigma_3 on all sides by two servo walls. */
function consolidated(friction: number, width: number, height: number, seed: number): Simulation {
  return consolidatedSpecimen({
    material: { ...SAND, friction }, width, height, curve: [[0.003, 0], [0.0045, 50], [0.006, 100]], porosity: 0.2, seed,
    confining: BIAXIAL.confining, gain: 1.5e-5, maxSpeed: 0.2, skin: 0.0005, ratio: 1e-4, maxSteps: 40_000, expansionSteps: 2000,
  });
}

/** The preset; `width`, `height` (m) and `seed` make smaller samples and other packings (bench/accuracy/). */
export function biaxialScene(kind: 'dense' | 'loose', o: { width?: number; height?: number; seed?: number } = {}): SceneInput {
  // dense: consolidated frictionless, so the grains pack tight; loose: with friction, so they lock in open arches
  const sim = consolidated(kind === 'dense' ? 0 : 0.5, o.width ?? BIAXIAL.width, o.height ?? BIAXIAL.height, o.seed ?? 35);
  const d = sim.discs;
  const w = sim.walls;
  const right = w.startX[1], top = w.startY[2];
  const discs = Array.from({ length: d.count }, (_, i) => ({ x: Math.round(d.posX[i] * 1e9) / 1e9, y: Math.round(d.posY[i] * 1e9) / 1e9, radius: d.radius[i] }));
  const { confining, lidSpeed } = BIAXIAL;
  const scene: SceneInput = {
    version: 1,
    name: `biaxial test (${kind})`,
    description:
      `A ${kind} sample of sand grains between a fixed floor and left wall. The right wall is servo-controlled to keep ` +
      `the confining stress at ${confining / 1e3} kPa while the lid is pushed down at a constant speed. ` +
      (kind === 'dense'
        ? 'A dense sample resists more and more until a peak, then softens as a shear band forms, and its volume grows (dilatancy): the grains must climb over each other to move.'
        : 'A loose sample has no peak: it hardens slowly and its volume shrinks as the grains fall into the gaps.') +
      ' Both end near the same friction angle, the critical state of the sand.',
    view: { eventDuration: 0.2, speed: 'watchable', plots: ['deviator', 'walls', 'ratio'] },
    gravity: [0, 0],
    materials: { sand: SAND },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0.2 },
    particles: [{ kind: 'list', material: 'sand', discs }],
    walls: [
      { from: [-0.02, 0], to: [right + 0.02, 0], material: 'sand' },
      // as long as the sample is high at the start: the servo reads the stress over the wall's length
      { from: [right, 0], to: [right, top], material: 'sand', servo: { stress: confining, gain: 1.5e-5, maxSpeed: 0.2 } },
      { from: [right + 0.02, top], to: [-0.02, top], material: 'sand', velocity: [0, -lidSpeed] },
      { from: [0, top + 0.01], to: [0, -0.01], material: 'sand' },
    ],
    measure: [{ name: 'sample', label: 'middle of the sample', centre: [right / 2, top / 2], radius: 0.3 * right }],
    neighbor: { skin: 0.0005 },
    guards: { initialOverlap: 'settled' }, // a confined specimen's contacts (3-12 % of a radius deep), not a mistake
    timeStep: { mode: 'auto', fraction: 0.5, every: 20 },
    run: { steps: 1 },
    record: { every: 100, particles: false, energy: true, walls: true },
  };
  // to 10 % axial strain, at the time step the loaded sample starts with
  const dt = new Simulation(parseScene(scene)).dt;
  scene.run = { steps: Math.round((0.1 * top) / lidSpeed / dt) };
  return scene;
}

export const biaxialDense = () => biaxialScene('dense');
export const biaxialLoose = () => biaxialScene('loose');

/**
 * The dense biaxial test as one staged scene (docs/model-decisions.md "Staged runs"): the same sample, made and
 * sheared as the builder does, but readable and changeable as data. Stage "consolidate": the graded sample grows to
 * its size and comes to equilibrium, frictionless, under the two servo walls; stage "shear": friction on, the lid's
 * servo ended and the lid pushed down at a constant speed to 10 % axial strain while the right wall's servo holds
 * sigma_3. The walls are long from the start (the sample dilates past its first width); the lid's servo target is
 * the builder's force over its longer length (the servo reads the stress over the wall's length), the right wall
 * keeps its first length H, so during the shear it holds sigma_3 over H, not over the consolidated height (about
 * 3 % more confinement than the builder's preset, whose right wall is cut to the sample's height).
 */
export function biaxialStaged(seed = 35): SceneInput {
  const { width: W, height: H, confining, lidSpeed } = BIAXIAL;
  const gain = 1.5e-5, maxSpeed = 0.2, margin = 0.02;
  const lidLength = W + 2 * margin;
  return {
    version: 1, name: 'biaxial test (dense, staged)',
    description: 'The dense biaxial test made and run as stages: consolidate (frictionless, two servo walls), then shear (friction on, the lid pushed down at a constant speed, the right wall holding the confining stress).',
    view: { eventDuration: 0.2, speed: 'watchable', plots: ['deviator', 'walls', 'ratio'] },
    gravity: [0, 0],
    materials: { sand: { ...SAND, friction: 0 } },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0.7 },
    particles: [{ kind: 'grading', material: 'sand', seed, box: [0, 0, W, H], curve: [[0.003, 0], [0.0045, 50], [0.006, 100]], porosity: 0.2, expansionSteps: 2000 }],
    walls: [
      { name: 'floor', from: [-margin, 0], to: [W + margin, 0], material: 'sand' },
      { name: 'right', from: [W, 0], to: [W, H], material: 'sand', servo: { stress: confining, gain, maxSpeed } },
      { name: 'lid', from: [W + margin, H], to: [-margin, H], material: 'sand', servo: { stress: (confining * W) / lidLength, gain: (gain * lidLength) / W, maxSpeed } },
      { name: 'left', from: [0, H + 0.01], to: [0, -0.01], material: 'sand' },
    ],
    measure: [{ name: 'sample', centre: [W / 2, H / 2], radius: 0.3 * W }],
    neighbor: { skin: 0.0005 },
    record: { every: 100, particles: false, energy: true, walls: true },
    stages: [
      { name: 'consolidate', until: { ratio: 1e-4 }, maxSteps: 40_000 },
      {
        name: 'shear', materials: { sand: { friction: SAND.friction } }, localDamping: 0.2, fraction: 0.5,
        walls: { lid: { servo: null, velocity: [0, -lidSpeed] } },
        until: { wallDisplacement: { wall: 'lid', above: 0.1 * H } }, maxSteps: 200_000,
      },
    ],
  };
}
