/**
 * The page tests' fixture: the page built and served once per test file, and one Chromium, made before the file's
 * tests and closed after them (tests/page/serve.ts does the building and the launching).
 */
import { afterAll, beforeAll } from 'vitest';
import type { Browser } from 'playwright-core';
import { buildAndServe, launch, type Site } from '../../tools/serve.ts';

export interface PageFixture { site: Site; browser: Browser }

export function usePage(): PageFixture {
  const fixture = {} as PageFixture;
  let close: (() => Promise<void>) | undefined;
  beforeAll(async () => {
    fixture.site = await buildAndServe();
    const launched = await launch();
    fixture.browser = launched.browser;
    close = launched.close;
  }, 90_000);
  afterAll(async () => {
    await close?.();
    await fixture.site?.close();
  });
  return fixture;
}
