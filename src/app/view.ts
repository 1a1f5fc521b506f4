/**
 * Drawing a frame: discs, walls, force chains, optional velocity and force arrows, and the legend, on a canvas
 * in device pixels (crisp on high-DPI screens: the caller sizes the canvas by devicePixelRatio and passes it as
 * `dpr`). Pure view: it reads the frame buffers (strides of worker/protocol.ts), the one model-to-pixel
 * transform and the legend scales the caller keeps; it computes no physics.
 */
import { CONTACT_STRIDE, DISC_STRIDE, WALL_STRIDE, type FrameBuffers } from '../../worker/protocol.ts';
import { colourTable, materialColour, OKABE_ITO, rgb, sampleMap, tableIndex, type ColourMap, type Rgb, type Theme } from './colors.ts';
import type { Transform } from './transform.ts';

export type ColourBy = 'material' | 'speed' | 'spin' | 'stress';

export interface ViewOptions {
  colourBy: ColourBy;
  chains: boolean;
  velocity: boolean;
  force: boolean;
  theme: Theme;
  /** device pixels per CSS pixel */
  dpr: number;
}

/** Scale maxima (the legend's), kept by the caller with nextScaleMax: colour (m/s, rad/s or Pa), chain (N),
 *  velocity (m/s) and force (N). */
export interface Scales {
  colour: number;
  chain: number;
  velocity: number;
  force: number;
}

export interface Counts {
  discs: number;
  contacts: number;
  walls: number;
}

/** Legend texts, already in the page's language. */
export interface LegendText {
  /** The colouring's title with its unit, e.g. "speed (m/s)" or "material". */
  title: string;
  materials: string[];
  chains: string;
  compression: string;
  tension: string;
  fixed: string;
  /** A disc the user holds (drags), ringed as a fixed one is. */
  held: string;
  selected: string;
  wall: string;
  circle: string;
  /** A clump: a rigid body of member discs (the line joining them). */
  clump: string;
  breakTension: string;
  breakShear: string;
  load: string;
  /** The removal domain's edge: discs past it leave the scene. */
  removal: string;
  /** e.g. "velocity arrows: longest 0.2 m/s". */
  velocity: string;
  force: string;
  /** A colour bar's end values in the scale's unit (the title says which). */
  number: (v: number) => string;
}

/**
 * What a frame drew, by class (the legend keys exactly these; the page's inspection hook lists both, and a page
 * test asserts that every class drawn has its key): `material:K` (material index K), `scale` (a colour map),
 * `removal` (the edge past which discs leave), `chain:compression`, `chain:tension`, `fixed`, `held` (a dragged disc, ringed as a fixed one, in a scene without
 * fixed discs), `selected`, `wall`, `circle`, `clump`, `break:tension`, `break:shear`, `load`,
 * `velocity`, `force`.
 */
export type Drawn = Set<string>;

const TABLE_SIZE = 256;
const TABLES = new Map<ColourMap, string[]>();
function table(map: ColourMap): string[] {
  let t = TABLES.get(map);
  if (!t) { t = colourTable(map, TABLE_SIZE); TABLES.set(map, t); }
  return t;
}

export function mapFor(colourBy: ColourBy): ColourMap | null {
  return colourBy === 'speed' ? 'viridis' : colourBy === 'spin' ? 'diverging' : colourBy === 'stress' ? 'heat' : null;
}

/** The legend's value range of a colouring: [0, max], or [-max, max] for the signed spin. */
export function colourRange(colourBy: ColourBy, max: number): [number, number] {
  return colourBy === 'spin' ? [-max, max] : [0, max];
}

/** The colour bucket of disc i: its material index (0 to 7, the palette's) or its index into the colour map's
 *  table (0 to TABLE_SIZE - 1). Discs of one bucket are drawn with one fill style. */
export function discColourKey(frame: FrameBuffers, i: number, colourBy: ColourBy, scaleMax: number): number {
  const d = frame.discs, o = DISC_STRIDE * i;
  if (colourBy === 'material') {
    const m = d[o + 7];
    return ((m % OKABE_ITO.length) + OKABE_ITO.length) % OKABE_ITO.length;
  }
  const value = colourBy === 'speed' ? Math.hypot(d[o + 4], d[o + 5]) : colourBy === 'spin' ? d[o + 6] : d[o + 9];
  return colourBy === 'spin' ? tableIndex(value, -scaleMax, scaleMax, TABLE_SIZE) : tableIndex(value, 0, scaleMax, TABLE_SIZE);
}

/** The fill style of a colour bucket. */
function keyColour(colourBy: ColourBy, key: number): string {
  return colourBy === 'material' ? OKABE_ITO[key] : table(mapFor(colourBy)!)[key];
}

/** The colour of one disc (index i of the frame) under the options. */
export function discColour(frame: FrameBuffers, i: number, colourBy: ColourBy, scaleMax: number): string {
  return keyColour(colourBy, discColourKey(frame, i, colourBy, scaleMax));
}

/** Line width in device pixels of a force chain of normal force f (N). */
export function chainWidth(f: number, scaleMax: number, widest: number, dpr: number): number {
  if (!(scaleMax > 0)) return 0;
  return Math.max(0.6 * dpr, (Math.abs(f) / scaleMax) * widest);
}

/**
 * A chain narrower than this at its true width (|F_n| / scale x widest, device px) is not drawn: it would cover less
 * than a quarter of the pixels it crosses, so drawn at chainWidth's hairline it shows a force it does not carry, and
 * on the road early in a pass two thirds of the 3,700 contacts are that weak (under 1/32 of the largest force): they
 * cost Chromium's software rasteriser most of the chains' time for lines no one can read against the strong ones.
 */
export const CHAIN_COVERAGE = 0.25;

/** Whether a chain of normal force f (N) is drawn, at a scale of scaleMax (N) and the widest chain `widest` px. */
export function chainShown(f: number, scaleMax: number, widest: number): boolean {
  return Number.isFinite(f) && f !== 0 && (Math.abs(f) / scaleMax) * widest >= CHAIN_COVERAGE;
}

/** Force chains are drawn in CHAIN_BUCKETS widths per colour, one stroke each: chain k's width is that of its
 *  bucket's middle, within widest / (2 CHAIN_BUCKETS) of chainWidth (under a third of a pixel at the widest). */
