/**
 * `npx tsx bench/frames-bench.ts`: frames per second the page draws for the classroom presets at a projector's size
 * (issue 13's bar: the road at 30 or more, the pile at 55 or more, in headless Chromium on this machine, with the
 * worker's step rate under the page beside it). Builds the page, serves it on 127.0.0.1, opens each preset in
 * Debian's headless Chromium, plays it at its own speed for a few seconds after a warm-up, and prints the frames
 * drawn per second (the page's requestAnimationFrame draws, from its read-only hook), the main thread's milliseconds
 * per frame in the view's draw, and the worker's steps per second.
 * Options: --presets pile,pavement  --size 1920x1080  --seconds 5  --rounds 2
 */
import { buildAndServe, launch } from '../tools/serve.ts';
import { option } from './options.ts';

const presets = option('--presets', 'pile,pavement').split(',');
const [width, height] = option('--size', '1920x1080').split('x').map(Number);
const seconds = Number(option('--seconds', '5'));
const rounds = Number(option('--rounds', '2'));

type Hook = { framesDrawn(): number; drawMilliseconds(): number; readyCount(): number };

const site = await buildAndServe();
const { browser, close } = await launch();
try {
  console.log(`frames per second in headless Chromium at ${width}x${height} (software canvas, this machine's cores)`);
  console.log('preset         round  frames/s  draw ms/frame  worker steps/s');
  for (const name of presets) {
    for (let round = 1; round <= rounds; round++) {
      const page = await browser.newPage({ viewport: { width, height } });
      await page.addInitScript(() => localStorage.setItem('dem2d.language', 'en'));
      await page.goto(site.url);
      await page.waitForFunction(() => (window as unknown as { dem2d: Hook }).dem2d.readyCount() > 0);
      const before = await page.evaluate(() => (window as unknown as { dem2d: Hook }).dem2d.readyCount());
      await page.selectOption('#scene-picker', `preset:${name}.json`);
      await page.waitForFunction((n) => (window as unknown as { dem2d: Hook }).dem2d.readyCount() > n, before, { timeout: 60_000 });
      await page.click('#play');
      await page.waitForTimeout(1500);
      const a = await page.evaluate(() => { const h = (window as unknown as { dem2d: Hook }).dem2d; return { frames: h.framesDrawn(), ms: h.drawMilliseconds(), t: performance.now() }; });
      await page.waitForTimeout(seconds * 1000);
      const b = await page.evaluate(() => { const h = (window as unknown as { dem2d: Hook }).dem2d; return { frames: h.framesDrawn(), ms: h.drawMilliseconds(), t: performance.now() }; });
      const rate = await page.$eval('[data-stat="statRate"]', (e) => (e as HTMLElement).dataset.value ?? '');
      const fps = ((b.frames - a.frames) * 1000) / (b.t - a.t);
      const msPer = (b.ms - a.ms) / Math.max(1, b.frames - a.frames);
      console.log(`${name.padEnd(14)} ${String(round).padStart(5)}  ${fps.toFixed(1).padStart(8)}  ${msPer.toFixed(2).padStart(13)}  ${String(Math.round(Number(rate))).padStart(14)}`);
      await page.close();
    }
  }
} finally {
  await close();
  await site.close();
}
