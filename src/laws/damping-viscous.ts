/**
 * Viscous contact damping (physics.md eq. 19-24): dashpots c = 2 beta sqrt(K m) in parallel with the springs,
 * beta from the restitution coefficient e in (0, 1]: beta = -ln e / sqrt(ln^2 e + pi^2) (the seed's eq. 24 drops
 * the minus). m = m_i m_j / (m_i + m_j), infinite mass for walls and driven discs. History: none.
 */
export function dampingRatioFromRestitution(restitution: number): number {
  if (restitution >= 1) return 0;
  const logE = Math.log(restitution);
  return -logE / Math.sqrt(logE * logE + Math.PI * Math.PI);
}

/** c = 2 beta sqrt(K m): N s/m, from beta (-), K (N/m) and the effective mass m (kg). */
export function dashpotCoefficient(beta: number, stiffness: number, effectiveMass: number): number {
  return 2 * beta * Math.sqrt(stiffness * effectiveMass);
}
