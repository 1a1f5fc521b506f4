/**
 * A team of threads over shared memory (issue 17): thread 0 is the one that owns the Simulation, threads 1..T-1
 * are workers (Node worker_threads: worker/team-node.ts; the page's module workers: worker/team.worker.ts) that
 * run src/engine/team-program.ts over the same SharedArrayBuffer arrays. This file is thread 0's side: the
 * team's shared control block, and `TeamStepper`, which binds a team to one simulation's arrays, keeps the
 * workers' views current (an attach message only when an array was reallocated: a grown list, new material
 * tables) and runs a step's parallel part. Coordination is by Atomics waits only; nothing is copied per step.
 *
 * The split of the work by rows (discs in the spatial order the scenes number them in, so rows are strips of
 * the packing) decides only which thread computes what: every sum keeps the serial engine's order, so a run gives
 * the same bits for any number of threads, one included (tests/team.test.ts).
 */
import type { DiscState } from './discs.ts';
import type { NeighborSearch, PairList } from './contacts.ts';
import type { WallState } from './walls.ts';
import type { MaterialTable } from './materials.ts';
import type { CriticalStep } from './timestep.ts';
import { SlotForces, type ModelFlags, type PairConstants } from './contact-model.ts';
import { markDirect, PartnerIndex, splitRows, wallReactions } from './gather.ts';
import { SHARED } from './memory.ts';
import { SPECIALISED } from './kernels.generated.ts';
import {
  allDone, barrier, C_CMD, C_FIXED, MAX_THREADS, nextStep, C_READY, C_SPIN, SPIN_US, CMD_DETACH, CMD_QUIT, CMD_STEP, CONTROL_SIZE, noOverlapBroken, P_ALPHA, P_BASE, P_DT, P_GX, P_GY,
  P_HAS_DOMAIN, P_KERNEL, P_MAX_TRAVEL, P_MOVED_LIMIT, P_PARITY, P_WALL_PARITY, P_WALLS, P_WARN_OPEN, P_WARN_TRAVEL, P_X0, P_X1, P_Y0,
  P_Y1, P_TIMING, P_ESTIMATE, PARAMS_SIZE, R_BAD, R_BAD_DEPTH, R_BAD_PARTNER, R_CONTACTS, R_MOVED, R_WALL_BAD, R_WALL_BAD_DEPTH, R_WALL_BAD_PARTNER, R_LEAST, RESULTS, leastTables,
  restoreDone, scratch, stepShare, T_OPEN, teamClock, TIMES, type TeamDescriptor, type TeamView,
} from './team-program.ts';

/** A worker of the team as thread 0 sees it: where attach messages go, and how it is stopped. */
export interface TeamPort {
  postMessage(message: { type: 'attach'; thread: number; team: TeamDescriptor }): void;
  terminate(): void;
}

/** How much more a contact costs the contact stage than a candidate that does not touch (the split's weight; an
 *  estimate from the loop: a candidate is a distance test, a contact adds a square root, two divisions and the
 *  laws, about four times as much). */
const CONTACT_WEIGHT = 3;
/** What a disc-wall candidate weighs against a disc-disc candidate's one: the general wall loop (the segment's
 *  closest point, every law's flag tested) took 8.6 times a disc-disc slot's time per slot in a CPU profile of the
 *  10,000-disc bed, whose disc-disc slots weigh 3.5 on average (most touch); the floor's wall slots all fall in the
 *  first thread's rows, whose contact stage took 5-30 % longer than the second's with a weight of one. */
const WALL_WEIGHT = 30;
/** What a disc's own share weighs (its force sum, velocity, position, in the thread of its row): in a CPU profile
 *  of the 10,000-disc bed on 2 threads the motion took about half the contacts' time, whose discs weigh about 14
 *  each; with 4 the second thread's work was 1.09 times the first's, with 8 0.97 (bench/profile.ts --clock cpu). */
const DISC_WEIGHT = 8;

export { MAX_THREADS };

export class ThreadTeam {
  readonly threads: number;
  readonly control = SHARED.i32(CONTROL_SIZE);
  readonly params = SHARED.f64(PARAMS_SIZE);
  readonly results: Float64Array;
  /** Per thread, the time of each stage and barrier while timing is on (team-program.ts TIMES; `timing`). */
  readonly times: Float64Array;
  readonly rowSplit: Int32Array;
  /** Per thread, where its band ends (team-program.ts: the discs that wait for the earlier threads' contacts). */
  readonly bandEnd: Int32Array;
  /** The stepper whose arrays the workers hold (null: none yet, or detached). */
  attached: TeamStepper | null = null;
  private closed = false;