export const CHAIN_BUCKETS = 16;

/** The width bucket (0 to CHAIN_BUCKETS - 1) of a chain of normal force f (N). */
export function chainBucket(f: number, scaleMax: number): number {
  const b = Math.floor((Math.abs(f) / scaleMax) * CHAIN_BUCKETS);
  return b < 0 ? 0 : b > CHAIN_BUCKETS - 1 ? CHAIN_BUCKETS - 1 : b;
}

/** Below this width (device pixels) a chain is drawn with butt caps: a round cap is invisible on a thin line and
 *  costs a software rasteriser more than the line (headless Chromium drew the 10,000-disc pile at half the rate). */
const ROUND_CAP_WIDTH = 2.5;

/** Outlines per stroked path: a few calls for many discs, not one path of thousands of circles (a software
 *  rasteriser is slower on one huge path). */
const DISCS_PER_PATH = 64;

/**
 * Discs under SPLAT_RADIUS device pixels are drawn in JS into one ImageData, put on the canvas in one call, rather
 * than as one canvas path each: a software rasteriser (Chromium without a GPU) spent about 2 us on each tiny
 * anti-aliased circle, 20 ms for 10,000, more than a display frame. The splat keeps the look: the same colours
 * and alpha, the edge anti-aliased by the pixel centre's distance to the rim (coverage 0.5 - (distance - r),
 * clamped to [0, 1]), the outline as a ring of the outline's width and colour by the same rule. Larger discs, few by
 * necessity, are drawn as paths on top. Up to 16 px: the road's 1,875 discs of 5 to 8 px took Chromium's software
 * canvas about 35 ms a frame to rasterise as paths (its commit, traced), where JS writes their pixels in about 2 ms.
 */
export const SPLAT_RADIUS = 16;
/** Splatting writes every pixel of the canvas once: it pays from this many splattable discs. */
const SPLAT_FROM = 150;

/** An rgb(a) or #rrggbb colour as r, g, b (0-255) and alpha (0-1), for the splat. */
export function parseColour(css: string): [number, number, number, number] {
  const hex = /^#([0-9a-f]{6})$/i.exec(css);
  if (hex) { const v = parseInt(hex[1], 16); return [(v >> 16) & 255, (v >> 8) & 255, v & 255, 1]; }
  const m = /^rgba?\(\s*([\d.]+)\s*,\s*([\d.]+)\s*,\s*([\d.]+)\s*(?:,\s*([\d.]+)\s*)?\)$/.exec(css);
  return m ? [Number(m[1]), Number(m[2]), Number(m[3]), m[4] === undefined ? 1 : Number(m[4])] : [0, 0, 0, 1];
}

/** Packed 0xAABBGGRR pixels (ImageData's byte order on little-endian machines, i.e. all that run the page). */
const RGB_TABLES = new Map<string, Uint32Array>();
function packedColours(colourBy: ColourBy): Uint32Array {
  let t = RGB_TABLES.get(colourBy);
  if (!t) {
    const map = mapFor(colourBy);
    const n = map ? TABLE_SIZE : OKABE_ITO.length;
    t = new Uint32Array(n);
    for (let k = 0; k < n; k++) {
      const c = map ? sampleMap(map, k / (TABLE_SIZE - 1)) : hexRgb(OKABE_ITO[k]);
      t[k] = (255 << 24 | c[2] << 16 | c[1] << 8 | c[0]) >>> 0;
    }
    RGB_TABLES.set(colourBy, t);
  }
  return t;
}

function hexRgb(hex: string): Rgb {
  const v = parseInt(hex.slice(1), 16);
  return [(v >> 16) & 255, (v >> 8) & 255, v & 255];
}

let splatImage: ImageData | null = null;
let splatPixels = new Uint32Array(0);

/** The discs below SPLAT_RADIUS (keys in discKeys) on the background, into the canvas's pixels over the rectangle
 *  they cover (the canvas is already filled with the background: putting every pixel of a 1920 px canvas cost
 *  Chromium more than writing them, its conversion of the ImageData being per pixel); discs wider than `ringFrom`
 *  px get an outline ring `ringWidth` px wide in `ring` (r, g, b, alpha). */
