/**
 * The engine's Web Worker: binds EngineHost (worker/host.ts) to the worker's message port. The only code that
 * calls postMessage. Slices are scheduled through a MessageChannel, not setTimeout, because nested timers are
 * clamped to 4 ms, which would idle the worker a quarter of the time between 10 ms slices.
 */
import { EngineHost } from './host.ts';
import type { FromWorker, ToWorker } from './protocol.ts';

const scope = self as unknown as {
  postMessage(message: FromWorker, transfer?: Transferable[]): void;
  onmessage: ((e: MessageEvent<ToWorker>) => void) | null;
};

const channel = new MessageChannel();
const host = new EngineHost(
  (message, transfer = []) => scope.postMessage(message, transfer),
  () => channel.port2.postMessage(null),
  () => performance.now(),
  (ms) => { setTimeout(() => host.slice(), ms); },
);
channel.port1.onmessage = () => host.slice();
scope.onmessage = (event) => host.handle(event.data);
