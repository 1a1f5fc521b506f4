/**
 * Contact detection and the contact store (physics.md "Contact detection", seed 2.2).
 *
 * Broad phase: a cell grid per size class (a hierarchical grid; with radii within a factor 2, one class: the
 * plain cell list), cell size >= the class's largest contact range 2 R_max + skin, discs binned by a counting
 * sort into flat arrays. From it a Verlet list of candidate pairs is built: every disc pair (i < j)
 * closer than R_i + R_j + skin, and every disc-wall pair closer than R_i + skin. With skin 0 it is rebuilt every
 * step; with skin s > 0 only when a disc or a wall end has moved more than s/2 since the build (no pair can then
 * close a gap of more than s, so no contact is ever missed).
 *
 * The contact store is the candidate list itself, structure of arrays, in CSR form keyed by the ordered pair:
 * row i holds the partners j > i (or the walls) of disc i in ascending order. A slot's shear history persists
 * while the pair stays a candidate; at a rebuild it is carried over by merging the old and new sorted rows
 * (no hash map: the lookup costs a linear merge per rebuild, nothing per step). A slot whose pair is not in
 * contact has its history zeroed: an unbonded contact that opens is forgotten. The history is one array with a
 * stride, the sum of the active laws' history sizes (docs/implementation-notes.md "Data layout").
 */
import type { DiscState } from './discs.ts';
import type { WallState } from './walls.ts';
import { MOTION_FIXED, MOTION_FREE, MOTION_MEMBER, MOTION_PRESCRIBED, MOTION_REMOVED } from '../scenes/motion.ts';
import { historyOffset, type HistoryLayout, type Law } from '../laws/law.ts';
import { HEAP, type Allocator } from './memory.ts';

/** Candidate pairs of one kind (disc-disc or disc-wall), CSR by disc, with per-slot contact data. */
export class PairList {
  /** Row starts, length N + 1: the partners of disc i are slots rowStart[i] .. rowStart[i+1]-1. */
  rowStart: Int32Array;
  /** Partner index per slot: a disc j > i, or a wall index. */
  partner: Int32Array;
  /**
   * The contacts' history, `layout.stride` values per slot (slot k from k * stride): each active law's values
   * from its offset (src/laws/law.ts historyLayout), e.g. the Coulomb law's stored elastic shear force F_s (N),
   * the rolling moment M_r (N m), the Hertz law's last overlap (m). Carried over at a rebuild, zeroed when a
   * contact opens, without knowing which law a value belongs to.
   */
  history: Float64Array;
  readonly layout: HistoryLayout;
  /** Applied normal force F_n (N, compression positive) of the last step; 0 when not in contact. */
  normalForce: Float64Array;
  /** Applied shear force (N, along t) of the last step, dashpot included; 0 when not in contact. */
  shearForce: Float64Array;
  /** 1 when the pair was in contact at the last step. */
  active: Uint8Array;
  /** 1 when the contact slid at the last step. */
  sliding: Uint8Array;
  /** 1 for the slot of an intact contact bond, which the contact loop skips; length 0 without contact bonds. */
  bonded: Uint8Array;
  slotCount = 0;
  /** The discs whose rows are not empty, ascending, and how many (kept for the disc-wall list only). */
  rows: Int32Array = new Int32Array(0);
  rowCount = 0;
  capacity: number;
  readonly hasBondFlags: boolean;

  /** Where the arrays live (SHARED for a team of threads: src/engine/team.ts). */
  readonly alloc: Allocator;

  constructor(discCount: number, capacity: number, layout: HistoryLayout, hasBondFlags = false, alloc: Allocator = HEAP) {
    this.hasBondFlags = hasBondFlags;
    this.layout = layout;
    this.alloc = alloc;
    this.bonded = alloc.u8(hasBondFlags ? capacity : 0);
    this.capacity = capacity;
    this.rowStart = alloc.i32(discCount + 1);
    this.partner = alloc.i32(capacity);
    this.history = alloc.f64(layout.stride * capacity);
    this.normalForce = alloc.f64(capacity);
    this.shearForce = alloc.f64(capacity);
    this.active = alloc.u8(capacity);
    this.sliding = alloc.u8(capacity);
  }

