/**
 * The contact bond (physics.md "Contact bond", seed 3.2.3; docs/model-decisions.md "Bonds"): the bonded contact
 * itself, the linear law without the clip and without slip: F_n = K_n (delta - delta_0) - c_n v_n (it pulls),
 * F_s = F_s,old - K_s v_s dt - c_s v_s; it breaks when the pull -K_n (delta - delta_0) reaches the normal strength
 * or |F_s,elastic| the shear strength. delta_0 = min(overlap at t = 0, 0). Units: N/m, m, N, s. History: the
 * elastic shear force (N), kept in the bond store (a bond acts at any distance, not only as a contact).
 */
import type { Law } from './law.ts';

export const contactBond: Law = {
  role: 'bond',
  name: 'contact',
  equation: 'F_n = K_n (delta - delta_0) - c_n v_n; F_s = F_s,old - K_s v_s dt - c_s v_s; breaks at -K_n (delta - delta_0) >= F_c,n or |F_s| >= F_c,s  (seed 3.2.3)',
  parameters: [
    { name: 'normalStrength', unit: 'N', range: '> 0' },
    { name: 'shearStrength', unit: 'N', range: '> 0' },
  ],
  historySize: 1,
};

/** The results of `contactBondForces` in its `out` array, by index. */
export const BOND_FN = 0, BOND_FS = 1, BOND_ENERGY = 2, BOND_DASHPOT = 3, BOND_BREAKS = 4, BOND_OLD_SHEAR = 5;

/**
 * One step of contact bond b: writes F_n, F_s, the strain energy 1/2 K_n s^2 + F_s^2/(2 K_s) and the dashpots'
 * work (with the ledger), 0 / 1 (tension) / 2 (shear) for a break, and the stored shear force before the step.
 * `shear` is the bonds' stored shear force (index b); without a shear law `coulomb` is false and F_s = 0.
 */
export function contactBondForces(kn: number, ks: number, cn: number, cs: number, stretch: number, vn: number, vs: number, dt: number, coulomb: boolean, ledger: boolean, shear: Float64Array, b: number, normalStrength: number, shearStrength: number, out: Float64Array): void {
  const elastic = kn * stretch;
  const fn = elastic - cn * vn;
  let fs = 0, stored = 0, old = 0;
  if (coulomb) {
    old = shear[b];
    stored = old - ks * (vs * dt);
    shear[b] = stored;
    fs = stored - cs * vs;
  }
  let energy = 0, dashpot = 0;
  if (ledger) {
    energy = 0.5 * kn * stretch * stretch + (coulomb ? (stored * stored) / (2 * ks) : 0);
    dashpot = ((elastic - fn) * vn + (stored - fs) * vs) * dt;
  }
  let breaks = 0;
  if (-elastic >= normalStrength) breaks = 1;
  else if (coulomb && Math.abs(stored) >= shearStrength) breaks = 2;
  out[BOND_FN] = fn;
  out[BOND_FS] = fs;
  out[BOND_ENERGY] = energy;
  out[BOND_DASHPOT] = dashpot;
  out[BOND_BREAKS] = breaks;
  out[BOND_OLD_SHEAR] = old;
}
