/**
 * The Burgers contact (physics.md "Burgers", seed eq. 66 and table 1; docs/model-decisions.md "Burgers contacts"):
 * per direction a Maxwell element (K_m, C_m) in series with a Kelvin element (K_k, C_k), the dashpots integrated
 * by the trapezoid rule as PFC's Burger's model does. Units: N/m, N s/m, m, N, s. History: 4 values per contact
 * (the normal force F_n, the Kelvin displacements u_kn and u_ks, the overlap of the last step), and the shear
 * force in the Coulomb law's slot when the scene has one. A contact between two Burgers materials uses it in
 * place of the normal, damping and rolling laws (docs/model-decisions.md "Burgers contacts").
 */
import type { Law } from './law.ts';

export const normalBurgers: Law = {
  role: 'normal',
  name: 'burgers',
  equation: "per direction Maxwell (K_m, C_m) + Kelvin (K_k, C_k) in series, trapezoid dashpots: F' = (du + (1 - B/A) u_k + Dd F)/Cc  (seed eq. 66; PFC Burger's model; for the pairs of materials that both give `burgers`)",
  parameters: [
    { name: 'burgers.normal/shear.maxwellStiffness', unit: 'N/m', range: '> 0' },
    { name: 'burgers.normal/shear.maxwellViscosity', unit: 'N s/m', range: '> 0' },
    { name: 'burgers.normal/shear.kelvinStiffness', unit: 'N/m', range: '> 0' },
    { name: 'burgers.normal/shear.kelvinViscosity', unit: 'N s/m', range: '> 0' },
  ],
  historySize: 4,
  // on for a scene with Burgers materials (a pair of two of them uses it): the engine sets the switch
  switch: 'burgers',
};

/** Creep displacement (m) under a constant force F (N) after time t (s): the inverse of seed eq. 66. */
export function burgersCreep(force: number, t: number, km: number, cm: number, kk: number, ck: number): number {
  return force * (1 / km + t / cm + (1 - Math.exp((-t * kk) / ck)) / kk);
}

/**
 * One step of one direction: from the force F and Kelvin displacement u_k at the last step and the displacement
 * increment du, the new force (before any cap) F' = (du + (1 - B/A) u_k + Dd F) / Cc.
 */
export function burgersForce(force: number, kelvin: number, du: number, h: number, km: number, cm: number, kk: number, ck: number): number {
  const a = 1 + (kk * h) / (2 * ck);
  const b = 1 - (kk * h) / (2 * ck);
  const cc = h / (2 * ck * a) + 1 / km + h / (2 * cm);
  const dd = 1 / km - h / (2 * ck * a) - h / (2 * cm);
  return (du + (1 - b / a) * kelvin + dd * force) / cc;
}

/** The new Kelvin displacement u_k' = (B u_k + h/(2 C_k) (F' + F)) / A, with F' the force as finally kept. */
export function burgersKelvin(kelvin: number, next: number, force: number, h: number, kk: number, ck: number): number {
  const a = 1 + (kk * h) / (2 * ck);
  const b = 1 - (kk * h) / (2 * ck);
  return (b * kelvin + (h / (2 * ck)) * (next + force)) / a;
}

/** Energy stored in the two springs (J): F^2 / (2 K_m) + K_k u_k^2 / 2. */
export function burgersEnergy(force: number, kelvin: number, km: number, kk: number): number {
  return (force * force) / (2 * km) + 0.5 * kk * kelvin * kelvin;
}

/**
 * One step of Burgers contact at overlap delta and slip velocity v_s: the normal direction (clipped at 0, no
 * pull), then with a shear law the shear direction (for G = -F_s, capped at mu F_n). `history` from `h` holds
 * F_n, u_kn, u_ks and the last overlap; `hs` is the Coulomb law's index (the stored shear force), -1 without one.
 * Writes into `out`: F_n, F_s (applied, N), strain energy (J), dissipated work of the step (J), 1 if it slid.
 * `par` holds the pair's parameters from offset `o`: normal K_m, C_m, K_k, C_k, then shear.
 */
export function burgersStep(history: Float64Array, h: number, hs: number, par: Float64Array, o: number, delta: number, vs: number, dt: number, friction: number, ledger: boolean, out: Float64Array): void {
  const km = par[o], cm = par[o + 1], kk = par[o + 2], ck = par[o + 3];
  const fOld = history[h], ukOld = history[h + 1];
  const du = delta - history[h + 3];
  let fn = burgersForce(fOld, ukOld, du, dt, km, cm, kk, ck);
  if (fn < 0) fn = 0;
  const uk = burgersKelvin(ukOld, fn, fOld, dt, kk, ck);
  history[h] = fn;
  history[h + 1] = uk;
  history[h + 3] = delta;
  let strain = 0, dissipated = 0;
  if (ledger) {
    const before = burgersEnergy(fOld, ukOld, km, kk);
    strain = burgersEnergy(fn, uk, km, kk);
    dissipated = 0.5 * (fOld + fn) * du - (strain - before);
  }
  let fs = 0, slid = 0;
  if (hs >= 0) {
    const kms = par[o + 4], cms = par[o + 5], kks = par[o + 6], cks = par[o + 7];
    const gOld = -history[hs], usOld = history[h + 2];
    const dus = vs * dt;
    let g = burgersForce(gOld, usOld, dus, dt, kms, cms, kks, cks);
    const cap = friction * fn;
    if (g > cap) { g = cap; slid = 1; } else if (g < -cap) { g = -cap; slid = 1; }
    const us = burgersKelvin(usOld, g, gOld, dt, kks, cks);
    history[hs] = -g;
    history[h + 2] = us;
    fs = -g;
    if (ledger) {
      const before = burgersEnergy(gOld, usOld, kms, kks);
      const after = burgersEnergy(g, us, kms, kks);
      strain += after;
      dissipated += 0.5 * (gOld + g) * dus - (after - before);
    }
  }
  out[0] = fn;
  out[1] = fs;
  out[2] = strain;
  out[3] = dissipated;
  out[4] = slid;
}
