/**
 * A thread team for Node (issue 17): `threads - 1` worker_threads running src/engine/team-program.ts, for
 * `new Simulation(scene, { team })` in the CLI, the benchmarks and the tests. The workers are unref'd, so a
 * script that forgets `team.close()` still exits.
 */
import { Worker } from 'node:worker_threads';
import { availableParallelism } from 'node:os';
import { fileURLToPath } from 'node:url';
import { ThreadTeam } from '../src/engine/team.ts';

export async function nodeTeam(threads: number): Promise<ThreadTeam> {
  if (!Number.isInteger(threads) || threads < 1) throw new RangeError(`threads: a whole number of at least 1, not ${threads}`);
  const code = await threadCode();
  const workers = Array.from({ length: threads - 1 }, () => new Worker(code, { eval: true }));
  await Promise.all(workers.map((w) => new Promise<void>((resolve, reject) => { w.once('online', () => resolve()); w.once('error', reject); })));
  for (const w of workers) w.unref();
  return new ThreadTeam(workers.map((w) => ({ postMessage: (m) => w.postMessage(m), terminate: () => { void w.terminate(); } })), availableParallelism());
}

let bundled: string | null = null;

/**
 * The worker's program as one script. From the TypeScript sources (tsx, vitest) it is bundled here with esbuild
 * (tsx's own compiler, installed with it): a loader given to a worker in execArgv is not registered in time for the
 * worker's entry on Node 20. From the compiled library, the entry file itself.
 */
async function threadCode(): Promise<string> {
  if (!import.meta.url.endsWith('.ts')) return `import(${JSON.stringify(new URL('./team-node-thread.js', import.meta.url).href)});`;
  if (bundled === null) {
    const { buildSync } = await import('esbuild');
    const out = buildSync({ entryPoints: [fileURLToPath(new URL('./team-node-thread.ts', import.meta.url))], bundle: true, format: 'cjs', platform: 'node', target: 'node20', write: false });
    bundled = out.outputFiles[0].text;
  }
  return bundled;
}
