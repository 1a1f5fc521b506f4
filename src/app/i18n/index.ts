/**
 * The page's languages: one table of strings per language (en.ts, hu.ts), a `format` for `{name}` placeholders,
 * numbers written the language's way (Hungarian uses a decimal comma), and `applyStrings`, which fills every
 * element marked `data-i18n="key"` (its text) or `data-i18n-title="key"` / `data-i18n-aria="key"` (attributes)
 * with textContent and setAttribute only: no markup is ever built from strings.
 */
import { en, type StringKey, type Strings } from './en.ts';
import { hu } from './hu.ts';

export type Language = 'en' | 'hu';
export const LANGUAGES: Record<Language, Strings> = { en, hu };
export type { StringKey, Strings };

export function isLanguage(s: unknown): s is Language {
  return s === 'en' || s === 'hu';
}

export function format(template: string, values: Record<string, string | number> = {}): string {
  return template.replace(/\{(\w+)\}/g, (whole, key: string) => (key in values ? String(values[key]) : whole));
}

/** A number to `digits` significant figures, exponent form outside [1e-3, 1e5), in the language's decimal mark. */
export function formatNumber(v: number, language: Language, digits = 4): string {
  if (!Number.isFinite(v)) return '–';
  const a = Math.abs(v);
  let s: string;
  if (v === 0) s = '0';
  else if (a < 1e-3 || a >= 1e5) s = v.toExponential(digits - 1).replace('e+', 'e');
  else s = String(Number(v.toPrecision(digits)));
  return language === 'hu' ? s.replace('.', ',') : s;
}

export interface Translatable {
  querySelectorAll(selector: string): ArrayLike<{ textContent: string | null; getAttribute(n: string): string | null; setAttribute(n: string, v: string): void }>;
}

export function applyStrings(root: Translatable, strings: Strings): void {
  const get = (key: string | null) => (key !== null && key in strings ? strings[key as StringKey] : null);
  const texts = root.querySelectorAll('[data-i18n]');
  for (let i = 0; i < texts.length; i++) {
    const s = get(texts[i].getAttribute('data-i18n'));
    if (s !== null) texts[i].textContent = s;
  }
  const titles = root.querySelectorAll('[data-i18n-title]');
  for (let i = 0; i < titles.length; i++) {
    const s = get(titles[i].getAttribute('data-i18n-title'));
    if (s !== null) titles[i].setAttribute('title', s);
  }
  const arias = root.querySelectorAll('[data-i18n-aria]');
  for (let i = 0; i < arias.length; i++) {
    const s = get(arias[i].getAttribute('data-i18n-aria'));
    if (s !== null) arias[i].setAttribute('aria-label', s);
  }
}
