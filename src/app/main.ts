/**
 * The classroom page: starts the engine's worker, turns the controls into commands (worker/protocol.ts), draws
 * the frames it gets back, keeps the plotted histories and the frames recorded for VTK, and writes the files the
 * user asks for (src/io/). It computes no physics: every number it shows comes from the worker. User text (scene
 * names, descriptions, error messages) reaches the page through textContent only.
 */
import type { FrameBuffers, FrameStats, FromWorker, LiveParameters, ParameterChange, ToWorker } from '../../worker/protocol.ts';
import { historyCsv, particlesCsv, type HistoryRow } from '../io/csv.ts';
import { snapshotFromFrame } from '../io/from-engine.ts';
import type { FrameSnapshot } from '../io/snapshot.ts';
import { vtkSeries } from '../io/vtk.ts';
import { zipFiles } from '../io/zip.ts';
import { PROJECTOR, SCREEN, type Theme } from './colors.ts';
import { download, fileStem } from './download.ts';
import { History } from './history.ts';
import { applyStrings, format, formatNumber, isLanguage, LANGUAGES, type Language, type StringKey, type Strings } from './i18n/index.ts';
import { plotPicture, Plots, type DrawnTick, type DrawnTitle, type PlotId, type PlotSettings } from './plots.ts';
import { formatFactor, formatPlain, formatQuantity } from './units.ts';
import { CONTACT_STRIDE, DISC_STRIDE, speedRate, WALL_STRIDE, type RunEvent } from '../../worker/protocol.ts';
import { frameAt, ReplayBuffer, type ReplayFrame } from './replay.ts';
import { renderStages, type StageItem } from './stages.ts';
import type { Json } from '../io/merge-patch.ts';
import type { CheckResult } from '../verify/checks.ts';
import type { PlatenRole, WallRole } from '../scenes/wall-roles.ts';
import { nextScaleMax } from './scale.ts';
import { biaxialWalls, DeviatorCurve } from './biaxial.ts';
import { PRESETS } from './scenes.ts';
import { Dial } from './dial.ts';
import { keepOffline, plotImage, plotText, presetText, startEngineWorker } from './platform.ts';
import { showStudyPlots } from './study-plots.ts';
import { TEACHER_SOURCES, teacherNotes, type Span } from './teachers.ts';
import { labelHu, MATERIALS_HU, SCENES_HU } from './i18n/scenes-hu.ts';
import { messageHu } from './i18n/errors-hu.ts';
import { decodeFragment, encodeFragment, MAX_FRAGMENT_CHARS, MAX_LINK_SCENE_CHARS, ShareError } from './share.ts';
import { fitTransform, followDiscs, toModel, viewBounds, withOutflow, type Bounds, type Transform } from './transform.ts';
import { drawFrame, drawLegend, legendBand, legendFont, legendRowsFor, type ColourBy, type Drawn, type Scales, type ViewOptions } from './view.ts';

// ---------------------------------------------------------------- elements
const $ = <T extends HTMLElement>(id: string) => {
  const e = document.getElementById(id);
  if (!e) throw new Error(`the page lacks #${id}`);
  return e as T;
};
const canvas = $<HTMLCanvasElement>('view');
const ctx = canvas.getContext('2d', { alpha: false })!;
const picker = $<HTMLSelectElement>('scene-picker');
const playButton = $<HTMLButtonElement>('play');
const stepButton = $<HTMLButtonElement>('step');
const replayButton = $<HTMLButtonElement>('replay');
const replayBanner = $<HTMLParagraphElement>('replay-banner');
const stagesPanel = $<HTMLElement>('stages-panel');
const stagesList = $<HTMLOListElement>('stages-list');
/** A staged run's stages (ready.stages) and the one running (frame stats.stage). */
let stages: StageItem[] = [];
let stageNow = -1;
const showStages = () => renderStages(stagesPanel, stagesList, stages, stageNow, strings, language);
$('next-stage').addEventListener('click', () => send({ type: 'nextStage' }));
const errorBox = $<HTMLDivElement>('error');
const warningBox = $<HTMLDivElement>('warning');
const stability = $<HTMLDivElement>('stability');
const stabilityText = $<HTMLParagraphElement>('stability-text');
const stabilityFix = $<HTMLButtonElement>('stability-fix');
const stabilityDetail = $<HTMLParagraphElement>('stability-detail');
const clockBox = $<HTMLDivElement>('clock');
const eventLog = $<HTMLParagraphElement>('event-log');
const stepSize = $<HTMLSelectElement>('step-size');
const stage = $<HTMLElement>('stage');
const statsList = $<HTMLDListElement>('stats');
const circleStats = $<HTMLDListElement>('circle-stats');
const colourBy = $<HTMLSelectElement>('colour-by');
const showChains = $<HTMLInputElement>('show-chains');
const showVelocity = $<HTMLInputElement>('show-velocity');
const showForce = $<HTMLInputElement>('show-force');
const projector = $<HTMLInputElement>('projector');
const languageSelect = $<HTMLSelectElement>('language');
const materialSelect = $<HTMLSelectElement>('p-material');
const vtkCount = $<HTMLParagraphElement>('vtk-count');

// ---------------------------------------------------------------- state
const storedLanguage = (() => { try { return localStorage.getItem('dem2d.language'); } catch { return null; } })();
let language: Language = isLanguage(storedLanguage) ? storedLanguage : navigator.language.toLowerCase().startsWith('hu') ? 'hu' : 'en';
let strings: Strings = LANGUAGES[language];
let scene: Extract<FromWorker, { type: 'ready' }> | null = null;
let parameters: LiveParameters | null = null;
let bounds: Bounds = [0, 0, 1, 1];
let transform: Transform = fitTransform(bounds, 1, 1);
let dpr = 1;
/** Broken bonds so far (x, y, mode per break), for the canvas. */
const cracks: number[] = [];
let held: { buffers: FrameBuffers; discCount: number; contactCount: number; wallCount: number; stats: FrameStats } | null = null;
let handBack: FrameBuffers | null = null;
let drawPending = false;
let playing = false;
let framesSeen = 0;
/** Frames drawn by requestAnimationFrame since the page opened (read by the page benchmark through the hook). */
let framesDrawn = 0;
/** The force chains' keys the legend drew last (the inspection hook's `chainKeys`). */
let chainKeys: string[] = [];
/** Milliseconds spent in those draws (the same hook). */
let drawMilliseconds = 0;
/** Milliseconds from asking the worker for a frame (`next`) to receiving it, summed, and the frames received; and
 *  milliseconds in the frame handler (stats, history, recorders): the page benchmark tells from them whether the
 *  worker or the page paces the frames. */
let waitMilliseconds = 0, framesReceived = 0, frameHandlerMilliseconds = 0;
/** Of that wait, the milliseconds until the worker posted the frame (its stats' postedAt; the rest is delivery). */
let workerMilliseconds = 0;
/** Milliseconds in the plots' updates (uPlot's redraws, a few times a second), summed (the page benchmark's part). */
let plotMilliseconds = 0;
/** When the stats panel was last written (performance.now, ms), and how often while playing. */
let statsShownAt = 0;
const STATS_EVERY_MS = 100;
let askedAt = 0;
let lastPlotUpdate = 0;
/** The history's last row at the plots' last update (paused, a newer one updates them at once). */
let lastPlotRow: HistoryRow | undefined;
/** The plots are updated four times a second, less often when an update is dear (uPlot's redraw of long histories,
 *  several plots): at most 1/PLOTS_SHARE of the main thread's time, so the view keeps its frames; at least once a
 *  second. */
const PLOTS_EVERY_MS = 250, PLOTS_EVERY_MS_MOST = 1000, PLOTS_SHARE = 20;
let plotEvery = PLOTS_EVERY_MS;
/** What the last frame drew (the legend keys these) and the legend's rows (the view is fitted below them). */
const drawn: Drawn = new Set();
let legendRows = 1;
let legendKeys: string[] = [];
/** The legend's steady entries' widths (device px), as last drawn: the layout flows them at a candidate view's width. */
let legendWidths: number[] = [];
let legendLabels: string[] = [];
/** Events of this run (marked on the plots), and the user's zoom and pan on top of the fit (1, 0, 0: the fit). */
const events: RunEvent[] = [];
let zoom = 1, panX = 0, panY = 0;
/** "Paused: first crack at 0.41 ms", shown until the run goes on. */
let pausedNote: string | null = null;
const scales: Scales = { colour: 0, chain: 0, velocity: 0, force: 0 };
const history = new History(4000);
/** A biaxial test's deviator stress against axial strain (scene view.plots "deviator"), read off the frames. */
const deviator = new DeviatorCurve();
const VTK_MAX_FRAMES = 200;
const VTK_EVERY_FRAMES = 15;
const VTK_MAX_FLOATS = 8_000_000;
let vtkFrames: FrameSnapshot[] = [];
const warnings: string[] = [];
/** An error to show after the next scene is ready (a bad link, replaced by the default scene). */
let errorAfterReady: string | null = null;

const worker = startEngineWorker();
const send = (m: ToWorker) => worker.postMessage(m);
/** The worker's doorbell (protocol `bell`), rung with each `next` so the worker ends its slice at once; only where
 *  the page has shared memory (cross-origin isolated), else null and the frame comes at the slice's end. */
const bell = (globalThis as { crossOriginIsolated?: boolean }).crossOriginIsolated === true ? new Int32Array(new SharedArrayBuffer(4)) : null;
if (bell !== null) send({ type: 'bell', flag: bell });
/** The frames asked of the worker so far (each `next`'s number, and the doorbell's). */
let framesAsked = 0;
/** The last measurement of the circles (frames while playing carry one at most every MEASURE_EVERY_MS). */
let measurements: NonNullable<FrameStats['measurements']> = [];

/** The names of the walls, then of the platens, in the page's language: the scene's own, else by role. */
function wallNames(): string[] {
  if (!scene) return [];
  const role: Record<WallRole, string> = { floor: strings.wallFloor, lid: strings.wallLid, left: strings.wallLeft, right: strings.wallRight, wall: strings.legendWall };
  const side: Record<PlatenRole, string> = { top: strings.platenTop, bottom: strings.platenBottom, left: strings.platenLeft, right: strings.platenRight };
  const walls = scene.wallLabels.map((l) => l.name ?? (l.ordinal > 0 ? format(strings.wallOrdinal, { name: role[l.role], k: l.ordinal }) : role[l.role]));
  const platens = scene.platenRoles.map((r, k) => (scene!.platenRoles.indexOf(r) !== k || scene!.platenRoles.lastIndexOf(r) !== k
    ? format(strings.wallOrdinal, { name: side[r], k: scene!.platenRoles.slice(0, k + 1).filter((q) => q === r).length }) : side[r]));
  return [...walls, ...platens];
}

function plotSettings(): PlotSettings {
  // a preset's profile names and reference labels in the page's language (a scene file's own otherwise)
  const label = (text: string) => (language === 'hu' ? labelHu(text) : text);
  const profiles = (scene?.profiles ?? []).map((p) => ({ ...p, name: label(p.name), reference: p.reference && { ...p.reference, label: label(p.reference.label) } }));
  return { strings, language, projector: projector.checked, wallLabels: wallNames(), wallCount: scene?.wallCount ?? 0, profiles };
}

