// The page's pure parts: the model-to-pixel transform, colour maps and themes, legend scales, the history
// buffer, the languages' string tables, and the share-link fragment with its size cap.
import { describe, expect, it } from 'vitest';
import { FOLLOW_HEADROOM, fitTransform, followDiscs, toModel, toPixels, viewBounds, withOutflow } from '../src/app/transform.ts';
import { biaxialWalls, deviatorOf, DeviatorCurve } from '../src/app/biaxial.ts';
import { colourTable, contrastRatio, materialColour, OKABE_ITO, PROJECTOR, sampleMap, SCREEN, tableIndex } from '../src/app/colors.ts';
import { niceCeil, nextScaleMax, ticks } from '../src/app/scale.ts';
import { History } from '../src/app/history.ts';
import { applyStrings, format, formatNumber, LANGUAGES } from '../src/app/i18n/index.ts';
import { en } from '../src/app/i18n/en.ts';
import { decodeFragment, encodeFragment, fromBase64Url, MAX_FRAGMENT_CHARS, MAX_LINK_SCENE_CHARS, ShareError, toBase64Url } from '../src/app/share.ts';
import { CHAIN_BUCKETS, CHAIN_COVERAGE, chainBucket, chainShown, chainWidth, colourRange, discColour, drawFrame, parseColour, SPLAT_RADIUS } from '../src/app/view.ts';
import { CONTACT_STRIDE, DISC_STRIDE } from '../worker/protocol.ts';
import { readFileSync } from 'node:fs';

/** A stand-in 2D context that keeps the ImageData the view puts (the splat) and ignores every other call. */
function splatCanvas(width: number, height: number): { ctx: CanvasRenderingContext2D; put: () => ImageData | null; rect: () => number[] } {
  let put: ImageData | null = null;
  let rect: number[] = [];
  const ctx = new Proxy({ canvas: { width, height } } as Record<string | symbol, unknown>, {
    get(target, key) {
      if (key in target) return target[key];
      if (key === 'createImageData') return (w: number, h: number) => ({ width: w, height: h, data: new Uint8ClampedArray(4 * w * h) });
      if (key === 'putImageData') return (image: ImageData, _x: number, _y: number, ...dirty: number[]) => { put = image; rect = dirty; };
      return () => undefined;
    },
    set(target, key, value) { target[key] = value; return true; },
  }) as unknown as CanvasRenderingContext2D;
  return { ctx, put: () => put, rect: () => rect };
}

describe('transform (model in metres, y up; pixels y down)', () => {
  it('maps the bounds inside the canvas, centred, y flipped, and inverts exactly', () => {
    const t = fitTransform([0, 0, 2, 1], 400, 400, 0);
    expect(t.scale).toBe(200);
    expect(toPixels(t, 0, 0)).toEqual([0, 300]);
    expect(toPixels(t, 2, 1)).toEqual([400, 100]);
    const [x, y] = toModel(t, ...toPixels(t, 0.37, 0.81));
    expect(x).toBeCloseTo(0.37, 12);
    expect(y).toBeCloseTo(0.81, 12);
  });
  it('leaves the legend band at the top free', () => {
    const t = fitTransform([0, 0, 1, 1], 100, 200, 0, 60);
    const [, top] = toPixels(t, 0, 1);
    expect(top).toBeGreaterThanOrEqual(60);
    expect(toPixels(t, 0, 0)[1]).toBeLessThanOrEqual(200);
  });
  it('widens a thin row and pads a wall-less scene', () => {
    const b = viewBounds([0, 0, 1, 0.02], true);
    expect(b[3] - b[1]).toBeCloseTo(0.2, 12); // the minimum aspect: a thin row keeps a band above and below
    const p = viewBounds([0, 0, 1, 1], false);
    expect(p[0]).toBeLessThan(0);
    expect(p[2]).toBeGreaterThan(1);
  });
});

