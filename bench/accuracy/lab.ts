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
import { DEFAULT, measureRun, type Answer, type Question, type Setting } from './study.ts';

const SEEDS = [1, 2, 3, 4, 5];

function kept(make: (seed: number) => SceneInput): (seed: number) => SceneInput {
  const made = new Map<number, SceneInput>();
  return (seed) => {
    if (!made.has(seed)) made.set(seed, make(seed));
    return made.get(seed)!;
  };
}

// ---------------------------------------------------------------- biaxial: peak, dilatancy and critical-state angles
/** The study's sample (smaller than the presets), its axial strain and the window of the critical state. */
const SAMPLE = { width: 0.04, height: 0.08, strain: 0.2, critical: [0.12, 0.2] as [number, number], dilatancyWindow: 0.01 };
const samples = { dense: kept((seed) => biaxialScene('dense', { width: SAMPLE.width, height: SAMPLE.height, seed })), loose: kept((seed) => biaxialScene('loose', { width: SAMPLE.width, height: SAMPLE.height, seed })) };

/** What one biaxial test answers (degrees): the peak friction angle, the dilatancy angle at the peak, the mean
 *  friction angle over the critical-state window; and the run's cost. */
interface Shear { answer: Answer; peak: number; dilatancy: number; critical: number }
const shears = new Map<string, Shear>();

/**
 * A biaxial test to 20 % axial strain, read every 20 steps: the mobilised friction angle asin((s1 - s3)/(s1 + s3))
 * (s1 the lid's force over the sample's width, s3 the right wall's over its height) and the volumetric strain
 * e_v = 1 - A/A_0 (compression positive; A = width x height between the walls). The dilatancy angle: 2D, sin psi =
 * -de_v/dgamma = -r/(2 - r), r = de_v/de_1 the least-squares slope of e_v against e_1 within 1 % of axial strain of
 * the peak; the critical-state angle: the mean friction angle from 12 to 20 % axial strain, where the stress of a
 * dense and of a loose sample of the same sand have come together (the volume still creeps in a sample this small).
 * One run serves the three questions of a sample (kept).
 */
function shear(kind: 'dense' | 'loose', s: Setting, seed: number): Shear {
  const key = `${kind} ${JSON.stringify(s)} ${seed}`;
  const known = shears.get(key);
  if (known) return known;
  const read: { e1: number; ev: number; phi: number }[] = [];
  const answer = measureRun(samples[kind](seed), s, (sim) => {
    const w = sim.walls;
    const h0 = w.startY[2] - w.startY[0], w0 = w.startX[1] - w.startX[3];
    for (let n = 0; n < 10_000_000; n++) {
      sim.step();
      const h = w.startY[2] - w.startY[0], width = w.startX[1] - w.startX[3];
      if (n % 20 === 0) {
        const s1 = w.forceY[2] / width, s3 = w.forceX[1] / h;
        read.push({ e1: 1 - h / h0, ev: 1 - (h * width) / (h0 * w0), phi: (Math.asin((s1 - s3) / (s1 + s3)) * 180) / Math.PI });
      }
      if (1 - h / h0 >= SAMPLE.strain) return 0;
    }
    throw new Error('the biaxial test did not reach its strain');
  });
  let result: Shear = { answer, peak: NaN, dilatancy: NaN, critical: NaN };
  if (!answer.failed) {
    const top = read.reduce((best, r) => (r.phi > best.phi ? r : best), read[0]);
    const near = read.filter((r) => Math.abs(r.e1 - top.e1) <= SAMPLE.dilatancyWindow);
    const mx = near.reduce((t, r) => t + r.e1, 0) / near.length, my = near.reduce((t, r) => t + r.ev, 0) / near.length;
    const slope = near.reduce((t, r) => t + (r.e1 - mx) * (r.ev - my), 0) / near.reduce((t, r) => t + (r.e1 - mx) ** 2, 0);
    const late = read.filter((r) => r.e1 >= SAMPLE.critical[0] && r.e1 <= SAMPLE.critical[1]);
    result = { answer, peak: top.phi, dilatancy: (Math.asin(-slope / (2 - slope)) * 180) / Math.PI, critical: late.reduce((t, r) => t + r.phi, 0) / late.length };
  }
  shears.set(key, result);
  return result;
}
const answerOf = (kind: 'dense' | 'loose', pick: (x: Shear) => number) => (s: Setting, seed: number): Answer => {
  const x = shear(kind, s, seed);
  return { ...x.answer, value: x.answer.failed ? NaN : pick(x) };
};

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

function biaxialQuestions(): Question[] {
  const test = (kind: string) => `a ${kind} sample ${SAMPLE.width * 100} x ${SAMPLE.height * 100} cm (d = 3-6 mm) at sigma_3 = ${BIAXIAL.confining / 1e3} kPa (servo wall), the lid pushed down at ${BIAXIAL.lidSpeed} m/s to ${SAMPLE.strain * 100} % axial strain`;
  const smaller = (kind: string) => `the preset is 8 x 16 cm (693 grains) to 10 % strain; this one is 4 x 8 cm (175 grains) to 20 %; each seed's sample is consolidated once by src/lab/biaxial.ts (${kind}), unscaled: a softened test starts from it at s_k of its confining stress and is re-consolidated by the servo while the lid already moves, which is part of what softening costs here; the right wall is as long as the first height, so its servo holds sigma_3 over it and the confinement grows as the sample shortens (s3 is read over the current height)`;
  const common = { unit: 'degrees', reference: { ...DEFAULT, fraction: 0.2, damping: 0.2 }, seeds: SEEDS };
  const dense = { knobs: { fraction: [0.5, 1], stiffness: [0.3, 0.1, 0.03], mass: [10, 100, 1000], damping: [0.05, 0.5] }, presets: ['biaxial-dense.json'], smaller: smaller('consolidated frictionless') };
  return [
    { id: 'biaxial-peak-friction', title: 'peak friction angle of a dense sand (biaxial test)', what: `${test('dense')}: the peak of the mobilised friction angle asin((s1 - s3)/(s1 + s3))`, ...common, ...dense, run: answerOf('dense', (x) => x.peak) },
    { id: 'biaxial-dilatancy', title: 'dilatancy angle of a dense sand (biaxial test)', what: `${test('dense')}: the dilatancy angle at the peak, sin psi = -de_v/dgamma from the slope of the volumetric strain within 1 % of axial strain of the peak`, ...common, ...dense, run: answerOf('dense', (x) => x.dilatancy) },
    { id: 'biaxial-critical-state', title: 'critical-state friction angle of a dense sand (biaxial test)', what: `${test('dense')}: the mean mobilised friction angle from ${SAMPLE.critical[0] * 100} to ${SAMPLE.critical[1] * 100} % axial strain`, ...common, ...dense, run: answerOf('dense', (x) => x.critical) },
    { id: 'biaxial-loose-critical-state', title: 'critical-state friction angle of a loose sand (biaxial test)', what: `${test('loose')}: the mean mobilised friction angle from ${SAMPLE.critical[0] * 100} to ${SAMPLE.critical[1] * 100} % axial strain (no peak: a loose sample hardens and contracts to it)`, ...common, knobs: { fraction: [0.5, 1], stiffness: [0.3, 0.1], mass: [10, 100], damping: [0.05] }, presets: ['biaxial-loose.json'], smaller: smaller('consolidated with friction 0.5'), run: answerOf('loose', (x) => x.critical) },
  ];
}

export const LAB_QUESTIONS: Question[] = [
  ...biaxialQuestions(),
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
