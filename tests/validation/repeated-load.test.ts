// Repeated loading (issue 15, part 5; src/lab/repeated-load.ts) on a small settled bed (300 polydisperse discs,
// tests/fixtures/built/repeated-load-bed.json, built by npm run scenes) under a strip load of 5 kPa on its surface
// grains (a pavement's tyre in miniature; seconds a pass, not the road's minutes):
// - the staged scene (cycledScene: the classroom preset's way) and the driven run (runCycles: the bench's way) are
//   the same run, to the bit;
// - a bonded bed (contact bonds: no slip between bonded grains; a linear spring network) comes back after every
//   pass: linear elasticity has one equilibrium for one load, so after the first pass (whose unbonded contacts, with
//   the walls and between grains not bonded at t = 0, may slip once: 2.7 % of its deflection measured) its
//   permanent displacement does not grow; a granular one (Coulomb slip and no pull, both irreversible) keeps a
//   settlement that grows with every pass (measured: about its own deflection under load each pass, 0.3 mm: the
//   strip is near the bed's bearing capacity, 0.5 gamma B N_gamma ~ 12 kPa for phi ~ 30 deg);
// - the ledger closes over the passes: its residual, an O(dt) error (docs/model-decisions.md "Energy ledger";
//   measured 0.8-2.3e-4 of the loads' work on this bed at dt = 0.125-0.5 dt_crit, 7.8e-4 on the road), stays within
//   1e-3 of the loads' work at every rest's end; a load's work booked wrong at its set or clear would leave an error
//   of the order of that work.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parseScene } from '../../src/scenes/load.ts';
import type { SceneInput } from '../../src/scenes/schema.ts';
import { Simulation } from '../../src/engine/simulation.ts';
import { StageRunner } from '../../src/engine/stages.ts';
import { cycledScene, runCycles, sceneLoads, withoutLoads, type CycleSpec } from '../../src/lab/repeated-load.ts';

const base: SceneInput = JSON.parse(readFileSync(new URL('../fixtures/built/repeated-load-bed.json', import.meta.url), 'utf8'));
const loads = sceneLoads(base);
const SPEC: CycleSpec = { cycles: 2, loadTime: 0.01, restTime: 0.015 };
const bonded = (s: SceneInput): SceneInput => ({ ...s, bonds: [{ kind: 'contact', gap: 2e-4, normalStrength: 1e9, shearStrength: 1e9 }] });

describe('repeated loading (src/lab/repeated-load.ts)', () => {
  it('the staged scene and the driven run are the same run', () => {
    const spec: CycleSpec = { cycles: 2, loadTime: 0.004, restTime: 0.004 };
    const staged = new Simulation(parseScene(cycledScene(base, spec)));
    const runner = new StageRunner(staged);
    while (runner.step(null, false) !== false) { /* the stages end it */ }
    const driven = new Simulation(parseScene(withoutLoads(base)));
    runCycles(driven, loads, spec);
    expect(runner.records.map((r) => r.name)).toEqual(['pass 1', 'rest 1', 'pass 2', 'rest 2']);
    expect(driven.stepIndex).toBe(staged.stepIndex);
    expect(Array.from(driven.discs.posY)).toEqual(Array.from(staged.discs.posY));
    expect(driven.energy!.residual).toBe(staged.energy!.residual);
  });

  it('a bonded bed springs back after every pass; a granular one keeps a growing settlement; the ledger closes', () => {
    const elastic = runCycles(new Simulation(parseScene(bonded(withoutLoads(base)))), loads, SPEC);
    const granular = runCycles(new Simulation(parseScene(withoutLoads(base))), loads, SPEC);
    const deflection = -elastic[0].loaded;
    expect(deflection).toBeGreaterThan(0);
    expect(Math.abs(elastic[0].permanent)).toBeLessThan(0.05 * deflection);
    for (const r of elastic.slice(1)) expect(Math.abs(r.permanent - elastic[0].permanent)).toBeLessThan(1e-2 * deflection);
    for (let k = 0; k < granular.length; k++) {
      const before = k === 0 ? 0 : granular[k - 1].permanent;
      expect(granular[k].permanent - before).toBeLessThan(-0.1 * -granular[0].loaded);
    }
    for (const r of [...elastic, ...granular]) expect(Math.abs(r.residual)).toBeLessThan(1e-3 * r.boundaryWork);
  });
});
