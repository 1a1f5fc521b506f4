// A long elastic run (issue 6, item 11): 10^6 steps keep the energy bounded and the momentum, also 10^6 radii
// from the origin (the slow tier: about 40 s).
import { describe, expect, it } from 'vitest';
import { discGas } from '../../src/scenes/library.ts';
import { energyBand, simulate } from '../support/run.ts';

describe('long runs', () => {
  function longRun(shift: number) {
    // 100 elastic frictionless discs, 10^6 steps (150 s of simulated time, ~2 collisions per disc per second).
    const scene = discGas({ count: 100, tangential: 'none', fraction: 0.2, skin: 0.001 });
    const group = scene.particles[0];
    if (group.kind !== 'list') throw new Error('list');
    for (const d of group.discs) { d.x += shift; d.y += shift; }
    const sim = simulate(scene);
    const momentum = () => { let p = 0; for (let i = 0; i < 100; i++) p += sim.discs.mass[i] * sim.discs.velX[i]; return p; };
    const p0 = momentum();
    const band = energyBand(sim, 1_000_000);
    return { band, dp: Math.abs(momentum() - p0) };
  }

  it('an elastic gas over 10^6 steps: energy within 1 %, momentum to round-off; the same 10^6 radii away', () => {
    const near = longRun(0);
    const far = longRun(1e4); // radius 0.01 m: 10^6 radii from the origin
    // Central differences keep a shadow energy: measured band -0.45 % / +0.08 %, no drift.
    for (const r of [near, far]) {
      expect(r.band[0]).toBeLessThan(0.01);
      expect(r.band[1]).toBeLessThan(0.01);
      expect(r.dp).toBeLessThan(1e-13); // momentum scale ~20 kg m/s
    }
    // Far from the origin the coordinates lose 20 bits, contacts none: the band is the same to 1e-4.
    expect(Math.abs(far.band[0] - near.band[0])).toBeLessThan(1e-4);
    expect(Math.abs(far.band[1] - near.band[1])).toBeLessThan(1e-4);
  });
});
