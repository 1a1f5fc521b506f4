/** A worker thread of a Node thread team (worker/team-node.ts): the team's program, src/engine/team-program.ts. */
import { parentPort } from 'node:worker_threads';
import { serveTeam } from '../src/engine/team-program.ts';

serveTeam((handler) => parentPort!.on('message', handler));
