/**
 * Numbers as a reader in the back row reads them: in the page's language (Intl.NumberFormat: "0,5" and "1 875" in
 * Hungarian, "0.5" and "1,875" in English) and in a unit scaled to the range (µs, ms, kN, MPa), so a plot of a
 * 0.4 ms event ticks "0 100 200 300 400 µs", not "0 0 0 0.001". Pure functions; the page and its tests use them.
 */
import type { Language } from './i18n/index.ts';

/** The locale of each page language for Intl (digit grouping, decimal mark). */
export const LOCALES: Record<Language, string> = { en: 'en-GB', hu: 'hu-HU' };

/** A base unit and the SI prefixes the page may put on it (in a reader's order of familiarity). */
export type BaseUnit = 's' | 'N' | 'J' | 'Pa' | 'm' | 'm/s' | 'N/m' | '';

const PREFIXES: { symbol: string; factor: number }[] = [
  { symbol: 'n', factor: 1e-9 }, { symbol: 'µ', factor: 1e-6 }, { symbol: 'm', factor: 1e-3 }, { symbol: '', factor: 1 },
  { symbol: 'k', factor: 1e3 }, { symbol: 'M', factor: 1e6 }, { symbol: 'G', factor: 1e9 },
];

/** Prefixes in use per unit: time stays in seconds above 1 s (no ks), stress and stiffness go up to G. */
const ALLOWED: Record<BaseUnit, string[]> = {
  s: ['n', 'µ', 'm', ''], N: ['µ', 'm', '', 'k', 'M', 'G'], J: ['n', 'µ', 'm', '', 'k', 'M', 'G'], Pa: ['', 'k', 'M', 'G'],
  m: ['µ', 'm', ''], 'm/s': ['µ', 'm', ''], 'N/m': ['', 'k', 'M', 'G'], '': [''],
};

export interface ScaledUnit {
  /** e.g. "ms", "kN", "MPa"; "" for a pure number */
  symbol: string;
  /** value in base units = shown value x factor */
  factor: number;
}

/** The unit for values up to `magnitude` (base units): the largest allowed prefix that keeps it at or above 1. */
export function scaledUnit(magnitude: number, unit: BaseUnit): ScaledUnit {
  const allowed = PREFIXES.filter((p) => ALLOWED[unit].includes(p.symbol));
  const m = Math.abs(magnitude);
  let pick = allowed.find((p) => p.factor === 1) ?? allowed[0];
  if (m > 0 && Number.isFinite(m)) {
    pick = allowed[0];
    // 0.999.. counts as 1 of the larger unit: a range rounded up to 1 s reads "1 s", not "1,000 ms"
    for (const p of allowed) if (m >= p.factor * (1 - 1e-9)) pick = p;
  }
  return { symbol: unit === '' ? '' : pick.symbol + unit, factor: pick.factor };
}

const FORMATS = new Map<string, Intl.NumberFormat>();
function numberFormat(language: Language, options: Intl.NumberFormatOptions): Intl.NumberFormat {
  const key = `${language}|${JSON.stringify(options)}`;
  let f = FORMATS.get(key);
  if (!f) { f = new Intl.NumberFormat(LOCALES[language], options); FORMATS.set(key, f); }
  return f;
}

/** Fraction digits that tell ticks `step` apart (a step of 0.25 needs 2, of 20 needs 0); at most 6. */
export function decimalsFor(step: number): number {
  if (!(step > 0) || !Number.isFinite(step)) return 0;
  for (let d = 0; d < 6; d++) {
    const scaled = step * Math.pow(10, d);
    if (Math.abs(scaled - Math.round(scaled)) < 1e-6 * Math.max(1, scaled)) return d;
  }
  return 6;
}

/**
 * Tick labels for a linear axis: the values divided by the unit's factor, all with the same number of decimals,
 * enough to tell neighbours apart. `splits` are the tick values in base units (uPlot's).
 */
export function tickLabels(splits: readonly number[], unit: ScaledUnit, language: Language): string[] {
  const shown = splits.map((v) => v / unit.factor);
  let step = Infinity;
  for (let k = 1; k < shown.length; k++) {
    const d = Math.abs(shown[k] - shown[k - 1]);
    if (d > 0 && d < step) step = d;
  }
  const decimals = decimalsFor(Number.isFinite(step) ? Number(step.toPrecision(6)) : 1);
  const f = numberFormat(language, { minimumFractionDigits: decimals, maximumFractionDigits: decimals });
  return shown.map((v) => (Number.isFinite(v) ? f.format(Math.abs(v) < 1e-12 * (Number.isFinite(step) ? step : 1) ? 0 : v) : ''));
}

