// Burgers contacts (issue 3, item 5; seed eq. 66 and table 1; docs/model-decisions.md "Burgers contacts").
import { normalBurgers } from '../src/laws/burgers.ts';
import { describe, expect, it } from 'vitest';
import type { SceneInput } from '../src/scenes/schema.ts';
import { SceneError } from '../src/scenes/errors.ts';
import { burgersCreep } from '../src/laws/burgers.ts';
import { simulate } from './support/run.ts';

const R = 0.01;
const M = 2500 * Math.PI * R * R;
const G = 9.81;
// Maxwell K_m, C_m and Kelvin K_k, C_k of the contact (a disc and a floor of the same material: the means are
// the material's own values).
const KM = 1e7, CM = 1e6, KK = 1e6, CK = 1e5;
const element = { maxwellStiffness: KM, maxwellViscosity: CM, kelvinStiffness: KK, kelvinViscosity: CK };

function onFloor(overrides: Partial<SceneInput> = {}): SceneInput {
  return {
    version: 1, name: 'creep', gravity: [0, -G],
    materials: { asphalt: { density: 2500, normalStiffness: 1e7, shearStiffness: 5e6, friction: 0.5, burgers: { normal: element, shear: element } } },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'none', localDamping: 0.7 },
    particles: [{ kind: 'list', material: 'asphalt', discs: [{ x: 0, y: R, radius: R }] }],
    walls: [{ from: [-1, 0], to: [1, 0], material: 'asphalt' }],
    timeStep: { mode: 'auto', fraction: 0.5, every: 1_000_000 },
    ...overrides,
  };
}

describe('Burgers contact', () => {
  it('creeps under a constant load along the closed-form Burgers curve', () => {
    // The disc's weight m g loads the contact from t = 0; local damping removes the quarter-period transient
    // (sqrt(m/K_m) = 0.3 ms), after which the overlap follows u(t) = F (1/K_m + t/C_m + (1 - e^(-t K_k/C_k))/K_k).
    const sim = simulate(onFloor());
    const times = [0.05, 0.1, 0.3, 1.0];
    const got: number[] = [];
    while (got.length < times.length) {
      sim.step();
      if (sim.time >= times[got.length]) got.push(R - sim.discs.posY[0]);
    }
    times.forEach((t, k) => {
      const expected = burgersCreep(M * G, t, KM, CM, KK, CK);
      // Tolerance 1 %: the transient shifts the creep by ~ the loading time (0.4 ms) times the initial creep rate,
      // 0.2 % of u at 1 s; the sample falls up to one step (0.1 ms) after t; the trapezoid rule is O(dt^2).
      expect(Math.abs(got[k] / expected - 1)).toBeLessThan(0.01);
    });
    // the contact holds the weight
    expect(sim.neighbors.wallPairs.historyValue(normalBurgers, 0)).toBeCloseTo(M * G, 3);
    // The ledger closes: the dashpots' work (the element's input minus its stored energy) is booked, and the
    // residual stays below 1 % of what the dashpots and local damping took.
    const e = sim.energy!;
    expect(e.dashpot).toBeGreaterThan(0);
    expect(Math.abs(e.residual)).toBeLessThan(0.01 * (e.dashpot + e.localDamping));
  });

  it('relaxes a held displacement along the closed-form relaxation of the Burgers model', () => {
    // Constant overlap u0 from t = 0: F/K_m + u_d + u_k = u0 with u_d' = F/C_m and C_k u_k' = F - K_k u_k, so
    // F' = -K_m (F/C_m + (F - K_k u_k)/C_k), u_k' = (F - K_k u_k)/C_k, F(0) = K_m u0, u_k(0) = 0: a linear system
    // solved here by its eigenvalues. The disc is so heavy (density 1e15) that it stays where it is, at u0.
    const u0 = 1e-5;
    const scene = onFloor({ gravity: [0, 0], particles: [{ kind: 'list', material: 'heavy', discs: [{ x: 0, y: R - u0, radius: R }] }], timeStep: { mode: 'fixed', dt: 1e-4, aboveCritical: 'warn' } });
    scene.materials = { heavy: { density: 1e15, normalStiffness: 1e7, shearStiffness: 5e6, friction: 0.5, burgers: { normal: element, shear: element } } };
    scene.walls = [{ from: [-1, 0], to: [1, 0], material: 'heavy' }];
    const a11 = -KM * (1 / CM + 1 / CK), a12 = (KM * KK) / CK, a21 = 1 / CK, a22 = -KK / CK;
    const tr = a11 + a22, det = a11 * a22 - a12 * a21;
    const l1 = tr / 2 + Math.sqrt((tr * tr) / 4 - det), l2 = tr / 2 - Math.sqrt((tr * tr) / 4 - det);
    // F(t) = c1 e^(l1 t) + c2 e^(l2 t), F(0) = K_m u0, F'(0) = a11 K_m u0
    const f0 = KM * u0, df0 = a11 * f0;
    const c1 = (df0 - l2 * f0) / (l1 - l2), c2 = f0 - c1;
    const exact = (t: number) => c1 * Math.exp(l1 * t) + c2 * Math.exp(l2 * t);
    const sim = simulate(scene);
    const times = [0.01, 0.05, 0.2, 0.5];
    const got: number[] = [];
    while (got.length < times.length) {
      // the step's start time: the force of the step at t
      const t = sim.time;
      sim.step();
      if (t >= times[got.length] - 1e-12) got.push(sim.neighbors.wallPairs.historyValue(normalBurgers, 0));
    }
    // held: the disc moves by less than 1e-5 of u0, which changes the force by less than 1e-5 of F(0)
    expect(Math.abs(R - sim.discs.posY[0] - u0)).toBeLessThan(1e-5 * u0);
    times.forEach((t, k) => {
      // Tolerance 2e-3 of F(0): the first step loads the contact over one step (a half-step lag, dt/2 over
      // relaxation times of 0.1 s: 5e-4), and the trapezoid rule is O(dt^2).
      expect(Math.abs(got[k] - exact(t)) / f0).toBeLessThan(2e-3);
    });
  });

  it('is a Burgers contact only between two Burgers materials, and only with the linear law', () => {
    const scene = onFloor({
      materials: {
        asphalt: { density: 2500, normalStiffness: 1e7, shearStiffness: 5e6, friction: 0.5, burgers: { normal: element, shear: element } },
        steel: { density: 7800, normalStiffness: 1e7, shearStiffness: 5e6, friction: 0.5 },
      },
      walls: [{ from: [-1, 0], to: [1, 0], material: 'steel' }],
    });
    const sim = simulate(scene);
    expect(sim.materials.burgers[0]).toBe(1); // asphalt-asphalt
    expect(sim.materials.burgers[1]).toBe(0); // asphalt-steel: linear
    try {
      simulate(onFloor({ contactModel: { normal: 'hertz' } }));
      throw new Error('not refused');
    } catch (e) {
      expect(e).toBeInstanceOf(SceneError);
      expect((e as SceneError).issues.map((i) => i.path)).toContain('materials.asphalt.burgers');
    }
  });
});
