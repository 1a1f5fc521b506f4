/**
 * `npx tsx bench/page-bench.ts`: the page's speed (issue 4's bar: 10,000 discs in a settling pile drawn at 60
 * frames per second with force chains, the worker within 20 % of the engine's headless speed). It builds the page,
 * serves it on 127.0.0.1, opens it in Debian's headless Chromium, loads a pile of N discs raining into a box through
 * the page's own file-open path, plays it "as fast as it can" with force chains on, and measures for a few seconds:
 * the frames the page drew (its requestAnimationFrame draws, counted by the page's read-only hook) and the worker's
 * engine steps per second. Then the same scene in Node over the same steps (new Simulation(...).step() in a loop),
 * and the ratio of the two step rates. The scene's state evolves while it settles, so Node runs first to the step
 * where the browser's window began (untimed) and is timed over exactly the browser's steps.
 * Headless Chromium without a GPU rasterises the canvas in software: it draws slower than a laptop's browser, and on
 * two cores that drawing takes CPU from the worker. So each round also runs the worker alone: the page's own worker
 * bundle, started by a bare page that draws nothing and asks for no frames (`measureAlone` below), stepping the same
 * scene in windows of about a second that alternate with Node over the same steps from the same state. That is
 * issue 5's "the same engine inside Chromium's worker" without the page's drawing competing for the cores.
 * Issue 17's threads: the worker alone on 1 and 2 threads, the pile as the page runs it (its energy record on: every
 * step keeps the ledger, which the engine computes on one thread) and without the energy record (the team's steps).
 * Options: --sizes 2000,10000,20000  --seconds 5  --rounds 3  --pairs 5 (the worker alone's windows per size and
 * round)  --screenshots DIR (PNG of the view at each N)  --threads-only (only the threads' windows)
 * --thread-discs N (10000: the pile of the threads' windows)  --thread-seconds S (1: each threads' window)
 */
import { mkdirSync, readdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { parseSceneText } from '../src/scenes/load.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { buildAndServe, launch, type Site } from '../tools/serve.ts';
import type { Browser } from 'playwright-core';
import { flag, option } from './options.ts';

const sizes = option('--sizes', '2000,10000,20000').split(',').map(Number);
const seconds = Number(option('--seconds', '5'));
const warmSeconds = 1.5;
const shots = option('--screenshots', '');
const rounds_ = Number(option('--rounds', '3'));
const threadsOnly = flag('--threads-only');
const threadDiscs = Number(option('--thread-discs', '10000'));
const threadSeconds = Number(option('--thread-seconds', '1'));

/**
 * public/scenes/pile.json scaled up: N sand grains (radii 0.8 to 1.2 of the mean, 5 mm) placed at random in a box
 * (area fraction about 0.35) above the floor of a three-walled bin, falling under gravity; skin 0.2 of the mean
 * radius. The box keeps pile.json's aspect.
 */
export function pileScene(count: number): SceneInput {
  const r = 0.005;
  const meanArea = Math.PI * r * r * (1 + 0.2 * 0.2 / 3); // E[R^2] for R uniform on [0.8 r, 1.2 r]
  const boxArea = (count * meanArea) / 0.35;
  const width = Math.sqrt(boxArea * (0.3 / 0.43));
  const height = boxArea / width;
  const sand = { density: 2650, normalStiffness: 1e6, shearStiffness: 5e5, friction: 0.5, restitution: 0.4 };
  const steel = { density: 7800, normalStiffness: 1e7, shearStiffness: 5e6, friction: 0.5, restitution: 0.4 };
  const top = 0.02 + height * 1.1;
  return {
    version: 1,
    name: `pile-${count}`,
    description: `${count} sand grains rain into a box and settle (the page benchmark).`,
    gravity: [0, -9.81],
    materials: { sand, steel },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0 },
    particles: [{ kind: 'random', material: 'sand', count, seed: 3, box: [0, 0.02, width, 0.02 + height], radius: [0.8 * r, 1.2 * r], maxAttempts: 1_000_000 }],
    walls: [
      { from: [0, 0], to: [width, 0], material: 'steel' },
      { from: [0, top], to: [0, 0], material: 'steel' },
      { from: [width, 0], to: [width, top], material: 'steel' },
    ],
    neighbor: { skin: 0.2 * r },
    timeStep: { mode: 'auto', fraction: 0.5 },
    run: { steps: 20000 },
    record: { every: 500 },
  };
}

