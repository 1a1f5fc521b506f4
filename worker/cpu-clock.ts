/**
 * A thread's own time on a core, in ms, for the thread team's timing mode (src/engine/team-program.ts
 * `teamClock`; bench/profile.ts --clock cpu): the first field of Linux's /proc/thread-self/schedstat (ns run on a
 * core), read through a descriptor opened by the thread itself (~4 us a read). Null where there is no such file.
 */
import { openSync, readSync } from 'node:fs';

export function cpuClock(): (() => number) | null {
  let fd: number;
  try { fd = openSync('/proc/thread-self/schedstat', 'r'); } catch { return null; }
  const buffer = new Uint8Array(64);
  return () => {
    const n = readSync(fd, buffer, 0, buffer.length, 0);
    let ns = 0;
    for (let i = 0; i < n && buffer[i] !== 32; i++) ns = ns * 10 + (buffer[i] - 48);
    return ns / 1e6;
  };
}

/** The environment variable that asks a Node team's workers for this clock (worker/team-node-thread.ts). */
export const CPU_CLOCK_ENV = 'DEM2D_TEAM_CLOCK';