describe('the view that follows the discs of a scene without walls', () => {
  it('grows in a step to take in a disc that reached past it, with headroom on every side, and never shrinks', () => {
    const stride = 3;
    const discs = Float32Array.from([-0.5, 0, 0.1, 0.5, 0, 0.1]); // x, y, r of two discs inside [-1, -1, 1, 1]
    expect(followDiscs([-1, -1, 1, 1], discs, 2, stride)).toBeNull();
    discs[3] = 1.0; // the second disc's edge at 1.1: past the right side
    const grown = followDiscs([-1, -1, 1, 1], discs, 2, stride)!;
    const pad = FOLLOW_HEADROOM * (1.1 - -0.6); // the discs' extent is x -0.6 .. 1.1 (wider than y -0.1 .. 0.1)
    expect(grown[2]).toBeCloseTo(1.1 + pad, 6);
    expect(grown[0]).toBeCloseTo(-0.6 - pad, 6); // headroom on the far side too
    expect([grown[1], grown[3]]).toEqual([-1, 1]); // the discs' band with its headroom is inside: y stays
    expect(followDiscs(grown, discs, 2, stride)).toBeNull(); // the next frames: inside again, no change
    discs[3] = 0; // the disc comes back: the view stays as grown
    expect(followDiscs(grown, discs, 2, stride)).toBeNull();
  });
});

describe('the view of a scene discs leave (a silo), and a biaxial test\'s curve', () => {
  it('stretches the view toward gravity to the removal domain\'s edge, and only there', () => {
    expect(withOutflow([0, 0, 0.06, 0.8], [-0.1, -0.2, 0.16, 1], [0, -9.81])).toEqual([0, -0.2, 0.06, 0.8]);
    expect(withOutflow([0, 0, 1, 1], [-1, -1, 3, 2], [9.81, 1])).toEqual([0, 0, 3, 1]);
    expect(withOutflow([0, 0, 1, 1], null, [0, -9.81])).toEqual([0, 0, 1, 1]);
    expect(withOutflow([0, 0, 1, 1], [-1, -1, 2, 2], [0, 0])).toEqual([0, 0, 1, 1]);
  });

  it('reads q = F_lid / width - F_right / height (per thickness) and the strain from the first height', () => {
    // floor, right, lid, left as the biaxial builder orders them; a 0.1 m x 0.2 m sample, 2 m thick
    const labels = [{ role: 'floor', name: null, ordinal: 0 }, { role: 'right', name: null, ordinal: 0 }, { role: 'lid', name: null, ordinal: 0 }, { role: 'left', name: null, ordinal: 0 }] as const;
    const w = biaxialWalls(labels)!;
    expect(w).toEqual({ floor: 0, right: 1, lid: 2, left: 3 });
    expect(biaxialWalls(labels.slice(0, 3))).toBeNull();
    const walls = (h: number) => [-0.01, 0, 0.11, 0, 0.1, 0, 0.1, h, 0.11, h, -0.01, h, 0, h, 0, 0];
    // sigma_1 = 3000 N / (0.1 m x 2 m) = 15 kPa; sigma_3 = 2000 N / (0.2 m x 2 m) = 5 kPa
    const forces = [0, -3000, 2000, 0, 0, 3000, -2000, 0];
    const one = deviatorOf(walls(0.2), forces, w, 2);
    expect(one.height).toBeCloseTo(0.2, 12);
    expect(one.deviator).toBeCloseTo(10_000, 6);
    const curve = new DeviatorCurve();
    curve.reset(w, 2);
    curve.push(0, walls(0.2), forces);
    curve.push(0, walls(0.19), forces); // the same step again (a paused frame): not a new point
    curve.push(5, walls(0.19), forces);
    expect(curve.strain.length).toBe(2);
    expect(curve.strain[1]).toBeCloseTo(0.05, 12);
    curve.reset(null, 1);
    curve.push(9, walls(0.2), forces);
    expect(curve.active).toBe(false);
    expect(curve.strain).toEqual([]);
  });
});

