/**
 * Rolling resistance (PFC's rrlinear; docs/model-decisions.md "Rolling resistance"): a moment on j (its opposite
 * on i) M_r = clip(M_r,old - k_r (w_j - w_i) dt, +-mu_r Rbar F_el), k_r = K_s Rbar^2, Rbar = R_i R_j/(R_i + R_j)
 * (R_i against a wall). Units: N m, rad/s, s. History: 1 value per contact (M_r, N m).
 */
import type { Law } from './law.ts';

export const rollingLinear: Law = {
  role: 'rolling',
  name: 'linear',
  equation: 'M_r = clip(M_r,old - K_s Rbar^2 (w_j - w_i) dt, +-mu_r Rbar F_el)  (PFC rrlinear; docs/model-decisions.md)',
  parameters: [{ name: 'rollingFriction', unit: '-', range: '>= 0' }],
  historySize: 1,
  switch: 'rolling',
  enabledBy: { option: 'rolling', value: 'linear' },
};

/**
 * The rolling moment on j, stored; its spring energy and the work of its slip (J). Arguments in the order of
 * reference/laws.py rolling_resistance (what makes k_r, the cap, the rotation, the stored moment).
 * @stage moment
 * @when rolling
 */
export function rollingMoment(ks: number, rbar: number, rollingFriction: number, elasticNormal: number, dw: number, dt: number, history: Float64Array, h: number, ledger: boolean, out: { moment: number; strainEnergy: number; slipWork: number }): void {
  const kr = ks * rbar * rbar;
  const trial = history[h] - kr * dw * dt;
  const cap = rollingFriction * rbar * elasticNormal;
  const capped = trial > cap ? cap : trial < -cap ? -cap : trial;
  history[h] = capped;
  out.moment = capped;
  if (ledger && kr > 0) {
    out.strainEnergy += (capped * capped) / (2 * kr);
    if (capped !== trial) out.slipWork += (Math.abs(capped) * Math.abs(trial - capped)) / kr;
  }
}
