/**
 * The TypeScript loader over a corpus of scene files in one process (tests/crosscheck/test_hostile_corpus.py):
 * `node --import tsx tests/support/load-corpus.ts [--steps N] FILE...` prints one JSON line per file, {file,
 * outcome, path, message}: outcome "accepted" (the Simulation was built), "refused" (a SceneError) or "crash"
 * (anything else). The same path as the CLI: bytes -> decodeSceneBytes -> parseSceneText -> new Simulation.
 * With --steps, an accepted scene also runs N steps, a sample each, and the line says how it stopped and whether
 * every sample's dt and per-disc state were finite (dt > 0).
 */
import { readFileSync } from 'node:fs';
import { decodeSceneBytes, parseSceneText } from '../../src/scenes/load.ts';
import { SceneError } from '../../src/scenes/errors.ts';
import { Simulation } from '../../src/engine/simulation.ts';
import { runSimulation } from '../../src/engine/run.ts';

const args = process.argv.slice(2);
const k = args.indexOf('--steps');
const steps = k >= 0 ? Number(args.splice(k, 2)[1]) : 0;

function finiteRun(sim: Simulation): { stoppedBy: string; finite: boolean } {
  const trace = runSimulation(sim, { steps, every: 1 });
  const finite = trace.samples.every((s) => s.dt > 0 && Number.isFinite(s.dt)
    && [s.x, s.y, s.angle, s.vx, s.vy, s.spin].every((a) => a === undefined || a.every(Number.isFinite)));
  return { stoppedBy: trace.summary.stoppedBy, finite };
}

for (const file of args) {
  let line: Record<string, unknown>;
  try {
    const sim = new Simulation(parseSceneText(decodeSceneBytes(readFileSync(file))));
    line = { file, outcome: 'accepted', ...(steps > 0 ? finiteRun(sim) : {}) };
  } catch (error) {
    if (error instanceof SceneError) line = { file, outcome: 'refused', path: error.issues[0]?.path ?? '', message: error.message.split('\n')[0] };
    else line = { file, outcome: 'crash', message: `${(error as Error).name}: ${(error as Error).message}` };
  }
  process.stdout.write(JSON.stringify(line) + '\n');
}
