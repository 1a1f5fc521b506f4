/**
 * The engine's Web Worker: owns the simulation, steps it in slices of ~12 ms (so commands are answered between
 * slices), and posts frames when the page has handed the last buffers back (back-pressure at the display's rate).
 * The only code that calls postMessage.
 */
import { parseSceneText, SceneError } from '../src/scenes/load.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { fillFrame, frameCapacity } from '../src/engine/frame.ts';
import type { FrameBuffers, FromWorker, ToWorker } from './protocol.ts';

const scope = self as unknown as { postMessage(message: FromWorker, transfer?: Transferable[]): void; onmessage: ((e: MessageEvent<ToWorker>) => void) | null };

let sceneText = '';
let simulation: Simulation | null = null;
let playing = false;
let spare: FrameBuffers | null = null;
let pageHasFrame = false;
let loopScheduled = false;
let recentRate = 0;

function post(message: FromWorker, transfer: Transferable[] = []): void {
  scope.postMessage(message, transfer);
}

function load(text: string): void {
  try {
    const next = new Simulation(parseSceneText(text));
    simulation = next;
    sceneText = text;
    spare = null;
    const d = next.discs;
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (let i = 0; i < d.count; i++) {
      x0 = Math.min(x0, d.posX[i] - d.radius[i]); x1 = Math.max(x1, d.posX[i] + d.radius[i]);
      y0 = Math.min(y0, d.posY[i] - d.radius[i]); y1 = Math.max(y1, d.posY[i] + d.radius[i]);
    }
    const w = next.walls;
    for (let k = 0; k < w.count; k++) {
      x0 = Math.min(x0, w.startX[k], w.endX[k]); x1 = Math.max(x1, w.startX[k], w.endX[k]);
      y0 = Math.min(y0, w.startY[k], w.endY[k]); y1 = Math.max(y1, w.startY[k], w.endY[k]);
    }
    post({ type: 'ready', name: next.scene.name, description: next.scene.description, discCount: d.count, wallCount: w.count, bounds: [x0, y0, x1, y1] });
    pageHasFrame = false;
    sendFrame();
  } catch (error) {
    // The running simulation (if any) is kept: a bad file never costs the state.
    if (error instanceof SceneError) post({ type: 'error', message: error.message, issues: error.issues });
    else post({ type: 'error', message: String(error), issues: [] });
  }
}

function sendFrame(): void {
  if (!simulation || pageHasFrame) return;
  const need = frameCapacity(simulation);
  let buffers = spare;
  if (!buffers || buffers.discs.length < need.discs || buffers.contacts.length < need.contacts || buffers.walls.length < need.walls) {
    buffers = { discs: new Float32Array(need.discs), contacts: new Float32Array(need.contacts), walls: new Float32Array(need.walls) };
  }
  spare = null;
  const filled = fillFrame(simulation, buffers);
  const e = simulation.energy;
  post({
    type: 'frame',
    buffers,
    discCount: simulation.discs.count,
    contactCount: filled.contacts,
    stats: {
      time: simulation.time, step: simulation.stepIndex, dt: simulation.dt, dtCritical: simulation.dtCritical,
      contacts: simulation.lastContacts, kinetic: e ? e.kinetic : null, ratio: simulation.ratio,
      maxNormalForce: filled.maxNormalForce, stepsPerSecond: recentRate, playing,
    },
  }, [buffers.discs.buffer, buffers.contacts.buffer, buffers.walls.buffer]);
  pageHasFrame = true;
}

function loop(): void {
  loopScheduled = false;
  if (!simulation || !playing) return;
  const start = performance.now();
  let steps = 0;
  try {
    while (performance.now() - start < 12) {
      for (let k = 0; k < 10; k++) simulation.step();
      steps += 10;
    }
  } catch (error) {
    playing = false;
    post({ type: 'error', message: `the simulation stopped: ${String(error)}`, issues: [] });
  }
  recentRate = steps / ((performance.now() - start) / 1000);
  sendFrame();
  schedule();
}

function schedule(): void {
  if (!loopScheduled && playing) {
    loopScheduled = true;
    setTimeout(loop, 0);
  }
}

scope.onmessage = (event: MessageEvent<ToWorker>) => {
  const message = event.data;
  switch (message.type) {
    case 'init': load(message.sceneText); break;
    case 'reset': if (sceneText) load(sceneText); break;
    case 'play': playing = true; schedule(); break;
    case 'pause': playing = false; sendFrame(); break;
    case 'step':
      if (simulation) for (let k = 0; k < Math.max(1, Math.min(message.count, 100000)); k++) simulation.step();
      sendFrame();
      break;
    case 'return':
      spare = message.buffers;
      pageHasFrame = false;
      if (!playing) break;
      break;
  }
};
