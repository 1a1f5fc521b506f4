// Large generated groups are numbered in spatial order (docs/model-decisions.md "Numbering of large generated
// groups"): a `random` or `grading` group of SPATIAL_NUMBERING_MIN (4,096) discs or more is renumbered by
// src/scenes/spatial-order.ts's strips once the scene is placed; smaller groups keep their placement order.
import { describe, expect, it } from 'vitest';
import { buildScene, SPATIAL_NUMBERING_MIN } from '../src/scenes/build.ts';
import { parseScene } from '../src/scenes/load.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { spatialOrder } from '../src/scenes/spatial-order.ts';
import { Simulation } from '../src/engine/simulation.ts';

const glass = { density: 2500, normalStiffness: 1e6, shearStiffness: 5e5, friction: 0.5, restitution: 0.5 };

function scene(particles: SceneInput['particles']): SceneInput {
  return {
    version: 1, name: 'numbering', gravity: [0, 0], materials: { glass },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous' },
    particles, walls: [], timeStep: { mode: 'auto', fraction: 0.5 }, run: { steps: 10 },
  };
}

/** `count` discs of radius 4-6 mm at random in a 1.6 x 0.8 m box (about a third of it covered at 5,000). */
const randomGroup = (count: number) => ({ kind: 'random' as const, material: 'glass', count, seed: 11, box: [0, 0, 1.6, 0.8] as [number, number, number, number], radius: [0.004, 0.006] as [number, number] });

const range = (a: Float64Array, first: number, end: number) => a.subarray(first, end);
const isIdentity = (order: Int32Array) => order.every((k, m) => k === m);
const key = (x: number, y: number, r: number) => `${x},${y},${r}`;

describe('spatial numbering of large generated groups', () => {
  it('renumbers a random group of 4,096 discs or more, and leaves one of 4,095 in placement order', () => {
    expect(SPATIAL_NUMBERING_MIN).toBe(4096);
    const small = buildScene(parseScene(scene([randomGroup(4095)]))).discs;
    const big = buildScene(parseScene(scene([randomGroup(4096)]))).discs;
    // The spatial order of a renumbered group is itself (ties broken by id), and a random group's is not.
    expect(isIdentity(spatialOrder(big.x, big.y, big.radius))).toBe(true);
    expect(isIdentity(spatialOrder(small.x, small.y, small.radius))).toBe(false);
    // Placement is sequential: the 4,096-disc group places the 4,095 discs of the smaller one first, then one more;
    // renumbering moves discs, it makes none (the same x, y, r to the bit).
    const bigDiscs = new Set(Array.from({ length: big.count }, (_, i) => key(big.x[i], big.y[i], big.radius[i])));
    for (let i = 0; i < small.count; i++) expect(bigDiscs.has(key(small.x[i], small.y[i], small.radius[i]))).toBe(true);
    expect(bigDiscs.size).toBe(4096);
  });

  it('puts neighbours close in id: strips of two mean diameters, serpentine', () => {
    const d = buildScene(parseScene(scene([randomGroup(5000)]))).discs;
    let rsum = 0;
    for (let i = 0; i < d.count; i++) rsum += d.radius[i];
    const w = (4 * rsum) / d.count;
    const bottom = Math.min(...d.y);
    const strip = (i: number) => Math.floor((d.y[i] - bottom) / w); // the box is wider than tall: strips along x
    for (let i = 1; i < d.count; i++) {
      const s0 = strip(i - 1), s1 = strip(i);
      expect(s1).toBeGreaterThanOrEqual(s0);
      if (s1 === s0) expect(s0 % 2 === 0 ? d.x[i] >= d.x[i - 1] : d.x[i] <= d.x[i - 1]).toBe(true);
    }
  });

  it('renumbers only within the big group: an earlier list group keeps its ids', () => {
    const list = { kind: 'list' as const, material: 'glass', discs: [{ x: -0.1, y: 0.5, radius: 0.01 }, { x: -0.2, y: 0.1, radius: 0.02 }] };
    const d = buildScene(parseScene(scene([list, randomGroup(4200)]))).discs;
    expect([d.x[0], d.y[0], d.radius[0], d.x[1], d.y[1], d.radius[1]]).toEqual([-0.1, 0.5, 0.01, -0.2, 0.1, 0.02]);
    expect(isIdentity(spatialOrder(range(d.x, 2, d.count), range(d.y, 2, d.count), range(d.radius, 2, d.count)))).toBe(true);
  });

  it("carries a grading group's expansion with its discs: r'/r = c for every disc, and r after the expansion", () => {
    // Diameters 8-12 mm at porosity 0.2 in a 1.2 x 0.6 m box: about 7,000 discs, placed at r' = c r, grown in 300
    // steps (slow enough for the guard: grown in 100 the discs overlap by half a radius; the length changes nothing
    // checked here).
    const grading = {
      kind: 'grading' as const, material: 'glass', seed: 5, box: [0, 0, 1.2, 0.6] as [number, number, number, number],
      curve: [[0.008, 0], [0.012, 100]] as [number, number][], porosity: 0.2, expansionSteps: 300,
    };
    const built = buildScene(parseScene(scene([grading])));
    const g = built.growth[0];
    expect(g.to.length).toBeGreaterThanOrEqual(SPATIAL_NUMBERING_MIN);
    expect(isIdentity(spatialOrder(built.discs.x, built.discs.y, g.to))).toBe(true);
    // The placement scale c = sqrt((1 - n_p) A_box / sum pi r^2) is one number for the group: after renumbering every
    // disc's r' / r is still c (a disc whose r' moved without its r would break this by up to 1.5 = 12/8).
    const c = g.from[0] / g.to[0];
    for (let i = 0; i < g.to.length; i++) {
      expect(built.discs.radius[i]).toBe(g.from[i]);
      expect(g.from[i] / g.to[i]).toBeCloseTo(c, 12);
    }
    // The true radii came out of the sieve sorted largest first; renumbered, they are not (they follow space).
    expect(Array.from(g.to).every((r, i) => i === 0 || r <= g.to[i - 1])).toBe(false);
    const sim = new Simulation(parseScene(scene([grading])));
    for (let n = 0; n <= grading.expansionSteps; n++) sim.step(); // the step after the expansion starts at the true radii
    for (let i = 0; i < g.to.length; i++) expect(sim.discs.radius[i]).toBe(g.to[i]);
  });
});
