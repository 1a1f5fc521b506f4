/**
 * What every thread of a team runs (issue 17; the main side is src/engine/team.ts): the same function on the
 * thread that owns the Simulation (thread 0) and on each worker (worker/team-thread.*.ts), over the same
 * SharedArrayBuffer arrays, no full barrier inside a step, no message per step.
 *
 * A step's parallel part, after the serial one (the candidate list, its rebuild, the bonds), thread t on rows
 * rowSplit[t] .. rowSplit[t+1]-1:
 * 1. contacts: thread t computes the contacts of its rows (disc-disc and disc-wall), each slot's forces stored
 *    in the slot or added in place (the `Rows` loops of kernels.generated.ts); a slot's history is written by
 *    its row's thread only; then it says so (control[C_CONTACTS + t] = the step's number);
 * 2. motion of its discs but the band: a disc at or after bandEnd[t] is touched by thread t's rows only (the
 *    lists put a pair in the row of its lower disc, and the band ends after the range's last disc with a partner
 *    row of an earlier thread: gather.ts markDirect), so thread t at once sums its forces in the serial loops'
 *    order (src/engine/gather.ts) and, when its own contacts broke no overlap guard, takes its velocity to
 *    t + dt/2 with the guards in the same pass (integrateVelocities) and, when that pass went through, its
 *    position to t + dt with the half-skin test, while the other threads are still in their contacts;
 * 3. the band (rowSplit[t] .. bandEnd[t]-1, none on thread 0): once every earlier thread has said its contacts
 *    are done (they read the band's positions and velocities, and wrote forces the band's sums read), the same;
 *    and at a step that ends with dt_crit's re-estimate, the least m/k of its discs (timestep.ts leastShare);
 * then each worker counts itself done and waits for the next step, and thread 0 waits until all are done. The old
 * velocities and positions are kept by the passes as they go, for a guard that speaks (on any thread, or a broken
 * overlap guard on another thread: thread 0 restores the ranges that went through, `restoreDone`, and takes the
 * serial path). Which thread computes what never changes a result: every sum has one fixed order.
 */
import type { DiscState } from './discs.ts';
import { PairList } from './contacts.ts';
import type { WallState } from './walls.ts';
import type { MaterialTable } from './materials.ts';
import { resetTotals, type ContactTotals, type ModelFlags, type PairConstants, type SlotForces } from './contact-model.ts';
import { discDiscGeneralRows, discWallGeneralRows, SPECIALISED } from './kernels.generated.ts';
import { BASE_HELD, BASE_LOADS, gatherForces, type PartnerIndex } from './gather.ts';
import { integratePositionsMoved, integrateVelocities, resetMotionTotals, type MotionTotals } from './integrate.ts';
import type { GuardLimits } from './guards.ts';
import { leastShare, type LeastTables } from './timestep.ts';

/** The most threads a team has (the page's control offers up to this many). */
export const MAX_THREADS = 8;
/** control (Int32Array): the barrier's generation and count, the command, workers ready after an attach, the
 *  barrier's poll in microseconds (its cap; C_FIXED 1: always that long), the workers done with a step, the
 *  step's number (thread 0 counts), and per thread the number of the last step whose contacts it has done. */
