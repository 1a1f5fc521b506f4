/**
 * Live plots (uPlot): the energy ledger, the unbalanced force ratio (log scale) and the force on each wall and
 * platen, against simulation time, from the History rows; and a scene's stress-against-depth profiles. Redrawn a
 * few times a second, not per frame; a frozen plot keeps its picture while the history goes on recording.
 *
 * Built to be read from the back row: every axis has a title with its unit, the unit scaled to the data (a 0.4 ms
 * test ticks in µs, a 50 kN platen in kN; the chart is rebuilt when the range crosses a prefix), tick labels in
 * the page's language with enough digits to tell them apart, a log axis labelled by decades only (at most six),
 * a live readout of every series at the pointer, a ledger that shows only the terms the run has (a scene without
 * local damping has no "local damping" line), events marked on the time axis, and a PNG of each plot.
 * Pure presentation of the worker's numbers: the only arithmetic is the change of gravitational energy since the
 * first row, the magnitude of a wall's force and unit scaling.
 */
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import type { HistoryRow } from '../io/csv.ts';
import { OKABE_ITO } from './colors.ts';
import { format, type Language, type Strings } from './i18n/index.ts';
import { formatPlain, formatQuantity, logTickLabels, scaledUnit, tickLabels, type BaseUnit, type ScaledUnit } from './units.ts';

const MAX_WALL_SERIES = 8;

export type PlotId = 'energy' | 'ratio' | 'walls' | 'profiles' | 'deviator' | 'cycles';

/** What the page tells the plots at each (re)configuration. */
export interface PlotSettings {
  strings: Strings;
  language: Language;
  projector: boolean;
  /** Names of the walls, then of the platens, in the order of a history row's wallForces. */
  wallLabels: string[];
  wallCount: number;
  profiles: ProfileSpec[];
}

/** A mark on the time axis: an event of the run (a first break, the peak load, equilibrium). */
export interface PlotEvent { time: number; label: string }

interface PlotSpec {
  title: (s: Strings) => string;
  unit: BaseUnit;
  series: string[];
  log: boolean;
  /** Series shown even while zero (the others appear once the run gives them a value). */
  always: number;
  /** A plain explanation of a series (by index), shown as its legend entry's tooltip. */
  explain?: Record<number, string>;
  columns: (rows: HistoryRow[]) => (number | null)[][];
}

function energySpec(s: Strings): PlotSpec {
  return {
    title: (t) => t.axisEnergy, unit: 'J', log: false, always: 1, explain: { 7: s.residualExplained },
    series: [s.seriesKinetic, s.seriesGravitational, s.seriesStrain, s.seriesDashpot, s.seriesSlip, s.seriesLocal, s.seriesBoundary, s.seriesResidual],
    columns: (rows) => {
      const g0 = rows.find((r) => r.energy)?.energy?.gravitational ?? 0;
      const pick = (f: (e: NonNullable<HistoryRow['energy']>) => number) => rows.map((r) => (r.energy ? f(r.energy) : null));
      return [
        pick((e) => e.kinetic), pick((e) => e.gravitational - g0), pick((e) => e.strain), pick((e) => e.dashpot),
        pick((e) => e.slip), pick((e) => e.localDamping), pick((e) => e.boundaryWork), pick((e) => e.residual),
      ];
    },
  };
}

function ratioSpec(s: Strings): PlotSpec {
  return { title: (t) => t.axisRatio, unit: '', log: true, always: 1, series: [s.seriesRatio], columns: (rows) => [rows.map((r) => (r.ratio !== null && r.ratio > 0 ? r.ratio : null))] };
}

/** Walls first, then platens (groups of driven discs); a history row's wallForces holds them in that order. */
function wallSpec(labels: string[], wallCount: number): PlotSpec {
  const platenCount = labels.length - wallCount;
  const walls = Math.min(wallCount, MAX_WALL_SERIES);
  const platens = Math.min(platenCount, MAX_WALL_SERIES);
  const n = walls + platens;
  const offset = (k: number) => (k < walls ? k : wallCount + k - walls);
  return {
    title: (t) => t.axisForce, unit: 'N', log: false, always: n,
    series: Array.from({ length: n }, (_, k) => labels[offset(k)]),
    columns: (rows) => Array.from({ length: n }, (_, k) => rows.map((r) => Math.hypot(r.wallForces[2 * offset(k)] ?? 0, r.wallForces[2 * offset(k) + 1] ?? 0))),
  };
}

/** Font sizes (CSS px) of the axes: readable on a screen; larger in projector mode. */
function fonts(projector: boolean): { tick: string; label: string; px: number } {
  const px = projector ? 17 : 13;
  return { tick: `${px}px system-ui, sans-serif`, label: `600 ${px}px system-ui, sans-serif`, px };
}

