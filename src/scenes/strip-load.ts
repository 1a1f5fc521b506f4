/**
 * The elastic solution for a uniform strip pressure on a half-plane (Flamant's line load integrated over the strip;
 * e.g. Poulos & Davis 1974, Elastic Solutions for Soil and Rock Mechanics, 2.3; Timoshenko & Goodier 1970, s. 36):
 * with theta_1, theta_2 the angles from the vertical at the point (x, z) (z depth below the surface) to the
 * strip's edges a < b, theta_1 = atan((x - a)/z), theta_2 = atan((x - b)/z),
 *   sigma_z = (p / pi) [(theta_1 - theta_2) + sin theta_1 cos theta_1 - sin theta_2 cos theta_2],
 * compression positive. It holds for any elastic moduli (a plane problem with given tractions), so it is the
 * homogeneous reference a layered pavement is compared with.
 */
export interface Strip {
  /** Edges (m) and pressure (Pa). */
  from: number;
  to: number;
  pressure: number;
}

/** sigma_z (Pa, compression positive) at (x, depth z > 0) under a set of strips; 0 at or above the surface. */
export function stripVerticalStress(strips: readonly Strip[], x: number, z: number): number {
  if (z <= 0) return 0;
  let sum = 0;
  for (const s of strips) {
    const t1 = Math.atan((x - s.from) / z), t2 = Math.atan((x - s.to) / z);
    sum += (s.pressure / Math.PI) * (t1 - t2 + Math.sin(t1) * Math.cos(t1) - Math.sin(t2) * Math.cos(t2));
  }
  return sum;
}

/** The mean of sigma_z over a circle (centre x, depth z, radius r): a midpoint rule on an n x n grid. */
export function stripVerticalStressInCircle(strips: readonly Strip[], x: number, z: number, r: number, n = 64): number {
  let sum = 0, count = 0;
  for (let i = 0; i < n; i++) {
    for (let j = 0; j < n; j++) {
      const dx = -r + (2 * r * (i + 0.5)) / n, dz = -r + (2 * r * (j + 0.5)) / n;
      if (dx * dx + dz * dz > r * r) continue;
      sum += stripVerticalStress(strips, x + dx, z + dz);
      count++;
    }
  }
  return sum / count;
}
