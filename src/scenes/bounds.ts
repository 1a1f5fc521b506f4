/**
 * Physical bounds (docs/scene-format.md "Physical bounds"): what the schema's per-number bounds cannot see, checked
 * over the whole scene by the loader (parseScene), before a disc is placed. Every number in range can still make a scene that float64 cannot
 * compute (radius 1e-100: a moment of inertia of 1e-397 kg m^2 is 0, so dt = 0) or that no machine can hold (a skin
 * of 1e100 m: every pair a candidate). Both loaders apply the same rules, in this order, and the first broken one
 * refuses the scene with its field and the numbers.
 */
import { SceneError } from './errors.ts';
import type { Scene } from './schema.ts';
import { gradingBound } from './grading.ts';

/** Largest over smallest radius of a scene. */
export const MAX_RADIUS_RATIO = 1e4;
/** The scene's extent (largest |coordinate| of its discs, walls, domain and periods) over its smallest radius. */
export const MAX_EXTENT_RATIO = 1e8;
/** Masses (kg) and moments of inertia (kg m^2) lie in [MIN_BODY, MAX_BODY]: normal float64 with room to spare. */
export const MIN_BODY = 1e-300;
export const MAX_BODY = 1e300;
/** The least time step a scene may have (s): the engines refuse a smaller one when they set it at load. */
export const MIN_TIME_STEP = 1e-290;
/** The estimate of the contact lists, bonds and disc state above which a scene is refused (bytes). */
export const MAX_CONTACT_MEMORY = 2 * 1024 ** 3;
/** Bytes per candidate pair (pair ids, forces, shear history, the grid's share), per bond, per disc: estimates. */
export const BYTES_PER_PAIR = 128;
export const BYTES_PER_BOND = 256;
export const BYTES_PER_DISC = 512;
/** The densest packing of discs, pi / (2 sqrt 3): the area fraction the estimate assumes everywhere. */
export const DENSEST_PACKING = Math.PI / (2 * Math.sqrt(3));

/** A group's radii in brief: count, sum, sum of squares, least, largest (m), and its densities' range. */
export interface GroupRadii {
  count: number;
  sum: number;
  sumSquares: number;
  min: number;
  max: number;
  /** Each disc's radius with its material's density, for the mass bounds: the extremes are enough. */
  bodies: [radius: number, density: number, path: string][];
}