/** A canvas to measure text with (one for the page). */
let measurer: CanvasRenderingContext2D | null = null;

/**
 * The y axis's title font: the axes' label font, smaller where the title is longer than the plot's height (a
 * chart of `height` CSS px less its x axis, its title and uPlot's padding), down to 0.6 of its size; uPlot draws
 * the title centred on the plot and clips what is longer (Hungarian at 1366x768: "energia (mJ)" 91 px along 80;
 * projector mode: "feszültség (kPa" for "feszültség (kPa)").
 */
function fittedTitleFont(title: string, f: ReturnType<typeof fonts>, height: number): string {
  measurer ??= typeof document === 'undefined' ? null : document.createElement('canvas').getContext('2d');
  if (!measurer) return f.label;
  measurer.font = f.label;
  const room = height - f.px * 4 - 18; // (measured: 80 px of plot in a 150 px chart of 13 px fonts)
  const width = measurer.measureText(title).width;
  if (width <= room) return f.label;
  return `600 ${Math.max(0.6 * f.px, Math.floor((10 * f.px * room) / width) / 10).toFixed(1)}px system-ui, sans-serif`;
}

/** What an axis is drawn with besides its title and tick labels: the grid's and ticks' stroke, an axis colour. */
type AxisStyle = { grid: { stroke: string; width: number }; stroke?: string; incrs?: number[] };

/** The x axis of a chart: its title, its tick labels, in the axes' fonts (`f`). */
function xAxis(title: string, f: ReturnType<typeof fonts>, style: AxisStyle, values: uPlot.Axis['values']): uPlot.Axis {
  const { grid, ...rest } = style;
  return { label: title, font: f.tick, labelFont: f.label, grid, ticks: grid, size: f.px * 2.4, labelSize: f.px * 1.6, space: f.px * 5, values, ...rest };
}

/** The y axis of a chart `height` CSS px tall: its title fitted to the plot's height (fittedTitleFont), ticks at
 *  least a line of text apart (1.8 font sizes), so a short plot still shows two or more. */
function yAxis(title: string, f: ReturnType<typeof fonts>, height: number, style: AxisStyle, values: uPlot.Axis['values']): uPlot.Axis {
  const { grid, ...rest } = style;
  return { label: title, font: f.tick, labelFont: fittedTitleFont(title, f, height), grid, ticks: grid, size: f.px * 4.2, labelSize: f.px * 1.6, space: f.px * 1.8, values, ...rest };
}

/** A font as uPlot keeps it after init ([font scaled to device px, size]), or as given (CSS px, scaled here), for
 *  measuring on its canvas. */
function drawnFont(font: unknown, fallback: string): string {
  if (Array.isArray(font)) return String(font[0]);
  return typeof font === 'string' ? font.replace(/(\d+(\.\d+)?)px/, (_, n: string) => `${Number(n) * uPlot.pxRatio}px`) : fallback;
}

/** A tick label as drawn (drawnTicks), with its extent along its axis in CSS px. */
export interface DrawnTick { axis: number; text: string; from: number; to: number }
/** An axis title as drawn (drawnTitles): its length in CSS px and the plot's extent along its axis. */
export interface DrawnTitle { axis: number; text: string; length: number; room: number }

/**
 * Each axis title as uPlot drew it: its length in CSS px (measured in the font it was drawn in) and the plot's
 * extent along that axis. For the page tests, which assert that every title fits.
 */
function drawnTitles(u: uPlot | null): DrawnTitle[] {
  if (!u) return [];
  const ctx = u.ctx;
  return u.axes.map((axis, k) => {
    const text = String(axis.label ?? '');
    ctx.save();
    ctx.font = drawnFont(axis.labelFont, ctx.font);
    const length = ctx.measureText(text).width / uPlot.pxRatio;
    ctx.restore();
    return { axis: k, text, length, room: (k === 0 ? u.bbox.width : u.bbox.height) / uPlot.pxRatio };
  });
}

function largest(columns: (number | null)[][]): number {
  let m = 0;
  for (const c of columns) for (const v of c) if (v !== null && Number.isFinite(v) && Math.abs(v) > m) m = Math.abs(v);
  return m;
}