  /** The offset of a law's history in a slot, -1 when the law is not active. */
  offsetOf(law: Law): number {
    return historyOffset(this.layout, law);
  }

  /** Value `index` of a law's history in slot k (tests and measurements; the loops index `history` directly). */
  historyValue(law: Law, k: number, index = 0): number {
    const o = this.offsetOf(law);
    return o < 0 ? 0 : this.history[k * this.layout.stride + o + index];
  }

  /** Zeroes slot k's history (a contact that opens, a bonded pair). */
  clearHistory(k: number): void {
    const stride = this.layout.stride;
    this.history.fill(0, k * stride, (k + 1) * stride);
  }

  /** An empty list with the same shape and a capacity of at least `capacity`, for double buffering. */
  sibling(capacity: number): PairList {
    return new PairList(this.rowStart.length - 1, Math.max(capacity, 16), this.layout, this.hasBondFlags, this.alloc);
  }
}

/**
 * Copies the history of each pair present in both `from` and `to` (rows sorted ascending) from `from` into `to`:
 * the `stride` history values and whether it was in contact (so a carried contact that then opens is forgotten
 * at once, as it would be without a skin). Pairs new in `to` start with zero history, not in contact.
 */
function carryHistory(from: PairList, to: PairList, discCount: number): void {
  const fromStart = from.rowStart;
  const toStart = to.rowStart;
  const fromPartner = from.partner;
  const toPartner = to.partner;
  const fromHistory = from.history;
  const toHistory = to.history;
  const fromActive = from.active;
  const toActive = to.active;
  const stride = to.layout.stride;
  for (let i = 0; i < discCount; i++) {
    let a = fromStart[i];
    const aEnd = fromStart[i + 1];
    for (let b = toStart[i], bEnd = toStart[i + 1]; b < bEnd; b++) {
      const j = toPartner[b];
      while (a < aEnd && fromPartner[a] < j) a++;
      const found = a < aEnd && fromPartner[a] === j;
      toActive[b] = found ? fromActive[a] : 0;
      for (let s = 0; s < stride; s++) toHistory[b * stride + s] = found ? fromHistory[a * stride + s] : 0;
    }
  }
}

/**
 * Size classes for a hierarchical grid (issue 6: polydispersity 1:50 must not make small discs slow): class k
 * holds the discs with R_max/2^(k+1) < R <= R_max/2^k, at most 8 classes (the last takes all smaller discs).
 * Each class has its own grid with cells sized to its own largest disc, so a cell of small discs holds a few
 * small discs, not hundreds; a disc looks for partners of every class in the cells its reach covers. With radii
 * within a factor 2 there is one class: the plain cell list.
 */
function sizeClasses(radius: Float64Array): { level: Int32Array; counts: number[]; largest: number[] } {
  let rmax = 0;
  for (let i = 0; i < radius.length; i++) if (radius[i] > rmax) rmax = radius[i];
  const level = new Int32Array(radius.length);
  let classes = 1;
  for (let i = 0; i < radius.length; i++) {
    let k = rmax > 0 ? Math.floor(Math.log2(rmax / radius[i])) : 0;
    if (k > 7) k = 7;
    if (k < 0) k = 0;
    level[i] = k;
    if (k + 1 > classes) classes = k + 1;
  }
  const counts = new Array<number>(classes).fill(0);
  const largest = new Array<number>(classes).fill(0);
  for (let i = 0; i < radius.length; i++) {
    counts[level[i]]++;
    if (radius[i] > largest[level[i]]) largest[level[i]] = radius[i];
  }
  return { level, counts, largest };
}

/** The cell grid of one size class: its discs binned by a counting sort over their bounding box. */
class CellGrid {
  /** Disc ids of this class, ascending, and how many. */
  readonly members: Int32Array;
  count = 0;
  size = 1;
  /** Inverse cell widths in x and y (they differ when a periodic direction divides its period into whole cells). */
  invX = 1;
  invY = 1;
  originX = 0;
  originY = 0;
  nx = 1;
  ny = 1;
  readonly cellStart: Int32Array;
  readonly cellItems: Int32Array;
  private readonly cellOf: Int32Array;
  /** At most ~2 cells per disc: a far-flung disc coarsens the grid instead of exploding its memory. */
  private readonly maxCells: number;

