/**
 * Contact detection and the contact store (physics.md "Contact detection", seed 2.2).
 *
 * Broad phase: a uniform cell grid, cell size >= the largest contact range 2 R_max + skin, discs binned by a
 * counting sort into flat arrays. From it a Verlet list of candidate pairs is built: every disc pair (i < j)
 * closer than R_i + R_j + skin, and every disc-wall pair closer than R_i + skin. With skin 0 it is rebuilt every
 * step; with skin s > 0 only when a disc or a wall end has moved more than s/2 since the build (no pair can then
 * close a gap of more than s, so no contact is ever missed).
 *
 * The contact store is the candidate list itself, structure of arrays, in CSR form keyed by the ordered pair:
 * row i holds the partners j > i (or the walls) of disc i in ascending order. A slot's shear history persists
 * while the pair stays a candidate; at a rebuild it is carried over by merging the old and new sorted rows
 * (no hash map: the lookup costs a linear merge per rebuild, nothing per step). A slot whose pair is not in
 * contact has its history zeroed: an unbonded contact that opens is forgotten.
 */
import type { DiscState } from './discs.ts';
import type { WallState } from './walls.ts';
import { MOTION_FREE } from '../scenes/build.ts';

/** Candidate pairs of one kind (disc-disc or disc-wall), CSR by disc, with per-slot contact data. */
export class PairList {
  /** Row starts, length N + 1: the partners of disc i are slots rowStart[i] .. rowStart[i+1]-1. */
  rowStart: Int32Array;
  /** Partner index per slot: a disc j > i, or a wall index. */
  partner: Int32Array;
  /** Stored elastic shear force F_s (N), the contact's history; length 0 when the scene has no shear law. */
  shear: Float64Array;
  /** Applied normal force F_n (N, compression positive) of the last step; 0 when not in contact. */
  normalForce: Float64Array;
  /** Applied shear force (N, along t) of the last step, dashpot included; 0 when not in contact. */
  shearForce: Float64Array;
  /** 1 when the pair was in contact at the last step. */
  active: Uint8Array;
  /** 1 when the contact slid at the last step. */
  sliding: Uint8Array;
  slotCount = 0;
  capacity: number;
  readonly hasShear: boolean;

  constructor(discCount: number, capacity: number, hasShear: boolean) {
    this.hasShear = hasShear;
    this.capacity = capacity;
    this.rowStart = new Int32Array(discCount + 1);
    this.partner = new Int32Array(capacity);
    this.shear = new Float64Array(hasShear ? capacity : 0);
    this.normalForce = new Float64Array(capacity);
    this.shearForce = new Float64Array(capacity);
    this.active = new Uint8Array(capacity);
    this.sliding = new Uint8Array(capacity);
  }

  /** An empty list with the same shape and a capacity of at least `capacity`, for double buffering. */
  sibling(capacity: number): PairList {
    return new PairList(this.rowStart.length - 1, Math.max(capacity, 16), this.hasShear);
  }
}

/**
 * Copies the history of each pair present in both `from` and `to` (rows sorted ascending) from `from` into `to`:
 * the shear force and whether it was in contact (so a carried contact that then opens is forgotten at once, as
 * it would be without a skin). Pairs new in `to` start with zero shear, not in contact.
 */
function carryHistory(from: PairList, to: PairList, discCount: number): void {
  const fromStart = from.rowStart;
  const toStart = to.rowStart;
  const fromPartner = from.partner;
  const toPartner = to.partner;
  const fromShear = from.shear;
  const toShear = to.shear;
  const fromActive = from.active;
  const toActive = to.active;
  const shear = to.hasShear;
  for (let i = 0; i < discCount; i++) {
    let a = fromStart[i];
    const aEnd = fromStart[i + 1];
    for (let b = toStart[i], bEnd = toStart[i + 1]; b < bEnd; b++) {
      const j = toPartner[b];
      while (a < aEnd && fromPartner[a] < j) a++;
      const found = a < aEnd && fromPartner[a] === j;
      toActive[b] = found ? fromActive[a] : 0;
      if (shear) toShear[b] = found ? fromShear[a] : 0;
    }
  }
}

/** Stats of the neighbour search, for the benchmark and the hard-case tests. */
export interface NeighborStats {
  builds: number;
  /** Steps in which the list was reused without a rebuild. */
  reuses: number;
}

