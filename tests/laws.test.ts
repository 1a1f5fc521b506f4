// Contact-law kernels against hand-computed values, and the sign conventions of physics.md.
import { describe, expect, it } from 'vitest';
import { linearNormal, seriesStiffness } from '../src/laws/normal-linear.ts';
import { normalForce } from '../src/laws/normal-force.ts';
import { coulombCap, coulombShear } from '../src/laws/tangential-coulomb.ts';
import { dampingRatioFromRestitution, dashpotCoefficient } from '../src/laws/damping-viscous.ts';
import { localDampingForce } from '../src/laws/local-damping.ts';
import { activeContactLaws, contactLayout, LAWS, switchesOf } from '../src/laws/registry.ts';
import { simulate } from './support/run.ts';
import { GLASS } from '../src/scenes/library.ts';

describe('kernels (hand-computed)', () => {
  it('series stiffness: 1e6 and 3e6 N/m give 0.75e6 N/m', () => {
    expect(seriesStiffness(1e6, 3e6)).toBeCloseTo(7.5e5, 6);
  });
  it('linear normal force: K delta - c v_n, compression positive, no pull', () => {
    const force = (kn: number, delta: number, cn: number, vn: number, pull = false) => {
      const out = { elasticNormal: 0, fn: 0, springDashpot: 0 };
      linearNormal(kn, delta, out);
      normalForce(out.elasticNormal, cn, vn, pull, out);
      return out.fn;
    };
    expect(force(1e6, 1e-4, 0, 0)).toBeCloseTo(100, 10); // 1e6 * 1e-4
    expect(force(1e6, 1e-4, 50, -0.5)).toBeCloseTo(125, 10); // closing (v_n < 0) adds 50 * 0.5
    expect(force(1e6, 1e-4, 50, 4)).toBe(0); // 100 - 200 < 0: clipped
    expect(force(1e6, 1e-4, 50, 4, true)).toBeCloseTo(-100, 10); // unclipped: 100 - 200
  });
  it('Coulomb: F_s* = F_s - K_s v_s dt, capped at +-mu K_n delta, stored in its history slot', () => {
    const history = new Float64Array([9, 2, 9]);
    const out = { elasticShear: 0, trialShear: 0, slides: 0, fs: 0 };
    coulombShear(1e5, 3, 1, history, 1, 1e-5, out);
    expect(out.trialShear).toBeCloseTo(1, 12); // 2 - 1e5 * 1 * 1e-5
    expect(out.slides).toBe(0);
    expect(history[1]).toBe(out.elasticShear);
    expect([history[0], history[2]]).toEqual([9, 9]); // only its own value
    coulombShear(1e5, 3, -5, history, 1, 1e-5, out); // 1 + 5 = 6 > 3: slides at the cap
    expect([out.elasticShear, out.slides, history[1]]).toEqual([3, 1, 3]);
    expect(coulombCap(5, 3)).toBe(3);
    expect(coulombCap(-5, 3)).toBe(-3);
    expect(coulombCap(2, 3)).toBe(2);
    expect(coulombCap(3, 3)).toBe(3); // on the cap still sticks
  });
  it('beta from e (eq. 24 with its minus): e = 0.5 gives 0.2154537', () => {
    // -ln 0.5 / sqrt(ln^2 0.5 + pi^2) = 0.693147 / 3.217523 = 0.215433
    expect(dampingRatioFromRestitution(0.5)).toBeCloseTo(0.6931471805599453 / Math.sqrt(0.6931471805599453 ** 2 + Math.PI ** 2), 14);
    expect(dampingRatioFromRestitution(1)).toBe(0);
    // beta -> 1 as e -> 0; and a dashpot with it restores exactly e per undamped bounce (see impact tests).
    expect(dampingRatioFromRestitution(1e-12)).toBeGreaterThan(0.99);
    expect(dashpotCoefficient(0.2, 1e6, 0.5)).toBeCloseTo(2 * 0.2 * Math.sqrt(5e5), 9);
  });
  it('local damping opposes the velocity with alpha |F|; zero velocity gives zero', () => {
    expect(localDampingForce(0.7, -10, 2)).toBeCloseTo(-7, 12);
    expect(localDampingForce(0.7, 10, -2)).toBeCloseTo(7, 12);
    expect(localDampingForce(0.7, 10, 0)).toBe(0);
  });
  it('the registry lays out the active laws\' histories one after the other (stride = the sum of their sizes)', () => {
    // the switches as a scene's contactModel gives them (each law's enabledBy)
    const all = switchesOf({ normal: 'linear', tangential: 'coulomb', damping: 'viscous', rolling: 'linear' });
    expect(all).toMatchObject({ linear: true, hertz: false, coulomb: true, viscous: true, rolling: true, burgers: false });
    expect(activeContactLaws(all).map((l) => `${l.role}/${l.name}`)).toEqual(['damping/viscous', 'normal/linear', 'rolling/linear', 'tangential/coulomb']);
    // in file order: rolling-linear.ts before tangential-coulomb.ts
    expect(contactLayout(all)).toEqual({ stride: 2, offset: { 'rolling/linear': 0, 'tangential/coulomb': 1 } });
    expect(contactLayout({ ...all, linear: false, hertz: true, burgers: true })).toEqual({ stride: 7, offset: { 'normal/burgers': 0, 'normal/hertz': 4, 'rolling/linear': 5, 'tangential/coulomb': 6 } });
    expect(contactLayout({ ...all, coulomb: false, rolling: false }).stride).toBe(0);
    for (const law of LAWS) expect(law.equation.length, law.name).toBeGreaterThan(0);
  });
});