  constructor(capacity: number, readonly largestRadius: number) {
    this.members = new Int32Array(capacity);
    this.maxCells = 2 * capacity + 64;
    this.cellStart = new Int32Array(this.maxCells + 1);
    this.cellItems = new Int32Array(capacity);
    this.cellOf = new Int32Array(capacity);
  }

  bin(posX: Float64Array, posY: Float64Array, skin: number, periodic: { lowX: number; periodX: number; lowY: number; periodY: number }): void {
    const n = this.count;
    const members = this.members;
    let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
    for (let k = 0; k < n; k++) {
      const x = posX[members[k]], y = posY[members[k]];
      if (x < minX) minX = x;
      if (x > maxX) maxX = x;
      if (y < minY) minY = y;
      if (y > maxY) maxY = y;
    }
    if (n === 0) { minX = minY = 0; maxX = maxY = 0; }
    let size = 2 * this.largestRadius + skin;
    const width = maxX - minX;
    const height = maxY - minY;
    let nx = Math.floor(width / size) + 1;
    let ny = Math.floor(height / size) + 1;
    while (nx * ny > this.maxCells) {
      size *= Math.sqrt((nx * ny) / this.maxCells) * 1.01;
      nx = Math.floor(width / size) + 1;
      ny = Math.floor(height / size) + 1;
    }
    this.size = size;
    this.originX = minX;
    this.originY = minY;
    this.invX = this.invY = 1 / size;
    // A periodic direction: whole cells across the period from its lower bound (at least three: validated).
    if (periodic.periodX > 0) {
      nx = Math.max(1, Math.floor(periodic.periodX / size));
      this.originX = periodic.lowX;
      this.invX = nx / periodic.periodX;
    }
    if (periodic.periodY > 0) {
      ny = Math.max(1, Math.floor(periodic.periodY / size));
      this.originY = periodic.lowY;
      this.invY = ny / periodic.periodY;
    }
    // Still within the memory cap (the plain grid was made so above): fewer, wider cells across a period (any
    // whole number of cells across it is correct).
    while (nx * ny > this.maxCells) {
      if (periodic.periodX > 0 && nx > 1 && (nx >= ny || !(periodic.periodY > 0))) { nx = Math.floor(nx / 2); this.invX = nx / periodic.periodX; }
      else if (periodic.periodY > 0 && ny > 1) { ny = Math.floor(ny / 2); this.invY = ny / periodic.periodY; }
      else break;
    }
    this.nx = nx;
    this.ny = ny;
    const cells = nx * ny;
    const start = this.cellStart;
    start.fill(0, 0, cells + 1);
    const cellOf = this.cellOf;
    const invX = this.invX, invY = this.invY, ox = this.originX, oy = this.originY;
    for (let k = 0; k < n; k++) {
      const i = members[k];
      let cx = Math.floor((posX[i] - ox) * invX);
      let cy = Math.floor((posY[i] - oy) * invY);
      if (cx < 0) cx = 0;
      if (cy < 0) cy = 0;
      if (cx >= nx) cx = nx - 1;
      if (cy >= ny) cy = ny - 1;
      const c = cx + cy * nx;
      cellOf[k] = c;
      start[c + 1]++;
    }
    for (let c = 0; c < cells; c++) start[c + 1] += start[c];
    // Members are ascending, so each cell's items stay sorted by disc id.
    const items = this.cellItems;
    for (let k = 0; k < n; k++) items[start[cellOf[k]]++] = members[k];
    for (let c = cells; c > 0; c--) start[c] = start[c - 1];
    start[0] = 0;
  }
}

/** Stats of the neighbour search, for the benchmark and the hard-case tests. */
export interface NeighborStats {
  builds: number;
  /** Steps in which the list was reused without a rebuild. */
  reuses: number;
  /**
   * Dangerous rebuilds (LAMMPS's term): rebuilds that found a disc pair in contact which the previous list lacked
   * although neither disc had moved half a skin since that list was built, so the list must already have missed
   * it. The half-skin rule makes this impossible; the count checks it (the benchmark prints it, must stay 0).
   */
  dangerous: number;
}

