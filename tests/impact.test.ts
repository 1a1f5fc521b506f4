// Head-on impacts (disc-disc and disc-wall) against the exact linear spring-dashpot solution, with the no-pull
// clip and without it (damping off: the two coincide), and the convergence order of the error with dt.
import { describe, expect, it } from 'vitest';
import { headOnPair, discOnFloor } from '../src/scenes/library.ts';
import { dampingRatioFromRestitution } from '../src/laws/damping-viscous.ts';
import { seriesStiffness } from '../src/laws/normal-linear.ts';
import { convergenceOrder, springDashpotImpact } from './support/analytic.ts';
import { runThroughImpact, simulate } from './support/run.ts';

const K_DISC = 1e6; // GLASS normal stiffness, N/m per body
const K = seriesStiffness(K_DISC, K_DISC); // 5e5 N/m per contact

interface Measured {
  restitution: number;
  duration: number;
  dt: number;
  /** Undamped angular frequency sqrt(K/m) of the contact (rad/s). */
  omega: number;
  expected: ReturnType<typeof springDashpotImpact>;
}

function pairImpact(e: number, fraction: number, clipped = true): Measured {
  const sim = simulate(headOnPair({ restitution: e, fraction, speed: 1 }), { allowPull: !clipped });
  const { contactStart, contactEnd } = runThroughImpact(sim);
  const m = sim.discs.mass[0] / 2; // effective mass of two equal discs
  const expected = springDashpotImpact(m, K, dampingRatioFromRestitution(e), 2, clipped);
  return { restitution: (sim.discs.velX[1] - sim.discs.velX[0]) / 2, duration: contactEnd - contactStart, dt: sim.dt, omega: Math.sqrt(K / m), expected };
}

function wallImpact(e: number, fraction: number, clipped = true): Measured {
  const sim = simulate(discOnFloor({ restitution: e, fraction, speed: 1 }), { allowPull: !clipped });
  const { contactStart, contactEnd } = runThroughImpact(sim);
  const expected = springDashpotImpact(sim.discs.mass[0], K, dampingRatioFromRestitution(e), 1, clipped);
  const omega = Math.sqrt(K / sim.discs.mass[0]);
  return { restitution: sim.discs.velY[0] / 1, duration: contactEnd - contactStart, dt: sim.dt, omega, expected };
}

const FRACTIONS = [0.1, 0.05, 0.025, 0.0125];

describe.each([
  ['disc-disc', pairImpact],
  ['disc-wall', wallImpact],
] as const)('%s head-on impact', (_label, impact) => {
  it('elastic (e = 1): restitution 1 and duration pi sqrt(m/K); error of second order in dt', () => {
    const runs = FRACTIONS.map((f) => impact(1, f));
    for (const r of runs) {
      // Overlap duration is resolved to a step: the first and last contact steps each lie within dt of the exact.
      expect(Math.abs(r.duration - r.expected.overlapDuration)).toBeLessThanOrEqual(2 * r.dt);
    }
    const errors = runs.map((r) => Math.abs(r.restitution - 1));
    // Central differences are second order for a conservative force; the impact starts exactly at a step.
    const order = convergenceOrder(runs.map((r) => r.dt), errors);
    expect(order).toBeGreaterThan(1.7);
    expect(order).toBeLessThan(2.5);
    expect(errors[errors.length - 1]).toBeLessThan(1e-4);
  });

  it.each([0.8, 0.5, 0.2])('e = %s with the no-pull clip: restitution of the clipped oscillator, first order in dt', (e) => {
    const runs = FRACTIONS.map((f) => impact(e, f));
    const exact = runs[0].expected;
    // physics.md: the clip makes the measured restitution differ from e; the exact clipped value is larger.
    expect(exact.restitution).toBeGreaterThan(e);
    for (const r of runs) {
      expect(Math.abs(r.duration - exact.overlapDuration)).toBeLessThanOrEqual(2 * r.dt);
    }
    const errors = runs.map((r) => Math.abs(r.restitution - exact.restitution));
    // The dashpot reads the velocity at t - dt/2 (docs/model-decisions.md): an O(dt) lag, so first order.
    const order = convergenceOrder(runs.map((r) => r.dt), errors);
    expect(order).toBeGreaterThan(0.7);
    expect(order).toBeLessThan(1.4);
    // Bound of the lag: the dashpot impulse is off by at most c dt/2 times the velocity change v0 (1 + e), i.e.
    // the restitution by beta w0 dt (1 + e), with c/m = 2 beta w0.
    const beta = dampingRatioFromRestitution(e);
    runs.forEach((r, k) => expect(errors[k]).toBeLessThan(beta * r.omega * r.dt * (1 + e)));
  });

  it.each([0.8, 0.5, 0.2])('e = %s without the clip (the contact may pull): restitution e, within an O(dt) bound', (e) => {
    const runs = FRACTIONS.map((f) => impact(e, f, false));
    for (const r of runs) {
      expect(r.expected.restitution).toBeCloseTo(e, 12);
      expect(Math.abs(r.duration - r.expected.overlapDuration)).toBeLessThanOrEqual(2 * r.dt);
    }
    const errors = runs.map((r) => Math.abs(r.restitution - e));
    // No clean slope here: at the end of an unclipped contact the force is the dashpot's pull c v_exit, a jump
    // that the last step catches at a fraction of dt that varies irregularly with dt. The error is bounded by
    // the lag bound above plus one step of that pull, c v_exit dt / m = 2 beta w0 dt e: O(dt) with a
    // phase-dependent constant, so each run is held to the bound instead of a fitted order.
    const beta = dampingRatioFromRestitution(e);
    runs.forEach((r, k) => expect(errors[k]).toBeLessThan(beta * r.omega * r.dt * (1 + 3 * e)));
  });
});

describe('restitution without the clip equals e exactly (the dashpot of eq. 24 is exact for the linear spring)', () => {
  it('the unclipped closed form returns e; the clipped one is larger by the known amount', () => {
    for (const e of [0.9, 0.5, 0.1]) {
      const beta = dampingRatioFromRestitution(e);
      expect(springDashpotImpact(1, 1e6, beta, 1, false).restitution).toBeCloseTo(e, 12);
      expect(springDashpotImpact(1, 1e6, beta, 1, true).restitution).toBeGreaterThan(e);
    }
  });
});
