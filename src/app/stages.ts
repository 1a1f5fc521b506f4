/**
 * A staged run in the page (scene `stages`, docs/model-decisions.md "Staged runs"): the list of stages, each with
 * what ends it in words, the one running marked, and "Next stage" to end it now (the worker's `nextStage`).
 */
import { format, type Language, type Strings } from './i18n/index.ts';
import { formatPlain, formatQuantity } from './units.ts';
import { LABELS_HU } from './i18n/scenes-hu.ts';

export interface StageItem {
  name: string;
  until: Record<string, unknown> | null;
  maxSteps: number | null;
}

/** A threshold of the schema: { above } or { below } (either, or both). */
function bound(t: unknown, say: (v: number) => string, strings: Strings): string {
  const o = t as { above?: number; below?: number };
  const parts: string[] = [];
  if (o.above !== undefined) parts.push(format(strings.stageAbove, { v: say(o.above) }));
  if (o.below !== undefined) parts.push(format(strings.stageBelow, { v: say(o.below) }));
  return parts.join(', ');
}

/** What ends a stage, in words: "ratio below 1·10⁻⁵ or 0.5 s". */
export function untilText(stage: StageItem, strings: Strings, language: Language): string {
  const u = stage.until;
  if (u === null) return stage.maxSteps === null ? strings.stageInstant : format(strings.stageSteps, { n: formatPlain(stage.maxSteps, language) });
  const parts: string[] = [];
  const q = (v: number, unit: 'N' | 'Pa' | 'm' | 's' | '') => formatQuantity(v, unit, language, 3);
  if (typeof u.steps === 'number') parts.push(format(strings.stageSteps, { n: formatPlain(u.steps, language) }));
  if (typeof u.time === 'number') parts.push(format(strings.stageTime, { t: q(u.time, 's') }));
  if (typeof u.ratio === 'number') parts.push(format(strings.stageRatio, { v: formatPlain(u.ratio, language, 2) }));
  if (u.wallForce) parts.push(`${format(strings.stageWallForce, { wall: String((u.wallForce as { wall: string }).wall) })} ${bound(u.wallForce, (v) => q(v, 'N'), strings)}`);
  if (u.wallDisplacement) { const w = u.wallDisplacement as { wall: string; above: number }; parts.push(format(strings.stageWallMoved, { wall: w.wall, d: q(w.above, 'm') })); }
  if (u.stress) { const s = u.stress as { circle: string; component: string }; parts.push(`${format(strings.stageStress, { circle: s.circle, c: s.component })} ${bound(u.stress, (v) => q(v, 'Pa'), strings)}`); }
  if (u.porosity) parts.push(`${format(strings.stagePorosity, { circle: (u.porosity as { circle: string }).circle })} ${bound(u.porosity, (v) => formatPlain(v, language, 3), strings)}`);
  if (typeof u.bondsBroken === 'number') parts.push(format(strings.stageBonds, { n: formatPlain(u.bondsBroken, language) }));
  if (typeof u.peakDrop === 'number') parts.push(format(strings.stagePeak, { p: formatPlain(100 * u.peakDrop, language, 3) }));
  return parts.join(strings.stageOr);
}

/** Fills the stage list (or hides the panel without stages). */
export function renderStages(panel: HTMLElement, list: HTMLOListElement, stages: readonly StageItem[], current: number, strings: Strings, language: Language): void {
  panel.hidden = stages.length === 0;
  list.replaceChildren(...stages.map((stage, k) => {
    const li = document.createElement('li');
    const name = document.createElement('strong');
    name.textContent = language === 'hu' ? LABELS_HU[stage.name] ?? stage.name : stage.name;
    li.append(name, ' ', untilText(stage, strings, language));
    if (k === current) li.setAttribute('aria-current', 'step');
    if (k < current) li.classList.add('done');
    return li;
  }));
}