function splatDiscs(ctx: CanvasRenderingContext2D, t: Transform, d: Float32Array, n: number, colours: Uint32Array, background: Rgb, alpha: number,
  ring: readonly number[], ringWidth: number, ringFrom: number): void {
  const rr = ring[0], rg = ring[1], rb = ring[2], ra = ring[3], half = ringWidth / 2;
  const { width, height } = ctx.canvas;
  if (!splatImage || splatImage.width !== width || splatImage.height !== height) {
    splatImage = ctx.createImageData(width, height);
    splatPixels = new Uint32Array(splatImage.data.buffer);
  }
  const px32 = splatPixels;
  const br = background[0], bg = background[1], bb = background[2];
  const backgroundPixel = (255 << 24 | bb << 16 | bg << 8 | br) >>> 0;
  // the rectangle the discs cover: background there, then the discs, then only it is put
  let left = width, top = height, right = -1, bottom = -1;
  for (let i = 0; i < n; i++) {
    const o = DISC_STRIDE * i;
    const r = Math.max(d[o + 2] * t.scale, 0.5);
    if (r >= SPLAT_RADIUS) continue;
    const cx = t.offsetX + d[o] * t.scale, cy = t.offsetY - d[o + 1] * t.scale;
    if (cx - r - 0.5 < left) left = cx - r - 0.5;
    if (cx + r + 0.5 > right) right = cx + r + 0.5;
    if (cy - r - 0.5 < top) top = cy - r - 0.5;
    if (cy + r + 0.5 > bottom) bottom = cy + r + 0.5;
  }
  left = Math.max(0, Math.floor(left)); top = Math.max(0, Math.floor(top));
  right = Math.min(width - 1, Math.ceil(right)); bottom = Math.min(height - 1, Math.ceil(bottom));
  if (right < left || bottom < top) return;
  for (let y = top; y <= bottom; y++) px32.fill(backgroundPixel, y * width + left, y * width + right + 1);
  for (let i = 0; i < n; i++) {
    const o = DISC_STRIDE * i;
    const r = Math.max(d[o + 2] * t.scale, 0.5);
    if (r >= SPLAT_RADIUS) continue;
    const cx = t.offsetX + d[o] * t.scale, cy = t.offsetY - d[o + 1] * t.scale;
    const x0 = Math.max(0, Math.floor(cx - r - 0.5)), x1 = Math.min(width - 1, Math.ceil(cx + r + 0.5));
    const y0 = Math.max(0, Math.floor(cy - r - 0.5)), y1 = Math.min(height - 1, Math.ceil(cy + r + 0.5));
    if (x0 > x1 || y0 > y1) continue;
    const c = colours[discKeys[i]];
    const sr = c & 255, sg = (c >>> 8) & 255, sb = (c >>> 16) & 255;
    const ringed = r > ringFrom;
    const mid = r - half; // the ring's middle radius (inside the rim, as a stroke of the rim would half be)
    // inside this radius a pixel is all fill (no rim, no ring): blended without a square root
    const inner = Math.max(0, ringed ? Math.min(r - 0.5, mid - half - 0.5) : r - 0.5);
    const inner2 = inner * inner, outer2 = (r + 0.5) * (r + 0.5);
    // the fill blended over the bare background, the usual case inside a disc (discs seldom overlap)
    const over = (255 << 24 | ((bb + (sb - bb) * alpha + 0.5) | 0) << 16 | ((bg + (sg - bg) * alpha + 0.5) | 0) << 8 | ((br + (sr - br) * alpha + 0.5) | 0)) >>> 0;
    for (let y = y0; y <= y1; y++) {
      const dy = y + 0.5 - cy;
      const dy2 = dy * dy;
      if (dy2 >= outer2) continue;
      const row = y * width;
      // Per row, the pixels surely inside `inner` (centre within sqrt(inner2 - dy2) of cx) are filled in a plain
      // loop; the rest of the row's span, the rim and the ring, pixel by pixel (the same tests as before a span).
      const reach = Math.sqrt(outer2 - dy2);
      const xa = Math.max(x0, Math.floor(cx - reach - 0.5)), xb = Math.min(x1, Math.ceil(cx + reach - 0.5));
      let ia = xb + 1, ib = xb;
      if (dy2 < inner2) {
        const within = Math.sqrt(inner2 - dy2);
        ia = Math.max(xa, Math.floor(cx - within - 0.5) + 1);
        ib = Math.min(xb, Math.ceil(cx + within - 0.5) - 1);
        if (ib < ia) { ia = xb + 1; ib = xb; }
      }
      for (let x = ia; x <= ib; x++) {
        const q = px32[row + x];
        if (q === backgroundPixel) { px32[row + x] = over; continue; }
        const qr = q & 255, qg = (q >>> 8) & 255, qb = (q >>> 16) & 255;
        px32[row + x] = (255 << 24 | ((qb + (sb - qb) * alpha + 0.5) | 0) << 16 | ((qg + (sg - qg) * alpha + 0.5) | 0) << 8 | ((qr + (sr - qr) * alpha + 0.5) | 0)) >>> 0;
      }
      for (let x = xa; x <= xb; x++) {
        if (x === ia) { x = ib; continue; }
        const dx = x + 0.5 - cx;
        const d2 = dx * dx + dy2;
        if (d2 >= outer2) continue;
        if (d2 < inner2) {
          const q = px32[row + x];
          const qr = q & 255, qg = (q >>> 8) & 255, qb = (q >>> 16) & 255;
          px32[row + x] = (255 << 24 | ((qb + (sb - qb) * alpha + 0.5) | 0) << 16 | ((qg + (sg - qg) * alpha + 0.5) | 0) << 8 | ((qr + (sr - qr) * alpha + 0.5) | 0)) >>> 0;
          continue;
        }
        const dist = Math.sqrt(d2);
        let cover = r + 0.5 - dist;
        if (cover <= 0) continue;
        if (cover > 1) cover = 1;
        const a = cover * alpha;
        const q = px32[row + x];
        let qr = q & 255, qg = (q >>> 8) & 255, qb = (q >>> 16) & 255;
        qr += (sr - qr) * a; qg += (sg - qg) * a; qb += (sb - qb) * a;
        if (ringed) {
          let rc = half + 0.5 - Math.abs(dist - mid);
          if (rc > 0) {
            if (rc > 1) rc = 1;
            const b = rc * ra * (cover < 1 ? cover : 1);
            qr += (rr - qr) * b; qg += (rg - qg) * b; qb += (rb - qb) * b;
          }
        }
        px32[row + x] = (255 << 24 | ((qb + 0.5) | 0) << 16 | ((qg + 0.5) | 0) << 8 | ((qr + 0.5) | 0)) >>> 0;
      }
    }
  }
  // the radius lines that show the discs' rotation, over every splatted disc wider than 2 CSS px (as Skia drew them
  // after all the discs), `ringWidth` wide in the outline's colour
  if (ringFrom > 0) {
    for (let i = 0; i < n; i++) {
      const o = DISC_STRIDE * i;
      const r = d[o + 2] * t.scale;
      if (r >= SPLAT_RADIUS || r <= ringFrom) continue;
      const cx = t.offsetX + d[o] * t.scale, cy = t.offsetY - d[o + 1] * t.scale;
      splatLine(px32, width, left, top, right, bottom, cx, cy, cx + r * Math.cos(d[o + 3]), cy - r * Math.sin(d[o + 3]), ringWidth, rr, rg, rb, ra);
    }
  }
  ctx.putImageData(splatImage, 0, 0, left, top, right - left + 1, bottom - top + 1);
}

/**
 * A thin straight line (a disc's radius line, up to a few px wide) into the splat's pixels, within the rectangle
 * left..right, top..bottom: stepped one pixel at a time along its longer axis, each step covering the pixels
 * across it by their overlap with the line's extent there (w / cos of its angle to that axis, centred on the line),
 * in colour r, g, b at opacity `alpha`; butt ends at the pixel. Software Skia took 2 to 3.5 ms a frame for the road's
 * 1,875 radius lines as strokes (draw-bench, the radius lines on and off); this writes about 15 pixels a line.
 */
