/**
 * Hertz-Mindlin (physics.md eq. 12-15; docs/model-decisions.md "Hertz-Mindlin"): the 3D sphere formulas that
 * PFC2D uses, applied to discs. With R* = 2 Rbar = 2 R_i R_j/(R_i + R_j) (2 R_i against a wall), G and nu the
 * means of the two bodies', A = 2 G sqrt(2 R*) / (3 (1 - nu)):
 *   F_el = A delta^(3/2)      (the secant stiffness k_n = A sqrt(delta))
 *   K_t  = 3/2 A sqrt(delta)  (the tangent stiffness: damping and the critical time step use it)
 *   K_s  = 2 (3 G^2 (1 - nu) R*)^(1/3) / (2 - nu) * F_el^(1/3)
 * Parameters: G in Pa (> 0), nu in [0, 0.5), R* and delta in m. History: the overlap of the last step (m), which
 * the critical time step reads (the shear force is the Coulomb law's).
 */
import type { Law } from './law.ts';

export const normalHertz: Law = {
  role: 'normal',
  name: 'hertz',
  equation: 'F_el = A delta^(3/2), A = 2 G sqrt(2 R*)/(3 (1 - nu)); K_s = 2 (3 G^2 (1-nu) R*)^(1/3)/(2-nu) F_el^(1/3)  (physics.md eq. 12-15)',
  parameters: [
    { name: 'shearModulus', unit: 'Pa', range: '> 0' },
    { name: 'poissonRatio', unit: '-', range: '[0, 0.5)' },
  ],
  historySize: 1,
  switch: 'hertz',
  enabledBy: { option: 'normal', value: 'hertz' },
};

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

/**
 * F_el, the tangent stiffness K_t for the dashpot, K_s (with a shear law), and the overlap kept for dt_crit.
 * `hertzCoefficient` and `mindlinCoefficient` are the pair tables of the two functions above.
 * @stage normal
 * @when hertz
 */
export function hertzNormal(hertzCoefficient: number, mindlinCoefficient: number, rbar: number, delta: number, coulomb: boolean, history: Float64Array, h: number, out: { elasticNormal: number; dampStiffness: number; ks: number }): void {
  const rStar = 2 * rbar;
  const a = hertzCoefficient * Math.sqrt(2 * rStar);
  const root = Math.sqrt(delta);
  const elastic = a * delta * root;
  out.elasticNormal = elastic;
  out.dampStiffness = 1.5 * a * root;
  if (coulomb) out.ks = mindlinCoefficient * Math.cbrt(rStar * elastic);
  history[h] = delta;
}

/**
 * The Coulomb cap mu F_el (N).
 * @stage normal
 * @when hertz && coulomb
 */
export function hertzCap(friction: number, elasticNormal: number, out: { cap: number }): void {
  out.cap = friction * elasticNormal;
}

/**
 * Strain energy, the integral of F_el: 2/5 F_el delta (J).
 * @stage ledger
 * @when hertz && ledger
 */
export function hertzStrain(elasticNormal: number, delta: number, out: { strainEnergy: number }): void {
  out.strainEnergy += 0.4 * elasticNormal * delta;
}
