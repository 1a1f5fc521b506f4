// Property-based fuzzing of the scene loader (issue 6, "Bad input"): random and hostile scene files only ever
// give a Scene or a SceneError naming a field; nothing else is thrown, nothing hangs, nothing pollutes prototypes.
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { decodeSceneBytes, parseScene, parseSceneText } from '../src/scenes/load.ts';
import { SceneError } from '../src/scenes/errors.ts';
import { countParticles } from '../src/scenes/build.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { headOnPair, pileInBox } from '../src/scenes/library.ts';

/** 1,300 cases in all in CI; DEM2D_FUZZ_SCALE=10 (bench/robustness-bench.ts) runs ten times as many. */
const cases = (n: number) => Math.round(n * Number(process.env.DEM2D_FUZZ_SCALE ?? '1'));

/** Loads and builds; returns 'ok' or 'scene-error'; anything else escapes and fails the property. */
function outcome(load: () => ReturnType<typeof parseScene>): 'ok' | 'scene-error' {
  try {
    const scene = load();
    // Build only what stays small, so the property runs in seconds (the caps themselves are tested apart).
    if (countParticles(scene) <= 2000) new Simulation(scene);
    return 'ok';
  } catch (error) {
    if (error instanceof SceneError) {
      for (const issue of error.issues) expect(typeof issue.message).toBe('string');
      expect(error.message.length).toBeGreaterThan(0);
      return 'scene-error';
    }
    throw error;
  }
}

const hostile = fc.oneof(
  fc.constantFrom(0, -1, -1e-300, 1e-320, 1e308, -1e308, 1e101, NaN, Infinity, -Infinity, 2 ** 53 + 1, 0.5, 1e9),
  fc.constantFrom('', 'x'.repeat(10_000), '__proto__', 'constructor', null, true, false, [], {}, [[[[[[]]]]]]),
  fc.constantFrom({ __proto__: { polluted: 1 } }, { constructor: { prototype: { polluted: 1 } } }),
  fc.jsonValue({ maxDepth: 3 }),
);

/** Every path (as key lists) to a value inside a JSON-like object. */
function paths(value: unknown, prefix: (string | number)[] = [], out: (string | number)[][] = []): (string | number)[][] {
  out.push(prefix);
  if (Array.isArray(value)) value.forEach((v, k) => paths(v, [...prefix, k], out));
  else if (value && typeof value === 'object') for (const [k, v] of Object.entries(value)) paths(v, [...prefix, k], out);
  return out;
}

function replaced(base: unknown, path: (string | number)[], value: unknown): unknown {
  if (path.length === 0) return value;
  const copy: any = Array.isArray(base) ? [...base] : { ...(base as object) };
  copy[path[0]] = replaced(copy[path[0]], path.slice(1), value);
  return copy;
}

describe('fuzzing the scene loader (fast-check)', () => {
  const bases = [headOnPair({ friction: 0.3, tangential: 'coulomb', restitution: 0.6 }), pileInBox({ count: 30 })];

  it('a valid scene with one value replaced by a hostile one: a Scene or a SceneError', () => {
    fc.assert(
      fc.property(fc.constantFrom(...bases), fc.nat(), hostile, (base, pick, value) => {
        const all = paths(base);
        const path = all[pick % all.length];
        outcome(() => parseScene(replaced(base, path, value)));
      }),
      { numRuns: cases(600), seed: 20261213 },
    );
    expect(({} as Record<string, unknown>).polluted).toBeUndefined();
  });

  it('a valid scene with one key added anywhere is refused naming where (every object is strict)', () => {
    fc.assert(
      fc.property(fc.constantFrom(...bases), fc.nat(), fc.constantFrom('__proto__', 'constructor', 'extra', 'toString'), (base, pick, key) => {
        const objects = paths(base).filter((p) => {
          let v: any = base;
          for (const k of p) v = v[k];
          return v && typeof v === 'object' && !Array.isArray(v) && p[p.length - 1] !== 'materials';
        });
        const path = objects[pick % objects.length];
        const text = JSON.stringify(base);
        // add the key through the text, so __proto__ becomes an own property as in a real file
        const target = JSON.stringify(path.reduce((v: any, k) => v[k], base));
        const spliced = text.replace(target, target.replace(/^\{/, `{"${key}":1,`));
        expect(outcome(() => parseSceneText(spliced))).toBe('scene-error');
      }),
      { numRuns: cases(200), seed: 7 },
    );
  });

  it('arbitrary JSON, arbitrary text, truncated files and invalid UTF-8: always a SceneError', () => {
    const valid = JSON.stringify(bases[1]);
    fc.assert(
      fc.property(
        fc.oneof(
          fc.jsonValue().map((v) => JSON.stringify(v)),
          fc.string({ maxLength: 200 }),
          fc.nat({ max: valid.length - 1 }).map((n) => valid.slice(0, n)),
          fc.uint8Array({ maxLength: 200 }),
        ),
        (input) => {
          // bytes go the CLI's way: decoded strictly (invalid UTF-8 is refused, not replaced)
          expect(outcome(() => parseSceneText(typeof input === 'string' ? input : decodeSceneBytes(input)))).toBe('scene-error');
        },
      ),
      { numRuns: cases(500), seed: 99 },
    );
  });

  it('deep nesting, oversize text and 1e999 are refused without a crash', () => {
    const deep = '['.repeat(200_000) + ']'.repeat(200_000);
    expect(outcome(() => parseSceneText(deep))).toBe('scene-error');
    expect(outcome(() => parseSceneText(`{"version":1,"name":${'"x",'.repeat(1)}"description":${JSON.stringify('y'.repeat(6000))}}`))).toBe('scene-error');
    const huge = ' '.repeat(128 * 1024 * 1024 + 1);
    expect(() => parseSceneText(huge)).toThrow(/more than the cap/);
    const inf = JSON.stringify(bases[0]).replace('"density":2500', '"density":1e999');
    expect(outcome(() => parseSceneText(inf))).toBe('scene-error');
  });

  it('a placement that cannot fit is refused, not left to hang', () => {
    const scene = pileInBox({ count: 100 });
    const group = scene.particles[0];
    if (group.kind !== 'random') throw new Error('random');
    // A million discs of radius 0.1 m in a 0.2 m box, a million attempts each: one fits; the second exhausts its
    // attempts. (Behind the per-disc limit, the whole scene's placement is capped at 1e8 attempts.)
    group.count = 1_000_000;
    group.radius = [0.1, 0.1];
    group.maxAttempts = 1_000_000;
    const t0 = performance.now();
    let error: unknown;
    try { new Simulation(parseScene(scene)); } catch (e) { error = e; }
    expect(error).toBeInstanceOf(SceneError);
    expect(performance.now() - t0).toBeLessThan(60_000);
  }, 120_000);
});
