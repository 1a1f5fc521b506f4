/** `npm run scenes`: writes the scenes made by builders (src/scenes/builders/) into public/scenes/. */
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { BUILT_SCENES } from '../src/lab/index.ts';

for (const [file, build] of Object.entries(BUILT_SCENES)) {
  const path = join(import.meta.dirname, '..', 'public', 'scenes', file);
  writeFileSync(path, JSON.stringify(build(), null, 1) + '\n');
  process.stdout.write(`wrote ${path}\n`);
}
