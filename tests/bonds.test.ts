// Contact and parallel bonds (issue 3, items 1-2; physics.md "Contact bond", "Parallel bond";
// docs/model-decisions.md "Bonds"), checked against the closed forms of a bonded pair.
import { describe, expect, it } from 'vitest';
import type { SceneInput } from '../src/scenes/schema.ts';
import { SceneError } from '../src/scenes/errors.ts';
import { simulate } from './support/run.ts';

const R = 0.01;
const RHO = 2600;
const M = RHO * Math.PI * R * R; // disc mass model, thickness 1 m
const I = (M * R * R) / 2;
const KN = 1e8; // series of two 2e8 N/m
const KS = 5e7; // series of two 1e8 N/m
const ROCK = { density: RHO, normalStiffness: 2 * KN, shearStiffness: 2 * KS, friction: 0.5 };

type Disc = { x: number; y: number; radius: number; vx?: number; vy?: number; spin?: number };

function pair(discs: Disc[], bonds: SceneInput['bonds'], fraction = 0.05): SceneInput {
  return {
    version: 1, name: 'bonded-pair', gravity: [0, 0],
    materials: { rock: ROCK },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'none' },
    particles: [{ kind: 'list', material: 'rock', discs }],
    bonds,
    // dt held (a large `every`): the break times below are counted in steps of one dt
    timeStep: { mode: 'auto', fraction, every: 1_000_000 },
  };
}

const STRONG = 1e12;
const contactBond = (normalStrength = STRONG, shearStrength = STRONG) => [{ kind: 'contact' as const, gap: 1e-8, normalStrength, shearStrength }];
const parallelBond = (tensileStrength = STRONG, shearStrength = STRONG) =>
  [{ kind: 'parallel' as const, gap: 1e-8, radiusMultiplier: 1, normalStiffness: 1e10, shearStiffness: 5e9, tensileStrength, shearStrength }];

/** Steps until `stop` (checked after each step, with the step's start time) or `max` steps. */
function stepUntil(sim: ReturnType<typeof simulate>, max: number, stop: (t: number) => boolean): number {
  for (let n = 0; n < max; n++) {
    const t = sim.time;
    sim.step();
    if (stop(t)) return t;
  }
  throw new Error('condition not reached');
}

