// The biaxial test (issue 7, scene 7): public/scenes/biaxial-dense.json and biaxial-loose.json.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parseScene } from '../../src/scenes/load.ts';
import { Simulation } from '../../src/engine/simulation.ts';

interface Curve { strain: number[]; phi: number[]; volumetric: number[]; confining: number[] }

/** Axial strain, mobilised friction angle asin((s1 - s3)/(s1 + s3)) (degrees) and volumetric strain (compression
 *  positive), from the lid's and the servo wall's positions and forces, 40 times over the run. */
function shear(file: string): Curve {
  const scene = parseScene(JSON.parse(readFileSync(new URL(`../../public/scenes/${file}`, import.meta.url), 'utf8')));
  const sim = new Simulation(scene);
  const w = sim.walls;
  const h0 = w.startY[2] - w.startY[0], w0 = w.startX[1] - w.startX[3];
  const steps = (scene.run as { steps: number }).steps;
  const curve: Curve = { strain: [], phi: [], volumetric: [], confining: [] };
  for (let n = 1; n <= steps; n++) {
    sim.step();
    if (n % Math.round(steps / 40) !== 0) continue;
    const h = w.startY[2] - w.startY[0], width = w.startX[1] - w.startX[3];
    const s1 = w.forceY[2] / width, s3 = w.forceX[1] / h;
    curve.strain.push(1 - h / h0);
    curve.phi.push((Math.asin((s1 - s3) / (s1 + s3)) * 180) / Math.PI);
    curve.volumetric.push(1 - (h * width) / (h0 * w0));
    curve.confining.push(s3);
  }
  return curve;
}

describe('the biaxial test scenes', () => {
  it('dense: peak, softening and dilatancy; loose: contraction; both toward one critical-state angle', () => {
    // Expected (critical-state soil mechanics; Rowe's stress-dilatancy): a dense sand's friction angle rises to a
    // peak above the loose one's, then falls as it dilates; a loose sand contracts; at large strain both tend to
    // the same critical-state angle. Measured: dense peak 37 degrees, 27.5 at 9.5 % strain, dilating by 4 %
    // after its peak; loose 22-26 degrees, contracting by 2 %. The margins below are a few degrees inside these,
    // wide against the grain-scale rattle of a 700-grain sample.
    const dense = shear('biaxial-dense.json');
    const loose = shear('biaxial-loose.json');
    const peak = Math.max(...dense.phi);
    const atPeak = dense.phi.indexOf(peak);
    const end = (c: Curve) => c.phi.slice(-4).reduce((a, b) => a + b) / 4;
    expect(peak).toBeGreaterThan(Math.max(...loose.phi) + 5);
    expect(peak - end(dense)).toBeGreaterThan(5);
    // dilatancy after the peak (volumetric strain falls by more than 2 %), contraction of the loose sample
    expect(Math.max(...dense.volumetric.slice(0, atPeak + 1)) - dense.volumetric.at(-1)!).toBeGreaterThan(0.02);
    expect(loose.volumetric.at(-1)!).toBeGreaterThan(0.01);
    expect(Math.abs(end(dense) - end(loose))).toBeLessThan(6);
    // the servo keeps the confining stress near its 100 kPa (read over the shrinking sample height: up to +15 %)
    for (const s3 of [...dense.confining, ...loose.confining]) expect(Math.abs(s3 / 1e5 - 1)).toBeLessThan(0.2);
  });
});
