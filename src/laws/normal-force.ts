/**
 * The normal force of an unbonded contact, whatever its normal law (physics.md eq. 17): the elastic force and its
 * dashpot, clipped at zero, F_n = max(F_el - c_n v_n, 0) (no pull; v_n > 0 opening), and the work the clip and
 * the dashpot take, (F_el - F_n) v_n dt. Compression positive. Units: N, N s/m, m/s, J.
 */

/** Any elastic normal force (N) with its dashpot, clipped at zero for an unbonded contact: max(F_el - c_n v_n, 0). */
export function clippedNormalForce(elastic: number, cn: number, vn: number): number {
  const force = elastic - cn * vn;
  return force > 0 ? force : 0;
}

/**
 * F_n; with `pull` (tests of the unclipped spring-dashpot only) F_el - c_n v_n unclipped. `springDashpot` keeps
 * this force for the dashpot's work when a later kernel of the stage adds to F_n (a cohesion's pull).
 * @stage force
 */
export function normalForce(elasticNormal: number, cn: number, vn: number, pull: boolean, out: { fn: number; springDashpot: number }): void {
  const force = pull ? elasticNormal - cn * vn : clippedNormalForce(elasticNormal, cn, vn);
  out.fn = force;
  out.springDashpot = force;
}

/**
 * The normal dashpot's (and the clip's) work of the step (J).
 * @stage ledger
 * @when ledger
 */
export function normalDashpotWork(elasticNormal: number, springDashpot: number, vn: number, dt: number, out: { dashpotWork: number }): void {
  out.dashpotWork += (elasticNormal - springDashpot) * vn * dt;
}