export class NeighborSearch {
  discPairs: PairList;
  wallPairs: PairList;
  private spareDiscPairs: PairList;
  private spareWallPairs: PairList;
  readonly skin: number;
  readonly stats: NeighborStats = { builds: 0, reuses: 0, dangerous: 0 };

  /** One cell grid per size class (a hierarchical grid): see `CellGrid`. */
  private readonly levels: CellGrid[];
  /** Size class of each disc. */
  private readonly discLevel: Int32Array;

  // Positions at the last build, for the half-skin rule.
  /** Positions at the last build (a team of threads tests the half-skin rule on them in its position pass). */
  readonly refX: Float64Array;
  readonly refY: Float64Array;
  private readonly wallRef: Float64Array;
  private built = false;

  // Scratch for the disc-wall build (wall-major emission, then a stable counting sort by disc).
  private wallTmpDisc: Int32Array;
  private wallTmpWall: Int32Array;

  /** When the scene has contact bonds: flags their slots in the disc pairs after every rebuild (bonds.ts
   *  markContactBonds, handed in by the simulation so that this store does not depend on the bond laws). */
  private readonly markBonded: ((discPairs: PairList) => void) | null;

  /** Radii at the last build, when discs grow (the radius expansion): growth closes gaps like motion does. */
  private refRadius: Float64Array | null = null;
  /** Each disc's clump (-1: none), or null in a scene without clumps: two members of one clump are never a pair. */
  clumpOf: Int32Array | null = null;

  /**
   * `classRadius`: the radii the size classes are made for (the largest each disc will have; default its radius
   * now), so that discs that grow stay within their class's cell size. `markBonded`: see the field.
   */
  constructor(private readonly discs: DiscState, private readonly walls: WallState, skin: number, layout: HistoryLayout, markBonded: ((discPairs: PairList) => void) | null = null, classRadius: Float64Array = discs.radius) {
    const n = discs.count;
    this.skin = skin;
    this.markBonded = markBonded;
    const alloc = discs.alloc;
    this.discPairs = new PairList(n, Math.max(16, 4 * n), layout, markBonded !== null, alloc);
    this.spareDiscPairs = this.discPairs.sibling(this.discPairs.capacity);
    this.wallPairs = new PairList(n, Math.max(16, walls.count > 0 ? n : 0), layout, false, alloc);
    this.spareWallPairs = this.wallPairs.sibling(this.wallPairs.capacity);
    this.wallTmpDisc = new Int32Array(this.wallPairs.capacity);
    this.wallTmpWall = new Int32Array(this.wallPairs.capacity);
    const split = sizeClasses(classRadius);
    this.discLevel = split.level;
    this.levels = split.counts.map((count, k) => new CellGrid(count, split.largest[k]));
    this.refX = alloc.f64(n);
    this.refY = alloc.f64(n);
    this.wallRef = new Float64Array(4 * walls.count);
  }

  /** From now on the half-skin rule counts radius growth (docs/model-decisions.md "Graded assemblies"). */
  trackGrowth(on: boolean): void {
    this.refRadius = on ? Float64Array.from(this.discs.radius) : null;
  }

  /** Forces a rebuild at the next update (a disc changed between free and driven). */
  invalidate(): void {
    this.built = false;
  }

  /** Rebuilds the candidate lists if the half-skin rule asks for it (always with skin 0). */
  /** The lists that the next rebuild fills (a team of threads shares them: src/engine/team.ts). */
  get spareLists(): { disc: PairList; wall: PairList } {
    return { disc: this.spareDiscPairs, wall: this.spareWallPairs };
  }

  /** Whether a disc is still within half a skin of where it was at the last build (the half-skin rule). */
  get tracksGrowth(): boolean {
    return this.refRadius !== null;
  }

  /**
   * `discsMoved`: the discs' half of the half-skin rule when the caller has tested it already (a team's position
   * pass, src/engine/team.ts); null: tested here.
   */
  update(discsMoved: boolean | null = null): boolean {
    if (this.built && this.skin > 0 && !this.movedTooFar(discsMoved)) {
      this.stats.reuses++;
      return false;
    }
    this.rebuild();
    return true;
  }