interface Row { discs: number; contacts: number; fps: number; drawMs: number; pageRate: number; shownRate: string; nodeRate: number; steps: [number, number] }
interface AloneRow { discs: number; workerRate: number; nodeRate: number; steps: [number, number] }

type Hook = { dem2d: { framesDrawn(): number; drawMilliseconds(): number } };

/**
 * A page with nothing but the app's engine worker (the built bundle's `assets/engine.worker-*.js`, the file the app
 * loads): `alone.init(text)` loads a scene and resolves on its `ready`; `alone.steps(n)` sends the worker's `step`
 * command (n steps, paused) and then `hash`, and resolves to the step index and the milliseconds from sending to the
 * reply. It never sends `next`, so the worker fills no frames; nothing is drawn.
 */
function writeAlonePage(site: Site): string {
  const script = readdirSync(join(site.dir, 'assets')).find((f) => /^engine\.worker-.*\.js$/.test(f));
  if (!script) throw new Error(`no engine.worker-*.js in the built page's assets (${site.dir})`);
  writeFileSync(join(site.dir, 'worker-alone.html'), `<!doctype html><meta charset="utf-8"><title>worker alone</title>
<script type="module">
const worker = new Worker('/assets/${script}', { type: 'module' });
const waiting = { ready: [], hash: [], error: [], threads: [] };
worker.onmessage = (e) => {
  const m = e.data;
  if (m.type === 'threads') waiting.threads.splice(0).forEach((f) => f(m.count));
  if (m.type === 'ready') waiting.ready.splice(0).forEach((f) => f(m.discCount));
  if (m.type === 'hash') waiting.hash.splice(0).forEach((f) => f(m.step));
  if (m.type === 'error') waiting.error.push(m.message);
};
window.alone = {
  init: (text) => new Promise((resolve) => { waiting.ready.push(resolve); worker.postMessage({ type: 'init', sceneText: text, source: 'bench' }); }),
  steps: (n) => new Promise((resolve) => {
    const t0 = performance.now();
    waiting.hash.push((step) => resolve({ step, ms: performance.now() - t0 }));
    worker.postMessage({ type: 'step', count: n });
    worker.postMessage({ type: 'hash' });
  }),
  threads: (n) => new Promise((resolve) => { waiting.threads.push(resolve); worker.postMessage({ type: 'threads', count: n }); }),
  errors: () => waiting.error.slice(),
};
</script>`);
  return `${site.url}worker-alone.html`;
}

type Alone = { alone: { init(text: string): Promise<number>; steps(n: number): Promise<{ step: number; ms: number }>; threads(n: number): Promise<number>; errors(): string[] } };

/** The threads' windows of one variant of the pile: steps per second on 1 and on 2 workers, pair by pair. */
interface ThreadRates { one: number[]; two: number[] }
/** The pile's variants for the threads: as the page runs it, and without the energy record (no ledger). */
const THREAD_VARIANTS = [
  { name: 'as the page runs it (energy record on: every step keeps the ledger, on one thread)', energy: true },
  { name: 'energy record off (the team\'s steps)', energy: false },
] as const;

/**
 * Issue 17's bar in Chromium: the pile of 10,000 discs in the worker alone on 1 and on 2 threads (the engine worker
 * and one helper over shared memory; the page is served cross-origin isolated), alternating windows of the same
 * steps, --pairs of them. `energy`: the scene's energy record (on, the ledger makes every step serial). Returns the
 * steps per second of each window.
 */
