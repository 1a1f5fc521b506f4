/**
 * The benchmark's bed: a dense, settled, frictional layer of discs (radii 0.8 to 1.2 of the mean) on a floor
 * between two walls, as issue 2 and the LAMMPS comparison specify it. `bedScene` pours discs from a seeded
 * random placement; `settledBed` runs that pour to rest (local damping 0.7) and returns the discs as an
 * explicit list, ready to be measured with the benchmark's settings.
 */
import type { SceneInput } from './schema.ts';

export interface BedOptions {
  count: number;
  /** Mean radius (m). */
  radius?: number;
  seed?: number;
  /** Verlet skin as a fraction of the mean radius. */
  skinFraction?: number;
  fraction?: number;
}

const SAND = { density: 2650, normalStiffness: 1e5, shearStiffness: 5e4, friction: 0.5, restitution: 0.5 };

export function bedWidth(count: number, radius: number): number {
  // About sqrt(N)/2 layers deep: a bed four times wider than deep.
  return 4 * Math.sqrt(count) * radius;
}

export function bedScene(o: BedOptions): SceneInput {
  const r = o.radius ?? 0.001;
  const width = bedWidth(o.count, r);
  // Poured from a loose random placement (area fraction about 0.3).
  const height = (o.count * Math.PI * r * r * 1.0133) / (0.3 * width);
  return {
    version: 1,
    name: `bed-${o.count}`,
    description: 'A dense bed of discs settled on a floor between walls (the benchmark scene).',
    gravity: [0, -9.81],
    materials: { sand: SAND },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0.7 },
    particles: [{ kind: 'random', material: 'sand', count: o.count, seed: o.seed ?? 1, box: [0, 0, width, height], radius: [0.8 * r, 1.2 * r], maxAttempts: 100000 }],
    walls: [
      { from: [0, 0], to: [width, 0], material: 'sand' },
      { from: [0, 4 * height], to: [0, 0], material: 'sand' },
      { from: [width, 0], to: [width, 4 * height], material: 'sand' },
    ],
    neighbor: { skin: (o.skinFraction ?? 0.2) * r },
    timeStep: { mode: 'auto', fraction: o.fraction ?? 0.5, every: 10 },
    run: { untilEquilibrium: true, ratio: 1e-3, maxSteps: 200000 },
    record: { every: 1000000, particles: false, energy: false, walls: false },
  };
}
