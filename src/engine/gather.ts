/**
 * The per-disc sums of a team's contact pass (issue 17; src/engine/team.ts). The `Rows` loops of
 * kernels.generated.ts store each contact's forces in its slot (SlotForces); this pass adds them to each disc in
 * exactly the order the serial loops add them, so that the forces, and with them the whole run, are the same bits
 * for any number of threads and the same as the serial engine's:
 *
 * - the serial disc-disc loop adds to disc j, as the partner of row i < j, at row i's slot (rows ascending, so
 *   slots ascending): F, then -a_j F_s, then M_r; then, at the end of disc j's own row, the row's sums (kept in
 *   locals there, stored per row here);
 * - then the disc-wall loop: -F, -a_i F_s, -M_r per wall slot of the disc's row, slots ascending;
 * - the walls' reactions: every wall slot in slot order (`wallReactions`, one thread: there are few).
 * A disc whose partner rows are all computed by its own row's thread (`markDirect`) has its disc-disc sums made
 * in place by that thread in the contact stage, as the serial loop makes them; this pass then adds its walls.
 *
 * `PartnerIndex` lists for every disc the slots where it is the partner j, ascending (a counting sort of the
 * slots by partner after each rebuild of the candidate list), so disc j's sum is a walk over its own list, written
 * by one thread. A slot that added nothing in the serial loop stores -0 (a sum's no-op) and +0 (a difference's),
 * so the walk has no test; a wall slot is tested on `active` (its two sums need opposite zeros).
 */
import type { DiscState } from './discs.ts';
import type { PairList } from './contacts.ts';
import type { WallState } from './walls.ts';
import type { SlotForces } from './contact-model.ts';
import type { Allocator } from './memory.ts';

/**
 * Per disc j the disc-disc slots whose partner is j, ascending: slot[start[j]] .. slot[start[j+1]-1], and each
 * one's row (the disc i < j whose candidate it is) in `row` beside it.
 */
export class PartnerIndex {
  start: Int32Array;
  slot: Int32Array;
  row: Int32Array;

  constructor(private readonly alloc: Allocator, discCount: number) {
    this.start = alloc.i32(discCount + 1);
    this.slot = alloc.i32(16);
    this.row = alloc.i32(16);
  }

  /** From the list's rows (after a rebuild); true when `slot` was reallocated. */
  build(pairs: PairList, discCount: number): boolean {
    const { rowStart, partner } = pairs;
    const slots = rowStart[discCount];
    let grown = false;
    if (this.slot.length < slots) {
      const room = Math.ceil(slots * 1.25) + 16;
      this.slot = this.alloc.i32(room);
      this.row = this.alloc.i32(room);
      grown = true;
    }
    const start = this.start, slot = this.slot, row = this.row;
    start.fill(0);
    for (let k = 0; k < slots; k++) start[partner[k] + 1]++;
    for (let j = 0; j < discCount; j++) start[j + 1] += start[j];
    // slots ascending into their partner's list: start[j] walks to the end of j's list, then is shifted back
    for (let i = 0; i < discCount; i++) {
      for (let k = rowStart[i], e = rowStart[i + 1]; k < e; k++) {
        const s = start[partner[k]]++;
        slot[s] = k;
        row[s] = i;
      }
    }
    for (let j = discCount; j > 0; j--) start[j] = start[j - 1];
    start[0] = 0;
    return grown;
  }
}

/** Where a step's force sums start: 0, the applied loads, or what the discs' arrays hold (loads and bond forces). */
export const BASE_ZERO = 0;
export const BASE_LOADS = 1;
export const BASE_HELD = 2;

/**
 * Forces and moments of discs first..last-1 from the stored slots, in the serial loops' order (see the file's
 * comment). `moments`: the disc-disc loop stored rolling moments; `wallMoments`: the disc-wall loop did.
 */