describe('colour maps and themes', () => {
  it('viridis runs from dark purple to yellow, clamps outside [0, 1], gives the low end for NaN', () => {
    expect(sampleMap('viridis', 0)).toEqual([68, 1, 84]);
    expect(sampleMap('viridis', 1)).toEqual([253, 231, 37]);
    expect(sampleMap('viridis', 2)).toEqual([253, 231, 37]);
    expect(sampleMap('viridis', NaN)).toEqual([68, 1, 84]);
  });
  it('the diverging map is white-ish at its middle and its ends differ in hue', () => {
    const mid = sampleMap('diverging', 0.5);
    expect(Math.min(...mid)).toBeGreaterThan(240);
    const lo = sampleMap('diverging', 0), hi = sampleMap('diverging', 1);
    expect(lo[2]).toBeGreaterThan(lo[0]);
    expect(hi[0]).toBeGreaterThan(hi[2]);
  });
  it('viridis lightness rises monotonically (a sequential map)', () => {
    const table = Array.from({ length: 32 }, (_, k) => sampleMap('viridis', k / 31));
    const light = table.map((c) => 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]);
    for (let k = 1; k < light.length; k++) expect(light[k]).toBeGreaterThanOrEqual(light[k - 1] - 1);
  });
  it('table index clamps and handles a zero scale', () => {
    expect(tableIndex(5, 0, 10, 256)).toBe(128);
    expect(tableIndex(-1, 0, 10, 256)).toBe(0);
    expect(tableIndex(99, 0, 10, 256)).toBe(255);
    expect(tableIndex(1, 0, 0, 256)).toBe(0);
    expect(colourTable('heat', 8)).toHaveLength(8);
  });
  it('materials cycle through the Okabe-Ito palette', () => {
    expect(materialColour(0)).toBe(OKABE_ITO[0]);
    expect(materialColour(OKABE_ITO.length + 1)).toBe(OKABE_ITO[1]);
  });
  it('projector mode: chains against the field at WCAG AA contrast (>= 4.5), higher than the screen theme', () => {
    expect(contrastRatio(PROJECTOR.compression, PROJECTOR.background)).toBeGreaterThanOrEqual(4.5);
    expect(contrastRatio(PROJECTOR.tension, PROJECTOR.background)).toBeGreaterThanOrEqual(4.5);
    expect(contrastRatio(PROJECTOR.text, PROJECTOR.background)).toBe(21);
    expect(contrastRatio(SCREEN.text, SCREEN.background)).toBeGreaterThanOrEqual(4.5);
    expect(PROJECTOR.weight).toBeGreaterThan(SCREEN.weight);
  });
  it('a disc is coloured from its frame fields', () => {
    const frame = { discs: new Float32Array(2 * DISC_STRIDE), contacts: new Float32Array(0), walls: new Float32Array(0) };
    frame.discs[7] = 1; // material 1
    frame.discs[DISC_STRIDE + 4] = 3; frame.discs[DISC_STRIDE + 5] = 4; // speed 5
    expect(discColour(frame, 0, 'material', 0)).toBe(OKABE_ITO[1]);
    expect(discColour(frame, 1, 'speed', 5)).toBe('rgb(253, 231, 37)');
    expect(discColour(frame, 0, 'speed', 5)).toBe('rgb(68, 1, 84)');
    expect(colourRange('spin', 2)).toEqual([-2, 2]);
  });
  it('force-chain width is in proportion to |F_n| above a hairline', () => {
    expect(chainWidth(100, 100, 10, 1)).toBe(10);
    expect(chainWidth(50, 100, 10, 1)).toBe(5);
    expect(chainWidth(-50, 100, 10, 1)).toBe(5);
    expect(chainWidth(0.001, 100, 10, 2)).toBeCloseTo(1.2);
    expect(chainWidth(5, 0, 10, 1)).toBe(0);
    // drawn in width buckets: the bucket's middle is within half a bucket of the width
    expect(chainBucket(0.001, 100)).toBe(0);
    expect(chainBucket(-50, 100)).toBe(CHAIN_BUCKETS / 2);
    expect(chainBucket(100, 100)).toBe(CHAIN_BUCKETS - 1);
  });
  it('a chain thinner than a quarter pixel at its true width is not drawn, nor keyed (the road: most of its contacts)', () => {
    // widest 8 px at 100 N: 3.125 N is a quarter pixel wide, the least force drawn
    expect(CHAIN_COVERAGE).toBe(0.25);
    expect(chainShown(3.125, 100, 8)).toBe(true);
    expect(chainShown(-3.125, 100, 8)).toBe(true);
    expect(chainShown(3.1, 100, 8)).toBe(false);
    expect(chainShown(0, 100, 8)).toBe(false);
    expect(chainShown(NaN, 100, 8)).toBe(false);
    // two discs of 40 px, one compressive contact between them, at 1/100 and at 1/2 of the scale: the weak one is
    // neither stroked nor in the legend's keys; the strong one is both
    const strokes = (f: number) => {
      const frame = { discs: new Float32Array(2 * DISC_STRIDE), contacts: new Float32Array(CONTACT_STRIDE), walls: new Float32Array(0) };
      frame.discs.set([50, 50, 40], 0); frame.discs.set([130, 50, 40], DISC_STRIDE);
      frame.contacts.set([50, 50, 130, 50, f], 0);
      let segments = 0;
      const ctx = new Proxy({ canvas: { width: 200, height: 100 } } as Record<string | symbol, unknown>, {
        get(target, key) {
          if (key in target) return target[key];
          if (key === 'lineTo') return () => { if (target.strokeStyle === `rgb(${SCREEN.compression.join(', ')})`) segments++; };
          return () => undefined;
        },
        set(target, key, value) { target[key] = value; return true; },
      }) as unknown as CanvasRenderingContext2D;
      const drawn = drawFrame(ctx, { scale: 1, offsetX: 0, offsetY: 100 }, frame, { discs: 2, contacts: 1, walls: 0 }, { colourBy: 'material', chains: true, velocity: false, force: false, theme: SCREEN, dpr: 1 }, { colour: 0, chain: 100, velocity: 0, force: 0 });
      return { segments, keyed: drawn.has('chain:compression') };
    };
    expect(strokes(1)).toEqual({ segments: 0, keyed: false });
    expect(strokes(50)).toEqual({ segments: 1, keyed: true });
  });
  it('many small discs are splatted into pixels: the disc colour at alpha over the field, the field elsewhere', () => {
    const n = 600;
    const frame = { discs: new Float32Array(n * DISC_STRIDE), contacts: new Float32Array(0), walls: new Float32Array(0) };
    for (let i = 0; i < n; i++) { frame.discs[DISC_STRIDE * i] = 10 * (i % 30) + 5; frame.discs[DISC_STRIDE * i + 1] = 10 * Math.floor(i / 30) + 5; frame.discs[DISC_STRIDE * i + 2] = 2; }
    const width = 300, height = 200;
    const { ctx, put: image, rect } = splatCanvas(width, height);
    expect(SPLAT_RADIUS).toBeGreaterThan(2); // discs of radius 2 px are splatted
    drawFrame(ctx, { scale: 1, offsetX: 0, offsetY: height }, frame, { discs: n, contacts: 0, walls: 0 }, { colourBy: 'material', chains: true, velocity: false, force: false, theme: SCREEN, dpr: 1 }, { colour: 0, chain: 0, velocity: 0, force: 0 });
    const put = image();
    expect(put).not.toBeNull();
    const pixel = (x: number, y: number) => Array.from(put!.data.subarray(4 * (y * width + x), 4 * (y * width + x) + 4));
    const a = SCREEN.discAlphaUnderChains, bg = SCREEN.background, sand = [0xe6, 0x9f, 0x00];
    // disc 0's centre: (5, 5) in the model, pixel row 195
    expect(pixel(5, 195)).toEqual([0, 1, 2].map((k) => Math.round(bg[k] + (sand[k] - bg[k]) * a)).concat(255));
    expect(pixel(10, 195)).toEqual([...bg, 255]); // between two discs
    // only the rectangle the discs cover is put (the canvas around it is filled with the field): centres 5 to 295 px
    // across and 5 to 195 px down, a radius and half a pixel more each way, whole pixels: x 2 to 298, y 2 to 198
    expect(rect()).toEqual([2, 2, 297, 197]);
  });
  it('splatted discs wider than 2 px get their outline as a ring and their radius line (the road: 1,875 discs of 5 to 8 px)', () => {
    const n = 200;
    const frame = { discs: new Float32Array(n * DISC_STRIDE), contacts: new Float32Array(0), walls: new Float32Array(0) };
    // each turned a quarter: its radius line points up, from (x, y) to (x, y + 8) in the model
    for (let i = 0; i < n; i++) { frame.discs[DISC_STRIDE * i] = 20 * (i % 20) + 10; frame.discs[DISC_STRIDE * i + 1] = 20 * Math.floor(i / 20) + 10; frame.discs[DISC_STRIDE * i + 2] = 8; frame.discs[DISC_STRIDE * i + 3] = Math.PI / 2; }
    const width = 400, height = 200;
    const { ctx, put: image } = splatCanvas(width, height);
    expect(SPLAT_RADIUS).toBeGreaterThan(8);
    drawFrame(ctx, { scale: 1, offsetX: 0, offsetY: height }, frame, { discs: n, contacts: 0, walls: 0 }, { colourBy: 'material', chains: false, velocity: false, force: false, theme: SCREEN, dpr: 1 }, { colour: 0, chain: 0, velocity: 0, force: 0 });
    const put = image();
    expect(put).not.toBeNull();
    const pixel = (x: number, y: number) => Array.from(put!.data.subarray(4 * (y * width + x), 4 * (y * width + x) + 4));
    const sand = [0xe6, 0x9f, 0x00];
    const [orr, org, orb, oa] = parseColour(SCREEN.discOutline);
    // disc 0 at (10, 10), pixel row 190: its centre is the fill colour; a pixel just inside its rim is the fill with
    // the outline blended over it at the outline's alpha (full ring coverage there)
    expect(pixel(10, 190)).toEqual([...sand, 255]);
    const rim = pixel(17, 189); // 7.5 px out from the centre (10, 190.5) along x: inside the rim, on the ring
    const blended = [orr, org, orb].map((c, k) => sand[k] + (c - sand[k]) * oa);
    for (let k = 0; k < 3; k++) expect(Math.abs(rim[k] - blended[k])).toBeLessThanOrEqual(Math.abs(sand[k] - blended[k]) * 0.5 + 1);
    expect(rim).not.toEqual([...sand, 255]);
    // the radius line, from the canvas's (10, 190) up to (10, 182), outline-wide (1 px: the mean radius / 8), half of
    // it in column 10: pixel (10, 186) is the fill with the outline blended over it at half its alpha (within the
    // rounding of the channels to integers)
    const line = pixel(10, 186);
    const onLine = [orr, org, orb].map((c, k) => sand[k] + (c - sand[k]) * oa * 0.5);
    for (let k = 0; k < 3; k++) expect(Math.abs(line[k] - onLine[k]), `${line} ${onLine}`).toBeLessThanOrEqual(1);
    // and it ends at the centre: the pixel below it is the fill
    expect(pixel(10, 191)).toEqual([...sand, 255]);
  });
});