function splatLine(px32: Uint32Array, width: number, left: number, top: number, right: number, bottom: number,
  x0: number, y0: number, x1: number, y1: number, w: number, r: number, g: number, b: number, alpha: number): void {
  const dx = x1 - x0, dy = y1 - y0;
  const steep = Math.abs(dy) > Math.abs(dx);
  // along: the major axis (x, or y when steep); across: the other
  const a0 = steep ? y0 : x0, a1 = steep ? y1 : x1, c0 = steep ? x0 : y0;
  const da = steep ? dy : dx, dc = steep ? dx : dy;
  if (Math.abs(da) < 1e-6) return;
  const slope = dc / da;
  const half = 0.5 * w * Math.sqrt(1 + slope * slope);
  const start = Math.min(a0, a1), end = Math.max(a0, a1);
  const aMin = steep ? top : left, aMax = steep ? bottom : right, cMin = steep ? left : top, cMax = steep ? right : bottom;
  for (let m = Math.max(Math.floor(start), aMin); m <= Math.min(Math.ceil(end) - 1, aMax); m++) {
    // the part of this step the line spans (its ends cover their pixels in part)
    const span = Math.min(m + 1, end) - Math.max(m, start);
    const c = c0 + (m + 0.5 - a0) * slope;
    const lo = c - half, hi = c + half;
    for (let k = Math.max(Math.floor(lo), cMin); k <= Math.min(Math.floor(hi), cMax); k++) {
      const cover = (Math.min(k + 1, hi) - Math.max(k, lo)) * span;
      if (cover <= 0) continue;
      const a = cover * alpha;
      const at = steep ? m * width + k : k * width + m;
      const q = px32[at];
      const qr = q & 255, qg = (q >>> 8) & 255, qb = (q >>> 16) & 255;
      px32[at] = (255 << 24 | ((qb + (b - qb) * a + 0.5) | 0) << 16 | ((qg + (g - qg) * a + 0.5) | 0) << 8 | ((qr + (r - qr) * a + 0.5) | 0)) >>> 0;
    }
  }
}

// Scratch arrays, grown when a frame outgrows them and reused: drawing a frame allocates nothing once warm.
let discKeys = new Uint16Array(0);
let discOrder = new Int32Array(0);
let chainOrder = new Int32Array(0);
let chainKeys = new Uint8Array(0);
const discBucketStart = new Int32Array(TABLE_SIZE + 1);
const chainBucketStart = new Int32Array(2 * CHAIN_BUCKETS + 2);

function grow(n: number): void {
  if (discKeys.length < n) { const c = Math.ceil(n * 1.25); discKeys = new Uint16Array(c); discOrder = new Int32Array(c); }
}

function growChains(n: number): void {
  if (chainOrder.length < n) { const c = Math.ceil(n * 1.25); chainOrder = new Int32Array(c); chainKeys = new Uint8Array(c); }
}

/** Counting sort of keys[0..n) (values below buckets) into order; start[b]..start[b+1] is bucket b's range. */
function sortByKey(keys: Uint16Array | Uint8Array, n: number, buckets: number, start: Int32Array, order: Int32Array): void {
  start.fill(0, 0, buckets + 1);
  for (let i = 0; i < n; i++) start[keys[i] + 1]++;
  for (let b = 0; b < buckets; b++) start[b + 1] += start[b];
  // start[b] serves as bucket b's cursor and ends at bucket b + 1's start; shifted back by one bucket after.
  for (let i = 0; i < n; i++) order[start[keys[i]]++] = i;
  for (let b = buckets; b > 0; b--) start[b] = start[b - 1];
  start[0] = 0;
}

function arrow(ctx: CanvasRenderingContext2D, x: number, y: number, dx: number, dy: number, head: number): void {
  const len = Math.hypot(dx, dy);
  if (len < 1) return;
  const ux = dx / len, uy = dy / len;
  const h = Math.min(head, 0.4 * len);
  ctx.moveTo(x, y);
  ctx.lineTo(x + dx, y + dy);
  ctx.lineTo(x + dx - h * (ux + 0.5 * uy), y + dy - h * (uy - 0.5 * ux));
  ctx.moveTo(x + dx, y + dy);
  ctx.lineTo(x + dx - h * (ux - 0.5 * uy), y + dy - h * (uy + 0.5 * ux));
}

/** Mean disc radius in pixels (sets the widest chain and the arrow lengths). */
function meanRadiusPx(frame: FrameBuffers, n: number, t: Transform): number {
  if (n === 0) return 4;
  let s = 0;
  const step = Math.max(1, Math.floor(n / 200));
  let k = 0;
  for (let i = 0; i < n; i += step, k++) s += frame.discs[DISC_STRIDE * i + 2];
  return (s / k) * t.scale;
}

/** What the scene adds on top of its bodies, only when it has it: broken bonds and measurement circles. */
export interface Overlay {
  /** x, y (m), mode (0 tension, 1 shear) per broken bond. */
  cracks: ArrayLike<number>;
  crackCount: number;
  circles: readonly { centre: readonly [number, number]; radius: number }[];
  /** Applied loads: disc id, F_x, F_y (N) per loaded disc; each drawn as an arrow pressing on its disc. */
  loads: ArrayLike<number>;
  /** The disc the arrow keys move (a dashed ring in the highlight colour), or -1. */
  selected?: number;
  /** The domain x0, y0, x1, y1 (m) past which discs are taken out (a silo's outflow), or null: its edge is drawn. */
  removal?: readonly [number, number, number, number] | null;
  /** Each disc's clump id (-1: none; a clump's members are consecutive), or null: a clump is drawn as one body,
   *  its members joined centre to centre by a line. */
  clumps?: Int32Array | null;
}

/** The motion code of a clump's member in a frame (src/scenes/motion.ts MOTION_MEMBER): free, not ringed. */
const MEMBER = 4;

const NO_OVERLAY: Overlay = { cracks: [], crackCount: 0, circles: [], loads: [] };
/** The selected disc's ring: the colour-blind-safe yellow of the Okabe-Ito palette, dashed (never a wall's ring). */
const SELECTED = '#f0e442';

