/**
 * Closed forms the physics tests check against.
 *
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

/** Least-squares slope of log(error) against log(dt): the observed order of convergence. */
export function convergenceOrder(dts: number[], errors: number[]): number {
  const x = dts.map(Math.log);
  const y = errors.map(Math.log);
  const mx = x.reduce((s, v) => s + v, 0) / x.length;
  const my = y.reduce((s, v) => s + v, 0) / y.length;
  let sxy = 0, sxx = 0;
  for (let k = 0; k < x.length; k++) { sxy += (x[k] - mx) * (y[k] - my); sxx += (x[k] - mx) ** 2; }
  return sxy / sxx;
}
