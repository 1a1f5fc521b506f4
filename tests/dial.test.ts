// The page's speed-accuracy dial (src/app/dial.ts) shows the committed study's numbers, not guesses: every
// position of public/plots/dial.json is the row of docs/speed-vs-error.md "The dial" (the same bench run writes
// both: bench/accuracy/report.ts), its label prints them, and its patch opens the preset with those knobs.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { DIAL, positionLabel, positionPatch, scalingLine } from '../src/app/dial.ts';
import { en } from '../src/app/i18n/en.ts';
import { hu } from '../src/app/i18n/hu.ts';
import { formatNumber } from '../src/app/i18n/index.ts';
import { applyMergePatch, type Json } from '../src/io/merge-patch.ts';
import { parseSceneText } from '../src/scenes/load.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { PRESETS } from '../src/app/scenes.ts';

const report = readFileSync(new URL('../docs/speed-vs-error.md', import.meta.url), 'utf8');
const preset = (file: string) => readFileSync(new URL(`../public/scenes/${file}`, import.meta.url), 'utf8');

/** The report's dial table: question title -> position -> [error cell, saved cell]. */
function dialTable(): Map<string, Map<string, [string, string]>> {
  const out = new Map<string, Map<string, [string, string]>>();
  const start = report.indexOf('## The dial');
  const end = report.indexOf('\n## ', start + 1);
  for (const line of report.slice(start, end).split('\n')) {
    const cells = line.split('|').map((c) => c.trim());
    if (cells.length < 6 || !['exact', 'classroom', 'fast'].includes(cells[2])) continue;
    if (!out.has(cells[1])) out.set(cells[1], new Map());
    out.get(cells[1])!.set(cells[2], [cells[4], cells[5]]);
  }
  return out;
}

describe('the speed-accuracy dial', () => {
  const table = dialTable();
  const scenes = Object.entries(DIAL.scenes);

  it('covers presets of the picker, three positions each', () => {
    expect(scenes.length).toBeGreaterThanOrEqual(5);
    for (const [file, scene] of scenes) {
      expect(PRESETS.some((p) => p.file === file), file).toBe(true);
      expect(scene.positions.map((p) => p.name)).toEqual(['exact', 'classroom', 'fast']);
    }
  });

  it("labels each position with the study's measured error and saving, as the report prints them", () => {
    for (const [file, scene] of scenes) {
      const rows = table.get(scene.title);
      expect(rows, `${file}: "${scene.title}" in the report's dial table`).toBeDefined();
      for (const p of scene.positions) {
        const [error, saved] = rows!.get(p.name)!;
        expect(`${file} ${p.name}: ${p.errorPercent} %`).toBe(`${file} ${p.name}: ${Number(error.replace(' %', ''))} %`);
        expect(`${file} ${p.name}: ${p.speedup}x`).toBe(`${file} ${p.name}: ${Number(saved.replace('x', ''))}x`);
        const label = positionLabel(scene, p, en, 'en');
        expect(label).toContain(`${formatNumber(p.speedup, 'en', 2)}x`);
        expect(label).toContain(`${formatNumber(p.errorPercent, 'en', 2)} %`);
        expect(positionLabel(scene, p, hu, 'hu')).toContain('-szor');
      }
    }
  });

  it("opens the preset with the position's knobs (its time step fraction and scaling)", () => {
    for (const [file, scene] of scenes) {
      for (const p of scene.positions) {
        const text = JSON.stringify(applyMergePatch(JSON.parse(JSON.stringify(parseSceneText(preset(file)))) as Json, positionPatch(p)));
        const opened = parseSceneText(text);
        expect(opened.timeStep).toMatchObject({ mode: 'auto', fraction: p.setting.fraction });
        expect(opened.scaling?.mass ?? 1).toBe(p.setting.mass ?? 1);
        expect(opened.scaling?.stiffness ?? 1).toBe(p.setting.stiffness ?? 1);
        if (p.setting.damping !== undefined) expect(opened.contactModel.localDamping).toBe(p.setting.damping);
      }
    }
  });

  it('says whether a run is scaled and judges its inertial number', () => {
    expect(scalingLine(null, null, en, 'en')).toBe(en.dialNotScaled);
    expect(scalingLine({ mass: 100, stiffness: 0.1 }, 7.3e-3, en, 'en')).toMatch(/masses x100 .* stiffnesses x0\.1\. Inertial number I = 0\.0073: between quasi-static/);
    // the biaxial preset is quasi-static as it stands (I = gamma_dot d sqrt(rho/p) = 0.5 1/s x 4.5 mm x 0.16 = 4e-4)
    const biaxial = new Simulation(parseSceneText(preset('biaxial-dense.json')));
    expect(biaxial.inertialNumber!).toBeGreaterThan(2e-4);
    expect(biaxial.inertialNumber!).toBeLessThan(1e-3);
  });
});