export const C_GEN = 0, C_COUNT = 1, C_CMD = 2, C_READY = 3, C_SPIN = 4, C_ARRIVED = 5, C_STEP = 6, C_FIXED = 7, C_CONTACTS = 8;
export const CONTROL_SIZE = C_CONTACTS + MAX_THREADS;
export const CMD_STEP = 0, CMD_DETACH = 1, CMD_QUIT = 2;
/** params (Float64Array), written by thread 0 before a step. */
export const P_DT = 0, P_GX = 1, P_GY = 2, P_ALPHA = 3, P_MAX_TRAVEL = 4, P_WARN_TRAVEL = 5, P_WARN_OPEN = 6;
export const P_HAS_DOMAIN = 7, P_X0 = 8, P_Y0 = 9, P_X1 = 10, P_Y1 = 11, P_MOVED_LIMIT = 12, P_BASE = 13;
export const P_PARITY = 14, P_WALL_PARITY = 15, P_KERNEL = 16, P_WALLS = 17, P_TIMING = 18, P_ESTIMATE = 19, PARAMS_SIZE = 20;
/** results (Float64Array), RESULTS values per thread (R_LEAST: the least m/k of its discs when P_ESTIMATE is 1). */
export const R_CONTACTS = 0, R_BAD = 1, R_BAD_PARTNER = 2, R_BAD_DEPTH = 3, R_WALL_BAD = 4, R_WALL_BAD_PARTNER = 5;
export const R_WALL_BAD_DEPTH = 6, R_DONE = 7, R_MOVED = 8, R_LEAST = 9, R_BAND_DONE = 10, RESULTS = 11;
/**
 * times (Float64Array), TIMES values per thread, in ms, summed over the steps while params[P_TIMING] is 1 (the
 * opt-in timing mode of bench/profile.ts; off, a step reads the flag once and no clock): each stage's work and
 * the waits; T_OPEN, a worker's wait for the step to start (thread 0's serial part), and thread 0's for the
 * workers to be back at the start; T_BAND_WAIT, a thread's wait for the earlier threads' contacts before its
 * band; T_END, thread 0's wait for the workers to finish the step.
 */
export const T_OPEN = 0, T_CONTACT = 1, T_BAND_WAIT = 2, T_MOTION = 3, T_END = 4, TIMES = 5;
export const TIME_NAMES = ['wait at the start', 'contacts', 'wait for the band', 'sums, velocities, positions', 'wait for the workers'] as const;
/**
 * The timing mode's clock, in ms: the wall clock, or where a host can read it, the thread's own time on a core
 * (worker/cpu-clock.ts: Linux's schedstat, so that a stage's time leaves out the time its thread waited for a
 * core that another process held; bench/profile.ts --clock cpu). Set per thread, before its team starts.
 */
export const teamClock: { now: () => number } = { now: () => performance.now() };
/**
 * A wait polls before it sleeps (a stage of 10,000 discs takes ~100-500 us; a sleep and its wake-up cost 57-73 us
 * a round trip on this 2-core VM, whose wake-up is an interrupt between virtual cores, a poll's check under a
 * microsecond): for twice what the same wait took lately (`WaitClock`, at least POLL_FLOOR_US), at most SPIN_US
 * (control[C_SPIN]; with control[C_FIXED] = 1, always that long). So a thread that arrives a few microseconds
 * early does not sleep, and one that waits for a rebuild (milliseconds, every few tens of steps) soon gives its
 * core away. No poll when the team has more threads than the machine has cores (a poll then holds a core another
 * thread needs). The clock is read every POLLS loads (a load alone is a fraction of a nanosecond).
 */
export const SPIN_US = 2000;
export const POLL_FLOOR_US = 50;
const POLLS = 64;
/** A thread's wait sites (WaitClock): a worker's wait for the step, a band's for the earlier threads, thread 0's for the workers. */
export const W_OPEN = 0, W_BAND = 1, W_END = 2, WAIT_SITES = 3;
/** How fast a site's recent wait follows a new one (an exponential mean over about 1 / WAIT_FOLLOW waits). */
const WAIT_FOLLOW = 1 / 8;

/** What a team's threads share, whether sent (a descriptor) or held (a view). */
interface TeamShared {
  threads: number;
  control: Int32Array;
  params: Float64Array;
  results: Float64Array;
  times: Float64Array;
  rowSplit: Int32Array;
  /** Per thread, where its band ends (rowSplit[t] .. bandEnd[t]-1: the discs that wait for earlier threads). */
  bandEnd: Int32Array;
  old: { x: Float64Array; y: Float64Array; spin: Float64Array };
  /** The positions and angles at t, kept by the velocity pass for a guard that speaks (the step then goes serial). */
  before: { x: Float64Array; y: Float64Array; angle: Float64Array };
  refX: Float64Array;
  refY: Float64Array;
  table: MaterialTable;
  wallTable: MaterialTable;
  flags: ModelFlags;
  /** The critical step's lone-contact stiffnesses per material (CriticalStep.loneTran, .loneShear). */
  lone: { tran: Float64Array; shear: Float64Array };
}

