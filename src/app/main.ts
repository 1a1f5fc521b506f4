/**
 * The classroom page: starts the engine's worker, turns the controls into commands (worker/protocol.ts), draws
 * the frames it gets back, keeps the plotted histories and the frames recorded for VTK, and writes the files the
 * user asks for (src/io/). It computes no physics: every number it shows comes from the worker. User text (scene
 * names, descriptions, error messages) reaches the page through textContent only.
 */
import type { FrameBuffers, FrameStats, FromWorker, LiveParameters, ParameterChange, ToWorker } from '../../worker/protocol.ts';
import { historyCsv, particlesCsv } from '../io/csv.ts';
import { snapshotFromFrame } from '../io/from-engine.ts';
import type { FrameSnapshot } from '../io/snapshot.ts';
import { vtkSeries } from '../io/vtk.ts';
import { zipFiles } from '../io/zip.ts';
import { PROJECTOR, SCREEN, type Theme } from './colors.ts';
import { download, fileStem } from './download.ts';
import { History } from './history.ts';
import { applyStrings, format, formatNumber, isLanguage, LANGUAGES, type Language, type StringKey, type Strings } from './i18n/index.ts';
import { Plots } from './plots.ts';
import { nextScaleMax } from './scale.ts';
import { PRESETS } from './scenes.ts';
import { teacherNotes, type Span } from './teachers.ts';
import { decodeFragment, encodeFragment, MAX_FRAGMENT_CHARS, ShareError } from './share.ts';
import { fitTransform, toModel, viewBounds, type Bounds, type Transform } from './transform.ts';
import { drawFrame, drawLegend, legendBand, type ColourBy, type Scales, type ViewOptions } from './view.ts';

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
const errorBox = $<HTMLDivElement>('error');
const warningBox = $<HTMLDivElement>('warning');
const stability = $<HTMLParagraphElement>('stability');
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
let lastPlotUpdate = 0;
const scales: Scales = { colour: 0, chain: 0, velocity: 0, force: 0 };
const history = new History(4000);
const VTK_MAX_FRAMES = 200;
const VTK_EVERY_FRAMES = 15;
const VTK_MAX_FLOATS = 8_000_000;
let vtkFrames: FrameSnapshot[] = [];
const warnings: string[] = [];
/** An error to show after the next scene is ready (a bad link, replaced by the default scene). */
let errorAfterReady: string | null = null;

const worker = new Worker(new URL('../../worker/engine.worker.ts', import.meta.url), { type: 'module' });
const send = (m: ToWorker) => worker.postMessage(m);

const plots = new Plots(
  { energy: $('plot-energy'), ratio: $('plot-ratio'), walls: $('plot-walls'), profiles: $('plot-profiles') },
  strings,
  () => Math.max(240, ($('plot-energy').parentElement?.clientWidth ?? 300) - 16),
);

// ---------------------------------------------------------------- text helpers
const num = (v: number, digits = 4) => formatNumber(v, language, digits);

function setText(el: HTMLElement, text: string): void {
  el.textContent = text;
}