  /** `cores`: how many the machine has (the barrier polls only when the team fits on them). */
  constructor(private readonly ports: TeamPort[], cores = ports.length + 1) {
    this.threads = ports.length + 1;
    this.control[C_SPIN] = this.threads <= cores ? SPIN_US : 0;
    if (this.threads > MAX_THREADS) throw new RangeError(`a team has at most ${MAX_THREADS} threads, not ${this.threads}`);
    this.results = SHARED.f64(RESULTS * this.threads);
    this.times = SHARED.f64(TIMES * this.threads);
    this.rowSplit = SHARED.i32(this.threads + 1);
    this.bandEnd = SHARED.i32(this.threads);
  }

  /** Sends the workers a stepper's arrays and waits until each has its view (at most `timeoutMs`). */
  attach(stepper: TeamStepper, descriptor: TeamDescriptor, timeoutMs = 20_000): void {
    if (this.closed) throw new Error('the thread team is closed');
    this.release(CMD_DETACH);
    Atomics.store(this.control, C_READY, 0);
    this.ports.forEach((port, k) => port.postMessage({ type: 'attach', thread: k + 1, team: descriptor }));
    const deadline = Date.now() + timeoutMs;
    for (let ready = Atomics.load(this.control, C_READY); ready < this.threads - 1; ready = Atomics.load(this.control, C_READY)) {
      if (Date.now() > deadline) throw new Error(`the thread team's workers did not start (${ready} of ${this.threads - 1} ready)`);
      Atomics.wait(this.control, C_READY, ready, 100);
    }
    this.attached = stepper;
  }

  /** Workers in their loop leave it (to take an attach message, or to stop). */
  private release(command: number): void {
    if (this.attached === null || this.threads === 1) return;
    Atomics.store(this.control, C_CMD, command);
    barrier(this.control, this.threads);
    this.attached = null;
  }

  /** The opt-in timing mode (bench/profile.ts): on, every step adds each thread's stage and wait times to
   *  `times` (zeroed when it is turned on); off, a step costs nothing more than a flag's read. */
  timing(on: boolean): void {
    if (on) this.times.fill(0);
    this.params[P_TIMING] = on ? 1 : 0;
  }

  /** How long a thread polls at most at a barrier before it sleeps, in microseconds (team-program.ts SPIN_US; 0: never). */
  set pollMicroseconds(us: number) {
    if (!(us >= 0 && us <= 1e6)) throw new RangeError(`a barrier's poll: 0 to 1,000,000 microseconds, not ${us}`);
    this.control[C_SPIN] = Math.round(us);
  }

  get pollMicroseconds(): number {
    return this.control[C_SPIN];
  }

  /** true: a barrier polls its whole `pollMicroseconds` each time; false (the default): twice what the same wait
   *  took lately, between team-program.ts POLL_FLOOR_US and `pollMicroseconds` (the measured best: README Threads). */
  set fixedPoll(on: boolean) {
    this.control[C_FIXED] = on ? 1 : 0;
  }

  get fixedPoll(): boolean {
    return this.control[C_FIXED] !== 0;
  }

  /** Stops the workers (the team cannot be used again). */
  close(): void {
    if (this.closed) return;
    this.release(CMD_QUIT);
    this.closed = true;
    for (const port of this.ports) port.terminate();
  }
}

/** What a step's parallel part reports back to the Simulation. */
export interface TeamStepResult {
  contacts: number;
  /** The overlap guard: the first contact (disc-disc, else disc-wall, in the serial loops' order) that broke it. */
  overlapDisc: number;
  overlapPartner: number;
  overlapDepth: number;
  /** The velocities went to t + dt/2 with the guards in the same pass, and the positions to t + dt, on every thread. */
  done: boolean;
  /** Some disc moved more than half a skin since the last build (valid when `done`). */
  moved: boolean;
  /** The least m/k over the free discs (when the input asked for the estimate; CriticalStep.fromLeast). */
  least: number;
}