describe('legend scales', () => {
  it('nice ceilings are 1, 2, 2.5, 5 x 10^k', () => {
    expect(niceCeil(0.37)).toBe(0.5);
    expect(niceCeil(1)).toBe(1);
    expect(niceCeil(1.01)).toBe(2);
    expect(niceCeil(2.2)).toBe(2.5);
    expect(niceCeil(730)).toBe(1000);
    expect(niceCeil(0)).toBe(0);
    expect(niceCeil(NaN)).toBe(0);
  });
  it('the scale grows at once, holds within a factor 4, shrinks below it', () => {
    let s = nextScaleMax(0, 37);
    expect(s).toBe(50);
    s = nextScaleMax(s, 20);
    expect(s).toBe(50);
    s = nextScaleMax(s, 60);
    expect(s).toBe(100);
    s = nextScaleMax(s, 10);
    expect(s).toBe(10);
    expect(nextScaleMax(10, 0)).toBe(10);
  });
  it('ticks fall on a nice step and include 0 of a symmetric range', () => {
    expect(ticks(0, 1, 4)).toEqual([0, 0.25, 0.5, 0.75, 1]);
    expect(ticks(-2, 2, 4)).toEqual([-2, -1, 0, 1, 2]);
    expect(ticks(0, 50, 3)).toEqual([0, 20, 40]);
  });
});

