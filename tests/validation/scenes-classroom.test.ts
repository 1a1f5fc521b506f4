// The classroom scenes of public/scenes/ (issue 7), each run headless and checked against its physics.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parseScene } from '../../src/scenes/load.ts';
import { Simulation } from '../../src/engine/simulation.ts';
import { reposeAngle } from '../../src/lab/repose.ts';
import { dampingRatioFromRestitution } from '../../src/laws/damping-viscous.ts';
import { springDashpotImpact } from '../support/analytic.ts';

const load = (file: string) => new Simulation(parseScene(JSON.parse(readFileSync(new URL(`../../public/scenes/${file}`, import.meta.url), 'utf8'))));
const G = 9.81;

describe('bouncing and restitution (bounce.json)', () => {
  it('each disc rebounds to e_c^2 of its drop, e_c the restitution of the clipped spring-dashpot', () => {
    const sim = load('bounce.json');
    const n = sim.discs.count;
    const R = sim.discs.radius[0];
    const y0 = Float64Array.from(sim.discs.posY);
    const landed = new Uint8Array(n), left = new Uint8Array(n);
    const apex = new Float64Array(n).fill(-Infinity);
    const wp = sim.neighbors.wallPairs;
    while (sim.time < 1.2) {
      sim.step();
      for (let i = 0; i < n; i++) {
        const touching = wp.rowStart[i + 1] > wp.rowStart[i] && wp.active[wp.rowStart[i]] === 1;
        if (touching) { if (left[i]) left[i] = 2; landed[i] = 1; }
        else if (landed[i] && !left[i]) left[i] = 1;
        if (left[i] === 1) apex[i] = Math.max(apex[i], sim.discs.posY[i]);
      }
    }
    const m = sim.discs.mass[0];
    const K = sim.wallMaterials.normalStiffness[0];
    const w0 = Math.sqrt(K / m);
    for (let i = 0; i < n; i++) {
      const material = sim.scene.particles[0].kind === 'list' ? sim.scene.particles[0].discs[i].material! : '';
      const e = sim.scene.materials[material].restitution;
      const beta = dampingRatioFromRestitution(e);
      const exact = springDashpotImpact(m, K, beta, 1, true).restitution;
      const ratio = (apex[i] - R) / (y0[i] - R);
      // O(dt) bound of the dashpot at t - dt/2 on the restitution (tests/impact.test.ts): beta w0 dt (1 + e),
      // doubled for the square; plus the static sag m g / K at the apex and the drop (below 1e-4 of it).
      const bound = 2 * beta * w0 * sim.dt * (1 + e) + 1e-3;
      expect(Math.abs(ratio / exact ** 2 - 1)).toBeLessThan(bound);
    }
  });
});

describe('wave in a chain (chain.json)', () => {
  it('carries a pulse at the long-wave speed d sqrt(k/m), less the lag of its dispersive peak', () => {
    const sim = load('chain.json');
    const d = 2 * sim.discs.radius[1];
    const k = sim.materials.normalStiffness[0];
    const w = Math.sqrt(k / sim.discs.mass[1]);
    const c = d * w;
    // Peak velocity times of chain discs 10 and 40 (ids 11 and 41), before the pulse reaches the far end.
    const probes = [11, 41];
    const best = probes.map(() => ({ v: 0, t: 0 }));
    while (sim.time < 50 / w) {
      const t = sim.time;
      sim.step();
      probes.forEach((p, q) => { if (sim.discs.velX[p] > best[q].v) best[q] = { v: sim.discs.velX[p], t }; });
    }
    const speed = (d * (probes[1] - probes[0])) / (best[1].t - best[0].t);
    // A chain of equal masses kicked at its end: the n-th mass moves as J_2n(2 w t), whose peak is at
    // 2 w t = 2n + 0.8086 (2n)^(1/3) (Airy asymptotics): the peak lags the front, and between masses 11 and 41 it
    // travels at 30 / (30 + 0.4043 ((82)^(1/3) - (22)^(1/3))) = 0.980 c (measured: 0.969 c). Tolerance 2 %: the striker's contact is
    // unilateral, not the bonded first link of the closed form.
    const lag = (n: number) => n + 0.4043 * Math.cbrt(2 * n);
    const expected = (c * 30) / (lag(41) - lag(11));
    expect(Math.abs(speed / expected - 1)).toBeLessThan(0.02);
    expect(speed).toBeLessThan(c);
  });
});

