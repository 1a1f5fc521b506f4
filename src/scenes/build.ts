/**
 * Scene -> the initial bodies: discs from every particle group in order (ids 0..N-1), materials by index, walls.
 * The generators follow `docs/model-decisions.md` to the letter (draw order, expressions, comparisons), so that
 * the NumPy reference builds bit-identical discs from the same seed.
 */
import { Mulberry32 } from './rng.ts';
import { MOTION_FIXED, MOTION_FREE, MOTION_MEMBER, MOTION_PRESCRIBED } from './motion.ts';
import { SceneError } from './errors.ts';
import type { Material, Scene } from './schema.ts';
import { assemblyReport, boxArea, drawGradedRadii, gradingBound, type AssemblyReport } from './grading.ts';
import { spatialOrder } from './spatial-order.ts';
import { clumpGeometry, type ClumpGeometry } from './clump.ts';


export interface DiscSpec {
  count: number;
  x: Float64Array;
  y: Float64Array;
  radius: Float64Array;
  angle: Float64Array;
  vx: Float64Array;
  vy: Float64Array;
  spin: Float64Array;
  /** Index into `materialNames`. */
  material: Int32Array;
  /** MOTION_FREE | MOTION_FIXED | MOTION_PRESCRIBED. */
  motion: Uint8Array;
  /** The discs' applied loads (N), or null in a scene without loads. */
  load: { x: Float64Array; y: Float64Array } | null;
}

/**
 * The scene's clumps (docs/model-decisions.md "Clumps"), clump b's members the discs first[b] .. first[b] +
 * size[b] - 1 (motion MOTION_MEMBER). Per clump: centre of mass, angle, velocity and spin at t = 0 (the velocities
 * those at -dt/2), the union's area (m^2) and polar moment about the centre (m^4); per disc: its clump (-1: none),
 * its offset from the centre in the body frame (m) and its reach |o_k| + r_k (m).
 */
export interface ClumpSpec {
  count: number;
  first: Int32Array;
  size: Int32Array;
  x: Float64Array;
  y: Float64Array;
  angle: Float64Array;
  vx: Float64Array;
  vy: Float64Array;
  spin: Float64Array;
  area: Float64Array;
  polar: Float64Array;
  clump: Int32Array;
  offsetX: Float64Array;
  offsetY: Float64Array;
  reach: Float64Array;
}

export interface BuiltScene {
  materialNames: string[];
  materials: Material[];
  discs: DiscSpec;
  /** Wall material index per wall, in scene order. */
  wallMaterial: Int32Array;
  /** One report per grading group: its count, achieved porosity and grading beside the targets. */
  assemblies: AssemblyReport[];
  /** The radius expansions of the grading groups with a target porosity (discs first .. first + to.length - 1). */
  growth: Growth[];
  /** The clumps, or null in a scene without any. */
  clumps: ClumpSpec | null;
}

/** Discs that grow from `from` to `to` over the first `steps` steps (docs/model-decisions.md "Graded assemblies"). */
export interface Growth {
  first: number;
  from: Float64Array;
  to: Float64Array;
  steps: number;
}

/** The scene's particle count; `graded` gives each grading group's drawn radii (else its upper bound counts). */
export function countParticles(scene: Scene, graded?: Map<number, GradedRadii>): number {
  let n = 0;
  scene.particles.forEach((group, g) => {
    if (group.kind === 'list') n += group.discs.length;
    else if (group.kind === 'random') n += group.count;
    else if (group.kind === 'grading') n += graded?.get(g)?.radii.length ?? gradingBound(group);
    else if (group.kind === 'clump') for (const c of group.clumps) n += c.members.length;
    else if (group.kind === 'randomClump') n += group.count * group.template.length;
    else n += group.rows * group.columns;
  });
  return n;
}

/** Uniform hash grid of already placed discs, for the exact no-overlap test of random placement. */
class PlacementGrid {
  private readonly cells = new Map<string, number[]>();

  constructor(private readonly cellSize: number, private readonly discs: DiscSpec) {}