export function drawFrame(ctx: CanvasRenderingContext2D, t: Transform, frame: FrameBuffers, counts: Counts, options: ViewOptions, scales: Scales, dragged = -1, overlay: Overlay = NO_OVERLAY, drawn: Drawn = new Set()): Drawn {
  drawn.clear();
  const { width, height } = ctx.canvas;
  const th = options.theme;
  const dpr = options.dpr;
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = rgb(th.background);
  ctx.fillRect(0, 0, width, height);
  const d = frame.discs;
  const D = DISC_STRIDE;
  const meanR = meanRadiusPx(frame, counts.discs, t);
  const outline = Math.max(0.5, Math.min(1.5, meanR / 8)) * dpr * th.weight;

  // Discs: fill by the chosen quantity (small ones splatted, the rest one fill style per colour bucket); under force
  // chains the discs are drawn paler, so the chains read at a glance while the colours stay legible.
  const n = counts.discs;
  grow(n);
  const colourBuckets = options.colourBy === 'material' ? OKABE_ITO.length : TABLE_SIZE;
  let small = 0;
  let materials = 0, fixed = false;
  for (let i = 0; i < n; i++) {
    discKeys[i] = discColourKey(frame, i, options.colourBy, scales.colour);
    if (d[D * i + 2] * t.scale < SPLAT_RADIUS) small++;
    if (d[D * i + 8] !== 0 && d[D * i + 8] !== MEMBER) fixed = true;
  }
  if (options.colourBy === 'material') {
    for (let i = 0; i < n; i++) materials |= 1 << discKeys[i];
    for (let k = 0; k < OKABE_ITO.length; k++) if (materials & (1 << k)) drawn.add(`material:${k}`);
  } else if (n > 0) drawn.add('scale');
  if (fixed) drawn.add('fixed');
  else if (dragged >= 0) drawn.add('held');
  const fillAlpha = options.chains ? th.discAlphaUnderChains : 1;
  // Splatting pays once there are many small discs (it writes every pixel of the canvas once).
  const splat = small > SPLAT_FROM;
  if (splat) splatDiscs(ctx, t, d, n, packedColours(options.colourBy), th.background, fillAlpha, parseColour(th.discOutline), outline, 2 * dpr);
  sortByKey(discKeys, n, colourBuckets, discBucketStart, discOrder);
  ctx.globalAlpha = fillAlpha;
  for (let b = 0; b < colourBuckets; b++) {
    const first = discBucketStart[b], last = discBucketStart[b + 1];
    if (first === last) continue;
    ctx.fillStyle = keyColour(options.colourBy, b);
    for (let k = first; k < last; k++) {
      const o = D * discOrder[k];
      const px = t.offsetX + d[o] * t.scale, py = t.offsetY - d[o + 1] * t.scale, r = Math.max(d[o + 2] * t.scale, 0.5);
      if ((splat && r < SPLAT_RADIUS) || px + r < 0 || px - r > width || py + r < 0 || py - r > height) continue;
      // One small path per disc: a rasteriser draws a lone circle on its fast path, and a path of many circles
      // slower (software Skia: 10,000 small circles took 1.3 to 1.9 times as long in paths of 64).
      ctx.beginPath();
      ctx.arc(px, py, r, 0, 2 * Math.PI);
      ctx.fill();
    }
  }
  ctx.globalAlpha = 1;

  // Outlines and a radius line that shows the rotation, on discs wide enough to show them (over 2 CSS pixels).
  ctx.lineWidth = outline;
  ctx.strokeStyle = th.discOutline;
  {
    ctx.beginPath();
    let inPath = 0;
    for (let i = 0; i < n; i++) {
      const o = D * i;
      const px = t.offsetX + d[o] * t.scale, py = t.offsetY - d[o + 1] * t.scale, r = d[o + 2] * t.scale;
      if (r <= 2 * dpr || px + r < 0 || px - r > width || py + r < 0 || py - r > height) continue;
      const a = d[o + 3];
      // a splatted disc has its ring and its radius line already
      if (splat && r < SPLAT_RADIUS) continue;
      ctx.moveTo(px + r, py);
      ctx.arc(px, py, r, 0, 2 * Math.PI);
      ctx.moveTo(px, py);
      ctx.lineTo(px + r * Math.cos(a), py - r * Math.sin(a));
      if (++inPath === DISCS_PER_PATH) { ctx.stroke(); ctx.beginPath(); inPath = 0; }
    }
    if (inPath > 0) ctx.stroke();
  }

  // Fixed, prescribed and dragged discs get a ring in the wall colour.
  ctx.strokeStyle = th.wall;
  ctx.lineWidth = 2 * outline;
  ctx.beginPath();
  for (let i = 0; i < n; i++) {
    const o = D * i;
    if ((d[o + 8] === 0 || d[o + 8] === MEMBER) && i !== dragged) continue;
    const px = t.offsetX + d[o] * t.scale, py = t.offsetY - d[o + 1] * t.scale, r = Math.max(d[o + 2] * t.scale - outline, 0.5);
    ctx.moveTo(px + r, py);
    ctx.arc(px, py, r, 0, 2 * Math.PI);
  }
  ctx.stroke();
  const chosen = overlay.selected ?? -1;
  if (chosen >= 0 && chosen < n && chosen !== dragged) {
    const o = D * chosen;
    const px = t.offsetX + d[o] * t.scale, py = t.offsetY - d[o + 1] * t.scale, r = d[o + 2] * t.scale + 2 * outline;
    ctx.strokeStyle = SELECTED;
    ctx.lineWidth = 2.5 * outline;
    ctx.setLineDash([4 * outline, 3 * outline]);
    ctx.beginPath();
    ctx.arc(px, py, r, 0, 2 * Math.PI);
    ctx.stroke();
    ctx.setLineDash([]);
    drawn.add('selected');
  }

  // Clumps: one body, its members joined centre to centre in the outline colour.
  const clumps = overlay.clumps;
  if (clumps) {
    ctx.strokeStyle = th.discOutline;
    ctx.lineWidth = 2 * outline;
    ctx.beginPath();
    for (let i = 0; i + 1 < n; i++) {
      if (clumps[i] < 0 || clumps[i + 1] !== clumps[i]) continue;
      const o = D * i, q = D * (i + 1);
      ctx.moveTo(t.offsetX + d[o] * t.scale, t.offsetY - d[o + 1] * t.scale);
      ctx.lineTo(t.offsetX + d[q] * t.scale, t.offsetY - d[q + 1] * t.scale);
    }
    ctx.stroke();
    drawn.add('clump');
  }

  // Force chains: centre to centre, width in proportion to |F_n| (in CHAIN_BUCKETS widths, one stroke each);
  // compression and tension in their colours.
  if (options.chains && scales.chain > 0) {
    const c = frame.contacts;
    const C = CONTACT_STRIDE;
    const m = counts.contacts;
    const widest = Math.min(Math.max(1.2 * meanR, 2 * dpr), 10 * dpr) * Math.sqrt(th.weight);
    const compression = rgb(th.compression), tension = rgb(th.tension);
    growChains(m);
    // Key: colour (0 compression, 1 tension) * CHAIN_BUCKETS + width bucket; zero forces and chains thinner than
    // CHAIN_COVERAGE go to a bucket not drawn.
    const none = 2 * CHAIN_BUCKETS;
    for (let k = 0; k < m; k++) {
      const f = c[C * k + 4];
      chainKeys[k] = !chainShown(f, scales.chain, widest) ? none : (f > 0 ? 0 : CHAIN_BUCKETS) + chainBucket(f, scales.chain);
    }
    sortByKey(chainKeys, m, none + 1, chainBucketStart, chainOrder);
    if (chainBucketStart[CHAIN_BUCKETS] > 0) drawn.add('chain:compression');
    if (chainBucketStart[none] > chainBucketStart[CHAIN_BUCKETS]) drawn.add('chain:tension');
    for (let b = 0; b < none; b++) {
      const first = chainBucketStart[b], last = chainBucketStart[b + 1];
      if (first === last) continue;
      const w = Math.max(0.6 * dpr, (((b % CHAIN_BUCKETS) + 0.5) / CHAIN_BUCKETS) * widest);
      ctx.strokeStyle = b < CHAIN_BUCKETS ? compression : tension;
      ctx.lineWidth = w;
      ctx.lineCap = w < ROUND_CAP_WIDTH * dpr ? 'butt' : 'round';
      ctx.beginPath();
      for (let k = first; k < last; k++) {
        const o = C * chainOrder[k];
        ctx.moveTo(t.offsetX + c[o] * t.scale, t.offsetY - c[o + 1] * t.scale);
        ctx.lineTo(t.offsetX + c[o + 2] * t.scale, t.offsetY - c[o + 3] * t.scale);
      }
      ctx.stroke();
    }
    ctx.lineCap = 'butt';
  }

  // Walls.
  ctx.strokeStyle = th.wall;
  ctx.lineWidth = 3 * dpr * th.weight;
  ctx.lineCap = 'round';
  ctx.beginPath();
  const w = frame.walls;
  for (let k = 0; k < counts.walls; k++) {
    const o = WALL_STRIDE * k;
    ctx.moveTo(t.offsetX + w[o] * t.scale, t.offsetY - w[o + 1] * t.scale);
    ctx.lineTo(t.offsetX + w[o + 2] * t.scale, t.offsetY - w[o + 3] * t.scale);
  }
  ctx.stroke();
  ctx.lineCap = 'butt';
  if (counts.walls > 0) drawn.add('wall');

  // Broken bonds: a cross at each break point (tension and shear in the chains' colours), where the crack runs.
  if (overlay.crackCount > 0) {
    const size = Math.max(2 * dpr, 0.5 * meanR);
    ctx.lineWidth = 1.5 * dpr * th.weight;
    for (const mode of [0, 1]) {
      ctx.strokeStyle = rgb(mode === 0 ? th.tension : th.compression);
      ctx.beginPath();
      for (let k = 0; k < overlay.crackCount; k++) {
        if (overlay.cracks[3 * k + 2] !== mode) continue;
        drawn.add(mode === 0 ? 'break:tension' : 'break:shear');
        const px = t.offsetX + overlay.cracks[3 * k] * t.scale, py = t.offsetY - overlay.cracks[3 * k + 1] * t.scale;
        ctx.moveTo(px - size, py - size); ctx.lineTo(px + size, py + size);
        ctx.moveTo(px - size, py + size); ctx.lineTo(px + size, py - size);
      }
      ctx.stroke();
    }
  }

  // The removal domain's edge: long dashes, where discs leave the scene.
  const removal = overlay.removal;
  if (removal) {
    const [x0, y0, x1, y1] = removal;
    ctx.strokeStyle = th.wall;
    ctx.lineWidth = 1.5 * dpr * th.weight;
    ctx.setLineDash([12 * dpr, 6 * dpr]);
    ctx.strokeRect(t.offsetX + x0 * t.scale, t.offsetY - y1 * t.scale, (x1 - x0) * t.scale, (y1 - y0) * t.scale);
    ctx.setLineDash([]);
    drawn.add('removal');
  }

  // Measurement circles: dashed rings.
  if (overlay.circles.length > 0) {
    ctx.strokeStyle = th.wall;
    ctx.lineWidth = 1.5 * dpr * th.weight;
    ctx.setLineDash([6 * dpr, 4 * dpr]);
    ctx.beginPath();
    for (const c of overlay.circles) {
      const px = t.offsetX + c.centre[0] * t.scale, py = t.offsetY - c.centre[1] * t.scale, r = c.radius * t.scale;
      ctx.moveTo(px + r, py);
      ctx.arc(px, py, r, 0, 2 * Math.PI);
    }
    ctx.stroke();
    ctx.setLineDash([]);
    drawn.add('circle');
  }

  // Applied loads: an arrow along each load, two radii long, its head on the disc's edge (a tyre's pressure).
  if (overlay.loads.length > 0) {
    ctx.strokeStyle = th.force;
    ctx.lineWidth = 2 * dpr * th.weight;
    ctx.beginPath();
    for (let k = 0; k + 2 < overlay.loads.length; k += 3) {
      const i = overlay.loads[k];
      if (i >= counts.discs) continue;
      const fx = overlay.loads[k + 1], fy = overlay.loads[k + 2];
      const f = Math.sqrt(fx * fx + fy * fy);
      if (!(f > 0)) continue;
      const o = D * i, r = d[o + 2] * t.scale;
      const ux = fx / f, uy = -fy / f; // canvas y points down
      const tipX = t.offsetX + d[o] * t.scale - ux * r, tipY = t.offsetY - d[o + 1] * t.scale - uy * r;
      arrow(ctx, tipX - 2 * ux * r, tipY - 2 * uy * r, 2 * ux * r, 2 * uy * r, 5 * dpr * th.weight);
      drawn.add('load');
    }
    ctx.stroke();
  }

  // Arrows: the largest of the scale is three mean radii long.
  const head = 5 * dpr * th.weight;
  const vectors = (enabled: boolean, colour: string, field: number, scaleMax: number) => {
    if (!enabled || !(scaleMax > 0) || counts.discs === 0) return;
    drawn.add(field === 4 ? 'velocity' : 'force');
    const k = (3 * Math.max(meanR, 4 * dpr)) / scaleMax;
    ctx.strokeStyle = colour;
    ctx.lineWidth = 1.5 * dpr * th.weight;
    ctx.beginPath();
    for (let i = 0; i < counts.discs; i++) {
      const o = D * i;
      arrow(ctx, t.offsetX + d[o] * t.scale, t.offsetY - d[o + 1] * t.scale, d[o + field] * k, -d[o + field + 1] * k, head);
    }
    ctx.stroke();
  };
  vectors(options.velocity, th.velocity, 4, scales.velocity);
  vectors(options.force, th.force, 10, scales.force);
  return drawn;
}