async function measureThreads(browser: Browser, url: string, energy: boolean, count = threadDiscs): Promise<ThreadRates> {
  const page = await browser.newPage({ viewport: { width: 400, height: 300 } });
  const one: number[] = [], two: number[] = [];
  try {
    await page.goto(url);
    await page.waitForFunction(() => 'alone' in window);
    const scene = pileScene(count);
    const text = JSON.stringify({ ...scene, record: { ...scene.record, energy } });
    await page.evaluate((t) => (window as unknown as Alone).alone.init(t), text);
    const threads = (n: number) => page.evaluate((k) => (window as unknown as Alone).alone.threads(k), n);
    const steps = (n: number) => page.evaluate((k) => (window as unknown as Alone).alone.steps(k), n);
    const warm = await steps(200);
    const chunk = Math.max(50, Math.round((threadSeconds * 200) / (warm.ms / 1000)));
    for (let pair = 0; pair < ALONE_PAIRS; pair++) {
      for (const [n, into] of [[1, one], [2, two]] as const) {
        if (await threads(n) !== n) throw new Error(`the worker did not start ${n} threads (is the page cross-origin isolated?)`);
        // a new team's helper starts cold (its loops interpreted until the JIT has seen them): as many steps to warm
        // it as the engine worker had
        await steps(200);
        const w = await steps(chunk);
        into.push(chunk / (w.ms / 1000));
      }
    }
  } finally {
    await page.close();
  }
  return { one, two };
}

/** Alternating windows of about a second per size: the worker alone runs n steps, then Node the same n steps of
 *  the same scene from the same state (its own Simulation, kept in step with the worker's); one ratio per pair. */
const ALONE_PAIRS = Number(option('--pairs', '5'));

async function measureAlone(browser: Browser, url: string): Promise<AloneRow[]> {
  const rows: AloneRow[] = [];
  for (const count of sizes) {
    const page = await browser.newPage({ viewport: { width: 400, height: 300 } });
    try {
      await page.goto(url);
      await page.waitForFunction(() => 'alone' in window);
      const text = JSON.stringify(pileScene(count));
      const loaded = await page.evaluate((t) => (window as unknown as Alone).alone.init(t), text);
      if (loaded !== count) throw new Error(`the worker alone loaded ${loaded} discs, not ${count}`);
      const steps = (n: number) => page.evaluate((k) => (window as unknown as Alone).alone.steps(k), n);
      const sim = new Simulation(parseSceneText(text));
      // Warm both (JIT, and past the first rebuilds), and size the windows to about a second of the worker.
      const warm = await steps(200);
      for (let k = 0; k < 200; k++) sim.step();
      let chunk = Math.max(50, Math.round(200 / (warm.ms / 1000)));
      for (let pair = 0; pair < ALONE_PAIRS; pair++) {
        const w = await steps(chunk);
        const t0 = performance.now();
        for (let k = 0; k < chunk; k++) sim.step();
        const nodeMs = performance.now() - t0;
        if (w.step !== sim.stepIndex) throw new Error(`the worker is at step ${w.step}, Node at ${sim.stepIndex}`);
        rows.push({ discs: count, workerRate: chunk / (w.ms / 1000), nodeRate: chunk / (nodeMs / 1000), steps: [w.step - chunk, w.step] });
        chunk = Math.max(50, Math.round(chunk / (w.ms / 1000)));
      }
      const errors = await page.evaluate(() => (window as unknown as Alone).alone.errors());
      if (errors.length > 0) throw new Error(`the worker alone at N = ${count}: ${errors.join('; ')}`);
      const mine = rows.filter((r) => r.discs === count);
      process.stderr.write(`N = ${count}: worker alone / Node ${mine.map((r) => (r.workerRate / r.nodeRate).toFixed(2)).join(' ')}\n`);
    } finally {
      await page.close();
    }
  }
  return rows;
}

