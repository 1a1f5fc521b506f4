// The page's numbers as a reader reads them (src/app/units.ts) and its walls named by role (src/scenes/wall-roles.ts):
// scaled units chosen from the range, tick labels that never repeat, log axes with at most six labels, the
// language's number format, and the floor / lid / left / right / platen names the plots and exports use.
import { describe, expect, it } from 'vitest';
import { decimalsFor, formatFactor, formatPlain, formatQuantity, logTickLabels, powerOfTen, scaledUnit, tickLabels } from '../src/app/units.ts';
import { platenRole, wallLabels } from '../src/scenes/wall-roles.ts';
import type { Json } from '../src/io/merge-patch.ts';

describe('scaled units and tick labels', () => {
  it('picks the prefix that keeps the largest value at or above 1', () => {
    expect(scaledUnit(4e-4, 's')).toEqual({ symbol: 'µs', factor: 1e-6 });
    expect(scaledUnit(0.12, 's')).toEqual({ symbol: 'ms', factor: 1e-3 });
    expect(scaledUnit(12, 's')).toEqual({ symbol: 's', factor: 1 });
    expect(scaledUnit(3600, 's').symbol).toBe('s'); // no kiloseconds
    expect(scaledUnit(5e4, 'N')).toEqual({ symbol: 'kN', factor: 1e3 });
    expect(scaledUnit(8e5, 'Pa').symbol).toBe('kPa');
    expect(scaledUnit(2.2e9, 'Pa').symbol).toBe('GPa');
    expect(scaledUnit(0, 'J')).toEqual({ symbol: 'J', factor: 1 });
    expect(scaledUnit(0.2, 'J').symbol).toBe('mJ');
  });

  it("the Brazilian test's time axis ticks in µs with distinct labels (was '0 0 0 0.001')", () => {
    const splits = [0, 1e-4, 2e-4, 3e-4, 4e-4];
    const unit = scaledUnit(4.1e-4, 's');
    const labels = tickLabels(splits, unit, 'en');
    expect(labels).toEqual(['0', '100', '200', '300', '400']);
    expect(new Set(labels).size).toBe(labels.length);
  });

  it('gives ticks enough decimals to tell them apart, in the language of the page', () => {
    expect(decimalsFor(0.25)).toBe(2);
    expect(decimalsFor(20)).toBe(0);
    expect(decimalsFor(0.5)).toBe(1);
    const labels = tickLabels([0, 0.25, 0.5, 0.75], { symbol: 's', factor: 1 }, 'hu');
    expect(labels).toEqual(['0,00', '0,25', '0,50', '0,75']);
    // thousands are grouped: 12,500 in English, 12 500 in Hungarian (a no-break space)
    expect(tickLabels([0, 12500], { symbol: 'N', factor: 1 }, 'en')[1]).toBe('12,500');
    expect(tickLabels([0, 12500], { symbol: 'N', factor: 1 }, 'hu')[1].replace(/\s/g, ' ')).toBe('12 500');
  });

  it('labels a log axis by decades, at most six of them, never piled on each other', () => {
    // the sandbox's ratio once spanned 1e+7 ... 1e-17: 25 decades
    const splits: number[] = [];
    for (let e = -17; e <= 7; e++) for (const m of [1, 2, 5]) splits.push(m * Math.pow(10, e));
    const labels = logTickLabels(splits);
    const shown = labels.filter((l) => l !== '');
    expect(shown.length).toBeLessThanOrEqual(6);
    expect(shown.length).toBeGreaterThanOrEqual(3);
    expect(labels[splits.indexOf(2 * 1e-3)]).toBe(''); // no label between decades
    expect(powerOfTen(-3)).toBe('10⁻³');
    expect(powerOfTen(0)).toBe('1');
    // a short range keeps every decade
    expect(logTickLabels([1e-3, 1e-2, 1e-1, 1])).toEqual(['10⁻³', '10⁻²', '10⁻¹', '1']);
    // less than a decade in view: the 1, 2, 5 multiples, in the page's language
    expect(logTickLabels([0.02, 0.03, 0.04, 0.05, 0.06], 6, 'hu')).toEqual(['0,02', '', '', '0,05', '']);
  });

  it('a log axis spans whole decades, one at least, so it has decades to label', async () => {
    const { decadeRange } = await import('../src/app/plots.ts');
    expect(decadeRange(0.0021, 0.0034)).toEqual([1e-3, 1e-2]);
    expect(decadeRange(0.05, 0.05)).toEqual([1e-2, 1e-1]);
    expect(decadeRange(1e-7, 0.3)).toEqual([1e-7, 1]);
    expect(decadeRange(0.01, 0.01)).toEqual([1e-2, 1e-1]);
    expect(decadeRange(null, null)).toEqual([1e-3, 1]);
    // round-off ratios stay below a 12-decade axis: a subnormal's power of ten would underflow to 0 (the sandbox
    // froze the page for 40 s in uPlot's tick code with a ratio of 7e-29, then 5e-324)
    expect(decadeRange(7.2e-29, 0.3)).toEqual([1e-12, 1]);
    expect(decadeRange(5e-324, 2e7)).toEqual([1e-4, 1e8]);
  });

  it('the cycles plot: a pass per stage that ends loaded, its rest the next unloaded end', async () => {
    const { cycleColumns } = await import('../src/app/plots.ts');
    expect(cycleColumns([])).toEqual([[], [], []]);
    // an unloaded end before the first pass (a settling stage) is not a rest; a pass still running has no rest yet
    expect(cycleColumns([
      { stage: 0, loaded: false, displacement: 1 },
      { stage: 1, loaded: true, displacement: -2e-3 }, { stage: 2, loaded: false, displacement: -1e-4 },
      { stage: 3, loaded: true, displacement: -2.5e-3 },
    ])).toEqual([[1, 2], [-2e-3, -2.5e-3], [-1e-4, null]]);
  });

  it('formats quantities, plain numbers and speed factors for the reader', () => {
    expect(formatQuantity(7.704e-5, 's', 'en', 3)).toBe('77 µs');
    expect(formatQuantity(1.541e-4, 's', 'hu', 3)).toBe('154 µs');
    expect(formatQuantity(0.38801, 's', 'hu', 4)).toBe('388 ms');
    expect(formatQuantity(52340, 'N', 'en', 3)).toBe('52.3 kN');
    // beyond the prefixes: a power of ten of the base unit, not 0.000000000000000278 nJ (the review of the page)
    expect(formatQuantity(2.78e-25, 'J', 'en', 3)).toBe('2.78·10⁻²⁵ J');
    expect(formatQuantity(2.78e-25, 'J', 'hu', 3)).toBe('2,78·10⁻²⁵ J');
    expect(formatQuantity(Number.NaN, 'N', 'en')).toBe('–');
    expect(formatPlain(0.0556, 'hu', 3)).toBe('0,0556');
    expect(formatPlain(1.44e-5, 'en', 3)).toBe('1.44·10⁻⁵');
    expect(formatFactor(1 / 2000, 'en')).toBe('1/2,000');
    expect(formatFactor(0.79, 'en')).toBe('1/1.3');
    expect(formatFactor(1, 'en')).toBe('1×');
  });
});