describe('contact bond', () => {
  // Two discs touching, pulled apart at +-v0: the bond is a spring K_n on the reduced mass m/2 (it pulls; an
  // unbonded contact would not), so the stretch is s(t) = (2 v0 / w) sin(w t), w = sqrt(K_n / (m/2)).
  const v0 = 0.05;
  const w = Math.sqrt(KN / (M / 2));
  const apart = [{ x: 0, y: 0, radius: R, vx: -v0 }, { x: 2 * R, y: 0, radius: R, vx: v0 }];

  it('pulls with the series stiffness: peak tension 2 v0 sqrt(K_n m/2), period 2 pi / w', () => {
    const sim = simulate(pair(apart, contactBond()));
    let peak = 0;
    const crossings: number[] = [];
    let last = 0;
    for (let n = 0; n < 4000; n++) {
      sim.step();
      const stretch = Math.hypot(sim.discs.posX[1] - sim.discs.posX[0], sim.discs.posY[1] - sim.discs.posY[0]) - 2 * R;
      peak = Math.max(peak, KN * stretch);
      if (n > 0 && last > 0 && stretch <= 0) crossings.push(sim.time - (stretch / (stretch - last)) * sim.dt);
      last = stretch;
    }
    expect(sim.bonds!.breaks).toHaveLength(0);
    expect(sim.lastContacts).toBe(0); // a bonded pair is not a contact
    // Tolerances: the sampled peak misses the true one by at most (w dt)^2/8 = 1e-4 here (w dt = 0.033), and
    // central differences shift the frequency by (w dt)^2/24.
    expect(Math.abs(peak / (2 * v0 * Math.sqrt(KN * M / 2)) - 1)).toBeLessThan(2e-3);
    const period = crossings[1] - crossings[0];
    expect(Math.abs(period / ((2 * Math.PI) / w) - 1)).toBeLessThan(1e-3);
  });

  it('breaks in tension at the first step whose pull reaches the strength, releasing its strain energy', () => {
    const peak = 2 * v0 * Math.sqrt(KN * M / 2);
    const strength = 0.5 * peak;
    const sim = simulate(pair(apart, contactBond(strength)));
    const t = stepUntil(sim, 10_000, () => sim.bonds!.breaks.length > 0);
    const brk = sim.bonds!.breaks[0];
    expect(brk.mode).toBe('tension');
    expect(brk.time).toBe(t);
    // Closed form: K_n s(t_b) = strength at t_b = asin(1/2)/w; the break comes at the first step at or after it.
    const tb = Math.asin(0.5) / w;
    expect(t).toBeGreaterThanOrEqual(tb * (1 - 1e-3));
    expect(t).toBeLessThan(tb + sim.dt * (1 + 1e-3));
    // Afterwards the discs fly apart freely: the kinetic energy left is m v0^2 minus the released strain energy.
    for (let n = 0; n < 200; n++) sim.step();
    const e = sim.energy!;
    expect(sim.bonds!.intactCount).toBe(0);
    expect(e.strain).toBe(0);
    expect(e.bondBreak).toBeGreaterThan(0);
    // released = K_n s^2 / 2 with K_n s within one step's stretch of the strength: between strength^2/(2 K_n) and
    // (strength + K_n 2 v0 dt)^2 / (2 K_n)
    const lo = strength ** 2 / (2 * KN), hi = (strength + KN * 2 * v0 * sim.dt) ** 2 / (2 * KN);
    expect(e.bondBreak).toBeGreaterThanOrEqual(lo * (1 - 1e-3));
    expect(e.bondBreak).toBeLessThanOrEqual(hi);
    // The ledger closes: kinetic + released = the initial kinetic energy, up to the O(dt) of resolving the break
    // to one step: at most the breaking force times one step's stretch, strength * 2 v0 dt (docs: "Ledger").
    const bound = (strength * 2 * v0 * sim.dt) / (M * v0 * v0);
    expect(Math.abs(e.residual) / (M * v0 * v0)).toBeLessThan(bound);
    const v = sim.discs.velX[1];
    expect(Math.abs((M * v * v + e.bondBreak) / (M * v0 * v0) - 1)).toBeLessThan(bound);
  });

  it('resists shear without slip and breaks in shear at its strength', () => {
    // Sliding the discs past each other at +-v0 along t: the shear spring K_s acts on the tangential slip
    // s = u - 2 R theta; with I = m R^2/2 each, s'' = -K_s (2/m + 2 R^2/I) s = -6 K_s/m s.
    const ws = Math.sqrt((6 * KS) / M);
    const slide = [{ x: 0, y: 0, radius: R, vy: -v0 }, { x: 2 * R, y: 0, radius: R, vy: v0 }];
    const peakShear = KS * ((2 * v0) / ws);
    const sim = simulate(pair(slide, contactBond(STRONG, STRONG)));
    let peak = 0;
    for (let n = 0; n < 2000; n++) {
      sim.step();
      peak = Math.max(peak, Math.abs(sim.bonds!.shear[0]));
    }
    // friction 0.5 of a touching contact would cap it at 0: the bond does not slip
    expect(Math.abs(peak / peakShear - 1)).toBeLessThan(2e-3);
    const broken = simulate(pair(slide, contactBond(STRONG, 0.5 * peakShear)));
    const t = stepUntil(broken, 10_000, () => broken.bonds!.breaks.length > 0);
    expect(broken.bonds!.breaks[0].mode).toBe('shear');
    const tb = Math.asin(0.5) / ws;
    // the incremental shear spring leads by one step's displacement (docs: "Bonds"): one step either way
    expect(t).toBeGreaterThanOrEqual(tb - broken.dt * (1 + 1e-3));
    expect(t).toBeLessThan(tb + broken.dt * (1 + 1e-3));
  });
});