async function measurePage(): Promise<{ rows: Row[]; alone: AloneRow[]; threads: ThreadRates[] }> {
  const site = await buildAndServe();
  const { browser, close } = await launch();
  const rows: Row[] = [];
  let alone: AloneRow[] = [];
  let threads: ThreadRates[] = [];
  try {
    if (shots) {
      // The look at a size where outlines and rotation lines show: the default pile, settled, paused.
      mkdirSync(shots, { recursive: true });
      const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
      await page.goto(site.url);
      await page.waitForFunction(() => Number(document.getElementById('view')?.dataset.step ?? -1) >= 0);
      await page.selectOption('#speed', 'fast');
      await page.click('#play');
      await page.waitForFunction(() => Number((document.querySelector('[data-stat="statContacts"]') as HTMLElement).dataset.value) > 1000, undefined, { timeout: 30_000 });
      await page.click('#play');
      await page.waitForTimeout(300);
      await page.locator('#view').screenshot({ path: join(shots, 'pile-600.png') });
      await page.close();
    }
    for (const count of threadsOnly ? [] : sizes) {
      const text = JSON.stringify(pileScene(count));
      const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
      const problems: string[] = [];
      page.on('pageerror', (e) => problems.push(e.message));
      await page.goto(site.url);
      await page.waitForFunction(() => Number(document.getElementById('view')?.dataset.step ?? -1) >= 0);
      await page.setInputFiles('#open-file', { name: `pile-${count}.json`, mimeType: 'application/json', buffer: Buffer.from(text) });
      await page.waitForFunction((n) => (document.querySelector('[data-stat="statDiscs"]') as HTMLElement).dataset.value === String(n), count, { timeout: 60_000 });
      await page.selectOption('#speed', 'fast');
      if (!(await page.isChecked('#show-chains'))) await page.check('#show-chains');
      await page.click('#play');
      await page.waitForTimeout(warmSeconds * 1000);
      const read = () => page.evaluate(() => ({
        t: performance.now(),
        frames: (window as unknown as Hook).dem2d.framesDrawn(),
        drawMs: (window as unknown as Hook).dem2d.drawMilliseconds(),
        step: Number(document.getElementById('view')!.dataset.step),
        contacts: Number(document.getElementById('view')!.dataset.contacts),
        rate: document.querySelector('[data-stat="statRate"]')!.textContent ?? '',
      }));
      const a = await read();
      await page.waitForTimeout(seconds * 1000);
      const b = await read();
      if (shots) {
        await page.locator('#view').screenshot({ path: join(shots, `pile-${count}.png`) });
      }
      await page.close();
      if (problems.length > 0) throw new Error(`page errors at N = ${count}: ${problems.join('; ')}`);
      const wall = (b.t - a.t) / 1000;
      const frames = b.frames - a.frames;
      rows.push({
        discs: count, contacts: b.contacts, fps: frames / wall, drawMs: (b.drawMs - a.drawMs) / Math.max(1, frames),
        pageRate: (b.step - a.step) / wall, shownRate: b.rate, nodeRate: 0, steps: [a.step, b.step],
      });
      process.stderr.write(`N = ${count}: ${(frames / wall).toFixed(1)} fps, ${((b.step - a.step) / wall).toFixed(0)} steps/s in the worker\n`);
    }
    const aloneUrl = writeAlonePage(site);
    if (!threadsOnly) alone = await measureAlone(browser, aloneUrl);
    threads = [];
    for (const variant of THREAD_VARIANTS) threads.push(await measureThreads(browser, aloneUrl, variant.energy));
  } finally {
    await close();
    await site.close();
  }
  return { rows, alone, threads };
}

/** Node over the browser's steps [from, to): run to `from` untimed (a few hundred steps of it warm the JIT). */
function measureNode(count: number, from: number, to: number): number {
  const sim = new Simulation(parseSceneText(JSON.stringify(pileScene(count))));
  for (let n = 0; n < from; n++) sim.step();
  const t0 = performance.now();
  for (let n = from; n < to; n++) sim.step();
  return (to - from) / ((performance.now() - t0) / 1000);
}

