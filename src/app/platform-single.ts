/**
 * The single-file page's platform (`npm run build:single`: one HTML file a teacher copies to a USB stick and opens
 * from file://, see platform.ts for the served page's): the engine's worker inlined in the bundle (started from a
 * blob: URL), every preset scene and study picture inlined as text, no service worker (a file:// page cannot have
 * one, and needs none).
 */
import EngineWorker from '../../worker/engine.worker.ts?worker&inline';

const scenes = import.meta.glob('../../public/scenes/*.json', { query: '?raw', import: 'default', eager: true }) as Record<string, string>;
const plots = import.meta.glob('../../public/plots/*.svg', { query: '?raw', import: 'default', eager: true }) as Record<string, string>;

const byName = (files: Record<string, string>, name: string) => Object.entries(files).find(([path]) => path.endsWith(`/${name}`))?.[1];

export function startEngineWorker(): Worker {
  return new EngineWorker();
}

export async function presetText(file: string): Promise<string> {
  const text = byName(scenes, file);
  if (text === undefined) throw new Error(`no preset ${file} in this file`);
  return text;
}

export function plotImage(name: string): string {
  const svg = byName(plots, name);
  return svg === undefined ? '' : `data:image/svg+xml;charset=utf-8,${encodeURIComponent(svg)}`;
}

export async function plotText(name: string): Promise<string> {
  const svg = byName(plots, name);
  if (svg === undefined) throw new Error(`no picture ${name} in this file`);
  return svg;
}

export function keepOffline(): void {
  // nothing to do: the file is the page
}