/** A group's radii, from the scene alone (nothing drawn or placed yet). */
export function groupRadii(scene: Scene, g: number): GroupRadii {
  const group = scene.particles[g];
  const density = (m: string) => scene.materials[m]?.density ?? 1;
  const at = `particles.${g}`;
  if (group.kind === 'list') {
    const out: GroupRadii = { count: 0, sum: 0, sumSquares: 0, min: Infinity, max: 0, bodies: [] };
    // per material, its least and its largest disc: the lightest and the heaviest bodies are among them
    const extremes = new Map<string, [number, number]>();
    group.discs.forEach((d, k) => {
      out.count++;
      out.sum += d.radius;
      out.sumSquares += d.radius * d.radius;
      out.min = Math.min(out.min, d.radius);
      out.max = Math.max(out.max, d.radius);
      const m = d.material ?? group.material;
      const e = extremes.get(m);
      if (e === undefined) extremes.set(m, [k, k]);
      else {
        if (d.radius < group.discs[e[0]].radius) e[0] = k;
        if (d.radius > group.discs[e[1]].radius) e[1] = k;
      }
    });
    for (const [m, ends] of extremes) for (const k of new Set(ends)) out.bodies.push([group.discs[k].radius, density(m), `${at}.discs.${k}.radius`]);
    return out;
  }
  const rho = density(group.material);
  if (group.kind === 'random') {
    const [a, b] = group.radius;
    const n = group.count;
    return { count: n, sum: (n * (a + b)) / 2, sumSquares: (n * (a * a + a * b + b * b)) / 3, min: Math.min(a, b), max: Math.max(a, b),
      bodies: [[a, rho, `${at}.radius`], [b, rho, `${at}.radius`]] };
  }
  if (group.kind === 'grading') {
    // before the radii are drawn: its bound on the count, radii as if uniform between the curve's ends' halves
    const [a, b] = [group.curve[0][0] / 2, group.curve[group.curve.length - 1][0] / 2];
    const n = gradingBound(group);
    return { count: n, sum: (n * (a + b)) / 2, sumSquares: (n * (a * a + a * b + b * b)) / 3, min: a, max: b,
      bodies: [[a, rho, `${at}.curve`], [b, rho, `${at}.curve`]] };
  }
  if (group.kind === 'clump') {
    // its members as discs (docs/model-decisions.md "Clumps", "Physical bounds"): the least and the largest
    const out: GroupRadii = { count: 0, sum: 0, sumSquares: 0, min: Infinity, max: 0, bodies: [] };
    let least = '', largest = '';
    group.clumps.forEach((c, k) => c.members.forEach((m, j) => {
      out.count++;
      out.sum += m.radius;
      out.sumSquares += m.radius * m.radius;
      if (m.radius < out.min) { out.min = m.radius; least = `${at}.clumps.${k}.members.${j}.radius`; }
      if (m.radius > out.max) { out.max = m.radius; largest = `${at}.clumps.${k}.members.${j}.radius`; }
    }));
    if (out.count > 0) out.bodies.push([out.min, rho, least], [out.max, rho, largest]);
    return out;
  }
  if (group.kind === 'randomClump') {
    const [a, b] = group.scale;
    let sum = 0, sumSquares = 0, min = Infinity, max = 0;
    for (const m of group.template) {
      sum += m.radius;
      sumSquares += m.radius * m.radius;
      min = Math.min(min, a * m.radius);
      max = Math.max(max, b * m.radius);
    }
    const n = group.count;
    return { count: n * group.template.length, sum: (n * sum * (a + b)) / 2, sumSquares: (n * sumSquares * (a * a + a * b + b * b)) / 3, min, max,
      bodies: [[min, rho, `${at}.template`], [max, rho, `${at}.template`]] };
  }
  const n = group.rows * group.columns;
  const r = group.radius;
  return { count: n, sum: n * r, sumSquares: n * r * r, min: r, max: r, bodies: [[r, rho, `${at}.radius`]] };
}

/** m and I of a disc of radius r and density rho (physics.md "Bodies"). */
export function massAndInertia(scene: Scene, r: number, rho: number): [number, number] {
  if (scene.massModel === 'sphere') {
    const m = (4 / 3) * Math.PI * rho * r * r * r;
    return [m, 0.4 * m * r * r];
  }
  const m = rho * Math.PI * r * r * scene.thickness;
  return [m, 0.5 * m * r * r];
}

/** Largest |coordinate| the scene gives: disc extents (a group's box or lattice), walls, domain, periods. */
export function sceneExtent(scene: Scene): number {
  let e = 0;
  const see = (...v: number[]) => { for (const x of v) e = Math.max(e, Math.abs(x)); };
  for (const group of scene.particles) {
    if (group.kind === 'list') for (const d of group.discs) see(d.x - d.radius, d.x + d.radius, d.y - d.radius, d.y + d.radius);
    else if (group.kind === 'random' || group.kind === 'grading' || group.kind === 'randomClump') see(...group.box);
    else if (group.kind === 'clump') {
      for (const c of group.clumps) for (const m of c.members) {
        const e = Math.sqrt(m.x * m.x + m.y * m.y) + m.radius;
        see(c.x - e, c.x + e, c.y - e, c.y + e);
      }
    }
    else {
      const r = group.radius;
      const pitch = group.kind === 'hexagonal' ? Math.sqrt(3) * r : 2 * r;
      see(group.origin[0] - r, group.origin[0] + 2 * r * group.columns + r, group.origin[1] - r, group.origin[1] + pitch * (group.rows - 1) + r);
    }
  }
  for (const w of scene.walls) see(...w.from, ...w.to);
  if (scene.guards.domain) see(...scene.guards.domain);
  if (scene.periodic?.x) see(...scene.periodic.x);
  if (scene.periodic?.y) see(...scene.periodic.y);
  return e;
}

/**
 * Candidate pairs within a reach `s` beyond contact, estimated for the densest packing: disc i meets the discs
 * whose centres lie within R_i + 2 Rbar + s, DENSEST_PACKING (R_i + 2 Rbar + s)^2 / <R^2> of them; each pair
 * counted once.
 */