/** Draws the events as dashed vertical lines with their labels, over the plot area (a uPlot draw hook). */
function drawEvents(u: uPlot, events: readonly PlotEvent[], font: string, colour: string): void {
  if (events.length === 0) return;
  const ctx = u.ctx;
  const { top, height, left, width } = u.bbox;
  ctx.save();
  ctx.strokeStyle = colour;
  ctx.fillStyle = colour;
  ctx.lineWidth = 1.5 * uPlot.pxRatio;
  ctx.setLineDash([5 * uPlot.pxRatio, 4 * uPlot.pxRatio]);
  ctx.font = font.replace(/(\d+)px/, (_, n: string) => `${Number(n) * uPlot.pxRatio * 0.85}px`);
  ctx.textBaseline = 'top';
  const lineH = Number(/(\d+(\.\d+)?)px/.exec(ctx.font)?.[1] ?? 12) * 1.2;
  for (const [k, e] of events.entries()) {
    const x = u.valToPos(e.time, 'x', true);
    if (!(x >= left && x <= left + width)) continue;
    ctx.beginPath();
    ctx.moveTo(x, top);
    ctx.lineTo(x, top + height);
    ctx.stroke();
    const w = ctx.measureText(e.label).width;
    // labels stagger down the plot, so two events close in time stay readable
    ctx.fillText(e.label, Math.min(x + 3 * uPlot.pxRatio, left + width - w), top + 2 * uPlot.pxRatio + (k % 3) * lineH);
  }
  ctx.restore();
}

/**
 * The tick labels uPlot drew on a chart's axes (its `_splits` and `_values` after a draw), each with its extent
 * along the axis in CSS px: the x axis's labels are centred on their ticks, the y axis's too (rotated text is not
 * used). For the page tests, which assert that no two labels overlap.
 */
function drawnTicks(u: uPlot | null): DrawnTick[] {
  if (!u) return [];
  const out: DrawnTick[] = [];
  const ctx = u.ctx;
  u.axes.forEach((axis, k) => {
    const internal = axis as uPlot.Axis & { _splits?: number[]; _values?: (string | number | null)[] };
    const splits = internal._splits ?? [], values = internal._values ?? [];
    ctx.save();
    ctx.font = drawnFont(axis.font, ctx.font);
    splits.forEach((v, i) => {
      const text = values[i] === null || values[i] === undefined ? '' : String(values[i]);
      if (text === '') return;
      const at = u.valToPos(v, k === 0 ? 'x' : 'y');
      const extent = k === 0 ? ctx.measureText(text).width / uPlot.pxRatio : Number(/(\d+(\.\d+)?)px/.exec(ctx.font)?.[1] ?? 12) / uPlot.pxRatio;
      out.push({ axis: k, text, from: at - extent / 2, to: at + extent / 2 });
    });
    ctx.restore();
  });
  return out;
}

/** Whether a chart has a finite value in any of its series (not the x values). */
function hasValues(u: uPlot | null): boolean {
  return u !== null && u.data.slice(1).some((column) => (column as (number | null | undefined)[]).some((v) => v !== null && v !== undefined && Number.isFinite(v)));
}

/** The whole decades around [min, max] (positive data), one decade at least; 1e-3 to 1 without data. */
export function decadeRange(min: number | null, max: number | null): [number, number] {
  if (min === null || max === null || !(min > 0) || !(max > 0) || !Number.isFinite(min) || !Number.isFinite(max)) return [1e-3, 1];
  let hi = Math.ceil(Math.log10(max) - 1e-9);
  // At most MAX_DECADES below the top: a ratio of 1e-29 (or a subnormal, whose power of ten underflows to 0 and
  // left uPlot building an array of no valid length) is round-off, not information; it stays below the axis.
  const lo = Math.max(Math.floor(Math.log10(min) + 1e-9), hi - MAX_DECADES);
  if (hi <= lo) hi = lo + 1;
  return [Number(`1e${lo}`), Number(`1e${hi}`)]; // the nearest doubles to the powers of ten (Math.pow(10, -4) is 1 ulp off)
}

/** The most decades a log axis spans (the unbalanced ratio: 1 down to 1e-12 is all a run can tell apart). */
export const MAX_DECADES = 12;

/** The legend shows the latest values while the pointer is off the plot (a live readout where it is on it): the
 *  numbers a reader wants without hovering, and the plot's text for a screen reader. */
function showLatest(u: uPlot, n: number): void {
  if (!(n > 0 && (u.cursor.idx === null || u.cursor.idx === undefined || u.cursor.left === undefined || u.cursor.left < 0))) return;
  // the last row with a value (a frame may carry no ledger: its row has none)
  let idx = n - 1;
  const has = (k: number) => u.data.slice(1).some((column) => { const v = (column as (number | null | undefined)[])[k]; return v !== null && v !== undefined && Number.isFinite(v); });
  while (idx > 0 && n - idx < 50 && !has(idx)) idx--;
  u.setLegend({ idx });
}

class Plot {
  private chart: uPlot | null = null;
  private xUnit: ScaledUnit = { symbol: 's', factor: 1 };
  private yUnit: ScaledUnit = { symbol: '', factor: 1 };
  /** Series (indices into spec.series) in the chart now. */
  private shown: number[] = [];
  private width = 300;
  private events: readonly PlotEvent[] = [];
  constructor(private readonly host: HTMLElement, private spec: PlotSpec, private settings: PlotSettings, private readonly height: number) {}

