/**
 * The benchmark's settled beds (shared by bench.ts and lammps-bench.ts): poured to rest once and cached in
 * bench/.cache; beds above 10,000 discs are tiles of the settled 10,000-disc bed side by side. A bed of 4,096 discs
 * or more is poured from a group numbered in spatial order (docs/model-decisions.md "Numbering of large generated
 * groups"); the cache's file names say so (`v2`), so a bed cached before that rule is not read as one.
 */
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { parseScene } from '../src/scenes/load.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { bedScene, bedWidth } from '../src/scenes/bed.ts';
import { spatialOrder } from '../src/scenes/spatial-order.ts';

const cacheDir = new URL('./.cache/', import.meta.url);

export interface SettledBed { scene: SceneInput; x: number[]; y: number[]; r: number[] }

const TILE = 10_000;

function tiled(count: number): SettledBed {
  const tile = settle(TILE);
  const copies = Math.ceil(count / TILE);
  const width = bedWidth(TILE, 0.001);
  const x: number[] = [], y: number[] = [], r: number[] = [];
  for (let c = 0; c < copies; c++) {
    for (let i = 0; i < TILE && x.length < count; i++) {
      x.push(tile.x[i] + c * width);
      y.push(tile.y[i]);
      r.push(tile.r[i]);
    }
  }
  const scene = structuredClone(tile.scene);
  const total = copies * width;
  const walls = scene.walls!;
  walls[0].to = [total, 0];
  walls[2].from = [total, 0];
  walls[2].to = [total, walls[2].to[1]];
  scene.name = `bed-${count}`;
  return { scene, x, y, r };
}

export function settle(count: number): SettledBed {
  if (count > TILE) return tiled(count);
  const file = new URL(`bed-v2-${count}.json`, cacheDir);
  if (existsSync(file)) return JSON.parse(readFileSync(file, 'utf8')) as SettledBed;
  const scene = bedScene({ count });
  const sim = new Simulation(parseScene(scene), { ledger: false });
  const t0 = performance.now();
  let n = 0;
  const max = 400_000;
  for (; n < max; n++) {
    const check = n % 50 === 0;
    sim.step(null, false, check ? 1e-3 : 0);
    if (check && n > 2000 && sim.ratio !== null && sim.ratio < 2e-3) break;
  }
  process.stderr.write(`settled ${count} discs in ${n} steps (${((performance.now() - t0) / 1000).toFixed(1)} s), ratio ${sim.ratio}\n`);
  const d = sim.discs;
  const bed = { scene, x: Array.from(d.posX), y: Array.from(d.posY), r: Array.from(d.radius) };
  mkdirSync(cacheDir, { recursive: true });
  writeFileSync(file, JSON.stringify(bed));
  return bed;
}

/** The bed as a scene; `spatialOrder`: its discs listed in serpentine strips (src/scenes/spatial-order.ts), as
 * `--save-scene FILE --spatial-order` writes a relaxed assembly; else in the order they were poured (random). */
export function measurementScene(bed: SettledBed, skin: number, options: { spatialOrder?: boolean } = {}): SceneInput {
  const scene = structuredClone(bed.scene);
  const ids = options.spatialOrder ? Array.from(spatialOrder(bed.x, bed.y, bed.r)) : bed.x.map((_, i) => i);
  scene.particles = [{ kind: 'list', material: 'sand', discs: ids.map((i) => ({ x: bed.x[i], y: bed.y[i], radius: bed.r[i] })) }];
  scene.contactModel = { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0 };
  scene.neighbor = { skin: skin * 0.001 };
  scene.timeStep = { mode: 'auto', fraction: 0.2, every: 10 };
  return scene;
}