const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

async function main(): Promise<void> {
  // Rounds of (the page's window, the worker alone's windows, then Node over the page's steps): the machine's speed
  // drifts between windows, so the ratio is taken per window, and its median and range printed.
  const rounds: Row[][] = [];
  const aloneRounds: AloneRow[][] = [];
  const threadRates: ThreadRates[] = THREAD_VARIANTS.map(() => ({ one: [], two: [] }));
  for (let round = 0; round < rounds_; round++) {
    const { rows, alone, threads } = await measurePage();
    threads.forEach((t, k) => { threadRates[k].one.push(...t.one); threadRates[k].two.push(...t.two); });
    for (const row of rows) row.nodeRate = measureNode(row.discs, row.steps[0], row.steps[1]);
    rounds.push(rows);
    aloneRounds.push(alone);
  }
  if (!threadsOnly) {
    console.log(`\nthe page in headless Chromium (software canvas, no GPU), 1280 x 900, "as fast as it can", force chains on, ${seconds} s each, ${rounds_} rounds (each the page's window, then Node over the same steps)`);
    console.log('discs    contacts   frames/s   draw ms/frame   worker steps/s (shown)   Node steps/s   worker/Node per round   median');
    sizes.forEach((_, k) => {
      const rows = rounds.map((r) => r[k]);
      const r = rows[rows.length - 1];
      console.log(
        `${String(r.discs).padEnd(8)} ${String(r.contacts).padEnd(10)} ${r.fps.toFixed(1).padEnd(10)} ${r.drawMs.toFixed(1).padEnd(15)} `
        + `${`${r.pageRate.toFixed(0)} (${r.shownRate})`.padEnd(24)} ${r.nodeRate.toFixed(0).padEnd(14)} ${rows.map((x) => (x.pageRate / x.nodeRate).toFixed(2)).join(' ').padEnd(23)} ${median(rows.map((x) => x.pageRate / x.nodeRate)).toFixed(2)}`,
      );
    });
    console.log(`\nthe engine in Chromium's worker alone (the page's worker bundle; no drawing, no frames): windows of about 1 s of the worker's \`step\` command, each followed by Node over the same steps from the same state, ${ALONE_PAIRS} pairs per size per round (issue 5's bar: worker/Node >= 0.9)`);
    console.log('discs    worker steps/s   Node steps/s   worker/Node: least, median, most (pairs)');
    sizes.forEach((count) => {
      const rows = aloneRounds.flat().filter((r) => r.discs === count);
      const ratios = rows.map((r) => r.workerRate / r.nodeRate).sort((x, y) => x - y);
      console.log(
        `${String(count).padEnd(8)} ${median(rows.map((r) => r.workerRate)).toFixed(0).padEnd(16)} ${median(rows.map((r) => r.nodeRate)).toFixed(0).padEnd(14)} `
        + `${ratios[0].toFixed(2)}, ${median(ratios).toFixed(2)}, ${ratios[ratios.length - 1].toFixed(2)} (${ratios.length})`,
      );
    });
  }
  console.log(`
threads in Chromium's worker alone (issue 17's bar: the pile of 10,000 discs on 2 workers >= 1.6x on 1), the pile of ${threadDiscs.toLocaleString('en')} discs: windows of about ${threadSeconds} s, alternating`);
  THREAD_VARIANTS.forEach((variant, k) => {
    const { one, two } = threadRates[k];
    const pairs = one.map((r, p) => two[p] / r).sort((x, y) => x - y);
    console.log(`${variant.name}: 1 worker ${median(one).toFixed(0)} steps/s, 2 workers ${median(two).toFixed(0)} steps/s; 2 / 1: least ${pairs[0].toFixed(2)}, median ${median(pairs).toFixed(2)}, most ${pairs[pairs.length - 1].toFixed(2)} (${pairs.length} pairs)`);
  });
}

if (import.meta.url === pathToFileURL(process.argv[1] ?? '').href) await main();
