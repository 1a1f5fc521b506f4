/**
 * Constant cohesion (docs/model-decisions.md "Cohesion"): wet sand's capillary bridges, at their simplest. While
 * two bodies overlap (delta > 0) a pull F_c acts on the contact, whatever the overlap, and none once they part:
 *   F_n = max(F_el - c_n v_n, 0) - F_c,   F_c = min(F_c,i, F_c,j)   (material `cohesion`, N; a wall's material too)
 * A capillary bridge between two grains pulls about 2 pi R gamma cos(theta) at contact whatever its volume
 * (Willett et al. 2000, for spheres), so a constant is the law's first term; the bridge beyond contact (its rupture
 * distance) is left out. Its potential is U = -F_c delta (continuous at delta = 0, so the ledger closes), booked
 * with the strain energy. The Coulomb cap stays mu F_el (the spring's force, as PFC's linear model). A free pair
 * at rest settles at delta = F_c / K_n. History: none. Units: N, m, J.
 */
import type { Law } from './law.ts';

export const cohesionConstant: Law = {
  role: 'cohesion',
  name: 'constant',
  equation: 'F_n = max(F_el - c_n v_n, 0) - F_c while delta > 0; U = -F_c delta  (docs/model-decisions.md "Cohesion")',
  parameters: [{ name: 'cohesion', unit: 'N', range: '>= 0', pair: { combine: 'min', missing: 0 } }],
  historySize: 0,
  switch: 'constantCohesion',
  enabledBy: { option: 'cohesion', value: 'constant' },
};

/**
 * The pull on a contact, and its potential -F_c delta with the strain energy (J).
 * @stage force
 * @when constantCohesion
 * @after normalForce
 */
export function cohesionPull(cohesion: number, delta: number, ledger: boolean, out: { fn: number; strainEnergy: number }): void {
  out.fn -= cohesion;
  if (ledger) out.strainEnergy -= cohesion * delta;
}