/** The width of a plot: its figure's, less the padding. */
function plotWidth(): number {
  const figure = document.querySelector<HTMLElement>('.plot-grid figure:not([hidden])');
  return Math.max(240, (figure?.clientWidth ?? 300) - 12);
}

const plots = new Plots(
  { energy: $('plot-energy'), ratio: $('plot-ratio'), walls: $('plot-walls'), profiles: $('plot-profiles'), deviator: $('plot-deviator'), cycles: $('plot-cycles') },
  plotSettings(),
  plotWidth,
);

// ---------------------------------------------------------------- text helpers
const num = (v: number, digits = 4) => formatNumber(v, language, digits);

/** Text into an element only when it changes: a write of the same text still costs the page a layout. */
function setText(el: HTMLElement, text: string): void {
  if (el.textContent !== text) el.textContent = text;
}

/** An engine or loader message in the page's language (src/app/i18n/errors-hu.ts; English as written). */
function localMessage(message: string): string {
  return language === 'hu' && message !== '' ? messageHu(message) : message;
}

function showError(lead: string, message: string, issues: { path: string; message: string }[] = []): void {
  const p = document.createElement('p');
  const strong = document.createElement('strong');
  strong.textContent = lead;
  p.append(strong, ' ', issues.length > 0 ? '' : localMessage(message));
  const children: Node[] = [p];
  if (issues.length > 0) {
    const ul = document.createElement('ul');
    for (const issue of issues.slice(0, 12)) {
      const li = document.createElement('li');
      li.textContent = issue.path ? `${issue.path}: ${localMessage(issue.message)}` : localMessage(issue.message);
      ul.append(li);
    }
    children.push(ul);
  }
  errorBox.replaceChildren(...children);
  errorBox.hidden = false;
}

function clearError(): void {
  errorBox.hidden = true;
  errorBox.replaceChildren();
}

/**
 * The engine's warnings in plain words (what it means for the run), each with a one-click fix where there is one
 * (a shorter time step) and the engine's own technical text behind "details". A warning the page does not know is
 * shown as the engine wrote it.
 */
const PLAIN_WARNINGS: { match: RegExp; text: StringKey; fix: boolean }[] = [
  { match: /exceeds the critical time step/, text: 'warnTimeStep', fix: false },
  { match: /of its radius in one step/, text: 'warnTravel', fix: true },
  { match: /overlaps? at t = 0/, text: 'warnOverlap', fix: false },
  { match: /relax phase stopped/, text: 'warnRelax', fix: false },
];

function renderWarnings(): void {
  warningBox.hidden = warnings.length === 0;
  warningBox.replaceChildren(...warnings.slice(-4).map((w) => {
    const known = PLAIN_WARNINGS.find((k) => k.match.test(w));
    const p = document.createElement('div');
    const lead = document.createElement('p');
    const strong = document.createElement('strong');
    strong.textContent = strings.warning;
    lead.append(strong, ' ', known ? strings[known.text] : w);
    p.append(lead);
    if (known?.fix && parameters?.fraction !== null) {
      const fix = document.createElement('button');
      fix.type = 'button';
      fix.textContent = strings.stabilityFix;
      fix.addEventListener('click', () => send({ type: 'setParams', change: { fraction: Math.min(0.5, (parameters?.fraction ?? 1) / 2) } }));
      p.append(fix);
    }
    if (known) {
      const details = document.createElement('details');
      const summary = document.createElement('summary');
      summary.textContent = strings.details;
      const technical = document.createElement('p');
      technical.textContent = w;
      details.append(summary, technical);
      p.append(details);
    }
    return p;
  }));
}

// ---------------------------------------------------------------- stats
const STAT_KEYS: StringKey[] = ['statTime', 'statSpeed', 'statStep', 'statDt', 'statDtCritical', 'statDtRatio', 'statContacts', 'statRatio', 'statRate', 'statDiscs'];
const statValues = new Map<StringKey, HTMLElement>();
function buildStats(): void {
  statsList.replaceChildren();
  circleStats.replaceChildren();
  extraStats.clear();
  for (const key of STAT_KEYS) {
    const dt = document.createElement('dt');
    dt.textContent = strings[key];
    const dd = document.createElement('dd');
    dd.dataset.stat = key;
    statValues.set(key, dd);
    statsList.append(dt, dd);
  }
}

/** Rows only some scenes have (bonds, measurement circles): made when the scene has them, else absent. */
const extraStats = new Map<string, HTMLElement>();
function extraStat(key: string, label: string, value: string, list: HTMLDListElement = statsList): void {
  let dd = extraStats.get(key);
  if (!dd) {
    const dt = document.createElement('dt');
    dt.textContent = label;
    dd = document.createElement('dd');
    dd.dataset.stat = key;
    extraStats.set(key, dd);
    list.append(dt, dd);
  }
  setText(dd, value);
}

function renderExtraStats(s: FrameStats): void {
  if (s.bonds) extraStat('bonds', strings.statBonds, format(strings.statBondsValue, { intact: String(s.bonds.intact), broken: String(s.bonds.broken) }));
  for (const m of measurements) {
    extraStat(`circle-${m.name}`, format(strings.statCircle, { name: circleName(m.name) }), format(strings.statCircleValue, {
      porosity: num(m.porosity, 3),
      coordination: m.coordination === null ? '–' : num(m.coordination, 3),
      sliding: m.slidingFraction === null ? '–' : num(m.slidingFraction, 2),
      sxx: formatQuantity(m.stress[0], 'Pa', language, 3), syy: formatQuantity(m.stress[3], 'Pa', language, 3), sxy: formatQuantity(m.stress[1], 'Pa', language, 3),
    }), circleStats);
  }
}

/** A measurement circle's name for the reader: the scene's label (a preset's in the page's language), else its place. */
function circleName(name: string): string {
  const c = scene?.circles.find((q) => q.name === name);
  if (!c) return name;
  if (c.label !== null) return language === 'hu' ? labelHu(c.label) : c.label;
  return format(strings.circleAt, { x: formatQuantity(c.centre[0], 'm', language, 3), y: formatQuantity(c.centre[1], 'm', language, 3) });
}

function renderStats(s: FrameStats, discCount: number): void {
  renderExtraStats(s);
  // the text is for the reader; data-value keeps the number itself (tests, the inspection hook)
  const put = (k: StringKey, v: string, value?: number | null) => {
    const dd = statValues.get(k)!;
    setText(dd, v);
    const data = value === undefined ? undefined : value === null ? '' : String(value);
    if (data !== undefined && dd.dataset.value !== data) dd.dataset.value = data;
  };
  const count = (v: number) => formatPlain(v, language, 12);
  put('statTime', formatQuantity(s.time, 's', language, 4), s.time);
  // the speed asked for is said only when the run does not reach it (the same words twice say nothing)
  const achieved = s.achievedRate === null ? '–' : factorText(s.achievedRate), asked = factorText(s.targetRate);
  put('statSpeed', s.achievedRate === null || achieved === asked ? achieved : format(strings.statSpeedValue, { achieved, asked }), s.achievedRate);
  put('statStep', count(s.step), s.step);
  put('statDt', formatQuantity(s.dt, 's', language, 4), s.dt);
  put('statDtCritical', formatQuantity(s.dtCritical, 's', language, 4), s.dtCritical);
  const ratio = s.dt / s.dtCritical;
  put('statDtRatio', formatPlain(ratio, language, 3), ratio);
  put('statContacts', count(s.contacts), s.contacts);
  put('statRatio', s.ratio === null ? strings.undefinedValue : formatPlain(s.ratio, language, 3), s.ratio);
  put('statRate', s.playing ? count(Math.round(s.stepsPerSecond)) : '–', s.playing ? s.stepsPerSecond : null);
  put('statDiscs', count(discCount), discCount);
  renderStability(ratio, s.dt, s.dtCritical);
  renderClock(s);
}

/** A speed factor in words: "real time", "as fast as it can", "1/2,000", "10×". */
function factorText(rate: number): string {
  if (!Number.isFinite(rate)) return strings.asFastAsItCan;
  if (Math.abs(rate - 1) < 0.05) return strings.realTime;
  return formatFactor(rate, language);
}

/** A wall-clock duration in plain words: "9 s", "3.5 min", "2 h". */
function durationText(seconds: number): string {
  if (seconds < 90) return format(strings.durationSeconds, { n: formatPlain(seconds, language, 2) });
  if (seconds < 5400) return format(strings.durationMinutes, { n: formatPlain(seconds / 60, language, 2) });
  return format(strings.durationHours, { n: formatPlain(seconds / 3600, language, 2) });
}

/**
 * The honest clock: when the run falls short of the chosen speed (by more than 10 %), say so in plain words, with
 * how long the scene's event (view.eventDuration) or one simulated second takes to watch at the achieved speed.
 */
function renderClock(s: FrameStats): void {
  if (pausedNote !== null && !s.playing) {
    clockBox.hidden = false;
    if (clockBox.textContent !== pausedNote) clockBox.textContent = pausedNote;
    return;
  }
  const short = s.playing && s.achievedRate !== null && s.achievedRate > 0 && Number.isFinite(s.targetRate) && s.achievedRate < 0.9 * s.targetRate;
  clockBox.hidden = !short;
  if (!short) return;
  const achieved = s.achievedRate!;
  const event = scene?.view.eventDuration ?? null;
  const parts = [format(strings.clockSlow, { factor: formatFactor(achieved, language) })];
  parts.push(event !== null
    ? format(strings.clockEvent, { event: formatQuantity(event, 's', language, 2), watch: durationText(event / achieved) })
    : format(strings.clockSecond, { watch: durationText(1 / achieved) }));
  // "watchable" helps only where this computer can run it
  if (event !== null && speedSelect.value !== 'watchable' && event / 10 <= 1.1 * achieved) parts.push(strings.clockWatchable);
  const text = parts.join(' ');
  if (clockBox.textContent !== text) clockBox.textContent = text;
  clockBox.dataset.achieved = String(achieved);
}

/** The time step in plain words, with a one-click fix and the numbers behind a "details" toggle. */
function renderStability(ratio: number, dt: number, dtCritical: number): void {
  const level = ratio > 1 ? 'danger' : ratio > 0.8 ? 'caution' : 'ok';
  stability.className = level;
  setText(stabilityText, level === 'danger' ? strings.stabilityPlainUnstable : level === 'caution' ? strings.stabilityPlainNear : strings.stabilityPlainOk);
  stabilityFix.hidden = level === 'ok' || parameters?.fraction === null;
  const technical = ratio > 1 ? strings.stabilityUnstable : ratio > 0.8 ? strings.stabilityNear : strings.stabilityOk;
  setText(stabilityDetail, `${format(technical, { ratio: formatPlain(ratio, language, 3) })} dt = ${formatQuantity(dt, 's', language, 3)}, dt_crit = ${formatQuantity(dtCritical, 's', language, 3)}.`);
}

/** "Make it stable": the time step at half the critical one (physics.md's safe fraction for these laws). */
stabilityFix.addEventListener('click', () => send({ type: 'setParams', change: { fraction: 0.5 } }));