const SUPERSCRIPT: Record<string, string> = { '-': '⁻', 0: '⁰', 1: '¹', 2: '²', 3: '³', 4: '⁴', 5: '⁵', 6: '⁶', 7: '⁷', 8: '⁸', 9: '⁹' };

/** 10 to an integer power, as a reader writes it: 10⁻³. */
export function powerOfTen(exponent: number): string {
  if (exponent === 0) return '1';
  if (exponent === 1) return '10';
  return `10${String(exponent).split('').map((c) => SUPERSCRIPT[c] ?? c).join('')}`;
}

/**
 * Labels of a log axis (base 10): decades only, and of those at most `most` (every second, fifth, ... decade when
 * the range is wide), so labels never pile on each other; the other ticks get ''.
 */
export function logTickLabels(splits: readonly number[], most = 6, language: Language = 'en'): string[] {
  const exponents = splits.map((v) => (v > 0 ? Math.log10(v) : NaN));
  const decades = exponents.filter((e) => Number.isFinite(e) && Math.abs(e - Math.round(e)) < 1e-9).map(Math.round);
  if (decades.length < 2) {
    // less than a decade in view: label the 1, 2 and 5 multiples, so the axis still reads (0.02 0.05 0.1)
    const all = splits.map((v) => (v > 0 ? formatPlain(v, language, 2) : ''));
    const nice = splits.map((v, k) => {
      const mantissa = v > 0 ? Number((v / Math.pow(10, Math.floor(Math.log10(v) + 1e-9))).toPrecision(6)) : 0;
      return mantissa === 1 || mantissa === 2 || mantissa === 5 ? all[k] : '';
    });
    // two labels at least: every tick when fewer of them fall on 1, 2 or 5
    return nice.filter((t) => t !== '').length >= 2 ? nice : all;
  }
  // every k-th of the decades among the ticks (uPlot may already have thinned them), at most `most` of them
  const every = Math.max(1, Math.ceil(decades.length / most));
  const keep = new Set(decades.filter((_, i) => i % every === 0));
  return exponents.map((e) => {
    if (!Number.isFinite(e) || Math.abs(e - Math.round(e)) > 1e-9) return '';
    const k = Math.round(e);
    return keep.has(k) ? powerOfTen(k) : '';
  });
}

/** A value with its scaled unit to `digits` significant figures: "3.25 kN", "77 µs", "0,154 ms". */
export function formatQuantity(v: number, unit: BaseUnit, language: Language, digits = 3): string {
  if (!Number.isFinite(v)) return '–';
  const u = scaledUnit(v, unit);
  const scaled = Math.abs(v / u.factor);
  // beyond the prefixes (2.78e-25 J is no number of nJ a reader can count): a power of ten of the base unit
  if (v !== 0 && (scaled < 1e-3 || scaled >= 1e6)) {
    const text = formatPlain(v, language, digits);
    return unit ? `${text} ${unit}` : text;
  }
  const f = numberFormat(language, { maximumSignificantDigits: digits });
  const text = f.format(v / u.factor);
  return u.symbol ? `${text} ${u.symbol}` : text;
}

/** A plain number in the language's format to `digits` significant figures (counts: grouped digits). */
export function formatPlain(v: number, language: Language, digits = 4): string {
  if (!Number.isFinite(v)) return '–';
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-4 || a >= 1e9)) {
    const [mantissa, exponent] = v.toExponential(digits - 1).split('e');
    return `${numberFormat(language, { maximumSignificantDigits: digits }).format(Number(mantissa))}·${powerOfTen(Number(exponent))}`;
  }
  return numberFormat(language, { maximumSignificantDigits: digits }).format(v);
}

/**
 * A speed factor as a reader says it: "real time", "10x", "1/2,000" (simulated seconds per wall second),
 * rounded to 2 significant figures.
 */
export function formatFactor(rate: number, language: Language): string {
  if (!(rate > 0) || !Number.isFinite(rate)) return '–';
  const f = numberFormat(language, { maximumSignificantDigits: 2 });
  if (rate >= 0.95) return `${f.format(rate)}×`;
  return `1/${f.format(Number((1 / rate).toPrecision(2)))}`;
}
