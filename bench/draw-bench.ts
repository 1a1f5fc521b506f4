/**
 * `npx tsx bench/draw-bench.ts`: the view's draw alone in headless Chromium, by part: CPU milliseconds of the
 * renderer's main thread per frame (from /proc: a loaded machine's other work does not count) for src/app/view.ts
 * drawing one frame of a preset (its state after some steps in Node) into a
 * canvas the size the page gives it, the canvas's rasterising included (each frame ends with a one-pixel
 * getImageData, which makes Chromium's software canvas draw what it recorded, as the page's commit does). Parts:
 * everything (discs, chains, walls, circles, loads and the legend), without force chains, and the discs alone. With
 * `--against FILE` (another view.ts, e.g. `git show main:src/app/view.ts > /tmp/view-main.ts`) both are timed in one
 * page, alternating frame by frame, so a change to the drawing is compared under the same load.
 * Options: --preset pavement  --steps 300  --size 1540x720  --frames 120  --rounds 3  --against FILE
 */
import { readdirSync, readFileSync, writeFileSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { build } from 'esbuild';
import { option } from './options.ts';
import { parseSceneText } from '../src/scenes/load.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { fillFrame, frameCapacity, DISC_STRIDE, WALL_STRIDE } from '../src/engine/frame.ts';
import { launch } from '../tools/serve.ts';

const preset = option('--preset', 'pavement');
const steps = Number(option('--steps', '300'));
const [width, height] = option('--size', '1540x720').split('x').map(Number);
const frames = Number(option('--frames', '100'));
const rounds = Number(option('--rounds', '3'));
const against = option('--against', '');
const profile = process.argv.includes('--profile');
const BLOCK = 10;

const root = new URL('..', import.meta.url).pathname;
const sim = new Simulation(parseSceneText(readFileSync(join(root, 'public', 'scenes', `${preset}.json`), 'utf8')));
for (let k = 0; k < steps; k++) sim.step();
const cap = frameCapacity(sim);
const out = { discs: new Float32Array(cap.discs), contacts: new Float32Array(cap.contacts), walls: new Float32Array(cap.walls) };
const summary = fillFrame(sim, out);
const counts = { discs: sim.discs.count, contacts: summary.contacts, walls: sim.walls.count };
// the view's bounds: the discs' and walls' extent
let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
for (let i = 0; i < counts.discs; i++) {
  const o = DISC_STRIDE * i, r = out.discs[o + 2];
  x0 = Math.min(x0, out.discs[o] - r); x1 = Math.max(x1, out.discs[o] + r); y0 = Math.min(y0, out.discs[o + 1] - r); y1 = Math.max(y1, out.discs[o + 1] + r);
}
for (let k = 0; k < counts.walls; k++) {
  const o = WALL_STRIDE * k;
  for (const [x, y] of [[out.walls[o], out.walls[o + 1]], [out.walls[o + 2], out.walls[o + 3]]]) { x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y); }
}
const circles = (sim.scene.measure ?? []).map((c) => ({ centre: c.centre, radius: c.radius }));
const loads: number[] = [];