// ---------------------------------------------------------------- view
function theme(): Theme {
  return projector.checked ? PROJECTOR : SCREEN;
}

function viewOptions(): ViewOptions {
  return { colourBy: colourBy.value as ColourBy, chains: showChains.checked, velocity: showVelocity.checked, force: showForce.checked, theme: theme(), dpr };
}

/**
 * The first screen holds the view and the scene's two most important plots: a tall or round specimen (the pile's
 * box, the Brazilian disc) gets the plots in a column beside it, a wide one (the chain, the road) gets them in a
 * row below; whichever shows the specimen larger. Each arrangement is weighed as it lays out: its plots' heights
 * measured in it (a plot's legend wraps at its chart's width, so a narrow column makes the plots taller: measured
 * in the column, the road's plots in Hungarian projector mode were taller than the screen, and the road was put
 * beside them at 40 % of the screen's width), the legend's band at its view's width (more rows on a narrower view).
 * The canvas is sized to the space, the plots to their column.
 */
function layoutStage(): void {
  const top = stage.getBoundingClientRect().top + window.scrollY;
  const width = stage.clientWidth;
  const height = Math.max(320, window.innerHeight - top - 12);
  const [x0, y0, x1, y1] = bounds;
  const aspect = Math.max(1e-3, (x1 - x0) / Math.max(1e-9, y1 - y0));
  const options = viewOptions();
  const ratio = window.devicePixelRatio || 1;
  // the legend's band over a view `w` CSS px wide (the last legend drawn, flowed at that width)
  const band = (w: number) => legendBand(options, legendWidths.length > 0 ? Math.max(1, legendRowsFor(legendWidths, w * ratio, legendFont(options))) : legendRows) / ratio;
  const sideColumn = Math.max(340, Math.round(width * 0.3));
  stage.style.setProperty('--side-column', `${sideColumn}px`);
  // the tallest plot (one row of them) laid out in an arrangement: its caption, its chart and its legend's first two
  // lines (a long legend, the road's walls and platens, goes on below the fold)
  const tallestPlot = (side: boolean) => {
    stage.classList.toggle('side', side);
    plots.resize();
    return Math.max(0, ...[...document.querySelectorAll<HTMLElement>('.plot-grid figure:not([hidden])')].map(plotHeight));
  };
  const sideView = width - sideColumn - 12;
  tallestPlot(true); // (laid out for the column: what the scale beside them needs is the view's width only)
  const scaleSide = Math.min(sideView / aspect, height - band(sideView));
  const plotsBelow = Math.max(230, tallestPlot(false) + 12);
  const scaleBelow = Math.min(width / aspect, height - plotsBelow - band(width));
  const side = width > 700 && scaleSide > 1.1 * scaleBelow;
  if (side) tallestPlot(true);
  const viewHeight = side ? height : Math.max(240, Math.min(height - plotsBelow, width / aspect + band(width) + 24));
  canvas.style.height = `${Math.round(viewHeight)}px`;
}

/** The height (CSS px) a plot needs in the first screen: from its top to its chart's bottom, and its legend's first
 *  two lines (or the figure's own height, before it has a chart). */
function plotHeight(figure: HTMLElement): number {
  const chart = figure.querySelector('.u-wrap'), legend = figure.querySelector<HTMLElement>('.u-legend');
  if (!chart) return figure.offsetHeight;
  const top = figure.getBoundingClientRect().top;
  const lines = legend ? Math.min(legend.offsetHeight, 2 * parseFloat(getComputedStyle(legend).lineHeight)) : 0;
  return chart.getBoundingClientRect().bottom - top + lines + 8;
}

function resize(): void {
  layoutStage();
  dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.round(canvas.clientWidth * dpr));
  const h = Math.max(1, Math.round(canvas.clientHeight * dpr));
  if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
  fit();
  plots.resize();
}

/** The transform: the scene's discs and walls fitted below the legend with a margin, then the user's zoom and pan. */
function fit(): void {
  fitTransformNow();
  draw();
}

function fitTransformNow(): void {
  const base = fitTransform(bounds, canvas.width, canvas.height, 0.04, legendBand(viewOptions(), legendRows));
  const cx = canvas.width / 2, cy = (canvas.height + legendBand(viewOptions(), legendRows)) / 2;
  transform = { scale: base.scale * zoom, offsetX: cx + (base.offsetX - cx) * zoom + panX * dpr, offsetY: cy + (base.offsetY - cy) * zoom + panY * dpr };
}

/** A scene with no walls to hold its discs (and no removal edge) keeps them in sight: the fit grows to follow them
 *  (transform.ts followDiscs), unless the user has zoomed or panned; a reset fits the scene as it opened. */
function followTheDiscs(m: Extract<FromWorker, { type: 'frame' }>): void {
  if (!scene || scene.wallCount > 0 || scene.removal !== null || zoom !== 1 || panX !== 0 || panY !== 0) return;
  const grown = followDiscs(bounds, m.buffers.discs, m.discCount, DISC_STRIDE);
  if (grown === null) return;
  bounds = grown;
  fitTransformNow();
}

/** Back to the fit (the "Fit" button, key F, a new scene). */
function resetZoom(): void {
  zoom = 1; panX = 0; panY = 0;
  fit();
}

function legendTitle(): string {
  const unit = (title: string, u: string) => format(strings.legendScaleUnit, { title, unit: u });
  switch (colourBy.value as ColourBy) {
    case 'speed': return unit(strings.legendSpeed, scaleUnit('m/s'));
    case 'spin': return unit(strings.legendSpin, 'rad/s');
    case 'stress': return unit(strings.legendStress, scaleUnit('Pa'));
    default: return strings.legendMaterial;
  }
}

/** The colour scale's unit, scaled to its maximum (a stress scale of 2e7 Pa reads in MPa). */
function scaleUnit(base: 'm/s' | 'Pa'): string {
  return formatQuantity(scales.colour, base, language).split(' ')[1] ?? base;
}

/** A colour bar's end value in the unit its title gives. */
function scaleNumber(v: number): string {
  const base = colourBy.value === 'stress' ? 'Pa' : colourBy.value === 'speed' ? 'm/s' : '';
  if (base === '') return formatPlain(v, language, 3);
  return formatQuantity(v === 0 ? 0 : v, base, language, 3).split(' ')[0];
}

function draw(): void {
  const options = viewOptions();
  if (!held) {
    ctx.fillStyle = `rgb(${options.theme.background.join(',')})`;
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    return;
  }
  // A replay draws its frame (and the cracks made by then) instead of the live one.
  const shown = replay ? replay.frames[replay.k] : null;
  const frame = shown ?? held;
  drawFrame(ctx, transform, frame.buffers, { discs: frame.discCount, contacts: frame.contactCount, walls: frame.wallCount }, options, scales, shown ? -1 : held.stats.dragged,
    { cracks, crackCount: shown ? shown.crackCount : cracks.length / 3, circles: scene?.circles ?? [], loads: scene?.loads ?? [], removal: scene?.removal ?? null, selected: shown ? -1 : selectedDisc, clumps: scene?.clumps ?? null }, drawn);
  const legend = drawLegend(ctx, options, scales, {
    title: legendTitle(),
    materials: (scene?.materials ?? []).map(materialName),
    chains: format(strings.legendChains, { force: formatQuantity(scales.chain, 'N', language, 3) }),
    compression: strings.legendCompression,
    tension: strings.legendTension,
    fixed: strings.legendFixed,
    held: strings.legendHeld,
    selected: strings.legendSelected,
    wall: strings.legendWall,
    circle: strings.legendCircle,
    clump: strings.legendClump,
    breakTension: strings.legendBreakTension,
    breakShear: strings.legendBreakShear,
    load: strings.legendLoad,
    removal: strings.legendRemoval,
    velocity: format(strings.legendVelocity, { v: formatQuantity(scales.velocity, 'm/s', language, 3) }),
    force: format(strings.legendForce, { f: formatQuantity(scales.force, 'N', language, 3) }),
    number: scaleNumber,
  }, drawn);
  legendKeys = legend.keys;
  legendWidths = legend.widths;
  legendLabels = legend.labels;
  drawMeasures(options.theme);
  chainKeys = legend.keys.filter((k) => k.startsWith('chain:') && k !== 'chain:scale').map((k) => (k === 'chain:compression' ? strings.legendCompression : strings.legendTension));
  // (a held or selected disc's key does not count: legend.rows are the steady rows)
  if (legend.rows !== legendRows && legend.rows > 0) {
    // the legend wrapped to another number of rows: fit the view below it (next frame)
    legendRows = legend.rows;
    requestAnimationFrame(resize);
  }
}

/** The ruler (a line between two points, m) and the stopwatch (simulated time between two clicks, s). */
let ruler: { pointer: number; from: [number, number]; to: [number, number] } | null = null;
let stopwatch: { start: number; end: number | null } | null = null;

/** The ruler's line with its length, and the stopwatch's reading, on the canvas (so a PNG of the view has them). */
function drawMeasures(theme: Theme): void {
  const font = legendFont(viewOptions());
  ctx.save();
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.font = `600 ${font}px system-ui, sans-serif`;
  const colour = `rgb(${theme.text.join(',')})`;
  const label = (text: string, x: number, y: number) => {
    const w = ctx.measureText(text).width;
    ctx.fillStyle = `rgba(${theme.background.join(',')}, 0.85)`;
    ctx.fillRect(x - 4, y - 2, w + 8, font * 1.3);
    ctx.fillStyle = colour;
    ctx.textBaseline = 'top';
    ctx.fillText(text, x, y);
  };
  if (ruler) {
    const [ax, ay] = [transform.offsetX + ruler.from[0] * transform.scale, transform.offsetY - ruler.from[1] * transform.scale];
    const [bx, by] = [transform.offsetX + ruler.to[0] * transform.scale, transform.offsetY - ruler.to[1] * transform.scale];
    ctx.strokeStyle = colour;
    ctx.lineWidth = 2 * dpr;
    ctx.setLineDash([8 * dpr, 4 * dpr]);
    ctx.beginPath();
    ctx.moveTo(ax, ay);
    ctx.lineTo(bx, by);
    ctx.stroke();
    ctx.setLineDash([]);
    for (const [px, py] of [[ax, ay], [bx, by]]) { ctx.beginPath(); ctx.arc(px, py, 4 * dpr, 0, 2 * Math.PI); ctx.stroke(); }
    const d = Math.hypot(ruler.to[0] - ruler.from[0], ruler.to[1] - ruler.from[1]);
    label(format(strings.rulerLabel, { d: formatQuantity(d, 'm', language, 3) }), (ax + bx) / 2 + 8 * dpr, (ay + by) / 2 + 8 * dpr);
  }
  if (stopwatch && held) {
    const t = (stopwatch.end ?? held.stats.time) - stopwatch.start;
    const text = format(stopwatch.end === null ? strings.stopwatchRunning : strings.stopwatchStopped, { t: formatQuantity(t, 's', language, 4) });
    label(text, canvas.width - ctx.measureText(text).width - 16 * dpr, canvas.height - font * 1.8);
  }
  ctx.restore();
}

