/**
 * The engine's Web Worker: binds EngineHost (worker/host.ts) to the worker's message port. The only code that
 * calls postMessage. Slices are scheduled through a MessageChannel, not setTimeout, because nested timers are
 * clamped to 4 ms, which would idle the worker a quarter of the time between 10 ms slices.
 */
import { EngineHost, type TeamFactory } from './host.ts';
import type { FromWorker, ToWorker } from './protocol.ts';
import { ThreadTeam } from '../src/engine/team.ts';

const scope = self as unknown as {
  postMessage(message: FromWorker, transfer?: Transferable[]): void;
  onmessage: ((e: MessageEvent<ToWorker>) => void) | null;
};

/**
 * Thread teams: `threads - 1` helper module workers over the engine's SharedArrayBuffers, which exist only where
 * the page is cross-origin isolated (COOP/COEP headers: vite.config.ts); elsewhere none (one thread, and the page
 * says so). A helper that does not start within 10 s fails the request.
 */
const teams: TeamFactory | null = (self as unknown as { crossOriginIsolated?: boolean }).crossOriginIsolated === true
  ? async (threads) => {
    const helpers = Array.from({ length: threads - 1 }, () => new Worker(new URL('./team.worker.ts', import.meta.url), { type: 'module' }));
    try {
      await Promise.all(helpers.map((w) => new Promise<void>((resolve, reject) => {
        const timer = setTimeout(() => reject(new Error('a helper worker did not start')), 10_000);
        w.onmessage = () => { clearTimeout(timer); resolve(); };
        w.onerror = (e) => { clearTimeout(timer); reject(new Error(e.message || 'a helper worker failed to load')); };
      })));
    } catch (error) {
      for (const w of helpers) w.terminate();
      throw error;
    }
    return new ThreadTeam(helpers.map((w) => ({ postMessage: (m) => w.postMessage(m), terminate: () => w.terminate() })), navigator.hardwareConcurrency || threads);
  }
  : null;

const channel = new MessageChannel();
const host = new EngineHost(
  (message, transfer = []) => scope.postMessage(message, transfer),
  () => channel.port2.postMessage(null),
  () => performance.now(),
  (ms) => { setTimeout(() => host.slice(), ms); },
  teams,
);
channel.port1.onmessage = () => host.slice();
scope.onmessage = (event) => host.handle(event.data);
