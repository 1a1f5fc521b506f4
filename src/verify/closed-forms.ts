/**
 * Closed forms of the verification checks (src/verify/checks.ts), the physics tests and the speed-against-error
 * study: what a disc or a pair of discs does in the cases with an exact answer for this model (physics.md).
 */

/**
 * Linear spring-dashpot impact (the normal contact of physics.md eq. 17 between two bodies closing at v0, with
 * effective mass m, stiffness K, damping ratio beta): the overlap obeys m delta'' + c delta' + K delta = 0 with
 * delta(0) = 0, delta'(0) = v0, so delta(t) = v0/wd e^{-a t} sin(wd t), a = beta w0, wd = w0 sqrt(1 - beta^2).
 * Without clipping the contact lasts pi/wd and restitution is exp(-beta pi / sqrt(1 - beta^2)) = e.
 * With the no-pull clip the force K delta + c delta' reaches zero at t* < pi/wd; from then on the bodies fly
 * apart at delta'(t*) with no force (physics.md: "the clipped oscillator has an exact answer too").
 */
export interface ImpactSolution {
  /** Time the contact force acts (s). */
  forceDuration: number;
  /** Time the bodies overlap (s): to delta = 0 again. */
  overlapDuration: number;
  /** Exit relative speed over entry speed. */
  restitution: number;
  /** Largest overlap (m). */
  peakOverlap: number;
}

export function springDashpotImpact(mass: number, stiffness: number, beta: number, v0: number, clipped: boolean): ImpactSolution {
  const w0 = Math.sqrt(stiffness / mass);
  const a = beta * w0;
  const wd = w0 * Math.sqrt(1 - beta * beta);
  const delta = (t: number) => (v0 / wd) * Math.exp(-a * t) * Math.sin(wd * t);
  const rate = (t: number) => (v0 / wd) * Math.exp(-a * t) * (wd * Math.cos(wd * t) - a * Math.sin(wd * t));
  // Peak overlap where delta' = 0: tan(wd t) = wd / a.
  const tPeak = Math.atan2(wd, a) / wd;
  if (!clipped) {
    return { forceDuration: Math.PI / wd, overlapDuration: Math.PI / wd, restitution: Math.exp((-a * Math.PI) / wd), peakOverlap: delta(tPeak) };
  }
  // Force F = K delta + c delta' (c = 2 a m) changes sign in (tPeak, pi/wd): bisection to round-off.
  const force = (t: number) => stiffness * delta(t) + 2 * a * mass * rate(t);
  let lo = tPeak;
  let hi = Math.PI / wd;
  if (a === 0) lo = hi;
  for (let k = 0; k < 200 && hi - lo > 1e-18 * hi; k++) {
    const mid = 0.5 * (lo + hi);
    if (force(mid) > 0) lo = mid;
    else hi = mid;
  }
  const tStar = 0.5 * (lo + hi);
  const exitRate = rate(tStar);
  return {
    forceDuration: tStar,
    overlapDuration: tStar + delta(tStar) / -exitRate,
    restitution: -exitRate / v0,
    peakOverlap: delta(tPeak),
  };
}

/**
 * Oblique impact of a disc (I = m R^2 / 2) on a wall with Coulomb friction, no damping, K_s = K_n / 3 (tests/oblique.test.ts
 * derives it): the tangential and normal modes of the contact share one frequency, so the contact sticks throughout
 * when the contact point's slip u0 < 3 mu v_n (the slip reverses: u' = -u0) and slides throughout otherwise
 * (u' = u0 - 6 mu v_n). The tangential impulse J = m (u0 - u') / 3 gives v_t' = u0 - J/m and R w' = -2 J/m
 * (the contact point below a disc moving in +x with spin w slips at v_t + w R). Returns v_t' (m/s) and w' (rad/s).
 */
export function obliqueRebound(u0: number, vn: number, mu: number, radius: number): { tangential: number; spin: number; sticking: boolean } {
  const sticking = u0 < 3 * mu * vn;
  const uExit = sticking ? -u0 : u0 - 6 * mu * vn;
  const j = (u0 - uExit) / 3;
  return { tangential: u0 - j, spin: (-2 * j) / radius, sticking };
}

/**
 * A disc released from rest on a slope of angle theta: it rolls without slip when mu >= tan(theta) / 3, with
 * a = 2/3 g sin(theta); it slides otherwise, with a = g (sin(theta) - mu cos(theta)) and spin rate
 * 2 mu g cos(theta) / R; without friction it slides at g sin(theta). Returns the speed (m/s) after t seconds.
 */
export function inclineSpeed(theta: number, mu: number, g: number, t: number): number {
  if (mu >= Math.tan(theta) / 3) return (2 / 3) * g * Math.sin(theta) * t;
  return g * (Math.sin(theta) - mu * Math.cos(theta)) * t;
}
