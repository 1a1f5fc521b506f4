// The LAMMPS export (src/io/lammps.ts): what it writes, and what it refuses, naming the field.
import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import type { SceneInput } from '../src/scenes/schema.ts';
import { lammpsDeck, LammpsExportError } from '../src/io/lammps.ts';
import { simulate } from './support/run.ts';

const drops = JSON.parse(readFileSync(new URL('./lammps/drops.json', import.meta.url), 'utf8')) as SceneInput;

describe('LAMMPS export', () => {
  it('writes every disc, the per-pair laws and the walls as planes', () => {
    const deck = lammpsDeck(simulate(drops), 100, 10);
    expect(deck.data).toContain('4 atoms');
    expect(deck.data).toContain('2 atom types');
    // glass-steel: K_n in series 2e6 * 4e6 / 6e6, e = min(0.6, 0.8), mu = min(0.4, 0.3), x_gamma_t = sqrt(K_s/K_n)
    expect(deck.input).toMatch(/pair_coeff 1 2 hooke 1333333.333\d* 0.6\d* tangential linear_history 666666.666\d* 0.7071\d* 0.3 damping coeff_restitution limit_damping/);
    expect(deck.input).toContain('yplane 0 NULL');
  });

  it('writes two opposite walls of one material on one axis as one plane pair (xplane lo hi), as a LAMMPS user does', () => {
    // a box: floor, left and right walls; the side walls share one fix, the floor has its own
    const box = structuredClone(drops);
    box.walls = [
      { from: [-0.1, 0], to: [0.3, 0], material: 'steel' },
      { from: [-0.05, 0.4], to: [-0.05, 0], material: 'steel' },
      { from: [0.25, 0], to: [0.25, 0.4], material: 'steel' },
    ];
    const deck = lammpsDeck(simulate(box), 10, 10);
    const walls = deck.input.split('\n').filter((l) => l.startsWith('fix wall'));
    const types = Number(/(\d+) atom types/.exec(deck.data)![1]);
    expect(walls).toHaveLength(2 * types); // one fix per axis and disc type, not one per wall
    expect(walls.some((l) => / xplane -0\.05 0\.25$/.test(l))).toBe(true);
    expect(walls.some((l) => / yplane 0 NULL$/.test(l))).toBe(true);
    expect(deck.input).toContain('fix integrate free nve/sphere disc');
    expect(deck.input).toContain('set type 1 density/disc 2500');
  });

  const refused = (change: (s: SceneInput) => void, path: string) => {
    const scene = structuredClone(drops);
    change(scene);
    try { lammpsDeck(simulate(scene), 10, 10); } catch (e) {
      expect(e).toBeInstanceOf(LammpsExportError);
      expect((e as LammpsExportError).path).toBe(path);
      return;
    }
    throw new Error('not refused');
  };

  it('refuses what LAMMPS cannot express the same way', () => {
    refused((s) => { s.contactModel = { ...s.contactModel, rolling: 'linear' }; }, 'contactModel.rolling');
    refused((s) => { s.contactModel = { ...s.contactModel, localDamping: 0.7 }; }, 'contactModel.localDamping');
    // a law the export does not write is refused by its option, not dropped (constant cohesion here)
    refused((s) => { s.contactModel = { ...s.contactModel, cohesion: 'constant' }; }, 'contactModel.cohesion');
    refused((s) => { s.walls![0].velocity = [0.1, 0]; }, 'walls.0.velocity');
    refused((s) => { s.walls![0].to = [0.3, 0.1]; }, 'walls.0');
    refused((s) => { s.walls!.push({ from: [-0.1, 0.05], to: [0.3, 0.05], material: 'steel' }); }, 'walls.1');
    refused((s) => { s.bonds = [{ kind: 'contact', gap: 1e-6, normalStrength: 1, shearStrength: 1 }]; }, 'bonds');
  });
});