  private movedTooFar(discsMoved: boolean | null): boolean {
    const limit = (this.skin / 2) * (this.skin / 2);
    if (discsMoved === true) return true;
    const { posX, posY, count } = this.discs;
    const refX = this.refX;
    const refY = this.refY;
    const refR = this.refRadius;
    if (discsMoved === false) { /* tested by the caller */ } else if (refR !== null) {
      // growing discs: |x - x_ref| + (R - R_ref) > s/2
      const radius = this.discs.radius;
      const half = this.skin / 2;
      for (let i = 0; i < count; i++) {
        const dx = posX[i] - refX[i];
        const dy = posY[i] - refY[i];
        if (Math.sqrt(dx * dx + dy * dy) + (radius[i] - refR[i]) > half) return true;
      }
    } else {
      for (let i = 0; i < count; i++) {
        const dx = posX[i] - refX[i];
        const dy = posY[i] - refY[i];
        if (dx * dx + dy * dy > limit) return true;
      }
    }
    const w = this.walls;
    if (w.moving) {
      const ref = this.wallRef;
      for (let k = 0; k < w.count; k++) {
        const ax = w.startX[k] - ref[4 * k];
        const ay = w.startY[k] - ref[4 * k + 1];
        const bx = w.endX[k] - ref[4 * k + 2];
        const by = w.endY[k] - ref[4 * k + 3];
        if (ax * ax + ay * ay > limit || bx * bx + by * by > limit) return true;
      }
    }
    return false;
  }

  rebuild(): void {
    this.binDiscs();
    while (!this.buildDiscPairs()) this.growDiscPairs();
    if (this.walls.count > 0) while (!this.buildWallPairs()) this.growWallPairs();
    if (this.built && this.skin > 0 && this.dangerousBuild()) this.stats.dangerous++;
    carryHistory(this.discPairs, this.spareDiscPairs, this.discs.count);
    carryHistory(this.wallPairs, this.spareWallPairs, this.discs.count);
    let t = this.discPairs;
    this.discPairs = this.spareDiscPairs;
    this.spareDiscPairs = t;
    t = this.wallPairs;
    this.wallPairs = this.spareWallPairs;
    this.spareWallPairs = t;
    this.refX.set(this.discs.posX);
    this.refY.set(this.discs.posY);
    if (this.refRadius !== null) this.refRadius.set(this.discs.radius);
    this.walls.copyEndpoints(this.wallRef);
    if (this.markBonded !== null) this.markBonded(this.discPairs);
    this.built = true;
    this.stats.builds++;
  }

  /** Whether the new list holds a pair in contact that the old one lacked though neither disc moved s/2 since. */
  private dangerousBuild(): boolean {
    const old = this.discPairs, fresh = this.spareDiscPairs;
    const { posX, posY, radius, count } = this.discs;
    const half2 = (this.skin / 2) * (this.skin / 2);
    const still = (i: number) => {
      const dx = posX[i] - this.refX[i], dy = posY[i] - this.refY[i];
      return dx * dx + dy * dy <= half2;
    };
    const px = this.discs.periodX, py = this.discs.periodY;
    for (let i = 0; i < count; i++) {
      let a = old.rowStart[i];
      const aEnd = old.rowStart[i + 1];
      for (let b = fresh.rowStart[i], bEnd = fresh.rowStart[i + 1]; b < bEnd; b++) {
        const j = fresh.partner[b];
        while (a < aEnd && old.partner[a] < j) a++;
        if (a < aEnd && old.partner[a] === j) continue;
        let dx = posX[j] - posX[i], dy = posY[j] - posY[i];
        if (px > 0) { if (dx > 0.5 * px) dx -= px; else if (dx < -0.5 * px) dx += px; }
        if (py > 0) { if (dy > 0.5 * py) dy -= py; else if (dy < -0.5 * py) dy += py; }
        const sum = radius[i] + radius[j];
        if (dx * dx + dy * dy <= sum * sum && still(i) && still(j)) return true;
      }
    }
    return false;
  }

  /** Counting sort of each size class's discs into its own grid. */
  private binDiscs(): void {
    for (const grid of this.levels) grid.count = 0;
    const level = this.discLevel;
    const motion = this.discs.motion;
    for (let i = 0; i < this.discs.count; i++) {
      if (motion[i] === MOTION_REMOVED) continue; // out of the run: in no grid, so in no pair
      const grid = this.levels[level[i]];
      grid.members[grid.count++] = i;
    }
    for (const grid of this.levels) grid.bin(this.discs.posX, this.discs.posY, this.skin, this.discs);
  }