export class NeighborSearch {
  discPairs: PairList;
  wallPairs: PairList;
  private spareDiscPairs: PairList;
  private spareWallPairs: PairList;
  readonly skin: number;
  readonly stats: NeighborStats = { builds: 0, reuses: 0 };

  // Cell grid (counting sort).
  private cellSize = 1;
  private originX = 0;
  private originY = 0;
  private cellsX = 1;
  private cellsY = 1;
  private readonly maxCells: number;
  private cellStart: Int32Array;
  private cellItems: Int32Array;
  private discCell: Int32Array;

  // Positions at the last build, for the half-skin rule.
  private readonly refX: Float64Array;
  private readonly refY: Float64Array;
  private readonly wallRef: Float64Array;
  private built = false;

  // Scratch for the disc-wall build (wall-major emission, then a stable counting sort by disc).
  private wallTmpDisc: Int32Array;
  private wallTmpWall: Int32Array;

  constructor(private readonly discs: DiscState, private readonly walls: WallState, skin: number, hasShear: boolean) {
    const n = discs.count;
    this.skin = skin;
    this.discPairs = new PairList(n, Math.max(16, 4 * n), hasShear);
    this.spareDiscPairs = this.discPairs.sibling(this.discPairs.capacity);
    this.wallPairs = new PairList(n, Math.max(16, walls.count > 0 ? n : 0), hasShear);
    this.spareWallPairs = this.wallPairs.sibling(this.wallPairs.capacity);
    this.wallTmpDisc = new Int32Array(this.wallPairs.capacity);
    this.wallTmpWall = new Int32Array(this.wallPairs.capacity);
    // Cap the grid at ~2 cells per disc: a far-flung disc then coarsens the grid instead of exploding memory.
    this.maxCells = 2 * n + 64;
    this.cellStart = new Int32Array(this.maxCells + 1);
    this.cellItems = new Int32Array(n);
    this.discCell = new Int32Array(n);
    this.refX = new Float64Array(n);
    this.refY = new Float64Array(n);
    this.wallRef = new Float64Array(4 * walls.count);
  }

  /** Forces a rebuild at the next update (a disc changed between free and driven). */
  invalidate(): void {
    this.built = false;
  }

  /** Rebuilds the candidate lists if the half-skin rule asks for it (always with skin 0). */
  update(): boolean {
    if (this.built && this.skin > 0 && !this.movedTooFar()) {
      this.stats.reuses++;
      return false;
    }
    this.rebuild();
    return true;
  }

