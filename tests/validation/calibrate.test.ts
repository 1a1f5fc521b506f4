// The calibration (issue 15, part 2; docs/calibration.md): the elastic biaxial test against a lattice's closed
// forms, a tiny calibration that must converge to its own tolerance, and spec files refused field by field.
import { describe, expect, it } from 'vitest';
import { elasticTest } from '../../src/lab/elastic-test.ts';
import { calibrateMaterial, CalibrationSpecError, parseCalibrationSpec, planeStrainTarget } from '../../src/lab/calibrate.ts';

const LATTICE = { kind: 'square' as const, radius: 0.0125, rows: 10, columns: 10 };
const TEST = { confining: 1e5, stressSteps: [2e3, 1e4] as [number, number], loadingTime: null, ratio: 1e-5, maxSteps: 300_000 };

describe('the elastic biaxial test', () => {
  it('gives a square lattice its closed-form constants: E\' = K_n / t, nu\' = 0, whatever K_s/K_n', () => {
    // Expected: a square lattice under vertical load is columns of contacts in series, sigma = K_n delta / (2R t),
    // eps = delta / (2R), so E' = K_n / t with K_n = k_n / 2 (two like bodies in series) and no lateral strain.
    // Tolerance 0.5 %: the equilibrium's (ratio 1e-5; servo walls within 0.2 % of the stress step).
    // The second reads the reload of an unload-reload cycle: a lattice is elastic, so the reload and the first loading
    // give the same constants.
    for (const [ratio, cycle] of [[0.02, false], [0.5, true]] as const) {
      const r = elasticTest(LATTICE, { material: { density: 4000, normalStiffness: 3e8, shearStiffness: ratio * 3e8, friction: 0.8, restitution: 0.5 }, bond: null }, { ...TEST, targetModulus: 1.5e8, cycle });
      expect(r.modulus / 1.5e8 - 1).toBeCloseTo(0, 2);
      expect(Math.abs(r.modulus / 1.5e8 - 1)).toBeLessThan(5e-3);
      expect(Math.abs(r.poisson)).toBeLessThan(1e-3);
      expect(r.discs).toBe(100);
      if (cycle) {
        expect(Math.abs(r.firstLoading!.modulus / 1.5e8 - 1)).toBeLessThan(5e-3);
        expect(Math.abs(r.firstLoading!.poisson)).toBeLessThan(1e-3);
      } else expect(r.firstLoading).toBeNull();
      // the step's census: a 10 x 10 lattice has 2 x 10 x 9 = 180 contacts (coordination 3.6), none made, lost or
      // sliding under a vertical load along its columns, and no bonds
      expect(r.census).toEqual({ contacts: 180, coordination: 3.6, made: 0, lost: 0, slid: 0, slidingAtC: 0, bonds: 0, broken: 0 });
    }
  });

  it('reads a Burgers lattice\'s creep modulus at the loading time: between 1/J(t) and 1/J(t - 6 ms)', () => {
    // Expected: under a stress step the lattice's columns creep as one contact, eps(t) = Delta sigma J(t) / t with
    // J(t) = 1/K_m + t/C_m + (1 - exp(-t K_k/C_k))/K_k (docs/model-decisions.md "Burgers contacts"; the walls are
    // of the same material). The servo lid applies the step over a few ms (measured: the strain at 30 ms is
    // that of a step made 4 ms late), so E'(t) lies between 1/J(t) (an ideal step) and 1/J(t - 6 ms).
    const B = { maxwellStiffness: 1e8, maxwellViscosity: 5e6, kelvinStiffness: 1e7, kelvinViscosity: 5e5 };
    const J = (t: number) => 1 / B.maxwellStiffness + t / B.maxwellViscosity + (1 - Math.exp((-t * B.kelvinStiffness) / B.kelvinViscosity)) / B.kelvinStiffness;
    const t = 0.03;
    const shear = { maxwellStiffness: 1e7, maxwellViscosity: 5e5, kelvinStiffness: 1e6, kelvinViscosity: 5e4 };
    const r = elasticTest(LATTICE, { material: { density: 2400, normalStiffness: 2e8, shearStiffness: 2e7, friction: 0.8, restitution: 0.5, burgers: { normal: B, shear } }, bond: null },
      { ...TEST, confining: 1e4, stressSteps: [0, 1e5], loadingTime: t, targetModulus: 3e7 });
    expect(r.modulus * J(t)).toBeGreaterThan(1);
    expect(r.modulus * J(t - 0.006)).toBeLessThan(1);
  });
});

/** A bonded graded material (its bonds fix the contact network, so the trials run on the same packings). */
function bondedSpec(extra: Record<string, unknown> = {}) {
  return {
    name: 'tiny bonded', seeds: [1, 2], maxTrials: 4,
    tolerance: { modulus: 0.05, poisson: 0.03 },
    materials: {
      concrete: {
        target: { modulus: 2e9, poisson: 0.31, constants: 'plane-strain' },
        material: { density: 2400, normalStiffness: 3e9, shearStiffness: 0.48 * 3e9, friction: 0.8, restitution: 0.5 },
        bond: { kind: 'parallel', gap: 1e-4, radiusMultiplier: 0.8, normalStiffness: 5e10, shearStiffness: 1.5e10, tensileStrength: 8e6, shearStrength: 1.6e7 },
        packing: { kind: 'grading', curve: [[0.004, 0], [0.008, 100]], porosity: 0.2, width: 0.06, height: 0.12, friction: 0.2 },
        confining: 1e5,
        ...extra,
      },
    },
  };
}

