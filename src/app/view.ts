/**
 * Drawing a frame: discs, walls, force chains, optional velocity and force arrows, and the legend, on a canvas
 * in device pixels (crisp on high-DPI screens: the caller sizes the canvas by devicePixelRatio and passes it as
 * `dpr`). Pure view: it reads the frame buffers (strides of worker/protocol.ts), the one model-to-pixel
 * transform and the legend scales the caller keeps; it computes no physics.
 */
import { CONTACT_STRIDE, DISC_STRIDE, WALL_STRIDE, type FrameBuffers } from '../../worker/protocol.ts';
import { colourTable, materialColour, rgb, tableIndex, type ColourMap, type Theme } from './colors.ts';
import { ticks } from './scale.ts';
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
  title: string;
  materials: string[];
  chains: string;
  compression: string;
  tension: string;
  fixed: string;
  /** One line per arrow kind shown, e.g. "velocity arrows: longest 0.2 m/s". */
  arrows: string[];
  number: (v: number) => string;
}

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

/** The colour of one disc (index i of the frame) under the options. */
export function discColour(frame: FrameBuffers, i: number, colourBy: ColourBy, scaleMax: number): string {
  const d = frame.discs, o = DISC_STRIDE * i;
  if (colourBy === 'material') return materialColour(d[o + 7]);
  const value = colourBy === 'speed' ? Math.hypot(d[o + 4], d[o + 5]) : colourBy === 'spin' ? d[o + 6] : d[o + 9];
  const [lo, hi] = colourRange(colourBy, scaleMax);
  return table(mapFor(colourBy)!)[tableIndex(value, lo, hi, TABLE_SIZE)];
}

