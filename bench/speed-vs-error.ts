/**
 * Speed against error (`npm run bench`, second part): five scenes with a known answer, each run with the time step
 * swept from 0.02 to 1.0 of the critical one; for each run the error against the closed form and the cost (wall
 * time per simulated second, particle-steps per second). Writes docs/speed-vs-error.md with one SVG plot of error
 * against cost per scene, so a user reads off which time step to choose. A run a guard stops is marked unstable.
 * Options (for the smoke test, tests/validation/bench-smoke.test.ts): --fractions 0.6,1,3 (a part of the sweep)  --once (one
 * run per point, not repeats up to 0.2 s)  --out DIR (write DIR/speed-vs-error.md and DIR/plots/ only, not docs/
 * and the page's public/plots/).
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';
import { parseScene } from '../src/scenes/load.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { SimulationError } from '../src/engine/errors.ts';
import { dampingRatioFromRestitution } from '../src/laws/damping-viscous.ts';
import { discOnFloor, discOnIncline, headOnPair, pileInBox } from '../src/scenes/library.ts';
import { springDashpotImpact } from '../src/verify/closed-forms.ts';
import { flag, option } from './options.ts';

const once = flag('--once');
const outDir = option('--out', '') || null;

/** Up to 1 as an automatic step; above 1 as a fixed dt = f dt_crit(t = 0) with a warning, to find the edge. */
const FRACTIONS = [0.02, 0.05, 0.1, 0.2, 0.4, 0.6, 0.8, 1.0, 1.5, 2.0, 3.0];

interface Point {
  fraction: number;
  error: number | null;
  steps: number;
  discs: number;
  wallSeconds: number;
  simulatedSeconds: number;
  unstable: string | null;
}

interface Case {
  name: string;
  what: string;
  expected: string;
  /** Builds the scene for a time-step fraction, runs it, returns the error (relative). */
  run: (fraction: number) => { sim: Simulation; error: number };
}

function withFraction(scene: SceneInput, fraction: number, every = 1): SceneInput {
  if (fraction <= 1) return { ...scene, timeStep: { mode: 'auto', fraction, every } };
  const probe = new Simulation(parseScene({ ...scene, timeStep: { mode: 'auto', fraction: 1 } }));
  return { ...scene, timeStep: { mode: 'fixed', dt: fraction * probe.dtCritical, aboveCritical: 'warn' } };
}

/** Steps until the first contact has come and gone. */
function throughImpact(sim: Simulation): void {
  let seen = false;
  for (let n = 0; n < 1_000_000; n++) {
    sim.step();
    if (sim.lastContacts > 0) seen = true;
    else if (seen) return;
  }
}

const K = 5e5; // GLASS contact stiffness (series of two 1e6 N/m bodies)

