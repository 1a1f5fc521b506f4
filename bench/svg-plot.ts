/**
 * The benchmarks' plot writer: a log-log plot of error against cost as a standalone SVG (no library), one polyline
 * per series with its points labelled, a legend, and optional horizontal bands (a seed-to-seed spread, a 1 % bar).
 * A point with an error of 0 (a setting equal to the reference) is drawn at the plot's floor.
 */

export interface PlotPoint { cost: number; error: number; label: string }
export interface PlotSeries { name: string; points: PlotPoint[] }
export interface PlotLine { value: number; label: string; colour: string }

const COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#17becf'];

export function svgPlot(title: string, series: PlotSeries[], options: { xLabel: string; yLabel: string; lines?: PlotLine[]; note?: string }): string {
  const w = 600, h = 340, left = 70, right = 175, top = 30, bottom = 50;
  const all = series.flatMap((s) => s.points).filter((p) => p.cost > 0 && Number.isFinite(p.error));
  const positive = all.map((p) => p.error).concat((options.lines ?? []).map((l) => l.value)).filter((e) => e > 0);
  const xs = all.map((p) => Math.log10(p.cost));
  const x0 = Math.floor(Math.min(...xs)), x1 = Math.max(Math.ceil(Math.max(...xs)), x0 + 1);
  const y1 = Math.max(Math.ceil(Math.log10(Math.max(...positive, 1e-6))), -5);
  const y0 = Math.min(Math.floor(Math.log10(Math.min(...positive, 1))), y1 - 1);
  const floor = y0; // where an error of 0 is drawn
  const px = (v: number) => left + ((v - x0) / (x1 - x0)) * (w - left - right);
  const py = (v: number) => top + (1 - (Math.max(v, floor) - y0) / (y1 - y0)) * (h - top - bottom);
  const ly = (e: number) => (e > 0 ? Math.log10(e) : floor);
  const parts: string[] = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${w}" height="${h}" viewBox="0 0 ${w} ${h}" font-family="sans-serif" font-size="11">`,
    `<rect width="${w}" height="${h}" fill="white"/>`,
    `<text x="${(w - right + left) / 2}" y="18" text-anchor="middle" font-size="13">${escape(title)}</text>`,
  ];
  for (let e = x0; e <= x1; e++) parts.push(`<line x1="${px(e)}" y1="${top}" x2="${px(e)}" y2="${h - bottom}" stroke="#ddd"/><text x="${px(e)}" y="${h - bottom + 15}" text-anchor="middle">1e${e}</text>`);
  for (let e = y0; e <= y1; e++) parts.push(`<line x1="${left}" y1="${py(e)}" x2="${w - right}" y2="${py(e)}" stroke="#ddd"/><text x="${left - 6}" y="${py(e) + 4}" text-anchor="end">${e === floor ? `≤1e${e}` : `1e${e}`}</text>`);
  parts.push(`<text x="${(w - right + left) / 2}" y="${h - 12}" text-anchor="middle">${escape(options.xLabel)}</text>`);
  parts.push(`<text x="14" y="${h / 2}" text-anchor="middle" transform="rotate(-90 14 ${h / 2})">${escape(options.yLabel)}</text>`);
  for (const line of options.lines ?? []) {
    if (!(line.value > 0)) continue;
    const y = py(Math.log10(line.value));
    parts.push(`<line x1="${left}" y1="${y}" x2="${w - right}" y2="${y}" stroke="${line.colour}" stroke-dasharray="5 3"/><text x="${w - right - 4}" y="${y - 4}" text-anchor="end" fill="${line.colour}">${escape(line.label)}</text>`);
  }
  series.forEach((s, k) => {
    const colour = COLOURS[k % COLOURS.length];
    const pts = s.points.filter((p) => p.cost > 0 && Number.isFinite(p.error));
    parts.push(`<polyline fill="none" stroke="${colour}" stroke-width="1.5" points="${pts.map((p) => `${px(Math.log10(p.cost)).toFixed(1)},${py(ly(p.error)).toFixed(1)}`).join(' ')}"/>`);
    for (const p of pts) parts.push(`<circle cx="${px(Math.log10(p.cost)).toFixed(1)}" cy="${py(ly(p.error)).toFixed(1)}" r="3" fill="${colour}"/><text x="${(px(Math.log10(p.cost)) + 5).toFixed(1)}" y="${(py(ly(p.error)) - 5).toFixed(1)}" fill="${colour}" font-size="9">${escape(p.label)}</text>`);
    parts.push(`<line x1="${w - right + 12}" y1="${top + 10 + 16 * k}" x2="${w - right + 30}" y2="${top + 10 + 16 * k}" stroke="${colour}" stroke-width="2"/><text x="${w - right + 34}" y="${top + 14 + 16 * k}">${escape(s.name)}</text>`);
  });
  if (options.note) parts.push(`<text x="${w - right + 12}" y="${h - bottom}" font-size="9" fill="#555">${escape(options.note)}</text>`);
  parts.push('</svg>');
  return parts.join('\n');
}

