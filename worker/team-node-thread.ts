/** A worker thread of a Node thread team (worker/team-node.ts): the team's program, src/engine/team-program.ts. */
import { parentPort } from 'node:worker_threads';
import { serveTeam, teamClock } from '../src/engine/team-program.ts';
import { cpuClock, CPU_CLOCK_ENV } from './cpu-clock.ts';

// bench/profile.ts --clock cpu: the timing mode counts this thread's time on a core
if (process.env[CPU_CLOCK_ENV] === 'cpu') teamClock.now = cpuClock() ?? teamClock.now;
serveTeam((handler) => parentPort!.on('message', handler));
