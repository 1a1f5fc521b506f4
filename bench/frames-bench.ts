/**
 * `npx tsx bench/frames-bench.ts`: frames per second the page draws for the classroom presets at a projector's size
 * (issue 13's bar: the road at 30 or more, the pile at 55 or more, in headless Chromium on this machine, with the
 * worker's step rate under the page beside it). Builds the page, serves it on 127.0.0.1, opens each preset in
 * Debian's headless Chromium, plays it at its own speed for a few seconds after a warm-up, and prints the frames
 * drawn per second (the page's requestAnimationFrame draws, from its read-only hook), the main thread's milliseconds
 * per frame in the view's draw, the wait from asking the worker for a frame to receiving it and the frame handler's
 * milliseconds (which of the worker and the page paces the frames), of that wait the part until the worker posted
 * the frame (the rest is the page's main thread busy with its own drawing and rendering), and the worker's steps
 * per second.
 * --trace adds, per preset, Chromium's trace of the measured seconds summed by thread and task (ms per frame): the
 * main thread's script, style, layout, paint and compositing, the worker's slices, the raster and GPU threads.
 * --profile adds V8's sampling profile of the page's main thread over the last round: self time by function.
 * Options: --presets pile,pavement  --size 1920x1080  --seconds 5  --rounds 2  --trace  --profile
 */
import { readFileSync } from 'node:fs';
import { flag } from './options.ts';
import { parseSceneText } from '../src/scenes/load.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { buildAndServe, launch, serve, type Site } from '../tools/serve.ts';
import { option } from './options.ts';

const presets = option('--presets', 'pile,pavement').split(',');
const [width, height] = option('--size', '1920x1080').split('x').map(Number);
const seconds = Number(option('--seconds', '5'));
const rounds = Number(option('--rounds', '2'));
/** Pages already built (`npx vite build --outDir DIR`), comma-separated: each round measures each, alternating (one
 *  before a change, one after), in this one locked run; the default builds this tree's page. */
const builds = option('--builds', '').split(',').filter(Boolean);

type Hook = { framesDrawn(): number; drawMilliseconds(): number; readyCount(): number; frameTimes?(): { received: number; waitMs: number; workerMs?: number; handlerMs: number; plotMs?: number } };
const trace = flag('--trace');
const profile = flag('--profile');

interface TraceEvent { name: string; ph: string; dur?: number; tdur?: number; tid: number; pid: number; args?: { name?: string } }

/** A trace's complete events summed by thread and name, in ms of the thread's CPU time (the trace's thread clock,
 *  `tdur`: what the task cost, whatever else the machine was running), per frame drawn. */
function summarise(events: TraceEvent[], frames: number): string {
  const threads = new Map<string, string>();
  for (const e of events) if (e.ph === 'M' && e.name === 'thread_name' && e.args?.name) threads.set(`${e.pid}:${e.tid}`, e.args.name);
  const sums = new Map<string, number>();
  const NAMES = new Set(['ThreadControllerImpl::RunTask', 'FunctionCall', 'EvaluateScript', 'v8.callFunction', 'UpdateLayoutTree', 'Layout', 'Paint', 'PrePaint', 'Layerize', 'UpdateLayer', 'CompositeLayers', 'Commit', 'RasterTask', 'ImageDecodeTask', 'GPUTask', 'ProxyMain::BeginMainFrame', 'BeginMainThreadFrame', 'HitTest', 'ParseHTML', 'MinorGC', 'MajorGC', 'V8.GC_SCAVENGER', 'V8.GCScavenger', 'V8.GCFinalizeMC']);
  for (const e of events) {
    if (e.ph !== 'X' || e.tdur === undefined || !NAMES.has(e.name)) continue;
    const thread = threads.get(`${e.pid}:${e.tid}`) ?? `tid ${e.tid}`;
    const key = `${thread.padEnd(28)} ${e.name}`;
    sums.set(key, (sums.get(key) ?? 0) + e.tdur / 1000);
  }
  // and the main thread's other slices, by name, the largest (what a Commit or a task holds)
  const main = new Map<string, number>();
  for (const e of events) {
    if (e.ph !== 'X' || e.tdur === undefined || NAMES.has(e.name) || threads.get(`${e.pid}:${e.tid}`) !== 'CrRendererMain') continue;
    main.set(e.name, (main.get(e.name) ?? 0) + e.tdur / 1000);
  }
  const others = [...main.entries()].sort((x, y) => y[1] - x[1]).slice(0, 12).map(([k, ms]) => `    ${`CrRendererMain (inner)       ${k}`.slice(0, 64).padEnd(64)} ${(ms / frames).toFixed(2).padStart(7)} ms CPU/frame`);
  return [...[...sums.entries()].filter(([, ms]) => ms / frames >= 0.05).sort((a, b) => a[0].localeCompare(b[0]))
    .map(([k, ms]) => `    ${k.padEnd(64)} ${(ms / frames).toFixed(2).padStart(7)} ms CPU/frame`), ...others].join('\n');
}

