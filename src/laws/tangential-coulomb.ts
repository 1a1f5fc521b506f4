/**
 * Incremental Coulomb shear (physics.md eq. 8-10, 18). The stored, elastic shear force is a scalar along
 * t = (-n_y, n_x): trial F_s* = F_s_old - K_s v_s dt, then |F_s| <= mu K_n delta (the cap uses the elastic normal
 * force, as PFC's linear model does). History: 1 value per contact (F_s, N).
 */
export const COULOMB_HISTORY = 1;

/** F_s* = F_s_old - K_s du_s, with du_s = v_s dt (m). */
export function shearTrial(shearOld: number, ks: number, shearIncrement: number): number {
  return shearOld - ks * shearIncrement;
}

/** The trial force capped at +-cap (cap = mu K_n delta >= 0). The contact slides when the result differs. */
export function coulombCap(trial: number, cap: number): number {
  if (trial > cap) return cap;
  if (trial < -cap) return -cap;
  return trial;
}