  get title(): string { return this.spec.title(this.settings.strings); }
  get canvas(): HTMLCanvasElement | null { return this.chart?.ctx.canvas ?? null; }
  get ticks(): DrawnTick[] { return drawnTicks(this.chart); }
  get titles(): DrawnTitle[] { return drawnTitles(this.chart); }
  /** Whether any series has a value to draw (an empty sandbox has no ratio). */
  get hasData(): boolean { return hasValues(this.chart); }
  /** The axes' labels as drawn, for the page tests (no two may overlap). */
  get axisTitles(): string[] { return [this.xTitle(), this.yTitle()]; }

  private xTitle(): string { return `${this.settings.strings.plotTime} (${this.xUnit.symbol})`; }
  private yTitle(): string { return this.yUnit.symbol ? `${this.title} (${this.yUnit.symbol})` : this.title; }

  private build(): void {
    this.chart?.destroy();
    this.host.replaceChildren();
    const { language, projector } = this.settings;
    const f = fonts(projector);
    const line = projector ? 3 : 1.75;
    const axisColour = projector ? '#000' : '#1b232b';
    const grid = { stroke: projector ? '#bbb' : '#e3e6ea', width: 1 };
    const readout = (v: number | null) => (v === null || !Number.isFinite(v) ? '–' : this.spec.log ? formatPlain(v, language, 2) : formatQuantity(v, this.spec.unit, language, 3));
    const opts: uPlot.Options = {
      width: this.width, height: this.height,
      // a log axis spans whole decades (at least one), so it always has decade ticks to label, however narrow the data
      scales: { x: { time: false }, y: this.spec.log ? { distr: 3, range: (_u, min, max) => decadeRange(min, max) } : {} },
      legend: { live: true },
      cursor: { drag: { x: true, y: false }, points: { size: projector ? 9 : 7 } },
      series: [
        { label: this.xTitle(), value: (_u, v) => (v === null ? '–' : formatQuantity(v, 's', language, 4)) },
        ...this.shown.map((k) => ({
          label: this.spec.series[k], stroke: OKABE_ITO[(k + (this.spec.log ? 4 : 0)) % OKABE_ITO.length], width: line, spanGaps: false,
          value: (_u: uPlot, v: number | null) => readout(v),
        })),
      ],
      axes: [
        xAxis(this.xTitle(), f, { grid, stroke: axisColour }, (_u, splits) => tickLabels(splits, this.xUnit, language)),
        yAxis(this.yTitle(), f, this.height, { grid, stroke: axisColour },
          (_u, splits) => (this.spec.log ? logTickLabels(splits, 6, language) : tickLabels(splits, this.yUnit, language))),
      ],
      // the legend's latest values are set after uPlot's own draw, which resets it to the (absent) pointer's
      hooks: { draw: [(u) => drawEvents(u, this.events, f.tick, projector ? '#000' : '#555'), (u) => showLatest(u, u.data[0]?.length ?? 0)] },
    };
    this.chart = new uPlot(opts, [[], ...this.shown.map(() => [])] as uPlot.AlignedData, this.host);
    this.host.dataset.series = String(this.shown.length);
    const rows = this.host.querySelectorAll<HTMLElement>('.u-legend .u-series');
    this.shown.forEach((k, i) => {
      const text = this.spec.explain?.[k];
      if (text !== undefined && rows[i + 1]) { rows[i + 1].title = text; rows[i + 1].classList.add('explained'); }
    });
  }

  reconfigure(spec: PlotSpec, settings: PlotSettings, width: number): void {
    this.spec = spec;
    this.settings = settings;
    this.width = width;
    this.shown = Array.from({ length: Math.min(spec.always, spec.series.length) }, (_, k) => k);
    this.xUnit = { symbol: 's', factor: 1 };
    this.yUnit = scaledUnit(0, spec.unit);
    this.build();
  }

  setEvents(events: readonly PlotEvent[]): void {
    this.events = events;
    if (!this.chart) return;
    this.chart.redraw(false, false);
    showLatest(this.chart, this.chart.data[0]?.length ?? 0);
  }

  update(rows: HistoryRow[]): void {
    if (!this.chart) return;
    const columns = this.spec.columns(rows);
    // A series joins once it is non-zero (model only what the scene has): a ledger term the run never books stays out.
    const scale = largest(columns);
    const shown = columns.map((_, k) => k).filter((k) => k < this.spec.always || this.shown.includes(k) || columns[k].some((v) => v !== null && Math.abs(v) > 1e-9 * scale));
    const time = rows.length > 0 ? rows[rows.length - 1].time : 0;
    const xUnit = scaledUnit(time, 's');
    const yUnit = this.spec.log ? this.yUnit : scaledUnit(largest(shown.map((k) => columns[k])), this.spec.unit);
    if (shown.length !== this.shown.length || xUnit.symbol !== this.xUnit.symbol || yUnit.symbol !== this.yUnit.symbol) {
      this.shown = shown;
      this.xUnit = xUnit;
      this.yUnit = yUnit;
      this.build();
    }
    this.chart!.setData([rows.map((r) => r.time), ...this.shown.map((k) => columns[k])] as uPlot.AlignedData);
    showLatest(this.chart!, rows.length);
  }