/** The per-step inputs of the parallel part. */
export interface TeamStepInput {
  dt: number;
  gx: number;
  gy: number;
  alpha: number;
  maxTravel: number;
  warnTravel: number;
  warnOpen: boolean;
  domain: readonly number[] | null;
  /** gather.ts BASE_*: where the force sums start. */
  base: number;
  /** The specialised loops (with their constants filled), or null: the general loop. */
  kernel: (typeof SPECIALISED)[number] | null;
  /** The step ends with dt_crit's re-estimate and the threads compute it (CriticalStep.teamCanEstimate). */
  estimate: boolean;
}

/** A team bound to one simulation's arrays (all allocated SHARED). */
export class TeamStepper {
  readonly slots = new SlotForces(SHARED);
  readonly index: PartnerIndex;
  /** The positions and angles at t of a step whose velocity pass a guard stopped on some thread (`restore`). */
  private readonly before: { x: Float64Array; y: Float64Array; angle: Float64Array };
  private view: TeamView | null = null;
  /** The arrays the workers were last sent (a reallocation of any of them calls for a new attach). */
  private sent: unknown[] = [];
  private pairsSent: PairList[] = [];
  private wallPairsSent: PairList[] = [];
  private splitBuild = -1;
  /** What the last step's view was made with besides the lists (prepare's test without an allocation). */
  private readonly quick: unknown[] = [null, null, null, null, null];
  readonly result: TeamStepResult = { contacts: 0, overlapDisc: -1, overlapPartner: -1, overlapDepth: 0, done: false, moved: false, least: Infinity };

  constructor(
    readonly team: ThreadTeam,
    private readonly discs: DiscState,
    private readonly walls: WallState,
    private readonly neighbors: NeighborSearch,
    private readonly old: { x: Float64Array; y: Float64Array; spin: Float64Array },
    private readonly flags: ModelFlags,
  ) {
    if (!discs.alloc.shared) throw new Error('a thread team needs the simulation\'s arrays in shared memory');
    this.index = new PartnerIndex(SHARED, discs.count);
    this.before = { x: SHARED.f64(discs.count), y: SHARED.f64(discs.count), angle: SHARED.f64(discs.count) };
  }

  /** After a step not `done` whose velocity passes ran (no overlap guard broken): the velocities and positions
   *  back as they were at the step's start (team-program.ts restoreDone). */
  restore(): void {
    restoreDone(this.view!);
  }

  /** One step's parallel part (after the candidate list and the bonds): contacts, forces, velocities, positions. */
  run(input: TeamStepInput, constants: PairConstants, table: MaterialTable, wallTable: MaterialTable, critical: CriticalStep): TeamStepResult {
    const team = this.team, view = this.prepare(constants, table, wallTable, critical);
    const p = team.params;
    p[P_DT] = input.dt; p[P_GX] = input.gx; p[P_GY] = input.gy; p[P_ALPHA] = input.alpha;
    p[P_MAX_TRAVEL] = input.maxTravel; p[P_WARN_TRAVEL] = input.warnTravel; p[P_WARN_OPEN] = input.warnOpen ? 1 : 0;
    const domain = input.domain;
    p[P_HAS_DOMAIN] = domain === null ? 0 : 1;
    if (domain !== null) { p[P_X0] = domain[0]; p[P_Y0] = domain[1]; p[P_X1] = domain[2]; p[P_Y1] = domain[3]; }
    const half = this.neighbors.skin / 2;
    p[P_MOVED_LIMIT] = half * half;
    p[P_BASE] = input.base;
    p[P_KERNEL] = input.kernel === null ? -1 : SPECIALISED.indexOf(input.kernel);
    p[P_WALLS] = this.walls.count > 0 ? 1 : 0;
    p[P_PARITY] = this.pairsSent.indexOf(this.neighbors.discPairs);
    p[P_WALL_PARITY] = this.wallPairsSent.indexOf(this.neighbors.wallPairs);
    p[P_ESTIMATE] = input.estimate ? 1 : 0;
    if (team.threads > 1) {
      Atomics.store(team.control, C_CMD, CMD_STEP);
      nextStep(team.control);
      // timed: thread 0's wait for the workers to be back at the start (they were done; one may not be scheduled)
      const since = p[P_TIMING] !== 0 ? teamClock.now() : -1;
      barrier(team.control, team.threads);
      if (since >= 0) team.times[T_OPEN] += teamClock.now() - since;
    }
    stepShare(view, 0);
    return this.collect(view);
  }

