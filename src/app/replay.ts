/**
 * "Replay the last seconds" (issue 13, item 4): the frames the page was sent in the last REPLAY_SECONDS of wall
 * time, copied as they arrive, within a memory budget (a large scene keeps fewer of them). Played back at the
 * pace they were shown. Buffers of dropped frames are reused, so recording allocates only while the buffer fills.
 */
import type { FrameBuffers } from '../../worker/protocol.ts';

export const REPLAY_SECONDS = 10;
/** Floats kept at most (Float32: 4 bytes each): 6e6 is 24 MB, ten seconds of the pile, a second of the road. */
export const REPLAY_MAX_FLOATS = 6_000_000;

export interface ReplayFrame {
  buffers: FrameBuffers;
  discCount: number;
  contactCount: number;
  wallCount: number;
  step: number;
  /** Simulated time (s). */
  time: number;
  /** Wall time it was shown at (ms, performance.now). */
  wall: number;
  /** The cracks drawn by then (the page's list only grows within a run). */
  crackCount: number;
}

function floatsOf(f: FrameBuffers): number {
  return f.discs.length + f.contacts.length + f.walls.length;
}

function copyInto(target: Float32Array | undefined, source: Float32Array): Float32Array {
  if (target === undefined || target.length < source.length) return source.slice();
  target.set(source);
  return target;
}

export class ReplayBuffer {
  private frames: ReplayFrame[] = [];
  private spare: FrameBuffers[] = [];
  private floats = 0;

  constructor(readonly seconds = REPLAY_SECONDS, readonly maxFloats = REPLAY_MAX_FLOATS) {}

  /** Keeps a copy of the frame's used part (`strides`: floats per disc, contact, wall). */
  push(frame: Omit<ReplayFrame, 'buffers'>, buffers: FrameBuffers, strides: [number, number, number]): void {
    const used = {
      discs: buffers.discs.subarray(0, frame.discCount * strides[0]),
      contacts: buffers.contacts.subarray(0, frame.contactCount * strides[1]),
      walls: buffers.walls.subarray(0, frame.wallCount * strides[2]),
    };
    const size = used.discs.length + used.contacts.length + used.walls.length;
    if (size > this.maxFloats) return; // one frame over the budget: nothing to replay
    const reuse = this.spare.pop();
    const copy: FrameBuffers = {
      discs: copyInto(reuse?.discs, used.discs),
      contacts: copyInto(reuse?.contacts, used.contacts),
      walls: copyInto(reuse?.walls, used.walls),
    };
    this.frames.push({ ...frame, buffers: copy });
    this.floats += floatsOf(copy);
    const oldest = frame.wall - this.seconds * 1000;
    while (this.frames.length > 1 && (this.frames[0].wall < oldest || this.floats > this.maxFloats)) {
      const dropped = this.frames.shift()!;
      this.floats -= floatsOf(dropped.buffers);
      if (this.spare.length < 2) this.spare.push(dropped.buffers);
    }
  }

  clear(): void {
    this.frames = [];
    this.spare = [];
    this.floats = 0;
  }

  get length(): number {
    return this.frames.length;
  }

  /** Wall seconds between the first and the last frame kept. */
  get span(): number {
    return this.frames.length < 2 ? 0 : (this.frames[this.frames.length - 1].wall - this.frames[0].wall) / 1000;
  }

  /** The frames kept, oldest first (a copy of the list: the recording may go on). */
  list(): ReplayFrame[] {
    return this.frames.slice();
  }
}

/** The frame of a replay `elapsed` ms after its start: the last one shown by then at the original pace. */
export function frameAt(frames: readonly ReplayFrame[], elapsed: number): number {
  const t = frames[0].wall + elapsed;
  let lo = 0, hi = frames.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (frames[mid].wall <= t) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}
