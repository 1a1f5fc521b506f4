/**
 * A helper worker of the page's thread team (issue 17): started by the engine worker (engine.worker.ts), it runs
 * the team's program (src/engine/team-program.ts) over the engine's shared arrays. It says once that it is up.
 */
import { serveTeam } from '../src/engine/team-program.ts';

const scope = self as unknown as { postMessage(message: { type: 'up' }): void; onmessage: ((e: MessageEvent) => void) | null };
serveTeam((handler) => { scope.onmessage = (e) => handler(e.data); });
scope.postMessage({ type: 'up' });