describe('parallel bond', () => {
  const A = 2 * R; // 2 Rb T with Rb = R, T = 1 m
  const Ib = (2 / 3) * R ** 3;
  const KBN = 1e10;
  const v0 = 0.05;
  // a gap of 1e-12 m keeps the ordinary contact open in tension, so only the bond acts
  const apart = [{ x: 0, y: 0, radius: R, vx: -v0 }, { x: 2 * R + 1e-12, y: 0, radius: R, vx: v0 }];

  it('in tension: stiffness kb_n A on the reduced mass, broken when -Fb_n/A reaches sigma_c', () => {
    const w = Math.sqrt((KBN * A) / (M / 2));
    const sim = simulate(pair(apart, parallelBond()));
    let peak = 0;
    for (let n = 0; n < 600; n++) {
      sim.step();
      peak = Math.max(peak, -sim.bonds!.normal[0]);
    }
    expect(Math.abs(peak / (KBN * A * ((2 * v0) / w)) - 1)).toBeLessThan(2e-3);
    const sigmaMax = (KBN * A * ((2 * v0) / w)) / A;
    const broken = simulate(pair(apart, parallelBond(0.5 * sigmaMax)));
    const t = stepUntil(broken, 10_000, () => broken.bonds!.breaks.length > 0);
    expect(broken.bonds!.breaks[0].mode).toBe('tension');
    const tb = Math.asin(0.5) / w;
    expect(t).toBeGreaterThanOrEqual(tb - broken.dt * (1 + 1e-3));
    expect(t).toBeLessThan(tb + broken.dt * (1 + 1e-3));
  });

  it('in bending: moment kb_n Ib per radian of relative rotation, broken when |Mb| Rb / Ib reaches sigma_c', () => {
    // Spins -w0 and +w0: no slip at the contact point (v_s = 0), pure relative rotation phi = theta_j - theta_i,
    // phi'' = 2 Mb / I = -2 kb_n Ib / I phi.
    const w0 = 2;
    const wb = Math.sqrt((2 * KBN * Ib) / I);
    const spin = [{ x: 0, y: 0, radius: R, spin: -w0 }, { x: 2 * R, y: 0, radius: R, spin: w0 }];
    const peakMoment = KBN * Ib * ((2 * w0) / wb);
    const sim = simulate(pair(spin, parallelBond()));
    let peak = 0;
    for (let n = 0; n < 2000; n++) {
      sim.step();
      peak = Math.max(peak, Math.abs(sim.bonds!.moment[0]));
    }
    expect(Math.abs(peak / peakMoment - 1)).toBeLessThan(2e-3);
    expect(Math.abs(sim.bonds!.shear[0])).toBeLessThan(1e-9 * peakMoment / R);
    const sigmaMax = (peakMoment * R) / Ib;
    const broken = simulate(pair(spin, parallelBond(0.5 * sigmaMax)));
    const t = stepUntil(broken, 10_000, () => broken.bonds!.breaks.length > 0);
    expect(broken.bonds!.breaks[0].mode).toBe('tension');
    const tb = Math.asin(0.5) / wb;
    expect(t).toBeGreaterThanOrEqual(tb - broken.dt * (1 + 1e-3));
    expect(t).toBeLessThan(tb + broken.dt * (1 + 1e-3));
  });
});

describe('bonds in the scene file', () => {
  it('are made between free discs within the gap, by the first spec whose materials match', () => {
    const scene = pair([{ x: 0, y: 0, radius: R }, { x: 2 * R + 1e-4, y: 0, radius: R }, { x: 4 * R + 2e-4, y: 0, radius: R }], [
      { kind: 'contact', gap: 5e-5, normalStrength: 1, shearStrength: 1 },
      { kind: 'parallel', gap: 2e-4, normalStiffness: 1, shearStiffness: 1, tensileStrength: 1, shearStrength: 1 },
    ]);
    const sim = simulate(scene);
    // gaps of 1e-4: too wide for the contact spec, within the parallel one; discs 0 and 2 are 2e-2 apart
    expect(Array.from(sim.bonds!.first)).toEqual([0, 1]);
    expect(Array.from(sim.bonds!.second)).toEqual([1, 2]);
    expect(Array.from(sim.bonds!.kind)).toEqual([1, 1]);
  });

  it('are refused with the Hertz law, with removal, and with an unknown material, naming the field', () => {
    const base = pair([{ x: 0, y: 0, radius: R }, { x: 2 * R, y: 0, radius: R }], contactBond());
    const refused = (scene: SceneInput, path: string) => {
      try { simulate(scene); } catch (e) {
        expect(e).toBeInstanceOf(SceneError);
        expect((e as SceneError).issues.map((i) => i.path)).toContain(path);
        return;
      }
      throw new Error('not refused');
    };
    refused({ ...base, contactModel: { normal: 'hertz' }, materials: { rock: { density: RHO, friction: 0.5, shearModulus: 1e9, poissonRatio: 0.2 } } }, 'bonds');
    refused({ ...base, guards: { domain: [-1, -1, 1, 1], outside: 'remove' } }, 'bonds');
    refused({ ...base, bonds: [{ kind: 'contact', gap: 0, normalStrength: 1, shearStrength: 1, materials: ['clay'] }] }, 'bonds.0.materials.0');
    refused({ ...base, bonds: [{ kind: 'contact', gap: -1, normalStrength: 1, shearStrength: 1 }] }, 'bonds.0.gap');
  });
});