describe('walls and platens named by role', () => {
  // the pile's box: floor, left and right walls around discs centred at (0.5, 0.3)
  const box = [
    { from: [0, 0], to: [1, 0] }, { from: [0, 1], to: [0, 0] }, { from: [1, 0], to: [1, 1] },
  ];
  it('names a box floor, left and right; a lid above the discs', () => {
    expect(wallLabels(box, 0.5, 0.3).map((l) => l.role)).toEqual(['floor', 'left', 'right']);
    const withLid = [...box, { from: [1, 0.8], to: [0, 0.8] }];
    expect(wallLabels(withLid, 0.5, 0.3).map((l) => l.role)).toEqual(['floor', 'left', 'right', 'lid']);
  });

  it("numbers walls of one role left to right (a silo floor's two halves) and keeps a scene's own name", () => {
    const silo = [{ from: [0.6, 0], to: [1, 0] }, { from: [0, 0], to: [0.4, 0] }, { from: [0, 0], to: [0.5, -0.4], name: 'hopper' }];
    const labels = wallLabels(silo, 0.5, 0.5);
    expect(labels.map((l) => [l.role, l.ordinal])).toEqual([['floor', 2], ['floor', 1], ['wall', 1]]);
    expect(labels[2].name).toBe('hopper');
    expect(labels[0].name).toBeNull();
  });

  it('names a platen by the side it presses on', () => {
    expect(platenRole(0.05, 0.1, 0.05, 0.05)).toBe('top');
    expect(platenRole(0.05, 0, 0.05, 0.05)).toBe('bottom');
    expect(platenRole(0.2, 0.05, 0.05, 0.05)).toBe('right');
  });
});

