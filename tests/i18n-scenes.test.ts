// The Hungarian texts of the scenes (issue 13, item 8): every preset has its name and description in SCENES_HU,
// every material of the scene files its name in MATERIALS_HU, and docs/teachers.hu.md keeps the English notes'
// structure (the scene markers the page looks up, in order, one `## ` section each) and every number of each section.
import { describe, expect, it } from 'vitest';
import { readdirSync, readFileSync } from 'node:fs';
import { PRESETS } from '../src/app/scenes.ts';
import { labelHu, MATERIALS_HU, SCENES_HU } from '../src/app/i18n/scenes-hu.ts';
import { teacherNotes } from '../src/app/teachers.ts';
import { studySvgHu, studyTextHu } from '../src/app/i18n/plots-hu.ts';

const read = (path: string) => readFileSync(new URL(path, import.meta.url), 'utf8');
const english = read('../docs/teachers.md');
const hungarian = read('../docs/teachers.hu.md');
const scene = (file: string) => JSON.parse(read(`../public/scenes/${file}`)) as
  { name: string; description: string; materials: Record<string, unknown> };

/** The numbers of a text as written in English (1,375 and 0.5) or Hungarian (1 375 and 0,5), in the English form. */
function numbers(text: string, language: 'en' | 'hu'): string[] {
  const grouped = language === 'en'
    ? text.replace(/(\d),(?=\d{3}(?!\d))/g, '$1')
    : text.replace(/(\d)[ \u00a0\u2009\u202f](?=\d{3}(?!\d))/g, '$1');
  const pattern = language === 'en' ? /\d+(?:\.\d+)?(?:e[+-]?\d+)?/g : /\d+(?:,\d+)?(?:e[+-]?\d+)?/g;
  return (grouped.match(pattern) ?? []).map((n) => n.replace(',', '.'));
}

/** The numbers whose count differs between the two texts, as "number: English count, Hungarian count". */
function numberDifferences(en: string, hu: string): string[] {
  const count = (list: string[]) => list.reduce((m, n) => m.set(n, (m.get(n) ?? 0) + 1), new Map<string, number>());
  const a = count(numbers(en, 'en'));
  const b = count(numbers(hu, 'hu'));
  return [...new Set([...a.keys(), ...b.keys()])]
    .filter((n) => a.get(n) !== b.get(n))
    .map((n) => `${n}: en ${a.get(n) ?? 0}, hu ${b.get(n) ?? 0}`);
}

const markers = (text: string) => text.split('\n').map((l) => l.trim()).filter((l) => /^<!-- scene: .* -->$/.test(l));
const sections = (text: string) => text.split(/^## /m);

describe('the Hungarian scene texts', () => {
  it('numbers are compared in one form: decimal comma and digit-group spaces normalised', () => {
    expect(numbers('1 875 és 1\u2009875 szemcse, 0,5; 0,30 és 1,3e5 N, e^2', 'hu'))
      .toEqual(numbers('1,875 and 1875 grains, 0.5, 0.30 and 1.3e5 N, e^2', 'en'));
    expect(numberDifferences('D = 5, 6 and 8 d', 'D = 5, 6 és 9 d')).toEqual(['8: en 1, hu 0', '9: en 0, hu 1']);
  });

  it('every preset has a Hungarian name and description that keep the English numbers', () => {
    for (const { file } of PRESETS) {
      const hu = SCENES_HU[file];
      expect(hu, file).toBeDefined();
      expect(hu.name.trim().length, `${file} name`).toBeGreaterThan(0);
      expect(hu.description.trim().length, `${file} description`).toBeGreaterThan(0);
      const en = scene(file);
      expect(numberDifferences(en.name, hu.name).join('; '), `${file} name`).toBe('');
      expect(numberDifferences(en.description, hu.description).join('; '), `${file} description`).toBe('');
    }
  });

  it('every material of the preset files has a Hungarian name', () => {
    const missing = PRESETS.flatMap(({ file }) => Object.keys(scene(file).materials)
      .filter((key) => !(MATERIALS_HU[key]?.trim().length > 0)).map((key) => `${file}: ${key}`));
    expect(missing.join('; ')).toBe('');
  });

  it('every label of the presets (measurement circles, depth profiles) has its Hungarian, numbers carried over', () => {
    const labels = PRESETS.flatMap(({ file }) => {
      const s = JSON.parse(read(`../public/scenes/${file}`)) as { measure?: { label?: string }[]; profiles?: { name: string; reference?: { label: string } }[] };
      return [...(s.measure ?? []).flatMap((c) => (c.label ? [c.label] : [])), ...(s.profiles ?? []).flatMap((p) => [p.name, ...(p.reference ? [p.reference.label] : [])])];
    });
    expect(labels.length).toBeGreaterThan(15);
    expect(labels.filter((l) => labelHu(l) === l)).toEqual([]);
    expect(labelHu('under tyre A, 12 cm deep')).toBe('az A kerék alatt, 12 cm mélyen');
    expect(labelHu('4.5 cm above the outlet')).toBe('a kifolyó felett 4,5 cm');
    expect(labelHu('no such label 3')).toBe('no such label 3');
  });

  it('docs/teachers.hu.md has the English scene markers in the same order and as many sections', () => {
    expect(markers(english).length).toBeGreaterThan(0);
    expect(markers(hungarian).join('\n')).toBe(markers(english).join('\n'));
    expect(sections(hungarian).length).toBe(sections(english).length);
    for (const { file } of PRESETS) {
      const notes = teacherNotes(file, hungarian);
      expect(notes, file).not.toBeNull();
      expect(notes!.blocks.length, file).toBe(teacherNotes(file, english)!.blocks.length);
    }
  });

  it('each Hungarian section keeps every number of its English section', () => {
    const en = sections(english);
    const hu = sections(hungarian);
    const differences = en.flatMap((section, k) => numberDifferences(section, hu[k] ?? '')
      .map((d) => `section ${k} (${section.split('\n')[0].trim()}): ${d}`));
    expect(differences.join('\n')).toBe('');
  });

  it('every text of the study\'s pictures (public/plots/*.svg) with a word in it has its Hungarian; numbers get a decimal comma', () => {
    const texts = readdirSync(new URL('../public/plots/', import.meta.url)).filter((f) => f.endsWith('.svg'))
      .flatMap((f) => [...read(`../public/plots/${f}`).matchAll(/<text\b[^>]*>([^<]*)<\/text>/g)].map((m) => m[1]));
    expect(texts.length).toBeGreaterThan(50);
    const untranslated = [...new Set(texts.filter((t) => /[a-z]{2}/i.test(t) && studyTextHu(t) === t))];
    expect(untranslated).toEqual([]);
    expect(studyTextHu('0.05')).toBe('0,05');
    expect(studyTextHu('≤1e-14')).toBe('≤1e-14');
    expect(studyTextHu('seed spread 9.5 %')).toMatch(/^9,5 % /);
    // only the texts change, the markup stays
    const svg = '<svg><text x="1.5" y="2">head-on impact</text><line x1="0.5"/><text>0.3</text></svg>';
    expect(studySvgHu(svg)).toBe('<svg><text x="1.5" y="2">frontális ütközés</text><line x1="0.5"/><text>0,3</text></svg>');
  });
});
