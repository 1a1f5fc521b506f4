// Periodic boundaries (issue 6, case 6; docs/model-decisions.md "Periodic boundaries").
import { describe, expect, it } from 'vitest';
import type { SceneInput } from '../src/scenes/schema.ts';
import { SceneError } from '../src/scenes/errors.ts';
import { runSimulation } from '../src/engine/run.ts';
import { simulate } from './support/run.ts';

const R = 0.005;
const GLASS = { density: 2500, normalStiffness: 1e6, shearStiffness: 5e5, friction: 0.5, restitution: 0.5 };

function scene(discs: { x: number; y: number; radius: number; vx?: number; vy?: number }[], extra: Partial<SceneInput> = {}): SceneInput {
  return {
    version: 1, name: 'periodic', gravity: [0, 0],
    materials: { glass: GLASS },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous' },
    periodic: { x: [0, 0.1] },
    particles: [{ kind: 'list', material: 'glass', discs }],
    timeStep: { mode: 'fixed', dt: 1e-5 },
    ...extra,
  };
}

describe('periodic boundaries', () => {
  it('a disc leaving one side comes back at the other, its velocity unchanged, its image counted', () => {
    const sim = simulate(scene([{ x: 0.095, y: 0, radius: R, vx: 1 }]));
    for (let n = 0; n < 1000; n++) sim.step(); // 1 cm
    expect(sim.discs.posX[0]).toBeCloseTo(0.005, 12);
    expect(sim.discs.velX[0]).toBe(1);
    expect(sim.discs.imageX[0]).toBe(1);
  });

  it('a pair touching across the boundary feels exactly the forces of the same pair inside the period', () => {
    const across = simulate(scene([{ x: 0.0042, y: 0.001, radius: R, vx: -0.1 }, { x: 0.0958, y: 0, radius: R, vx: 0.2 }]));
    // the same relative placement, shifted by half a period: no boundary between them
    const inside = simulate(scene([{ x: 0.0542, y: 0.001, radius: R, vx: -0.1 }, { x: 0.0458, y: 0, radius: R, vx: 0.2 }]));
    for (let n = 0; n < 300; n++) {
      across.step();
      inside.step();
      expect(across.discs.forceX[0]).toBeCloseTo(inside.discs.forceX[0], 9);
      expect(across.discs.torque[1]).toBeCloseTo(inside.discs.torque[1], 12);
    }
    expect(Math.abs(across.discs.velY[0] - inside.discs.velY[0])).toBeLessThan(1e-12);
  });

  it('finds exactly the brute-force contacts of a dense packing periodic in x and y (minimum image)', () => {
    const discs = [];
    let s = 7;
    const rand = () => ((s = (s * 1103515245 + 12345) % 2147483648) / 2147483648);
    for (let k = 0; k < 400; k++) discs.push({ x: 0.1 * rand(), y: 0.1 * rand(), radius: R * (0.6 + 0.8 * rand()) });
    const sim = simulate(scene(discs, { periodic: { x: [0, 0.1], y: [0, 0.1] }, guards: { maxOverlap: 10, maxTravel: 10, warnTravel: 10 }, neighbor: { skin: 0.001 } }));
    sim.step();
    const d = sim.discs;
    const image = (v: number) => (v > 0.05 ? v - 0.1 : v < -0.05 ? v + 0.1 : v);
    let brute = 0;
    for (let i = 0; i < d.count; i++) {
      for (let j = i + 1; j < d.count; j++) {
        const dx = image(d.posX[j] - d.posX[i]), dy = image(d.posY[j] - d.posY[i]), r = d.radius[i] + d.radius[j];
        if (dx * dx + dy * dy <= r * r) brute++;
      }
    }
    expect(brute).toBeGreaterThan(400);
    expect(sim.lastContacts).toBe(brute);
  });

  it('a periodic chute: grains run down a tilted floor for ever, and the ledger closes with unwrapped heights', () => {
    // gravity tilted 30 degrees along +x: every wrap would book m g_x L = 0.1 J per grain of false energy were the
    // gravitational energy read from wrapped positions; with the unwrapped ones the residual is the O(dt) of a
    // damped frictional flow (cf. the 200-disc pile: 2.7 % at f = 0.4).
    const chute: SceneInput = {
      version: 1, name: 'chute', gravity: [4.905, -8.496], materials: { glass: GLASS },
      contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous' },
      periodic: { x: [0, 0.1] },
      particles: [{ kind: 'random', material: 'glass', count: 30, seed: 3, box: [0, 0, 0.1, 0.06], radius: [0.004, 0.006] }],
      walls: [{ from: [-0.05, 0], to: [0.15, 0], material: 'glass' }],
      timeStep: { mode: 'auto', fraction: 0.4 },
    };
    const sim = simulate(chute);
    runSimulation(sim, { steps: 6000 });
    const wraps = sim.discs.imageX.reduce((a, b) => a + b, 0);
    expect(wraps).toBeGreaterThan(60);
    const e = sim.energy!;
    expect(Math.abs(e.residual)).toBeLessThan(0.05 * (e.dashpot + e.slip));
    for (let i = 0; i < sim.discs.count; i++) expect(sim.discs.posX[i] >= 0 && sim.discs.posX[i] < 0.1).toBe(true);
  });

  it('refuses a period shorter than three contact ranges, a disc outside it, and a domain guard', () => {
    const refused = (s: SceneInput, path: string) => {
      try { simulate(s); } catch (e) {
        expect(e).toBeInstanceOf(SceneError);
        expect((e as SceneError).issues.map((i) => i.path)).toContain(path);
        return;
      }
      throw new Error('not refused');
    };
    refused(scene([{ x: 0.01, y: 0, radius: R }], { periodic: { x: [0, 0.02] } }), 'periodic.x');
    refused(scene([{ x: 0.12, y: 0, radius: R }]), 'particles');
    refused(scene([{ x: 0.01, y: 0, radius: R }], { guards: { domain: [-1, -1, 1, 1] } }), 'periodic');
    refused(scene([{ x: 0.01, y: 0, radius: R }], { periodic: { x: [0.1, 0] } }), 'periodic.x');
  });
});
