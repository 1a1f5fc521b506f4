// The silo (issue 7, scene 6): public/scenes/silo.json, built by src/scenes/builders/silo.ts.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parseScene } from '../../src/scenes/load.ts';
import type { SceneInput } from '../../src/scenes/schema.ts';
import { Simulation } from '../../src/engine/simulation.ts';
import { SILO } from '../../src/lab/silo.ts';

const base = JSON.parse(readFileSync(new URL('../../public/scenes/silo.json', import.meta.url), 'utf8')) as SceneInput;
const W = SILO.width, d = SILO.grainDiameter;

/** The settled fill with the floor's orifice `D` grain diameters wide (0: closed). */
function withOrifice(D: number): Simulation {
  const scene = structuredClone(base);
  const w = D * d;
  scene.walls = D === 0
    ? [{ from: [0, 0], to: [W, 0], material: 'steel' }, scene.walls![2], scene.walls![3]]
    : [{ from: [0, 0], to: [(W - w) / 2, 0], material: 'steel' }, { from: [(W + w) / 2, 0], to: [W, 0], material: 'steel' }, scene.walls![2], scene.walls![3]];
  return new Simulation(parseScene(scene));
}

describe('the silo scene', () => {
  it("Janssen: the walls carry part of the fill's weight, so the floor carries well below it", () => {
    // Janssen (1895): friction on the walls takes up the weight above a depth of about W / (2 K mu_w), so the
    // floor of a fill 5.8 widths deep carries less than its weight; with friction fully mobilised
    // (mu_w = 0.5 and K = sigma_xx / sigma_yy from the circles, about 0.8) it would carry only 22 %. Settled, not flowing, the walls'
    // friction is only partly mobilised: 69 % measured. Asserted: below 80 %, above the full-mobilisation bound.
    const sim = withOrifice(0);
    const sample = sim.step({ particles: false, energy: false, walls: true }, true)!;
    const weight = sim.discs.mass.reduce((a, b) => a + b, 0) * 9.81;
    const floor = -sample.wallForces![0][1];
    expect(floor / weight).toBeLessThan(0.8);
    const circles = sample.measurements!;
    const K = circles.slice(0, 4).reduce((a, m) => a + m.stress[0] / m.stress[3], 0) / 4;
    let top = 0;
    for (let i = 0; i < sim.discs.count; i++) top = Math.max(top, sim.discs.posY[i]);
    const lambda = W / (2 * K * 0.5);
    expect(floor / weight).toBeGreaterThan((lambda / top) * (1 - Math.exp(-top / lambda)));
    // the vertical stress grows downward, less than hydrostatically near the floor
    expect(circles[0].stress[3]).toBeGreaterThan(circles[4].stress[3]);
  });

  it('Beverloo: the discharge rate grows as (D - 1.5 d)^(3/2) with the orifice width D', () => {
    // Beverloo (1961), in 2D: W = C rho_b sqrt(g) (D - k d)^(3/2), k about 1.5. The rate is the number of grains
    // removed below the floor per second, between the 50th and the 250th (the steady part). Fitted exponent:
    // 1.58 measured; tolerance 0.3 (three widths, 200 grains each: rates to about 7 %).
    const widths = [5, 6, 8];
    const rates = widths.map((D) => {
      const sim = withOrifice(D);
      for (let n = 0; n < 60_000 && sim.removed.length < 260; n++) sim.step();
      expect(sim.removed.length).toBeGreaterThanOrEqual(251); // it flows (no arch)
      return 200 / (sim.removed[250].time - sim.removed[50].time);
    });
    const xs = widths.map((D) => Math.log(D - 1.5)), ys = rates.map(Math.log);
    const mx = xs.reduce((a, b) => a + b) / 3, my = ys.reduce((a, b) => a + b) / 3;
    const slope = xs.reduce((a, x, k) => a + (x - mx) * (ys[k] - my), 0) / xs.reduce((a, x) => a + (x - mx) ** 2, 0);
    expect(Math.abs(slope - 1.5)).toBeLessThan(0.3);
  });
});
