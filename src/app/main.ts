/**
 * The page (view and controls): starts the engine's worker, sends commands, draws the frames it gets back.
 * A first page for the spine; the classroom page (issue 4) builds on it.
 */
import type { FromWorker, ToWorker } from '../../worker/protocol.ts';
import { drawFrame, fitTransform, type Transform } from './view.ts';

const SCENES = [
  { file: 'pile.json', label: 'Pile in a box' },
  { file: 'two-discs.json', label: 'Two discs' },
];

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const canvas = $<HTMLCanvasElement>('view');
const ctx = canvas.getContext('2d')!;
const picker = $<HTMLSelectElement>('scene-picker');
const playButton = $<HTMLButtonElement>('play');
const stats = $<HTMLDListElement>('stats');
const message = $<HTMLParagraphElement>('message');

const worker = new Worker(new URL('../../worker/engine.worker.ts', import.meta.url), { type: 'module' });
const send = (m: ToWorker) => worker.postMessage(m);

let bounds: [number, number, number, number] = [0, 0, 1, 1];
let wallCount = 0;
let transform: Transform = fitTransform(bounds, 1, 1);
let playing = false;

function resize(): void {
  const dpr = window.devicePixelRatio || 1;
  canvas.width = Math.round(canvas.clientWidth * dpr);
  canvas.height = Math.round(canvas.clientHeight * dpr);
  transform = fitTransform(bounds, canvas.width, canvas.height);
}

function setStats(entries: [string, string][]): void {
  stats.replaceChildren(...entries.flatMap(([k, v]) => {
    const dt = document.createElement('dt');
    dt.textContent = k;
    const dd = document.createElement('dd');
    dd.textContent = v;
    return [dt, dd];
  }));
}

worker.onmessage = (event: MessageEvent<FromWorker>) => {
  const m = event.data;
  if (m.type === 'ready') {
    bounds = m.bounds;
    wallCount = m.wallCount;
    $('scene-description').textContent = m.description || m.name;
    message.textContent = '';
    resize();
  } else if (m.type === 'frame') {
    drawFrame(ctx, transform, m.buffers, m.discCount, m.contactCount, wallCount, m.stats.maxNormalForce);
    const s = m.stats;
    setStats([
      ['time', `${s.time.toFixed(4)} s`],
      ['step', String(s.step)],
      ['dt', `${s.dt.toExponential(3)} s`],
      ['dt critical', `${s.dtCritical.toExponential(3)} s`],
      ['contacts', String(s.contacts)],
      ['kinetic energy', s.kinetic === null ? '-' : `${s.kinetic.toExponential(3)} J`],
      ['steps / s', s.stepsPerSecond.toFixed(0)],
    ]);
    send({ type: 'return', buffers: m.buffers });
  } else if (m.type === 'error') {
    message.textContent = m.message;
  }
};

async function loadScene(file: string): Promise<void> {
  const response = await fetch(`./scenes/${file}`);
  send({ type: 'init', sceneText: await response.text() });
}

for (const s of SCENES) {
  const option = document.createElement('option');
  option.value = s.file;
  option.textContent = s.label;
  picker.append(option);
}
picker.addEventListener('change', () => void loadScene(picker.value));
playButton.addEventListener('click', () => {
  playing = !playing;
  playButton.textContent = playing ? 'Pause' : 'Play';
  send({ type: playing ? 'play' : 'pause' });
});
$('step').addEventListener('click', () => send({ type: 'step', count: 1 }));
$('reset').addEventListener('click', () => send({ type: 'reset' }));
$<HTMLInputElement>('open-file').addEventListener('change', async (event) => {
  const file = (event.target as HTMLInputElement).files?.[0];
  if (file) send({ type: 'init', sceneText: await file.text() });
});
window.addEventListener('resize', resize);
resize();
void loadScene(SCENES[0].file);