describe('rolling and sliding down a slope (slope.json)', () => {
  it('the rough disc rolls at 2/3 g sin(theta), the frictionless one slides at g sin(theta)', () => {
    const sim = load('slope.json');
    const w = sim.scene.walls[0];
    const ex = w.to[0] - w.from[0], ey = w.to[1] - w.from[1], L = Math.hypot(ex, ey);
    const tx = ex / L, ty = ey / L; // down the slope
    const sinT = -ty;
    // along-slope speed samples between 0.1 s and 0.4 s (after landing, before the bottom), fitted by a line
    const ts: number[] = [], v: number[][] = [[], []];
    while (sim.time < 0.4) {
      sim.step();
      if (sim.time < 0.1) continue;
      ts.push(sim.time);
      for (let i = 0; i < 2; i++) v[i].push(sim.discs.velX[i] * tx + sim.discs.velY[i] * ty);
    }
    const slope = (ys: number[]) => {
      const mt = ts.reduce((a, b) => a + b) / ts.length, my = ys.reduce((a, b) => a + b) / ys.length;
      let num = 0, den = 0;
      ts.forEach((t, k) => { num += (t - mt) * (ys[k] - my); den += (t - mt) ** 2; });
      return num / den;
    };
    // rolling without slip (tan theta = 0.5 < 3 mu = 2.4): (m + I/R^2) a = m g sin theta, I = m R^2/2.
    // Tolerance 2 %: the contact's lever arm is R - delta/2 (delta/R ~ 1e-3) and the landing bounce has died out.
    expect(Math.abs(slope(v[0]) / ((2 / 3) * G * sinT) - 1)).toBeLessThan(0.02);
    expect(Math.abs(slope(v[1]) / (G * sinT) - 1)).toBeLessThan(0.02);
  });
});

describe('pile and angle of repose (heap.json)', () => {
  /** The heap's angle (degrees): lines fitted to the top of each 12 mm column between 20 % and 80 % of its height. */
  function heapAngle(friction: number, rollingFriction: number): number {
    const scene = JSON.parse(readFileSync(new URL('../../public/scenes/heap.json', import.meta.url), 'utf8'));
    for (const m of Object.values<{ friction: number; rollingFriction: number }>(scene.materials)) { m.friction = friction; m.rollingFriction = rollingFriction; }
    const sim = new Simulation(parseScene(scene));
    for (let n = 0; n < 20_000; n++) sim.step(); // 1.3 s: each heap's angle is at its plateau by 10,000 steps (measured every 5,000 to 40,000)
    return reposeAngle(sim, 0.012);
  }

  it('stands steeper with more friction and with rolling resistance', () => {
    // Expected (the lesson, and what DEM studies of disc heaps report): round discs without rolling resistance
    // roll away and make a flat heap; rolling resistance and friction each raise the angle. Measured here at
    // 20,000 steps: 22.5 degrees (mu 0.6, mu_r 0.3), 9.6 (mu_r 0), 9.7 (mu 0.2); at 40,000: 22.5, 10.7, 9.7 (the
    // rolling discs' heap wanders by 2 degrees as it creeps). A 5 degree margin is well above the few-degree
    // scatter of a 300-grain heap's flanks.
    const both = heapAngle(0.6, 0.3);
    expect(both).toBeGreaterThan(heapAngle(0.6, 0) + 5);
    expect(both).toBeGreaterThan(heapAngle(0.2, 0.3) + 5);
  });
});