describe('a tiny calibration', () => {
  it('converges to within its own tolerance of the target, mean of 2 packings', () => {
    const spec = parseCalibrationSpec(bondedSpec());
    const lines: string[] = [];
    const r = calibrateMaterial(spec, 'concrete', (l) => lines.push(l));
    expect(r.converged).toBe(true);
    expect(Math.abs(r.best.modulus.mean / 2e9 - 1)).toBeLessThanOrEqual(0.05);
    expect(Math.abs(r.best.poisson.mean - 0.31)).toBeLessThanOrEqual(0.03);
    // the start gives 0.81 GPa (measured): Newton has to take a step
    expect(r.trials.length).toBeGreaterThan(1);
    expect(r.trials.length).toBeLessThanOrEqual(4);
    expect(lines).toHaveLength(r.trials.length);
    for (const t of r.trials) expect(t.modulus.values).toHaveLength(2);
    // the materials block: the calibrated stiffnesses, the bond scaled with them, every shear/normal pair at r
    const { normalStiffness, shearStiffness } = r.material;
    expect(normalStiffness).toBe(r.best.parameters.normalStiffness);
    expect(shearStiffness! / normalStiffness!).toBeCloseTo(r.best.parameters.ratio, 12);
    expect(r.bond!.kind === 'parallel' && r.bond!.normalStiffness / 5e10).toBeCloseTo(normalStiffness! / 3e9, 12);
  }, 120_000);

  it('says a target nu\' a lattice cannot reach is out of reach, with the closest value, after matching E\'', () => {
    // The square lattice's nu' is 0 whatever r (above): table 3's subgrade (nu = 0.47, so nu' = 0.887) is out of reach.
    const spec = parseCalibrationSpec({
      name: 'lattice', seeds: [1], maxTrials: 8, tolerance: { modulus: 0.01, poisson: 0.03 },
      materials: { subgrade: { target: { modulus: 150e6, poisson: 0.47, constants: '3d' }, material: { density: 4000, normalStiffness: 3e8, shearStiffness: 5.4e7, friction: 0.8 }, packing: LATTICE, confining: 1e5 } },
    });
    const r = calibrateMaterial(spec, 'subgrade');
    expect(r.poissonReachable).toBe(false);
    expect(r.converged).toBe(false);
    expect(r.note).toMatch(/out of reach/);
    // E' matched all the same: k_n = 2 t E' (K_n = k_n/2 = E' t)
    expect(Math.abs(r.best.modulus.mean / planeStrainTarget(spec.materials.subgrade.target).modulus - 1)).toBeLessThanOrEqual(0.01);
    expect(r.material.normalStiffness! / (2 * (150e6 / (1 - 0.47 ** 2)))).toBeCloseTo(1, 2);
  }, 30_000);
});

describe('a bad spec', () => {
  const refused = (spec: unknown): string[] => {
    try { parseCalibrationSpec(spec); } catch (e) { expect(e).toBeInstanceOf(CalibrationSpecError); return (e as CalibrationSpecError).issues.map((i) => i.path); }
    throw new Error('accepted');
  };
  it('is refused, naming each offending field', () => {
    const spec = bondedSpec();
    expect(refused({ ...spec, seeds: [] })).toEqual(['seeds']);
    expect(refused({ ...spec, tolerance: { modulus: 0.05 } })).toEqual(['tolerance.poisson']);
    const bad = (extra: Record<string, unknown>) => refused(bondedSpec(extra));
    expect(bad({ target: { modulus: 2e9, poisson: 1.2, constants: 'plane-strain' } })).toEqual(['materials.concrete.target.poisson']);
    expect(bad({ target: { modulus: 2e9, poisson: 0.3, constants: '2d' } })).toEqual(['materials.concrete.target.constants']);
    expect(bad({ confining: -1 })).toEqual(['materials.concrete.confining']);
    expect(bad({ stressSteps: [0.1, 0.02] })).toEqual(['materials.concrete.stressSteps']);
    expect(bad({ packing: { kind: 'grading', curve: [[0.01, 0]], porosity: 0.2, width: 0.2, height: 0.4, friction: 0.2 } })).toEqual(['materials.concrete.packing.curve']);
    expect(bad({ material: { density: 2400, friction: 0.5 } })).toEqual(['materials.concrete.material']);
    expect(bad({ material: { density: 2400, normalStiffness: 1e9, shearStiffness: 1e8, friction: 0.5, burgers: { normal: { maxwellStiffness: 1, maxwellViscosity: 1, kelvinStiffness: 1, kelvinViscosity: 1 }, shear: { maxwellStiffness: 1, maxwellViscosity: 1, kelvinStiffness: 1, kelvinViscosity: 1 } } } })).toEqual(['materials.concrete.loadingTime']);
    expect(bad({ colour: 'red' })).toEqual(['materials.concrete']);
  });
});