export function pairEstimate(count: number, sum: number, sumSquares: number, s: number): number {
  if (count === 0) return 0;
  const mean = sum / count;
  const c = 2 * mean + s;
  return (0.5 * DENSEST_PACKING * (sumSquares + 2 * c * sum + count * c * c)) / (sumSquares / count);
}

/** How many discs a scene places and the memory its state and contact lists take (bytes), estimated for the
 *  densest packing as checkPhysicalBounds does: the page asks before building a large one. */
export function sceneSize(scene: Scene): { discs: number; bytes: number } {
  let count = 0, sum = 0, sumSquares = 0;
  for (let g = 0; g < scene.particles.length; g++) {
    const q = groupRadii(scene, g);
    count += q.count; sum += q.sum; sumSquares += q.sumSquares;
  }
  return { discs: count, bytes: pairEstimate(count, sum, sumSquares, scene.neighbor.skin) * BYTES_PER_PAIR + count * BYTES_PER_DISC };
}

export function checkPhysicalBounds(scene: Scene): void {
  const groups = scene.particles.map((_, g) => groupRadii(scene, g));
  let count = 0;
  let sum = 0;
  let sumSquares = 0;
  let rmin = Infinity;
  let rmax = 0;
  for (const q of groups) {
    count += q.count;
    sum += q.sum;
    sumSquares += q.sumSquares;
    rmin = Math.min(rmin, q.min);
    rmax = Math.max(rmax, q.max);
  }
  if (count === 0) return;
  const refuse = (path: string, message: string): never => { throw SceneError.at(path, message); };
  for (const q of groups) {
    for (const [r, rho, path] of q.bodies) {
      const [m, inertia] = massAndInertia(scene, r, rho);
      const bad = (v: number) => !(v >= MIN_BODY && v <= MAX_BODY);
      if (bad(m) || bad(inertia)) {
        refuse(path, `a disc of radius ${r} m and density ${rho} kg/m^3 has mass ${m} kg and moment of inertia ${inertia} kg m^2: ` +
          `both must lie in [${MIN_BODY}, ${MAX_BODY}] for float64 to compute its motion (change the unit of length or mass)`);
      }
    }
  }
  if (rmax / rmin > MAX_RADIUS_RATIO) {
    refuse('particles', `the radii span ${rmin} to ${rmax} m, a ratio of ${(rmax / rmin).toPrecision(3)}: at most ${MAX_RADIUS_RATIO} ` +
      '(the time step is set by the smallest disc and the cell grid by the largest)');
  }
  const extent = sceneExtent(scene);
  if (extent / rmin > MAX_EXTENT_RATIO) {
    refuse('particles', `the scene reaches ${extent} m from the origin, ${(extent / rmin).toPrecision(3)} times its smallest radius ${rmin} m: at most ${MAX_EXTENT_RATIO} ` +
      '(positions so far out lose the digits an overlap needs)');
  }
  if (scene.neighbor.skin > rmax) {
    refuse('neighbor.skin', `${scene.neighbor.skin} m is more than the largest radius ${rmax} m: a skin beyond a radius only lengthens the candidate lists ` +
      '(0.1-0.5 of the mean radius is usual)');
  }
  let gap = -1;
  scene.bonds.forEach((bond, b) => {
    if (bond.gap > rmax) refuse(`bonds.${b}.gap`, `${bond.gap} m is more than the largest radius ${rmax} m: a bond joins discs that (nearly) touch`);
    gap = Math.max(gap, bond.gap);
  });
  const bytes = pairEstimate(count, sum, sumSquares, scene.neighbor.skin) * BYTES_PER_PAIR
    + (gap >= 0 ? pairEstimate(count, sum, sumSquares, gap) * BYTES_PER_BOND : 0) + count * BYTES_PER_DISC;
  if (bytes > MAX_CONTACT_MEMORY) {
    refuse('particles', `${count} discs with a skin of ${scene.neighbor.skin} m need about ${(bytes / 1024 ** 3).toFixed(2)} GiB for their contact lists` +
      `${gap >= 0 ? ', bonds' : ''} and state (estimated for the densest packing): more than the cap of ${MAX_CONTACT_MEMORY / 1024 ** 3} GiB; lower the count or the skin`);
  }
}
