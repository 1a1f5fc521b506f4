/**
 * The lab tests, made by the presets' own builders (src/lab/) at a smaller size and with the seed of the
 * packing as a parameter: the biaxial test's peak friction angle (dense sample) and the Brazilian test's
 * indirect tensile strength. Each seed's specimen is made once (at the builders' settings) and kept; the knobs
 * apply to the test. The biaxial test reports its inertial number, the measure of whether mass scaling is
 * legitimate: I grows as sqrt(s_m).
 */
import type { SceneInput } from '../../src/scenes/schema.ts';
import { biaxialScene, BIAXIAL } from '../../src/lab/biaxial.ts';
import { brazilianScene, BRAZILIAN } from '../../src/lab/brazilian.ts';
import { MOTION_PRESCRIBED } from '../../src/scenes/motion.ts';
import { DEFAULT, measureRun, type Question, type Setting } from './study.ts';

const SEEDS = [1, 2, 3, 4, 5];

function kept(make: (seed: number) => SceneInput): (seed: number) => SceneInput {
  const made = new Map<number, SceneInput>();
  return (seed) => {
    if (!made.has(seed)) made.set(seed, make(seed));
    return made.get(seed)!;
  };
}

// ---------------------------------------------------------------- biaxial: the peak friction angle
const SAMPLE = { width: 0.04, height: 0.08, strain: 0.05 };
const biaxialSample = kept((seed) => biaxialScene('dense', { width: SAMPLE.width, height: SAMPLE.height, seed }));

/** The largest mobilised friction angle asin((s1 - s3)/(s1 + s3)) (degrees) up to 5 % axial strain. */
function peakFriction(s: Setting, seed: number) {
  return measureRun(biaxialSample(seed), s, (sim) => {
    const w = sim.walls;
    const h0 = w.startY[2] - w.startY[0];
    let peak = -Infinity;
    for (let n = 0; n < 10_000_000; n++) {
      sim.step();
      const h = w.startY[2] - w.startY[0], width = w.startX[1] - w.startX[3];
      if (n % 20 === 0) {
        const s1 = w.forceY[2] / width, s3 = w.forceX[1] / h;
        peak = Math.max(peak, (Math.asin((s1 - s3) / (s1 + s3)) * 180) / Math.PI);
      }
      if (1 - h / h0 >= SAMPLE.strain) return peak;
    }
    throw new Error('the biaxial test did not reach its strain');
  });
}

// ---------------------------------------------------------------- Brazilian: the tensile strength
const DISC = { diameter: 0.03 };
const brazilianSpecimen = kept((seed) => brazilianScene({ diameter: DISC.diameter, seed }));

/** The indirect tensile strength 2 P / (pi D t) (Pa) from the peak load P on the upper platen. */
function tensileStrength(s: Setting, seed: number) {
  return measureRun(brazilianSpecimen(seed), s, (sim) => {
    const d = sim.discs;
    const upper: number[] = [];
    for (let i = 0; i < d.count; i++) if (d.motion[i] === MOTION_PRESCRIBED && d.velY[i] < 0) upper.push(i);
    // a softer specimen fails at a larger displacement: the run is long enough for 1 / s_k of it, a heavier one
    // responds sqrt(s_m) slower
    const maxTime = (0.008 / s.stiffness) * Math.sqrt(s.mass);
    let peak = 0;
    while (sim.time < maxTime) {
      sim.step();
      let load = 0;
      for (const i of upper) load += d.forceY[i];
      peak = Math.max(peak, load);
      if (peak > 0 && load < 0.5 * peak) break; // split
    }
    return (2 * peak) / (Math.PI * DISC.diameter * sim.scene.thickness);
  });
}

export const LAB_QUESTIONS: Question[] = [
  {
    id: 'biaxial-peak-friction',
    title: 'peak friction angle of a dense sand (biaxial test)',
    what: `a dense sample ${SAMPLE.width * 100} x ${SAMPLE.height * 100} cm (d = 3-6 mm) at sigma_3 = ${BIAXIAL.confining / 1e3} kPa (servo wall), the lid pushed down at ${BIAXIAL.lidSpeed} m/s to ${SAMPLE.strain * 100} % axial strain: the peak of asin((s1 - s3)/(s1 + s3))`,
    unit: 'degrees',
    presets: ['biaxial-dense.json', 'biaxial-loose.json'],
    smaller: 'the presets are 8 x 16 cm (693 grains) to 10 % strain; this one is 4 x 8 cm to 5 %; each seed\'s sample is consolidated once by src/lab/biaxial.ts, unscaled: a softened test starts from it at s_k of its confining stress and is re-consolidated by the servo while the lid already moves, which is part of what softening costs here',
    reference: { ...DEFAULT, fraction: 0.1, damping: 0.2 },
    knobs: { fraction: [0.2, 0.5, 0.8, 1], stiffness: [0.3, 0.1, 0.03], mass: [10, 100, 1000], damping: [0.05, 0.5, 0.7] },
    seeds: SEEDS,
    run: peakFriction,
  },
  {
    id: 'brazilian-strength',
    title: 'tensile strength of a bonded disc (Brazilian test)',
    what: `a bonded rock disc of ${DISC.diameter * 100} cm (parallel bonds of 3 MPa tensile strength) squeezed by platens at ${BRAZILIAN.platenSpeed} m/s each until it splits: 2 P_peak / (pi D t)`,
    unit: 'Pa',
    presets: ['brazilian.json'],
    smaller: 'the preset disc is 6 cm (about 500 grains); this one 3 cm (about 130); each seed\'s specimen is relaxed, cut and bonded once by src/lab/brazilian.ts',
    reference: { ...DEFAULT, fraction: 0.2, damping: 0.7 },
    knobs: { fraction: [0.4, 0.8, 1], stiffness: [0.3, 0.1], mass: [10, 100, 1000], damping: [0.3, 0.5, 0.9] },
    seeds: SEEDS,
    run: tensileStrength,
  },
];
