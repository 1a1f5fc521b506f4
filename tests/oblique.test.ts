// Oblique impact of a disc on a floor with Coulomb friction, no damping, against its closed-form rebound.
//
// Closed form (derived for this model; docs/model-decisions.md): a disc (I = m R^2/2) hits the floor at normal
// speed v_n with contact-point slip u0, K_s = K_n/3, so the tangential mode of the sticking contact,
// w_t = sqrt(K_s (1/m + R^2/I)) = sqrt(3 K_s/m), equals the normal one, w_n = sqrt(K_n/m). Both springs then
// load in phase: the ratio of the elastic shear force to its cap mu K_n delta is constant, u0/(3 mu v_n).
//  - sticking throughout (u0 < 3 mu v_n): the slip reverses, u' = -u0 (half a tangential period);
//  - sliding throughout (u0 > 3 mu v_n): the friction impulse is mu times the normal impulse 2 m v_n, so
//    u' = u0 - 6 mu v_n.
// Either way the tangential impulse J gives dv_t = -J/m and R dw = -2J/m, with J = m (u0 - u')/3.
// The closed form takes the lever arm as R; the model's is R - delta/2 (eq. 28). At v_n = 0.01 m/s the peak
// overlap is v_n sqrt(m/K) = 1.25e-5 m = 0.00125 R, so the arm differs by under 0.07 %.
import { describe, expect, it } from 'vitest';
import { discOnFloor } from '../src/scenes/library.ts';
import { runThroughImpact, simulate } from './support/run.ts';

const R = 0.01;
const MU = 0.5;

const VN = 0.01;

function rebound(u0: number, fraction: number) {
  const sim = simulate(discOnFloor({ tangential: 'coulomb', friction: MU, restitution: 1, tangentialSpeed: u0, speed: VN, fraction, radius: R }));
  runThroughImpact(sim);
  return { vx: sim.discs.velX[0], vy: sim.discs.velY[0], spin: sim.discs.angVel[0], dt: sim.dt, mass: sim.discs.mass[0] };
}

function expected(u0: number, vn: number) {
  const uExit = u0 < 3 * MU * vn ? -u0 : u0 - 6 * MU * vn;
  const j = (u0 - uExit) / 3; // J/m
  // The floor's contact point of a disc moving in +x with spin w slips at u = v_x + w R (the point is below).
  return { vx: u0 - j, spin: -(2 * j) / R, uExit };
}

describe('oblique impact with friction (disc on a floor, K_s = K_n/3)', () => {
  it.each([
    ['sticking', 0.006],
    ['sliding', 0.03],
  ])('%s regime (u0 = %s m/s, v_n = 0.01 m/s, mu = 0.5): tangential velocity and spin after the impact', (_regime, u0) => {
    const want = expected(u0, VN);
    const errors: number[] = [];
    for (const f of [0.04, 0.02, 0.01]) {
      const got = rebound(u0, f);
      // Normal rebound of the undamped contact: v_n' = v_n to second order in dt (see the head-on tests).
      expect(Math.abs(got.vy - VN)).toBeLessThan(1e-3 * VN);
      errors.push(Math.abs(got.vx - want.vx) + Math.abs(got.spin - want.spin) * R);
    }
    // Tolerance: 0.5 % of u0, several times the lever-arm effect (0.07 %) and the O(dt) error of the discrete
    // impact at these resolutions (about 100 to 400 steps per contact).
    for (const err of errors) expect(err).toBeLessThan(0.005 * u0);
  });
});