interface Profile { nodes: { id: number; callFrame: { functionName: string; url: string; lineNumber: number }; hitCount?: number }[]; startTime: number; endTime: number; samples: number[] }

/** V8's sampling profile of the page's main thread (--profile): self time by function, ms per frame drawn (a canvas
 *  or DOM call's native work under the call's own name; "(program)" is the browser's own work between tasks:
 *  style, layout, paint, the canvas's rasterising at the commit). */
function selfTimes(p: Profile, frames: number): string {
  const msPerSample = (p.endTime - p.startTime) / 1000 / Math.max(1, p.samples.length);
  const self = new Map<string, number>();
  for (const n of p.nodes) {
    const name = `${n.callFrame.functionName || '(anonymous)'}${n.callFrame.url ? ` ${n.callFrame.url.split('/').pop()}:${n.callFrame.lineNumber}` : ''}`;
    self.set(name, (self.get(name) ?? 0) + (n.hitCount ?? 0));
  }
  return [...self.entries()].sort((x, y) => y[1] - x[1]).slice(0, 25)
    .map(([name, hits]) => `    ${name.slice(0, 60).padEnd(60)} ${((hits * msPerSample) / frames).toFixed(2).padStart(7)} ms/frame`).join('\n');
}

/** Node's steps per second on the preset (the worker's engine without a page), over `seconds` after a second's
 *  warm-up, from the scene's start: the bar's "0.9 of Node's step rate" beside the worker's. A preset that the worker
 *  runs at its own paced speed (real time reached) steps slower in the page by design: its ratio says nothing. */
function nodeRate(preset: string): number {
  const sim = new Simulation(parseSceneText(readFileSync(new URL(`../public/scenes/${preset}.json`, import.meta.url), 'utf8')));
  const t0 = performance.now();
  while (performance.now() - t0 < 1000) sim.step();
  const s0 = sim.stepIndex, t1 = performance.now();
  while (performance.now() - t1 < seconds * 1000) sim.step();
  return (sim.stepIndex - s0) / ((performance.now() - t1) / 1000);
}

const sites: { label: string; site: Site }[] = builds.length > 0
  ? await Promise.all(builds.map(async (dir) => ({ label: dir.split('/').filter(Boolean).pop()!, site: await serve(dir) })))
  : [{ label: 'this tree', site: await buildAndServe() }];
