/**
 * The TypeScript loader over a corpus of scene files in one process (tests/crosscheck/test_hostile_corpus.py):
 * `node --import tsx tests/support/load-corpus.ts FILE...` prints one JSON line per file, {file, outcome, path,
 * message}: outcome "accepted" (the Simulation was built), "refused" (a SceneError) or "crash" (anything else).
 * The same path as the CLI: bytes -> decodeSceneBytes -> parseSceneText -> new Simulation.
 */
import { readFileSync } from 'node:fs';
import { decodeSceneBytes, parseSceneText, SceneError } from '../../src/scenes/load.ts';
import { Simulation } from '../../src/engine/simulation.ts';

for (const file of process.argv.slice(2)) {
  let line: Record<string, string>;
  try {
    new Simulation(parseSceneText(decodeSceneBytes(readFileSync(file))));
    line = { file, outcome: 'accepted' };
  } catch (error) {
    if (error instanceof SceneError) line = { file, outcome: 'refused', path: error.issues[0]?.path ?? '', message: error.message.split('\n')[0] };
    else line = { file, outcome: 'crash', message: `${(error as Error).name}: ${(error as Error).message}` };
  }
  process.stdout.write(JSON.stringify(line) + '\n');
}
