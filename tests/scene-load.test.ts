// The scene file: every bad input gets a SceneError naming the field; defaults are filled; the committed JSON
// Schema is the one generated from the zod schema.
import { readFileSync, readdirSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { decodeSceneBytes, parseScene, parseSceneText } from '../src/scenes/load.ts';
import { SceneError } from '../src/scenes/errors.ts';
import { sceneJsonSchema } from '../src/scenes/json-schema.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { headOnPair } from '../src/scenes/library.ts';

function base(): any {
  return JSON.parse(JSON.stringify(headOnPair()));
}

function errorOf(build: () => unknown): SceneError {
  try {
    build();
  } catch (error) {
    if (error instanceof SceneError) return error;
    throw new Error(`expected a SceneError, got ${String(error)}`);
  }
  throw new Error('expected a SceneError, got a valid scene');
}

const load = (scene: unknown) => () => new Simulation(parseScene(scene));

describe('bad scene files: a clear error naming the field', () => {
  const cases: [string, (s: any) => void, string, RegExp][] = [
    ['non-finite number (1e999 parses to Infinity)', (s) => { s.materials.glass.density = Infinity; }, 'materials.glass.density', /finite|number/i],
    ['NaN', (s) => { s.particles[0].discs[0].x = NaN; }, 'particles.0.discs.0.x', /number/i],
    ['radius <= 0', (s) => { s.particles[0].discs[1].radius = 0; }, 'particles.0.discs.1.radius', />0/],
    ['density <= 0', (s) => { s.materials.glass.density = -1; }, 'materials.glass.density', />0/],
    ['normal stiffness <= 0', (s) => { s.materials.glass.normalStiffness = 0; }, 'materials.glass.normalStiffness', />0/],
    ['shear stiffness <= 0', (s) => { s.materials.glass.shearStiffness = -5; }, 'materials.glass.shearStiffness', />0/],
    ['restitution 0', (s) => { s.materials.glass.restitution = 0; }, 'materials.glass.restitution', />0/],
    ['restitution above 1', (s) => { s.materials.glass.restitution = 1.2; }, 'materials.glass.restitution', /<=1/],
    ['friction < 0', (s) => { s.materials.glass.friction = -0.1; }, 'materials.glass.friction', />=0/],
    ['unknown key at the top', (s) => { s.colour = 'red'; }, '', /unknown key "colour"/],
    ['unknown key in a disc', (s) => { s.particles[0].discs[0].mass = 2; }, 'particles.0.discs.0', /unknown key "mass"/],
    ['unknown version', (s) => { s.version = 2; }, 'version', /unknown version 2/],
    ['unknown material', (s) => { s.particles[0].material = 'steel'; }, 'particles.0.material', /unknown material "steel"/],
    ['local damping >= 1', (s) => { s.contactModel.localDamping = 1; }, 'contactModel.localDamping', /<1/],
    ['zero-length wall', (s) => { s.walls = [{ from: [0, 0], to: [0, 0], material: 'glass' }]; }, 'walls.0.to', /distinct/],
    ['degenerate wall (1e-200 m)', (s) => { s.walls = [{ from: [0, 0], to: [1e-200, 0], material: 'glass' }]; }, 'walls.0.to', /at least 1e-40 m apart/],
    ['duplicate wall', (s) => { s.walls = [{ from: [0, 0], to: [1, 0], material: 'glass' }, { from: [1, 0], to: [0, 0], material: 'glass' }]; }, 'walls.1', /the same segment as walls\.0/],
    ['wrong type', (s) => { s.gravity = 'down'; }, 'gravity', /expected/i],
  ];
  it.each(cases)('%s', (_label, mutate, path, message) => {
    const scene = base();
    mutate(scene);
    const error = errorOf(load(scene));
    expect(error.issues.map((i) => i.path)).toContain(path);
    expect(error.message).toMatch(message);
  });

  it('a fixed dt above the critical one is refused, naming timeStep.dt and the limit', () => {
    const scene = base();
    scene.timeStep = { mode: 'fixed', dt: 0.01 };
    const error = errorOf(load(scene));
    expect(error.issues[0].path).toBe('timeStep.dt');
    expect(error.message).toMatch(/exceeds the critical time step/);
    // ... and runs with a warning when the scene asks for that.
    scene.timeStep.aboveCritical = 'warn';
    expect(new Simulation(parseScene(scene)).warnings[0]).toMatch(/exceeds the critical/);
  });

  it('more particles than the cap (1,000,000) is refused before anything is built', () => {
    const scene = base();
    scene.particles = [{ kind: 'hexagonal', material: 'glass', origin: [0, 0], rows: 1001, columns: 1000, radius: 0.01 }];
    const error = errorOf(load(scene));
    expect(error.issues[0].path).toBe('particles');
    expect(error.message).toMatch(/1001000 particles: more than the cap/);
  });

  it('not JSON, or 1e999 in the text, gives a SceneError', () => {
    expect(errorOf(() => parseSceneText('{"version": 1,')).message).toMatch(/not valid JSON/);
    const text = JSON.stringify(base()).replace('"density":2500', '"density":1e999');
    expect(errorOf(() => parseSceneText(text)).issues[0].path).toBe('materials.glass.density');
  });

  it('random placement that cannot fit is refused naming the group', () => {
    const scene = base();
    scene.particles = [{ kind: 'random', material: 'glass', count: 100, seed: 1, box: [0, 0, 0.05, 0.05], radius: [0.01, 0.01], maxAttempts: 200 }];
    const error = errorOf(load(scene));
    expect(error.issues[0].path).toBe('particles.0');
    expect(error.message).toMatch(/could place only \d+ of 100/);
  });
});

describe('defaults and the JSON Schema', () => {
  it('a minimal scene gets the documented defaults', () => {
    const scene = parseScene({
      version: 1, name: 'min',
      materials: { m: { density: 1000, normalStiffness: 1e5, shearStiffness: 1e5, friction: 0.3 } },
      particles: [{ kind: 'list', material: 'm', discs: [{ x: 0, y: 0, radius: 0.1 }] }],
    });
    expect(scene.gravity).toEqual([0, -9.81]);
    expect(scene.massModel).toBe('disc');
    expect(scene.contactModel).toEqual({ normal: 'linear', tangential: 'none', damping: 'none', localDamping: 0, rolling: 'none' });
    expect(scene.timeStep).toEqual({ mode: 'auto', fraction: 0.8, every: 10 });
    expect(scene.materials.m.restitution).toBe(1);
    expect(scene.neighbor.skin).toBe(0);
  });

  it('view (presentation only) takes a known speed, event duration, colouring and plots, and names the field otherwise', () => {
    const base = JSON.parse(readFileSync(new URL('../public/scenes/two-discs.json', import.meta.url), 'utf8'));
    expect(parseScene(base).view).toEqual({ speed: 'slower', eventDuration: 0.076, colourBy: 'speed', plots: ['energy'] });
    expect(() => parseScene({ ...base, view: { speed: 'warp' } })).toThrow(/view\.speed/);
    expect(() => parseScene({ ...base, view: { zoom: 2 } })).toThrow(/view/);
    expect(() => parseScene({ ...base, view: { eventDuration: 0 } })).toThrow(/view\.eventDuration/);
    expect(() => parseScene({ ...base, view: { colourBy: 'mood' } })).toThrow(/view\.colourBy/);
    expect(() => parseScene({ ...base, view: { plots: ['energy', 'pressure'] } })).toThrow(/view\.plots/);
    expect(() => parseScene({ ...base, walls: [{ from: [0, 0], to: [1, 0], material: 'glass', name: '' }] })).toThrow(/walls\.0\.name|walls\[0\]\.name/);
  });

  it('public/scene.schema.json is the schema generated from src/scenes/schema.ts (run npm run schema)', () => {
    const committed = readFileSync(new URL('../public/scene.schema.json', import.meta.url), 'utf8');
    expect(committed).toBe(sceneJsonSchema());
  });

  it('every scene in public/scenes loads', () => {
    const dir = new URL('../public/scenes/', import.meta.url);
    const files = readdirSync(dir).filter((f) => f.endsWith('.json'));
    expect(files.length).toBeGreaterThan(0);
    for (const f of files) {
      expect(() => new Simulation(parseSceneText(readFileSync(new URL(f, dir), 'utf8')))).not.toThrow();
    }
  });
});

describe('what JSON.parse lets through, and zod\'s bare "Invalid input" (docs/scene-format.md, top)', () => {
  const text = () => JSON.stringify(base());

  it('a key given twice, "__proto__", a lone surrogate and deep nesting are refused naming where', () => {
    expect(errorOf(() => parseSceneText(text().replace('"version":1', '"version":1,"version":1'))).message).toBe('version: duplicate key "version" (a key is given once per object)');
    const twice = text().replace(/"discs":\[\{/, '"discs":[{"radius":1,');
    expect(errorOf(() => parseSceneText(twice)).issues[0].path).toBe('particles.0.discs.0.radius');
    expect(errorOf(() => parseSceneText(text().replace('"materials":{', '"materials":{"__proto__":{},'))).issues[0].path).toBe('materials.__proto__');
    expect(errorOf(() => parseSceneText(text().replace(/"name":"[^"]*"/, '"name":"a\\udc00"'))).message).toMatch(/^name: a string holding a lone surrogate/);
    expect(parseSceneText(text().replace(/"name":"[^"]*"/, '"name":"a\\ud83d\\ude00"')).name).toBe('a\u{1F600}'); // a pair is fine
    expect(errorOf(() => parseSceneText('['.repeat(65) + ']'.repeat(65))).message).toMatch(/nested more than 64 deep/);
  });

  it('bytes that are not UTF-8 are refused with the offset of the first bad sequence, never replaced', () => {
    const bytes = new TextEncoder().encode(text());
    const at = bytes.indexOf(0x22, 10); // a quote: replace it with a lone continuation byte, then a truncated sequence
    for (const [bad, shown] of [[[0x80], '0x80'], [[0xc0, 0xaf], '0xc0'], [[0xed, 0xa0, 0x80], '0xed'], [[0xf4, 0x90, 0x80, 0x80], '0xf4']] as const) {
      const broken = Uint8Array.from([...bytes.slice(0, at), ...bad, ...bytes.slice(at + 1)]);
      expect(errorOf(() => decodeSceneBytes(broken)).message).toBe(`not UTF-8: invalid byte ${shown} at byte offset ${at}`);
    }
    expect(decodeSceneBytes(Uint8Array.from([0xef, 0xbb, 0xbf, ...bytes]))).toBe(text()); // a byte-order mark dropped
  });

  it('every refusal names the field and the reason: a union no form matches says what its nearest form lacks', () => {
    const s = base();
    s.run = { steps: '400' };
    expect(errorOf(() => parseScene(s)).message).toBe('run.steps: expected number, received string (numbers must be finite)');
    s.run = { untilEquilibrium: true };
    expect(errorOf(() => parseScene(s)).message).toBe('run.maxSteps: required (a number), missing');
    s.run = 5;
    expect(errorOf(() => parseScene(s)).message).toBe('run: expected object, received number');
    for (const mutate of [(t: any) => { t.particles[0].kind = 'grid'; }, (t: any) => { t.walls = null; }, (t: any) => { t.gravity = [0]; }]) {
      const t = base();
      mutate(t);
      const e = errorOf(() => parseScene(t));
      expect(e.message).not.toMatch(/Invalid input/);
      expect(e.issues[0].path).not.toBe('');
    }
  });
});