  resize(width: number): void {
    this.width = width;
    this.chart?.setSize({ width, height: this.height });
  }
}

/** A scene's depth profiles as the page receives them (worker/protocol.ts, `ready`). */
export interface ProfileSpec {
  name: string;
  stress: 'xx' | 'yy' | 'xy';
  depths: number[];
  points: string[][];
  reference: { label: string; values: number[] } | null;
}

const COMPONENT = { xx: 0, xy: 1, yy: 3 } as const;
type Measured = readonly { name: string; stress: readonly number[] }[];

/**
 * Stress against depth (scene `profiles`): per profile, the mean of each point's measurement circles at the latest
 * frame, and its reference curve (dashed), against depth. Only in a scene with profiles. It keeps the last
 * measurements, so a rebuild (a language, projector mode) while paused redraws them instead of going blank.
 */
/** A chart of its own axes (not against time): its canvas, drawn ticks and data for the page, and its width. */
abstract class OwnChart {
  protected chart: uPlot | null = null;
  protected width = 300;
  protected settings: PlotSettings | null = null;
  protected stressUnit: ScaledUnit = { symbol: 'Pa', factor: 1 };
  constructor(protected readonly host: HTMLElement, protected readonly height: number) {}

  get canvas(): HTMLCanvasElement | null { return this.chart?.ctx.canvas ?? null; }
  get ticks(): DrawnTick[] { return drawnTicks(this.chart); }
  get titles(): DrawnTitle[] { return drawnTitles(this.chart); }
  get hasData(): boolean { return hasValues(this.chart); }

  resize(width: number): void {
    this.width = width;
    this.chart?.setSize({ width, height: this.height });
  }

  /** A rebuild's start: the old chart gone, then the settings, fonts, line width and grid to draw with (null
   *  before the first configure). */
  protected restart(): { settings: PlotSettings; f: ReturnType<typeof fonts>; line: number; grid: { stroke: string; width: number } } | null {
    this.chart?.destroy();
    this.chart = null;
    this.host.replaceChildren();
    const settings = this.settings;
    if (!settings) return null;
    const projector = settings.projector;
    return { settings, f: fonts(projector), line: projector ? 3 : 1.75, grid: { stroke: projector ? '#bbb' : '#e3e6ea', width: 1 } };
  }
}

class ProfilePlot extends OwnChart {
  private depths: number[] = [];
  private profiles: ProfileSpec[] = [];
  private last: Measured = [];

  configure(settings: PlotSettings, width: number): void {
    this.settings = settings;
    this.width = width;
    this.profiles = settings.profiles;
    this.depths = [...new Set(this.profiles.flatMap((p) => p.depths))].sort((a, b) => a - b);
    const refs = this.profiles.flatMap((p) => p.reference?.values ?? []);
    this.stressUnit = scaledUnit(refs.length > 0 ? Math.max(...refs.map(Math.abs)) : 1e3, 'Pa');
    this.build();
    if (this.last.length > 0) this.update(this.last);
  }

  private build(): void {
    const start = this.restart();
    if (!start || this.profiles.length === 0) return;
    const { settings, f, line, grid } = start;
    const { strings, language, projector } = settings;
    const depthUnit = scaledUnit(Math.max(...this.depths, 0), 'm');
    const series: uPlot.Series[] = [{ label: `${strings.plotDepth} (${depthUnit.symbol})`, value: (_u, v) => (v === null ? '–' : formatQuantity(v, 'm', language, 3)) }];
    const readout = (_u: uPlot, v: number | null) => (v === null ? '–' : formatQuantity(v * this.stressUnit.factor, 'Pa', language, 3));
    this.profiles.forEach((p, k) => {
      const stroke = OKABE_ITO[k % OKABE_ITO.length];
      series.push({ label: format(strings.seriesProfile, { name: p.name }), stroke, width: line, points: { show: true, size: projector ? 10 : 7 }, spanGaps: true, value: readout });
      if (p.reference) series.push({ label: format(strings.seriesProfileReference, { name: p.name, label: p.reference.label }), stroke, width: line, dash: [6, 4], spanGaps: true, value: readout });
    });
    const stressTitle = `${strings.axisStress} (${this.stressUnit.symbol})`;
    this.chart = new uPlot({
      width: this.width, height: this.height,
      scales: { x: { time: false } },
      // the reference curves' swatches dashed as their lines are (a measured series and its reference share a colour)
      legend: { live: true, markers: { dash: (_u, k) => (series[k]?.dash ? 'dashed' : 'solid') } },
      series,
      axes: [
        xAxis(series[0].label as string, f, { grid }, (_u, s) => tickLabels(s, depthUnit, language)),
        yAxis(stressTitle, f, this.height, { grid }, (_u, s) => tickLabels(s, { symbol: '', factor: 1 }, language)),
      ],
      hooks: { draw: [(u) => showLatest(u, u.data[0]?.length ?? 0)] },
    }, [this.depths, ...series.slice(1).map(() => this.depths.map(() => null))] as uPlot.AlignedData, this.host);
  }