/** Line width in device pixels of a force chain of normal force f (N). */
export function chainWidth(f: number, scaleMax: number, widest: number, dpr: number): number {
  if (!(scaleMax > 0)) return 0;
  return Math.max(0.6 * dpr, (Math.abs(f) / scaleMax) * widest);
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

export function drawFrame(ctx: CanvasRenderingContext2D, t: Transform, frame: FrameBuffers, counts: Counts, options: ViewOptions, scales: Scales, dragged = -1): void {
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

  // Discs: fill by the chosen quantity; a radius line shows the rotation.
  ctx.lineWidth = outline;
  ctx.strokeStyle = th.discOutline;
  // Under force chains the discs are drawn paler, so the chains read at a glance while the colours stay legible.
  const fillAlpha = options.chains ? th.discAlphaUnderChains : 1;
  for (let i = 0; i < counts.discs; i++) {
    const o = D * i;
    const px = t.offsetX + d[o] * t.scale, py = t.offsetY - d[o + 1] * t.scale, r = d[o + 2] * t.scale;
    if (px + r < 0 || px - r > width || py + r < 0 || py - r > height) continue;
    ctx.fillStyle = discColour(frame, i, options.colourBy, scales.colour);
    ctx.beginPath();
    ctx.arc(px, py, Math.max(r, 0.5), 0, 2 * Math.PI);
    ctx.globalAlpha = fillAlpha;
    ctx.fill();
    ctx.globalAlpha = 1;
    if (r > 2 * dpr) {
      const a = d[o + 3];
      ctx.moveTo(px, py);
      ctx.lineTo(px + r * Math.cos(a), py - r * Math.sin(a));
      ctx.stroke();
    }
    if (d[o + 8] !== 0 || i === dragged) {
      // Fixed, prescribed and dragged discs get a ring in the wall colour.
      ctx.save();
      ctx.strokeStyle = th.wall;
      ctx.lineWidth = 2 * outline;
      ctx.beginPath();
      ctx.arc(px, py, Math.max(r - outline, 0.5), 0, 2 * Math.PI);
      ctx.stroke();
      ctx.restore();
    }
  }

  // Force chains: centre to centre, width in proportion to |F_n|; compression and tension in their colours.
  if (options.chains && scales.chain > 0) {
    const c = frame.contacts;
    const C = CONTACT_STRIDE;
    const widest = Math.min(Math.max(1.2 * meanR, 2 * dpr), 10 * dpr) * Math.sqrt(th.weight);
    const compression = rgb(th.compression), tension = rgb(th.tension);
    ctx.lineCap = 'round';
    for (let k = 0; k < counts.contacts; k++) {
      const o = C * k;
      const f = c[o + 4];
      if (f === 0) continue;
      ctx.strokeStyle = f > 0 ? compression : tension;
      ctx.lineWidth = chainWidth(f, scales.chain, widest, dpr);
      ctx.beginPath();
      ctx.moveTo(t.offsetX + c[o] * t.scale, t.offsetY - c[o + 1] * t.scale);
      ctx.lineTo(t.offsetX + c[o + 2] * t.scale, t.offsetY - c[o + 3] * t.scale);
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

  // Arrows: the largest of the scale is three mean radii long.
  const head = 5 * dpr * th.weight;
  const vectors = (enabled: boolean, colour: string, field: number, scaleMax: number) => {
    if (!enabled || !(scaleMax > 0)) return;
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
}

/** Height in device pixels of the legend's band across the top of the view (the transform leaves it free). */
export function legendBand(options: ViewOptions): number {
  return 64 * options.dpr * options.theme.weight;
}

/**
 * The legend, one band across the top, drawn on the canvas so a PNG of the view carries it: the disc colouring
 * (a colour bar with ticks, or the material swatches), the force-chain scale and colours, and the arrow scales.
 */
export function drawLegend(ctx: CanvasRenderingContext2D, options: ViewOptions, scales: Scales, text: LegendText): void {
  const th = options.theme;
  const s = options.dpr * th.weight;
  const font = 12 * s;
  const pad = 8 * s;
  const barW = 150 * s, barH = 12 * s;
  const textColour = rgb(th.text);
  ctx.save();
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.font = `${font}px system-ui, sans-serif`;
  ctx.textBaseline = 'top';
  const [br, bg, bb] = th.background;
  ctx.fillStyle = `rgba(${br}, ${bg}, ${bb}, 0.9)`;
  ctx.fillRect(0, 0, ctx.canvas.width, legendBand(options));
  const row1 = pad, row2 = pad + font * 1.4;
  let x = pad;
  const label = (t: string, px: number, py: number) => { ctx.fillStyle = textColour; ctx.fillText(t, px, py); return ctx.measureText(t).width; };

  // 1. Disc colours.
  let width = label(text.title, x, row1);
  const map = mapFor(options.colourBy);
  if (map) {
    const [lo, hi] = colourRange(options.colourBy, scales.colour);
    const colours = table(map);
    for (let k = 0; k < barW; k++) {
      ctx.fillStyle = colours[Math.round((k / (barW - 1)) * (TABLE_SIZE - 1))];
      ctx.fillRect(x + k, row2, 1.5, barH);
    }
    ctx.strokeStyle = textColour;
    ctx.lineWidth = 1;
    ctx.strokeRect(x, row2, barW, barH);
    const marks = hi > lo ? ticks(lo, hi, 3) : [0];
    for (const v of marks) {
      const px = x + (hi > lo ? ((v - lo) / (hi - lo)) * barW : 0);
      ctx.fillStyle = textColour;
      ctx.fillRect(px, row2 + barH, 1 * s, 3 * s);
      const t = text.number(v);
      const lw = ctx.measureText(t).width;
      ctx.fillText(t, Math.min(Math.max(px - lw / 2, x), x + barW - lw), row2 + barH + 4 * s);
    }
    width = Math.max(width, barW);
  } else {
    let mx = x;
    text.materials.slice(0, 8).forEach((name, k) => {
      ctx.fillStyle = materialColour(k);
      ctx.fillRect(mx, row2, font, font);
      ctx.strokeStyle = th.discOutline;
      ctx.lineWidth = 1;
      ctx.strokeRect(mx, row2, font, font);
      mx += font * 1.4 + label(name, mx + font * 1.4, row2) + font;
    });
    width = Math.max(width, mx - x);
  }
  x += width + 3 * pad;

  // 2. Force chains.
  if (options.chains) {
    const w = label(text.chains, x, row1);
    let sx = x;
    for (const [t, colour] of [[text.compression, rgb(th.compression)], [text.tension, rgb(th.tension)]] as const) {
      ctx.strokeStyle = colour;
      ctx.lineWidth = 4 * s;
      ctx.beginPath();
      ctx.moveTo(sx, row2 + font / 2);
      ctx.lineTo(sx + 2 * font, row2 + font / 2);
      ctx.stroke();
      sx += 2.5 * font + label(t, sx + 2.5 * font, row2) + font;
    }
    x += Math.max(w, sx - x) + 3 * pad;
  }

  // 3. Arrow scales: bottom left, on their own background (the band may be full).
  if (text.arrows.length > 0) {
    const h = ctx.canvas.height;
    const lineH = font * 1.4;
    const boxH = lineH * text.arrows.length + pad;
    const boxW = Math.max(...text.arrows.map((t) => ctx.measureText(t).width)) + 2 * pad;
    ctx.fillStyle = `rgba(${br}, ${bg}, ${bb}, 0.9)`;
    ctx.fillRect(0, h - boxH, boxW, boxH);
    text.arrows.forEach((line, k) => label(line, pad, h - boxH + pad / 2 + k * lineH));
  }
  ctx.restore();
}
