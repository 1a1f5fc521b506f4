/**
 * The pavement's question (issue 14 part 1; the scene of issue 15): the vertical stress the twin tyre makes in the
 * road under it, the mean of the ten measurement circles under the tyres (5 depths, 0.12 to 0.44 m, radius 8 cm: the
 * page's profile "under the tyres") after 0.034 s of loading (the preset's 20,000 steps at f = 0.5; docs/pavement.md
 * loads for as long). A road is one draw of its force chains: its seeds are roads (the preset's, and roads built by
 * src/lab/pavement.ts from the base seeds of bench/pavement-compare.ts). The closed form: the layered elastic
 * solution over the same circles (public/scenes/reference/pavement.layered.json: seed table 3's moduli, the targets;
 * the preset's layers measure softer, docs/pavement.md "The moduli", so the gap to it is the road's, not a knob's).
 * These are the preset's roads (its materials), not table 3's calibrated roads of docs/pavement.md (npm run
 * bench:pavement): the question is how far the knobs (time-step fraction, stiffness and mass scaling) move the answer
 * of the road the page runs, against that road's reference setting; table 3's roads take twice the steps for the same
 * loading (their asphalt is 5 times stiffer) and would rerun the study's pavement question (docs/calibration.md).
 */
import { readFileSync } from 'node:fs';
import type { SceneInput } from '../../src/scenes/schema.ts';
import { pavementScene } from '../../src/lab/pavement.ts';
import { measureCircles } from '../../src/engine/measure.ts';
import { DEFAULT, measureRun, type Question, type Setting } from './study.ts';

const LOADING = 0.034;
const UNDER = /^tyre[AB]\d$/;
/** The preset's road (seed 2007: base 2007, asphalt 2014) and four built ones (base b, asphalt b + 1). */
const ROADS = [2007, 11, 21, 31, 41];
const read = (path: string) => JSON.parse(readFileSync(new URL(path, import.meta.url), 'utf8'));

const built = new Map<number, SceneInput>();
function road(seed: number): SceneInput {
  if (!built.has(seed)) built.set(seed, seed === 2007 ? read('../../public/scenes/pavement.json') : pavementScene({ base: seed, asphalt: seed + 1 }));
  return built.get(seed)!;
}

const layered = read('../../public/scenes/reference/pavement.layered.json') as { circles: { name: string; mean: { sigma_yy: number } }[] };
const under = layered.circles.filter((c) => UNDER.test(c.name));

function tyreStress(s: Setting, seed: number) {
  return measureRun(road(seed), s, (sim) => {
    const before = measureCircles(sim);
    while (sim.time < LOADING) sim.step();
    const after = measureCircles(sim);
    let sum = 0, n = 0;
    after.forEach((m, k) => { if (UNDER.test(m.name)) { sum += m.stress[3] - before[k].stress[3]; n++; } });
    return sum / n;
  });
}

export const ROAD_QUESTIONS: Question[] = [{
  id: 'pavement-tyre-stress',
  title: 'vertical stress under the tyres of a pavement',
  what: `the seed's road (asphalt 0.23 m, base 0.30 m, subgrade; 1,875 discs) loaded by a twin tyre (two strips of 0.8 MPa): the change of sigma_yy the load makes after ${LOADING} s, the mean of the ten circles under the tyres (depths 0.12-0.44 m)`,
  unit: 'Pa',
  presets: ['pavement.json'],
  smaller: 'the preset itself (seed 2007) and four roads built like it (base seeds 11, 21, 31, 41; about 25 s each)',
  closedForm: { value: under.reduce((t, c) => t + c.mean.sigma_yy, 0) / under.length, source: 'the layered elastic solution over the same circles, seed table 3\'s moduli (public/scenes/reference/pavement.layered.json; the preset\'s layers are softer than those targets: docs/pavement.md)' },
  reference: { ...DEFAULT, fraction: 0.5, damping: 0.7 },
  knobs: { fraction: [1], stiffness: [0.3, 0.1, 0.03], mass: [10, 100, 1000] },
  seeds: ROADS,
  run: tyreStress,
}];
