/**
 * Incremental Coulomb shear (physics.md eq. 8-10, 18). The stored, elastic shear force is a scalar along
 * t = (-n_y, n_x): trial F_s* = F_s,old - K_s v_s dt, then |F_s| <= cap = mu F_el (the normal law writes the cap:
 * mu K_n delta for the linear law, as PFC's linear model does). History: 1 value per contact (F_s, N).
 */
import type { Law } from './law.ts';

export const tangentialCoulomb: Law = {
  role: 'tangential',
  name: 'coulomb',
  equation: 'F_s = clip(F_s,old - K_s v_s dt, +-mu F_el)  (physics.md eq. 8-10)',
  parameters: [
    { name: 'shearStiffness', unit: 'N/m', range: '> 0' },
    { name: 'friction', unit: '-', range: '>= 0' },
  ],
  historySize: 1,
  switch: 'coulomb',
  enabledBy: { option: 'tangential', value: 'coulomb' },
};

/** The trial force capped at +-cap (cap >= 0). The contact slides when the result differs. */
export function coulombCap(trial: number, cap: number): number {
  if (trial > cap) return cap;
  if (trial < -cap) return -cap;
  return trial;
}

/**
 * The elastic shear force, stored; whether it slid; F_s before any dashpot. Arguments in the order of
 * reference/laws.py tangential_coulomb_capped (K_s, cap, v_s, the stored force, dt).
 * @stage tangential
 * @when coulomb
 */
export function coulombShear(ks: number, cap: number, vs: number, history: Float64Array, h: number, dt: number, out: { elasticShear: number; trialShear: number; slides: number; fs: number }): void {
  const trial = history[h] - ks * (vs * dt);
  const elastic = trial > cap ? cap : trial < -cap ? -cap : trial;
  history[h] = elastic;
  out.trialShear = trial;
  out.elasticShear = elastic;
  out.slides = elastic !== trial ? 1 : 0;
  out.fs = elastic;
}

/**
 * Energy: the spring's F_s^2/(2 K_s), the shear dashpot's work (F_s,elastic - F_s) v_s dt, and the work of
 * sliding |F_s| |F_s* - F_s| / K_s (J).
 * @stage tangentialLedger
 * @when coulomb && ledger
 */
export function coulombLedger(ks: number, elasticShear: number, trialShear: number, fs: number, slides: number, vs: number, dt: number, out: { strainEnergy: number; dashpotWork: number; slipWork: number }): void {
  if (ks > 0) {
    out.strainEnergy += (elasticShear * elasticShear) / (2 * ks);
    out.dashpotWork += (elasticShear - fs) * vs * dt;
    if (slides !== 0) out.slipWork += (Math.abs(elasticShear) * Math.abs(trialShear - elasticShear)) / ks;
  }
}