  /** The walls' reactions and the threads' results, merged in the serial loops' order. */
  private collect(view: TeamView): TeamStepResult {
    const r = this.team.results, out = this.result, threads = this.team.threads;
    if (this.walls.count > 0) wallReactions(this.walls, this.neighbors.wallPairs, this.slots, this.flags.rolling, this.discs.count);
    out.contacts = 0;
    out.overlapDisc = -1; out.overlapPartner = -1; out.overlapDepth = 0;
    for (let t = 0; t < threads; t++) out.contacts += r[t * RESULTS + R_CONTACTS];
    for (const [bad, partner, depth] of GUARD_FIELDS) {
      for (let t = 0; t < threads && out.overlapDisc < 0; t++) {
        if (r[t * RESULTS + bad] >= 0) { out.overlapDisc = r[t * RESULTS + bad]; out.overlapPartner = r[t * RESULTS + partner]; out.overlapDepth = r[t * RESULTS + depth]; }
      }
    }
    out.done = noOverlapBroken(view) && allDone(view);
    out.moved = false;
    if (out.done) for (let t = 0; t < threads; t++) if (r[t * RESULTS + R_MOVED] !== 0) out.moved = true;
    out.least = Infinity;
    if (this.team.params[P_ESTIMATE] !== 0) for (let t = 0; t < threads; t++) out.least = Math.min(out.least, r[t * RESULTS + R_LEAST]);
    return out;
  }

  /** The active slots of rows 0..i-1, at[i] (i = 0..n), into a scratch array kept for the next rebuild. */
  private activeBefore(pairs: PairList, n: number): Int32Array {
    if (this.activeRows.length < n + 1) this.activeRows = new Int32Array(n + 1);
    const at = this.activeRows, rowStart = pairs.rowStart, active = pairs.active;
    let sum = 0;
    for (let i = 0; i < n; i++) {
      at[i] = sum;
      for (let k = rowStart[i], e = rowStart[i + 1]; k < e; k++) sum += active[k];
    }
    at[n] = sum;
    return at;
  }

  private activeRows = new Int32Array(0);

  /** After a rebuild: the partner index, room for the slots' forces and the split; a new attach if needed. */
  private prepare(constants: PairConstants, table: MaterialTable, wallTable: MaterialTable, critical: CriticalStep): TeamView {
    const n = this.discs.count, team = this.team;
    const pairs = this.neighbors.discPairs, wallPairs = this.neighbors.wallPairs;
    const build = this.neighbors.stats.builds;
    // the step of most steps: no rebuild since the last (no list, index or slot store reallocated), the same tables
    const q = this.quick;
    if (this.splitBuild === build && this.view !== null && team.attached === this && q[0] === constants.values && q[1] === table
      && q[2] === wallTable && q[3] === critical && q[4] === this.discs.loadX) return this.view;
    q[0] = constants.values; q[1] = table; q[2] = wallTable; q[3] = critical; q[4] = this.discs.loadX;
    if (this.splitBuild !== build) {
      this.index.build(pairs, n);
      this.slots.fit(pairs.capacity, n, wallPairs.capacity);
      const rows = pairs.rowStart, walls = wallPairs.rowStart;
      // rows of about equal work: a candidate weighing one, a contact (the flags carried over from the last list)
      // CONTACT_WEIGHT more, a disc-wall candidate WALL_WEIGHT, the row itself (its sums, velocity and position)
      // DISC_WEIGHT
      const active = this.activeBefore(pairs, n);
      splitRows(team.rowSplit, team.threads, n, (i) => rows[i] + CONTACT_WEIGHT * active[i] + WALL_WEIGHT * walls[i] + DISC_WEIGHT * i);
      markDirect(this.slots.direct, team.bandEnd, this.index, team.rowSplit, team.threads, n);
      this.splitBuild = build;
    }
    const spare = this.neighbors.spareLists;
    const listsKnown = this.pairsSent.includes(pairs) && this.wallPairsSent.includes(wallPairs);
    if (!listsKnown) { this.pairsSent = [pairs, spare.disc]; this.wallPairsSent = [wallPairs, spare.wall]; }
    const arrays = [constants.values, this.index.slot, this.slots.fx, this.slots.rowFx, this.slots.wallFx, table, wallTable, critical, this.discs.loadX, ...this.pairsSent, ...this.wallPairsSent];
    const same = listsKnown && this.view !== null && team.attached === this && arrays.length === this.sent.length && arrays.every((a, k) => a === this.sent[k]);
    if (same) return this.view!;
    this.sent = arrays;
    const descriptor = this.describe(constants, table, wallTable, critical);
    const lone = { tran: critical.loneTran, shear: critical.loneShear };
    this.view = {
      threads: team.threads, control: team.control, params: team.params, results: team.results, times: team.times, rowSplit: team.rowSplit, bandEnd: team.bandEnd,
      discs: this.discs, walls: this.walls, discPairs: this.pairsSent, wallPairs: this.wallPairsSent, constants, slots: this.slots, index: this.index,
      old: this.old, before: this.before, refX: this.neighbors.refX, refY: this.neighbors.refY, table, wallTable, flags: this.flags, lone,
      least: leastTables({ table, wallTable, flags: this.flags, lone } as TeamDescriptor), ...scratch(),
    };
    if (team.threads > 1) team.attach(this, descriptor);
    else team.attached = this;
    return this.view;
  }