  private movedTooFar(): boolean {
    const limit = (this.skin / 2) * (this.skin / 2);
    const { posX, posY, count } = this.discs;
    const refX = this.refX;
    const refY = this.refY;
    for (let i = 0; i < count; i++) {
      const dx = posX[i] - refX[i];
      const dy = posY[i] - refY[i];
      if (dx * dx + dy * dy > limit) return true;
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
    this.walls.copyEndpoints(this.wallRef);
    this.built = true;
    this.stats.builds++;
  }

  /** Counting sort of the discs into cells of size >= 2 R_max + skin spanning the discs' bounding box. */
  private binDiscs(): void {
    const { posX, posY, count } = this.discs;
    let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
    for (let i = 0; i < count; i++) {
      const x = posX[i], y = posY[i];
      if (x < minX) minX = x;
      if (x > maxX) maxX = x;
      if (y < minY) minY = y;
      if (y > maxY) maxY = y;
    }
    if (count === 0) { minX = minY = 0; maxX = maxY = 0; }
    let size = 2 * this.discs.largestRadius + this.skin;
    const width = maxX - minX;
    const height = maxY - minY;
    let nx = Math.floor(width / size) + 1;
    let ny = Math.floor(height / size) + 1;
    while (nx * ny > this.maxCells) {
      size *= Math.sqrt((nx * ny) / this.maxCells) * 1.01;
      nx = Math.floor(width / size) + 1;
      ny = Math.floor(height / size) + 1;
    }
    this.cellSize = size;
    this.originX = minX;
    this.originY = minY;
    this.cellsX = nx;
    this.cellsY = ny;
    const cells = nx * ny;
    const start = this.cellStart;
    start.fill(0, 0, cells + 1);
    const discCell = this.discCell;
    const inv = 1 / size;
    for (let i = 0; i < count; i++) {
      let cx = Math.floor((posX[i] - minX) * inv);
      let cy = Math.floor((posY[i] - minY) * inv);
      if (cx >= nx) cx = nx - 1;
      if (cy >= ny) cy = ny - 1;
      const c = cx + cy * nx;
      discCell[i] = c;
      start[c + 1]++;
    }
    for (let c = 0; c < cells; c++) start[c + 1] += start[c];
    // Place in ascending disc order: each cell's items stay sorted by index.
    const items = this.cellItems;
    for (let i = 0; i < count; i++) {
      const c = discCell[i];
      items[start[c]++] = i;
    }
    for (let c = cells; c > 0; c--) start[c] = start[c - 1];
    start[0] = 0;
  }

  /** Fills the spare disc-pair list; false when it ran out of capacity (nothing else changed). */
  private buildDiscPairs(): boolean {
    const list = this.spareDiscPairs;
    const { posX, posY, radius, motion, count } = this.discs;
    const rowStart = list.rowStart;
    const partner = list.partner;
    const capacity = list.capacity;
    const start = this.cellStart;
    const items = this.cellItems;
    const nx = this.cellsX;
    const ny = this.cellsY;
    const skin = this.skin;
    const discCell = this.discCell;
    let slots = 0;
    rowStart[0] = 0;
    for (let i = 0; i < count; i++) {
      const rowBegin = slots;
      const xi = posX[i], yi = posY[i], ri = radius[i] + skin;
      const drivenI = motion[i] !== MOTION_FREE;
      const c = discCell[i];
      const cx = c % nx;
      const cy = (c - cx) / nx;
      const x0 = cx > 0 ? cx - 1 : 0, x1 = cx < nx - 1 ? cx + 1 : nx - 1;
      const y0 = cy > 0 ? cy - 1 : 0, y1 = cy < ny - 1 ? cy + 1 : ny - 1;
      for (let gy = y0; gy <= y1; gy++) {
        for (let gx = x0; gx <= x1; gx++) {
          const cell = gx + gy * nx;
          for (let s = start[cell], e = start[cell + 1]; s < e; s++) {
            const j = items[s];
            if (j <= i) continue;
            if (drivenI && motion[j] !== MOTION_FREE) continue;
            const dx = posX[j] - xi;
            const dy = posY[j] - yi;
            const range = ri + radius[j];
            if (dx * dx + dy * dy <= range * range) {
              if (slots < capacity) partner[slots] = j;
              slots++;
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
    const { posX, posY, radius, motion, count, largestRadius } = this.discs;
    const w = this.walls;
    const skin = this.skin;
    const reach = largestRadius + skin;
    const inv = 1 / this.cellSize;
    const nx = this.cellsX, ny = this.cellsY;
    const start = this.cellStart;
    const items = this.cellItems;
    const tmpDisc = this.wallTmpDisc;
    const tmpWall = this.wallTmpWall;
    const capacity = Math.min(list.capacity, tmpDisc.length);
    let emitted = 0;
    for (let k = 0; k < w.count; k++) {
      const ax = w.startX[k], ay = w.startY[k], bx = w.endX[k], by = w.endY[k];
      const ex = bx - ax, ey = by - ay;
      const length2 = ex * ex + ey * ey;
      const lox = Math.min(ax, bx) - reach, hix = Math.max(ax, bx) + reach;
      const loy = Math.min(ay, by) - reach, hiy = Math.max(ay, by) + reach;
      let gx0 = Math.floor((lox - this.originX) * inv), gx1 = Math.floor((hix - this.originX) * inv);
      let gy0 = Math.floor((loy - this.originY) * inv), gy1 = Math.floor((hiy - this.originY) * inv);
      if (gx1 < 0 || gy1 < 0 || gx0 >= nx || gy0 >= ny) continue;
      if (gx0 < 0) gx0 = 0;
      if (gy0 < 0) gy0 = 0;
      if (gx1 >= nx) gx1 = nx - 1;
      if (gy1 >= ny) gy1 = ny - 1;
      for (let gy = gy0; gy <= gy1; gy++) {
        for (let gx = gx0; gx <= gx1; gx++) {
          const cell = gx + gy * nx;
          for (let s = start[cell], e = start[cell + 1]; s < e; s++) {
            const i = items[s];
            if (motion[i] !== MOTION_FREE) continue;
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
    return true;
  }

  private growWallPairs(): void {
    const need = Math.ceil(this.spareWallPairs.slotCount * 1.5) + 16;
    this.spareWallPairs = this.spareWallPairs.sibling(need);
    this.wallTmpDisc = new Int32Array(need);
    this.wallTmpWall = new Int32Array(need);
  }
}