/** The arrays and tables of a team, as thread 0 sends them at an attach (structured clone: shared arrays shared). */
export interface TeamDescriptor extends TeamShared {
  discs: Record<string, unknown>;
  walls: Record<string, unknown>;
  discPairs: Record<string, unknown>[];
  wallPairs: Record<string, unknown>[];
  constants: Float64Array;
  slots: Record<string, Float64Array | Uint8Array>;
  index: { start: Int32Array; slot: Int32Array; row: Int32Array };
}

/** A thread's view of the team: the descriptor's arrays as the loops take them, and its scratch totals. */
export interface TeamView extends TeamShared {
  discs: DiscState;
  walls: WallState;
  discPairs: PairList[];
  wallPairs: PairList[];
  constants: PairConstants;
  slots: SlotForces;
  index: PartnerIndex;
  totals: ContactTotals;
  wallTotals: ContactTotals;
  motion: MotionTotals;
  /** What the critical step's share reads (leastShare). */
  least: LeastTables;
  /** The guards' limits with the scene's domain, and without one. */
  limits: GuardLimits & { domain: number[] };
  openLimits: GuardLimits;
  /** This thread's recent wait per wait site, ms (W_*; the poll's length follows it). */
  waits: Float64Array;
}

const newTotals = (): ContactTotals => ({ contacts: 0, forceMagnitude: 0, dashpotWork: 0, slipWork: 0, strainEnergy: 0, overlapDisc: -1, overlapPartner: -1, overlapDepth: 0 });

/** A worker's view from a descriptor (thread 0 builds its own from the live objects: team.ts). */
export function viewOf(d: TeamDescriptor): TeamView {
  const pairs = (p: Record<string, unknown>) => Object.assign(Object.create(PairList.prototype) as PairList, p);
  return {
    threads: d.threads, control: d.control, params: d.params, results: d.results, times: d.times, rowSplit: d.rowSplit, bandEnd: d.bandEnd,
    discs: d.discs as unknown as DiscState,
    walls: d.walls as unknown as WallState,
    discPairs: d.discPairs.map(pairs),
    wallPairs: d.wallPairs.map(pairs),
    constants: { values: d.constants, build: 0 } as PairConstants,
    slots: d.slots as unknown as SlotForces,
    index: d.index as PartnerIndex,
    old: d.old, before: d.before, refX: d.refX, refY: d.refY, table: d.table, wallTable: d.wallTable, flags: d.flags, lone: d.lone,
    least: leastTables(d), ...scratch(),
  };
}

/** The tables of `leastShare` from a team's. */
export function leastTables(d: TeamShared): LeastTables {
  return { table: d.table, wallTable: d.wallTable, loneTran: d.lone.tran, loneShear: d.lone.shear, coulomb: d.flags.coulomb, rolling: d.flags.rolling };
}

/** A thread's own scratch (reused every step: the step allocates nothing). */
export function scratch(): Pick<TeamView, 'totals' | 'wallTotals' | 'motion' | 'limits' | 'openLimits' | 'waits'> {
  return {
    waits: new Float64Array(WAIT_SITES),
    totals: newTotals(), wallTotals: newTotals(),
    motion: { kinetic: 0, gravitational: 0, localDampingWork: 0, drivenWork: 0, loadWork: 0, unbalanced: 0 },
    limits: { maxTravel: 0, warnTravel: 0, domain: [0, 0, 0, 0], warnOpen: true },
    openLimits: { maxTravel: 0, warnTravel: 0, domain: null, warnOpen: true },
  };
}

/** Polls `control[slot]` until it is no longer `value`, until performance.now() is `until` at most; true: it changed. */
function pollUntil(control: Int32Array, slot: number, value: number, until: number): boolean {
  do {
    for (let s = 0; s < POLLS; s++) if (Atomics.load(control, slot) !== value) return true;
  } while (performance.now() < until);
  return false;
}

