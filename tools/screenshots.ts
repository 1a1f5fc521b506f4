/**
 * The page as a user sees it: builds the page, serves it on 127.0.0.1, opens each preset in Debian's headless
 * Chromium at the given window sizes, plays it a few seconds and saves a PNG per preset and size, then a contact
 * sheet (docs/screenshots/README.md lists them). Run by hand after a change to the page:
 *
 *   npx tsx tools/screenshots.ts [--out DIR] [--sizes 1366x768,1920x1080] [--presets pile,brazilian] [--seconds 3]
 *                                [--language hu] [--projector]
 *
 * The default writes docs/screenshots/ (1366x768, JPEG at quality 72, under 3 MB for all presets) and its README,
 * so a reader of the repository sees the page without running it; --png writes PNGs (to look at them closely).
 */
import { mkdirSync, statSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { buildAndServe, launch } from './serve.ts';
import { PRESETS } from '../src/app/scenes.ts';

const root = new URL('..', import.meta.url).pathname;

function option(name: string, fallback: string): string {
  const k = process.argv.indexOf(`--${name}`);
  return k > 0 && process.argv[k + 1] !== undefined ? process.argv[k + 1] : fallback;
}
const flag = (name: string) => process.argv.includes(`--${name}`);

const out = option('out', join(root, 'docs', 'screenshots'));
const sizes = option('sizes', '1366x768').split(',').map((s) => s.split('x').map(Number) as [number, number]);
const wanted = option('presets', '').split(',').filter(Boolean);
const seconds = Number(option('seconds', '3'));
const language = option('language', 'en');
const presets = PRESETS.filter((p) => wanted.length === 0 || wanted.includes(p.file.replace(/\.json$/, '')));

mkdirSync(out, { recursive: true });
const site = await buildAndServe();
const { browser, close } = await launch();
const made: string[] = [];
try {
  for (const [width, height] of sizes) {
    const page = await browser.newPage({ viewport: { width, height } });
    page.on('pageerror', (e) => console.error(`pageerror: ${e.message}`));
    await page.addInitScript((lang) => localStorage.setItem('dem2d.language', lang), language);
    await page.goto(site.url);
    await page.waitForFunction(() => Number(document.getElementById('view')?.dataset.step ?? -1) >= 0);
    if (flag('projector')) await page.check('#projector');
    for (const p of presets) {
      await page.selectOption('#scene-picker', `preset:${p.file}`);
      await page.waitForFunction((src) => (document.getElementById('scene-picker') as HTMLSelectElement).value === src
        && Number(document.getElementById('view')?.dataset.step ?? -1) === 0, `preset:${p.file}`, { timeout: 60_000 });
      await page.click('#play');
      await page.waitForTimeout(seconds * 1000);
      const png = flag('png') || out !== join(root, 'docs', 'screenshots');
      const name = `${p.file.replace(/\.json$/, '')}-${width}x${height}${language === 'en' ? '' : `-${language}`}${flag('projector') ? '-projector' : ''}.${png ? 'png' : 'jpg'}`;
      await page.screenshot({ path: join(out, name), ...(png ? {} : { type: 'jpeg' as const, quality: 72 }) });
      made.push(name);
      console.log(name);
      if (await page.getAttribute('#play', 'aria-pressed') === 'true') await page.click('#play');
    }
    await page.close();
  }
} finally {
  await close();
  await site.close();
}
const bytes = made.reduce((sum, m) => sum + statSync(join(out, m)).size, 0);
console.log(`${made.length} pictures, ${(bytes / 1e6).toFixed(2)} MB`);
if (!wanted.length && out === join(root, 'docs', 'screenshots')) {
  writeFileSync(join(out, 'README.md'), `# The page, preset by preset\n\nMade by \`npx tsx tools/screenshots.ts\` (headless Chromium at 1366x768, ${seconds} s of play each at the scene's own speed; ${(bytes / 1e6).toFixed(1)} MB).\n\n${made.map((m) => `## ${m.replace(/-\d+x\d+.*$/, '')}\n\n![${m}](${m})\n`).join('\n')}`);
}
