/**
 * The speed-accuracy dial (issue 14 part 4): per preset, the positions "exact", "classroom" and "fast" of the
 * committed study (public/plots/dial.json, written by `npm run bench:accuracy`; docs/speed-vs-error.md "The
 * dial"), each labelled with the cost it saves and the error it costs as the study measured them, and a line
 * saying whether the run on screen is scaled (mass scaling, softening) and its inertial number where it has one.
 * Choosing a position reopens the preset with those knobs (a merge patch: time step, local damping, `scaling`);
 * the page computes nothing here, it shows the study's numbers.
 */
import dialData from '../../public/plots/dial.json';
import { format, formatNumber, type Language, type Strings } from './i18n/index.ts';
import type { Json } from '../io/merge-patch.ts';

export type PositionName = 'exact' | 'classroom' | 'fast';
export interface DialPosition {
  name: PositionName;
  /** The knobs the position sets: f always; s_k, s_m and alpha where it turns them. */
  setting: { fraction: number; stiffness?: number; mass?: number; damping?: number };
  /** The error of the question's answer against the study's converged reference, % (2 digits). */
  errorPercent: number;
  /** Particle-steps of the reference over those of this position. */
  speedup: number;
}
export interface DialScene { question: string; title: string; positions: DialPosition[] }

export const DIAL = dialData as unknown as { scenes: Record<string, DialScene> };

/** The merge patch that gives a preset a position's knobs (docs/scene-format.md "Share links": RFC 7386). */
export function positionPatch(p: DialPosition): Json {
  const { fraction, stiffness, mass, damping } = p.setting;
  return {
    timeStep: { mode: 'auto', fraction },
    scaling: stiffness !== undefined || mass !== undefined ? { mass: mass ?? 1, stiffness: stiffness ?? 1 } : null,
    ...(damping !== undefined ? { contactModel: { localDamping: damping } } : {}),
  };
}

/** A position's label: how much cheaper, and how far from the exact answer, in the page's language. */
export function positionLabel(scene: DialScene, p: DialPosition, strings: Strings, language: Language): string {
  return format(strings.dialLabel, {
    position: strings[`dial_${p.name}` as const],
    speedup: formatNumber(p.speedup, language, 2),
    question: questionName(scene, strings),
    error: formatNumber(p.errorPercent, language, 2),
  });
}

/** The question's name in the page's language (the study's English title where the table lacks it). */
function questionName(scene: DialScene, strings: Strings): string {
  const key = `dialQ_${scene.question.replace(/-/g, '_')}`;
  return key in strings ? strings[key as keyof Strings] : scene.title;
}

/** Says whether the run is scaled, and its inertial number (with its verdict) where the scene defines one. */
export function scalingLine(scaling: { mass: number; stiffness: number } | null, inertial: number | null, strings: Strings, language: Language): string {
  const parts: string[] = [];
  parts.push(scaling ? format(strings.dialScaled, { mass: formatNumber(scaling.mass, language, 3), stiffness: formatNumber(scaling.stiffness, language, 3) }) : strings.dialNotScaled);
  if (inertial !== null) {
    const verdict = inertial < 1e-3 ? strings.dialQuasiStatic : inertial < 1e-2 ? strings.dialTransitional : strings.dialInertial;
    parts.push(format(strings.dialInertialNumber, { value: formatNumber(inertial, language, 2), verdict }));
  }
  return parts.join(' ');
}

/** The dial's panel: mounted once into `root`; `show` after each scene is ready. */
export class Dial {
  private readonly buttons = new Map<PositionName | 'scene', HTMLButtonElement>();
  private readonly label: HTMLParagraphElement;
  private readonly line: HTMLParagraphElement;
  private file: string | null = null;
  private chosen: PositionName | 'scene' = 'scene';
  private state: { scaling: { mass: number; stiffness: number } | null; inertial: number | null } = { scaling: null, inertial: null };

  constructor(private readonly root: HTMLElement, private readonly open: (file: string, patch: Json | undefined) => void) {
    const heading = document.createElement('h2');
    heading.id = 'dial-heading';
    const group = document.createElement('div');
    group.setAttribute('role', 'group');
    for (const name of ['scene', 'exact', 'classroom', 'fast'] as const) {
      const b = document.createElement('button');
      b.type = 'button';
      b.dataset.position = name;
      b.addEventListener('click', () => this.choose(name));
      this.buttons.set(name, b);
      group.append(b);
    }
    this.label = document.createElement('p');
    this.label.className = 'note';
    this.line = document.createElement('p');
    this.line.className = 'note';
    this.line.setAttribute('role', 'status');
    root.append(heading, group, this.label, this.line);
  }

  /** A scene is ready: its preset (null for a file or link), whether it was opened by the dial, its scaling. */
  show(file: string | null, scaling: { mass: number; stiffness: number } | null, inertial: number | null, fromDial: boolean, strings: Strings, language: Language): void {
    this.file = file;
    if (!fromDial) this.chosen = 'scene';
    this.state = { scaling, inertial };
    this.render(strings, language);
  }

  render(strings: Strings, language: Language): void {
    const scene = this.file !== null ? DIAL.scenes[this.file] : undefined;
    this.root.hidden = false;
    const heading = this.root.querySelector('h2')!;
    heading.textContent = strings.dialHeading;
    for (const [name, b] of this.buttons) {
      b.textContent = name === 'scene' ? strings.dialScene : strings[`dial_${name}` as const];
      b.hidden = scene === undefined;
      b.setAttribute('aria-pressed', String(name === this.chosen));
      const p = scene?.positions.find((x) => x.name === name);
      b.title = p ? positionLabel(scene!, p, strings, language) : '';
    }
    const p = scene?.positions.find((x) => x.name === this.chosen);
    this.label.textContent = scene === undefined ? '' : p ? positionLabel(scene, p, strings, language) : format(strings.dialSceneLabel, { question: questionName(scene, strings) });
    this.line.textContent = scalingLine(this.state.scaling, this.state.inertial, strings, language);
  }

  private choose(name: PositionName | 'scene'): void {
    const scene = this.file !== null ? DIAL.scenes[this.file] : undefined;
    if (!scene || this.file === null) return;
    this.chosen = name;
    const p = scene.positions.find((x) => x.name === name);
    this.open(this.file, p ? positionPatch(p) : undefined);
  }
}