/**
 * Waits while `control[slot]` is `value` (once it changed, returns): polls first, for the team's poll (without
 * `waits`: the cap) or twice the site's recent wait between POLL_FLOOR_US and the cap, then sleeps; the wait's
 * length goes into the site's recent one.
 */
function waitWhile(control: Int32Array, slot: number, value: number, waits: Float64Array | null, site: number): void {
  if (Atomics.load(control, slot) !== value) return;
  const cap = control[C_SPIN] / 1000;
  if (cap > 0) {
    const since = performance.now();
    const recent = waits === null ? cap : waits[site];
    const spin = waits === null || control[C_FIXED] !== 0 ? cap : Math.min(cap, Math.max(POLL_FLOOR_US / 1000, 2 * recent));
    if (!pollUntil(control, slot, value, since + spin)) {
      while (Atomics.load(control, slot) === value) Atomics.wait(control, slot, value);
    }
    if (waits !== null) waits[site] = recent + (Math.min(cap, performance.now() - since) - recent) * WAIT_FOLLOW;
    return;
  }
  while (Atomics.load(control, slot) === value) Atomics.wait(control, slot, value);
}

/** Waits until `control[slot]` is `target` (waitWhile). */
function waitFor(control: Int32Array, slot: number, target: number, waits: Float64Array | null, site: number): void {
  for (let n = Atomics.load(control, slot); n !== target; n = Atomics.load(control, slot)) waitWhile(control, slot, n, waits, site);
}

/** A barrier of all the team's threads: the last to arrive opens it (`waits`: a worker's at a step's start). */
export function barrier(control: Int32Array, threads: number, waits: Float64Array | null = null): void {
  const generation = Atomics.load(control, C_GEN);
  if (Atomics.add(control, C_COUNT, 1) === threads - 1) {
    Atomics.store(control, C_COUNT, 0);
    Atomics.add(control, C_GEN, 1);
    Atomics.notify(control, C_GEN);
    return;
  }
  waitWhile(control, C_GEN, generation, waits, W_OPEN);
}

/** A worker's end of a step: it counts itself done (the last wakes thread 0) and goes on to wait for the next. */
function arrive(control: Int32Array, threads: number): void {
  if (Atomics.add(control, C_ARRIVED, 1) === threads - 2) Atomics.notify(control, C_ARRIVED);
}

/** Thread 0's end of a step: it waits until every worker is done (they cannot arrive again before the next step). */
function join(control: Int32Array, threads: number, waits: Float64Array): void {
  waitFor(control, C_ARRIVED, threads - 1, waits, W_END);
  Atomics.store(control, C_ARRIVED, 0);
}

/** Thread 0, before it opens a step: the step's number, by which the threads say their contacts are done. */
export function nextStep(control: Int32Array): void {
  control[C_STEP] = (control[C_STEP] + 1) | 0;
}

/** A worker's loop: a step's share at each command, until thread 0 detaches the team (or closes it). */
export function runThread(v: TeamView, t: number): void {
  for (;;) {
    const since = v.params[P_TIMING] !== 0 ? teamClock.now() : -1;
    barrier(v.control, v.threads, v.waits);
    if (Atomics.load(v.control, C_CMD) !== CMD_STEP) return;
    if (since >= 0 && v.params[P_TIMING] !== 0) lap(v.times, t, T_OPEN, since);
    stepShare(v, t);
  }
}

/** Adds the time since `since` to thread t's entry `slot`; returns now. */
function lap(times: Float64Array, t: number, slot: number, since: number): number {
  const now = teamClock.now();
  times[t * TIMES + slot] += now - since;
  return now;
}

/**
 * Thread t's share of one step (thread 0 calls it after opening the step's barrier): its contacts, its discs but
 * the band, then, once the earlier threads' contacts are done, its band (the file's comment). No barrier: a
 * thread waits only for the earlier threads' contacts, and thread 0 at the end for the workers.
 */
