/**
 * The speed-against-error study's pictures in the page (the "Speed against error" panel): each `img` marked
 * `data-plot-image="NAME.svg"` shows public/plots/NAME.svg in the page's language (the file itself in English, a
 * translated copy as a data: URL in Hungarian, src/app/i18n/plots-hu.ts), its alternative text the picture's own
 * title and what it plots.
 */
import type { Language } from './i18n/index.ts';
import { studySvgHu } from './i18n/plots-hu.ts';

const texts = new Map<string, Promise<string>>();

/** The first text of a picture: its title. */
function svgTitle(svg: string): string {
  return /<text\b[^>]*>([^<]*)<\/text>/.exec(svg)?.[1] ?? '';
}

export async function showStudyPlots(images: Iterable<HTMLImageElement>, language: Language, whatItPlots: string,
  source: { url(name: string): string; text(name: string): Promise<string> }): Promise<void> {
  await Promise.all([...images].map(async (img) => {
    const name = img.dataset.plotImage!;
    let text = texts.get(name);
    if (!text) { text = source.text(name); texts.set(name, text); }
    let svg: string;
    try { svg = await text; } catch { img.src = source.url(name); return; } // unreadable: the file as it is
    const shown = language === 'hu' ? studySvgHu(svg) : svg;
    img.src = language === 'hu' ? `data:image/svg+xml;charset=utf-8,${encodeURIComponent(shown)}` : source.url(name);
    img.alt = `${svgTitle(shown)}: ${whatItPlots}`;
  }));
}
