// The page in real headless Chromium (Debian's /usr/bin/chromium via playwright-core), against the built page
// served on 127.0.0.1: it loads without console errors under its CSP, the worker runs, the transport and a
// parameter do what they say, force chains reach the canvas's pixels, a bad file is reported while the running
// scene goes on, a share link reproduces the scene, the exports download, and the worker's run is bit-identical
// to Node's.
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import type { Page } from 'playwright-core';
import { usePage } from './fixture.ts';
import { parseSceneText } from '../../src/scenes/load.ts';
import { Simulation } from '../../src/engine/simulation.ts';
import { stateHash } from '../support/run.ts';
import { DIAL } from '../../src/app/dial.ts';
import { formatNumber } from '../../src/app/i18n/index.ts';

const fixture = usePage();

interface Opened { page: Page; problems: string[]; requests: string[] }

async function open(url = fixture.site.url): Promise<Opened> {
  const page = await fixture.browser.newPage({ viewport: { width: 1280, height: 900 }, acceptDownloads: true });
  const problems: string[] = [];
  const requests: string[] = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`${m.type()}: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  page.on('request', (r) => requests.push(r.url()));
  await page.goto(url);
  await page.waitForFunction(() => Number(document.getElementById('view')?.dataset.step ?? -1) >= 0 && document.querySelector('#scene-picker option') !== null);
  return { page, problems, requests };
}

const stepOf = (page: Page) => page.evaluate(() => Number(document.getElementById('view')!.dataset.step));
const stat = (page: Page, key: string) => page.evaluate((k) => document.querySelector(`[data-stat="${k}"]`)!.textContent ?? '', key);

async function waitForStep(page: Page, above: number): Promise<number> {
  await page.waitForFunction((n) => Number(document.getElementById('view')!.dataset.step) > n, above, { timeout: 15_000 });
  return stepOf(page);
}

/** Canvas pixels in the force chains' red (the screen theme's compression colour, rgb(255, 64, 48), and its
 *  anti-aliased edges); the discs under chains are drawn pale and dark, so none of them counts. */
function countChainRed(page: Page): Promise<number> {
  return page.evaluate(() => {
    const c = document.getElementById('view') as HTMLCanvasElement;
    const data = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < data.length; i += 4) if (data[i] > 170 && data[i + 1] < 120 && data[i + 2] < 110) n++;
    return n;
  });
}

/** The force chains' keys the page's legend drew last (its inspection hook). */
/** The built engine worker's URL (its bundle in the served page's assets). */
function workerUrl(): string {
  const bundle = readdirSync(join(fixture.site.dir, 'assets')).find((f) => /^engine\.worker-.*\.js$/.test(f));
  expect(bundle).toBeDefined();
  return `${fixture.site.url}assets/${bundle}`;
}

/**
 * Run in the page: the built worker driven with the protocol's own messages (a thread count when given, load,
 * step exactly `steps` steps, ask for the hash); its `threads` reply (null without a count) and its `hash` reply.
 */
async function hashInWorker({ url, sceneText, steps, threads }: { url: string; sceneText: string; steps: number; threads: number | null }) {
  const worker = new Worker(url, { type: 'module' });
  const reply = (type: string) => new Promise<Record<string, unknown>>((resolve) => {
    worker.addEventListener('message', (e) => { if (e.data.type === type || e.data.type === 'error') resolve(e.data); });
  });
  let team: Record<string, unknown> | null = null;
  if (threads !== null) {
    const answer = reply('threads');
    worker.postMessage({ type: 'threads', count: threads });
    team = await answer;
  }
  const ready = reply('ready');
  worker.postMessage({ type: 'init', sceneText, source: 'test' });
  await ready;
  const answer = reply('hash');
  worker.postMessage({ type: 'step', count: steps });
  worker.postMessage({ type: 'hash' });
  const hash = await answer;
  worker.terminate();
  return { team, hash };
}

function chainKeys(page: Page): Promise<string[]> {
  return page.evaluate(() => (window as unknown as { dem2d: { chainKeys(): string[] } }).dem2d.chainKeys());
}

describe('the page in Chromium', () => {
  it("the speed-accuracy dial reopens the preset with the study's knobs and says the run is scaled", async () => {
    // public/plots/dial.json (docs/speed-vs-error.md "The dial"): the Brazilian test's "classroom" position, a mass
    // scaling with its saving and its error as the study measured them
    const classroom = DIAL.scenes['brazilian.json'].positions.find((p) => p.name === 'classroom')!;
    expect(classroom.setting.mass).toBeGreaterThan(1);
    const escape = (x: string) => x.replace(/\./g, '\\.');
    const { page, problems } = await open();
    await page.selectOption('#scene-picker', 'preset:brazilian.json');
    await page.waitForFunction(() => /tensile strength/.test(document.querySelector('#dial p.note')!.textContent ?? ''));
    expect(await page.textContent('#dial [role="status"]')).toBe('This run is not scaled.');
    await page.click('#dial [data-position="classroom"]');
    await page.waitForFunction((m) => new RegExp(`masses x${m}\\b`).test(document.querySelector('#dial [role="status"]')!.textContent ?? ''), String(classroom.setting.mass));
    expect(await page.getAttribute('#dial [data-position="classroom"]', 'aria-pressed')).toBe('true');
    expect(await page.textContent('#dial p.note')).toMatch(new RegExp(`^classroom: ${escape(formatNumber(classroom.speedup, 'en', 2))}x fewer steps .* the tensile strength within ${escape(formatNumber(classroom.errorPercent, 'en', 2))} % of it`));
    expect(await stat(page, 'statDtRatio')).toMatch(/^1(\.0+)?$/);
    // the biaxial test states its inertial number (quasi-static as it stands)
    await page.selectOption('#scene-picker', 'preset:biaxial-dense.json');
    await page.waitForFunction(() => /Inertial number I = .*quasi-static/.test(document.querySelector('#dial [role="status"]')!.textContent ?? ''));
    expect(problems).toEqual([]);
    await page.close();
  }, 60_000);

  it('the built page has a CSP without unsafe-eval or inline scripts', () => {
    const html = readFileSync(join(fixture.site.dir, 'index.html'), 'utf8');
    const csp = html.match(/http-equiv="Content-Security-Policy" content="([^"]+)"/)?.[1] ?? '';
    expect(csp).toContain("script-src 'self'");
    expect(csp).not.toContain('unsafe-eval');
    expect(csp.match(/script-src[^;]*/)![0]).not.toContain('unsafe-inline');
    expect(html).not.toMatch(/<script(?![^>]*\bsrc=)[^>]*>/);
  });

  it('loads with no console error; the worker runs; play, pause, step and reset do what they say', async () => {
    const { page, problems, requests } = await open();
    expect(await page.textContent('#scene-picker option:checked')).toMatch(/pile/i);
    expect(await stepOf(page)).toBe(0);
    await page.click('#play');
    const s1 = await waitForStep(page, 0);
    const s2 = await waitForStep(page, s1);
    expect(s2).toBeGreaterThan(s1);
    await page.click('#play'); // pause
    await page.waitForFunction(() => document.getElementById('play')!.getAttribute('aria-pressed') === 'false');
    await page.waitForTimeout(150);
    const paused = await stepOf(page);
    await page.waitForTimeout(300);
    expect(await stepOf(page)).toBe(paused);
    // Step by one time step
    await page.selectOption('#step-size', 'step');
    await page.click('#step');
    expect(await waitForStep(page, paused)).toBe(paused + 1);
    // Step by 1 ms of simulated time: the time 1 ms on, in as many steps as the time step says (the pile's dt is
    // re-estimated as it settles, 77-119 us in Node: 9-13 steps; a 1-step Step would fail this)
    const t0 = Number(await page.$eval('[data-stat="statTime"]', (e) => (e as HTMLElement).dataset.value));
    const dt = Number(await page.$eval('[data-stat="statDt"]', (e) => (e as HTMLElement).dataset.value));
    await page.selectOption('#step-size', 'ms');
    await page.click('#step');
    const after = await waitForStep(page, paused + 1);
    expect(after - (paused + 1)).toBeGreaterThanOrEqual(Math.floor(0.8e-3 / dt));
    const t1 = Number(await page.$eval('[data-stat="statTime"]', (e) => (e as HTMLElement).dataset.value));
    expect(t1 - t0).toBeGreaterThanOrEqual(1e-3 - 1e-12);
    expect(t1 - t0).toBeLessThan(1e-3 + 2e-4);
    await page.click('#reset');
    await page.waitForFunction(() => document.getElementById('view')!.dataset.step === '0');
    expect(await stat(page, 'statTime')).toBe('0 s');
    expect(problems).toEqual([]);
    // only the page's own origin was asked for anything
    expect(requests.filter((u) => !u.startsWith(fixture.site.url) && !u.startsWith('data:') && !u.startsWith('blob:'))).toEqual([]);
    await page.close();
  });

  it('a parameter change applies live: the time-step fraction sets dt / dt_crit; a stiff change warns plainly', async () => {
    const { page, problems } = await open();
    // the pile has no rolling resistance: its slider is not shown; the heap has it, and shows it
    expect(await page.isHidden('#p-rolling')).toBe(true);
    expect(await page.isVisible('#p-friction')).toBe(true);
    await page.selectOption('#scene-picker', 'preset:heap.json');
    await page.waitForFunction(() => document.querySelector('[data-stat="statDiscs"]')!.textContent === '300');
    await page.waitForFunction(() => !document.getElementById('p-rolling')!.closest('label')!.hidden);
    expect(await page.isVisible('#p-rolling')).toBe(true);
    // two discs in free space: no walls, so no wall-force panel; the pile's three walls bring it back
    expect(await page.isVisible('#walls-figure')).toBe(true);
    expect(await page.inputValue('#speed')).toBe('realtime');
    await page.selectOption('#scene-picker', 'preset:two-discs.json');
    await page.waitForFunction(() => document.querySelector('[data-stat="statDiscs"]')!.textContent === '2');
    expect(await page.isHidden('#walls-figure')).toBe(true);
    // and a collision over in a millisecond opens in slow motion 1/100 (its view.speed); the pile in real time
    expect(await page.inputValue('#speed')).toBe('slower');
    await page.selectOption('#scene-picker', 'preset:pile.json');
    await page.waitForFunction(() => document.querySelector('[data-stat="statDiscs"]')!.textContent === '600');
    await page.waitForFunction(() => document.getElementById('p-rolling')!.closest('label')!.hidden);
    expect(await page.isHidden('#p-rolling')).toBe(true);
    expect(await page.isVisible('#walls-figure')).toBe(true);
    expect(await page.inputValue('#speed')).toBe('realtime');
    await page.locator('#p-fraction').fill('0.25');
    await page.waitForFunction(() => document.querySelector('[data-stat="statDtRatio"]')!.textContent === '0.25');
    expect(await page.textContent('#o-fraction')).toBe('0.25');
    await page.locator('#p-fraction').fill('0.95');
    await page.waitForFunction(() => document.getElementById('stability')!.className === 'caution');
    expect(await page.textContent('#stability')).toMatch(/0\.95 of the critical time step/);
    await page.locator('#p-friction').fill('0.1');
    await page.waitForFunction(() => document.getElementById('o-friction')!.textContent === '0.1');
    expect(problems).toEqual([]);
    await page.close();
  });

  it('force chains are drawn: chain-coloured pixels appear, and go when chains are switched off', async () => {
    const { page, problems } = await open();
    await page.selectOption('#speed', 'fast');
    await page.click('#play');
    // the pile has landed and most grains touch (about 1,090 contacts once settled), and the landing's impacts are
    // over (unbalanced force ratio below 1e-2): while grains still land, one impact sets the widest chain and the
    // weight's chains are drawn hairline-thin (the red pixels then ranged from 996 to 3,700 between runs)
    await page.waitForFunction(() => Number((document.querySelector('[data-stat="statContacts"]') as HTMLElement).dataset.value) > 1000
      && Number((document.querySelector('[data-stat="statRatio"]') as HTMLElement).dataset.value) < 1e-2, undefined, { timeout: 20_000 });
    await page.click('#play');
    await page.waitForTimeout(200);
    const withChains = await countChainRed(page);
    expect(withChains).toBeGreaterThan(1000);
    // the pile has no bonds, so nothing can pull: the legend keys compression only
    expect(await chainKeys(page)).toEqual(['compression']);
    await page.uncheck('#show-chains');
    await page.waitForTimeout(100);
    const without = await countChainRed(page);
    expect(without).toBeLessThan(withChains / 20);
    expect(problems).toEqual([]);
    await page.close();
  });

  it('a bad scene file shows the error, naming the field, and the running scene goes on', async () => {
    const { page } = await open();
    await page.click('#play');
    const before = await waitForStep(page, 0);
    const bad = JSON.parse(readFileSync(new URL('../../public/scenes/two-discs.json', import.meta.url), 'utf8'));
    bad.materials.glass.restitution = 3;
    await page.setInputFiles('#open-file', { name: 'bad.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(bad)) });
    await page.waitForSelector('#error:not([hidden])');
    const text = await page.textContent('#error');
    expect(text).toContain('materials.glass.restitution');
    expect(text).toMatch(/not loaded/);
    expect(await waitForStep(page, before)).toBeGreaterThan(before);
    expect(await stat(page, 'statDiscs')).toBe('600');
    expect(await page.textContent('#scene-picker option:checked')).toMatch(/pile/i);
    // user text is shown as text: markup in a file name or message is not parsed
    const evil = { ...bad, materials: { glass: { ...bad.materials.glass, restitution: 0.5 } }, name: '<img src=x onerror=alert(1)>' };
    evil.particles[0].material = '<b>bold</b>';
    await page.setInputFiles('#open-file', { name: 'evil.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(evil)) });
    await page.waitForFunction(() => document.getElementById('error')!.textContent!.includes('<b>bold</b>'));
    expect(await page.locator('#error b').count()).toBe(0);
    await page.close();
  });

  it('a share link reproduces the scene with its parameters; a damaged link is reported', async () => {
    const first = await open();
    await first.page.selectOption('#scene-picker', 'preset:hex-load.json');
    await first.page.waitForFunction(() => document.querySelector('[data-stat="statDiscs"]')!.textContent === '154');
    await first.page.locator('#p-gy').fill('-3');
    await first.page.waitForFunction(() => document.getElementById('o-gy')!.textContent === '-3 m/s²');
    await first.page.click('#share');
    await first.page.waitForSelector('#share-row:not([hidden])');
    const link = await first.page.inputValue('#share-link');
    expect(link.startsWith(fixture.site.url)).toBe(true);
    expect(link).toMatch(/#scene=z[A-Za-z0-9_-]+$/);
    await first.page.close();
    const second = await open(link);
    await second.page.waitForFunction(() => document.querySelector('[data-stat="statDiscs"]')!.textContent === '154');
    expect(await second.page.textContent('#o-gy')).toBe('-3 m/s²');
    expect(await second.page.textContent('#scene-picker option:checked')).toMatch(/hexagonal packing under load/i);
    expect(await second.page.textContent('#scene-description')).toMatch(/hexagonal packing/);
    expect(second.problems).toEqual([]);
    await second.page.close();
    const third = await open(`${fixture.site.url}#scene=zNOTDEFLATE`);
    await third.page.waitForSelector('#error:not([hidden])');
    expect(await third.page.textContent('#error')).toMatch(/link/);
    await third.page.waitForFunction(() => document.querySelector('[data-stat="statDiscs"]')!.textContent === '600'); // the default scene instead
    await third.page.close();
  });

  it('exports: VTK series as a ZIP, histories and particles as CSV, the view as PNG; Hungarian switches every label', async () => {
    const { page, problems } = await open();
    await page.click('#step');
    await waitForStep(page, 0);
    const grab = async (button: string) => {
      const [download] = await Promise.all([page.waitForEvent('download'), page.click(button)]);
      const path = await download.path();
      return { name: download.suggestedFilename(), bytes: readFileSync(path!) };
    };
    const zip = await grab('#export-vtk');
    expect(zip.name).toBe('pile-vtk.zip');
    expect(zip.bytes.readUInt32LE(0)).toBe(0x04034b50);
    expect(zip.bytes.includes(Buffer.from('dem2d.pvd'))).toBe(true);
    expect(zip.bytes.includes(Buffer.from('<VTKFile type="PolyData"'))).toBe(true);
    const history = await grab('#export-history');
    expect(history.bytes.toString().split('\n')[0]).toMatch(/^step,time,dt,dt_critical,contacts,ratio,energy_kinetic/);
    const particles = await grab('#export-particles');
    expect(particles.bytes.toString().trim().split('\n')).toHaveLength(601);
    const png = await grab('#export-png');
    expect(png.bytes.subarray(1, 4).toString()).toBe('PNG');
    await page.selectOption('#language', 'hu');
    expect(await page.textContent('#play')).toBe('Indítás');
    expect(await page.getAttribute('html', 'lang')).toBe('hu');
    expect(await page.textContent('#scene-picker option:checked')).toBe('Halom képződése a gravitáció hatására');
    expect(problems).toEqual([]);
    await page.close();
  });

  it('a disc can be dragged with the pointer', async () => {
    const { page } = await open();
    await page.selectOption('#scene-picker', 'preset:slope.json');
    await page.waitForFunction(() => document.querySelector('[data-stat="statDiscs"]')!.textContent === '2');
    const box = (await page.locator('#view').boundingBox())!;
    const positions = await page.evaluate(() => (window as unknown as { dem2d?: { discOnScreen(i: number): [number, number] | null } }).dem2d?.discOnScreen(0) ?? null);
    expect(positions).not.toBeNull();
    const [x, y] = positions!;
    await page.mouse.move(box.x + x, box.y + y);
    await page.mouse.down();
    await page.waitForFunction(() => document.getElementById('view')!.dataset.dragged === '0');
    await page.evaluate(() => document.getElementById('play')!.click()); // not page.click: the mouse is held down
    await page.mouse.move(box.x + x + 60, box.y + y - 80, { steps: 5 });
    await page.waitForTimeout(400);
    const [x2, y2] = (await page.evaluate(() => (window as unknown as { dem2d: { discOnScreen(i: number): [number, number] } }).dem2d.discOnScreen(0)));
    expect(y2).toBeLessThan(y - 30); // moved up on screen toward the pointer
    expect(x2).toBeGreaterThan(x + 20);
    await page.mouse.up();
    await page.waitForFunction(() => document.getElementById('view')!.dataset.dragged === '-1');
    await page.close();
  });

  it('paused, a dragged disc is put where the pointer goes and the arrow keys move it; time does not run', async () => {
    const { page, problems } = await open();
    await page.selectOption('#scene-picker', 'preset:slope.json');
    await page.waitForFunction(() => document.querySelector('[data-stat="statDiscs"]')!.textContent === '2');
    const onScreen = () => page.evaluate(() => (window as unknown as { dem2d: { discOnScreen(i: number): [number, number] } }).dem2d.discOnScreen(0));
    const stepNow = () => page.$eval('#view', (e) => Number((e as HTMLElement).dataset.step));
    const box = (await page.locator('#view').boundingBox())!;
    const [x, y] = await onScreen();
    const step = await stepNow();
    await page.mouse.move(box.x + x, box.y + y);
    await page.mouse.down();
    await page.mouse.move(box.x + x + 40, box.y + y - 60, { steps: 4 });
    await page.waitForFunction(([x0, y0]) => {
      const p = (window as unknown as { dem2d: { discOnScreen(i: number): [number, number] } }).dem2d.discOnScreen(0);
      return Math.abs(p[0] - x0) < 3 && Math.abs(p[1] - y0) < 3;
    }, [x + 40, y - 60]);
    await page.mouse.up();
    expect(await stepNow()).toBe(step); // placed, not run
    const [, yPlaced] = await onScreen();
    await page.focus('#view');
    for (let k = 0; k < 4; k++) await page.keyboard.press('ArrowUp');
    await page.waitForFunction((y0) => (window as unknown as { dem2d: { discOnScreen(i: number): [number, number] } }).dem2d.discOnScreen(0)[1] < y0 - 2, yPlaced);
    await page.keyboard.press('Shift+ArrowRight');
    await page.waitForFunction((x0) => (window as unknown as { dem2d: { discOnScreen(i: number): [number, number] } }).dem2d.discOnScreen(0)[0] > x0 + 5, x + 40);
    expect(await stepNow()).toBe(step);
    expect(problems).toEqual([]);
    await page.close();
  });

  it('two fingers pinch the view: spread apart they zoom in about their midpoint, and Fit undoes it', async () => {
    const { page, problems } = await open();
    await page.selectOption('#scene-picker', 'preset:slope.json');
    await page.waitForFunction(() => document.querySelector('[data-stat="statDiscs"]')!.textContent === '2');
    const gap = () => page.evaluate(() => {
      const h = (window as unknown as { dem2d: { discOnScreen(i: number): [number, number] } }).dem2d;
      const [a, b] = [h.discOnScreen(0), h.discOnScreen(1)];
      return Math.hypot(a[0] - b[0], a[1] - b[1]);
    });
    const before = await gap();
    const disc = () => page.evaluate(() => (window as unknown as { dem2d: { discOnScreen(i: number): [number, number] } }).dem2d.discOnScreen(0));
    const [x0, y0] = await disc();
    // Touches as the browser sends them (synthetic pointer events of type touch), in an empty corner of the view.
    await page.evaluate(() => {
      const view = document.getElementById('view')!;
      const r = view.getBoundingClientRect();
      const at = (type: string, id: number, x: number, y: number) => view.dispatchEvent(new PointerEvent(type, { pointerId: id, pointerType: 'touch', isPrimary: id === 11, clientX: r.left + x, clientY: r.top + y, bubbles: true, cancelable: true }));
      at('pointerdown', 11, 20, 20);
      at('pointerdown', 12, 60, 20);
      for (let k = 1; k <= 5; k++) { at('pointermove', 11, 20 - 4 * k, 20); at('pointermove', 12, 60 + 4 * k, 20); }
      at('pointerup', 11, 0, 20);
      at('pointerup', 12, 80, 20);
    });
    // The fingers went from 40 px apart to 80: the view zooms by 2.
    const after = await gap();
    expect(after / before).toBeGreaterThan(1.9);
    expect(after / before).toBeLessThan(2.1);
    // About the fingers' midpoint (40, 20): a disc's offset from it doubles.
    const [x1, y1] = await disc();
    expect(Math.hypot(x1 - 40 - 2 * (x0 - 40), y1 - 20 - 2 * (y0 - 20))).toBeLessThan(0.05 * Math.hypot(x0 - 40, y0 - 20));
    await page.click('#fit');
    expect(Math.abs((await gap()) / before - 1)).toBeLessThan(0.01);
    expect(problems).toEqual([]);
    await page.close();
  });

  it('replays the last seconds at the pace they were shown, the run paused meanwhile, then shows the live state again', async () => {
    const { page, problems } = await open();
    await page.selectOption('#scene-picker', 'preset:pile.json');
    await page.waitForFunction(() => document.querySelector('[data-stat="statDiscs"]')!.textContent !== '');
    await page.click('#play');
    await page.waitForTimeout(2500);
    await page.click('#replay');
    const hook = () => page.evaluate(() => (window as unknown as { dem2d: { replay(): { shown: number; frames: number; time: number } | null } }).dem2d.replay());
    const first = await hook();
    expect(first).not.toBeNull();
    expect(first!.frames).toBeGreaterThan(10); // 2.5 s of frames, from the first one on
    expect(await page.isVisible('#replay-banner')).toBe(true);
    expect(await page.getAttribute('#play', 'aria-pressed')).toBe('false');
    const step = await page.$eval('#view', (e) => Number((e as HTMLElement).dataset.step));
    await page.waitForTimeout(1000);
    const later = await hook();
    expect(later!.shown).toBeGreaterThan(first!.shown);
    expect(later!.time).toBeGreaterThan(first!.time);
    // 2.5 s of frames replayed in about 2.5 s, then live again; time did not run
    await page.waitForFunction(() => (window as unknown as { dem2d: { replay(): unknown } }).dem2d.replay() === null, undefined, { timeout: 10_000 });
    expect(await page.isVisible('#replay-banner')).toBe(false);
    expect(await page.$eval('#view', (e) => Number((e as HTMLElement).dataset.step))).toBe(step);
    expect(problems).toEqual([]);
    await page.close();
  });

  it('a staged run lists its stages with what ends each, marks the one running, and Next stage ends it', async () => {
    const { page, problems } = await open();
    const text = readFileSync(new URL('../crosscheck/scenes/staged-box.json', import.meta.url));
    await page.setInputFiles('#open-file', { name: 'staged-box.json', mimeType: 'application/json', buffer: text });
    await page.waitForSelector('#stages-panel:not([hidden])');
    const items = await page.$$eval('#stages-list li', (li) => li.map((l) => ({ text: l.textContent ?? '', current: l.getAttribute('aria-current') })));
    expect(items.map((i) => i.text.split(' ')[0])).toEqual(['settle', 'bond', 'load', 'unload']);
    expect(items[0].text).toContain('unbalanced ratio below 0.01');
    expect(items[2].text).toContain('force on wall lid above 40 N');
    expect(items[0].current).toBe('step');
    await page.click('#next-stage');
    // settle ended by hand: bond is next; it takes no step, so a step starts it and runs on into the load
    await page.waitForFunction(() => document.querySelector('#stages-list li[aria-current]')?.textContent?.startsWith('bond') ?? false);
    await page.click('#step');
    await page.waitForFunction(() => document.querySelector('#stages-list li[aria-current]')?.textContent?.startsWith('load') ?? false);
    expect(await page.$$eval('#stages-list li.done', (li) => li.length)).toBe(2);
    expect(problems).toEqual([]);
    await page.close();
  });

  it('shows the speed-against-error plots (npm run bench:accuracy) in its speed-against-error panel', async () => {
    const { page, problems } = await open();
    await page.click('#timestep-help summary');
    // six of the study's plots (index.html): the impacts, rolling, the column, the heap and the biaxial test
    await page.waitForFunction(() => {
      const imgs = [...document.querySelectorAll<HTMLImageElement>('#timestep-help img')];
      return imgs.length === 6 && imgs.every((img) => img.complete && img.naturalWidth > 0);
    });
    expect(problems).toEqual([]);
    await page.close();
  });

  it('the sandbox: a click places a disc, a drag draws a wall, and the run goes on', async () => {
    const { page, problems } = await open();
    await page.selectOption('#scene-picker', 'preset:sandbox.json');
    await page.waitForFunction(() => document.querySelector('[data-stat="statDiscs"]')!.textContent === '3');
    const box = (await page.locator('#view').boundingBox())!;
    await page.selectOption('#tool', 'disc');
    await page.mouse.click(box.x + box.width / 2, box.y + box.height / 3);
    await page.waitForFunction(() => document.querySelector('[data-stat="statDiscs"]')!.textContent === '4');
    await page.mouse.click(box.x + box.width / 3, box.y + box.height / 3);
    await page.waitForFunction(() => document.querySelector('[data-stat="statDiscs"]')!.textContent === '5');
    await page.selectOption('#tool', 'wall');
    await page.mouse.move(box.x + box.width * 0.3, box.y + box.height * 0.5);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width * 0.6, box.y + box.height * 0.6, { steps: 4 });
    await page.mouse.up();
    await page.waitForFunction(() => !document.getElementById('plot-walls')!.hidden && document.getElementById('view')!.dataset.walls === '4');
    // the clock goes on across the edits (the step count never goes back)
    const before = await stepOf(page);
    await page.click('#play');
    await waitForStep(page, before + 50);
    expect(problems).toEqual([]);
    await page.close();
  });

  it("the pavement: the tyre's loads drawn, the depth profiles plotted beside the half-plane, the teacher's notes shown", async () => {
    const { page, problems } = await open();
    // the pile (the default) has no profiles and shows the pile's notes
    expect(await page.isHidden('#profiles-figure')).toBe(true);
    expect(await page.textContent('#teacher-text')).toMatch(/pile/i);
    await page.selectOption('#scene-picker', 'preset:pavement.json');
    await page.waitForFunction(() => (document.querySelector('[data-stat="statDiscs"]') as HTMLElement).dataset.value === '1875');
    await page.waitForFunction(() => !document.getElementById('profiles-figure')!.hidden);
    // two profiles, each with its circles and its reference: four series in the legend
    const labels = await page.$$eval('#plot-profiles .u-legend .u-series th', (ths) => ths.map((t) => t.textContent ?? ''));
    expect(labels.filter((l) => /under the tyres|between the tyres/.test(l))).toHaveLength(4);
    expect(labels.some((l) => /elastic half-plane/.test(l))).toBe(true);
    expect(await page.textContent('#teacher-text')).toMatch(/twin tyre/);
    // the asphalt's stiffness (4.4e9 N/m) sits inside its slider, which spans two decades either side of the
    // scene's stiffnesses, not at the end of a fixed one
    const kn = await page.$eval('#p-kn', (e) => [Number((e as HTMLInputElement).min), Number((e as HTMLInputElement).value), Number((e as HTMLInputElement).max)]);
    expect(await page.textContent('#o-kn')).toBe('4.40e9 N/m');
    expect(kn[1]).toBeCloseTo(Math.log10(4.4e9), 1);
    expect(kn[0]).toBeLessThan(kn[1] - 1.5);
    expect(kn[2]).toBeGreaterThan(kn[1] + 1.5);
    expect(await page.evaluate(() => document.getElementById('teacher-notes')!.hidden)).toBe(false);
    await page.click('#play');
    await waitForStep(page, 20);
    // the asphalt's parallel bonds can carry tension: the legend keys both
    expect(await chainKeys(page)).toEqual(['compression', 'tension']);
    expect(problems).toEqual([]);
    await page.close();
  });

  it('threads: the page is cross-origin isolated, and the worker on 1, 2 and 4 threads gives Node\'s serial state hash', async () => {
    const { page, problems } = await open();
    expect(await page.evaluate(() => crossOriginIsolated)).toBe(true);
    expect(await page.evaluate(() => document.getElementById('threads-note')!.hidden)).toBe(true);
    const text = readFileSync(new URL('../../public/scenes/silo.json', import.meta.url), 'utf8');
    const steps = 150;
    const runs = [];
    for (const threads of [1, 2, 4]) {
      const { team, hash: h } = await page.evaluate(hashInWorker, { url: workerUrl(), sceneText: text, steps, threads });
      runs.push({ threads: team!.count, failure: team!.failure, hash: h.hash, step: h.step });
    }
    const sim = new Simulation(parseSceneText(text));
    for (let k = 0; k < steps; k++) sim.step();
    const hash = stateHash(sim);
    expect(runs).toEqual([1, 2, 4].map((threads) => ({ threads, failure: null, hash, step: steps })));
    expect(problems).toEqual([]);
    await page.close();
  });

  it('determinism: the pile after 2,000 steps in Chromium\'s worker has the state hash of the same run in Node', async () => {
    const { page, problems } = await open();
    const text = readFileSync(new URL('../../public/scenes/pile.json', import.meta.url), 'utf8');
    // The built worker, driven with the protocol's own messages: load, step exactly 2,000 steps, ask for the hash.
    const { hash: browserRun } = await page.evaluate(hashInWorker, { url: workerUrl(), sceneText: text, steps: 2000, threads: null });
    const sim = new Simulation(parseSceneText(text));
    for (let k = 0; k < 2000; k++) sim.step();
    expect(browserRun).toEqual({ type: 'hash', step: 2000, hash: stateHash(sim) });
    expect(problems).toEqual([]);
    await page.close();
  });
});