export function stepShare(v: TeamView, t: number): void {
  const c = v.control, r = v.results, o = t * RESULTS, step = c[C_STEP];
  const timed = v.params[P_TIMING] !== 0, times = v.times;
  let mark = timed ? teamClock.now() : 0;
  contactStage(v, t);
  // the later threads' bands wait for this (Atomics.store: the contacts' writes are seen before the number)
  if (t < v.threads - 1) { Atomics.store(c, C_CONTACTS + t, step); Atomics.notify(c, C_CONTACTS + t); }
  if (timed) mark = lap(times, t, T_CONTACT, mark);
  r[o + R_MOVED] = 0;
  r[o + R_LEAST] = Infinity;
  const first = v.rowSplit[t], band = v.bandEnd[t], last = v.rowSplit[t + 1];
  r[o + R_DONE] = motionPart(v, t, band, last, overlapFine(v, t, t)) ? 1 : 0;
  if (timed) mark = lap(times, t, T_MOTION, mark);
  if (band > first) {
    for (let s = 0; s < t; s++) waitFor(c, C_CONTACTS + s, step, v.waits, W_BAND);
    if (timed) mark = lap(times, t, T_BAND_WAIT, mark);
    r[o + R_BAND_DONE] = motionPart(v, t, first, band, overlapFine(v, 0, t)) ? 1 : 0;
    if (timed) mark = lap(times, t, T_MOTION, mark);
  } else r[o + R_BAND_DONE] = 1;
  if (t === 0) {
    join(c, v.threads, v.waits);
    if (timed) lap(times, t, T_END, mark);
  } else arrive(c, v.threads);
}

function contactStage(v: TeamView, t: number): void {
  const p = v.params, r = v.results, o = t * RESULTS;
  const first = v.rowSplit[t], last = v.rowSplit[t + 1];
  const pairs = v.discPairs[p[P_PARITY]];
  const dt = p[P_DT], kernel = p[P_KERNEL];
  const totals = v.totals;
  resetTotals(totals);
  // where the in-place sums of the range's direct discs start (gather.ts markDirect; the others' are overwritten)
  const d = v.discs, base = p[P_BASE];
  if (base !== BASE_HELD) {
    if (base === BASE_LOADS) { d.forceX.set(d.loadX.subarray(first, last), first); d.forceY.set(d.loadY.subarray(first, last), first); }
    else { d.forceX.fill(0, first, last); d.forceY.fill(0, first, last); }
    d.torque.fill(0, first, last);
  }
  if (kernel >= 0) SPECIALISED[kernel].rows(v.discs, pairs, v.constants, dt, first, last, v.slots, totals);
  else discDiscGeneralRows(v.discs, pairs, v.table, v.flags, dt, false, first, last, v.slots, totals);
  r[o + R_CONTACTS] = totals.contacts;
  r[o + R_BAD] = totals.overlapDisc;
  r[o + R_BAD_PARTNER] = totals.overlapPartner;
  r[o + R_BAD_DEPTH] = totals.overlapDepth;
  const wall = v.wallTotals;
  resetTotals(wall);
  if (p[P_WALLS] !== 0) discWallGeneralRows(v.discs, v.walls, v.wallPairs[p[P_WALL_PARITY]], v.wallTable, v.flags, dt, false, first, last, v.slots, wall);
  r[o + R_CONTACTS] += wall.contacts;
  r[o + R_WALL_BAD] = wall.overlapDisc;
  r[o + R_WALL_BAD_PARTNER] = wall.overlapPartner;
  r[o + R_WALL_BAD_DEPTH] = wall.overlapDepth;
}

/** No contact of threads from..to broke the overlap guard (their contacts done): a velocity pass may test the guards itself. */
function overlapFine(v: TeamView, from: number, to: number): boolean {
  for (let t = from; t <= to; t++) if (v.results[t * RESULTS + R_BAD] >= 0 || v.results[t * RESULTS + R_WALL_BAD] >= 0) return false;
  return true;
}

/** No contact of any thread broke the overlap guard. */
export function noOverlapBroken(v: TeamView): boolean {
  return overlapFine(v, 0, v.threads - 1);
}

/**
 * After a step not all of whose velocity passes went through (a guard that could speak, or a broken overlap
 * guard on some thread): the velocities at t - dt/2 and the positions at t back in the parts (a thread's discs
 * but the band, its band) whose passes went through (a pass that a guard stopped put its own back, and its
 * positions were not moved; a part that skipped its pass changed nothing).
 */
