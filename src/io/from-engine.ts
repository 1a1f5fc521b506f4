/**
 * Snapshots for the file writers from the engine's outputs: a frame's Float32 buffers (the page) or a trace
 * sample with the contact list taken at the same step (the CLI). Pure: arrays in, arrays out.
 */
import { CONTACT_STRIDE, DISC_STRIDE, WALL_STRIDE, type ContactList } from '../engine/frame.ts';
import type { Sample } from '../engine/simulation.ts';
import type { ContactSnapshot, DiscSnapshot, FrameSnapshot } from './snapshot.ts';

function strided(source: Float32Array, stride: number, field: number, count: number): Float64Array {
  const out = new Float64Array(count);
  for (let i = 0; i < count; i++) out[i] = source[stride * i + field];
  return out;
}

/** A copy of one frame's buffers (strides of src/engine/frame.ts) as a snapshot. */
export function snapshotFromFrame(
  frame: { discs: Float32Array; contacts: Float32Array; walls: Float32Array },
  counts: { discs: number; contacts: number; walls: number },
  step: number,
  time: number,
  clump?: ArrayLike<number>,
): FrameSnapshot {
  const n = counts.discs, c = counts.contacts;
  const D = DISC_STRIDE, C = CONTACT_STRIDE;
  const discs: DiscSnapshot = {
    count: n,
    x: strided(frame.discs, D, 0, n), y: strided(frame.discs, D, 1, n), radius: strided(frame.discs, D, 2, n),
    angle: strided(frame.discs, D, 3, n), vx: strided(frame.discs, D, 4, n), vy: strided(frame.discs, D, 5, n),
    spin: strided(frame.discs, D, 6, n), material: strided(frame.discs, D, 7, n), stress: strided(frame.discs, D, 9, n),
    ...(clump ? { clump } : {}),
  };
  const flags = strided(frame.contacts, C, 6, c);
  const contacts: ContactSnapshot = {
    count: c,
    x1: strided(frame.contacts, C, 0, c), y1: strided(frame.contacts, C, 1, c),
    x2: strided(frame.contacts, C, 2, c), y2: strided(frame.contacts, C, 3, c),
    normalForce: strided(frame.contacts, C, 4, c), shearForce: strided(frame.contacts, C, 5, c),
    wall: flags.map((f) => f & 1), sliding: flags.map((f) => (f & 2) >> 1),
  };
  return { step, time, discs, contacts, walls: { count: counts.walls, ends: Float64Array.from(frame.walls.subarray(0, WALL_STRIDE * counts.walls)) } };
}

/**
 * A trace sample (with particle state) and the contacts collected right after its step (collectContacts): disc
 * pairs join the sample's centres; a wall contact joins the centre to its point on the wall.
 */
export function snapshotFromSample(sample: Sample, radius: ArrayLike<number>, contacts: ContactList, wallEnds: ArrayLike<number>, wallCount: number, material?: ArrayLike<number>, clump?: ArrayLike<number>): FrameSnapshot {
  if (!sample.x || !sample.y || !sample.angle || !sample.vx || !sample.vy || !sample.spin) {
    throw new Error(`sample at step ${sample.step} has no particle state (record.particles is false)`);
  }
  const x = sample.x, y = sample.y;
  const n = contacts.count;
  const x1 = new Float64Array(n), y1 = new Float64Array(n), x2 = new Float64Array(n), y2 = new Float64Array(n);
  for (let k = 0; k < n; k++) {
    const i = contacts.first[k], j = contacts.second[k];
    x1[k] = x[i]; y1[k] = y[i];
    if (contacts.wall[k]) { x2[k] = contacts.wallPointX[k]; y2[k] = contacts.wallPointY[k]; } else { x2[k] = x[j]; y2[k] = y[j]; }
  }
  return {
    step: sample.step,
    time: sample.time,
    discs: { count: x.length, x, y, radius, angle: sample.angle, vx: sample.vx, vy: sample.vy, spin: sample.spin, material, ...(clump ? { clump } : {}) },
    contacts: { count: n, x1, y1, x2, y2, normalForce: contacts.normalForce, shearForce: contacts.shearForce, wall: contacts.wall, sliding: contacts.sliding },
    walls: { count: wallCount, ends: wallEnds },
  };
}