  /** Fills the spare disc-pair list; false when it ran out of capacity (nothing else changed). */
  private buildDiscPairs(): boolean {
    const list = this.spareDiscPairs;
    const { posX, posY, radius, motion, count } = this.discs;
    const px = this.discs.periodX, py = this.discs.periodY;
    const rowStart = list.rowStart;
    const partner = list.partner;
    const capacity = list.capacity;
    const skin = this.skin;
    const clumpOf = this.clumpOf;
    const levels = this.levels;
    const levelCount = levels.length;
    let slots = 0;
    rowStart[0] = 0;
    for (let i = 0; i < count; i++) {
      const rowBegin = slots;
      if (motion[i] === MOTION_REMOVED) { rowStart[i + 1] = slots; continue; }
      const xi = posX[i], yi = posY[i], ri = radius[i] + skin;
      // a clump's member counts as free here (docs/model-decisions.md "Clumps")
      const drivenI = motion[i] === MOTION_FIXED || motion[i] === MOTION_PRESCRIBED;
      const clumpI = clumpOf === null ? -1 : clumpOf[i];
      for (let l = 0; l < levelCount; l++) {
        const grid = levels[l];
        if (grid.count === 0) continue;
        // Cells of this class that can hold a partner: centre within R_i + R_class_max + skin of x_i.
        const reach = ri + grid.largestRadius;
        const invX = grid.invX, invY = grid.invY;
        const nx = grid.nx, ny = grid.ny;
        let x0 = Math.floor((xi - reach - grid.originX) * invX), x1 = Math.floor((xi + reach - grid.originX) * invX);
        let y0 = Math.floor((yi - reach - grid.originY) * invY), y1 = Math.floor((yi + reach - grid.originY) * invY);
        // A periodic direction wraps its cell range (never more than the nx cells of the period); another clamps.
        if (px > 0) { if (x1 - x0 >= nx) x1 = x0 + nx - 1; }
        else {
          if (x1 < 0 || x0 >= nx) continue;
          if (x0 < 0) x0 = 0;
          if (x1 >= nx) x1 = nx - 1;
        }
        if (py > 0) { if (y1 - y0 >= ny) y1 = y0 + ny - 1; }
        else {
          if (y1 < 0 || y0 >= ny) continue;
          if (y0 < 0) y0 = 0;
          if (y1 >= ny) y1 = ny - 1;
        }
        const start = grid.cellStart;
        const items = grid.cellItems;
        for (let gy = y0; gy <= y1; gy++) {
          const cy = py > 0 ? ((gy % ny) + ny) % ny : gy;
          for (let gx = x0; gx <= x1; gx++) {
            const cell = (px > 0 ? ((gx % nx) + nx) % nx : gx) + cy * nx;
            for (let s = start[cell], e = start[cell + 1]; s < e; s++) {
              const j = items[s];
              if (j <= i) continue;
              if (drivenI && (motion[j] === MOTION_FIXED || motion[j] === MOTION_PRESCRIBED)) continue;
              if (clumpI >= 0 && clumpOf![j] === clumpI) continue;
              let dx = posX[j] - xi;
              let dy = posY[j] - yi;
              if (px > 0) { if (dx > 0.5 * px) dx -= px; else if (dx < -0.5 * px) dx += px; }
              if (py > 0) { if (dy > 0.5 * py) dy -= py; else if (dy < -0.5 * py) dy += py; }
              const range = ri + radius[j];
              if (dx * dx + dy * dy <= range * range) {
                if (slots < capacity) partner[slots] = j;
                slots++;
              }
            }
          }
        }
      }
      if (slots <= capacity) {
        // Insertion sort of the row (a handful of partners): rows ascending for the history merge.
        for (let a = rowBegin + 1; a < slots; a++) {
          const v = partner[a];
          let b = a - 1;
          while (b >= rowBegin && partner[b] > v) { partner[b + 1] = partner[b]; b--; }
          partner[b + 1] = v;
        }
      }
      rowStart[i + 1] = slots;
    }
    // On overflow slotCount is the size the grown list needs.
    list.slotCount = slots;
    return slots <= capacity;
  }