describe('history of the plots', () => {
  const row = (step: number) => ({ step, time: step * 0.1, dt: 0.1, dtCritical: 0.2, contacts: 0, ratio: null, energy: null, wallForces: [] });
  it('keeps the whole run in bounded memory, halving the resolution when full', () => {
    const h = new History(8);
    for (let k = 0; k < 100; k++) h.push(row(k));
    expect(h.rows.length).toBeLessThanOrEqual(8);
    expect(h.rows[0].step).toBe(0);
    expect(h.rows[h.rows.length - 1].step).toBeGreaterThan(80);
    for (let k = 1; k < h.rows.length; k++) expect(h.rows[k].step).toBeGreaterThan(h.rows[k - 1].step);
  });
  it('skips a repeated step and starts over on clear', () => {
    const h = new History(8);
    h.push(row(3));
    h.push(row(3));
    expect(h.rows).toHaveLength(1);
    h.clear();
    h.push(row(0));
    expect(h.rows).toEqual([row(0)]);
  });
});

describe('languages', () => {
  it('Hungarian has every English key, none empty, and the same placeholders', () => {
    const keys = Object.keys(en);
    expect(Object.keys(LANGUAGES.hu).sort()).toEqual(keys.slice().sort());
    for (const k of keys) {
      const a = (en as Record<string, string>)[k], b = (LANGUAGES.hu as Record<string, string>)[k];
      expect(b.length, k).toBeGreaterThan(0);
      expect((b.match(/\{\w+\}/g) ?? []).sort(), k).toEqual((a.match(/\{\w+\}/g) ?? []).sort());
    }
  });
  it('every data-i18n key in index.html exists', () => {
    const html = readFileSync(new URL('../index.html', import.meta.url), 'utf8');
    const used = [...html.matchAll(/data-i18n(?:-title|-aria)?="(\w+)"/g)].map((m) => m[1]);
    expect(used.length).toBeGreaterThan(30);
    for (const k of used) expect(en, k).toHaveProperty(k);
  });
  it('formats placeholders and numbers the language way, and fills elements by text only', () => {
    expect(format('{n} of {max}', { n: 3, max: 5 })).toBe('3 of 5');
    expect(format('{missing}')).toBe('{missing}');
    expect(formatNumber(0.5, 'hu')).toBe('0,5');
    expect(formatNumber(0.5, 'en')).toBe('0.5');
    expect(formatNumber(7.2061e-5, 'en')).toBe('7.206e-5');
    expect(formatNumber(Infinity, 'en')).toBe('–');
    const el = { textContent: '' as string | null, attrs: { 'data-i18n': 'play' } as Record<string, string>, getAttribute(n: string) { return this.attrs[n] ?? null; }, setAttribute(n: string, v: string) { this.attrs[n] = v; } };
    applyStrings({ querySelectorAll: (sel: string) => (sel === '[data-i18n]' ? [el] : []) }, LANGUAGES.hu);
    expect(el.textContent).toBe('Indítás');
  });
});