/** A material's name in the page's language (the scene's key where no translation is known). */
function materialName(key: string): string {
  return language === 'hu' ? MATERIALS_HU[key] ?? key : key;
}

/**
 * A scene opened from a link says so: where it came from (its preset) and that it starts at the beginning (a link
 * holds a scene and settings, not a run); the teacher's notes of its preset are opened beside it.
 */
function renderLinkNotice(source: string): void {
  const notice = $('notice');
  const fromLink = source.startsWith('link');
  notice.hidden = !fromLink;
  if (!fromLink) return;
  const file = presetFile();
  const label = file !== null ? (language === 'hu' ? SCENES_HU[file]?.name : undefined) ?? strings[PRESETS.find((p) => p.file === file)?.label ?? 'scene'] : null;
  notice.textContent = label !== null ? format(strings.linkOpenedPreset, { name: label }) : strings.linkOpened;
  if (file !== null && teacherNotes(file, TEACHER_SOURCES[language]) !== null) $<HTMLDetailsElement>('about').open = true;
}

/** The preset file on screen, or null for a scene from a file or a link. */
function presetFile(): string | null {
  if (!scene) return null;
  if (scene.source.startsWith('preset:')) return scene.source.slice('preset:'.length);
  if (scene.source.startsWith('link:')) return scene.source.slice('link:'.length);
  return null;
}

/** The scene's description in the page's language (a preset's translation; a file's own text otherwise). */
function renderDescription(): void {
  if (!scene) return;
  const file = presetFile();
  const hu = language === 'hu' && file !== null ? SCENES_HU[file] : undefined;
  setText($('scene-description'), hu?.description ?? (scene.description || scene.name));
  renderTeacherNotes(file);
}

function updateScales(s: FrameStats): void {
  const by = colourBy.value as ColourBy;
  const colourMax = by === 'speed' ? s.maxSpeed : by === 'spin' ? s.maxSpin : by === 'stress' ? s.maxStress : 0;
  scales.colour = nextScaleMax(scales.colour, colourMax);
  scales.chain = nextScaleMax(scales.chain, s.maxNormalForce);
  scales.velocity = nextScaleMax(scales.velocity, s.maxSpeed);
  scales.force = nextScaleMax(scales.force, s.maxForce);
}

function onAnimationFrame(now: number): void {
  drawPending = false;
  // Ready for the next frame before drawing this one, so the worker fills it while the page draws (it arrives
  // in time for the next display frame); the one before the frame on screen goes back for reuse.
  send({ type: 'next', buffers: handBack, n: ++framesAsked });
  if (bell !== null) Atomics.store(bell, 0, framesAsked);
  handBack = null;
  const start = performance.now();
  askedAt = start;
  draw();
  drawMilliseconds += performance.now() - start;
  framesDrawn++;
  // paused, a frame that brought new history updates the plots at once (a pause's last frame, a step), so that the
  // plots of a paused run show its last state, not one up to a second older; a replay's frames bring none
  const latest = history.rows.at(-1);
  if (now - lastPlotUpdate > plotEvery || (!playing && latest !== lastPlotRow)) {
    lastPlotUpdate = now;
    lastPlotRow = latest;
    const t0 = performance.now();
    plots.update(history.rows);
    if (held) plots.updateProfiles(measurements);
    if (deviator.active) plots.updateDeviator(deviator.strain, deviator.deviator);
    summarisePlots();
    // (uPlot redraws in a microtask after its setData: timed to the end of the ones queued by now)
    queueMicrotask(() => {
      const ms = performance.now() - t0;
      plotMilliseconds += ms;
      plotEvery = Math.min(PLOTS_EVERY_MS_MOST, Math.max(PLOTS_EVERY_MS, ms * PLOTS_SHARE));
    });
  }
}

// ---------------------------------------------------------------- worker messages
worker.onmessage = (event: MessageEvent<FromWorker>) => {
  const m = event.data;
  switch (m.type) {
    case 'ready': onReady(m); break;
    case 'frame': onFrame(m); break;
    case 'params':
      parameters = m.parameters;
      renderParameters();
      break;
    case 'sceneText': void onSceneText(m.purpose, m.name, m.text, m.patch); break;
    case 'edits': renderEdits(m.undo, m.redo); break;
    case 'threads':
      threadsSelect.value = String(m.count);
      threadsNote.hidden = m.isolated;
      if (m.failure !== null) showError(strings.threadsFailed, m.failure);
      break;
    case 'check': onCheck(m.result, m.index, m.of); break;
    case 'confirm': askToBuild(m.discs, m.bytes, m.stepsPerSecond); break;
    case 'warning':
      warnings.push(m.message);
      renderWarnings();
      break;
    case 'error':
      if (m.kind === 'scene' && scene === null) {
        // nothing runs yet (a bad link on a fresh page): open the default scene and say why
        errorAfterReady = `${strings.errorSceneDefault} ${m.message}`;
        showError(errorAfterReady, '', m.issues);
        void loadPreset(PRESETS[0].file);
      } else if (m.kind === 'scene') showError(strings.errorScene, m.message, m.issues);
      else if (m.kind === 'params') showError(strings.errorParams, m.message, m.issues);
      else {
        showError(strings.errorStep, m.message);
        setPlaying(false);
      }
      break;
  }
};
worker.onerror = (event) => showError(strings.errorStep, event.message || 'the worker failed');

/** Scenes made ready so far (the inspection hook's `readyCount`: a test waits for a new one). */
let readyCount = 0;

// the speed-accuracy dial (src/app/dial.ts): a position reopens the preset with the study's knobs
let dialOpening = false;
const dial = new Dial($('dial'), (file, patch) => { dialOpening = true; void loadPreset(file, patch); });

function onReady(m: Extract<FromWorker, { type: 'ready' }>): void {
  readyCount++;
  const edited = m.edited && scene !== null;
  scene = m;
  dial.show(presetFile(), m.scaling, m.inertialNumber, dialOpening, strings, language);
  dialOpening = false;
  if (edited) {
    // a sandbox edit: the same run goes on with one more disc or wall; history, view and cracks stay
    plots.configure(plotSettings());
    showPlots(m);
    warnings.push(...m.warnings);
    renderWarnings();
    return;
  }
  cracks.length = 0;
  events.length = 0;
  ruler = null;
  stopwatch = null;
  plots.clear();
  plots.setEvents([]);
  // "watchable" is offered where the scene says how long its event lasts
  speedSelect.querySelector<HTMLOptionElement>('option[value="watchable"]')!.hidden = m.view.eventDuration === null;
  if (m.speed !== null) {
    // a newly opened scene (or Reset all): its own speed and view (scene `view`)
    speedSelect.value = m.speed;
    colourBy.value = m.view.colourBy;
    scales.colour = 0;
    resetZoom();
  }
  if (m.speed !== null && pendingView !== null) { applySharedView(pendingView); pendingView = null; }
  renderLinkNotice(m.source);
  $<HTMLFieldSetElement>('pause-at').hidden = false;
  for (const label of document.querySelectorAll<HTMLElement>('#pause-at [data-event]')) {
    const kind = label.dataset.event;
    label.hidden = kind === 'firstBreak' ? !m.bonds : kind === 'peak' ? m.platens === 0 : kind === 'equilibrium' ? !m.settling : false;
  }
  buildStats();
  parameters = m.parameters;
  bounds = withOutflow(viewBounds(m.bounds, m.wallCount > 0), m.removal, m.parameters.gravity);
  clearError();
  if (errorAfterReady !== null) { showError(errorAfterReady, ''); errorAfterReady = null; }
  warnings.length = 0;
  warnings.push(...m.warnings);
  renderWarnings();
  history.clear();
  vtkFrames = [];
  selectedDisc = -1;
  stages = m.stages;
  stageNow = stages.length > 0 ? 0 : -1;
  showStages();
  stopReplay();
  recorder.clear();
  framesSeen = 0;
  scales.colour = scales.chain = scales.velocity = scales.force = 0;
  renderDescription();
  renderPicker();
  renderMaterials();
  fitLogRanges(m.parameters);
  renderParameters();
  deviator.reset(m.view.plots?.includes('deviator') ? biaxialWalls(m.wallLabels) : null, m.thickness);
  showPlots(m);
  plots.configure(plotSettings());
  $('circles-details').hidden = m.circles.length === 0;
  renderVtkCount();
  resize();
}

/** The teacher's notes of a preset (docs/teachers.md), built from text nodes; hidden for other scenes. */
function renderTeacherNotes(file: string | null): void {
  const notes = file === null ? null : teacherNotes(file, TEACHER_SOURCES[language]);
  const host = $('teacher-text');
  $('teacher-notes').hidden = notes === null;
  if (notes === null) { host.replaceChildren(); return; }
  const inline = (spans: Span[]) => spans.map((s) => {
    if (!s.bold && !s.italic) return document.createTextNode(s.text);
    const el = document.createElement(s.bold ? 'strong' : 'em');
    el.textContent = s.text;
    return el;
  });
  const title = document.createElement('p');
  title.className = 'teacher-title';
  title.textContent = notes.title;
  host.replaceChildren(title, ...notes.blocks.map((b) => {
    if (b.kind === 'p') { const p = document.createElement('p'); p.append(...inline(b.spans)); return p; }
    const ul = document.createElement('ul');
    ul.append(...b.items.map((item) => { const li = document.createElement('li'); li.append(...inline(item)); return li; }));
    return ul;
  }));
}

/**
 * A text for each plot, for screen readers (a figure's hidden summary): its title and every series' latest value,
 * read from the legend uPlot keeps; refreshed with the plots, a few times a second, without being announced.
 */
function summarisePlots(): void {
  for (const figure of document.querySelectorAll<HTMLElement>('.plot-grid figure:not([hidden])')) {
    const values = [...figure.querySelectorAll<HTMLElement>('.u-legend .u-series')].slice(1)
      .map((row) => `${row.querySelector('.u-label')?.textContent ?? ''} ${row.querySelector('.u-value')?.textContent ?? ''}`.trim());
    const text = `${figure.querySelector('figcaption span')?.textContent ?? ''}: ${values.join('; ')}`;
    const summary = figure.querySelector<HTMLElement>('.summary');
    if (summary && summary.textContent !== text) summary.textContent = text;
  }
}

/**
 * The scene's plots in its order of importance (scene view.plots; the first two share the first screen), and only
 * those it lists and has data for (a scene shows nothing it does not need): walls or platens for the wall forces,
 * depth profiles, a biaxial test's four walls for its deviator curve; the repeated loading's passes only where listed.
 */
function showPlots(m: Extract<FromWorker, { type: 'ready' }>): void {
  const has: Record<PlotId, boolean> = { energy: true, ratio: true, walls: m.wallCount + m.platens > 0, profiles: m.profiles.length > 0, deviator: deviator.active, cycles: (m.view.plots ?? []).includes('cycles') };
  const rank = m.view.plots ?? ['energy', 'ratio', 'walls', 'profiles', 'deviator', 'cycles'];
  for (const figure of document.querySelectorAll<HTMLElement>('.plot-grid figure')) {
    const id = figure.dataset.plot as PlotId;
    const k = rank.indexOf(id);
    figure.style.order = String(k < 0 ? 10 : k);
    figure.hidden = k < 0 || !has[id];
  }
}

