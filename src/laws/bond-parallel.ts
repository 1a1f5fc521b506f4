/**
 * The parallel bond (physics.md "Parallel bond"; Potyondy & Cundall 2004; docs/model-decisions.md "Bonds"): a beam
 * of half-width Rb = lambda min(R_i, R_j), area A = 2 Rb T, moment of inertia I = 2/3 Rb^3 T, in parallel with the
 * ordinary contact. Incremental: Fb_n += kb_n A (-v_n dt), Fb_s -= kb_s A v_s dt, Mb -= kb_n I (w_j - w_i) dt; it
 * breaks when sigma = -Fb_n/A + |Mb| Rb/I reaches the tensile strength or tau = |Fb_s|/A the shear strength.
 * Units: Pa/m (stiffness per area), m, N, N m, Pa. History: Fb_n, Fb_s, Mb, kept in the bond store.
 */
import type { Law } from './law.ts';
import { BOND_BREAKS, BOND_ENERGY, BOND_FN, BOND_FS } from './bond-contact.ts';

export const parallelBond: Law = {
  role: 'bond',
  name: 'parallel',
  equation: 'Fb_n += kb_n A (-v_n dt); Fb_s -= kb_s A v_s dt; Mb -= kb_n I (w_j - w_i) dt; breaks at -Fb_n/A + |Mb| Rb/I >= sigma_c or |Fb_s|/A >= tau_c  (Potyondy & Cundall 2004)',
  parameters: [
    { name: 'normalStiffness', unit: 'Pa/m', range: '> 0' },
    { name: 'shearStiffness', unit: 'Pa/m', range: '> 0' },
    { name: 'tensileStrength', unit: 'Pa', range: '> 0' },
    { name: 'shearStrength', unit: 'Pa', range: '> 0' },
    { name: 'radiusMultiplier', unit: '-', range: '> 0' },
  ],
  historySize: 3,
};

/** The bond's moment Mb (N m) in `out` of `parallelBondForces`, after the contact bond's indices. */
export const BOND_MOMENT = 6;

/**
 * One step of parallel bond b: updates the stored Fb_n, Fb_s, Mb (arrays `normal`, `shear`, `moment` at b) and
 * writes F_n, F_s, Mb, the beam's strain energy (with the ledger) and 0 / 1 (tension) / 2 (shear) for a break.
 */
export function parallelBondForces(normal: Float64Array, shear: Float64Array, moment: Float64Array, b: number, area: number, inertia: number, halfWidth: number, kbn: number, kbs: number, tensileStrength: number, shearStrength: number, vn: number, vs: number, dw: number, dt: number, ledger: boolean, out: Float64Array): void {
  const fn = normal[b] + kbn * area * (-vn * dt);
  const fs = shear[b] - kbs * area * (vs * dt);
  const mb = moment[b] - kbn * inertia * (dw * dt);
  normal[b] = fn;
  shear[b] = fs;
  moment[b] = mb;
  out[BOND_ENERGY] = ledger ? (fn * fn) / (2 * kbn * area) + (fs * fs) / (2 * kbs * area) + (mb * mb) / (2 * kbn * inertia) : 0;
  const sigma = -fn / area + (Math.abs(mb) * halfWidth) / inertia;
  out[BOND_BREAKS] = sigma >= tensileStrength ? 1 : Math.abs(fs) / area >= shearStrength ? 2 : 0;
  out[BOND_FN] = fn;
  out[BOND_FS] = fs;
  out[BOND_MOMENT] = mb;
}