function showError(lead: string, message: string, issues: { path: string; message: string }[] = []): void {
  const p = document.createElement('p');
  const strong = document.createElement('strong');
  strong.textContent = lead;
  p.append(strong, ' ', issues.length > 0 ? '' : message);
  const children: Node[] = [p];
  if (issues.length > 0) {
    const ul = document.createElement('ul');
    for (const issue of issues.slice(0, 12)) {
      const li = document.createElement('li');
      li.textContent = issue.path ? `${issue.path}: ${issue.message}` : issue.message;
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

function renderWarnings(): void {
  warningBox.hidden = warnings.length === 0;
  warningBox.replaceChildren(...warnings.slice(-4).map((w) => {
    const p = document.createElement('p');
    const strong = document.createElement('strong');
    strong.textContent = strings.warning;
    p.append(strong, ' ', w);
    return p;
  }));
}

// ---------------------------------------------------------------- stats
const STAT_KEYS: StringKey[] = ['statTime', 'statStep', 'statDt', 'statDtCritical', 'statDtRatio', 'statContacts', 'statRatio', 'statRate', 'statDiscs'];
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
  for (const m of s.measurements) {
    extraStat(`circle-${m.name}`, format(strings.statCircle, { name: m.name }), format(strings.statCircleValue, {
      porosity: num(m.porosity, 3),
      coordination: m.coordination === null ? '–' : num(m.coordination, 3),
      sliding: m.slidingFraction === null ? '–' : num(m.slidingFraction, 2),
      sxx: num(m.stress[0], 3), syy: num(m.stress[3], 3), sxy: num(m.stress[1], 3),
    }), circleStats);
  }
}

function renderStats(s: FrameStats, discCount: number): void {
  renderExtraStats(s);
  const put = (k: StringKey, v: string) => setText(statValues.get(k)!, v);
  put('statTime', `${num(s.time, 5)} s`);
  put('statStep', String(s.step));
  put('statDt', `${num(s.dt)} s`);
  put('statDtCritical', `${num(s.dtCritical)} s`);
  const ratio = s.dt / s.dtCritical;
  put('statDtRatio', num(ratio, 3));
  put('statContacts', String(s.contacts));
  put('statRatio', s.ratio === null ? strings.undefinedValue : num(s.ratio, 3));
  put('statRate', s.playing ? num(Math.round(s.stepsPerSecond), 3) : '–');
  put('statDiscs', String(discCount));
  renderStability(ratio);
}

function renderStability(ratio: number): void {
  const text = ratio > 1 ? strings.stabilityUnstable : ratio > 0.8 ? strings.stabilityNear : strings.stabilityOk;
  stability.className = ratio > 1 ? 'danger' : ratio > 0.8 ? 'caution' : 'ok';
  setText(stability, format(text, { ratio: num(ratio, 3) }));
}

// ---------------------------------------------------------------- view
function theme(): Theme {
  return projector.checked ? PROJECTOR : SCREEN;
}

function viewOptions(): ViewOptions {
  return { colourBy: colourBy.value as ColourBy, chains: showChains.checked, velocity: showVelocity.checked, force: showForce.checked, theme: theme(), dpr };
}

function resize(): void {
  dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.round(canvas.clientWidth * dpr));
  const h = Math.max(1, Math.round(canvas.clientHeight * dpr));
  if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
  transform = fitTransform(bounds, canvas.width, canvas.height, 0.04, legendBand(viewOptions()));
  draw();
  plots.resize();
}

function legendTitle(): string {
  switch (colourBy.value as ColourBy) {
    case 'speed': return strings.legendSpeed;
    case 'spin': return strings.legendSpin;
    case 'stress': return strings.legendStress;
    default: return strings.legendMaterial;
  }
}

function draw(): void {
  const options = viewOptions();
  if (!held) {
    ctx.fillStyle = `rgb(${options.theme.background.join(',')})`;
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    return;
  }
  drawFrame(ctx, transform, held.buffers, { discs: held.discCount, contacts: held.contactCount, walls: held.wallCount }, options, scales, held.stats.dragged,
    { cracks, crackCount: cracks.length / 3, circles: scene?.circles ?? [], loads: scene?.loads ?? [] });
  chainKeys = drawLegend(ctx, options, scales, {
    title: legendTitle(),
    materials: scene?.materials ?? [],
    chains: format(strings.legendChains, { force: `${num(scales.chain, 3)} N` }),
    compression: strings.legendCompression,
    tension: held.stats.bonds ? strings.legendTension : null,
    fixed: strings.legendFixed,
    arrows: [
      ...(options.velocity ? [format(strings.legendVelocity, { v: `${num(scales.velocity, 3)} m/s` })] : []),
      ...(options.force ? [format(strings.legendForce, { f: `${num(scales.force, 3)} N` })] : []),
    ],
    number: (v) => num(v, 3),
  });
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
  send({ type: 'next', buffers: handBack });
  handBack = null;
  const start = performance.now();
  draw();
  drawMilliseconds += performance.now() - start;
  framesDrawn++;
  if (now - lastPlotUpdate > 250) {
    lastPlotUpdate = now;
    plots.update(history.rows);
    if (held) plots.updateProfiles(held.stats.measurements);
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
    case 'sceneText': void onSceneText(m.purpose, m.name, m.text); break;
    case 'warning':
      warnings.push(m.message);
      renderWarnings();
      break;
    case 'error':
      if (m.kind === 'scene') showError(strings.errorScene, m.message, m.issues);
      else if (m.kind === 'params') showError(strings.errorParams, m.message, m.issues);
      else {
        showError(strings.errorStep, m.message);
        setPlaying(false);
      }
      break;
  }
};
worker.onerror = (event) => showError(strings.errorStep, event.message || 'the worker failed');

function onReady(m: Extract<FromWorker, { type: 'ready' }>): void {
  const edited = m.edited && scene !== null;
  scene = m;
  if (edited) {
    // a sandbox edit: the same run goes on with one more disc or wall; history, view and cracks stay
    plots.configure(strings, m.wallCount, projector.checked, m.platens);
    $('walls-figure').hidden = m.wallCount + m.platens === 0;
    warnings.push(...m.warnings);
    renderWarnings();
    return;
  }
  cracks.length = 0;
  if (m.speed !== null) speedSelect.value = m.speed; // a newly opened scene's own speed (scene view.speed)
  buildStats();
  parameters = m.parameters;
  bounds = viewBounds(m.bounds, m.wallCount > 0);
  clearError();
  if (errorAfterReady !== null) { showError(errorAfterReady, ''); errorAfterReady = null; }
  warnings.length = 0;
  warnings.push(...m.warnings);
  renderWarnings();
  history.clear();
  vtkFrames = [];
  framesSeen = 0;
  scales.colour = scales.chain = scales.velocity = scales.force = 0;
  setText($('scene-description'), m.description || m.name);
  renderTeacherNotes(m.source.startsWith('preset:') ? m.source.slice(7) : null);
  renderPicker();
  materialSelect.replaceChildren(...m.materials.map((name) => {
    const o = document.createElement('option');
    o.value = name;
    o.textContent = name;
    return o;
  }));
  fitLogRanges(m.parameters);
  renderParameters();
  plots.configure(strings, m.wallCount, projector.checked, m.platens, m.profiles);
  $('profiles-figure').hidden = m.profiles.length === 0;
  $('circles-details').hidden = m.circles.length === 0;
  // A scene without walls or platens has no wall forces to plot: no panel (model, and show, only what it needs).
  $('walls-figure').hidden = m.wallCount + m.platens === 0;
  renderVtkCount();
  resize();
}

/** The teacher's notes of a preset (docs/teachers.md), built from text nodes; hidden for other scenes. */
function renderTeacherNotes(file: string | null): void {
  const notes = file === null ? null : teacherNotes(file);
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

function onFrame(m: Extract<FromWorker, { type: 'frame' }>): void {
  if (held) handBack = held.buffers;
  held = { buffers: m.buffers, discCount: m.discCount, contactCount: m.contactCount, wallCount: m.wallCount, stats: m.stats };
  const s = m.stats;
  for (const v of s.cracks) cracks.push(v);
  if (s.playing !== playing) setPlaying(s.playing);
  updateScales(s);
  history.push({ step: s.step, time: s.time, dt: s.dt, dtCritical: s.dtCritical, contacts: s.contacts, ratio: s.ratio, energy: s.energy, wallForces: [...s.wallForces, ...s.platenForces] });
  recordVtk(m);
  renderStats(s, m.discCount);
  canvas.dataset.step = String(s.step);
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
  vtkFrames.push(snapshotFromFrame(m.buffers, { discs: m.discCount, contacts: m.contactCount, walls: m.wallCount }, m.stats.step, m.stats.time));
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
    o.textContent = format(scene.source === 'link' ? strings.sceneFromLink : strings.sceneFromFile, { name: scene.name });
    options.push(o);
  }
  picker.replaceChildren(...options);
  if (scene) picker.value = scene.source;
}

async function loadPreset(file: string): Promise<void> {
  try {
    const response = await fetch(`./scenes/${file}`);
    if (!response.ok) throw new Error(`HTTP ${response.status}`);
    send({ type: 'init', sceneText: await response.text(), source: `preset:${file}` });
  } catch (error) {
    showError(format(strings.errorFetch, { name: file, reason: String((error as Error).message ?? error) }), '');
  }
}

async function loadFromHash(): Promise<boolean> {
  try {
    const text = await decodeFragment(location.hash);
    if (text === null) return false;
    send({ type: 'init', sceneText: text, source: 'link' });
    return true;
  } catch (error) {
    const reason = error instanceof ShareError && error.code === 'tooLong'
      ? format(strings.linkTooLong, { n: error.size, max: MAX_FRAGMENT_CHARS })
      : format(strings.linkBad, { reason: (error as Error).message });
    errorAfterReady = format(strings.errorLink, { reason });
    showError(errorAfterReady, '');
    return false;
  }
}

async function onSceneText(purpose: 'save' | 'share', name: string, text: string): Promise<void> {
  if (purpose === 'save') {
    download(`${fileStem(name)}.json`, text, 'application/json');
    return;
  }
  try {
    const fragment = await encodeFragment(text);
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

// ---------------------------------------------------------------- transport
function setPlaying(value: boolean): void {
  playing = value;
  setText(playButton, playing ? strings.pause : strings.play);
  playButton.setAttribute('aria-pressed', String(playing));
  stepButton.disabled = playing;
}

function togglePlay(): void {
  setPlaying(!playing);
  if (playing) clearError();
  send({ type: playing ? 'play' : 'pause' });
}

playButton.addEventListener('click', togglePlay);
stepButton.addEventListener('click', () => send({ type: 'step', count: 1 }));
$('reset').addEventListener('click', () => send({ type: 'reset' }));
const speedSelect = $<HTMLSelectElement>('speed');
const sendSpeed = () => {
  const v = speedSelect.value;
  send({ type: 'speed', speed: v === 'fast' || v === 'slow' || v === 'slower' ? v : 'realtime' });
};
speedSelect.addEventListener('change', sendSpeed);
picker.addEventListener('change', () => {
  const v = picker.value;
  if (v.startsWith('preset:')) void loadPreset(v.slice('preset:'.length));
});

document.addEventListener('keydown', (e) => {
  if (e.ctrlKey || e.metaKey || e.altKey) return;
  const target = e.target as HTMLElement;
  if (target.closest('input, select, textarea, button, summary')) return;
  const key = e.key.toLowerCase();
  if (key === ' ') { e.preventDefault(); togglePlay(); }
  else if (key === 's') { if (!playing) send({ type: 'step', count: 1 }); }
  else if (key === 'r') send({ type: 'reset' });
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
  resize();
  plots.configure(strings, scene?.wallCount ?? 0, projector.checked);
  plots.update(history.rows, true);
  draw();
});

// ---------------------------------------------------------------- drag a disc
let dragPointer: number | null = null;
function modelPoint(e: PointerEvent): [number, number] {
  const rect = canvas.getBoundingClientRect();
  return toModel(transform, (e.clientX - rect.left) * dpr, (e.clientY - rect.top) * dpr);
}

const toolSelect = $<HTMLSelectElement>('tool');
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
  dragPointer = e.pointerId;
  canvas.setPointerCapture(e.pointerId);
  send({ type: 'grab', index: best, target: [x, y] });
});
canvas.addEventListener('pointermove', (e) => {
  if (dragPointer !== e.pointerId) return;
  send({ type: 'drag', target: modelPoint(e) });
});
const release = (e: PointerEvent) => {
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
  if (file) send({ type: 'init', sceneText: await file.text(), source: `file:${file.name}` });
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
  const snap = snapshotFromFrame(held.buffers, { discs: held.discCount, contacts: held.contactCount, walls: held.wallCount }, held.stats.step, held.stats.time);
  download(`${stem()}-particles-${held.stats.step}.csv`, particlesCsv(snap.step, snap.time, snap.discs, scene?.materials ?? []), 'text/csv');
});
$('export-vtk').addEventListener('click', () => {
  if (!held) return;
  const frames = vtkFrames.length > 0 ? vtkFrames.slice() : [];
  const last = frames[frames.length - 1];
  if (!last || last.step !== held.stats.step) {
    frames.push(snapshotFromFrame(held.buffers, { discs: held.discCount, contacts: held.contactCount, walls: held.wallCount }, held.stats.step, held.stats.time));
  }
  download(`${stem()}-vtk.zip`, zipFiles(vtkSeries(frames)), 'application/zip');
});
$('export-history').addEventListener('click', () => {
  download(`${stem()}-history.csv`, historyCsv(history.rows, scene?.wallCount ?? 0), 'text/csv');
});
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
  setPlaying(playing);
  buildStats();
  if (held) renderStats(held.stats, held.discCount);
  renderPicker();
  renderParameters();
  renderWarnings();
  renderVtkCount();
  plots.configure(strings, scene?.wallCount ?? 0, projector.checked);
  plots.update(history.rows, true);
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
  drawMilliseconds(): number {
    return drawMilliseconds;
  },
  chainKeys(): string[] {
    return chainKeys.slice();
  },
  discOnScreen(i: number): [number, number] | null {
    if (!held || !(i >= 0 && i < held.discCount)) return null;
    const d = held.buffers.discs;
    return [(transform.offsetX + d[12 * i] * transform.scale) / dpr, (transform.offsetY - d[12 * i + 1] * transform.scale) / dpr];
  },
});

// ---------------------------------------------------------------- start
window.addEventListener('resize', resize);
new ResizeObserver(() => resize()).observe(canvas);
window.addEventListener('hashchange', () => void loadFromHash());
applyLanguage(language);
resize();
send({ type: 'next', buffers: null });
sendSpeed();
void loadFromHash().then((fromLink) => { if (!fromLink) void loadPreset(PRESETS[0].file); });