describe('sign conventions in the engine (physics.md "Kinematics")', () => {
  const base = {
    version: 1 as const,
    name: 'signs',
    gravity: [0, 0] as [number, number],
    materials: { g: { ...GLASS, normalStiffness: 2e6, shearStiffness: 2e6, friction: 10 } },
    contactModel: { normal: 'linear' as const, tangential: 'coulomb' as const },
    timeStep: { mode: 'fixed' as const, dt: 1e-6 },
  };
  it('overlap pushes the discs apart along n with K_n delta (series of two 2e6 N/m = 1e6 N/m)', () => {
    const sim = simulate({ ...base, particles: [{ kind: 'list', material: 'g', discs: [{ x: 0, y: 0, radius: 0.01 }, { x: 0.0199, y: 0, radius: 0.01 }] }] });
    sim.step();
    // delta = 0.02 - 0.0199 = 1e-4 m; F_n = 1e6 * 1e-4 = 100 N, on j (+x), on i (-x).
    expect(sim.discs.forceX[1]).toBeCloseTo(100, 6);
    expect(sim.discs.forceX[0]).toBeCloseTo(-100, 6);
    expect(sim.neighbors.discPairs.normalForce[0]).toBeCloseTo(100, 6);
  });
  it('j sliding past i in +t gets a shear force in -t and both discs a negative moment', () => {
    // n = +x, t = +y. j moves +y relative to i: v_s = +1 m/s; F_s = -K_s v_s dt = -1e6 * 1e-6 = -1 N on j.
    const sim = simulate({ ...base, particles: [{ kind: 'list', material: 'g', discs: [{ x: 0, y: 0, radius: 0.01 }, { x: 0.0199, y: 0, radius: 0.01, vy: 1 }] }] });
    sim.step();
    expect(sim.discs.forceY[1]).toBeCloseTo(-1, 9);
    expect(sim.discs.forceY[0]).toBeCloseTo(1, 9);
    // moment on each = -a_k F_s, a_k = R - delta/2 = 0.00995 m: +0.00995 N m on both.
    expect(sim.discs.torque[0]).toBeCloseTo(0.00995, 9);
    expect(sim.discs.torque[1]).toBeCloseTo(0.00995, 9);
  });
  it('friction on a disc spinning counter-clockwise on a floor opposes its contact point, which slides in +x', () => {
    // The disc's contact point moves at w perp(x_c - x) = w perp(0, -a) = (w a, 0).
    const sim = simulate({
      ...base,
      particles: [{ kind: 'list', material: 'g', discs: [{ x: 0, y: 0.0099, radius: 0.01, spin: 100 }] }],
      walls: [{ from: [-1, 0], to: [1, 0], material: 'g' }],
    });
    sim.step();
    // n = (0, -1) (disc to wall), t = (1, 0). v_rel on the wall minus the disc's point: -(w a) t, v_s = -w a < 0.
    // F_s (on the wall) = -K_s v_s dt > 0 along t = +x; on the disc -x: friction opposes the contact point's slip.
    expect(sim.discs.forceX[0]).toBeLessThan(0);
    expect(sim.walls.forceX[0]).toBeGreaterThan(0);
    // and it brakes the spin: moment on the disc is negative.
    expect(sim.discs.torque[0]).toBeLessThan(0);
  });
});