const EVENT_NAMES: Record<RunEvent['kind'], StringKey> = { firstBreak: 'eventFirstBreak', peak: 'eventPeak', equilibrium: 'eventEquilibrium', removed: 'eventRemoved' };

/** Events of the run: marked on the plots, told to screen readers, and a pause where the teacher asked for one. */
function onEvents(found: RunEvent[]): void {
  if (found.length === 0) return;
  for (const e of found) events.push(e);
  plots.setEvents(events.filter((e, k) => e.kind !== 'removed' || events.findIndex((f) => f.kind === 'removed') === k).map((e) => ({ time: e.time, label: strings[EVENT_NAMES[e.kind]] })));
  const wanted = new Set([...document.querySelectorAll<HTMLInputElement>('#pause-at input:checked')].map((i) => i.value));
  const stop = found.find((e) => wanted.has(e.kind));
  const last = stop ?? found[found.length - 1];
  const text = format(strings.pausedAt, { event: strings[EVENT_NAMES[last.kind]], time: formatQuantity(last.time, 's', language, 3) });
  eventLog.textContent = stop ? text : `${strings[EVENT_NAMES[last.kind]]}: ${formatQuantity(last.time, 's', language, 3)}`;
  if (stop && playing) {
    setPlaying(false);
    send({ type: 'pause' });
    pausedNote = text;
  }
}

function onFrame(m: Extract<FromWorker, { type: 'frame' }>): void {
  const received = performance.now();
  if (askedAt > 0) {
    waitMilliseconds += received - askedAt;
    workerMilliseconds += Math.max(0, m.stats.postedAt - (performance.timeOrigin + askedAt));
    framesReceived++;
    askedAt = 0;
  }
  handleFrame(m);
  frameHandlerMilliseconds += performance.now() - received;
}

function handleFrame(m: Extract<FromWorker, { type: 'frame' }>): void {
  if (held) handBack = held.buffers;
  held = { buffers: m.buffers, discCount: m.discCount, contactCount: m.contactCount, wallCount: m.wallCount, stats: m.stats };
  followTheDiscs(m);
  const s = m.stats;
  if (s.measurements !== null) measurements = s.measurements;
  if (s.loads !== null && scene) scene.loads = s.loads; // a stage put its loads on or took them off
  for (const v of s.cracks) cracks.push(v);
  onEvents(s.events);
  if (s.playing !== playing) setPlaying(s.playing);
  updateScales(s);
  history.push({ step: s.step, time: s.time, dt: s.dt, dtCritical: s.dtCritical, contacts: s.contacts, ratio: s.ratio, energy: s.energy, wallForces: [...s.wallForces, ...s.platenForces] });
  if (s.stage !== stageNow) { stageNow = s.stage; showStages(); }
  plots.addCycles(s.stageEnds);
  recordVtk(m);
  deviator.push(s.step, m.buffers.walls, s.wallForces);
  recorder.push({ discCount: m.discCount, contactCount: m.contactCount, wallCount: m.wallCount, step: s.step, time: s.time, wall: performance.now(), crackCount: cracks.length / 3 }, m.buffers, [DISC_STRIDE, CONTACT_STRIDE, WALL_STRIDE]);
  renderReplay();
  // The numbers are read, not watched: ten times a second while playing (each write of the panel costs the page a
  // layout and a paint, as much as drawing a small scene), every frame otherwise (a step, a pause, a drag).
  const now = performance.now();
  if (!s.playing || now - statsShownAt >= STATS_EVERY_MS) { statsShownAt = now; renderStats(s, m.discCount); }
  canvas.dataset.step = String(s.step);
  canvas.dataset.time = String(s.time); // the frame's own (the stats panel may show an older frame while playing)
  canvas.dataset.contacts = String(m.contactCount);
  canvas.dataset.walls = String(m.wallCount);
  canvas.dataset.dragged = String(s.dragged);
  if (!drawPending) {
    drawPending = true;
    requestAnimationFrame(onAnimationFrame);
  }
}

function recordVtk(m: Extract<FromWorker, { type: 'frame' }>): void {
  const last = vtkFrames[vtkFrames.length - 1];
  if (framesSeen++ % VTK_EVERY_FRAMES !== 0 && last) return;
  if (last && last.step === m.stats.step) return;
  vtkFrames.push(snapshotFromFrame(m.buffers, { discs: m.discCount, contacts: m.contactCount, walls: m.wallCount }, m.stats.step, m.stats.time, scene?.clumps ?? undefined));
  const floatsPer = 9 * m.discCount + 9 * m.contactCount;
  const cap = Math.max(1, Math.min(VTK_MAX_FRAMES, Math.floor(VTK_MAX_FLOATS / Math.max(1, floatsPer))));
  if (vtkFrames.length > cap) vtkFrames.splice(0, vtkFrames.length - cap);
  renderVtkCount();
}

function renderVtkCount(): void {
  setText(vtkCount, format(strings.vtkRecorded, { n: vtkFrames.length, max: VTK_MAX_FRAMES }));
}

// ---------------------------------------------------------------- scenes
function renderPicker(): void {
  const options = PRESETS.map((p) => {
    const o = document.createElement('option');
    o.value = `preset:${p.file}`;
    o.textContent = strings[p.label];
    return o;
  });
  if (scene && !scene.source.startsWith('preset:')) {
    const o = document.createElement('option');
    o.value = scene.source;
    const file = presetFile();
    const name = file !== null ? (language === 'hu' ? SCENES_HU[file]?.name : undefined) ?? strings[PRESETS.find((p) => p.file === file)?.label ?? 'scene'] : scene.name;
    o.textContent = format(scene.source.startsWith('link') ? strings.sceneFromLink : strings.sceneFromFile, { name });
    options.push(o);
  }
  picker.replaceChildren(...options);
  if (scene) picker.value = scene.source;
}

async function loadPreset(file: string, patch?: Json): Promise<void> {
  try {
    send({ type: 'init', sceneText: await presetText(file), source: `preset:${file}`, ...(patch !== undefined ? { patch } : {}) });
  } catch (error) {
    showError(format(strings.errorFetch, { name: file, reason: String((error as Error).message ?? error) }), '');
  }
}

/**
 * What a share link carries (docs/scene-format.md "Share links"): a preset's file name and the merge patch of the
 * teacher's changes (so every preset fits a link), or a whole scene; and what the teacher sees: speed, colouring,
 * chains and arrows, projector mode, the panels open. A link of the first format (a bare scene) still opens.
 */
interface SharedView { speed: string; colourBy: string; chains: boolean; velocity: boolean; force: boolean; projector: boolean; open: string[] }
interface ShareDocument { v: 2; preset?: string; patch?: Json; scene?: Json; view?: SharedView }

/** The view settings a share link carries, and applies when it is opened. */
function sharedView(): SharedView {
  return {
    speed: speedSelect.value, colourBy: colourBy.value, chains: showChains.checked, velocity: showVelocity.checked, force: showForce.checked,
    projector: projector.checked, open: [...document.querySelectorAll<HTMLDetailsElement>('aside details[id]')].filter((d) => d.open).map((d) => d.id),
  };
}

/** A link's view, applied when its scene is ready. */
let pendingView: SharedView | null = null;

function applySharedView(v: SharedView): void {
  const known = (select: HTMLSelectElement, value: string) => [...select.options].some((o) => o.value === value);
  if (known(speedSelect, v.speed)) { speedSelect.value = v.speed; sendSpeed(); }
  if (known(colourBy, v.colourBy)) colourBy.value = v.colourBy;
  showChains.checked = v.chains === true;
  showVelocity.checked = v.velocity === true;
  showForce.checked = v.force === true;
  if (projector.checked !== (v.projector === true)) { projector.checked = v.projector === true; projector.dispatchEvent(new Event('change')); }
  for (const d of document.querySelectorAll<HTMLDetailsElement>('aside details[id]')) if (Array.isArray(v.open)) d.open = v.open.includes(d.id);
  scales.colour = 0;
  draw();
}

async function loadFromHash(): Promise<boolean> {
  try {
    const text = await decodeFragment(location.hash);
    if (text === null) return false;
    let doc: ShareDocument | null = null;
    try {
      const parsed: unknown = JSON.parse(text);
      if (typeof parsed === 'object' && parsed !== null && (parsed as { v?: unknown }).v === 2) doc = parsed as ShareDocument;
    } catch { /* not JSON: the loader will say so */ }
    if (doc === null) { send({ type: 'init', sceneText: text, source: 'link' }); return true; }
    pendingView = doc.view ?? null;
    if (typeof doc.preset === 'string') {
      const preset = PRESETS.find((p) => p.file === doc.preset);
      if (!preset) throw new ShareError('bad', `no preset named ${doc.preset}`);
      let text: string;
      try { text = await presetText(preset.file); } catch (error) { throw new ShareError('bad', `the preset ${preset.file} could not be read (${(error as Error).message})`); }
      send({ type: 'init', sceneText: text, source: `link:${preset.file}`, ...(doc.patch !== undefined ? { patch: doc.patch } : {}) });
    } else {
      send({ type: 'init', sceneText: JSON.stringify(doc.scene ?? null), source: 'link' });
    }
    return true;
  } catch (error) {
    const reason = error instanceof ShareError && error.code === 'tooLong'
      ? format(strings.linkTooLong, { n: formatPlain(error.size, language, 12), max: formatPlain(MAX_FRAGMENT_CHARS, language, 12) })
      : error instanceof ShareError && error.code === 'inflatesTooFar'
        ? format(strings.linkInflates, { max: formatPlain(MAX_LINK_SCENE_CHARS, language, 12) })
        : format(strings.linkBad, { reason: (error as Error).message });
    errorAfterReady = format(strings.errorLink, { reason });
    showError(errorAfterReady, '');
    return false;
  }
}

async function onSceneText(purpose: 'save' | 'share', name: string, text: string, patch: Json | undefined): Promise<void> {
  if (purpose === 'save') {
    download(`${fileStem(name)}.json`, text, 'application/json');
    return;
  }
  try {
    const file = presetFile();
    const doc: ShareDocument = file !== null
      ? { v: 2, preset: file, ...(patch !== undefined ? { patch } : {}), view: sharedView() }
      : { v: 2, scene: JSON.parse(text) as Json, view: sharedView() };
    const fragment = await encodeFragment(JSON.stringify(doc));
    const link = `${location.origin}${location.pathname}${location.search}${fragment}`;
    history_replace(fragment);
    const input = $<HTMLInputElement>('share-link');
    input.value = link;
    $('share-row').hidden = false;
    setText(vtkCount, format(strings.linkMade, { n: link.length }));
    renderVtkCountLater();
  } catch (error) {
    if (error instanceof ShareError && error.code === 'tooLong') showError(format(strings.errorLink, { reason: format(strings.linkTooLong, { n: error.size, max: MAX_FRAGMENT_CHARS }) }), '');
    else showError(strings.errorLink, String(error));
  }
}

function history_replace(fragment: string): void {
  // replaceState, not location.hash: a new hash would fire hashchange and reload the scene from the link.
  window.history.replaceState(null, '', fragment);
}