  private describe(constants: PairConstants, table: MaterialTable, wallTable: MaterialTable, critical: CriticalStep): TeamDescriptor {
    const team = this.team;
    return {
      threads: team.threads, control: team.control, params: team.params, results: team.results, times: team.times, rowSplit: team.rowSplit, bandEnd: team.bandEnd,
      discs: pick(this.discs, DISC_FIELDS),
      walls: pick(this.walls, WALL_FIELDS),
      discPairs: this.pairsSent.map((l) => pick(l, PAIR_FIELDS)),
      wallPairs: this.wallPairsSent.map((l) => pick(l, PAIR_FIELDS)),
      constants: constants.values,
      slots: pick(this.slots, SLOT_FIELDS) as Record<string, Float64Array | Uint8Array>,
      index: { start: this.index.start, slot: this.index.slot, row: this.index.row },
      old: this.old, before: this.before, refX: this.neighbors.refX, refY: this.neighbors.refY,
      table: plain(table), wallTable: plain(wallTable), flags: { ...this.flags }, lone: { tran: critical.loneTran, shear: critical.loneShear },
    };
  }
}

const GUARD_FIELDS = [[R_BAD, R_BAD_PARTNER, R_BAD_DEPTH], [R_WALL_BAD, R_WALL_BAD_PARTNER, R_WALL_BAD_DEPTH]] as const;
/** What the threads read of each object (the rest stays with thread 0). */
const DISC_FIELDS = ['count', 'posX', 'posY', 'velX', 'velY', 'angle', 'angVel', 'radius', 'mass', 'inertia', 'invMass', 'invInertia', 'forceX', 'forceY', 'torque',
  'material', 'motion', 'hasLoads', 'loadX', 'loadY', 'periodX', 'periodY', 'lowX', 'lowY', 'imageX', 'imageY'] as const;
const WALL_FIELDS = ['count', 'startX', 'startY', 'endX', 'endY', 'pivotX', 'pivotY', 'velX', 'velY', 'spin', 'material', 'forceX', 'forceY', 'moment'] as const;
const PAIR_FIELDS = ['rowStart', 'partner', 'history', 'layout', 'normalForce', 'shearForce', 'active', 'sliding', 'bonded', 'capacity', 'hasBondFlags'] as const;
const SLOT_FIELDS = ['fx', 'fy', 'torque', 'moment', 'rowFx', 'rowFy', 'rowTorque', 'wallFx', 'wallFy', 'wallTorque', 'wallMoment', 'wallLever', 'direct'] as const;

function pick<T extends object>(from: T, fields: readonly string[]): Record<string, unknown> {
  const out: Record<string, unknown> = {};
  for (const f of fields) out[f] = (from as Record<string, unknown>)[f];
  return out;
}

/** A material table's data (its own fields: numbers and typed arrays), for a structured clone. */
function plain(table: MaterialTable): MaterialTable {
  return Object.fromEntries(Object.entries(table).filter(([, v]) => typeof v !== 'function')) as unknown as MaterialTable;
}