  private growDiscPairs(): void {
    const need = this.spareDiscPairs.slotCount;
    this.spareDiscPairs = this.spareDiscPairs.sibling(Math.ceil(need * 1.5));
  }

  /** Disc-wall candidates: each wall's cells (its box grown by R_max + skin), then a stable sort by disc. */
  private buildWallPairs(): boolean {
    const list = this.spareWallPairs;
    const { posX, posY, radius, motion, count } = this.discs;
    const w = this.walls;
    const skin = this.skin;
    const tmpDisc = this.wallTmpDisc;
    const tmpWall = this.wallTmpWall;
    const capacity = Math.min(list.capacity, tmpDisc.length);
    let emitted = 0;
    for (let k = 0; k < w.count; k++) {
      const ax = w.startX[k], ay = w.startY[k], bx = w.endX[k], by = w.endY[k];
      const ex = bx - ax, ey = by - ay;
      const length2 = ex * ex + ey * ey;
      for (const grid of this.levels) {
        if (grid.count === 0) continue;
        const reach = grid.largestRadius + skin;
        const nx = grid.nx, ny = grid.ny;
        const lox = Math.min(ax, bx) - reach, hix = Math.max(ax, bx) + reach;
        const loy = Math.min(ay, by) - reach, hiy = Math.max(ay, by) + reach;
        let gx0 = Math.floor((lox - grid.originX) * grid.invX), gx1 = Math.floor((hix - grid.originX) * grid.invX);
        let gy0 = Math.floor((loy - grid.originY) * grid.invY), gy1 = Math.floor((hiy - grid.originY) * grid.invY);
        if (gx1 < 0 || gy1 < 0 || gx0 >= nx || gy0 >= ny) continue;
        if (gx0 < 0) gx0 = 0;
        if (gy0 < 0) gy0 = 0;
        if (gx1 >= nx) gx1 = nx - 1;
        if (gy1 >= ny) gy1 = ny - 1;
        const start = grid.cellStart;
        const items = grid.cellItems;
        for (let gy = gy0; gy <= gy1; gy++) {
          for (let gx = gx0; gx <= gx1; gx++) {
            const cell = gx + gy * nx;
            for (let s = start[cell], e = start[cell + 1]; s < e; s++) {
              const i = items[s];
              if (motion[i] !== MOTION_FREE && motion[i] !== MOTION_MEMBER) continue;
              const px = posX[i] - ax, py = posY[i] - ay;
              let u = (px * ex + py * ey) / length2;
              if (u < 0) u = 0; else if (u > 1) u = 1;
              const dx = px - u * ex, dy = py - u * ey;
              const range = radius[i] + skin;
              if (dx * dx + dy * dy <= range * range) {
                if (emitted < capacity) { tmpDisc[emitted] = i; tmpWall[emitted] = k; }
                emitted++;
              }
            }
          }
        }
      }
    }
    list.slotCount = emitted;
    if (emitted > capacity) return false;
    // Stable counting sort by disc: rows by disc, walls ascending within a row (they were emitted wall-major).
    const rowStart = list.rowStart;
    rowStart.fill(0);
    for (let s = 0; s < emitted; s++) rowStart[tmpDisc[s] + 1]++;
    for (let i = 0; i < count; i++) rowStart[i + 1] += rowStart[i];
    const partner = list.partner;
    for (let s = 0; s < emitted; s++) {
      const i = tmpDisc[s];
      partner[rowStart[i]++] = tmpWall[s];
    }
    for (let i = count; i > 0; i--) rowStart[i] = rowStart[i - 1];
    rowStart[0] = 0;
    if (list.rows.length < count) list.rows = new Int32Array(count);
    let rows = 0;
    for (let i = 0; i < count; i++) if (rowStart[i + 1] > rowStart[i]) list.rows[rows++] = i;
    list.rowCount = rows;
    return true;
  }

  private growWallPairs(): void {
    const need = Math.ceil(this.spareWallPairs.slotCount * 1.5) + 16;
    this.spareWallPairs = this.spareWallPairs.sibling(need);
    this.wallTmpDisc = new Int32Array(need);
    this.wallTmpWall = new Int32Array(need);
  }
}
