/**
 * A clump's geometry from its members (docs/model-decisions.md "Clumps"): the area, centre of mass and polar moment
 * of the union of the member discs, exact up to round-off by Green's theorem over the union's boundary, which is
 * made of the arcs of the member circles no other member covers. Rejected: inclusion-exclusion with lens areas
 * (exact only while no point lies in three members) and a quadrature (exact only in the limit). Pure numbers, no
 * engine: the loader's checks and the scene builder both use it.
 */

const TWO_PI = 2 * Math.PI;

export interface Member {
  x: number;
  y: number;
  radius: number;
}

/** The body a clump's members make: area (m^2), centre of mass in body coordinates (m), polar moment about it (m^4). */
export interface ClumpGeometry {
  area: number;
  centreX: number;
  centreY: number;
  polar: number;
  /** Per member: its offset from the centre of mass (body frame, m) and its reach |o_k| + r_k (m). */
  offsetX: Float64Array;
  offsetY: Float64Array;
  reach: Float64Array;
}

/**
 * The arcs of member k's circle that no other member covers, as [phi_1, phi_2, ...] pairs in [0, 2 pi], each
 * counter-clockwise. A member's covered intervals [alpha - beta, alpha + beta] are shifted to start in [0, 2 pi),
 * split where they pass 2 pi, sorted, merged, and the gaps kept (docs: any merge gives the same integrals).
 */
function freeArcs(x: ArrayLike<number>, y: ArrayLike<number>, r: ArrayLike<number>, k: number): number[] {
  const covered: [number, number][] = [];
  for (let j = 0; j < r.length; j++) {
    if (j === k) continue;
    const dx = x[j] - x[k], dy = y[j] - y[k];
    const d = Math.sqrt(dx * dx + dy * dy);
    if (d >= r[k] + r[j]) continue;
    const alpha = Math.atan2(dy, dx);
    const beta = Math.acos(Math.min(1, Math.max(-1, (d * d + r[k] * r[k] - r[j] * r[j]) / (2 * d * r[k]))));
    let start = (alpha - beta) % TWO_PI;
    if (start < 0) start += TWO_PI;
    const end = start + 2 * beta;
    if (end > TWO_PI) { covered.push([start, TWO_PI], [0, end - TWO_PI]); } else covered.push([start, end]);
  }
  covered.sort((p, q) => p[0] - q[0]);
  const arcs: number[] = [];
  let reached = 0;
  for (const [start, end] of covered) {
    if (start > reached) arcs.push(reached, start);
    if (end > reached) reached = end;
  }
  if (reached < TWO_PI) arcs.push(reached, TWO_PI);
  return arcs;
}

/**
 * Area, centre and polar moment of the union of discs (x_k, y_k, r_k), the formulas of docs/model-decisions.md
 * "Clumps" (A = 1/2 ∮ (x dy - y dx), S_x = ∮ x^2/2 dy, S_y = -∮ y^2/2 dx, J = ∮ (x^3/3 dy - y^3/3 dx) over the
 * free arcs); J is summed about the centre of mass (the arcs' centres shifted first), so nothing cancels.
 * The members must not lie within one another (the loader refuses that).
 */
export function clumpGeometry(members: readonly Member[], scale = 1): ClumpGeometry {
  const n = members.length;
  const x = Float64Array.from(members, (m) => scale * m.x);
  const y = Float64Array.from(members, (m) => scale * m.y);
  const r = Float64Array.from(members, (m) => scale * m.radius);
  const arcs = members.map((_, k) => freeArcs(x, y, r, k));
  let area = 0, sx = 0, sy = 0;
  for (let k = 0; k < n; k++) {
    const a = x[k], b = y[k], rk = r[k], list = arcs[k];
    for (let q = 0; q < list.length; q += 2) {
      const p1 = list[q], p2 = list[q + 1];
      const span = p2 - p1;
      const s1 = Math.sin(p1), s2 = Math.sin(p2), c1 = Math.cos(p1), c2 = Math.cos(p2);
      const dSin = s2 - s1, dCos = c2 - c1, dSin2 = Math.sin(2 * p2) - Math.sin(2 * p1);
      area += 0.5 * (rk * rk * span + a * rk * dSin - b * rk * dCos);
      sx += 0.5 * (a * a * rk * dSin + a * rk * rk * (span + dSin2 / 2) + rk * rk * rk * ((s2 - s2 * s2 * s2 / 3) - (s1 - s1 * s1 * s1 / 3)));
      sy += 0.5 * (-b * b * rk * dCos + b * rk * rk * (span - dSin2 / 2) + rk * rk * rk * ((c2 * c2 * c2 / 3 - c2) - (c1 * c1 * c1 / 3 - c1)));
    }
  }
  const centreX = sx / area, centreY = sy / area;
  const offsetX = new Float64Array(n), offsetY = new Float64Array(n), reach = new Float64Array(n);
  let polar = 0;
  for (let k = 0; k < n; k++) {
    const a = x[k] - centreX, b = y[k] - centreY, rk = r[k], list = arcs[k];
    offsetX[k] = a;
    offsetY[k] = b;
    reach[k] = Math.sqrt(a * a + b * b) + rk;
    const r2 = rk * rk, r3 = r2 * rk, r4 = r2 * r2;
    for (let q = 0; q < list.length; q += 2) {
      const p1 = list[q], p2 = list[q + 1];
      const span = p2 - p1;
      const s1 = Math.sin(p1), s2 = Math.sin(p2), c1 = Math.cos(p1), c2 = Math.cos(p2);
      const dSin = s2 - s1, dCos = c2 - c1;
      const dSin2 = Math.sin(2 * p2) - Math.sin(2 * p1), dSin4 = Math.sin(4 * p2) - Math.sin(4 * p1);
      const sinCube = (s2 - s2 * s2 * s2 / 3) - (s1 - s1 * s1 * s1 / 3);
      const cosCube = (c2 * c2 * c2 / 3 - c2) - (c1 * c1 * c1 / 3 - c1);
      polar += (a * a * a * rk * dSin + 3 * a * a * r2 * (span / 2 + dSin2 / 4) + 3 * a * r3 * sinCube
        - b * b * b * rk * dCos + 3 * b * b * r2 * (span / 2 - dSin2 / 4) + 3 * b * r3 * cosCube
        + r4 * (3 * span / 4 + dSin4 / 16)) / 3;
    }
  }
  return { area, centreX, centreY, polar, offsetX, offsetY, reach };
}

/** The clump's reach about its centre of mass, max_k (|o_k| + r_k) (m). */
export function clumpReach(members: readonly Member[], scale = 1): number {
  let reach = 0;
  for (const q of clumpGeometry(members, scale).reach) if (q > reach) reach = q;
  return reach;
}

/** The first member [k, j] (k != j) that lies within another, d + r_k <= r_j at `scale`; null when none does. */
export function memberInside(members: readonly Member[], scale = 1): [number, number] | null {
  for (let k = 0; k < members.length; k++) {
    for (let j = 0; j < members.length; j++) {
      if (j === k) continue;
      const dx = scale * members[j].x - scale * members[k].x, dy = scale * members[j].y - scale * members[k].y;
      if (Math.sqrt(dx * dx + dy * dy) + scale * members[k].radius <= scale * members[j].radius) return [k, j];
    }
  }
  return null;
}