describe('colour-blind-safe force chains', () => {
  // Deuteranopia (the commonest colour blindness) simulated with Machado, Oliveira & Fernandes (2009), severity 1,
  // in linear sRGB; the difference judged as CIE76 Delta E in L*a*b* (D65). Delta E above about 20 reads as
  // "different colours" at a glance; compression and tension must stay that far apart in both themes.
  const MACHADO = [[0.367322, 0.860646, -0.227968], [0.280085, 0.672501, 0.047413], [-0.01182, 0.04294, 0.968881]];
  const lin = (v: number) => { const s = v / 255; return s <= 0.04045 ? s / 12.92 : Math.pow((s + 0.055) / 1.055, 2.4); };
  function lab(rgb: readonly number[]): number[] {
    const l = rgb.map(lin);
    const d = MACHADO.map((row) => Math.min(1, Math.max(0, row[0] * l[0] + row[1] * l[1] + row[2] * l[2])));
    const x = (0.4124 * d[0] + 0.3576 * d[1] + 0.1805 * d[2]) / 0.95047;
    const y = 0.2126 * d[0] + 0.7152 * d[1] + 0.0722 * d[2];
    const z = (0.0193 * d[0] + 0.1192 * d[1] + 0.9505 * d[2]) / 1.08883;
    const f = (t: number) => (t > 216 / 24389 ? Math.cbrt(t) : (24389 / 27 * t + 16) / 116);
    return [116 * f(y) - 16, 500 * (f(x) - f(y)), 200 * (f(y) - f(z))];
  }
  const deltaE = (a: readonly number[], b: readonly number[]) => Math.hypot(...lab(a).map((v, k) => v - lab(b)[k]));
  it('compression and tension stay apart for a deuteranope, on screen and on the projector', async () => {
    const { SCREEN, PROJECTOR } = await import('../src/app/colors.ts');
    for (const theme of [SCREEN, PROJECTOR]) {
      expect(deltaE(theme.compression, theme.tension)).toBeGreaterThan(20);
      // and each stays visible against the field
      expect(deltaE(theme.compression, theme.background)).toBeGreaterThan(20);
      expect(deltaE(theme.tension, theme.background)).toBeGreaterThan(20);
    }
    // the check can fail: red against green, the classic confusion, does
    expect(deltaE([200, 40, 40], [60, 160, 40])).toBeLessThan(20);
  });
});

describe('JSON merge patch (RFC 7386), the share links\' changes', () => {
  it('applying the patch from a to b gives b, for any JSON objects without nulls (fast-check)', async () => {
    const fc = (await import('fast-check')).default;
    const { applyMergePatch, mergePatch } = await import('../src/io/merge-patch.ts');
    const value = fc.letrec((tie) => ({
      leaf: fc.oneof(fc.integer(), fc.double({ noNaN: true, noDefaultInfinity: true }), fc.string(), fc.boolean()),
      node: fc.oneof({ depthSize: 'small' }, tie('leaf'), fc.array(tie('node'), { maxLength: 3 }), fc.dictionary(fc.string({ maxLength: 3 }), tie('node'), { maxKeys: 4 })),
    })).node;
    const object = fc.dictionary(fc.string({ maxLength: 3 }), value, { maxKeys: 5 });
    // JSON's text is what a link carries: compare as canonical JSON (keys sorted; -0 and 0 write alike)
    const canonical = (v: unknown): string => (Array.isArray(v) ? `[${v.map(canonical).join(',')}]`
      : typeof v === 'object' && v !== null ? `{${Object.keys(v).sort().map((k) => `${JSON.stringify(k)}:${canonical((v as Record<string, unknown>)[k])}`).join(',')}}`
        : JSON.stringify(v));
    fc.assert(fc.property(object, object, (a, b) => {
      const patch = mergePatch(a as Json, b as Json);
      const out = patch === undefined ? a : applyMergePatch(a as Json, patch);
      expect(canonical(out)).toBe(canonical(b));
    }), { numRuns: 500 });
  });

  it('carries only what changed, and never writes a prototype', async () => {
    const { applyMergePatch, mergePatch } = await import('../src/io/merge-patch.ts');
    const a = { materials: { sand: { friction: 0.5, density: 2650 } }, particles: [{ x: 1 }, { x: 2 }], gravity: [0, -9.81] };
    const b = { materials: { sand: { friction: 0.37, density: 2650 } }, particles: [{ x: 1 }, { x: 2 }], gravity: [0, -9.81] };
    expect(mergePatch(a, b)).toEqual({ materials: { sand: { friction: 0.37 } } });
    expect(mergePatch(a, a)).toBeUndefined();
    const polluted = applyMergePatch({}, JSON.parse('{"__proto__": {"polluted": true}}')) as Record<string, unknown>;
    expect(({} as Record<string, unknown>).polluted).toBeUndefined();
    expect(Object.getPrototypeOf(polluted)).toBe(Object.prototype);
  });
});
