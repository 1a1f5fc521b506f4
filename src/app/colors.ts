/**
 * Colour maps and themes of the view. Continuous maps are piecewise-linear through published control points:
 * viridis (speed; perceptually uniform, colour-blind safe), a blue-white-red diverging map (spin, signed) and
 * inferno-like "heat" (stress; from a visible plum, not black). Materials use the Okabe-Ito palette (distinct for common colour blindness).
 * Colours are "rgb(r, g, b)" strings for the canvas.
 */

export type Rgb = [number, number, number];

const VIRIDIS: Rgb[] = [[68, 1, 84], [72, 40, 120], [62, 74, 137], [49, 104, 142], [38, 130, 142], [31, 158, 137], [53, 183, 121], [109, 205, 89], [180, 222, 44], [253, 231, 37]];
/** Inferno from 0.2 on: its first fifth (near black) hid the least stressed discs on the dark view. */
const HEAT: Rgb[] = [[66, 10, 104], [101, 21, 110], [159, 42, 99], [212, 72, 66], [245, 125, 21], [250, 193, 39], [252, 255, 164]];
const DIVERGING: Rgb[] = [[33, 102, 172], [103, 169, 207], [209, 229, 240], [247, 247, 247], [253, 219, 199], [239, 138, 98], [178, 24, 43]];

export const OKABE_ITO: string[] = ['#E69F00', '#56B4E9', '#009E73', '#F0E442', '#0072B2', '#D55E00', '#CC79A7', '#999999'];

export type ColourMap = 'viridis' | 'heat' | 'diverging';
const MAPS: Record<ColourMap, Rgb[]> = { viridis: VIRIDIS, heat: HEAT, diverging: DIVERGING };

/** The colour at u in [0, 1] (clamped; NaN gives the low end). */
export function sampleMap(map: ColourMap, u: number): Rgb {
  const stops = MAPS[map];
  const x = Number.isFinite(u) ? Math.min(1, Math.max(0, u)) * (stops.length - 1) : 0;
  const k = Math.min(stops.length - 2, Math.floor(x));
  const f = x - k;
  const a = stops[k], b = stops[k + 1];
  return [Math.round(a[0] + (b[0] - a[0]) * f), Math.round(a[1] + (b[1] - a[1]) * f), Math.round(a[2] + (b[2] - a[2]) * f)];
}

export function rgb(c: Rgb): string {
  return `rgb(${c[0]}, ${c[1]}, ${c[2]})`;
}

/** A lookup table of `n` colour strings over [0, 1], so drawing a disc costs an index, not an interpolation. */
export function colourTable(map: ColourMap, n = 256): string[] {
  return Array.from({ length: n }, (_, k) => rgb(sampleMap(map, k / (n - 1))));
}

/** Index into a table of n entries for value v on the scale [lo, hi]. */
export function tableIndex(v: number, lo: number, hi: number, n: number): number {
  if (!(hi > lo) || !Number.isFinite(v)) return 0;
  const k = Math.round(((v - lo) / (hi - lo)) * (n - 1));
  return k < 0 ? 0 : k > n - 1 ? n - 1 : k;
}

export function materialColour(index: number): string {
  return OKABE_ITO[((index % OKABE_ITO.length) + OKABE_ITO.length) % OKABE_ITO.length];
}

/** WCAG relative luminance of an sRGB colour (0 black .. 1 white), for contrast checks. */
export function luminance(c: Rgb): number {
  const lin = (v: number) => { const s = v / 255; return s <= 0.03928 ? s / 12.92 : Math.pow((s + 0.055) / 1.055, 2.4); };
  return 0.2126 * lin(c[0]) + 0.7152 * lin(c[1]) + 0.0722 * lin(c[2]);
}

export function contrastRatio(a: Rgb, b: Rgb): number {
  const la = luminance(a), lb = luminance(b);
  return (Math.max(la, lb) + 0.05) / (Math.min(la, lb) + 0.05);
}

export interface Theme {
  background: Rgb;
  text: Rgb;
  discOutline: string;
  wall: string;
  compression: Rgb;
  tension: Rgb;
  velocity: string;
  force: string;
  /** Multiplies line widths and legend text. */
  weight: number;
  /** Opacity of disc fills while force chains are drawn over them. */
  discAlphaUnderChains: number;
}

/** The classroom screen: a dark field, as PhET's sims use, light outlines. */
export const SCREEN: Theme = {
  background: [22, 30, 46], text: [235, 240, 245], discOutline: 'rgba(200, 212, 224, 0.4)', wall: '#e8edf2',
  compression: [255, 64, 48], tension: [77, 184, 255], velocity: '#7CFC00', force: '#ffd400', weight: 1, discAlphaUnderChains: 0.45,
};

/** Projector: white field, black outlines, saturated dark lines, thicker strokes; every line against the field
 *  at a contrast of at least 4.5 (WCAG AA; tests/app-view.test.ts). */
export const PROJECTOR: Theme = {
  background: [255, 255, 255], text: [0, 0, 0], discOutline: '#000000', wall: '#000000',
  compression: [180, 0, 0], tension: [0, 60, 200], velocity: '#006400', force: '#6a0dad', weight: 1.6, discAlphaUnderChains: 0.6,
};
