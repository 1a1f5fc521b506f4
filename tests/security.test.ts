// No code evaluation anywhere in what ships (issue 6, "Security of the page"): no eval, no new Function, no
// string timers, no innerHTML fed with data. A scan of the sources, so that a new one fails the suite.
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';

const root = new URL('..', import.meta.url).pathname;

function sources(dir: string): string[] {
  return readdirSync(join(root, dir)).flatMap((name) => {
    const path = join(dir, name);
    if (statSync(join(root, path)).isDirectory()) return sources(path);
    return /\.(ts|js|mjs|html)$/.test(name) ? [path] : [];
  });
}

const FORBIDDEN: [RegExp, string][] = [
  [/\beval\s*\(/, 'eval('],
  [/\bnew\s+Function\s*\(/, 'new Function('],
  [/\bFunction\s*\(\s*['"`]/, 'Function("...")'],
  [/\bset(?:Timeout|Interval)\s*\(\s*['"`]/, 'a string timer'],
  [/\.innerHTML\s*=(?!=)/, 'innerHTML ='],
  [/\bdocument\.write\s*\(/, 'document.write('],
];

describe('no code evaluation in the shipped sources', () => {
  const files = [...sources('src'), ...sources('worker'), 'index.html'];

  it('scans a real set of files', () => {
    expect(files.length).toBeGreaterThan(20);
  });

  it.each(FORBIDDEN)('none uses %s', (pattern) => {
    const offenders = files.filter((f) => pattern.test(readFileSync(join(root, f), 'utf8')));
    expect(offenders).toEqual([]);
  });
});

describe('the built page\'s Content-Security-Policy', () => {
  it('drops the dev server\'s socket from connect-src and keeps the rest of index.html\'s policy', async () => {
    const { builtPageCsp } = await import('../vite.config.ts');
    const html = readFileSync(join(root, 'index.html'), 'utf8');
    expect(html).toMatch(/connect-src 'self' ws:\/\/127\.0\.0\.1:\*/); // the dev page's (hot reload)
    const built = builtPageCsp(html);
    const policy = /Content-Security-Policy" content="([^"]*)"/.exec(built)?.[1] ?? '';
    expect(policy).toContain("connect-src 'self';");
    expect(policy).not.toMatch(/ws:/);
    expect(policy).toContain("script-src 'self'");
    expect(built.length).toBe(html.length - ' ws://127.0.0.1:*'.length);
  });
});
