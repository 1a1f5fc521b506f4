// The page's replay buffer (src/app/replay.ts): the last seconds of frames within a memory budget.
import { describe, expect, it } from 'vitest';
import { frameAt, ReplayBuffer } from '../src/app/replay.ts';

function buffers(discs: number, value: number) {
  return { discs: new Float32Array(12 * discs + 24).fill(value), contacts: new Float32Array(7 * 4), walls: new Float32Array(8) };
}
const STRIDES: [number, number, number] = [12, 7, 4];

describe('the replay buffer', () => {
  it('keeps the frames of the last seconds, copied (the worker reuses its buffers)', () => {
    const r = new ReplayBuffer(2, 1e6);
    for (let k = 0; k <= 60; k++) {
      const b = buffers(10, k);
      r.push({ discCount: 10, contactCount: 2, wallCount: 1, step: k, time: k * 0.01, wall: k * 100, crackCount: 0 }, b, STRIDES);
      b.discs.fill(-1); // the source is reused at once
    }
    const list = r.list();
    // 0..6 s at 10 frames a second, a 2 s window: frames from 4.0 s on
    expect(list[0].wall).toBe(4000);
    expect(list.at(-1)!.step).toBe(60);
    expect(r.span).toBe(2);
    expect(list.at(-1)!.buffers.discs[0]).toBe(60);
    expect(list.at(-1)!.buffers.discs.length).toBe(120); // the used part only
  });

  it('keeps fewer frames of a large scene (the float budget), and none of a frame above it', () => {
    const r = new ReplayBuffer(10, 12 * 100 * 5 + 5 * (28 + 8));
    for (let k = 0; k < 20; k++) r.push({ discCount: 100, contactCount: 4, wallCount: 2, step: k, time: k, wall: k, crackCount: 0 }, buffers(100, k), STRIDES);
    expect(r.length).toBe(5);
    const tiny = new ReplayBuffer(10, 100);
    tiny.push({ discCount: 100, contactCount: 0, wallCount: 0, step: 0, time: 0, wall: 0, crackCount: 0 }, buffers(100, 0), STRIDES);
    expect(tiny.length).toBe(0);
  });

  it('plays at the pace the frames were shown', () => {
    const r = new ReplayBuffer(10, 1e6);
    for (const wall of [1000, 1016, 1050, 1100, 1500]) r.push({ discCount: 1, contactCount: 0, wallCount: 0, step: wall, time: wall, wall, crackCount: 0 }, buffers(1, 0), STRIDES);
    const list = r.list();
    expect([0, 15, 16, 49, 50, 499, 500, 9999].map((t) => frameAt(list, t))).toEqual([0, 0, 1, 1, 2, 3, 4, 4]);
  });
});
