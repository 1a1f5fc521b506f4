// The scenes made by code (src/scenes/builders/, `npm run scenes`) are the files in public/scenes/.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { BUILT_SCENES } from '../../src/lab/index.ts';

describe('built scenes', () => {
  for (const [file, build] of Object.entries(BUILT_SCENES)) {
    it(`public/scenes/${file} is what its builder makes (else: npm run scenes)`, () => {
      const committed = JSON.parse(readFileSync(new URL(`../../public/scenes/${file}`, import.meta.url), 'utf8'));
      expect(committed).toEqual(JSON.parse(JSON.stringify(build())));
    });
  }
});
