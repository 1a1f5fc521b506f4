/**
 * Viscous contact damping (physics.md eq. 19-24): dashpots c = 2 beta sqrt(K m) in parallel with the springs,
 * beta from the restitution coefficient e in (0, 1]: beta = -ln e / sqrt(ln^2 e + pi^2) (the seed's eq. 24 drops
 * the minus). m = m_i m_j / (m_i + m_j), infinite mass for walls and driven discs. The shear dashpot acts only
 * while the contact sticks (PFC's rule: a sliding contact's shear force is the Coulomb cap). History: none.
 */
import type { Law } from './law.ts';

export const dampingViscous: Law = {
  role: 'damping',
  name: 'viscous',
  equation: 'c = 2 beta sqrt(K m), beta = -ln e/sqrt(ln^2 e + pi^2)  (physics.md eq. 19-24)',
  parameters: [{ name: 'restitution', unit: '-', range: '(0, 1]' }],
  historySize: 0,
  switch: 'viscous',
  enabledBy: { option: 'damping', value: 'viscous' },
};

export function dampingRatioFromRestitution(restitution: number): number {
  if (restitution >= 1) return 0;
  const logE = Math.log(restitution);
  return -logE / Math.sqrt(logE * logE + Math.PI * Math.PI);
}

/** c = 2 beta sqrt(K m): N s/m, from beta (-), K (N/m) and the effective mass m (kg). */
export function dashpotCoefficient(beta: number, stiffness: number, effectiveMass: number): number {
  return 2 * beta * Math.sqrt(stiffness * effectiveMass);
}

/**
 * The normal dashpot c_n on the normal law's damping stiffness.
 * @stage damping
 * @when viscous
 */
export function normalDashpot(dampingRatio: number, dampStiffness: number, effectiveMass: number, out: { cn: number }): void {
  out.cn = dashpotCoefficient(dampingRatio, dampStiffness, effectiveMass);
}

/**
 * The shear dashpot c_s on K_s.
 * @stage damping
 * @when viscous && coulomb
 */
export function shearDashpot(dampingRatio: number, ks: number, effectiveMass: number, out: { cs: number }): void {
  out.cs = dashpotCoefficient(dampingRatio, ks, effectiveMass);
}

/**
 * F_s = F_s,elastic - c_s v_s while sticking.
 * @stage shearDamping
 * @when viscous && coulomb
 */
export function shearDashpotForce(slides: number, elasticShear: number, cs: number, vs: number, out: { fs: number }): void {
  out.fs = slides !== 0 ? elasticShear : elasticShear - cs * vs;
}
