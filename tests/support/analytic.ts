/** Closed forms the physics tests check against: the impact oscillator lives with the verification checks
 *  (src/verify/closed-forms.ts), which the page and `npm run verify` run too; the convergence fit is the tests'. */
export { springDashpotImpact, type ImpactSolution } from '../../src/verify/closed-forms.ts';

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