  private key(cx: number, cy: number): string {
    return `${cx},${cy}`;
  }

  add(id: number): void {
    const k = this.key(Math.floor(this.discs.x[id] / this.cellSize), Math.floor(this.discs.y[id] / this.cellSize));
    const cell = this.cells.get(k);
    if (cell) cell.push(id);
    else this.cells.set(k, [id]);
  }

  /** True when a disc (x, y, r) overlaps no placed disc: (x - x_k)^2 + (y - y_k)^2 >= (r + r_k)^2 for all k. */
  isFree(x: number, y: number, r: number): boolean {
    const cx = Math.floor(x / this.cellSize);
    const cy = Math.floor(y / this.cellSize);
    const { x: px, y: py, radius } = this.discs;
    for (let ox = -1; ox <= 1; ox++) {
      for (let oy = -1; oy <= 1; oy++) {
        const cell = this.cells.get(this.key(cx + ox, cy + oy));
        if (!cell) continue;
        for (const k of cell) {
          const dx = x - px[k];
          const dy = y - py[k];
          const sum = r + radius[k];
          if (dx * dx + dy * dy < sum * sum) return false;
        }
      }
    }
    return true;
  }
}

function largestRadius(scene: Scene, graded: Map<number, GradedRadii>): number {
  let rmax = 0;
  scene.particles.forEach((group, g) => {
    if (group.kind === 'list') for (const d of group.discs) rmax = Math.max(rmax, d.radius);
    else if (group.kind === 'random') rmax = Math.max(rmax, group.radius[1]);
    else if (group.kind === 'grading') {
      const { radii, scale } = graded.get(g)!;
      if (radii.length > 0) rmax = Math.max(rmax, radii[0], radii[0] * scale);
    } else if (group.kind === 'clump') {
      for (const c of group.clumps) for (const m of c.members) rmax = Math.max(rmax, m.radius);
    } else if (group.kind === 'randomClump') {
      for (const m of group.template) rmax = Math.max(rmax, group.scale[1] * m.radius);
    } else rmax = Math.max(rmax, group.radius);
  });
  return rmax;
}

/** A grading group's radii (sorted, largest first), placement scale c, and its generator after the radii. */
interface GradedRadii {
  radii: Float64Array;
  scale: number;
  rng: Mulberry32;
}

/** Radii bin by bin from the curve (docs/model-decisions.md "Graded assemblies"), then sorted largest first. */
function gradedRadii(group: Extract<Scene['particles'][number], { kind: 'grading' }>): GradedRadii {
  const rng = new Mulberry32(group.seed);
  const drawn = drawGradedRadii(group, () => rng.next());
  // Array.prototype.sort is stable: equal radii keep their drawn order.
  drawn.sort((p, q) => q - p);
  let area = 0;
  for (const r of drawn) area += Math.PI * r * r;
  const scale = group.porosity === undefined ? 1 : Math.sqrt(((1 - group.placementPorosity) * boxArea(group.box)) / area);
  return { radii: Float64Array.from(drawn), scale, rng };
}

/**
 * The whole scene's random placement may try at most this many positions (all groups together): a hostile file
 * (a million discs in a box that fits ten, with a million attempts each) is refused in seconds instead of hanging.
 */
export const MAX_PLACEMENT_ATTEMPTS = 1e8;

/**
 * A `random` or `grading` group of at least this many discs is renumbered in spatial order once the scene is placed
 * (docs/model-decisions.md "Numbering of large generated groups"): past a few thousand discs the state outgrows a
 * core's L2 cache, and a contact's two discs should sit close in the arrays.
 */
export const SPATIAL_NUMBERING_MIN = 4096;

/** A generated group's discs first .. end - 1 renumbered by `order` (position m takes the disc at first + order[m]),
 *  every per-disc array with them, and its expansion's radii. */