const CASES: Case[] = [
  {
    name: 'head-on impact',
    what: 'two discs, e = 0.5, viscous dashpot with the no-pull clip: the restitution coefficient',
    expected: 'the exact clipped spring-dashpot oscillator: 0.55028 (src/verify/closed-forms.ts)',
    run: (f) => {
      const sim = new Simulation(parseScene(withFraction(headOnPair({ restitution: 0.5 }), f)));
      throughImpact(sim);
      const m = sim.discs.mass[0] / 2;
      const exact = springDashpotImpact(m, K, dampingRatioFromRestitution(0.5), 2, true).restitution;
      const measured = (sim.discs.velX[1] - sim.discs.velX[0]) / 2;
      return { sim, error: Math.abs(measured - exact) / exact };
    },
  },
  {
    name: 'oblique impact',
    what: 'a disc hits a floor at v_n = 0.01 m/s with slip 0.006 m/s, mu = 0.5, K_s = K_n/3: the spin after impact',
    expected: 'sticking throughout, the slip reverses: R w = -4/3 u0 (tests/oblique.test.ts)',
    run: (f) => {
      const scene = discOnFloor({ tangential: 'coulomb', friction: 0.5, tangentialSpeed: 0.006, speed: 0.01 });
      const sim = new Simulation(parseScene(withFraction(scene, f)));
      throughImpact(sim);
      const exact = (-4 / 3) * 0.006;
      return { sim, error: Math.abs(sim.discs.angVel[0] * 0.01 - exact) / Math.abs(exact) };
    },
  },
  {
    name: 'rolling on an incline',
    what: 'a disc rolls from rest down a 20 degree slope (mu = 0.5 > tan/3) for 0.2 s: its speed',
    expected: 'v = 2/3 g sin(theta) t for rolling without slip (disc inertia m R^2/2)',
    run: (f) => {
      const theta = (20 * Math.PI) / 180;
      const scene = discOnIncline(theta, 0.5);
      const sim = new Simulation(parseScene(withFraction(scene, f, 10)));
      while (sim.time < 0.2) sim.step();
      const speed = Math.hypot(sim.discs.velX[0], sim.discs.velY[0]);
      const exact = (2 / 3) * 9.81 * Math.sin(theta) * (sim.time - sim.dt / 2);
      return { sim, error: Math.abs(speed - exact) / exact };
    },
  },
  {
    name: 'settled column',
    what: '60 discs settle in a box with local damping 0.7 until the unbalanced ratio is 1e-6: the walls\' load',
    expected: 'the total weight (statics)',
    run: (f) => {
      const scene = withFraction(pileInBox({ count: 60, localDamping: 0.7, restitution: 0.5 }), f, 10);
      scene.run = { untilEquilibrium: true, ratio: 1e-6, maxSteps: 2_000_000 };
      const sim = new Simulation(parseScene(scene), { ledger: false });
      for (let n = 0; n < 2_000_000; n++) {
        sim.step(null, false, 1e-6);
        if (sim.ratio !== null && sim.ratio < 1e-6) break;
      }
      let weight = 0, load = 0;
      for (let i = 0; i < sim.discs.count; i++) weight += sim.discs.mass[i] * 9.81;
      for (let k = 0; k < sim.walls.count; k++) load -= sim.walls.forceY[k];
      return { sim, error: Math.abs(load - weight) / weight };
    },
  },
  {
    name: 'energy ledger',
    what: '100 frictional, damped discs pour into a box for 0.5 s: the ledger\'s residual',
    expected: 'zero (energy is conserved: stored + dissipated - boundary work), relative to the energy dissipated',
    run: (f) => {
      const sim = new Simulation(parseScene(withFraction(pileInBox({ count: 100, restitution: 0.5 }), f, 10)));
      while (sim.time < 0.5) sim.step();
      const e = sim.energy!;
      return { sim, error: Math.abs(e.residual) / (e.dashpot + e.slip + e.localDamping) };
    },
  },
];

const fractionsOption = option('--fractions', '') || null;
const SWEEP = fractionsOption === null ? FRACTIONS : fractionsOption.split(',').map((f) => {
  const v = Number(f);
  if (!(v > 0 && v <= 10)) throw new Error(`--fractions: each a number in (0, 10], not "${f}"`);
  return v;
});

function measure(c: Case): Point[] {
  try { c.run(0.2); } catch { /* warm-up of the JIT only */ }
  return SWEEP.map((fraction) => {
    const t0 = performance.now();
    try {
      // Small scenes run in milliseconds: repeat until 0.2 s of wall time and take the mean (results are equal).
      let { sim, error } = c.run(fraction);
      let runs = 1;
      while (!once && performance.now() - t0 < 200 && runs < 50) { ({ sim, error } = c.run(fraction)); runs++; }
      const wallSeconds = (performance.now() - t0) / 1000 / runs;
      return { fraction, error, steps: sim.stepIndex, discs: sim.discs.count, wallSeconds, simulatedSeconds: sim.time, unstable: Number.isFinite(error) ? null : 'non-finite error' };
    } catch (e) {
      if (!(e instanceof SimulationError)) throw e;
      return { fraction, error: null, steps: e.step, discs: 0, wallSeconds: (performance.now() - t0) / 1000, simulatedSeconds: 0, unstable: `${e.kind} guard at step ${e.step}` };
    }
  });
}