export function gatherForces(
  discs: DiscState, wallPairs: PairList, index: PartnerIndex, slots: SlotForces,
  moments: boolean, wallMoments: boolean, base: number, first: number, last: number,
): void {
  const { forceX, forceY, torque, loadX, loadY } = discs;
  const { fx: slotFx, fy: slotFy, torque: slotTorque, moment: slotMoment, rowFx, rowFy, rowTorque } = slots;
  const { wallFx, wallFy, wallTorque, wallMoment } = slots;
  const start = index.start, slot = index.slot;
  const direct = slots.direct;
  const wallStart = wallPairs.rowStart, wallActive = wallPairs.active;
  for (let i = first; i < last; i++) {
    // a disc summed in place without walls has its sums (most discs: no read or write of its forces here)
    if (direct[i] !== 0 && wallStart[i] === wallStart[i + 1]) continue;
    let fx = 0, fy = 0, t = 0;
    if (direct[i] !== 0 || base === BASE_HELD) { fx = forceX[i]; fy = forceY[i]; t = torque[i]; }
    else if (base === BASE_LOADS) { fx = loadX[i]; fy = loadY[i]; }
    if (direct[i] === 0) {
      for (let s = start[i], e = start[i + 1]; s < e; s++) {
        const k = slot[s];
        fx += slotFx[k];
        fy += slotFy[k];
        t -= slotTorque[k];
        if (moments) t += slotMoment[k];
      }
      fx += rowFx[i];
      fy += rowFy[i];
      t += rowTorque[i];
    }
    for (let k = wallStart[i], e = wallStart[i + 1]; k < e; k++) {
      if (wallActive[k] === 0) continue;
      fx -= wallFx[k];
      fy -= wallFy[k];
      t -= wallTorque[k];
      if (wallMoments) t -= wallMoment[k];
    }
    forceX[i] = fx;
    forceY[i] = fy;
    torque[i] = t;
  }
}

/**
 * Which discs the contact stage sums in place (SlotForces.direct): those whose partner slots all lie in rows of
 * the thread that owns the disc's own row (its lowest partner row, the first of its ascending list, at or after
 * the first row of that thread's range; rowSplit's ranges). On strips of a spatial order that is all but a band
 * at the start of each thread's range; on one thread, every disc. `bandEnd[t]`: one past the last disc of thread
 * t's range that is not (its first row when none is): the discs from there on are read and written by thread
 * t's rows only (a pair lies in the row of its lower disc).
 */
export function markDirect(direct: Uint8Array, bandEnd: Int32Array, index: PartnerIndex, rowSplit: Int32Array, threads: number, discCount: number): void {
  const { start, row } = index;
  for (let t = 0; t < threads; t++) {
    const first = rowSplit[t];
    let end = first;
    for (let j = first, last = rowSplit[t + 1]; j < last; j++) {
      const own = start[j] === start[j + 1] || row[start[j]] >= first;
      direct[j] = own ? 1 : 0;
      if (!own) end = j + 1;
    }
    bandEnd[t] = end;
  }
  if (discCount > rowSplit[threads]) direct.fill(0, rowSplit[threads], discCount);
}

/** The walls' force and moment sums from the stored wall slots, in the serial wall loop's order (walls zeroed). */
export function wallReactions(walls: WallState, wallPairs: PairList, slots: SlotForces, wallMoments: boolean, discCount: number): void {
  const { forceX, forceY, moment } = walls;
  const { partner, active } = wallPairs;
  const { wallFx, wallFy, wallMoment, wallLever } = slots;
  forceX.fill(0);
  forceY.fill(0);
  moment.fill(0);
  for (let k = 0, e = wallPairs.rowStart[discCount]; k < e; k++) {
    if (active[k] === 0) continue;
    const w = partner[k];
    forceX[w] += wallFx[k];
    forceY[w] += wallFy[k];
    moment[w] += wallLever[k];
    if (wallMoments) moment[w] += wallMoment[k];
  }
}

/**
 * Splits rows 0..count-1 into `parts` ranges of about equal weight (`weight(first, last)` increasing in last):
 * bounds[t] .. bounds[t+1]-1 for part t. The split decides only who computes what, never the result.
 */
export function splitRows(bounds: Int32Array, parts: number, count: number, weightUpTo: (i: number) => number): void {
  const total = weightUpTo(count);
  bounds[0] = 0;
  let i = 0;
  for (let t = 1; t < parts; t++) {
    const target = (total * t) / parts;
    while (i < count && weightUpTo(i) < target) i++;
    bounds[t] = i;
  }
  bounds[parts] = count;
}