function renderVtkCountLater(): void {
  setTimeout(renderVtkCount, 3000);
}

// ---------------------------------------------------------------- parameters
interface ControlSpec {
  id: string;
  unit: string;
  /** The slider moves over log10 of the value. */
  log?: boolean;
  read: (p: LiveParameters, material: string) => number | null;
  change: (v: number, material: string, p: LiveParameters) => ParameterChange;
}

interface Control extends ControlSpec {
  input: HTMLInputElement;
  output: HTMLOutputElement;
  /** slider value -> parameter value, and back */
  toValue: (v: number) => number;
  fromValue: (v: number) => number;
}

const SPECS: ControlSpec[] = [
  { id: 'friction', unit: '', read: (p, m) => p.materials[m]?.friction ?? null, change: (v, m) => ({ materials: { [m]: { friction: v } } }) },
  { id: 'restitution', unit: '', read: (p, m) => p.materials[m]?.restitution ?? null, change: (v, m) => ({ materials: { [m]: { restitution: v } } }) },
  // Shown only where the scene has rolling resistance (model only what a scene needs).
  { id: 'rolling', unit: '', read: (p, m) => (p.rolling ? p.materials[m]?.rollingFriction ?? null : null), change: (v, m) => ({ materials: { [m]: { rollingFriction: v } } }) },
  { id: 'kn', unit: 'N/m', log: true, read: (p, m) => p.materials[m]?.normalStiffness ?? null, change: (v, m) => ({ materials: { [m]: { normalStiffness: v } } }) },
  { id: 'ks', unit: 'N/m', log: true, read: (p, m) => p.materials[m]?.shearStiffness ?? null, change: (v, m) => ({ materials: { [m]: { shearStiffness: v } } }) },
  { id: 'damping', unit: '', read: (p) => p.localDamping, change: (v) => ({ localDamping: v }) },
  { id: 'gx', unit: 'm/s²', read: (p) => p.gravity[0], change: (v, _m, p) => ({ gravity: [v, p.gravity[1]] }) },
  { id: 'gy', unit: 'm/s²', read: (p) => p.gravity[1], change: (v, _m, p) => ({ gravity: [p.gravity[0], v] }) },
  { id: 'fraction', unit: '', read: (p) => p.fraction, change: (v) => ({ fraction: v }) },
];

const identity = (v: number) => v;
const controls: Control[] = SPECS.map((c) => ({
  ...c,
  input: $<HTMLInputElement>(`p-${c.id}`),
  output: $<HTMLOutputElement>(`o-${c.id}`),
  toValue: c.log ? (v: number) => Number(Math.pow(10, v).toPrecision(3)) : identity,
  fromValue: c.log ? (v: number) => Math.log10(v) : identity,
}));

/**
 * A log slider's range for a new scene: two decades either side of its materials' values (whole decades), so a
 * stiff rock or asphalt (4.4e9 N/m) sits inside its slider as a sand (1e6 N/m) does. Set once per scene, not while
 * the user drags.
 */
function fitLogRanges(p: LiveParameters): void {
  for (const c of controls) {
    if (!c.log) continue;
    const values = Object.keys(p.materials).map((m) => c.read(p, m)).filter((v): v is number => v !== null && v > 0);
    if (values.length === 0) continue;
    c.input.min = String(Math.floor(Math.log10(Math.min(...values))) - 2);
    c.input.max = String(Math.ceil(Math.log10(Math.max(...values))) + 2);
  }
}

function renderParameters(): void {
  if (!parameters) return;
  const material = materialSelect.value || Object.keys(parameters.materials)[0];
  for (const c of controls) {
    const v = c.read(parameters, material);
    c.input.disabled = v === null;
    // A parameter the scene does not use is not shown (the Hertz law's stiffnesses, rolling friction without it).
    const row = c.input.closest('label');
    if (row) row.hidden = v === null && c.id !== 'fraction';
    if (v === null) { setText(c.output, '–'); continue; }
    c.input.value = String(c.fromValue(v));
    setText(c.output, `${num(v, 3)}${c.unit ? ` ${c.unit}` : ''}`);
    const lo = c.toValue(Number(c.input.min)), hi = c.toValue(Number(c.input.max));
    const range = format(strings.rangeNote, { min: `${num(lo, 3)}${c.unit ? ` ${c.unit}` : ''}`, max: `${num(hi, 3)}${c.unit ? ` ${c.unit}` : ''}` });
    c.input.setAttribute('aria-valuetext', `${num(v, 3)} ${c.unit}`.trim());
    c.input.title = range;
  }
  $('fixed-note').hidden = parameters.fraction !== null;
}

for (const c of controls) {
  c.input.addEventListener('input', () => {
    if (!parameters) return;
    const v = c.toValue(Number(c.input.value));
    setText(c.output, `${num(v, 3)}${c.unit ? ` ${c.unit}` : ''}`);
    send({ type: 'setParams', change: c.change(v, materialSelect.value, parameters) });
  });
}
materialSelect.addEventListener('change', renderParameters);

/** The material picker's options, named in the page's language. */
function renderMaterials(): void {
  const chosen = materialSelect.value;
  materialSelect.replaceChildren(...(scene?.materials ?? []).map((key) => {
    const o = document.createElement('option');
    o.value = key;
    o.textContent = materialName(key);
    return o;
  }));
  if (chosen && scene?.materials.includes(chosen)) materialSelect.value = chosen;
}

// ---------------------------------------------------------------- transport
// ---------------------------------------------------------------- replay the last seconds
const recorder = new ReplayBuffer();
/** The replay on screen: its frames, the one shown, when it started (performance.now). */
let replay: { frames: ReplayFrame[]; k: number; start: number } | null = null;

function renderReplay(): void {
  const disabled = !replay && recorder.span < 0.5;
  if (replayButton.disabled !== disabled) replayButton.disabled = disabled;
  setText(replayButton, replay ? strings.replayStop : strings.replay);
  if (replayButton.getAttribute('aria-pressed') !== String(replay !== null)) replayButton.setAttribute('aria-pressed', String(replay !== null));
  if (replayBanner.hidden !== (replay === null)) replayBanner.hidden = replay === null;
  // at the foot of the view, clear of the legend band along its top
  if (replay) replayBanner.style.top = `${canvas.offsetTop + canvas.clientHeight - replayBanner.offsetHeight - 10}px`;
  if (replay) {
    const f = replay.frames[replay.k];
    setText(replayBanner, format(strings.replayBanner, { time: formatQuantity(f.time, 's', language, 3), left: formatPlain((replay.frames[replay.frames.length - 1].wall - f.wall) / 1000, language, 1) }));
  }
}

/** Plays the recorded frames back at the pace they were shown; the run is paused meanwhile. */
function startReplay(): void {
  if (recorder.length < 2) return;
  if (playing) { setPlaying(false); send({ type: 'pause' }); }
  replay = { frames: recorder.list(), k: 0, start: performance.now() };
  requestAnimationFrame(replayTick);
  renderReplay();
}

function replayTick(now: number): void {
  if (!replay) return;
  replay.k = frameAt(replay.frames, now - replay.start);
  draw();
  renderReplay();
  if (replay.k < replay.frames.length - 1) requestAnimationFrame(replayTick);
  else setTimeout(stopReplay, 600); // the last frame stays a moment, then the live (paused) state again
}

function stopReplay(): void {
  if (!replay) return;
  replay = null;
  renderReplay();
  draw();
}
replayButton.addEventListener('click', () => (replay ? stopReplay() : startReplay()));

function setPlaying(value: boolean): void {
  playing = value;
  setText(playButton, playing ? strings.pause : strings.play);
  playButton.setAttribute('aria-pressed', String(playing));
  stepButton.disabled = playing;
}

function togglePlay(): void {
  stopReplay();
  setPlaying(!playing);
  if (playing) { clearError(); pausedNote = null; }
  send({ type: playing ? 'play' : 'pause' });
}

/** Simulated seconds per wall second of the speed chosen (the worker paces by the same rule). */
function chosenRate(): number {
  const v = speedSelect.value;
  return speedRate(v === 'fast' || v === 'slow' || v === 'slower' || v === 'watchable' ? v : 'realtime', scene?.view.eventDuration);
}

/**
 * Step while paused by the amount chosen beside the button: one drawn frame's worth of play at the chosen speed
 * (what the eye sees move between two frames; the worker stops early when the computer cannot do it in a frame's
 * time, as play would), one time step, or 1 ms of simulated time.
 */
function step(): void {
  if (playing) return;
  pausedNote = null;
  if (stepSize.value === 'step') send({ type: 'step', count: 1 });
  else if (stepSize.value === 'ms') send({ type: 'advance', seconds: 1e-3, budgetMs: 5000 });
  else send({ type: 'advance', seconds: chosenRate() / 60, budgetMs: 1000 / 60 });
}

/** PhET's Reset All: the scene as it was made (its parameters, speed and view), not only its start. */
function resetAll(): void {
  showChains.checked = true;
  showVelocity.checked = false;
  showForce.checked = false;
  for (const box of document.querySelectorAll<HTMLInputElement>('#pause-at input')) box.checked = false;
  pausedNote = null;
  send({ type: 'resetAll' });
}

playButton.addEventListener('click', togglePlay);
stepButton.addEventListener('click', step);
$('reset').addEventListener('click', () => { pausedNote = null; send({ type: 'reset' }); });
$('reset-all').addEventListener('click', resetAll);
$('fit').addEventListener('click', resetZoom);
const helpDialog = $<HTMLDialogElement>('help-dialog');
$('help').addEventListener('click', () => helpDialog.showModal());
const speedSelect = $<HTMLSelectElement>('speed');
const sendSpeed = () => {
  const v = speedSelect.value;
  send({ type: 'speed', speed: v === 'fast' || v === 'slow' || v === 'slower' || v === 'watchable' ? v : 'realtime' });
};
speedSelect.addEventListener('change', sendSpeed);

/**
 * Threads (issue 17): the engine steps on up to 8 cores where the page is cross-origin isolated (SharedArrayBuffer),
 * by default all but one of them; elsewhere on one, and the note says why. The results are the same on any number.
 */
const threadsSelect = $<HTMLSelectElement>('threads');
const threadsNote = $('threads-note');
{
  const isolated = (globalThis as { crossOriginIsolated?: boolean }).crossOriginIsolated === true;
  const cores = Math.max(1, Math.min(8, navigator.hardwareConcurrency || 1));
  threadsSelect.replaceChildren(...Array.from({ length: isolated ? cores : 1 }, (_, k) => new Option(String(k + 1), String(k + 1))));
  threadsSelect.value = String(isolated ? Math.max(1, cores - 1) : 1);
  threadsSelect.disabled = !isolated;
  threadsNote.hidden = isolated;
  threadsSelect.addEventListener('change', () => send({ type: 'threads', count: Number(threadsSelect.value) }));
  if (isolated && Number(threadsSelect.value) > 1) send({ type: 'threads', count: Number(threadsSelect.value) });
}
picker.addEventListener('change', () => {
  const v = picker.value;
  if (v.startsWith('preset:')) void loadPreset(v.slice('preset:'.length));
});

