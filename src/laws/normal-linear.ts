/**
 * Linear normal law (physics.md eq. 17; seed eq. 4-7): F_el = K_n delta, with K_n = k_ni k_nj/(k_ni + k_nj) in
 * series (the pair table normalStiffness). The dashpot acts on K_n; the Coulomb cap of the shear law is
 * mu K_n delta (PFC's linear model: the elastic normal force). Units: N/m, m, N. History: none.
 */
import type { Law } from './law.ts';

export const normalLinear: Law = {
  role: 'normal',
  name: 'linear',
  equation: 'F_el = K_n delta; K_n = k_ni k_nj/(k_ni + k_nj)  (physics.md eq. 17, seed 4-7)',
  parameters: [{ name: 'normalStiffness', unit: 'N/m', range: '> 0' }],
  historySize: 0,
  switch: 'linear',
  enabledBy: { option: 'normal', value: 'linear' },
};

/** Series combination of two bodies' stiffnesses (seed eq. 6-7): K = k_i k_j / (k_i + k_j), N/m. */
export function seriesStiffness(ki: number, kj: number): number {
  return (ki * kj) / (ki + kj);
}

/**
 * The pair's stiffnesses: K_n, the stiffness the dashpot uses (K_n), K_s, and mu K_n (the Coulomb cap per metre
 * of overlap, so that the cap is (mu K_n) delta, as PFC rounds it).
 * @stage normal
 * @when !hertz
 */
export function linearStiffness(normalStiffness: number, shearStiffness: number, friction: number, out: { kn: number; dampStiffness: number; ks: number; capPerOverlap: number }): void {
  out.kn = normalStiffness;
  out.dampStiffness = normalStiffness;
  out.ks = shearStiffness;
  out.capPerOverlap = friction * normalStiffness;
}

/**
 * F_el = K_n delta.
 * @stage normal
 * @when !hertz
 */
export function linearNormal(kn: number, delta: number, out: { elasticNormal: number }): void {
  out.elasticNormal = kn * delta;
}

/**
 * The Coulomb cap mu K_n delta (N).
 * @stage normal
 * @when !hertz && coulomb
 */
export function linearCap(capPerOverlap: number, delta: number, out: { cap: number }): void {
  out.cap = capPerOverlap * delta;
}

/**
 * Strain energy 1/2 K_n delta^2 = 1/2 F_el delta (J).
 * @stage ledger
 * @when !hertz && ledger
 */
export function linearStrain(elasticNormal: number, delta: number, out: { strainEnergy: number }): void {
  out.strainEnergy += 0.5 * elasticNormal * delta;
}