/** Legend entries that come and go with the pointer (a held disc, the disc the arrow keys move). */
const TRANSIENT = new Set(['held', 'selected']);

/** Font size of the legend in CSS pixels: readable on a screen, and from the back row in projector mode. */
export function legendFont(options: ViewOptions): number {
  return (options.theme.weight > 1 ? 18 : 14) * options.dpr;
}

/** Height in device pixels of a legend band of `rows` rows (the transform leaves it free). */
export function legendBand(options: ViewOptions, rows = 1): number {
  const font = legendFont(options);
  return rows * 1.7 * font + 0.8 * font;
}

interface LegendEntry {
  /** The Drawn class this entry keys. */
  key: string;
  label: string;
  /** Width of the graphic before the label, in font sizes. */
  mark: number;
  draw: (x: number, y: number, font: number) => void;
}

/**
 * The legend, drawn on the canvas (a PNG of the view carries it): one entry for each class of thing the frame drew
 * (`drawn`), and nothing else: a colour bar or the materials present (swatches in the colour the discs are drawn
 * in, force chains' paleness included), force chains by sign, fixed and driven discs, walls, measurement circles,
 * broken bonds by mode, applied loads, velocity and force arrows. Entries flow left to right in rows across the top
 * of the view. Returns the keys and labels drawn, the steady rows (the caller fits the view below them; an entry
 * that comes and goes with the pointer, drawn last, does not count, so it never rescales the view) and the steady
 * entries' widths (device px: legendRowsFor tells the rows they take on a canvas of another width).
 */
