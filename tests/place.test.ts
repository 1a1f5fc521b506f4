// A disc placed by hand between steps (Simulation.place: the page's drag while paused and its arrow keys):
// refused where it would overlap, and its work booked in the ledger (docs/model-decisions.md "Energy ledger").
import { describe, expect, it } from 'vitest';
import { pileInBox } from '../src/scenes/library.ts';
import { MOTION_FIXED } from '../src/scenes/motion.ts';
import { simulate } from './support/run.ts';

function settledPile() {
  const sim = simulate(pileInBox({ count: 100, fraction: 0.2, restitution: 0.5 }));
  const steps = Math.round(1 / sim.dt);
  for (let n = 0; n < steps; n++) sim.step();
  return sim;
}

function topmost(sim: ReturnType<typeof settledPile>): number {
  const y = sim.discs.posY;
  let top = 0;
  for (let i = 1; i < sim.discs.count; i++) if (y[i] > y[top]) top = i;
  return top;
}

describe('placing a disc by hand', () => {
  it('lifts the top disc of a settled pile, and the ledger books the lift as boundary work', () => {
    const sim = settledPile();
    const i = topmost(sim);
    const before = sim.energy!;
    const d = sim.discs;
    const h = 0.05;
    const mgh = d.mass[i] * 9.81 * h;
    expect(sim.place(i, d.posX[i], d.posY[i] + h)).toBeNull();
    expect(d.velX[i]).toBe(0);
    expect(d.velY[i]).toBe(0);
    // It falls back and settles: 0.5 s.
    const steps = Math.round(0.5 / sim.dt);
    for (let n = 0; n < steps; n++) sim.step();
    const after = sim.energy!;
    const dissipated = after.dashpot + after.slip + after.localDamping - (before.dashpot + before.slip + before.localDamping);
    // The hand did m g h (its kinetic energy at rest in a settled pile is negligible), plus the strain of its contacts.
    expect(after.boundaryWork - before.boundaryWork).toBeGreaterThan(0.9 * mgh);
    expect(after.boundaryWork - before.boundaryWork).toBeLessThan(1.1 * mgh);
    // The residual: as for the pile's own fall (tests/conservation.test.ts: under 2 % of the energy dissipated
    // at dt = 0.2 dt_crit). Unbooked, the lift would add all of m g h to it.
    expect(dissipated).toBeGreaterThan(0.5 * mgh);
    expect(Math.abs(after.residual - before.residual)).toBeLessThan(0.02 * dissipated);
    expect(0.02 * dissipated).toBeLessThan(0.1 * mgh);
  });

  it('refuses a place where the disc would overlap, a fixed disc and a non-finite point, and changes nothing', () => {
    const sim = settledPile();
    const i = topmost(sim);
    const d = sim.discs;
    const other = i === 0 ? 1 : 0;
    const x = d.posX[i], y = d.posY[i], work = sim.energy!.boundaryWork;
    expect(sim.place(i, d.posX[other], d.posY[other])).toBe('overlap');
    expect(sim.place(i, x, -0.001)).toBe('overlap'); // through the floor
    expect(sim.place(i, Number.NaN, y)).toBe('not-finite');
    d.setMotion(other, MOTION_FIXED);
    expect(sim.place(other, x, y + 0.05)).toBe('not-free');
    expect([d.posX[i], d.posY[i], sim.energy!.boundaryWork]).toEqual([x, y, work]);
  });
});

describe('the page worker\'s paused drag (placeToward)', () => {
  it('stops a disc dragged into another against it, where place accepts it', async () => {
    const { placeToward } = await import('../worker/host.ts');
    const sim = settledPile();
    const i = topmost(sim);
    const d = sim.discs;
    // Straight down through the pile to the floor: it stops against the first disc in its way.
    const x0 = d.posX[i], y0 = d.posY[i];
    expect(placeToward(sim, i, x0, d.radius[i])).toBe(true);
    expect(d.posY[i]).toBeGreaterThan(2 * d.radius[i]);
    expect(d.posY[i]).toBeLessThanOrEqual(y0);
    expect(sim.placeRefusal(i, d.posX[i], d.posY[i])).toBeNull();
  });
});

describe('the page worker\'s equilibrium event', () => {
  it('needs the discs at rest, not only a small ratio: a disc rolling steadily is not in equilibrium', async () => {
    const { atRest, EQUILIBRIUM_RATIO } = await import('../worker/host.ts');
    const { readFileSync } = await import('node:fs');
    const { parseSceneText } = await import('../src/scenes/load.ts');
    const { Simulation } = await import('../src/engine/simulation.ts');
    const slope = new Simulation(parseSceneText(readFileSync(new URL('../public/scenes/slope.json', import.meta.url), 'utf8')));
    // the page review saw "equilibrium" marked at 0.8 s: the ratio falls below the limit while both discs move
    while (slope.time < 3 && !(slope.ratio !== null && slope.ratio < EQUILIBRIUM_RATIO)) slope.step(null, true);
    expect(slope.ratio!).toBeLessThan(EQUILIBRIUM_RATIO);
    expect(atRest(slope)).toBe(false);
    // a pile settled with local damping (PFC's 0.7): the ratio under the limit and every disc still
    const pile = simulate(pileInBox({ count: 100, fraction: 0.5, restitution: 0.5, localDamping: 0.7 }));
    while (pile.time < 3 && !(pile.ratio !== null && pile.ratio < EQUILIBRIUM_RATIO && pile.time > 0.5)) pile.step(null, true);
    for (let n = 0; n < 5000; n++) pile.step(null, true);
    expect(pile.ratio!).toBeLessThan(EQUILIBRIUM_RATIO);
    expect(atRest(pile)).toBe(true);
  });
});