/**
 * The Checks panel: the verification checks (src/verify/checks.ts, Chung & Ooi's benchmark tests in 2D) run in the
 * engine's worker, one row each as it comes: what is checked (its source on hover), the expected and the measured
 * value, the relative error against its tolerance.
 */
const checkResults: CheckResult[] = [];
function onCheck(r: CheckResult, index: number, of: number): void {
  checkResults[index] = r;
  renderChecks(of);
}

function renderChecks(of = checkResults.length): void {
  const table = $<HTMLTableElement>('checks-table');
  table.hidden = checkResults.length === 0;
  // four figures: the error column says how close (a narrow panel has no room for six)
  const value = (v: number, unit: string) => (unit === 'rad/s' ? `${formatPlain(v, language, 4)} rad/s` : unit ? formatQuantity(v, unit as 's' | 'm/s', language, 4) : formatPlain(v, language, 4));
  table.tBodies[0].replaceChildren(...checkResults.filter(Boolean).map((r) => {
    const tr = document.createElement('tr');
    const cells = [language === 'hu' ? r.titleHu : r.title, value(r.expected, r.unit), value(r.measured, r.unit),
      `${formatPlain(r.error, language, 2)} / ${formatPlain(r.tolerance, language, 1)}`, r.pass ? '✓' : '✗'];
    cells.forEach((text, k) => {
      const td = document.createElement('td');
      td.textContent = text;
      if (k === 0) td.title = r.source;
      if (k === 4) { td.className = r.pass ? 'pass' : 'fail'; td.setAttribute('aria-label', r.pass ? strings.checksYes : strings.checksNo); }
      tr.append(td);
    });
    return tr;
  }));
  const done = checkResults.filter(Boolean);
  const passed = done.filter((r) => r.pass).length;
  const seconds = done.reduce((sum, r) => sum + r.seconds, 0);
  setText($('checks-summary'), done.length === 0 ? '' : format(done.length < of ? strings.checksRunning : strings.checksDone, {
    passed: String(passed), n: String(done.length), of: String(of), seconds: formatQuantity(seconds, 's', language, 2),
  }));
  $('checks-summary').className = done.length === of && passed === of ? 'ok' : done.some((r) => !r.pass) ? 'danger' : '';
}

$('run-checks').addEventListener('click', () => {
  checkResults.length = 0;
  renderChecks();
  send({ type: 'verify' });
});

/**
 * A large scene from a file or a link is built only if the user says so, told what it costs: its discs, the
 * memory its contact lists take and how many steps a second this computer will manage.
 */
function askToBuild(discs: number, bytes: number, stepsPerSecond: number): void {
  const dialog = $<HTMLDialogElement>('confirm-dialog');
  setText($('confirm-text'), format(strings.confirmLarge, {
    discs: formatPlain(discs, language, 12), memory: formatPlain(Math.round(bytes / 1e6), language, 3), rate: formatPlain(stepsPerSecond, language, 2),
  }));
  dialog.returnValue = '';
  dialog.addEventListener('close', () => send({ type: 'confirm', build: dialog.returnValue === 'build' }), { once: true });
  dialog.showModal();
}

/** Undo and redo of sandbox edits: shown once there is something to undo or a placing tool is chosen. */
let edits = { undo: 0, redo: 0 };
function renderEdits(undo = edits.undo, redo = edits.redo): void {
  edits = { undo, redo };
  const shown = undo + redo > 0 || toolSelect.value === 'disc' || toolSelect.value === 'wall';
  const undoButton = $<HTMLButtonElement>('undo'), redoButton = $<HTMLButtonElement>('redo');
  undoButton.hidden = redoButton.hidden = !shown;
  undoButton.disabled = undo === 0;
  redoButton.disabled = redo === 0;
}
$('undo').addEventListener('click', () => send({ type: 'undo' }));
$('redo').addEventListener('click', () => send({ type: 'redo' }));

document.addEventListener('keydown', (e) => {
  if ((e.ctrlKey || e.metaKey) && !e.altKey && e.key.toLowerCase() === 'z') {
    if ((e.target as HTMLElement).closest('input, textarea')) return;
    e.preventDefault();
    send({ type: e.shiftKey ? 'redo' : 'undo' });
    return;
  }
  if ((e.ctrlKey || e.metaKey) && !e.altKey && e.key.toLowerCase() === 'y') { e.preventDefault(); send({ type: 'redo' }); return; }
  if (e.ctrlKey || e.metaKey || e.altKey) return;
  const target = e.target as HTMLElement;
  if (target.closest('input, select, textarea, button, summary')) return;
  if (e.key === '?') { e.preventDefault(); helpDialog.showModal(); return; }
  if (target === canvas && nudgeSelected(e.key, e.shiftKey)) { e.preventDefault(); return; }
  if (e.key === 'Escape' && selectedDisc >= 0) { selectedDisc = -1; draw(); return; }
  const key = e.key.toLowerCase();
  if (key === ' ') { e.preventDefault(); togglePlay(); }
  else if (key === 's') step();
  else if (key === 'r') { pausedNote = null; send({ type: 'reset' }); }
  else if (key === 'a') resetAll();
  else if (key === 'f') resetZoom();
});

// ---------------------------------------------------------------- view controls
colourBy.addEventListener('change', () => {
  scales.colour = 0;
  if (held) updateScales(held.stats);
  draw();
});
for (const box of [showChains, showVelocity, showForce]) box.addEventListener('change', draw);
projector.addEventListener('change', () => {
  document.body.classList.toggle('projector', projector.checked);
  document.documentElement.classList.toggle('projector', projector.checked); // rem sizes grow with the root's font
  resize();
  plots.configure(plotSettings());
  plots.update(history.rows, true);
  draw();
});

// ---------------------------------------------------------------- drag a disc
let dragPointer: number | null = null;
/** The disc the arrow keys move: the last one taken with the pointer (or the topmost free one); -1: none. */
let selectedDisc = -1;

/** Arrow keys on the focused view move the selected disc (paused or not, placed as a paused drag is). */
function nudgeSelected(key: string, large: boolean): boolean {
  const by = ({ ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] } as Record<string, [number, number]>)[key];
  if (!by || !held || held.discCount === 0) return false;
  const d = held.buffers.discs;
  if (selectedDisc < 0 || selectedDisc >= held.discCount || d[12 * selectedDisc + 8] !== 0) {
    selectedDisc = -1;
    for (let i = 0; i < held.discCount; i++) if (d[12 * i + 8] === 0 && (selectedDisc < 0 || d[12 * i + 1] > d[12 * selectedDisc + 1])) selectedDisc = i;
    if (selectedDisc < 0) return false;
  }
  // A quarter of its radius a press, two radii with Shift.
  const step = d[12 * selectedDisc + 2] * (large ? 2 : 0.25);
  send({ type: 'nudge', index: selectedDisc, by: [by[0] * step, by[1] * step] });
  eventLog.textContent = format(strings.discMoved, { id: String(selectedDisc) });
  return true;
}
function modelPoint(e: PointerEvent): [number, number] {
  const rect = canvas.getBoundingClientRect();
  return toModel(transform, (e.clientX - rect.left) * dpr, (e.clientY - rect.top) * dpr);
}

const toolSelect = $<HTMLSelectElement>('tool');
toolSelect.addEventListener('change', () => renderEdits());
/** A wall being drawn with the mouse (the sandbox): its first point and the pointer. */
let wallStart: { pointer: number; from: [number, number] } | null = null;

/** The radius a placed disc gets: the mean radius of the scene's discs. */
function placedRadius(): number {
  if (!held || held.discCount === 0) return 0.01;
  let sum = 0;
  for (let i = 0; i < held.discCount; i++) sum += held.buffers.discs[12 * i + 2];
  return sum / held.discCount;
}

canvas.addEventListener('pointerdown', (e) => {
  if (!held) return;
  if (e.button === 1 || e.button === 2) {
    e.preventDefault();
    panFrom = { pointer: e.pointerId, x: e.clientX, y: e.clientY, panX, panY };
    canvas.setPointerCapture(e.pointerId);
    return;
  }
  const [x, y] = modelPoint(e);
  if (toolSelect.value === 'disc') {
    e.preventDefault();
    send({ type: 'add', disc: { x, y, radius: placedRadius() } });
    return;
  }
  if (toolSelect.value === 'wall') {
    e.preventDefault();
    wallStart = { pointer: e.pointerId, from: [x, y] };
    canvas.setPointerCapture(e.pointerId);
    return;
  }
  if (toolSelect.value === 'ruler') {
    e.preventDefault();
    ruler = { pointer: e.pointerId, from: [x, y], to: [x, y] };
    canvas.setPointerCapture(e.pointerId);
    draw();
    return;
  }
  if (toolSelect.value === 'stopwatch') {
    e.preventDefault();
    const now = held.stats.time;
    stopwatch = stopwatch === null || stopwatch.end !== null ? { start: now, end: null } : { start: stopwatch.start, end: now };
    draw();
    return;
  }
  const d = held.buffers.discs;
  const tolerance = (8 * dpr) / transform.scale; // a finger is wider than a small disc
  let best = -1, bestGap = Infinity;
  for (let i = 0; i < held.discCount; i++) {
    const o = 12 * i;
    if (d[o + 8] !== 0) continue;
    const gap = Math.hypot(d[o] - x, d[o + 1] - y) - d[o + 2];
    if (gap < tolerance && gap < bestGap) { best = i; bestGap = gap; }
  }
  if (best < 0) return;
  e.preventDefault();
  selectedDisc = best;
  dragPointer = e.pointerId;
  canvas.setPointerCapture(e.pointerId);
  send({ type: 'grab', index: best, target: [x, y] });
});
canvas.addEventListener('pointermove', (e) => {
  if (ruler && ruler.pointer === e.pointerId) {
    ruler.to = modelPoint(e);
    draw();
    return;
  }
  if (panFrom && panFrom.pointer === e.pointerId) {
    panX = panFrom.panX + (e.clientX - panFrom.x);
    panY = panFrom.panY + (e.clientY - panFrom.y);
    fit();
    return;
  }
  if (dragPointer !== e.pointerId) return;
  send({ type: 'drag', target: modelPoint(e) });
});
const release = (e: PointerEvent) => {
  if (panFrom && panFrom.pointer === e.pointerId) { panFrom = null; return; }
  if (ruler && ruler.pointer === e.pointerId) { ruler.pointer = -1; return; }
  if (wallStart && wallStart.pointer === e.pointerId) {
    const to = modelPoint(e);
    const from = wallStart.from;
    wallStart = null;
    // a click without a drag draws nothing (a wall needs two distinct points)
    if (Math.hypot(to[0] - from[0], to[1] - from[1]) * transform.scale > 4 * dpr) send({ type: 'add', wall: { from, to } });
    return;
  }
  if (dragPointer !== e.pointerId) return;
  dragPointer = null;
  send({ type: 'release' });
};
canvas.addEventListener('pointerup', release);
canvas.addEventListener('pointercancel', release);