describe('a bonded hexagonal lattice', () => {
  it("has the lattice's Young's modulus and Poisson's ratio (measured in a circle)", () => {
    // Closed form (affine deformation, exact for a triangular lattice with one disc per cell; Griffiths & Mustoe
    // 2001, Wang & Mora 2008): with k_n, k_s per bond, spacing 2R and thickness T, per unit of area,
    // lambda = 3/8 K (k_n - k_s), mu = 3/8 K (k_n + k_s), K = (2R)^2 / (2 sqrt(3) R^2 T) = 2 / (sqrt(3) T);
    // E = 2 sqrt(3)/T k_n (k_n + k_s)/(3 k_n + k_s), nu = (k_n - k_s)/(3 k_n + k_s).
    const K = 2 / Math.sqrt(3);
    const lambda = (3 / 8) * K * (KN - KS);
    const pModulus = (3 / 8) * K * (3 * KN + KS); // lambda + 2 mu
    const E = ((2 * Math.sqrt(3) * KN * (KN + KS)) / (3 * KN + KS));
    const nu = (KN - KS) / (3 * KN + KS);
    // A 31 x 31 lattice given a uniform strain rate in y (v_y = -rate (y - y_c)): its interior strains affinely
    // (every disc's neighbours are symmetric) until the unloading wave from the free edges arrives (after ~120
    // steps here), and the circle of radius 8 R at the centre measures sigma_yy = (lambda + 2 mu) eps and
    // sigma_xx = lambda eps.
    const rows = 31, columns = 31, rate = 0.05;
    const discs: Disc[] = [];
    const yc = Math.sqrt(3) * R * 15;
    for (let a = 0; a < rows; a++) {
      for (let b = 0; b < columns; b++) {
        const y = Math.sqrt(3) * R * a;
        discs.push({ x: 2 * R * b + (a % 2 ? R : 0), y, radius: R, vy: -rate * (y - yc) });
      }
    }
    const centre = 15 * columns + 15;
    const scene: SceneInput = {
      ...pair(discs, contactBond(), 0.2),
      measure: [{ name: 'centre', centre: [discs[centre].x, yc], radius: 8 * R }],
    };
    const sim = simulate(scene);
    expect(sim.bonds!.count).toBe(3 * rows * columns - 2 * (rows + columns) + 1); // 3 bonds per disc, less those the edges lack
    const request = { particles: false, energy: false, walls: false };
    const at: { eps: number; sxx: number; syy: number; porosity: number; coordination: number }[] = [];
    const above = centre + 2 * columns, below = centre - 2 * columns;
    const gauge0 = discs[above].y - discs[below].y;
    for (let n = 0; n <= 60; n++) {
      const gauge = sim.discs.posY[above] - sim.discs.posY[below];
      const sample = sim.step(request, n === 20 || n === 60);
      if (sample) {
        const m = sample.measurements![0];
        at.push({ eps: gauge / gauge0 - 1, sxx: m.stress[0], syy: m.stress[3], porosity: m.porosity, coordination: m.coordination! });
      }
    }
    // Differences between the two samples cancel the one-step lead of the incremental shear springs.
    const deps = at[1].eps - at[0].eps;
    // PFC's circle stress scales by the circle's own solid fraction (1 - n); the lattice's is pi / (2 sqrt 3).
    const solid = (1 - at[1].porosity) / (Math.PI / (2 * Math.sqrt(3)));
    const measuredP = -(at[1].syy - at[0].syy) / deps / solid;
    const measuredLambda = -(at[1].sxx - at[0].sxx) / deps / solid;
    const mu = (measuredP - measuredLambda) / 2;
    const measuredE = (4 * mu * (measuredLambda + mu)) / (measuredLambda + 2 * mu);
    const measuredNu = measuredLambda / (measuredLambda + 2 * mu);
    // Tolerance 2e-4: the geometric nonlinearity is O(eps) = 1e-5 (measured: 2-3e-5); central differences are
    // exact for a uniform velocity field.
    expect(Math.abs(measuredP / pModulus - 1)).toBeLessThan(2e-4);
    expect(Math.abs(measuredLambda / lambda - 1)).toBeLessThan(2e-4);
    expect(Math.abs(measuredE / E - 1)).toBeLessThan(2e-4);
    expect(Math.abs(measuredNu - nu)).toBeLessThan(2e-4);
    // porosity of the lattice within 1 % (the circle cuts discs at its rim), coordination 6 inside
    expect(Math.abs(solid - 1)).toBeLessThan(0.01);
    expect(at[1].coordination).toBe(6);
  });
});