export function drawLegend(ctx: CanvasRenderingContext2D, options: ViewOptions, scales: Scales, text: LegendText, drawn: Drawn): { keys: string[]; labels: string[]; rows: number; widths: number[] } {
  const th = options.theme;
  const font = legendFont(options);
  const s = font / 14;
  const line = 1.5 * options.dpr * th.weight;
  const textColour = rgb(th.text);
  const entries: LegendEntry[] = [];
  const fillAlpha = options.chains ? th.discAlphaUnderChains : 1;
  const stroke = (colour: string, width: number, dash: number[] = []) => { ctx.strokeStyle = colour; ctx.lineWidth = width; ctx.setLineDash(dash); };

  const map = mapFor(options.colourBy);
  if (map && drawn.has('scale')) {
    const [lo, hi] = colourRange(options.colourBy, scales.colour);
    const barW = 9;
    entries.push({
      key: 'scale', label: `${text.title}: ${text.number(lo)} … ${text.number(hi)}`, mark: barW,
      draw: (x, y, f) => {
        const colours = table(map);
        const w = barW * f - 0.4 * f, h = 0.8 * f;
        for (let k = 0; k < w; k++) {
          ctx.fillStyle = colours[Math.round((k / Math.max(1, w - 1)) * (TABLE_SIZE - 1))];
          ctx.fillRect(x + k, y + 0.1 * f, 1.5, h);
        }
        stroke(textColour, 1);
        ctx.strokeRect(x, y + 0.1 * f, w, h);
      },
    });
  } else {
    text.materials.slice(0, OKABE_ITO.length).forEach((name, k) => {
      if (!drawn.has(`material:${k}`)) return;
      entries.push({
        key: `material:${k}`, label: name, mark: 1.3,
        draw: (x, y, f) => {
          ctx.globalAlpha = fillAlpha;
          ctx.fillStyle = materialColour(k);
          ctx.beginPath();
          ctx.arc(x + 0.5 * f, y + 0.5 * f, 0.5 * f, 0, 2 * Math.PI);
          ctx.fill();
          ctx.globalAlpha = 1;
          stroke(th.discOutline, 1);
          ctx.stroke();
        },
      });
    });
  }
  const lineMark = (key: string, label: string, colour: string, width: number, dash: number[] = []) => entries.push({
    key, label, mark: 2.2,
    draw: (x, y, f) => {
      stroke(colour, width, dash);
      ctx.lineCap = dash.length ? 'butt' : 'round';
      ctx.beginPath();
      ctx.moveTo(x + 0.1 * f, y + 0.5 * f);
      ctx.lineTo(x + 1.8 * f, y + 0.5 * f);
      ctx.stroke();
      ctx.lineCap = 'butt';
    },
  });
  if (drawn.has('chain:compression')) lineMark('chain:compression', text.compression, rgb(th.compression), 4 * s * th.weight);
  if (drawn.has('chain:tension')) lineMark('chain:tension', text.tension, rgb(th.tension), 4 * s * th.weight);
  if (drawn.has('chain:compression') || drawn.has('chain:tension')) entries.push({ key: 'chain:scale', label: text.chains, mark: 0, draw: () => undefined });
  if (drawn.has('wall')) lineMark('wall', text.wall, th.wall, 3 * options.dpr * th.weight);
  const ring = (key: string, label: string) => entries.push({
    key, label, mark: 1.3,
    draw: (x, y, f) => {
      stroke(th.wall, 2 * line);
      ctx.beginPath();
      ctx.arc(x + 0.5 * f, y + 0.5 * f, 0.42 * f, 0, 2 * Math.PI);
      ctx.stroke();
    },
  });
  if (drawn.has('fixed')) ring('fixed', text.fixed);
  if (drawn.has('held')) ring('held', text.held);
  if (drawn.has('selected')) entries.push({
    key: 'selected', label: text.selected, mark: 1.3,
    draw: (x, y, f) => {
      stroke(SELECTED, 2 * line);
      ctx.setLineDash([0.25 * f, 0.18 * f]);
      ctx.beginPath();
      ctx.arc(x + 0.5 * f, y + 0.5 * f, 0.42 * f, 0, 2 * Math.PI);
      ctx.stroke();
      ctx.setLineDash([]);
    },
  });
  if (drawn.has('clump')) lineMark('clump', text.clump, th.discOutline, 2 * line);
  if (drawn.has('removal')) lineMark('removal', text.removal, th.wall, line, [0.5 * font, 0.25 * font]);
  if (drawn.has('circle')) entries.push({
    key: 'circle', label: text.circle, mark: 1.3,
    draw: (x, y, f) => {
      stroke(th.wall, line, [3 * options.dpr, 2 * options.dpr]);
      ctx.beginPath();
      ctx.arc(x + 0.5 * f, y + 0.5 * f, 0.45 * f, 0, 2 * Math.PI);
      ctx.stroke();
      ctx.setLineDash([]);
    },
  });
  const cross = (key: string, label: string, colour: string) => entries.push({
    key, label, mark: 1.3,
    draw: (x, y, f) => {
      stroke(colour, line);
      ctx.beginPath();
      ctx.moveTo(x + 0.15 * f, y + 0.15 * f); ctx.lineTo(x + 0.85 * f, y + 0.85 * f);
      ctx.moveTo(x + 0.15 * f, y + 0.85 * f); ctx.lineTo(x + 0.85 * f, y + 0.15 * f);
      ctx.stroke();
    },
  });
  if (drawn.has('break:tension')) cross('break:tension', text.breakTension, rgb(th.tension));
  if (drawn.has('break:shear')) cross('break:shear', text.breakShear, rgb(th.compression));
  const arrowMark = (key: string, label: string, colour: string) => entries.push({
    key, label, mark: 2.2,
    draw: (x, y, f) => {
      stroke(colour, 2 * options.dpr * th.weight);
      ctx.beginPath();
      arrow(ctx, x + 0.1 * f, y + 0.5 * f, 1.7 * f, 0, 0.5 * f);
      ctx.stroke();
    },
  });
  if (drawn.has('load')) arrowMark('load', text.load, th.force);
  if (drawn.has('velocity')) arrowMark('velocity', text.velocity, th.velocity);
  if (drawn.has('force')) arrowMark('force', text.force, th.force);

  // What lasts only while the user holds or has chosen a disc goes last: the rows before it are the legend's steady
  // rows, the ones the view is fitted below, so taking a disc does not rescale the view under the pointer.
  const passing = entries.filter((e) => TRANSIENT.has(e.key));
  entries.splice(0, entries.length, ...entries.filter((e) => !TRANSIENT.has(e.key)), ...passing);
  ctx.save();
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.font = `${font}px system-ui, sans-serif`;
  ctx.textBaseline = 'top';
  const pad = 0.5 * font, rowH = 1.7 * font;
  // lay out: entries flow in rows across the canvas
  const width = ctx.canvas.width;
  const widths = entries.map((e) => (e.mark > 0 ? (e.mark + 0.4) * font : 0) + ctx.measureText(e.label).width);
  const placed = flowLegend(widths, width, font).map((at, k) => ({ e: entries[k], ...at }));
  const steadyWidths = widths.filter((_w, k) => !TRANSIENT.has(entries[k].key));
  const rows = legendRowsFor(steadyWidths, width, font);
  const [br, bg, bb] = th.background;
  ctx.fillStyle = `rgba(${br}, ${bg}, ${bb}, 0.9)`;
  if (rows > 0) ctx.fillRect(0, 0, width, legendBand(options, rows));
  // a passing entry on a row of its own sits over the view, on a patch of the band's colour
  placed.forEach((p, k) => {
    if (p.row >= rows) ctx.fillRect(p.x - 0.3 * pad, pad + p.row * rowH - 0.2 * font, widths[k] + 0.6 * pad, rowH);
  });
  for (const { e, x: ex, row: r } of placed) {
    const y = pad + r * rowH;
    e.draw(ex, y + 0.1 * font, font);
    ctx.fillStyle = textColour;
    ctx.fillText(e.label, ex + (e.mark > 0 ? (e.mark + 0.4) * font : 0), y + 0.1 * font);
  }
  ctx.restore();
  return { keys: entries.map((e) => e.key), labels: entries.map((e) => e.label), rows, widths: steadyWidths };
}

/** Where the legend's entries go, flowing left to right in rows across a canvas `width` device px wide: each
 *  entry's x (device px) and row, from the entries' widths (device px, mark and label) and the legend's font. */
export function flowLegend(widths: readonly number[], width: number, font: number): { x: number; row: number }[] {
  const pad = 0.5 * font, gap = 1.1 * font;
  let x = pad, row = 0;
  return widths.map((w) => {
    if (x + w > width - pad && x > pad) { x = pad; row++; }
    const at = { x, row };
    x += w + gap;
    return at;
  });
}

/** The rows a legend of entries this wide (device px) takes on a canvas `width` device px wide: the page's
 *  layout weighs a view's width against the band its legend needs there. */
export function legendRowsFor(widths: readonly number[], width: number, font: number): number {
  const placed = flowLegend(widths, width, font);
  return placed.length === 0 ? 0 : placed[placed.length - 1].row + 1;
}