  update(measurements: Measured): void {
    if (measurements.length === 0) return;
    this.last = measurements;
    if (!this.chart) return;
    const stress = new Map(measurements.map((m) => [m.name, m.stress]));
    const factor = this.stressUnit.factor;
    const columns: (number | null)[][] = [];
    for (const p of this.profiles) {
      const c = COMPONENT[p.stress];
      const at = (depth: number, values: (k: number) => number | null) => {
        const k = p.depths.indexOf(depth);
        return k < 0 ? null : values(k);
      };
      columns.push(this.depths.map((depth) => at(depth, (k) => {
        const names = p.points[k];
        let sum = 0;
        for (const n of names) { const s = stress.get(n); if (!s) return null; sum += s[c]; }
        return sum / names.length / factor;
      })));
      if (p.reference) columns.push(this.depths.map((depth) => at(depth, (k) => p.reference!.values[k] / factor)));
    }
    this.chart.setData([this.depths, ...columns] as uPlot.AlignedData);
    showLatest(this.chart, this.depths.length);
  }

  clear(): void { this.last = []; }
}

/**
 * A biaxial test's deviator stress against its axial strain (src/app/biaxial.ts reads them off the frames): one
 * line, strain in per cent along x, the stress in a unit scaled to its largest value (kPa for sand).
 */
class DeviatorPlot extends OwnChart {
  private last: { strain: number[]; deviator: number[] } = { strain: [], deviator: [] };

  configure(settings: PlotSettings, width: number): void {
    this.settings = settings;
    this.width = width;
    this.build();
    this.update(this.last.strain, this.last.deviator);
  }

  private build(): void {
    const start = this.restart();
    if (!start) return;
    const { settings, f, grid } = start;
    const { strings, language, projector } = settings;
    const percent = { symbol: '', factor: 0.01 };
    const strainTitle = strings.axisAxialStrain, stressTitle = `${strings.axisDeviator} (${this.stressUnit.symbol})`;
    this.chart = new uPlot({
      width: this.width, height: this.height,
      scales: { x: { time: false } },
      legend: { live: true },
      cursor: { points: { size: projector ? 9 : 7 } },
      series: [
        { label: strainTitle, value: (_u, v) => (v === null ? '–' : `${formatPlain(100 * v, language, 3)} %`) },
        { label: strings.seriesDeviator, stroke: OKABE_ITO[5], width: projector ? 3 : 1.75, value: (_u, v) => (v === null ? '–' : formatQuantity(v * this.stressUnit.factor, 'Pa', language, 3)) },
      ],
      axes: [
        xAxis(strainTitle, f, { grid }, (_u, splits) => tickLabels(splits, percent, language)),
        yAxis(stressTitle, f, this.height, { grid }, (_u, splits) => tickLabels(splits, { symbol: '', factor: 1 }, language)),
      ],
      hooks: { draw: [(u) => showLatest(u, u.data[0]?.length ?? 0)] },
    }, [[], []], this.host);
  }

  update(strain: number[], deviator: number[]): void {
    this.last = { strain, deviator };
    if (!this.chart) return;
    const unit = scaledUnit(largest([deviator]), 'Pa');
    if (unit.symbol !== this.stressUnit.symbol) { this.stressUnit = unit; this.build(); }
    this.chart!.setData([strain, deviator.map((v) => v / this.stressUnit.factor)] as uPlot.AlignedData);
    showLatest(this.chart!, strain.length);
  }

  clear(): void { this.last = { strain: [], deviator: [] }; }
}

/** A staged run's stage end (worker/protocol.ts StageEnd): the loaded discs' mean vertical displacement (m). */
export interface CycleEnd { stage: number; loaded: boolean; displacement: number }

/** Per pass (a stage that ends with the loads on): its number, the displacement under load, and after the rest that
 * follows it (null until it ends); stage ends before the first pass are not plotted. */
