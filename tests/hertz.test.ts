// Hertz-Mindlin (issue 3, item 3; physics.md eq. 12-15): the law's force against hand-computed values, a
// head-on impact against the Hertz solution, its critical time step, and the scene file's rules for it.
import { describe, expect, it } from 'vitest';
import { hertzCoefficient, hertzRadius, mindlinCoefficient } from '../src/laws/hertz-mindlin.ts';
import { SceneError } from '../src/scenes/errors.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { simulate } from './support/run.ts';

const G = 1e10; // Pa
const NU = 0.3;
const R = 0.01; // m
const RHO = 2500; // kg/m^3
const MATERIAL = { density: RHO, shearModulus: G, poissonRatio: NU, friction: 0.5, restitution: 1 };

function pair(gap: number, speed: number, fraction = 0.02): SceneInput {
  return {
    version: 1, name: 'hertz-pair', gravity: [0, 0],
    materials: { glass: MATERIAL },
    contactModel: { normal: 'hertz', tangential: 'none', damping: 'none' },
    particles: [{ kind: 'list', material: 'glass', discs: [{ x: -R - gap / 2, y: 0, radius: R, vx: speed }, { x: R + gap / 2, y: 0, radius: R, vx: -speed }] }],
    // dt is estimated once and held: re-estimated every step, it would change with the Hertz stiffness during the
    // impact, and central differences with a changing dt are only first order (the speed comes back 0.4 % low).
    timeStep: { mode: 'auto', fraction, every: 1_000_000 },
  };
}

describe('Hertz-Mindlin kernels (hand-computed)', () => {
  it('A = 2 G sqrt(2 R*) / (3 (1 - nu)); R* of two equal discs is their radius; Mindlin constant', () => {
    expect(hertzRadius(0.01, 0.01)).toBeCloseTo(0.01, 15);
    expect(hertzRadius(0.01, 0.03)).toBeCloseTo(0.015, 15); // 2 * 0.01 * 0.03 / 0.04
    // 2e10 / 2.1 = 9.5238e9
    expect(hertzCoefficient(G, NU)).toBeCloseTo(2e10 / 2.1, 0);
    // 2 (3 * 1e20 * 0.7)^(1/3) / 1.7 = 2 * 5.9439e6 / 1.7 = 6.9928e6
    expect(mindlinCoefficient(G, NU)).toBeCloseTo((2 * Math.cbrt(2.1e20)) / 1.7, 3);
  });

  it('the engine pushes two discs overlapping by 1e-5 m apart with F = A delta^(3/2)', () => {
    const sim = simulate(pair(-1e-5, 0));
    sim.step();
    const a = hertzCoefficient(G, NU) * Math.sqrt(2 * R); // 1.3469e9 N/m^1.5
    expect(sim.neighbors.discPairs.normalForce[0]).toBeCloseTo(a * 1e-5 ** 1.5, 6); // 42.59 N
    expect(sim.discs.forceX[1]).toBeCloseTo(a * 1e-5 ** 1.5, 6);
  });
});

describe('a head-on Hertz impact (no damping) against the Hertz solution', () => {
  // Closing speed v = 0.4 m/s, effective mass m = m_disc/2, F = A delta^(3/2): peak overlap
  // delta_max = (5 m v^2 / (4 A))^(2/5) and duration t_c = C delta_max / v, C = 2 int_0^1 dx / sqrt(1 - x^(5/2)).
  const m = (RHO * Math.PI * R * R) / 2;
  const v = 0.4;
  const a = hertzCoefficient(G, NU) * Math.sqrt(2 * R);
  const peak = ((5 * m * v * v) / (4 * a)) ** 0.4;
  // C by the substitution x = 1 - u^2 (removes the endpoint singularity), midpoint rule on 200,000 cells.
  let c = 0;
  const cells = 200_000;
  for (let k = 0; k < cells; k++) {
    const u = (k + 0.5) / cells;
    const x = 1 - u * u;
    c += (2 * u) / Math.sqrt(1 - x ** 2.5) / cells;
  }
  c *= 2;

  it('C = 2.9432 (the classic constant)', () => {
    expect(c).toBeCloseTo(2.9432, 3);
  });

  it('peak overlap within 0.5 %, duration within 2 dt, speed restored to 1e-3', () => {
    const sim = simulate(pair(0, v / 2));
    let deepest = 0;
    let inContact = 0, end = 0;
    for (let n = 0; n < 100_000; n++) {
      const t = sim.time;
      sim.step();
      const depth = 2 * R - (sim.discs.posX[1] - sim.discs.posX[0]);
      if (depth > deepest) deepest = depth;
      if (sim.lastContacts > 0) inContact = t;
      else if (inContact > 0) { end = t; break; }
    }
    const duration = end; // contact from t = 0 (touching) to the first step without it
    // Sampling the peak between steps errs by about (pi dt / t_c)^2 / 8 = 5e-5 at 150 steps per contact.
    expect(Math.abs(deepest - peak) / peak).toBeLessThan(0.005);
    expect(Math.abs(duration - (c * peak) / v)).toBeLessThanOrEqual(2 * sim.dt);
    expect(Math.abs((sim.discs.velX[1] - sim.discs.velX[0]) / v - 1)).toBeLessThan(1e-3);
  });
});

describe('the Hertz law in the critical time step and in the scene file', () => {
  it('a lone disc counts one contact with a like disc at 1 % of its radius: sqrt(m / K_t), K_t = 3/2 A sqrt(delta_ref)', () => {
    const sim = simulate({ ...pair(0.1, 0), contactModel: { normal: 'hertz', tangential: 'none' } });
    const mass = RHO * Math.PI * R * R;
    const kt = 1.5 * hertzCoefficient(G, NU) * Math.sqrt(2 * R) * Math.sqrt(0.01 * R);
    expect(sim.dtCritical).toBeCloseTo(Math.sqrt(mass / kt), 15);
  });

  it('hertz needs shearModulus and poissonRatio, not the stiffnesses; linear the other way round', () => {
    const noG = pair(0.1, 0);
    noG.materials = { glass: { density: RHO, poissonRatio: NU, friction: 0.5 } };
    expect(() => simulate(noG)).toThrow(SceneError);
    expect(() => simulate(noG)).toThrow(/materials\.glass\.shearModulus: required by contactModel\.normal "hertz"/);
    const linear = pair(0.1, 0);
    linear.contactModel = { normal: 'linear' };
    expect(() => simulate(linear)).toThrow(/materials\.glass\.normalStiffness: required by contactModel\.normal "linear"/);
    expect(() => simulate(pair(0.1, 0))).not.toThrow();
  });
});

describe('a touching Hertz packing', () => {
  it('gets a finite dt: each contact counts at least at 1 % of the smaller radius', () => {
    // Three discs in a row, touching (zero overlap): the middle one has two contacts, each at delta_ref = 0.01 R,
    // so dt_crit = sqrt(m / (2 K_t(delta_ref))) instead of +infinity.
    const scene: SceneInput = {
      version: 1, name: 'touching', gravity: [0, 0],
      materials: { glass: MATERIAL },
      contactModel: { normal: 'hertz', tangential: 'none' },
      particles: [{ kind: 'square', material: 'glass', origin: [0, 0], rows: 1, columns: 3, radius: R }],
    };
    const sim = simulate(scene);
    const mass = RHO * Math.PI * R * R;
    const kt = 1.5 * hertzCoefficient(G, NU) * Math.sqrt(2 * R) * Math.sqrt(0.01 * R);
    expect(sim.dtCritical).toBeCloseTo(Math.sqrt(mass / (2 * kt)), 15);
  });
});
