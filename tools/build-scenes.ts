/** `npm run scenes`: writes the scenes made by builders (src/lab/) into public/scenes/, and their lock. */
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { builtTargets, LOCK_PATH, sha256, sourcesHash, type BuiltLock } from './built-lock.ts';

const files: Record<string, string> = {};
const targets = builtTargets();
mkdirSync(join(import.meta.dirname, '..', 'tests', 'fixtures', 'built'), { recursive: true });
for (const { key: file, path, build } of targets) {
  const text = JSON.stringify(build(), null, 1) + '\n';
  writeFileSync(path, text);
  files[file] = sha256(text);
  process.stdout.write(`wrote ${path}\n`);
}
const { hash, count } = sourcesHash();
const lock: BuiltLock = { sources: hash, sourceFiles: count, files };
writeFileSync(LOCK_PATH, JSON.stringify(lock, null, 1) + '\n');
process.stdout.write(`wrote ${LOCK_PATH} (${count} source files)\n`);