function escape(text: string): string {
  return text.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
}

/** A linear plot of lines against x (the pavement's profiles and its cycles), with optional error bars (a spread)
 * and dashed series, a legend at the right. */
export function svgLines(title: string, xLabel: string, xs: number[], series: { label: string; colour: string; y: number[]; spread?: number[]; dashed?: boolean }[], yLabel = 'kPa'): string {
  const w = 560, h = 320, left = 60, right = 150, top = 30, bottom = 45;
  const all = series.flatMap((s) => s.y.map((v, k) => [v - (s.spread?.[k] ?? 0), v + (s.spread?.[k] ?? 0)]).flat());
  const y0 = Math.min(0, ...all), y1 = Math.max(0, ...all), x0 = Math.min(...xs), x1 = Math.max(...xs);
  const px = (v: number) => left + ((v - x0) / (x1 - x0 || 1)) * (w - left - right);
  const py = (v: number) => top + (1 - (v - y0) / (y1 - y0 || 1)) * (h - top - bottom);
  const parts = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${w}" height="${h}" viewBox="0 0 ${w} ${h}" font-family="sans-serif" font-size="11">`,
    `<rect width="${w}" height="${h}" fill="white"/>`, `<text x="${(w - right + left) / 2}" y="18" text-anchor="middle" font-size="13">${title}</text>`,
    `<line x1="${left}" y1="${py(0)}" x2="${w - right}" y2="${py(0)}" stroke="#999"/>`,
    `<text x="${(w - right + left) / 2}" y="${h - 10}" text-anchor="middle">${xLabel}</text>`,
    `<text x="14" y="${h / 2}" text-anchor="middle" transform="rotate(-90 14 ${h / 2})">${yLabel}</text>`,
    `<text x="${left - 4}" y="${py(y1) + 4}" text-anchor="end">${y1.toPrecision(3)}</text><text x="${left - 4}" y="${py(y0) + 4}" text-anchor="end">${y0.toPrecision(3)}</text>`,
    `<text x="${left}" y="${h - bottom + 14}" text-anchor="middle">${x0.toFixed(2)}</text><text x="${w - right}" y="${h - bottom + 14}" text-anchor="middle">${x1.toFixed(2)}</text>`,
  ];
  series.forEach((s, q) => {
    if (s.spread) s.y.forEach((v, k) => parts.push(`<line x1="${px(xs[k])}" y1="${py(v - s.spread![k])}" x2="${px(xs[k])}" y2="${py(v + s.spread![k])}" stroke="${s.colour}" opacity="0.5"/>`));
    parts.push(`<polyline fill="none" stroke="${s.colour}" stroke-width="1.5"${s.dashed ? ' stroke-dasharray="5 3"' : ''} points="${s.y.map((v, k) => `${px(xs[k])},${py(v)}`).join(' ')}"/>`);
    parts.push(`<line x1="${w - right + 10}" y1="${top + 10 + 16 * q}" x2="${w - right + 30}" y2="${top + 10 + 16 * q}" stroke="${s.colour}" stroke-width="2"${s.dashed ? ' stroke-dasharray="5 3"' : ''}/><text x="${w - right + 34}" y="${top + 14 + 16 * q}">${s.label}</text>`);
  });
  parts.push('</svg>');
  return parts.join('\n');
}