describe('share link fragment', () => {
  const scene = readFileSync(new URL('../public/scenes/pile.json', import.meta.url), 'utf8');
  it('round-trips a scene, compressed, in URL-safe characters', async () => {
    const fragment = await encodeFragment(scene);
    expect(fragment.startsWith('#scene=z')).toBe(true);
    expect(fragment).toMatch(/^#scene=z[A-Za-z0-9_-]+$/);
    expect(fragment.length).toBeLessThan(scene.length);
    expect(await decodeFragment(fragment)).toBe(scene);
  });
  it('round-trips non-ASCII text (a Hungarian description)', async () => {
    const text = JSON.stringify({ name: 'árvíztűrő tükörfúrógép' });
    expect(await decodeFragment(await encodeFragment(text))).toBe(text);
  });
  it('refuses to make a link above the cap, naming its size', async () => {
    const big = JSON.stringify({ noise: Array.from({ length: 20000 }, (_, k) => Math.sin(k * 12.9898) * 43758.5453) });
    const error = await encodeFragment(big).catch((e: unknown) => e);
    expect(error).toBeInstanceOf(ShareError);
    expect((error as ShareError).code).toBe('tooLong');
    expect((error as ShareError).size).toBeGreaterThan(MAX_FRAGMENT_CHARS);
  });
  it('a hash without a scene is null; a damaged or oversized one is a ShareError', async () => {
    expect(await decodeFragment('')).toBeNull();
    expect(await decodeFragment('#other=1')).toBeNull();
    await expect(decodeFragment('#scene=z$$$')).rejects.toBeInstanceOf(ShareError);
    await expect(decodeFragment('#scene=zAAAA')).rejects.toBeInstanceOf(ShareError);
    await expect(decodeFragment('#scene=q' + toBase64Url(new Uint8Array([1])))).rejects.toThrow(/unknown link format/);
    await expect(decodeFragment('#scene=j' + 'A'.repeat(MAX_FRAGMENT_CHARS))).rejects.toMatchObject({ code: 'tooLong' });
    await expect(decodeFragment('#scene=j' + toBase64Url(new Uint8Array([0xff, 0xfe])))).rejects.toThrow(/UTF-8/);
  });
  it('stops inflating a small link that expands beyond the scene cap (a zip bomb)', async () => {
    const bomb = new Uint8Array(5_000_000).fill(32);
    const stream = new Blob([bomb]).stream().pipeThrough(new CompressionStream('deflate'));
    const deflated = new Uint8Array(await new Response(stream).arrayBuffer());
    const fragment = '#scene=z' + toBase64Url(deflated);
    expect(fragment.length).toBeLessThan(MAX_FRAGMENT_CHARS);
    // the size it reports is the cap it stopped at, not the bytes inflated so far (issue 19: "4063232 characters")
    await expect(decodeFragment(fragment)).rejects.toMatchObject({ code: 'inflatesTooFar', size: MAX_LINK_SCENE_CHARS });
  });
  it('base64url round-trips every byte value', () => {
    const bytes = Uint8Array.from({ length: 256 }, (_, k) => k);
    expect(Array.from(fromBase64Url(toBase64Url(bytes)))).toEqual(Array.from(bytes));
  });
});