// The view module (and the one to compare with) bundled for the page, each exposing drawFrame and drawLegend.
const dir = mkdtempSync(join(tmpdir(), 'dem2d-draw-'));
async function bundle(file: string, name: string): Promise<string> {
  const entry = join(dir, `${name}.ts`);
  writeFileSync(entry, `import * as view from ${JSON.stringify(file)};\nimport { fitTransform } from ${JSON.stringify(join(root, 'src/app/transform.ts'))};\nimport { SCREEN } from ${JSON.stringify(join(root, 'src/app/colors.ts'))};\n(globalThis as any)[${JSON.stringify(name)}] = { view, fitTransform, SCREEN };\n`);
  const result = await build({ entryPoints: [entry], bundle: true, format: 'iife', write: false, absWorkingDir: root, logLevel: 'error' });
  return result.outputFiles[0].text;
}
const sides = [{ name: 'now', file: join(root, 'src/app/view.ts') }, ...(against ? [{ name: 'against', file: against }] : [])];
// a file from elsewhere (git show ... > /tmp/x.ts) imports the view's neighbours from this tree
if (against) writeFileSync(join(dir, 'against-view.ts'), readFileSync(against, 'utf8').replace(/from '\.\.\/\.\.\/worker\//g, `from '${root}worker/`).replace(/from '\.\//g, `from '${root}src/app/`));
const code = await Promise.all(sides.map((s) => bundle(s.name === 'against' ? join(dir, 'against-view.ts') : s.file, s.name)));

/** Whether process `pid` is this process's descendant (this bench's Chromium, not another one on the machine). */
function descendsFromUs(pid: string): boolean {
  for (let p = pid, hops = 0; p !== '0' && p !== '1' && hops < 20; hops++) {
    if (p === String(process.pid)) return true;
    try { p = readFileSync(`/proc/${p}/stat`, 'utf8').split(') ')[1].split(' ')[1]; } catch { return false; }
  }
  return false;
}

/** CPU time (ms, user and system, from /proc) of this bench's renderer processes: their main threads (the page's JS
 *  and its software canvas's rasterising) and all their threads, whatever else the machine runs (a wall clock on a
 *  loaded machine measures the others' work too). */
function rendererCpuMs(): { main: number; all: number } {
  const ticks = (stat: string) => { const f = stat.split(') ')[1].split(' '); return Number(f[11]) + Number(f[12]); };
  let main = 0, all = 0;
  for (const pid of readdirSync('/proc').filter((f) => /^\d+$/.test(f))) {
    try {
      if (!readFileSync(`/proc/${pid}/cmdline`, 'utf8').includes('--type=renderer') || !descendsFromUs(pid)) continue;
      main += ticks(readFileSync(`/proc/${pid}/task/${pid}/stat`, 'utf8'));
      all += ticks(readFileSync(`/proc/${pid}/stat`, 'utf8'));
    } catch { /* the process ended */ }
  }
  return { main: main * 10, all: all * 10 }; // USER_HZ 100
}

const { browser, close } = await launch();
try {
  const page = await browser.newPage({ viewport: { width: width + 20, height: height + 20 } });
  await page.setContent(`<canvas id="c" width="${width}" height="${height}" style="width:${width}px;height:${height}px"></canvas>`);
  // (tsx keeps function names with a helper the page lacks: the evaluated function below calls it)
  await page.addScriptTag({ content: 'globalThis.__name = (f) => f;' });
  for (const c of code) await page.addScriptTag({ content: c });
  const frame = { discs: [...out.discs.subarray(0, DISC_STRIDE * counts.discs)], contacts: [...out.contacts.subarray(0, 7 * counts.contacts)], walls: [...out.walls.subarray(0, WALL_STRIDE * counts.walls)] };
  console.log(`${preset} after ${steps} steps: ${counts.discs} discs, ${counts.contacts} contacts, ${counts.walls} walls; canvas ${width}x${height}, ${frames} frames a part, versions alternating (${sides.map((s) => s.name).join(', ')}); load ${readFileSync('/proc/loadavg', 'utf8').trim()}`);
  // part: force chains, the overlay (measurement circles, loads), the legend
  const parts: [string, boolean, boolean, boolean][] = [['everything', true, true, true], ['no legend', true, true, false], ['no chains', false, true, true], ['discs only', false, false, false]];
  console.log(`round  version  ${parts.map(([p]) => p.padStart(12)).join(' ')}   (CPU ms/frame: the renderer's main thread, rasterising included (all its threads))`);
  // round 0 warms up (the JIT, the canvas), not printed
  for (let round = 0; round <= rounds; round++) {
    const cells = new Map<string, number>();
    for (const [part, chains, extras, legend] of parts) {
      // the versions alternate in blocks of BLOCK frames, so a change in the machine's load falls on both alike
      for (let block = 0; block < Math.ceil(frames / BLOCK); block++) for (const s of sides) {
        const before = rendererCpuMs();
        await page.evaluate(({ frame, counts, bounds, circles, loads, frames, name, summary, chains, extras, legend }) => {
          const canvas = document.getElementById('c') as HTMLCanvasElement;
          const ctx = canvas.getContext('2d')!;
          const buffers = { discs: new Float32Array(frame.discs), contacts: new Float32Array(frame.contacts), walls: new Float32Array(frame.walls) };
          type Side = { view: any; fitTransform: any; SCREEN: any };
          const text = { title: 'material', materials: ['asphalt', 'base', 'subgrade', 'steel'], chains: 'line width ∝ normal force; widest 200 kN', compression: 'compression', tension: 'tension', fixed: 'fixed', held: 'held', selected: 'selected', wall: 'wall', circle: 'measurement circle', clump: 'clump', breakTension: 'broken bond: tension', breakShear: 'broken bond: shear', load: 'load', removal: 'removal', velocity: 'velocity', force: 'force', number: (v: number) => v.toFixed(2) };
          const scales = { colour: summary.maxSpeed, chain: summary.maxNormalForce, velocity: summary.maxSpeed, force: summary.maxForce };
          const side = (globalThis as unknown as Record<string, Side>)[name];
          const options = { colourBy: 'material', chains, velocity: false, force: false, theme: side.SCREEN, dpr: 1 };
          for (let k = 0; k < frames; k++) {
            const t = side.fitTransform(bounds, canvas.width, canvas.height, 0.04, side.view.legendBand(options, 2));
            // a little motion, so no cache of the last frame's picture serves the next
            t.offsetX += (k % 2) * 0.37;
            const drawn = side.view.drawFrame(ctx, t, buffers, counts, options, scales, -1, extras ? { cracks: [], crackCount: 0, circles, loads } : undefined);
            if (legend) side.view.drawLegend(ctx, options, scales, text, drawn);
            ctx.getImageData(0, 0, 1, 1);
          }
        }, { frame, counts, bounds: [x0, y0, x1, y1], circles, loads, frames: BLOCK, name: s.name, summary, chains, extras, legend });
        const after = rendererCpuMs(), blocks = Math.ceil(frames / BLOCK) * BLOCK;
        cells.set(`${s.name}|${part}`, (cells.get(`${s.name}|${part}`) ?? 0) + (after.main - before.main) / blocks);
        cells.set(`${s.name}|${part}|all`, (cells.get(`${s.name}|${part}|all`) ?? 0) + (after.all - before.all) / blocks);
      }
    }
    if (round === 0) continue;
    for (const s of sides) {
      const cell = (part: string) => `${cells.get(`${s.name}|${part}`)!.toFixed(1)} (${cells.get(`${s.name}|${part}|all`)!.toFixed(1)})`.padStart(12);
      console.log(`${String(round).padStart(5)}  ${s.name.padEnd(8)} ${parts.map(([part]) => cell(part)).join(' ')}`);
    }
  }
  console.log(`load: ${readFileSync('/proc/loadavg', 'utf8').trim()}`);
  if (profile) {
    // V8's sampling profile of this version's full draw: self time by function (a canvas call's native work is the
    // caller's, under the call's own name: putImageData, stroke, fill, getImageData)
    const cdp = await page.context().newCDPSession(page);
    await cdp.send('Profiler.enable');
    await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
    await cdp.send('Profiler.start');
    await page.evaluate(({ frame, counts, bounds, circles, frames, summary }) => {
      const canvas = document.getElementById('c') as HTMLCanvasElement;
      const ctx = canvas.getContext('2d')!;
      const buffers = { discs: new Float32Array(frame.discs), contacts: new Float32Array(frame.contacts), walls: new Float32Array(frame.walls) };
      const side = (globalThis as unknown as Record<string, { view: any; fitTransform: any; SCREEN: any }>).now;
      const scales = { colour: summary.maxSpeed, chain: summary.maxNormalForce, velocity: summary.maxSpeed, force: summary.maxForce };
      const options = { colourBy: 'material', chains: true, velocity: false, force: false, theme: side.SCREEN, dpr: 1 };
      for (let k = 0; k < frames; k++) {
        const t = side.fitTransform(bounds, canvas.width, canvas.height, 0.04, side.view.legendBand(options, 2));
        t.offsetX += (k % 2) * 0.37;
        side.view.drawFrame(ctx, t, buffers, counts, options, scales, -1, { cracks: [], crackCount: 0, circles, loads: [] });
        ctx.getImageData(0, 0, 1, 1);
      }
    }, { frame, counts, bounds: [x0, y0, x1, y1], circles, frames, summary });
    const { profile: p } = await cdp.send('Profiler.stop') as { profile: { nodes: { id: number; callFrame: { functionName: string }; hitCount?: number }[]; startTime: number; endTime: number; samples: number[] } };
    const total = p.samples.length;
    const self = new Map<string, number>();
    for (const n of p.nodes) self.set(n.callFrame.functionName || '(anonymous)', (self.get(n.callFrame.functionName || '(anonymous)') ?? 0) + (n.hitCount ?? 0));
    const msPerSample = (p.endTime - p.startTime) / 1000 / total;
    console.log(`profile of the full draw (${frames} frames, wall ms/frame by function, self time):`);
    for (const [name, hits] of [...self.entries()].sort((a, b) => b[1] - a[1]).slice(0, 14)) console.log(`  ${name.padEnd(28)} ${((hits * msPerSample) / frames).toFixed(2).padStart(7)}`);
  }
} finally {
  await close();
  rmSync(dir, { recursive: true, force: true });
}