// ---------------------------------------------------------------- files
$<HTMLInputElement>('open-file').addEventListener('change', async (event) => {
  const input = event.target as HTMLInputElement;
  const file = input.files?.[0];
  // the bytes, not file.text(): the worker decodes them as the CLIs do (invalid UTF-8 refused, not replaced)
  if (file) { const bytes = await file.arrayBuffer(); worker.postMessage({ type: 'open', bytes, source: `file:${file.name}` } satisfies ToWorker, [bytes]); }
  input.value = '';
});
$('save-scene').addEventListener('click', () => send({ type: 'sceneText', purpose: 'save' }));
$('share').addEventListener('click', () => send({ type: 'sceneText', purpose: 'share' }));
$('copy-link').addEventListener('click', async () => {
  const input = $<HTMLInputElement>('share-link');
  try {
    await navigator.clipboard.writeText(input.value);
    setText(vtkCount, strings.linkCopied);
    renderVtkCountLater();
  } catch {
    input.select();
  }
});
const stem = () => fileStem(scene?.name ?? 'scene');
$('export-png').addEventListener('click', () => {
  draw();
  canvas.toBlob((blob) => { if (blob) download(`${stem()}.png`, blob); }, 'image/png');
});
$('export-particles').addEventListener('click', () => {
  if (!held) return;
  const snap = snapshotFromFrame(held.buffers, { discs: held.discCount, contacts: held.contactCount, walls: held.wallCount }, held.stats.step, held.stats.time, scene?.clumps ?? undefined);
  download(`${stem()}-particles-${held.stats.step}.csv`, particlesCsv(snap.step, snap.time, snap.discs, scene?.materials ?? []), 'text/csv');
});
$('export-vtk').addEventListener('click', () => {
  if (!held) return;
  const frames = vtkFrames.length > 0 ? vtkFrames.slice() : [];
  const last = frames[frames.length - 1];
  if (!last || last.step !== held.stats.step) {
    frames.push(snapshotFromFrame(held.buffers, { discs: held.discCount, contacts: held.contactCount, walls: held.wallCount }, held.stats.step, held.stats.time, scene?.clumps ?? undefined));
  }
  download(`${stem()}-vtk.zip`, zipFiles(vtkSeries(frames)), 'application/zip');
});
$('export-history').addEventListener('click', () => {
  download(`${stem()}-history.csv`, historyCsv(history.rows, (scene?.wallCount ?? 0) + (scene?.platens ?? 0), wallNames()), 'text/csv');
});
for (const figure of document.querySelectorAll<HTMLElement>('.plot-grid figure')) {
  figure.querySelector('button.png')?.addEventListener('click', async () => {
    const id = figure.dataset.plot as PlotId;
    const legend = [...figure.querySelectorAll<HTMLElement>('.u-legend .u-series')].slice(1).map((row) => ({
      label: row.querySelector('.u-label')?.textContent ?? '',
      colour: getComputedStyle(row.querySelector('.u-marker') ?? row).borderColor || '#000',
    }));
    const blob = await plotPicture(figure.querySelector('figcaption span')?.textContent ?? id, plots.canvasOf(id), legend);
    if (blob) download(`${stem()}-${id}.png`, blob);
  });
}

// Zoom with the wheel about the pointer, or by pinching with two fingers; pan with the right button (or the middle
// one) or by moving the pinch; "Fit" or F undoes both.
/** Zoom by `factor` keeping the model point under (clientX, clientY) where it is on screen. */
function zoomAbout(clientX: number, clientY: number, factor: number): void {
  const rect = canvas.getBoundingClientRect();
  const next = Math.min(50, Math.max(0.2, zoom * factor));
  const k = next / zoom;
  // keep the model point under the pointer where it is: offset' = p - (p - offset) k, in CSS px of the pan
  const px = (clientX - rect.left) * dpr, py = (clientY - rect.top) * dpr;
  const ox = px - (px - transform.offsetX) * k, oy = py - (py - transform.offsetY) * k;
  zoom = next;
  panX = 0; panY = 0;
  fit();
  panX = (ox - transform.offsetX) / dpr;
  panY = (oy - transform.offsetY) / dpr;
  fit();
}
canvas.addEventListener('wheel', (e) => {
  e.preventDefault();
  zoomAbout(e.clientX, e.clientY, Math.exp(-e.deltaY * 0.0015));
}, { passive: false });

/** The touches on the view (client px); two of them pinch. */
const touches = new Map<number, [number, number]>();
/** The pinch in progress: its last finger distance and midpoint (client px). */
let pinch: { distance: number; mid: [number, number] } | null = null;
function pinchOf(): { distance: number; mid: [number, number] } {
  const [a, b] = [...touches.values()];
  return { distance: Math.hypot(a[0] - b[0], a[1] - b[1]), mid: [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2] };
}
canvas.addEventListener('pointerdown', (e) => {
  if (e.pointerType !== 'touch') return;
  touches.set(e.pointerId, [e.clientX, e.clientY]);
  if (touches.size !== 2) return;
  // A second finger: a pinch, not a drag (the first finger lets go of its disc, its ruler or its wall).
  if (dragPointer !== null) { dragPointer = null; send({ type: 'release' }); }
  wallStart = null;
  if (ruler && ruler.pointer >= 0) ruler.pointer = -1;
  pinch = pinchOf();
  e.stopImmediatePropagation();
}, { capture: true });
canvas.addEventListener('pointermove', (e) => {
  if (!touches.has(e.pointerId)) return;
  touches.set(e.pointerId, [e.clientX, e.clientY]);
  if (!pinch || touches.size !== 2) return;
  const now = pinchOf();
  panX += now.mid[0] - pinch.mid[0];
  panY += now.mid[1] - pinch.mid[1];
  fit();
  if (pinch.distance > 0 && now.distance > 0) zoomAbout(now.mid[0], now.mid[1], now.distance / pinch.distance);
  pinch = now;
  e.stopImmediatePropagation();
}, { capture: true });
const lift = (e: PointerEvent) => {
  touches.delete(e.pointerId);
  if (touches.size < 2) pinch = null;
};
canvas.addEventListener('pointerup', lift, { capture: true });
canvas.addEventListener('pointercancel', lift, { capture: true });
let panFrom: { pointer: number; x: number; y: number; panX: number; panY: number } | null = null;
canvas.addEventListener('contextmenu', (e) => e.preventDefault());

$<HTMLInputElement>('freeze').addEventListener('change', (e) => {
  plots.frozen = (e.target as HTMLInputElement).checked;
  if (!plots.frozen) plots.update(history.rows);
});

// ---------------------------------------------------------------- language
function applyLanguage(next: Language): void {
  language = next;
  strings = LANGUAGES[next];
  try { localStorage.setItem('dem2d.language', next); } catch { /* private mode: the choice lasts this visit */ }
  document.documentElement.lang = next;
  document.title = strings.pageTitle;
  languageSelect.value = next;
  applyStrings(document, strings);
  dial.render(strings, language);
  setPlaying(playing);
  buildStats();
  if (held) renderStats(held.stats, held.discCount);
  renderPicker();
  renderMaterials();
  renderDescription();
  renderParameters();
  renderWarnings();
  renderVtkCount();
  renderChecks();
  void showStudyPlots(document.querySelectorAll<HTMLImageElement>('img[data-plot-image]'), language, strings.studyPlotAlt, { url: plotImage, text: plotText });
  showStages();
  plots.configure(plotSettings());
  plots.update(history.rows, true);
  onEvents([]);
  draw();
}
languageSelect.addEventListener('change', () => { if (isLanguage(languageSelect.value)) applyLanguage(languageSelect.value); });

// ---------------------------------------------------------------- inspection hook
// Read-only, for the page tests, the page benchmark and the curious (devtools): where disc i is drawn, in CSS
// pixels of the canvas, how many animation frames have been drawn, and the force chains' keys in the legend.
(window as unknown as { dem2d: unknown }).dem2d = Object.freeze({
  framesDrawn(): number {
    return framesDrawn;
  },
  /** The replay on screen: the frame shown, the frames in it, its simulated time (s); null when live. */
  replay(): { shown: number; frames: number; time: number } | null {
    return replay ? { shown: replay.k, frames: replay.frames.length, time: replay.frames[replay.k].time } : null;
  },
  drawMilliseconds(): number {
    return drawMilliseconds;
  },
  /** The wait for the worker's frames, the frame handler's time and the plots' updates' (ms, summed), and the
   *  frames received. */
  frameTimes(): { received: number; waitMs: number; workerMs: number; handlerMs: number; plotMs: number } {
    return { received: framesReceived, waitMs: waitMilliseconds, workerMs: workerMilliseconds, handlerMs: frameHandlerMilliseconds, plotMs: plotMilliseconds };
  },
  chainKeys(): string[] {
    return chainKeys.slice();
  },
  /** The classes of things the last frame drew, and the legend's keys (every drawn class must have its key). */
  readyCount(): number {
    return readyCount;
  },
  /** Where a model point (m) is drawn, in CSS px of the canvas; the ruler's length (m) and the stopwatch's time (s). */
  toScreen(x: number, y: number): [number, number] {
    return [(transform.offsetX + x * transform.scale) / dpr, (transform.offsetY - y * transform.scale) / dpr];
  },
  ruler(): number | null {
    return ruler ? Math.hypot(ruler.to[0] - ruler.from[0], ruler.to[1] - ruler.from[1]) : null;
  },
  stopwatch(): { start: number; end: number | null } | null {
    return stopwatch ? { ...stopwatch } : null;
  },
  drawnClasses(): string[] {
    return [...drawn];
  },
  legendKeys(): string[] {
    return legendKeys.slice();
  },
  /** The legend's texts as drawn on the canvas (the Hungarian page's scan reads them). */
  legendLabels(): string[] {
    return legendLabels.slice();
  },
  /** A plot's tick labels as drawn, with their extent along the axis in CSS px (the tests check none overlap). */
  plotTicks(id: PlotId): DrawnTick[] {
    return plots.ticksOf(id);
  },
  /** A plot's axis titles as drawn: each one's length in CSS px and the plot's extent along its axis. */
  plotTitles(id: PlotId): DrawnTitle[] {
    return plots.titlesOf(id);
  },
  /** Whether a plot has values to draw. */
  plotHasData(id: PlotId): boolean {
    return plots.hasData(id);
  },
  /** A plot's axis titles (with their units). */
  plotAxes(id: Exclude<PlotId, 'profiles' | 'deviator' | 'cycles'>): string[] {
    return plots.axisTitles(id);
  },
  discOnScreen(i: number): [number, number] | null {
    if (!held || !(i >= 0 && i < held.discCount)) return null;
    const d = held.buffers.discs;
    return [(transform.offsetX + d[12 * i] * transform.scale) / dpr, (transform.offsetY - d[12 * i + 1] * transform.scale) / dpr];
  },
});

// ---------------------------------------------------------------- start
keepOffline();
window.addEventListener('resize', resize);
new ResizeObserver(() => resize()).observe(canvas);
window.addEventListener('hashchange', () => void loadFromHash());
applyLanguage(language);
resize();
send({ type: 'next', buffers: null, n: ++framesAsked });
sendSpeed();
void loadFromHash().then((fromLink) => { if (!fromLink) void loadPreset(PRESETS[0].file); });