export function restoreDone(v: TeamView): void {
  for (let t = 0; t < v.threads; t++) {
    const o = t * RESULTS;
    if (v.results[o + R_DONE] !== 0) restoreRange(v, v.bandEnd[t], v.rowSplit[t + 1]);
    if (v.results[o + R_BAND_DONE] !== 0) restoreRange(v, v.rowSplit[t], v.bandEnd[t]);
  }
}

function restoreRange(v: TeamView, first: number, last: number): void {
  const d = v.discs, old = v.old, before = v.before;
  for (let i = first; i < last; i++) {
    d.velX[i] = old.x[i]; d.velY[i] = old.y[i]; d.angVel[i] = old.spin[i];
    d.posX[i] = before.x[i]; d.posY[i] = before.y[i]; d.angle[i] = before.angle[i];
  }
}

export function allDone(v: TeamView): boolean {
  for (let t = 0; t < v.threads; t++) if (v.results[t * RESULTS + R_DONE] === 0 || v.results[t * RESULTS + R_BAND_DONE] === 0) return false;
  return true;
}

/**
 * The forces of discs first..last-1 summed and, when `integrate` (no contact that the discs' partner rows are
 * part of broke the overlap guard), their velocities to t + dt/2 with the guards in the same pass and, when that
 * pass went through, their positions to t + dt with the half-skin test (the positions at t kept, as the
 * velocities at t - dt/2 are, by the passes themselves, for a guard that speaks: thread 0 then restores both,
 * `restoreDone`, and takes the serial path); true: the pass went through. At a step that ends with dt_crit's
 * re-estimate, the least m/k of these discs too.
 */
function motionPart(v: TeamView, t: number, first: number, last: number, integrate: boolean): boolean {
  const p = v.params, d = v.discs, r = v.results, o = t * RESULTS;
  const kernel = p[P_KERNEL];
  const moments = kernel >= 0 ? SPECIALISED[kernel].moments : v.flags.rolling;
  gatherForces(d, v.wallPairs[p[P_WALL_PARITY]], v.index, v.slots, moments, v.flags.rolling, p[P_BASE], first, last);
  let done = false;
  if (integrate) {
    const guards = p[P_HAS_DOMAIN] !== 0 ? v.limits : v.openLimits;
    guards.maxTravel = p[P_MAX_TRAVEL];
    guards.warnTravel = p[P_WARN_TRAVEL];
    guards.warnOpen = p[P_WARN_OPEN] !== 0;
    const domain = v.limits.domain;
    domain[0] = p[P_X0]; domain[1] = p[P_Y0]; domain[2] = p[P_X1]; domain[3] = p[P_Y1];
    resetMotionTotals(v.motion);
    // the velocities at t - dt/2 and the positions at t kept by the passes themselves (a stop puts its back)
    done = integrateVelocities(d, p[P_GX], p[P_GY], p[P_ALPHA], p[P_DT], false, false, v.motion, guards, first, last, v.old);
    if (done && integratePositionsMoved(d, p[P_DT], v.refX, v.refY, p[P_MOVED_LIMIT], first, last, v.before)) r[o + R_MOVED] = 1;
  }
  // dt_crit's re-estimate of this step's end, from this step's contacts (timestep.ts; only the active flags are read)
  if (p[P_ESTIMATE] !== 0) r[o + R_LEAST] = Math.min(r[o + R_LEAST], leastShare(d, v.discPairs[p[P_PARITY]], v.wallPairs[p[P_WALL_PARITY]], v.walls.material, v.index, v.least, first, last));
  return done;
}

/** A worker's side of the team: `listen` hands it each message (worker/team-node-thread.ts, worker/team.worker.ts). */
export function serveTeam(listen: (handler: (message: { type: string; thread: number; team: TeamDescriptor }) => void) => void): void {
  listen((message) => {
    if (message.type !== 'attach') return;
    const view = viewOf(message.team);
    Atomics.add(view.control, C_READY, 1);
    Atomics.notify(view.control, C_READY);
    runThread(view, message.thread);
  });
}
