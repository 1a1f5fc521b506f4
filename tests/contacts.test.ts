// Contact detection: the cell list (and the Verlet list with a skin) finds exactly the brute-force contact set
// on random polydisperse assemblies with size ratios 1 to 10, at every step of a run; a skin changes nothing.
import { describe, expect, it } from 'vitest';
import { Mulberry32 } from '../src/scenes/rng.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import type { Simulation } from '../src/engine/simulation.ts';
import { GLASS, pileInBox } from '../src/scenes/library.ts';
import { simulate, stateHash } from './support/run.ts';

/** Discs at random positions (overlaps allowed: many contacts), radii uniform in [r, ratio r]. */
function cloud(count: number, ratio: number, seed: number, skin: number, withWalls: boolean): SceneInput {
  const rng = new Mulberry32(seed);
  const rmin = 0.002;
  const size = Math.sqrt(count) * rmin * (1 + ratio) * 0.9;
  const discs = Array.from({ length: count }, () => ({
    x: size * rng.next(), y: size * rng.next(), radius: rmin * (1 + (ratio - 1) * rng.next() ** 3),
    vx: rng.next() - 0.5, vy: rng.next() - 0.5,
  }));
  return {
    version: 1,
    name: 'cloud',
    gravity: [0, -9.81],
    materials: { g: { ...GLASS, normalStiffness: 1e4, shearStiffness: 5e3 } },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'none' },
    particles: [{ kind: 'list', material: 'g', discs }],
    walls: withWalls ? [
      { from: [0, 0], to: [size, 0], material: 'g' },
      { from: [0, size], to: [0, 0], material: 'g', velocity: [0.05, 0] },
      { from: [size * 0.3, size * 0.7], to: [size * 0.7, size * 0.2], material: 'g', spin: 2 },
    ] : [],
    neighbor: { skin },
    // Deep random overlaps on purpose: the guards would stop this cloud at once.
    guards: { maxOverlap: 100, maxTravel: 100, warnTravel: 100 },
    timeStep: { mode: 'auto', fraction: 0.5, every: 1 },
  };
}

function bruteForce(sim: Simulation): { discs: Set<string>; walls: Set<string> } {
  const { posX, posY, radius, motion, count } = sim.discs;
  const discs = new Set<string>();
  for (let i = 0; i < count; i++) {
    for (let j = i + 1; j < count; j++) {
      if (motion[i] !== 0 && motion[j] !== 0) continue;
      const dx = posX[j] - posX[i], dy = posY[j] - posY[i], s = radius[i] + radius[j];
      if (dx * dx + dy * dy <= s * s) discs.add(`${i}-${j}`);
    }
  }
  const walls = new Set<string>();
  const w = sim.walls;
  for (let i = 0; i < count; i++) {
    for (let k = 0; k < w.count; k++) {
      const ax = w.startX[k], ay = w.startY[k], ex = w.endX[k] - ax, ey = w.endY[k] - ay;
      const px = posX[i] - ax, py = posY[i] - ay;
      const u = Math.min(1, Math.max(0, (px * ex + py * ey) / (ex * ex + ey * ey)));
      const dx = ax + u * ex - posX[i], dy = ay + u * ey - posY[i];
      if (dx * dx + dy * dy <= radius[i] * radius[i]) walls.add(`${i}-${k}`);
    }
  }
  return { discs, walls };
}

function engineContacts(sim: Simulation): { discs: Set<string>; walls: Set<string> } {
  const collect = (list: typeof sim.neighbors.discPairs) => {
    const out = new Set<string>();
    for (let i = 0; i < sim.discs.count; i++) {
      for (let k = list.rowStart[i]; k < list.rowStart[i + 1]; k++) if (list.active[k]) out.add(`${i}-${list.partner[k]}`);
    }
    return out;
  };
  return { discs: collect(sim.neighbors.discPairs), walls: collect(sim.neighbors.wallPairs) };
}

describe('cell list and Verlet list against brute force', () => {
  it('radii over a factor 50 fall into separate size classes, each with its own grid', () => {
    const sim = simulate(cloud(300, 50, 3, 0, false));
    const levels = (sim.neighbors as unknown as { levels: { count: number }[] }).levels;
    expect(levels.length).toBeGreaterThanOrEqual(5); // log2(50) = 5.6
    expect(levels.reduce((n, l) => n + l.count, 0)).toBe(300);
  });

  it.each([
    [1, 0],
    [3, 0],
    [10, 0],
    [10, 0.001],
    [1, 0.0005],
    [50, 0],
    [50, 0.002],
  ])('size ratio 1:%s, skin %s m: identical contact sets at every step', (ratio, skin) => {
    const sim = simulate(cloud(300, ratio, 11 + ratio, skin, true));
    let checked = 0;
    for (let n = 0; n < 60; n++) {
      const expected = bruteForce(sim); // positions at t, the ones the step's contact pass uses
      sim.step();
      const got = engineContacts(sim);
      expect(got.discs).toEqual(expected.discs);
      expect(got.walls).toEqual(expected.walls);
      checked += expected.discs.size + expected.walls.size;
    }
    expect(checked).toBeGreaterThan(60 * 100); // the assembly is dense: the test compares real contact sets
  });

  it('a Verlet skin gives the bit-identical run of rebuilding every step, with fewer builds', () => {
    // Forces are summed in the same (i, j) order whatever the candidate list holds beyond the contacts.
    const a = simulate(cloud(400, 4, 5, 0, true));
    const b = simulate(cloud(400, 4, 5, 0.004, true));
    for (let n = 0; n < 300; n++) { a.step(); b.step(); }
    expect(stateHash(b)).toBe(stateHash(a));
    const c = simulate(pileInBox({ count: 300, skin: 0 }));
    const d = simulate(pileInBox({ count: 300, skin: 0.001 }));
    for (let n = 0; n < 3000; n++) { c.step(); d.step(); }
    expect(stateHash(d)).toBe(stateHash(c));
    expect(d.neighbors.stats.builds).toBeLessThan(c.neighbors.stats.builds / 5);
  });

  it('no dangerous rebuild in a violent run with a skin; a list that had lost a contact would be counted', () => {
    // The half-skin rule: no pair can close the skin before some disc has moved half of it, so a rebuild never
    // finds a contact the previous list lacked between two discs that stayed within s/2 (LAMMPS's "dangerous").
    const sim = simulate(cloud(400, 4, 5, 0.002, true));
    for (let n = 0; n < 2000; n++) sim.step();
    expect(sim.neighbors.stats.builds).toBeGreaterThan(20);
    expect(sim.neighbors.stats.dangerous).toBe(0);
    // The counter itself: replace the current list by an empty one (a list that missed every pair) and rebuild
    // with nothing moved: the contacts found now were lacking, between discs that did not move.
    expect(sim.lastContacts).toBeGreaterThan(0);
    sim.neighbors.discPairs = sim.neighbors.discPairs.sibling(16);
    sim.neighbors.rebuild();
    expect(sim.neighbors.stats.dangerous).toBe(1);
  });
});
