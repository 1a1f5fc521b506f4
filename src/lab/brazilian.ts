/**
 * The Brazilian test (issue 7, scene 8): a bonded rock disc squeezed between two platens along a diameter splits
 * in tension along it. The specimen is made as a DEM lab makes one: a graded assembly relaxed to a dense state in
 * a box (radius expansion, local damping, no friction), cut to a circle, then bonded with parallel bonds.
 * `npm run scenes` writes public/scenes/brazilian.json from this builder; a test checks the file is up to date.
 */
import type { SceneInput } from '../scenes/schema.ts';
import type { Simulation } from '../engine/simulation.ts';
import { settle } from './settle.ts';

/** Specimen diameter D (m), its centre, and the platens' speed (m/s, each). */
export const BRAZILIAN = { diameter: 0.06, centre: [0.035, 0.035] as [number, number], platenSpeed: 0.01 };

const ROCK = { density: 2650, normalStiffness: 2e10, shearStiffness: 1e10, friction: 0.5 };

/**
 * The dense assembly the specimen is cut from (deterministic: seeded placement, fixed step counts): grown to near
 * jamming in a box, then brought to equilibrium at a low isotropic stress (0.1 MPa) by two servo walls, so that
 * the cut specimen holds almost no locked-in strain (it would burst its bonds at once).
 */
function relaxedBox(L: number, seed: number): Simulation {
  const corners: [number, number][] = [[0, 0], [L, 0], [L, L], [0, L]];
  const servo = { stress: 1e5, gain: 2e-7, maxSpeed: 0.1 };
  const scene: SceneInput = {
    version: 1, name: 'brazilian-assembly', gravity: [0, 0],
    materials: { rock: { ...ROCK, friction: 0 } },
    contactModel: { normal: 'linear', tangential: 'none', damping: 'none', localDamping: 0.7 },
    particles: [{ kind: 'grading', material: 'rock', seed, box: [0, 0, L, L], curve: [[0.0016, 0], [0.0024, 50], [0.0032, 100]], porosity: 0.18, expansionSteps: 2000 }],
    // bottom and left fixed; right and top servo-controlled (their left normals point into the box)
    walls: corners.map((from, k) => ({ from, to: corners[(k + 1) % 4], material: 'rock', ...(k === 1 || k === 2 ? { servo } : {}) })),
    neighbor: { skin: 0.0002 },
    run: { untilEquilibrium: true, ratio: 1e-4, maxSteps: 40_000 },
  };
  return settle(scene, 'the Brazilian box');
}

/**
 * The preset; `diameter` (m) and `seed` make smaller specimens and other packings of it (the speed-accuracy study,
 * bench/accuracy/): the box is 1 cm wider than the disc, the disc at its centre.
 */
export function brazilianScene(o: { diameter?: number; seed?: number } = {}): SceneInput {
  const diameter = o.diameter ?? BRAZILIAN.diameter;
  const L = o.diameter === undefined ? 0.07 : diameter + 0.01; // (0.06 + 0.01 is not 0.07 in float64)
  const box = relaxedBox(L, o.seed ?? 2014);
  const [cx, cy] = o.diameter === undefined ? BRAZILIAN.centre : [L / 2, L / 2];
  const R = diameter / 2;
  const d = box.discs;
  const discs: { x: number; y: number; radius: number; motion?: 'prescribed'; vy?: number }[] = [];
  let top = -Infinity, bottom = Infinity;
  for (let i = 0; i < d.count; i++) {
    const r = d.radius[i];
    // the disc, with flat ends (the flattened Brazilian disc: 2 alpha = 30 degrees each) so that each platen
    // presses on several grains and the load passes through the centre
    if (Math.hypot(d.posX[i] - cx, d.posY[i] - cy) + r > R || Math.abs(d.posY[i] - cy) + r > R * Math.cos(Math.PI / 12)) continue;
    // rounded to 1e-9 m: a file a person can read; the loss (far below the overlaps) is the specimen's
    const x = Math.round(d.posX[i] * 1e9) / 1e9, y = Math.round(d.posY[i] * 1e9) / 1e9;
    discs.push({ x, y, radius: r });
    top = Math.max(top, y + r);
    bottom = Math.min(bottom, y - r);
  }
  const v = BRAZILIAN.platenSpeed;
  // The grains of the two flat ends are the platens' faces: glued to them, they move with them (a seated
  // platen: the load enters through the whole flat end, not through the one highest grain).
  const layer = 0.0024;
  for (const disc of discs) {
    if (disc.y + disc.radius > top - layer) { disc.motion = 'prescribed'; disc.vy = -v; }
    else if (disc.y - disc.radius < bottom + layer) { disc.motion = 'prescribed'; disc.vy = v; }
  }
  return {
    version: 1,
    name: 'Brazilian test',
    description:
      'A bonded rock disc (parallel bonds, flattened ends) squeezed between two platens along its vertical diameter. ' +
      'The load compresses the disc vertically and, by Poisson\'s effect and the disc\'s shape, pulls it apart ' +
      'horizontally: the bonds fail in tension along the loaded diameter and the disc splits in two. The peak platen ' +
      'force P gives the indirect tensile strength 2 P / (pi D t). The grains of each flat end are glued to a platen and ' +
      'move with it (the plotted platen forces are the load); the circle at the centre measures the stress.',
    view: { eventDuration: 0.007, speed: 'watchable', colourBy: 'stress', plots: ['walls', 'energy'] },
    gravity: [0, 0],
    materials: { rock: ROCK },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'none', localDamping: 0.7 },
    particles: [{ kind: 'list', material: 'rock', discs }],
    bonds: [{ kind: 'parallel', gap: 5e-5, radiusMultiplier: 1, normalStiffness: 4e12, shearStiffness: 2e12, tensileStrength: 3e6, shearStrength: 6e6, materials: ['rock'] }],
    measure: [{ name: 'centre', label: 'centre of the disc', centre: [cx, cy], radius: 0.4 * R }],
    neighbor: { skin: 0.0001 },
    guards: { initialOverlap: 'settled' }, // the relaxed specimen's contacts
    timeStep: { mode: 'auto', fraction: 0.8, every: 20 },
    run: { steps: 40_000 },
    record: { every: 250, particles: false, energy: true, walls: true },
    // the end layers are driven: the bonds join the free grains only
  };
}