export function cycleColumns(ends: readonly CycleEnd[]): [number[], (number | null)[], (number | null)[]] {
  const pass: number[] = [], loaded: (number | null)[] = [], rest: (number | null)[] = [];
  for (const e of ends) {
    if (e.loaded) { pass.push(pass.length + 1); loaded.push(e.displacement); rest.push(null); }
    else if (pass.length > 0 && rest[rest.length - 1] === null) rest[rest.length - 1] = e.displacement;
  }
  return [pass, loaded, rest];
}

/**
 * Repeated loading (scene view.plots "cycles", src/lab/repeated-load.ts): the loaded discs' mean vertical
 * displacement at the end of each pass (a stage that ends with the loads on) and of the rest after it (the loads
 * off: what the road keeps, the permanent deformation), against the pass number. Points, not time: one per stage.
 */
class CyclesPlot extends OwnChart {
  private ends: CycleEnd[] = [];

  configure(settings: PlotSettings, width: number): void {
    this.settings = settings;
    this.width = width;
    this.build();
  }

  private columns() { return cycleColumns(this.ends); }

  private build(): void {
    const start = this.restart();
    if (!start) return;
    const { settings, f, line, grid } = start;
    const { strings, language, projector } = settings;
    const [pass, loaded, rest] = this.columns();
    const unit = scaledUnit(largest([loaded, rest]) || 1e-3, 'm');
    // a value not there yet is a pass or a rest still running: the legend says when it comes, not "–"
    const readout = (pending: string) => (_u: uPlot, v: number | null) => (v === null ? pending : formatQuantity(v, 'm', language, 3));
    const points = { show: true, size: projector ? 10 : 7 };
    this.chart = new uPlot({
      width: this.width, height: this.height,
      // the passes from 0 to the last (at least 4), so the axis has its ticks before the first pass ends
      scales: { x: { time: false, range: (_u, _min, max) => [0, Math.max(4, max ?? 0) + 0.5] } },
      legend: { live: true },
      series: [
        { label: strings.axisPass, value: (_u, v) => (v === null ? '–' : formatPlain(v, language)) },
        { label: strings.seriesUnderLoad, stroke: OKABE_ITO[5], width: line, points, spanGaps: true, value: readout(strings.pendingPass) },
        { label: strings.seriesAfterRest, stroke: OKABE_ITO[4], width: line, points, spanGaps: true, value: readout(strings.pendingRest) },
      ],
      axes: [
        xAxis(strings.axisPass, f, { grid, incrs: [1, 2, 5, 10, 20, 50, 100] }, (_u, s) => s.map((v) => formatPlain(v, language))),
        yAxis(`${strings.axisDisplacement} (${unit.symbol})`, f, this.height, { grid }, (_u, s) => tickLabels(s, unit, language)),
      ],
      hooks: { draw: [(u) => showLatest(u, u.data[0]?.length ?? 0)] },
    }, [pass, loaded, rest] as uPlot.AlignedData, this.host);
    this.unit = unit.symbol;
  }

  private unit = '';

  /** New stage ends from a frame; the chart is rebuilt when the unit's prefix changes. */
  add(ends: readonly CycleEnd[]): void {
    if (ends.length === 0) return;
    for (const e of ends) this.ends.push(e);
    if (!this.chart) return;
    const [pass, loaded, rest] = this.columns();
    if (scaledUnit(largest([loaded, rest]) || 1e-3, 'm').symbol !== this.unit) { this.build(); return; }
    this.chart.setData([pass, loaded, rest] as uPlot.AlignedData);
    showLatest(this.chart, pass.length);
  }

  clear(): void { this.ends = []; if (this.settings) this.build(); }
}

/**
 * A plot as a picture: its title, the chart's canvas (axes and lines) and its legend keys, on white, at the
 * canvas's device resolution. Resolves null when the plot has no chart.
 */
export function plotPicture(title: string, chart: HTMLCanvasElement | null, legend: { label: string; colour: string }[]): Promise<Blob | null> {
  if (!chart) return Promise.resolve(null);
  const r = uPlot.pxRatio;
  const pad = 10 * r, titleH = 26 * r, rowH = 22 * r;
  const out = document.createElement('canvas');
  const ctx0 = out.getContext('2d')!;
  ctx0.font = `${14 * r}px system-ui, sans-serif`;
  // legend keys flow in rows under the chart
  let x = pad, rows = 1;
  const placed = legend.map((l) => {
    const w = 24 * r + ctx0.measureText(l.label).width + 16 * r;
    if (x + w > chart.width + pad && x > pad) { x = pad; rows++; }
    const at = { ...l, x, row: rows - 1 };
    x += w;
    return at;
  });
  out.width = chart.width + 2 * pad;
  out.height = titleH + chart.height + rows * rowH + 2 * pad;
  const ctx = out.getContext('2d')!;
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, out.width, out.height);
  ctx.fillStyle = '#000';
  ctx.textBaseline = 'top';
  ctx.font = `600 ${16 * r}px system-ui, sans-serif`;
  ctx.fillText(title, pad, pad);
  ctx.drawImage(chart, pad, pad + titleH);
  ctx.font = `${14 * r}px system-ui, sans-serif`;
  for (const l of placed) {
    const y = pad + titleH + chart.height + l.row * rowH + 4 * r;
    ctx.fillStyle = l.colour;
    ctx.fillRect(l.x, y + 4 * r, 18 * r, 4 * r);
    ctx.fillStyle = '#000';
    ctx.fillText(l.label, l.x + 24 * r, y);
  }
  return new Promise((resolve) => out.toBlob(resolve, 'image/png'));
}

