// The Hungarian page's error messages (src/app/i18n/errors-hu.ts): the loader's generic forms in Hungarian.
import { describe, expect, it } from 'vitest';
import { readdirSync, readFileSync } from 'node:fs';
import { messageHu } from '../src/app/i18n/errors-hu.ts';
import { decodeSceneBytes, parseSceneText } from '../src/scenes/load.ts';
import { SceneError } from '../src/scenes/errors.ts';

const SCENES = new URL('../public/scenes/', import.meta.url).pathname;

/** The loader's messages for presets broken one field at a time (a fixed pseudo-random walk: repeatable). */
function loaderMessages(cases: number): string[] {
  const presets = readdirSync(SCENES).filter((f) => f.endsWith('.json') && f !== 'pavement.json').map((f) => JSON.parse(readFileSync(SCENES + f, 'utf8')));
  let seed = 7;
  const draw = () => (seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648;
  const bad = [-1, 0, 'x', null, [], {}, true, 1e30, -1e30, 0.5, 2];
  const out: string[] = [];
  const mutate = (o: Record<string, unknown>, depth: number): void => {
    const keys = Object.keys(o);
    if (keys.length === 0) return;
    const k = keys[Math.floor(draw() * keys.length)];
    const v = o[k];
    if (typeof v === 'object' && v !== null && draw() < 0.7 && depth < 6) mutate(v as Record<string, unknown>, depth + 1);
    else if (draw() < 0.1) delete o[k];
    else if (draw() < 0.1) o[`zz${k}`] = 1;
    else o[k] = bad[Math.floor(draw() * bad.length)];
  };
  for (let n = 0; n < cases; n++) {
    const scene = structuredClone(presets[n % presets.length]);
    mutate(scene, 0);
    try {
      parseSceneText(JSON.stringify(scene));
    } catch (error) {
      if (!(error instanceof SceneError)) throw error;
      out.push(...error.issues.map((i) => i.message));
    }
  }
  return out;
}

describe('error messages on the Hungarian page', () => {
  it('every generic form the loader writes is said in Hungarian (1,000 broken presets)', () => {
    const messages = loaderMessages(1000);
    const generic = messages.filter((m) => /^(Too small|Too big|expected \w+, received|required \(a|unknown keys? |Invalid option|Invalid discriminator|unknown version|unknown material)/.test(m));
    expect(generic.length).toBeGreaterThan(300);
    const left = [...new Set(generic.filter((m) => messageHu(m).endsWith('(angolul)')))];
    expect(left).toEqual([]);
    // None of the English words of those forms survives.
    for (const m of generic) expect(messageHu(m)).not.toMatch(/\b(expected|received|required|missing|unknown|Invalid|Too)\b/);
  });

  it('the bytes and the JSON: a file that is not UTF-8 or not JSON is refused in Hungarian', () => {
    const reason = (f: () => unknown) => { try { f(); } catch (e) { return messageHu((e as SceneError).issues[0].message); } return ''; };
    expect(reason(() => decodeSceneBytes(new Uint8Array([0x7b, 0xff, 0x7d])))).toBe('nem UTF-8: érvénytelen bájt (0xff) a(z) 1. bájtnál');
    expect(reason(() => parseSceneText('{"version": 1,'))).toMatch(/^nem érvényes JSON \(/);
    expect(reason(() => parseSceneText('{"version": 2}'))).toBe('ismeretlen változat: 2; ez a program a(z) 1. változatot olvassa');
  });

  it('a message of no known form is shown as written, marked as English', () => {
    expect(messageHu('disc 3 has left the numbers (its position is not finite)')).toBe('disc 3 has left the numbers (its position is not finite) (angolul)');
  });
});