function renumber(discs: DiscSpec, first: number, order: Int32Array, growth: Growth | null): void {
  const fields: (Float64Array | Int32Array | Uint8Array)[] = [discs.x, discs.y, discs.radius, discs.angle, discs.vx, discs.vy, discs.spin, discs.material, discs.motion];
  if (discs.load) fields.push(discs.load.x, discs.load.y);
  for (const field of fields) {
    const old = field.slice(first, first + order.length);
    for (let m = 0; m < order.length; m++) field[first + m] = old[order[m]];
  }
  if (growth) {
    const from = growth.from, to = growth.to;
    growth.from = Float64Array.from(order, (k) => from[k]);
    growth.to = Float64Array.from(order, (k) => to[k]);
  }
}

export function buildScene(scene: Scene): BuiltScene {
  const materialNames = Object.keys(scene.materials);
  const materials = materialNames.map((name) => scene.materials[name]);
  const materialIndex = new Map(materialNames.map((name, i) => [name, i]));
  const graded = new Map<number, GradedRadii>();
  scene.particles.forEach((group, g) => { if (group.kind === 'grading') graded.set(g, gradedRadii(group)); });
  const n = countParticles(scene, graded);
  const discs: DiscSpec = {
    count: n,
    x: new Float64Array(n),
    y: new Float64Array(n),
    radius: new Float64Array(n),
    angle: new Float64Array(n),
    vx: new Float64Array(n),
    vy: new Float64Array(n),
    spin: new Float64Array(n),
    material: new Int32Array(n),
    motion: new Uint8Array(n),
    load: null,
  };
  const needsGrid = scene.particles.some((g) => g.kind === 'random' || g.kind === 'grading' || g.kind === 'randomClump');
  const grid = needsGrid ? new PlacementGrid(2 * largestRadius(scene, graded), discs) : null;
  const assemblies: AssemblyReport[] = [];
  const growth: Growth[] = [];
  /** The random and grading groups' id ranges, with a grading group's expansion, for the spatial numbering. */
  const generated: { first: number; end: number; growth: Growth | null }[] = [];
  let id = 0;
  let attempts = 0;
  let clumps: ClumpSpec | null = null;
  /** One clump whose centre of mass is at (x, y), its members' discs at t = 0 from the body (rigid motion). */
  const addClump = (
    c: ClumpSpec, geometry: ClumpGeometry, members: readonly { radius: number }[], scale: number, x: number, y: number,
    theta: number, motion: { vx: number; vy: number; spin: number }, material: number,
  ) => {
    const b = c.count++;
    c.first[b] = id;
    c.size[b] = members.length;
    c.x[b] = x;
    c.y[b] = y;
    c.angle[b] = theta;
    c.vx[b] = motion.vx;
    c.vy[b] = motion.vy;
    c.spin[b] = motion.spin;
    c.area[b] = geometry.area;
    c.polar[b] = geometry.polar;
    const co = Math.cos(theta), si = Math.sin(theta);
    members.forEach((m, k) => {
      const ox = geometry.offsetX[k], oy = geometry.offsetY[k];
      const rx = co * ox - si * oy, ry = si * ox + co * oy;
      c.clump[id] = b;
      c.offsetX[id] = ox;
      c.offsetY[id] = oy;
      c.reach[id] = geometry.reach[k];
      discs.angle[id] = theta;
      discs.motion[id] = MOTION_MEMBER;
      put(x + rx, y + ry, scale * m.radius, material, motion.vx - motion.spin * ry, motion.vy + motion.spin * rx, motion.spin);
    });
  };
  const put = (x: number, y: number, r: number, material: number, vx: number, vy: number, spin: number) => {
    discs.x[id] = x;
    discs.y[id] = y;
    discs.radius[id] = r;
    discs.material[id] = material;
    discs.vx[id] = vx;
    discs.vy[id] = vy;
    discs.spin[id] = spin;
    grid?.add(id);
    id++;
  };

  /**
   * Random sequential placement of one disc of radius r in `box` (docs/model-decisions.md "Random placement"): up
   * to maxAttempts draws of x then y, the first free position kept; the scene's attempts are budgeted.
   */
  const place = (
    r: number, box: readonly [number, number, number, number], rng: Mulberry32, maxAttempts: number,
    at: { g: number; k: number; of: number; what: string; advice: string }, material: number,
    motion: { vx: number; vy: number; spin: number },
  ) => {
    const [xmin, ymin, xmax, ymax] = box;
    for (let attempt = 0; attempt < maxAttempts; attempt++) {
      if (++attempts > MAX_PLACEMENT_ATTEMPTS) {
        throw SceneError.at(`particles.${at.g}`, `${at.what} placement needs more than ${MAX_PLACEMENT_ATTEMPTS} attempts in all (placed ${at.k} of ${at.of} discs of this group): ${at.advice}`);
      }
      const x = xmin + r + (xmax - xmin - 2 * r) * rng.next();
      const y = ymin + r + (ymax - ymin - 2 * r) * rng.next();
      if (grid!.isFree(x, y, r)) {
        put(x, y, r, material, motion.vx, motion.vy, motion.spin);
        return;
      }
    }
    throw SceneError.at(`particles.${at.g}`, `could place only ${at.k} of ${at.of} discs without overlap in ${maxAttempts} attempts each: ${at.advice}`);
  };

  scene.particles.forEach((group, g) => {
    const groupMaterial = materialIndex.get(group.material)!;
    if (group.kind === 'list') {
      for (const d of group.discs) {
        const motion = d.motion === 'fixed' ? MOTION_FIXED : d.motion === 'prescribed' ? MOTION_PRESCRIBED : MOTION_FREE;
        const material = d.material === undefined ? groupMaterial : materialIndex.get(d.material)!;
        discs.angle[id] = d.angle;
        discs.motion[id] = motion;
        if (d.load !== undefined) {
          discs.load ??= { x: new Float64Array(n), y: new Float64Array(n) };
          discs.load.x[id] = d.load[0];
          discs.load.y[id] = d.load[1];
        }
        if (motion === MOTION_FIXED) put(d.x, d.y, d.radius, material, 0, 0, 0);
        else put(d.x, d.y, d.radius, material, d.vx, d.vy, d.spin);
      }
    } else if (group.kind === 'grading') {
      const { radii, scale, rng } = graded.get(g)!;
      const first = id;
      const advice = 'raise placementPorosity or enlarge the box';
      for (let k = 0; k < radii.length; k++) {
        const r = group.porosity === undefined ? radii[k] : scale * radii[k];
        place(r, group.box, rng, group.maxAttempts, { g, k, of: radii.length, what: 'graded', advice }, groupMaterial, group);
      }
      // Radius expansion: the discs start at r' and grow to their true radii in the run's first steps.
      const grow = group.porosity === undefined ? null : { first, from: discs.radius.slice(first, id), to: radii, steps: group.expansionSteps ?? 2000 };
      if (grow) growth.push(grow);
      generated.push({ first, end: id, growth: grow });
      assemblies.push(assemblyReport(g, group, radii));
    } else if (group.kind === 'random') {
      generated.push({ first: id, end: id + group.count, growth: null });
      const rng = new Mulberry32(group.seed);
      const [rmin, rmax] = group.radius;
      for (let k = 0; k < group.count; k++) {
        const r = rmin + (rmax - rmin) * rng.next();
        place(r, group.box, rng, group.maxAttempts, { g, k, of: group.count, what: 'random', advice: 'enlarge the box or lower the count' }, groupMaterial, group);
      }
    } else if (group.kind === 'clump' || group.kind === 'randomClump') {
      clumps ??= emptyClumps(countClumps(scene), n);
      if (group.kind === 'clump') {
        for (const c of group.clumps) {
          const geometry = clumpGeometry(c.members);
          const co = Math.cos(c.angle), si = Math.sin(c.angle);
          const x = c.x + (co * geometry.centreX - si * geometry.centreY);
          const y = c.y + (si * geometry.centreX + co * geometry.centreY);
          addClump(clumps, geometry, c.members, 1, x, y, c.angle, c, groupMaterial);
        }
      } else {
        const rng = new Mulberry32(group.seed);
        const [smin, smax] = group.scale;
        const [xmin, ymin, xmax, ymax] = group.box;
        const members = group.template;
        const size = members.length;
        const mx = new Float64Array(size), my = new Float64Array(size), mr = new Float64Array(size);
        for (let k = 0; k < group.count; k++) {
          const s = smin + (smax - smin) * rng.next();
          const theta = 6.283185307179586 * rng.next();
          const geometry = clumpGeometry(members, s);
          let reach = 0;
          for (const q of geometry.reach) if (q > reach) reach = q;
          for (let m = 0; m < size; m++) mr[m] = s * members[m].radius;
          let placed = false;
          for (let attempt = 0; attempt < group.maxAttempts && !placed; attempt++) {
            if (++attempts > MAX_PLACEMENT_ATTEMPTS) {
              throw SceneError.at(`particles.${g}`, `clump placement needs more than ${MAX_PLACEMENT_ATTEMPTS} attempts in all (placed ${k} of ${group.count} clumps of this group): enlarge the box or lower the count`);
            }
            const x = xmin + reach + (xmax - xmin - 2 * reach) * rng.next();
            const y = ymin + reach + (ymax - ymin - 2 * reach) * rng.next();
            memberCentres(geometry, x, y, theta, mx, my);
            placed = true;
            for (let m = 0; m < size && placed; m++) placed = grid!.isFree(mx[m], my[m], mr[m]);
            if (placed) addClump(clumps, geometry, members, s, x, y, theta, group, groupMaterial);
          }
          if (!placed) throw SceneError.at(`particles.${g}`, `could place only ${k} of ${group.count} clumps without overlap in ${group.maxAttempts} attempts each: enlarge the box or lower the count`);
        }
      }
    } else {
      const r = group.radius;
      const [x0, y0] = group.origin;
      const hex = group.kind === 'hexagonal';
      const rowPitch = hex ? Math.sqrt(3) * r : 2 * r;
      for (let a = 0; a < group.rows; a++) {
        const shift = hex && a % 2 === 1 ? r : 0;
        for (let b = 0; b < group.columns; b++) {
          put(x0 + 2 * r * b + shift, y0 + rowPitch * a, r, groupMaterial, group.vx, group.vy, group.spin);
        }
      }
    }
  });

  for (const { first, end, growth: grow } of generated) {
    if (end - first < SPATIAL_NUMBERING_MIN) continue;
    // Strip width from the true radii (a grading group's expansion grows r' to r).
    const radius = grow ? grow.to : discs.radius.subarray(first, end);
    renumber(discs, first, spatialOrder(discs.x.subarray(first, end), discs.y.subarray(first, end), radius), grow);
  }

  const wallMaterial = Int32Array.from(scene.walls, (w) => materialIndex.get(w.material)!);
  return { materialNames, materials, discs, wallMaterial, assemblies, growth, clumps };
}

