/**
 * Page support for the page tests and the page benches: builds the page with vite into a temporary folder once per
 * process, serves it on a free 127.0.0.1 port with a small static server (the built page is what users get: its
 * CSP, its worker bundle), and launches Debian's Chromium through playwright-core with a fresh profile. No browser
 * download, no network.
 */
import { createServer, type Server } from 'node:http';
import { mkdtempSync, readFileSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { extname, join, normalize } from 'node:path';
import { build } from 'vite';
import { chromium, type Browser } from 'playwright-core';
import { ISOLATION_HEADERS } from '../worker/isolation.ts';

const root = new URL('..', import.meta.url).pathname;
export const CHROMIUM = '/usr/bin/chromium';

const TYPES: Record<string, string> = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.css': 'text/css', '.json': 'application/json',
  '.svg': 'image/svg+xml', '.png': 'image/png',
};

export interface Site {
  url: string;
  dir: string;
  close(): Promise<void>;
}

/**
 * The page built once per process into a temporary folder (removed when the process exits): the page tests' files
 * share one build (vitest keeps this module between files), 5-10 s of CPU each saved. Nothing writes into it.
 */
let built: Promise<string> | null = null;
function buildOnce(): Promise<string> {
  built ??= (async () => {
    const dir = mkdtempSync(join(tmpdir(), 'dem2d-page-'));
    process.on('exit', () => rmSync(dir, { recursive: true, force: true }));
    await build({ root, logLevel: 'error', build: { outDir: dir, emptyOutDir: true } });
    return dir;
  })();
  return built;
}

/** `isolated`: with the cross-origin isolation headers (default), as `npm start` serves the page. */
export async function buildAndServe(isolated = true): Promise<Site> {
  return serve(await buildOnce(), isolated);
}

/** A page already built into `dir` (`npx vite build --outDir DIR`), served as buildAndServe serves its own: a bench
 *  compares two builds of the page (before and after a change) in one run, alternating. */
export async function serve(dir: string, isolated = true): Promise<Site> {
  const server: Server = createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url ?? '/', 'http://x').pathname);
    let file = normalize(join(dir, path));
    if (!file.startsWith(dir)) { res.writeHead(403).end(); return; }
    try {
      if (statSync(file).isDirectory()) file = join(file, 'index.html');
      const body = readFileSync(file);
      // the headers `npm start` and `vite preview` send (vite.config.ts): the page cross-origin isolated, so threads
      res.writeHead(200, { 'content-type': TYPES[extname(file)] ?? 'application/octet-stream', ...(isolated ? ISOLATION_HEADERS : {}) }).end(body);
    } catch {
      res.writeHead(404).end();
    }
  });
  await new Promise<void>((resolve) => server.listen(0, '127.0.0.1', resolve));
  const address = server.address();
  const port = typeof address === 'object' && address ? address.port : 0;
  return {
    url: `http://127.0.0.1:${port}/`,
    dir,
    close: () => new Promise<void>((resolve) => server.close(() => resolve())),
  };
}

/** Chromium with a fresh profile (playwright's launch makes a new temporary user-data dir and removes it). */
export async function launch(): Promise<{ browser: Browser; close(): Promise<void> }> {
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    args: ['--no-sandbox', '--headless', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run'],
  });
  return { browser, close: () => browser.close() };
}
