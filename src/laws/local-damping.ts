/**
 * PFC's local damping (physics.md, seed eq. 54-59): per component F_d = -alpha sign(v) |F|, with F the sum of
 * contact and body forces at t and v the latest velocity (t - dt/2); sign(0) = 0. alpha in [0, 1). History: none.
 */
export function localDampingForce(alpha: number, force: number, velocity: number): number {
  if (velocity > 0) return -alpha * Math.abs(force);
  if (velocity < 0) return alpha * Math.abs(force);
  return 0;
}