/** A log-log plot of error against wall seconds per simulated second, points labelled with their fraction. */
function svgPlot(title: string, points: Point[]): string {
  const w = 520, h = 320, left = 70, right = 20, top = 30, bottom = 50;
  const good = points.filter((p) => p.error !== null && p.error > 0 && p.simulatedSeconds > 0);
  const cost = (p: Point) => p.wallSeconds / p.simulatedSeconds;
  const xs = good.map((p) => Math.log10(cost(p)));
  const ys = good.map((p) => Math.log10(p.error!));
  const x0 = Math.floor(Math.min(...xs)), x1 = Math.ceil(Math.max(...xs));
  const y0 = Math.floor(Math.min(...ys)), y1 = Math.ceil(Math.max(...ys));
  const px = (v: number) => left + ((v - x0) / Math.max(x1 - x0, 1)) * (w - left - right);
  const py = (v: number) => top + (1 - (v - y0) / Math.max(y1 - y0, 1)) * (h - top - bottom);
  const parts: string[] = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${w}" height="${h}" viewBox="0 0 ${w} ${h}" font-family="sans-serif" font-size="11">`,
    `<rect width="${w}" height="${h}" fill="white"/>`,
    `<text x="${w / 2}" y="18" text-anchor="middle" font-size="13">${title}</text>`,
  ];
  for (let e = x0; e <= x1; e++) parts.push(`<line x1="${px(e)}" y1="${top}" x2="${px(e)}" y2="${h - bottom}" stroke="#ddd"/><text x="${px(e)}" y="${h - bottom + 15}" text-anchor="middle">1e${e}</text>`);
  for (let e = y0; e <= y1; e++) parts.push(`<line x1="${left}" y1="${py(e)}" x2="${w - right}" y2="${py(e)}" stroke="#ddd"/><text x="${left - 6}" y="${py(e) + 4}" text-anchor="end">1e${e}</text>`);
  parts.push(`<text x="${w / 2}" y="${h - 12}" text-anchor="middle">wall seconds per simulated second (cost)</text>`);
  parts.push(`<text x="14" y="${h / 2}" text-anchor="middle" transform="rotate(-90 14 ${h / 2})">relative error</text>`);
  parts.push(`<polyline fill="none" stroke="#1f77b4" stroke-width="1.5" points="${good.map((p, k) => `${px(xs[k])},${py(ys[k])}`).join(' ')}"/>`);
  good.forEach((p, k) => parts.push(`<circle cx="${px(xs[k])}" cy="${py(ys[k])}" r="3.5" fill="#1f77b4"/><text x="${px(xs[k]) + 6}" y="${py(ys[k]) - 6}">${p.fraction}</text>`));
  const bad = points.filter((p) => p.unstable);
  if (bad.length) parts.push(`<text x="${w - right}" y="${top + 12}" text-anchor="end" fill="#c0392b">unstable at f = ${bad.map((p) => p.fraction).join(', ')}</text>`);
  parts.push('</svg>');
  return parts.join('\n');
}

function main(): void {
  const docs = outDir === null ? new URL('../docs/', import.meta.url) : pathToFileURL(`${outDir.replace(/\/$/, '')}/`);
  const page = outDir === null; // the page's copy of the plots only in the real run
  mkdirSync(new URL('plots/', docs), { recursive: true });
  if (page) mkdirSync(new URL('../public/plots/', import.meta.url), { recursive: true });
  const lines = [
    '# Speed against error',
    '',
    'Written by `npm run bench` (bench/speed-vs-error.ts). Each scene has a known answer; the time step is swept',
    'from 0.02 to 3 of the critical one (f = dt/dt_crit; above 1 as a fixed dt with a warning, to show where the',
    'integrator breaks down). Cost is wall time per simulated second on this machine',
    '(one core; its speed drifts by 20-40 %, compare within one run). A run stopped by a guard is marked unstable.',
    'Read a plot from right to left: the cheapest time step whose error you can accept.',
    '',
  ];
  for (const c of CASES) {
    const points = measure(c);
    const file = `plots/${c.name.replace(/\W+/g, '-')}.svg`;
    writeFileSync(new URL(file, docs), svgPlot(c.name, points));
    // the same plot for the page's "Choosing the time step" panel
    if (page) writeFileSync(new URL(`../public/${file}`, import.meta.url), svgPlot(c.name, points));
    lines.push(`## ${c.name}`, '', `${c.what}. Expected: ${c.expected}.`, '', `![${c.name}](${file})`, '');
    lines.push('| f = dt/dt_crit | relative error | steps | wall s | wall s per simulated s | particle-steps/s |', '|---|---|---|---|---|---|');
    for (const p of points) {
      const rate = p.discs > 0 ? ((p.discs * p.steps) / p.wallSeconds / 1e6).toFixed(2) + ' M' : '-';
      const perSim = p.simulatedSeconds > 0 ? (p.wallSeconds / p.simulatedSeconds).toPrecision(3) : '-';
      lines.push(`| ${p.fraction} | ${p.unstable ? `unstable (${p.unstable})` : p.error!.toExponential(2)} | ${p.steps} | ${p.wallSeconds.toFixed(3)} | ${perSim} | ${rate} |`);
    }
    lines.push('');
    process.stdout.write(`${c.name}: ${points.map((p) => `f=${p.fraction} ${p.unstable ? 'unstable' : p.error!.toExponential(2)}`).join(', ')}\n`);
  }
  writeFileSync(new URL('speed-vs-error.md', docs), lines.join('\n'));
  process.stdout.write(`wrote ${new URL('speed-vs-error.md', docs).pathname}\n`);
}

main();
