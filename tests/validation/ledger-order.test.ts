// The energy ledger of a damped, frictional pile closes to first order in dt (slow tier: three runs of 200 discs
// falling into a box for 1 s, 8 s of the fast tier's 100 before it moved here; tests/conservation.test.ts keeps the
// moving wall's and local damping's booking).
import { describe, expect, it } from 'vitest';
import { pileInBox } from '../../src/scenes/library.ts';
import { convergenceOrder } from '../support/analytic.ts';
import { simulate } from '../support/run.ts';

describe('energy ledger of a damped, frictional pile (200 discs falling into a box for 1 s)', () => {
  it('closes: the residual is under 2 % of the energy dissipated at dt = 0.2 dt_crit and falls as O(dt)', () => {
    const residuals: number[] = [];
    const dts: number[] = [];
    for (const fraction of [0.4, 0.2, 0.1]) {
      const sim = simulate(pileInBox({ count: 200, fraction, restitution: 0.5 }));
      const steps = Math.round(1 / sim.dt);
      for (let n = 0; n < steps; n++) sim.step();
      const e = sim.energy!;
      const dissipated = e.dashpot + e.slip + e.localDamping;
      expect(dissipated).toBeGreaterThan(10); // most of the 20 J of potential energy released is dissipated
      expect(e.slip).toBeGreaterThan(0);
      expect(e.dashpot).toBeGreaterThan(0);
      residuals.push(Math.abs(e.residual) / dissipated);
      dts.push(sim.dt);
    }
    expect(residuals[1]).toBeLessThan(0.02);
    // The dashpot and slip work use the velocity at t - dt/2: a first-order ledger (measured 3.2, 1.6, 0.8 %).
    const order = convergenceOrder(dts, residuals);
    expect(order).toBeGreaterThan(0.7);
    expect(order).toBeLessThan(1.4);
  }, 240_000);
});