describe('two discs (two-discs.json)', () => {
  it("restitution and contact time of the clipped spring-dashpot; spin from friction, angular momentum conserved", () => {
    const sim = load('two-discs.json');
    const d = sim.discs;
    const m = d.mass[0];
    const K = sim.materials.normalStiffness[0];
    const e = sim.scene.materials.glass.restitution;
    const beta = dampingRatioFromRestitution(e);
    const normalSpeed = () => {
      const dx = d.posX[1] - d.posX[0], dy = d.posY[1] - d.posY[0], r = Math.hypot(dx, dy);
      return ((d.velX[1] - d.velX[0]) * dx + (d.velY[1] - d.velY[0]) * dy) / r;
    };
    const angular = () => {
      let L = 0;
      for (let i = 0; i < 2; i++) L += d.mass[i] * (d.posX[i] * d.velY[i] - d.posY[i] * d.velX[i]) + d.inertia[i] * d.angVel[i];
      return L;
    };
    const vIn = -normalSpeed();
    const L0 = angular();
    let start = -1, end = -1;
    for (let n = 0; n < 2000 && end < 0; n++) {
      const t = sim.time;
      sim.step();
      if (sim.lastContacts > 0 && start < 0) start = t;
      if (sim.lastContacts === 0 && start >= 0) end = t;
    }
    const exact = springDashpotImpact(m / 2, K, beta, vIn, true);
    const w0 = Math.sqrt(K / (m / 2));
    // restitution within the O(dt) bound beta w0 dt (1 + e) (tests/impact.test.ts), duration within 2 dt
    expect(Math.abs(normalSpeed() / vIn / exact.restitution - 1)).toBeLessThan(beta * w0 * sim.dt * (1 + e) + 1e-3);
    expect(Math.abs(end - start - exact.overlapDuration)).toBeLessThan(2 * sim.dt);
    // the oblique offset sets both discs spinning, equally (equal discs, equal and opposite contact moments about
    // the common contact point), and angular momentum about the origin is conserved to round-off
    expect(Math.abs(d.angVel[0])).toBeGreaterThan(0.1);
    expect(d.angVel[1]).toBeCloseTo(d.angVel[0], 10);
    // L is sampled with velocities at t - dt/2: compare over the impact, where leapfrog keeps it to round-off
    expect(Math.abs(angular() - L0)).toBeLessThan(1e-12 * Math.abs(d.mass[0] * 0.02 * 1));
  });
});

describe('why real sand stands steeper (clumps.json)', () => {
  it('after its 12,000 steps the clumps and the rolling-resistance discs stand far steeper than the round discs', () => {
    const sim = load('clumps.json');
    for (let n = 0; n < 12_000; n++) sim.step();
    const d = sim.discs, width = 0.35, bin = 2 * 0.003171;
    const angles = [0, 1, 2].map((k) => {
      const top = new Float64Array(Math.ceil(width / bin));
      for (let i = 0; i < d.count; i++) {
        const x = d.posX[i] - k * width;
        if (x >= 0 && x < width) top[Math.floor(x / bin)] = Math.max(top[Math.floor(x / bin)], d.posY[i] + d.radius[i]);
      }
      // the surface's slope where it lies between 20 % and 80 % of the pile's height (as clumps-repose.test.ts)
      const highest = Math.max(...top), xs: number[] = [], ys: number[] = [];
      top.forEach((h, b) => { if (h > 0.2 * highest && h < 0.8 * highest) { xs.push(b * bin); ys.push(h); } });
      const mx = xs.reduce((a, b) => a + b, 0) / xs.length, my = ys.reduce((a, b) => a + b, 0) / ys.length;
      let sxy = 0, sxx = 0;
      xs.forEach((x, q) => { sxy += (x - mx) * (ys[q] - my); sxx += (x - mx) ** 2; });
      return (Math.atan(-sxy / sxx) * 180) / Math.PI;
    });
    // docs/teachers.md: about 10, 25 and 25 degrees. The collapse is chaotic (a change at round-off moves a pile by
    // degrees); clumps-repose.test.ts measures the seed-to-seed spread of such piles, 3.2 degrees for clumps and 1.7
    // for round discs, so each pile is asserted within two of those of the notes, and the ordering
    expect(Math.abs(angles[0] - 10)).toBeLessThan(2 * 1.7);
    expect(Math.abs(angles[1] - 25)).toBeLessThan(2 * 3.2);
    expect(Math.abs(angles[2] - 25)).toBeLessThan(2 * 3.2);
    expect(Math.min(angles[1], angles[2])).toBeGreaterThan(angles[0]);
  }, 60_000);
});