/** The number of clumps a scene describes. */
export function countClumps(scene: Scene): number {
  let n = 0;
  for (const group of scene.particles) {
    if (group.kind === 'clump') n += group.clumps.length;
    else if (group.kind === 'randomClump') n += group.count;
  }
  return n;
}

function emptyClumps(count: number, discs: number): ClumpSpec {
  const f = () => new Float64Array(count);
  return {
    count: 0, first: new Int32Array(count), size: new Int32Array(count), x: f(), y: f(), angle: f(), vx: f(), vy: f(), spin: f(),
    area: f(), polar: f(), clump: new Int32Array(discs).fill(-1), offsetX: new Float64Array(discs), offsetY: new Float64Array(discs), reach: new Float64Array(discs),
  };
}

/** The members' centres of a clump at (x, y) turned by theta (docs/model-decisions.md "Clumps", "Members"). */
function memberCentres(geometry: ClumpGeometry, x: number, y: number, theta: number, outX: Float64Array, outY: Float64Array): void {
  const co = Math.cos(theta), si = Math.sin(theta);
  for (let k = 0; k < outX.length; k++) {
    const ox = geometry.offsetX[k], oy = geometry.offsetY[k];
    outX[k] = x + (co * ox - si * oy);
    outY[k] = y + (si * ox + co * oy);
  }
}


