/**
 * The stiffness-dependent questions, with closed forms: the speed of a pulse in a chain (chain.json) and the
 * P-wave modulus of a bonded hexagonal lattice. Softening changes both on purpose (c ~ sqrt(k), M ~ k): where the
 * answer is a stiffness, softening is not free, whatever it saves.
 */
import { readFileSync } from 'node:fs';
import type { SceneInput } from '../../src/scenes/schema.ts';
import { DEFAULT, measureRun, type Question, type Setting } from './study.ts';

const chain = (): SceneInput => JSON.parse(readFileSync(new URL('../../public/scenes/chain.json', import.meta.url), 'utf8'));

/** The scene's own (unscaled) chain: spacing d, contact stiffness k (series of two bodies), disc mass m. */
const CHAIN = { d: 0.02, k: 1e7 / 2, m: 7800 * Math.PI * 0.01 * 0.01 };
/** The peak of a chain kicked at its end lags its front: the n-th mass peaks at 2 w t = 2n + 0.8086 (2n)^(1/3). */
const lag = (n: number) => n + 0.4043 * Math.cbrt(2 * n);
const PROBES = [11, 41];

function chainSpeed(s: Setting) {
  return measureRun(chain(), s, (sim) => {
    const d = 2 * sim.discs.radius[1];
    const w = Math.sqrt(sim.materials.normalStiffness[0] / 2 / sim.discs.mass[1]); // the model's (scaled) frequency
    const best = PROBES.map(() => ({ v: 0, t: 0 }));
    while (sim.time < 50 / w) {
      const t = sim.time;
      sim.step();
      PROBES.forEach((p, q) => { if (sim.discs.velX[p] > best[q].v) best[q] = { v: sim.discs.velX[p], t }; });
    }
    return (d * (PROBES[1] - PROBES[0])) / (best[1].t - best[0].t);
  });
}

/** A bonded hexagonal lattice, `n` x `n` discs of radius R, strained at a uniform rate in y from t = 0. */
const LATTICE = { n: 21, R: 0.005, kn: 1e7, ks: 5e6, rate: 0.05 };
function latticeScene(): SceneInput {
  const { n, R, kn, ks, rate } = LATTICE;
  const yc = Math.sqrt(3) * R * ((n - 1) / 2);
  const discs = [];
  for (let a = 0; a < n; a++) for (let b = 0; b < n; b++) {
    const y = Math.sqrt(3) * R * a;
    discs.push({ x: 2 * R * b + (a % 2 ? R : 0), y, radius: R, vy: -rate * (y - yc) });
  }
  const centre = discs[((n - 1) / 2) * n + (n - 1) / 2];
  return {
    version: 1, name: 'bonded lattice', gravity: [0, 0],
    // per body twice the contact's: in series they give K_n = kn, K_s = ks
    materials: { rock: { density: 2650, normalStiffness: 2 * kn, shearStiffness: 2 * ks, friction: 0.5 } },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'none' },
    particles: [{ kind: 'list', material: 'rock', discs }],
    bonds: [{ kind: 'contact', gap: 1e-8, normalStrength: 1e12, shearStrength: 1e12 }],
    measure: [{ name: 'centre', centre: [centre.x, yc], radius: 5 * R }],
    timeStep: { mode: 'auto', fraction: 0.2, every: 1_000_000 },
  };
}
/** The two sample times (s): 10 and 35 steps of the unscaled lattice at f = 0.2, before the edges' unloading wave. */
const LATTICE_DT = 0.2 * Math.sqrt((2650 * Math.PI * LATTICE.R ** 2) / (6 * (LATTICE.kn + LATTICE.ks)));

function latticeModulus(s: Setting) {
  return measureRun(latticeScene(), s, (sim) => {
    const { n } = LATTICE;
    const mid = ((n - 1) / 2) * n + (n - 1) / 2;
    const above = mid + 2 * n, below = mid - 2 * n;
    const gauge0 = sim.discs.posY[above] - sim.discs.posY[below];
    const request = { particles: false, energy: false, walls: false };
    const at: { eps: number; syy: number; solid: number }[] = [];
    for (const t of [10 * LATTICE_DT, 35 * LATTICE_DT]) {
      while (sim.time + sim.dt <= t) sim.step();
      const eps = (sim.discs.posY[above] - sim.discs.posY[below]) / gauge0 - 1;
      const sample = sim.step(request, true)!;
      const m = sample.measurements![0];
      at.push({ eps, syy: m.stress[3], solid: (1 - m.porosity) / (Math.PI / (2 * Math.sqrt(3))) });
    }
    // PFC's circle stress scales by the circle's solid fraction; the lattice's is pi / (2 sqrt 3)
    return -(at[1].syy - at[0].syy) / (at[1].eps - at[0].eps) / at[1].solid;
  });
}

export const ELASTIC_QUESTIONS: Question[] = [
  {
    id: 'chain-wave-speed',
    title: 'wave speed in a chain',
    what: 'a steel disc hits a chain of 60 touching discs (chain.json): the speed of the pulse between discs 10 and 40',
    unit: 'm/s',
    presets: ['chain.json'],
    closedForm: { value: (CHAIN.d * Math.sqrt(CHAIN.k / CHAIN.m) * 30) / (lag(41) - lag(11)), source: 'the long-wave speed d sqrt(k/m) less the lag of the dispersive peak (tests/validation/scenes-classroom.test.ts)' },
    reference: { ...DEFAULT, fraction: 0.01 },
    knobs: { fraction: [0.02, 0.05, 0.2, 0.5, 1], stiffness: [0.5, 0.1, 0.01], mass: [2, 10, 100] },
    seeds: [0],
    smoke: true,
    run: chainSpeed,
  },
  {
    id: 'lattice-modulus',
    title: 'modulus of a bonded hexagonal lattice',
    what: `a ${LATTICE.n} x ${LATTICE.n} bonded hexagonal lattice (K_n = 1e7, K_s = 5e6 N/m) strained at 0.05 1/s: its P-wave modulus lambda + 2 mu from the stress in a circle of 5 R`,
    unit: 'Pa (per m of thickness)',
    presets: ['hex-load.json'],
    smaller: 'the 31 x 31 lattice of tests/bonds.test.ts cut to 21 x 21, the circle from 8 R to 5 R',
    closedForm: { value: (3 / 8) * (2 / Math.sqrt(3)) * (3 * LATTICE.kn + LATTICE.ks), source: 'affine triangular lattice: lambda + 2 mu = 3/8 (2/sqrt 3) (3 k_n + k_s) (Griffiths & Mustoe 2001; tests/bonds.test.ts)' },
    reference: { ...DEFAULT, fraction: 0.05 },
    knobs: { fraction: [0.1, 0.2, 0.5, 1], stiffness: [0.5, 0.1, 0.01], mass: [10, 100] },
    seeds: [0],
    run: latticeModulus,
  },
];
