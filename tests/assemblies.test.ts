// Graded assemblies (issue 3, item 8; seed 2.1; docs/model-decisions.md "Graded assemblies"): radii from a sieve
// curve, random placement, radius expansion to a target porosity, relaxed with local damping to equilibrium.
import { describe, expect, it } from 'vitest';
import type { SceneInput } from '../src/scenes/schema.ts';
import { SceneError } from '../src/scenes/errors.ts';
import { lensArea } from '../src/engine/measure.ts';
import { runSimulation } from '../src/engine/run.ts';
import { simulate } from './support/run.ts';

const CURVE: [number, number][] = [[0.004, 0], [0.006, 30], [0.008, 60], [0.012, 100]];
const L = 0.1;

function box(porosity: number | undefined, seed = 7): SceneInput {
  const corners: [number, number][] = [[0, 0], [L, 0], [L, L], [0, L]];
  return {
    version: 1, name: 'graded-box', gravity: [0, 0],
    materials: { sand: { density: 2650, normalStiffness: 1e7, shearStiffness: 5e6, friction: 0 } },
    contactModel: { tangential: 'coulomb', localDamping: 0.7 },
    particles: [{ kind: 'grading', material: 'sand', seed, box: [0, 0, L, L], curve: CURVE, ...(porosity === undefined ? {} : { porosity, expansionSteps: 1000 }) }],
    walls: corners.map((from, k) => ({ from, to: corners[(k + 1) % 4], material: 'sand' })),
    neighbor: { skin: 0.0005 },
    run: { untilEquilibrium: true, ratio: 1e-3, maxSteps: 100_000 },
    record: { every: 100_000, particles: false, energy: true, walls: false },
  };
}

describe('graded assemblies', () => {
  it('draw each bin to within half a disc of its area: the achieved grading and porosity match the targets', () => {
    const sim = simulate(box(0.15));
    const [report] = sim.assemblies;
    const total = sim.finalRadius.reduce((s, r) => s + Math.PI * r * r, 0);
    // Each bin's area is within half of its largest disc of T_k = f_k S (docs), so the percent passing at sieve
    // k is within 100 * sum_{bins <= k} pi (d/2)^2 / 2 / total of P_k (a few tenths of a percent here).
    let slack = 0;
    report.grading.forEach(([d, target, achieved], k) => {
      if (k > 0) slack += (100 * (Math.PI * (d / 2) ** 2) / 2) / total;
      expect(Math.abs(achieved! - target)).toBeLessThanOrEqual(slack + 1e-9);
    });
    expect(report.grading.at(-1)![2]).toBeCloseTo(100, 9);
    const bound = CURVE.slice(1).reduce((s, [d]) => s + (Math.PI * (d / 2) ** 2) / 2, 0) / (L * L);
    expect(Math.abs(report.porosity - 0.15)).toBeLessThanOrEqual(bound);
    expect(Math.abs(report.porosity - 0.15)).toBeLessThan(0.01);
    // Largest first, radii inside their bins.
    for (let i = 1; i < sim.discs.count; i++) expect(sim.finalRadius[i]).toBeLessThanOrEqual(sim.finalRadius[i - 1]);
    expect(sim.finalRadius[sim.discs.count - 1]).toBeGreaterThanOrEqual(0.002);
    expect(sim.finalRadius[0]).toBeLessThanOrEqual(0.006);
  });

  it('are placed without overlap at the placement radii, then grow and relax to the target porosity', () => {
    const sim = simulate(box(0.15));
    expect(sim.initialOverlaps.count).toBe(0);
    // placed at r' = c r covering 1 - 0.75 of the box
    const placed = sim.discs.radius.reduce((s, r) => s + Math.PI * r * r, 0);
    expect(placed / (L * L)).toBeCloseTo(0.25, 12);
    const trace = runSimulation(sim);
    expect(trace.summary.stoppedBy).toBe('equilibrium');
    expect(trace.summary.steps).toBeGreaterThan(1000); // never before the expansion is over
    for (let i = 0; i < sim.discs.count; i++) expect(sim.discs.radius[i]).toBe(sim.finalRadius[i]);
    // True porosity of the relaxed box, overlaps subtracted: within 0.01 of the target (the relaxation has
    // pushed the expanded discs apart; what is left is the elastic overlap of the packing's contact forces).
    const { posX, posY, radius } = sim.discs;
    let area = 0, lens = 0;
    for (let i = 0; i < sim.discs.count; i++) {
      area += Math.PI * radius[i] ** 2;
      for (let j = i + 1; j < sim.discs.count; j++) lens += lensArea(Math.hypot(posX[j] - posX[i], posY[j] - posY[i]), radius[i], radius[j]);
    }
    const porosity = 1 - (area - lens) / (L * L);
    expect(Math.abs(porosity - 0.15)).toBeLessThan(0.01);
    // the ledger starts after the expansion; in the relaxation it closes to 1 % of the energy dissipated
    const e = sim.energy!;
    expect(Math.abs(e.residual)).toBeLessThan(0.01 * e.localDamping);
  });

  it('are reproducible from the seed, and differ between seeds', () => {
    const a = simulate(box(0.15, 3)), b = simulate(box(0.15, 3)), c = simulate(box(0.15, 4));
    expect(Array.from(a.discs.posX)).toEqual(Array.from(b.discs.posX));
    expect(Array.from(a.finalRadius)).toEqual(Array.from(b.finalRadius));
    expect(Array.from(a.discs.posX)).not.toEqual(Array.from(c.discs.posX));
  });

  it('refuse bad curves naming the field', () => {
    const bad = (curve: [number, number][], path: string) => {
      const scene = box(0.15);
      (scene.particles[0] as { curve: [number, number][] }).curve = curve;
      try { simulate(scene); } catch (e) {
        expect(e).toBeInstanceOf(SceneError);
        expect((e as SceneError).issues.map((i) => i.path)).toContain(path);
        return;
      }
      throw new Error('not refused');
    };
    bad([[0.004, 0], [0.004, 100]], 'particles.0.curve.1.0');
    bad([[0.004, 0], [0.006, 50], [0.008, 40], [0.01, 100]], 'particles.0.curve.2.1');
    bad([[0.004, 10], [0.006, 100]], 'particles.0.curve.0.1');
    bad([[0.004, 0], [0.006, 90]], 'particles.0.curve.1.1');
    bad([[1e-7, 0], [2e-7, 100]], 'particles'); // a billion discs: above the cap, refused before any draw
  });
});
