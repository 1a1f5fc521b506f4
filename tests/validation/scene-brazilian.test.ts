// The Brazilian test (issue 7, scene 8): public/scenes/brazilian.json, built by src/scenes/builders/brazilian.ts.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parseScene } from '../../src/scenes/load.ts';
import { BRAZILIAN } from '../../src/lab/brazilian.ts';
import { runScene } from '../../src/engine/run.ts';

const FILE = new URL('../../public/scenes/brazilian.json', import.meta.url);

/**
 * Elastic stress (Pa, compression positive) averaged over a circle of radius rho at the centre of a disc of radius
 * R, thickness t, under a radial pressure on the two arcs |theta| <= alpha about the vertical diameter, whose
 * vertical resultant is P. Superposed Flamant solutions, 2 dF (e.d)/(pi t r) e(x)e from each load element plus
 * the uniform -(sum dF)/(2 pi R t) that clears the rim (Hondros 1959; alpha -> 0 gives the point-load centre
 * values 6P/(pi D t) and -2P/(pi D t)). Averaged by the midpoint rule on a 120 x 120 grid.
 */
function elasticAverage(P: number, R: number, t: number, alpha: number, rho: number): { sxx: number; syy: number } {
  const n = 64;
  // pressure p per unit arc: P = sum over the top arc of p R t dtheta cos(theta) = 2 p R t sin(alpha)
  const dF = P / (2 * Math.sin(alpha)) * ((2 * alpha) / n);
  const loads: [number, number][] = [];
  for (let k = 0; k < n; k++) {
    const th = -alpha + (k + 0.5) * ((2 * alpha) / n);
    loads.push([R * Math.sin(th), R * Math.cos(th)], [-R * Math.sin(th), -R * Math.cos(th)]);
  }
  const uniform = -(dF * loads.length) / (2 * Math.PI * R * t);
  let sxx = 0, syy = 0, cells = 0;
  const g = 120;
  for (let a = 0; a < g; a++) {
    for (let b = 0; b < g; b++) {
      const x = -rho + ((a + 0.5) * 2 * rho) / g, y = -rho + ((b + 0.5) * 2 * rho) / g;
      if (x * x + y * y > rho * rho) continue;
      cells++;
      let px = uniform, py = uniform;
      for (const [ax, ay] of loads) {
        const rx = x - ax, ry = y - ay, r = Math.hypot(rx, ry);
        const ex = rx / r, ey = ry / r;
        const dot = (ex * -ax + ey * -ay) / R; // e . d, d = -A/R inward
        const s = (2 * dF * dot) / (Math.PI * t * r);
        px += s * ex * ex;
        py += s * ey * ey;
      }
      sxx += px;
      syy += py;
    }
  }
  return { sxx: sxx / cells, syy: syy / cells };
}

describe('the Brazilian test scene', () => {
  it('splits along the loaded diameter in tension, after an elastic stage that matches the elastic solution', () => {
    const scene = parseScene(JSON.parse(readFileSync(FILE, 'utf8')));
    const { simulation: sim, trace } = runScene(scene);
    const D = BRAZILIAN.diameter, R = D / 2, t = scene.thickness;
    const [cx] = BRAZILIAN.centre;
    // The load P: the force of the specimen on the upper platen (the driven discs moving down).
    const upper = Array.from(trace.driven, (i) => sim.scene.particles[0].kind === 'list' && (sim.scene.particles[0].discs[i].vy ?? 0) < 0);
    const load = trace.samples.map((s) => s.drivenForces!.reduce((sum, f, k) => sum + (upper[k] ? f[1] : 0), 0));
    const peak = Math.max(...load);
    const atPeak = load.indexOf(peak);
    // 1. Elastic stage: at the first sample above 40 % of the peak, the centre circle's stress against the elastic
    //    disc under the two flat ends' load (30 degree arcs), averaged over the same circle. Tolerances: 20 % on the
    //    vertical stress and 35 % on the (six times smaller) tension: a circle of ~90 random grains, in a disc of
    //    ~500, is not a continuum (its stress fluctuates by ~10 % from grain to grain of the cut).
    const k = load.findIndex((p) => p > 0.4 * peak);
    expect(k).toBeGreaterThan(0);
    expect(k).toBeLessThan(atPeak);
    const m = trace.samples[k].measurements![0];
    const elastic = elasticAverage(load[k], R, t, Math.PI / 12, scene.measure[0].radius);
    expect(m.stress[0]).toBeLessThan(0); // tension across the loaded diameter
    expect(Math.abs(m.stress[3] / elastic.syy - 1)).toBeLessThan(0.2);
    expect(Math.abs(m.stress[0] / elastic.sxx - 1)).toBeLessThan(0.35);
    // 2. It fails: after the peak the load falls below half of it.
    expect(Math.min(...load.slice(atPeak))).toBeLessThan(0.5 * peak);
    // 3. The crack: most broken bonds lie in the central band |x - x_c| < 0.3 R (37 % of the disc's area), and
    //    they break in tension.
    const breaks = trace.summary.bondBreaks!;
    expect(breaks.length).toBeGreaterThan(20);
    const central = breaks.filter((b) => Math.abs(b.x - cx) < 0.3 * R).length;
    expect(central / breaks.length).toBeGreaterThan(0.5);
    expect(breaks.filter((b) => b.mode === 'tension').length / breaks.length).toBeGreaterThan(0.9);
  });
});
