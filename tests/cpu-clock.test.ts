/**
 * worker/cpu-clock.ts: a thread's own time on a core (the team's timing mode with bench/profile.ts --clock cpu).
 * On a core the thread can only have been for at most the wall time that passed, and a busy loop puts it there.
 */
import { describe, expect, it } from 'vitest';
import { cpuClock } from '../worker/cpu-clock.ts';

describe('cpuClock', () => {
  const clock = cpuClock();
  it.runIf(clock !== null)('counts a busy loop: more than nothing, at most the wall time that passed (ms)', () => {
    const now = clock!;
    const wall0 = performance.now(), cpu0 = now();
    let s = 0;
    while (performance.now() - wall0 < 30) s += Math.sqrt(s + 1);
    const cpu = now() - cpu0, wall = performance.now() - wall0;
    expect(s).toBeGreaterThan(0);
    expect(cpu).toBeGreaterThan(0);
    // schedstat counts in nanoseconds; a read between the two wall-clock reads cannot exceed them
    expect(cpu).toBeLessThanOrEqual(wall + 1e-3);
  });
});