const { browser, close } = await launch();
try {
  console.log(`frames per second in headless Chromium at ${width}x${height} (software canvas, this machine's cores)`);
  console.log('preset         round  frames/s  draw ms/frame  plots ms/frame  wait ms/frame  (worker ms)  handler ms/frame  worker steps/s  Node steps/s  ratio');
  for (const name of presets) {
    for (let round = 1; round <= rounds; round++) for (const { label, site } of sites) {
      const page = await browser.newPage({ viewport: { width, height } });
      await page.addInitScript(() => localStorage.setItem('dem2d.language', 'en'));
      await page.goto(site.url);
      await page.waitForFunction(() => (window as unknown as { dem2d: Hook }).dem2d.readyCount() > 0);
      const before = await page.evaluate(() => (window as unknown as { dem2d: Hook }).dem2d.readyCount());
      await page.selectOption('#scene-picker', `preset:${name}.json`);
      await page.waitForFunction((n) => (window as unknown as { dem2d: Hook }).dem2d.readyCount() > n, before, { timeout: 60_000 });
      await page.click('#play');
      await page.waitForTimeout(1500);
      const sample = () => page.evaluate(() => { const h = (window as unknown as { dem2d: Hook }).dem2d; return { frames: h.framesDrawn(), ms: h.drawMilliseconds(), t: performance.now(), step: Number(document.getElementById('view')!.dataset.step), ...{ workerMs: 0, plotMs: 0, ...(h.frameTimes?.() ?? { received: 0, waitMs: 0, handlerMs: 0 }) } }; });
      const tracing = trace && round === rounds;
      if (tracing) await browser.startTracing(page, { categories: ['devtools.timeline', 'disabled-by-default-devtools.timeline', 'toplevel', 'v8', 'cc', 'gpu', 'blink'] });
      const profiling = profile && round === rounds;
      const cdp = profiling ? await page.context().newCDPSession(page) : null;
      if (cdp) { await cdp.send('Profiler.enable'); await cdp.send('Profiler.setSamplingInterval', { interval: 500 }); await cdp.send('Profiler.start'); }
      const a = await sample();
      await page.waitForTimeout(seconds * 1000);
      const b = await sample();
      const profiled = cdp ? (await cdp.send('Profiler.stop')).profile as unknown as Profile : null;
      const traced = tracing ? await browser.stopTracing() : null;
      // the steps the page received over the window (what the worker achieved, frames and messages included; the
      // panel's rate counts the slices' stepping only)
      const rate = (b.step - a.step) / ((b.t - a.t) / 1000);
      await page.close();
      const node = nodeRate(name);
      const fps = ((b.frames - a.frames) * 1000) / (b.t - a.t);
      const msPer = (b.ms - a.ms) / Math.max(1, b.frames - a.frames);
      const received = Math.max(1, b.received - a.received);
      const wait = (b.waitMs - a.waitMs) / received, handler = (b.handlerMs - a.handlerMs) / received;
      const workerPart = ((b.workerMs ?? 0) - (a.workerMs ?? 0)) / received;
      const plotPart = ((b.plotMs ?? 0) - (a.plotMs ?? 0)) / Math.max(1, b.frames - a.frames);
      console.log(`${(sites.length > 1 ? `${name} ${label}` : name).padEnd(14)} ${String(round).padStart(5)}  ${fps.toFixed(1).padStart(8)}  ${msPer.toFixed(2).padStart(13)}  ${plotPart.toFixed(2).padStart(14)}  ${wait.toFixed(2).padStart(13)}  ${workerPart.toFixed(2).padStart(11)}  ${handler.toFixed(2).padStart(16)}  ${String(Math.round(rate)).padStart(14)}  ${String(Math.round(node)).padStart(12)}  ${(rate / node).toFixed(2).padStart(5)}`);
      if (profiled) console.log(selfTimes(profiled, Math.max(1, b.frames - a.frames)));
      if (traced) console.log(summarise((JSON.parse(traced.toString('utf8')) as { traceEvents: TraceEvent[] }).traceEvents, Math.max(1, b.frames - a.frames)));
    }
  }
} finally {
  await close();
  for (const { site } of sites) await site.close();
  console.log(`load: ${readFileSync('/proc/loadavg', 'utf8').trim()}`);
}
