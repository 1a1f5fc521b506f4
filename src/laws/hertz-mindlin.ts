/**
 * Hertz-Mindlin (physics.md eq. 12-15; docs/model-decisions.md "Hertz-Mindlin"): the 3D sphere formulas that
 * PFC2D uses, applied to discs. With R* = 2 R_i R_j/(R_i + R_j) (2 R_i against a wall), G and nu the means of the
 * two bodies', A = 2 G sqrt(2 R*) / (3 (1 - nu)):
 *   F_el = A delta^(3/2)      (the secant stiffness k_n = A sqrt(delta))
 *   K_t  = 3/2 A sqrt(delta)  (the tangent stiffness: damping and the critical time step use it)
 *   K_s  = 2 (3 G^2 (1 - nu) R*)^(1/3) / (2 - nu) * F_el^(1/3)
 * Parameters: G in Pa (> 0), nu in [0, 0.5), R* and delta in m. History: the shear force, as the Coulomb law.
 */

/** 2 G / (3 (1 - nu)) (Pa), so that A = it * sqrt(2 R*). */
export function hertzCoefficient(shearModulus: number, poissonRatio: number): number {
  return (2 * shearModulus) / (3 * (1 - poissonRatio));
}

/** 2 (3 G^2 (1 - nu))^(1/3) / (2 - nu), so that K_s = it * (R* F_el)^(1/3). */
export function mindlinCoefficient(shearModulus: number, poissonRatio: number): number {
  return (2 * Math.cbrt(3 * shearModulus * shearModulus * (1 - poissonRatio))) / (2 - poissonRatio);
}

/** The effective radius R* = 2 R_i R_j / (R_i + R_j) of two discs (m). */
export function hertzRadius(ri: number, rj: number): number {
  return (2 * ri * rj) / (ri + rj);
}
