/**
 * PFC's local damping (physics.md, seed eq. 54-59): per component F_d = -alpha sign(v) |F|, with F the sum of
 * contact and body forces at t and v the latest velocity (t - dt/2); sign(0) = 0. alpha in [0, 1). History: none.
 * A body law (it acts on a disc's total force, not on a contact): the integrator calls it.
 */
import type { Law } from './law.ts';

export const localDamping: Law = {
  role: 'local',
  name: 'local',
  equation: 'F_d = -alpha sign(v) |F|  (seed eq. 54-59)',
  parameters: [{ name: 'localDamping', unit: '-', range: '[0, 1)' }],
  historySize: 0,
};

export function localDampingForce(alpha: number, force: number, velocity: number): number {
  if (velocity > 0) return -alpha * Math.abs(force);
  if (velocity < 0) return alpha * Math.abs(force);
  return 0;
}
