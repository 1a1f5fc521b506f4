/**
 * Linear normal law (physics.md eq. 17; seed eq. 4-7): F_n = K_n delta - c_n v_n, clipped at zero for an
 * unbonded contact (no pull). Compression positive; v_n > 0 is opening. Parameters: K_n in N/m (> 0), delta in m,
 * c_n in N s/m (>= 0), v_n in m/s. History: none.
 */
export function linearNormalForce(kn: number, delta: number, cn: number, vn: number): number {
  return clippedNormalForce(kn * delta, cn, vn);
}

/** Any elastic normal force (N) with its dashpot, clipped at zero for an unbonded contact: max(F_el - c_n v_n, 0). */
export function clippedNormalForce(elastic: number, cn: number, vn: number): number {
  const force = elastic - cn * vn;
  return force > 0 ? force : 0;
}

/** Series combination of two bodies' stiffnesses (seed eq. 6-7): K = k_i k_j / (k_i + k_j), N/m. */
export function seriesStiffness(ki: number, kj: number): number {
  return (ki * kj) / (ki + kj);
}
