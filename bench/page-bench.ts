/**
 * `npx tsx bench/page-bench.ts`: the page's speed (issue 4's bar: 10,000 discs in a settling pile drawn at 60
 * frames per second with force chains, the worker within 20 % of the engine's headless speed). It builds the page,
 * serves it on 127.0.0.1, opens it in Debian's headless Chromium, loads a pile of N discs raining into a box through
 * the page's own file-open path, plays it "as fast as it can" with force chains on, and measures for a few seconds:
 * the frames the page drew (its requestAnimationFrame draws, counted by the page's read-only hook) and the worker's
 * engine steps per second. Then the same scene in Node over the same steps (new Simulation(...).step() in a loop),
 * and the ratio of the two step rates. The scene's state evolves while it settles, so Node runs first to the step
 * where the browser's window began (untimed) and is timed over exactly the browser's steps.
 * Headless Chromium without a GPU rasterises the canvas in software: it draws slower than a laptop's browser.
 * Options: --sizes 2000,10000,20000  --seconds 5  --rounds 3  --screenshots DIR (PNG of the view at each N)
 */
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { parseSceneText } from '../src/scenes/load.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { buildAndServe, launch } from '../tests/page/serve.ts';

const args = process.argv.slice(2);
const option = (name: string, fallback: string) => {
  const k = args.indexOf(name);
  return k >= 0 && args[k + 1] !== undefined ? args[k + 1] : fallback;
};
const sizes = option('--sizes', '2000,10000,20000').split(',').map(Number);
const seconds = Number(option('--seconds', '5'));
const warmSeconds = 1.5;
const shots = option('--screenshots', '');
const rounds_ = Number(option('--rounds', '3'));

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

type Hook = { dem2d: { framesDrawn(): number; drawMilliseconds(): number } };

async function measurePage(): Promise<Row[]> {
  const site = await buildAndServe();
  const { browser, close } = await launch();
  const rows: Row[] = [];
  try {
    if (shots) {
      // The look at a size where outlines and rotation lines show: the default pile, settled, paused.
      mkdirSync(shots, { recursive: true });
      const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
      await page.goto(site.url);
      await page.waitForFunction(() => Number(document.getElementById('view')?.dataset.step ?? -1) >= 0);
      await page.selectOption('#speed', 'fast');
      await page.click('#play');
      await page.waitForFunction(() => Number(document.querySelector('[data-stat="statContacts"]')!.textContent) > 1000, undefined, { timeout: 30_000 });
      await page.click('#play');
      await page.waitForTimeout(300);
      await page.locator('#view').screenshot({ path: join(shots, 'pile-600.png') });
      await page.close();
    }
    for (const count of sizes) {
      const text = JSON.stringify(pileScene(count));
      const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
      const problems: string[] = [];
      page.on('pageerror', (e) => problems.push(e.message));
      await page.goto(site.url);
      await page.waitForFunction(() => Number(document.getElementById('view')?.dataset.step ?? -1) >= 0);
      await page.setInputFiles('#open-file', { name: `pile-${count}.json`, mimeType: 'application/json', buffer: Buffer.from(text) });
      await page.waitForFunction((n) => document.querySelector('[data-stat="statDiscs"]')!.textContent === String(n), count, { timeout: 60_000 });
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
  } finally {
    await close();
    await site.close();
  }
  return rows;
}

/** Node over the browser's steps [from, to): run to `from` untimed (a few hundred steps of it warm the JIT). */
function measureNode(count: number, from: number, to: number): number {
  const sim = new Simulation(parseSceneText(JSON.stringify(pileScene(count))));
  for (let n = 0; n < from; n++) sim.step();
  const t0 = performance.now();
  for (let n = from; n < to; n++) sim.step();
  return (to - from) / ((performance.now() - t0) / 1000);
}

async function main(): Promise<void> {
  // Rounds of (the page's window, then Node over the same steps): the machine's speed drifts between windows, so
  // the ratio is taken per round, and its median and range over the rounds printed.
  const rounds: Row[][] = [];
  for (let round = 0; round < rounds_; round++) {
    const rows = await measurePage();
    for (const row of rows) row.nodeRate = measureNode(row.discs, row.steps[0], row.steps[1]);
    rounds.push(rows);
  }
  console.log(`\nthe page in headless Chromium (software canvas, no GPU), 1280 x 900, "as fast as it can", force chains on, ${seconds} s each, ${rounds_} rounds (each the page's window, then Node over the same steps)`);
  console.log('discs    contacts   frames/s   draw ms/frame   worker steps/s (shown)   Node steps/s   worker/Node per round   median');
  sizes.forEach((_, k) => {
    const rows = rounds.map((r) => r[k]);
    const ratios = rows.map((r) => r.pageRate / r.nodeRate).sort((a, b) => a - b);
    const r = rows[rows.length - 1];
    console.log(
      `${String(r.discs).padEnd(8)} ${String(r.contacts).padEnd(10)} ${r.fps.toFixed(1).padEnd(10)} ${r.drawMs.toFixed(1).padEnd(15)} `
      + `${`${r.pageRate.toFixed(0)} (${r.shownRate})`.padEnd(24)} ${r.nodeRate.toFixed(0).padEnd(14)} ${rows.map((x) => (x.pageRate / x.nodeRate).toFixed(2)).join(' ').padEnd(23)} ${ratios[Math.floor(ratios.length / 2)].toFixed(2)}`,
    );
  });
}

if (import.meta.url === pathToFileURL(process.argv[1] ?? '').href) await main();