export class Plots {
  frozen = false;
  private readonly plots: Record<Exclude<PlotId, 'profiles' | 'deviator' | 'cycles'>, Plot>;
  private readonly profiles: ProfilePlot;
  private readonly deviator: DeviatorPlot;
  private readonly cycles: CyclesPlot;
  private settings: PlotSettings;

  constructor(hosts: Record<PlotId, HTMLElement>, settings: PlotSettings, private readonly widthOf: () => number) {
    this.settings = settings;
    const height = 150;
    this.profiles = new ProfilePlot(hosts.profiles, 190);
    this.deviator = new DeviatorPlot(hosts.deviator, height);
    this.cycles = new CyclesPlot(hosts.cycles, 190);
    this.plots = {
      energy: new Plot(hosts.energy, energySpec(settings.strings), settings, height),
      ratio: new Plot(hosts.ratio, ratioSpec(settings.strings), settings, height),
      walls: new Plot(hosts.walls, wallSpec(settings.wallLabels, settings.wallCount), settings, height),
    };
    this.rebuild();
  }

  /** Rebuilds the charts: a new scene, a new language, new wall names, projector fonts and line widths. */
  configure(settings: Partial<PlotSettings>): void {
    this.settings = { ...this.settings, ...settings };
    this.rebuild();
  }

  private rebuild(): void {
    const w = this.widthOf();
    const s = this.settings;
    this.plots.energy.reconfigure(energySpec(s.strings), s, w);
    this.plots.ratio.reconfigure(ratioSpec(s.strings), s, w);
    this.plots.walls.reconfigure(wallSpec(s.wallLabels, s.wallCount), s, w);
    this.profiles.configure(s, w);
    this.deviator.configure(s, w);
    this.cycles.configure(s, w);
  }

  /** A new scene: the profiles', the deviator curve's and the stage ends' last values go. */
  clear(): void { this.profiles.clear(); this.deviator.clear(); this.cycles.clear(); }

  /** A staged run's stage ends (the "cycles" plot); recorded while frozen too, as the history is. */
  addCycles(ends: readonly CycleEnd[]): void { this.cycles.add(ends); }

  /** A biaxial test's curve so far (strain, -; deviator stress, Pa). */
  updateDeviator(strain: number[], deviator: number[]): void {
    if (this.frozen) return;
    this.deviator.update(strain, deviator);
  }

  /** The depth profiles from the latest frame's measurement circles. */
  updateProfiles(measurements: Measured): void {
    if (this.frozen || this.settings.profiles.length === 0) return;
    this.profiles.update(measurements);
  }

  update(rows: HistoryRow[], force = false): void {
    if (this.frozen && !force) return;
    this.plots.energy.update(rows);
    this.plots.ratio.update(rows);
    if (this.settings.wallLabels.length > 0) this.plots.walls.update(rows);
  }

  setEvents(events: readonly PlotEvent[]): void {
    for (const p of Object.values(this.plots)) p.setEvents(events);
  }

  /** The chart canvas of a plot (for its PNG) and its axis titles (for the tests). */
  private of(id: PlotId): { canvas: HTMLCanvasElement | null; hasData: boolean; ticks: DrawnTick[]; titles: DrawnTitle[] } {
    return id === 'profiles' ? this.profiles : id === 'deviator' ? this.deviator : id === 'cycles' ? this.cycles : this.plots[id];
  }

  canvasOf(id: PlotId): HTMLCanvasElement | null {
    return this.of(id).canvas;
  }

  hasData(id: PlotId): boolean {
    return this.of(id).hasData;
  }

  ticksOf(id: PlotId): DrawnTick[] {
    return this.of(id).ticks;
  }

  titlesOf(id: PlotId): DrawnTitle[] {
    return this.of(id).titles;
  }

  axisTitles(id: Exclude<PlotId, 'profiles' | 'deviator' | 'cycles'>): string[] {
    return this.plots[id].axisTitles;
  }

  resize(): void {
    const w = this.widthOf();
    for (const p of Object.values(this.plots)) p.resize(w);
    this.profiles.resize(w);
    this.deviator.resize(w);
    this.cycles.resize(w);
  }
}
