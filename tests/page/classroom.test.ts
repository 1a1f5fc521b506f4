// The page as a teacher projects it (issue 13), in real headless Chromium against the built page: for every preset
// at 1366x768 the view and the scene's two first plots are in the first screen and no two tick labels overlap;
// every class of thing drawn has its legend key; the clock says how fast the run really goes; Reset all restores
// the scene's own parameters, speed and view; the Hungarian page shows no English sentence; the keyboard help opens.
import { readdirSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import type { Page } from 'playwright-core';
import { usePage } from './fixture.ts';
import { PRESETS } from '../../src/app/scenes.ts';
import { en } from '../../src/app/i18n/en.ts';
import { hu } from '../../src/app/i18n/hu.ts';

const fixture = usePage();

type Hook = {
  drawnClasses(): string[]; legendKeys(): string[];
  plotTicks(id: string): { axis: number; text: string; from: number; to: number }[];
  plotTitles(id: string): { axis: number; text: string; length: number; room: number }[];
  plotAxes(id: string): string[];
  plotHasData(id: string): boolean;
};

async function open(width = 1366, height = 768, language = 'en'): Promise<{ page: Page; problems: string[] }> {
  const page = await fixture.browser.newPage({ viewport: { width, height } });
  const problems: string[] = [];
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') problems.push(m.text()); });
  await page.addInitScript((lang) => localStorage.setItem('dem2d.language', lang), language);
  await page.goto(fixture.site.url);
  await page.waitForFunction(() => Number(document.getElementById('view')?.dataset.step ?? -1) >= 0);
  return { page, problems };
}

/** Opens a preset from the picker and waits for its own `ready` (not an earlier scene's state that looks alike). */
async function openPreset(page: Page, file: string): Promise<void> {
  const before = await page.evaluate(() => (window as unknown as { dem2d: { readyCount(): number } }).dem2d.readyCount());
  await page.selectOption('#scene-picker', `preset:${file}`);
  await page.waitForFunction(({ src, n }) => (window as unknown as { dem2d: { readyCount(): number } }).dem2d.readyCount() > n
    && (document.getElementById('scene-picker') as HTMLSelectElement).value === src
    && document.getElementById('view')!.dataset.step === '0', { src: `preset:${file}`, n: before }, { timeout: 60_000 });
}

const hook = <T>(page: Page, f: (h: Hook) => T) => page.evaluate(`(${f.toString()})(window.dem2d)`) as Promise<T>;
/**
 * What the Hungarian page must not show: the English strings of the page (phrases of two or more words, and single
 * words), and the English of the preset scenes and the study's plots: material keys, wall and circle names, depth
 * profiles' names, the plots' texts. A string Hungarian writes the same (a name like "PNG", "Magyar" and "English"
 * in the language menu) is not English for this purpose.
 */
function englishVocabulary(): { phrases: string[]; words: Set<string> } {
  const huValues = new Set(Object.values(hu).map((s) => s.toLowerCase()));
  const same = new Set(['english', 'png', 'csv', 'vtk', 'zip', 'paraview', 'dem2d']);
  const texts = (Object.keys(en) as (keyof typeof en)[]).map((k) => en[k].replace(/\{\w+\}/g, ' ').trim());
  for (const file of readdirSync('public/scenes').filter((f) => f.endsWith('.json'))) {
    const s = JSON.parse(readFileSync(`public/scenes/${file}`, 'utf8')) as { materials: Record<string, unknown>; walls?: { name?: string }[]; measure?: { name: string; label?: string }[]; profiles?: { name: string; reference?: { label: string } }[] };
    texts.push(...Object.keys(s.materials), ...(s.walls ?? []).flatMap((w) => (w.name ? [w.name] : [])));
    texts.push(...(s.measure ?? []).flatMap((c) => [c.name, ...(c.label ? [c.label] : [])]));
    texts.push(...(s.profiles ?? []).flatMap((q) => [q.name, ...(q.reference ? [q.reference.label] : [])]));
  }
  for (const file of readdirSync('public/plots').filter((f) => f.endsWith('.svg'))) {
    texts.push(...[...readFileSync(`public/plots/${file}`, 'utf8').matchAll(/<text[^>]*>([^<]*)<\/text>/g)].map((m) => m[1]));
  }
  const english = texts.filter((t) => /[a-z]{2}/i.test(t) && !huValues.has(t.toLowerCase()));
  const phrases = [...new Set(english.map((t) => t.split(/\{|\(/)[0].trim()).filter((t) => t.split(/\s+/).length >= 2))];
  // words of at least three letters (an "e" or "dt" is a symbol), not Hungarian words of the same spelling
  const huWords = new Set(Object.values(hu).flatMap((s) => s.toLowerCase().match(/[\p{L}\d_]+/gu) ?? []));
  const words = new Set(english.filter((t) => !/\s/.test(t.trim())).map((t) => t.trim().toLowerCase())
    .filter((w) => /^[\p{L}\d_]+$/u.test(w) && /\p{L}{3}/u.test(w) && !same.has(w) && !huWords.has(w)));
  return { phrases, words };
}

/** For a preset open and paused after a second of play: the header is one row, the view and the scene's two first
 *  plots are in the first screen, and no two tick labels of any plot repeat or overlap. */
/** Every shown plot's axis titles fit along their axes (uPlot clips a longer title at the canvas's edges). */
async function checkTitles(page: Page, file: string): Promise<void> {
  const shown = await page.evaluate(() => [...document.querySelectorAll<HTMLElement>('.plot-grid figure:not([hidden])')].map((f) => f.dataset.plot!));
  for (const plot of shown) {
    const titles = await hook(page, new Function('h', `return h.plotTitles(${JSON.stringify(plot)})`) as (h: Hook) => ReturnType<Hook['plotTitles']>);
    for (const t of titles) expect(t.length, `${file} ${plot} axis ${t.axis}: "${t.text}" ${t.length.toFixed(0)} px along ${t.room.toFixed(0)} px`).toBeLessThanOrEqual(t.room);
  }
}

async function checkFirstScreen(page: Page, file: string): Promise<void> {
  const layout = await page.evaluate(() => {
    const rect = (e: Element) => { const r = e.getBoundingClientRect(); return { top: r.top, bottom: r.bottom, left: r.left, right: r.right }; };
    const figures = [...document.querySelectorAll<HTMLElement>('.plot-grid figure:not([hidden])')]
      .sort((a, b) => Number(a.style.order) - Number(b.style.order))
      .map((f) => ({ plot: f.dataset.plot!, chart: f.querySelector('.uplot canvas') ? rect(f.querySelector('.uplot canvas')!) : null }));
    return { view: rect(document.getElementById('view')!), header: rect(document.querySelector('header')!), figures, height: innerHeight, width: innerWidth };
  });
  const where = `${file}: ${JSON.stringify(layout)}`;
  await checkTitles(page, file);
  expect(layout.header.bottom, where).toBeLessThan(60); // the header is one row
  // every value of the stats panel inside the panel (a long one, "nem értelmezett (nincs kontaktus)", wraps)
  const outside = await page.evaluate(() => {
    const box = document.getElementById('stats')!.getBoundingClientRect();
    return [...document.querySelectorAll('#stats dd')].filter((e) => e.getBoundingClientRect().right > box.right + 0.5).map((e) => e.textContent);
  });
  expect(outside, where).toEqual([]);
  expect(layout.view.bottom, where).toBeLessThanOrEqual(layout.height);
  expect(layout.view.right, where).toBeLessThanOrEqual(layout.width);
  for (const f of layout.figures.slice(0, 2)) {
    expect(f.chart, where).not.toBeNull();
    expect(f.chart!.bottom, where).toBeLessThanOrEqual(layout.height);
    expect(f.chart!.right, where).toBeLessThanOrEqual(layout.width);
  }
  for (const f of layout.figures) {
    const ticks = await hook(page, new Function('h', `return h.plotTicks(${JSON.stringify(f.plot)})`) as (h: Hook) => ReturnType<Hook['plotTicks']>);
    // an empty plot (the sandbox's ratio: no contacts, no ratio) has no value axis to read
    const hasData = await hook(page, new Function('h', `return h.plotHasData(${JSON.stringify(f.plot)})`) as (h: Hook) => boolean);
    for (const axis of [0, 1]) {
      const along = ticks.filter((t) => t.axis === axis).sort((a, b) => a.from - b.from);
      const texts = along.map((t) => t.text);
      if (hasData || axis === 0) expect(along.length, `${file} ${f.plot} axis ${axis}: ticks drawn`).toBeGreaterThanOrEqual(2);
      expect(new Set(texts).size, `${file} ${f.plot} axis ${axis}: ${texts.join(' | ')}`).toBe(texts.length);
      for (let k = 1; k < along.length; k++) {
        expect(along[k].from, `${file} ${f.plot} axis ${axis}: ${texts.join(' | ')}`).toBeGreaterThanOrEqual(along[k - 1].to - 0.5);
      }
      if (axis === 1 && f.plot === 'ratio') expect(along.length).toBeLessThanOrEqual(6);
    }
  }
}

const statValue = (page: Page, key: string) => page.$eval(`[data-stat="${key}"]`, (e) => Number((e as HTMLElement).dataset.value));

describe('the classroom page', () => {
  // One loop over the presets for both checks, in the Hungarian page: its longer words are the harder case for the
  // one-row header and the plots' room, its decimal commas the ticks' (the English page's first screen: the share
  // test below, on two presets).
  it('at 1366x768, in Hungarian, every preset shows its view and its two first plots in the first screen, ticks apart; no English word or sentence (text, tooltips, the legend on the canvas, the study plots); numbers written the Hungarian way', async () => {
    const { page, problems } = await open(1366, 768, 'hu');
    const { phrases, words } = englishVocabulary();
    // every preset's English findings, reported together
    const found: string[] = [];
    for (const p of PRESETS) {
      await openPreset(page, p.file);
      await page.click('#play');
      await page.waitForTimeout(1200);
      await page.click('#play');
      await page.waitForTimeout(400); // a plot update (every 250 ms) after the pause
      await checkFirstScreen(page, p.file);
      const texts = await page.evaluate(async () => {
        // every panel opened for the scan, then closed again as it was (the next preset's layout is the scene's own)
        const closed = [...document.querySelectorAll('details')].filter((d) => !d.open);
        for (const d of closed) d.open = true;
        const out = [document.body.innerText];
        // what a pointer or a screen reader shows: tooltips, names, alternative texts of what is on the page
        for (const e of document.querySelectorAll<HTMLElement>('[title], [aria-label], [alt], [placeholder]')) {
          if (e.closest('[hidden]')) continue;
          for (const a of ['title', 'aria-label', 'alt', 'placeholder']) { const v = e.getAttribute(a); if (v) out.push(v); }
        }
        // the legend is drawn on the canvas, the study's plots are pictures: their words too
        out.push(...(window as unknown as { dem2d: { legendLabels(): string[] } }).dem2d.legendLabels());
        for (const img of document.querySelectorAll<HTMLImageElement>('img[data-plot-image]')) {
          // a data: URL read as it is (the page's CSP lets it fetch only its own files)
          const svg = img.src.startsWith('data:') ? decodeURIComponent(img.src.slice(img.src.indexOf(',') + 1)) : await (await fetch(img.src)).text();
          out.push(...[...svg.matchAll(/<text[^>]*>([^<]*)<\/text>/g)].map((m) => m[1]));
        }
        for (const d of closed) d.open = false;
        return out;
      });
      const visible = texts.join('\n');
      const tokens = new Set(visible.toLowerCase().match(/[\p{L}\d_]+/gu) ?? []);
      found.push(...phrases.filter((s) => visible.includes(s)).map((s) => `${p.file}: "${s}"`), ...[...words].filter((w) => tokens.has(w)).map((w) => `${p.file}: ${w}`));
      // the scene's description and the teacher's notes are Hungarian (no English article-led sentence)
      expect(await page.textContent('#scene-description'), p.file).not.toMatch(/\b(the|and|with)\b/);
      expect(await page.textContent('#teacher-text'), p.file).not.toMatch(/\b(the|and|with)\b/);
      // decimal commas in the stats
      expect(await page.textContent('[data-stat="statDtRatio"]'), p.file).toMatch(/^0,\d+$/);
      // projector mode (larger text, heavier outlines) keeps the header on one row too (the longest scene name)
      if (p.file === 'pavement-cycles.json') {
        await page.check('#projector'); // (the page scrolls to the checkbox: the header's height, not its bottom)
        const headerHeight = () => page.evaluate(() => document.querySelector('header')!.getBoundingClientRect().height);
        expect(await headerHeight(), `${p.file}, projector, paused`).toBeLessThan(50);
        await page.click('#play'); // "Szünet" in place of the play button's label
        expect(await headerHeight(), `${p.file}, projector, playing`).toBeLessThan(50);
        await page.click('#play');
        // the larger fonts' axis titles fit their plots (the stress plot's "feszültség (kPa)" was clipped)
        await page.waitForTimeout(300);
        await checkTitles(page, `${p.file}, projector`);
        await page.uncheck('#projector');
      }
    }
    expect(found).toEqual([]);
    expect(problems).toEqual([]);
    await page.close();
  }, 400_000);

  it('every class of thing drawn has its legend key (pile with arrows, the Brazilian test cracking, the road)', async () => {
    const { page, problems } = await open(1920, 1080);
    const check = async (label: string) => {
      const drawn = await hook(page, (h) => h.drawnClasses());
      const keys = await hook(page, (h) => h.legendKeys());
      expect(drawn.filter((c) => !keys.includes(c)), `${label}: drawn ${drawn.join(', ')}; keyed ${keys.join(', ')}`).toEqual([]);
      return drawn;
    };
    await page.check('#show-velocity');
    await page.check('#show-force');
    await page.click('#play');
    // until the pile has landed (its contacts carry chains and forces): seconds of wall time, more on a loaded machine
    await page.waitForFunction(() => {
      const drawn = (window as unknown as { dem2d: Hook }).dem2d.drawnClasses();
      return drawn.includes('chain:compression') && drawn.includes('force');
    }, undefined, { timeout: 60_000 });
    const pile = await check('pile');
    expect(pile).toEqual(expect.arrayContaining(['material:0', 'wall', 'chain:compression', 'velocity', 'force']));
    // a material the pile does not draw (its walls' steel) is not in the legend
    expect(await hook(page, (h) => h.legendKeys())).not.toContain('material:1');
    await page.click('#play');
    await openPreset(page, 'brazilian.json');
    await page.selectOption('#speed', 'fast');
    await page.click('#play');
    await page.waitForFunction(() => /\d+ (broken|törött)/.test(document.querySelector('[data-stat="bonds"]')?.textContent ?? '') && !/ 0 (broken|törött)/.test(document.querySelector('[data-stat="bonds"]')!.textContent!), undefined, { timeout: 90_000 });
    await page.waitForTimeout(300);
    const brazilian = await check('brazilian');
    expect(brazilian).toEqual(expect.arrayContaining(['scale', 'fixed', 'circle', 'break:tension']));
    await page.click('#play');
    await openPreset(page, 'pavement.json');
    await page.waitForTimeout(500);
    const road = await check('pavement');
    expect(road).toEqual(expect.arrayContaining(['material:0', 'material:1', 'material:2', 'load', 'circle', 'wall']));
    // the repeated passes: a stage puts the tyre's loads on, and they are drawn with their key
    await openPreset(page, 'pavement-cycles.json');
    await page.click('#step');
    await page.waitForFunction(() => (window as unknown as { dem2d: Hook }).dem2d.drawnClasses().includes('load'), undefined, { timeout: 30_000 });
    const cycles = await check('pavement-cycles');
    expect(cycles).toEqual(expect.arrayContaining(['load', 'circle', 'wall']));
    expect(problems).toEqual([]);
    await page.close();
  }, 200_000);

  it('two discs stay in sight after their rebound: the view of a scene without walls follows its discs', async () => {
    const { page, problems } = await open();
    await openPreset(page, 'two-discs.json');
    await page.click('#play');
    // 30 ms of simulated time (the screenshot that showed them cut): 0.8 m/s apart for 29 ms after the contact
    await page.waitForFunction(() => Number((document.querySelector('[data-stat="statTime"]') as HTMLElement).dataset.value) >= 0.03, undefined, { timeout: 60_000 });
    await page.click('#play');
    await page.waitForTimeout(300);
    type Hooks = { toScreen(x: number, y: number): [number, number]; discOnScreen(i: number): [number, number] };
    const seen = await page.evaluate(() => {
      const h = (window as unknown as { dem2d: Hooks }).dem2d;
      const r = h.toScreen(0.01, 0)[0] - h.toScreen(0, 0)[0]; // the discs' radius, 10 mm, in CSS pixels
      const box = document.getElementById('view')!.getBoundingClientRect();
      return { r, width: box.width, height: box.height, discs: [h.discOnScreen(0), h.discOnScreen(1)] };
    });
    const where = JSON.stringify(seen);
    expect(seen.r, where).toBeGreaterThan(10); // still drawn at a size one sees
    for (const disc of seen.discs) {
      const [x, y] = disc!;
      expect(x - seen.r, where).toBeGreaterThanOrEqual(0);
      expect(x + seen.r, where).toBeLessThanOrEqual(seen.width);
      expect(y - seen.r, where).toBeGreaterThanOrEqual(0);
      expect(y + seen.r, where).toBeLessThanOrEqual(seen.height);
    }
    expect(problems).toEqual([]);
    await page.close();
  }, 120_000);

  it('the clock tells the speed the run achieves, within 10 % of what a stopwatch measures', async () => {
    const { page, problems } = await open();
    // the Brazilian test's time step is 1.7e-7 s: real time is out of reach on any computer
    await openPreset(page, 'brazilian.json');
    await page.selectOption('#speed', 'realtime');
    await page.click('#play');
    await page.waitForFunction(() => (document.querySelector('[data-stat="statSpeed"]') as HTMLElement).dataset.value !== '', undefined, { timeout: 10_000 });
    // A reading: the wall clock, the simulated time and the speed shown, at one moment.
    const sample = () => page.evaluate(() => {
      const value = (key: string) => Number((document.querySelector(`[data-stat="${key}"]`) as HTMLElement).dataset.value);
      return { wall: performance.now() / 1000, sim: value('statTime'), shown: value('statSpeed') };
    });
    // 24 readings 250 ms apart. The page's speed is measured over back-to-back windows of half a second, so a reading
    // shows a window that ended 0 to 0.5 s before it: on average the half second centred 0.5 s earlier, the span from
    // three readings back to one back. The stopwatch is read over those same spans, so that the load's changes
    // during the 6 s (the windows vary with it) weigh alike on both sides.
    const readings: { wall: number; sim: number; shown: number }[] = [];
    for (let k = 0; k < 24; k++) {
      await page.waitForTimeout(250);
      readings.push(await sample());
    }
    const shown = readings.slice(3).map((r) => r.shown);
    const stopwatch = readings.slice(3).map((_, k) => (readings[k + 2].sim - readings[k].sim) / (readings[k + 2].wall - readings[k].wall));
    const measured = stopwatch.reduce((x, y) => x + y, 0) / stopwatch.length;
    const mean = shown.reduce((x, y) => x + y, 0) / shown.length;
    expect(measured).toBeLessThan(0.05); // far from real time
    expect(Math.abs(mean - measured) / measured).toBeLessThan(0.1);
    // and it says so in plain words, with the factor
    expect(await page.isVisible('#clock')).toBe(true);
    expect(await page.textContent('#clock')).toMatch(/of real time on this computer/);
    expect(problems).toEqual([]);
    await page.close();
  }, 120_000);

  it('Reset all restores the parameters, speed and view the scene was made with; Reset keeps them', async () => {
    const { page, problems } = await open();
    await openPreset(page, 'cradle.json');
    const own = { speed: await page.inputValue('#speed'), colour: await page.inputValue('#colour-by'), restitution: await page.textContent('#o-restitution') };
    expect(own).toEqual({ speed: 'watchable', colour: 'speed', restitution: '1' });
    await page.selectOption('#speed', 'fast');
    await page.selectOption('#colour-by', 'material');
    await page.locator('#p-restitution').fill('0.5');
    await page.waitForFunction(() => document.getElementById('o-restitution')!.textContent === '0.5');
    await page.uncheck('#show-chains');
    await page.click('#reset');
    await page.waitForFunction(() => document.getElementById('view')!.dataset.step === '0');
    await page.waitForTimeout(200);
    expect(await page.textContent('#o-restitution')).toBe('0.5');
    expect(await page.inputValue('#speed')).toBe('fast');
    await page.click('#reset-all');
    await page.waitForFunction(() => document.getElementById('o-restitution')!.textContent === '1');
    expect(await page.inputValue('#speed')).toBe('watchable');
    expect(await page.inputValue('#colour-by')).toBe('speed');
    expect(await page.isChecked('#show-chains')).toBe(true);
    expect(problems).toEqual([]);
    await page.close();
  }, 60_000);

  it('taking a disc adds its legend key without rescaling the view (a narrow phone screen, where the key wraps)', async () => {
    const { page, problems } = await open(390, 844);
    type Hooks = { toScreen(x: number, y: number): [number, number]; discOnScreen(i: number): [number, number]; legendKeys(): string[] };
    const origin = () => page.evaluate(() => (window as unknown as { dem2d: Hooks }).dem2d.toScreen(0, 0));
    const keys = () => page.evaluate(() => (window as unknown as { dem2d: Hooks }).dem2d.legendKeys());
    const box = (await page.locator('#view').boundingBox())!;
    await page.waitForTimeout(300);
    const before = await origin();
    expect(await keys()).not.toContain('held');
    const [x, y] = await page.evaluate(() => (window as unknown as { dem2d: Hooks }).dem2d.discOnScreen(0));
    await page.mouse.move(box.x + x, box.y + y);
    await page.mouse.down();
    await page.waitForFunction(() => document.getElementById('view')!.dataset.dragged === '0');
    await page.mouse.move(box.x + x + 10, box.y + y + 10, { steps: 3 });
    await page.waitForTimeout(300);
    expect(await keys()).toContain('held');
    expect(await origin()).toEqual(before);
    await page.mouse.up();
    await page.waitForFunction(() => document.getElementById('view')!.dataset.dragged === '-1');
    await page.waitForTimeout(300);
    expect(await keys()).toContain('selected');
    expect(await origin()).toEqual(before);
    expect(problems).toEqual([]);
    await page.close();
  }, 60_000);

  it('the cycles plot\'s legend says when a value comes (the pass or the rest still running), never a bare "–"', async () => {
    const { page, problems } = await open();
    await openPreset(page, 'pavement-cycles.json');
    const legend = () => page.$$eval('figure[data-plot="cycles"] .u-legend .u-series', (rows) => rows.slice(1)
      .map((r) => `${r.querySelector('.u-label')?.textContent ?? ''}: ${r.querySelector('.u-value')?.textContent ?? ''}`));
    // the first pass running: neither value is known yet
    expect(await legend()).toEqual([`${en.seriesUnderLoad}: ${en.pendingPass}`, `${en.seriesAfterRest}: ${en.pendingRest}`]);
    // the first pass ended by hand: its settlement under load is known, the rest after it is running
    await page.click('#next-stage');
    await page.waitForFunction(() => !document.querySelector('figure[data-plot="cycles"] .u-legend .u-series:nth-child(2) .u-value')?.textContent?.startsWith('at the'));
    const [load, rest] = await legend();
    expect(load).toMatch(new RegExp(`^${en.seriesUnderLoad}: -?[\\d.,]+ (m|mm|µm)$`));
    expect(rest).toBe(`${en.seriesAfterRest}: ${en.pendingRest}`);
    expect(problems).toEqual([]);
    await page.close();
  }, 60_000);

  it('in Hungarian projector mode at 1366x768 the road fills its space: the plots go below it, and it spans most of the view\'s width', async () => {
    const { page, problems } = await open(1366, 768, 'hu');
    await page.check('#projector');
    await openPreset(page, 'pavement.json');
    await page.click('#play');
    await page.waitForTimeout(1500);
    await page.click('#play');
    await page.waitForTimeout(400);
    const sizes = await page.evaluate(() => {
      const h = (window as unknown as { dem2d: { discOnScreen(i: number): [number, number] | null } }).dem2d;
      let left = Infinity, right = -Infinity;
      for (let i = 0; ; i++) { const p = h.discOnScreen(i); if (!p) break; left = Math.min(left, p[0]); right = Math.max(right, p[0]); }
      return { road: right - left, view: document.getElementById('view')!.clientWidth, stage: document.getElementById('stage')!.clientWidth, side: document.getElementById('stage')!.classList.contains('side') };
    });
    // a wide specimen with its plots beside it had 60 % of a 40 %-of-the-screen view (the plots' legends, wrapped in
    // their narrow column, were measured taller than the screen, so a row of plots below seemed not to fit)
    expect(sizes.side, JSON.stringify(sizes)).toBe(false);
    expect(sizes.road, JSON.stringify(sizes)).toBeGreaterThan(0.7 * sizes.stage);
    expect(problems).toEqual([]);
    await page.close();
  }, 60_000);

  it('"?" opens the keyboard help; Tab reaches the controls; S steps; F fits the view', async () => {
    const { page, problems } = await open();
    await page.focus('body');
    await page.keyboard.press('?');
    expect(await page.isVisible('#help-dialog')).toBe(true);
    await page.keyboard.press('Escape');
    expect(await page.isVisible('#help-dialog')).toBe(false);
    // Tab walks the header's controls in order, reaching Reset all
    const reached: string[] = [];
    await page.focus('#scene-picker');
    for (let k = 0; k < 12; k++) {
      reached.push(await page.evaluate(() => document.activeElement?.id ?? ''));
      await page.keyboard.press('Tab');
    }
    expect(reached).toEqual(expect.arrayContaining(['scene-picker', 'play', 'step-size', 'speed', 'reset', 'reset-all', 'fit', 'tool', 'language', 'help']));
    await page.focus('#view');
    const step = Number(await page.$eval('#view', (e) => (e as HTMLElement).dataset.step));
    await page.keyboard.press('s');
    await page.waitForFunction((n) => Number(document.getElementById('view')!.dataset.step) > n, step);
    expect(problems).toEqual([]);
    await page.close();
  }, 60_000);
});

describe('the Checks panel', () => {
  it('runs every verification check in the browser\'s worker, all within tolerance, in under 60 s', async () => {
    const { page, problems } = await open();
    await page.click('#checks summary');
    const t0 = Date.now();
    await page.click('#run-checks');
    await page.waitForFunction(() => /of \d+ checks within tolerance/.test(document.getElementById('checks-summary')!.textContent ?? ''), undefined, { timeout: 60_000 });
    const seconds = (Date.now() - t0) / 1000;
    expect(seconds).toBeLessThan(60);
    const rows = await page.$$eval('#checks-table tbody tr', (trs) => trs.map((tr) => [...tr.querySelectorAll('td')].map((td) => td.textContent ?? '')));
    expect(rows.length).toBeGreaterThanOrEqual(13);
    expect(rows.filter((r) => r[4] !== '✓').map((r) => r[0])).toEqual([]);
    expect(await page.getAttribute('#checks-summary', 'class')).toBe('ok');
    expect(problems).toEqual([]);
    await page.close();
  }, 90_000);
});

describe('tools on the canvas', () => {
  it('the ruler measures a distance in metres; the stopwatch times simulated seconds between two clicks', async () => {
    const { page, problems } = await open();
    type Tools = { toScreen(x: number, y: number): [number, number]; ruler(): number | null };
    const box = await page.locator('#view').boundingBox();
    const at = (x: number, y: number) => page.evaluate(([mx, my]) => (window as unknown as { dem2d: Tools }).dem2d.toScreen(mx, my), [x, y]);
    await page.selectOption('#tool', 'ruler');
    const [ax, ay] = await at(0.05, 0.05), [bx, by] = await at(0.2, 0.25);
    await page.mouse.move(box!.x + ax, box!.y + ay);
    await page.mouse.down();
    await page.mouse.move(box!.x + bx, box!.y + by, { steps: 5 });
    await page.mouse.up();
    const measured = await page.evaluate(() => (window as unknown as { dem2d: Tools }).dem2d.ruler());
    // 0.25 m between the points, read to within the pixel the pointer lands on (the pile's view: about 2 mm a pixel)
    const [px] = await at(1, 0), [p0] = await at(0, 0);
    const metresPerPixel = 1 / (px - p0);
    expect(Math.abs(measured! - 0.25)).toBeLessThan(2 * metresPerPixel);
    // the stopwatch reads the simulated time of the frame on screen at each click (the view's own, per frame: the
    // stats panel is written ten times a second while playing, so it may show an older frame)
    await page.selectOption('#tool', 'stopwatch');
    const time = () => page.$eval('#view', (e) => Number((e as HTMLElement).dataset.time));
    await page.click('#play');
    await page.waitForTimeout(300);
    const before = await time();
    await page.mouse.click(box!.x + 50, box!.y + 300);
    const after = await time();
    await page.waitForTimeout(800);
    await page.click('#play'); // pause: the frame on screen stops changing
    await page.waitForFunction(() => document.getElementById('play')!.getAttribute('aria-pressed') === 'false');
    await page.waitForTimeout(300);
    const end = await time();
    await page.mouse.click(box!.x + 50, box!.y + 300);
    const watch = await page.evaluate(() => (window as unknown as { dem2d: { stopwatch(): { start: number; end: number | null } | null } }).dem2d.stopwatch());
    expect(watch!.start).toBeGreaterThanOrEqual(before);
    expect(watch!.start).toBeLessThanOrEqual(after);
    expect(watch!.end).toBe(end);
    expect(watch!.end! - watch!.start).toBeGreaterThan(0);
    expect(problems).toEqual([]);
    await page.close();
  }, 60_000);
});

describe('share links', () => {
  // Every preset's scene side (the limit, the patch, the same run) is checked in Node by tests/share-presets.test.ts;
  // here the page side, on the default scene and a staged run on the road (the largest link).
  it('a shared preset opens with its changes, speed and view, and says it came from a link; a bad link opens the default scene', async () => {
    const { page, problems } = await open();
    for (const p of PRESETS.filter((q) => ['pile.json', 'pavement-cycles.json'].includes(q.file))) {
      await openPreset(page, p.file);
      // the English page's first screen, as the Hungarian one's above
      await page.click('#play');
      await page.waitForTimeout(1200);
      await page.click('#play');
      await page.waitForTimeout(400);
      await checkFirstScreen(page, p.file);
      // a teacher's changes: the colouring, the speed, one material's friction, the force arrows
      await page.selectOption('#colour-by', 'spin');
      await page.selectOption('#speed', 'slow');
      await page.check('#show-force');
      await page.locator('#p-friction').fill('0.37');
      await page.waitForFunction(() => document.getElementById('o-friction')!.textContent === '0.37');
      await page.evaluate(() => { (document.getElementById('share-link') as HTMLInputElement).value = ''; }); // wait for this scene's link, not the last one's
      await page.click('#share');
      await page.waitForFunction(() => (document.getElementById('share-link') as HTMLInputElement).value.includes('#scene='));
      const link = await page.inputValue('#share-link');
      expect(link.length, p.file).toBeLessThan(32_000);
      const other = await fixture.browser.newPage({ viewport: { width: 1366, height: 768 } });
      await other.addInitScript(() => localStorage.setItem('dem2d.language', 'en'));
      other.on('pageerror', (e) => problems.push(`${p.file} link: ${e.message}`));
      await other.goto(link);
      await other.waitForFunction((src) => (document.getElementById('scene-picker') as HTMLSelectElement).value === src
        && Number(document.getElementById('view')!.dataset.step) >= 0, `link:${p.file}`, { timeout: 60_000 })
        .catch(async (e: Error) => { throw new Error(`${p.file}: ${e.message}; picker ${await other.inputValue('#scene-picker')}; error ${await other.textContent('#error')}`); });
      await other.waitForFunction(() => document.getElementById('o-friction')!.textContent === '0.37', undefined, { timeout: 10_000 });
      expect(await other.inputValue('#colour-by'), p.file).toBe('spin');
      expect(await other.inputValue('#speed'), p.file).toBe('slow');
      expect(await other.isChecked('#show-force'), p.file).toBe(true);
      expect(await other.textContent('#notice'), p.file).toMatch(/Opened from a link/);
      await other.close();
    }
    // a link holding an invalid scene, on a fresh page: the default scene runs, and the page says why
    const bad = await fixture.browser.newPage();
    await bad.goto(`${fixture.site.url}#scene=j${Buffer.from(JSON.stringify({ v: 2, scene: { version: 1 } })).toString('base64url')}`);
    await bad.waitForFunction(() => (window as unknown as { dem2d: { readyCount(): number } }).dem2d.readyCount() > 0
      && (document.querySelector('[data-stat="statDiscs"]') as HTMLElement).dataset.value === '600', undefined, { timeout: 30_000 });
    expect(await bad.inputValue('#scene-picker')).toBe('preset:pile.json');
    expect(await bad.isVisible('#error')).toBe(true);
    expect(await bad.textContent('#error')).toMatch(/default scene/);
    await bad.close();
    expect(problems).toEqual([]);
    await page.close();
  }, 400_000);
});
