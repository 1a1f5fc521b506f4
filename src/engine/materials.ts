/**
 * Per-material parameters and the pair tables a contact reads (index a*M + b): K_n and K_s in series
 * (seed eq. 6-7), mu = min, beta from min(e_a, e_b) (physics.md eq. 24; docs/model-decisions.md "Contacts").
 * Built once per scene so the contact loop does no parameter arithmetic but the sqrt of the dashpot.
 */
import { dampingRatioFromRestitution } from '../laws/damping-viscous.ts';
import { seriesStiffness } from '../laws/normal-linear.ts';
import { hertzCoefficient, mindlinCoefficient } from '../laws/hertz-mindlin.ts';
import type { ContactType, Material } from '../scenes/schema.ts';
import { LAWS } from '../laws/registry.ts';

export class MaterialTable {
  readonly count: number;
  readonly density: Float64Array;
  readonly normalStiffness: Float64Array;
  readonly shearStiffness: Float64Array;
  readonly friction: Float64Array;
  readonly dampingRatio: Float64Array;
  /** Hertz-Mindlin (with G and nu the means of the pair's): 2 G / (3 (1 - nu)), so that A = it * sqrt(2 R*),
   *  and 2 (3 G^2 (1 - nu))^(1/3) / (2 - nu), so that K_s = it * (R* F_el)^(1/3). NaN for the linear law. */
  readonly hertzCoefficient: Float64Array;
  /** mu_r = min of the two bodies' rolling friction. */
  readonly rollingFriction: Float64Array;
  readonly mindlinCoefficient: Float64Array;
  /** 1 for a Burgers pair (both materials give `burgers`), and its parameters (the means of the two): per pair
   *  8 values, normal K_m, C_m, K_k, C_k then shear K_m, C_m, K_k, C_k. Such a pair's normalStiffness and
   *  shearStiffness hold its Maxwell stiffnesses (the instantaneous ones, for dt_crit), its damping ratio 0. */
  readonly burgers: Uint8Array;
  readonly burgersParameters: Float64Array;
  readonly hasBurgers: boolean;
  /** The pair tables that laws declare with their parameters (LawParameter.pair), by parameter name. */
  readonly lawTables: Record<string, Float64Array> = {};

  /** `override`: the scene's parameters for this table's contact type (contactTypes.discDisc or .discWall). */
  constructor(materials: readonly Material[], override: ContactType = {}) {
    const m = materials.length;
    this.count = m;
    this.density = Float64Array.from(materials, (x) => x.density);
    this.normalStiffness = new Float64Array(m * m);
    this.shearStiffness = new Float64Array(m * m);
    this.friction = new Float64Array(m * m);
    this.dampingRatio = new Float64Array(m * m);
    this.hertzCoefficient = new Float64Array(m * m);
    this.rollingFriction = new Float64Array(m * m);
    this.mindlinCoefficient = new Float64Array(m * m);
    this.burgers = new Uint8Array(m * m);
    this.burgersParameters = new Float64Array(8 * m * m);
    let burgers = false;
    for (let a = 0; a < m; a++) {
      for (let b = 0; b < m; b++) {
        const k = a * m + b;
        const A = materials[a];
        const B = materials[b];
        // A law's constants are validated present for the scene's law; the other law's may be absent (NaN).
        this.normalStiffness[k] = seriesStiffness(A.normalStiffness ?? NaN, B.normalStiffness ?? NaN);
        this.shearStiffness[k] = seriesStiffness(A.shearStiffness ?? NaN, B.shearStiffness ?? NaN);
        const g = ((A.shearModulus ?? NaN) + (B.shearModulus ?? NaN)) / 2;
        const nu = ((A.poissonRatio ?? NaN) + (B.poissonRatio ?? NaN)) / 2;
        this.hertzCoefficient[k] = hertzCoefficient(g, nu);
        this.mindlinCoefficient[k] = mindlinCoefficient(g, nu);
        if (override.normalStiffness !== undefined) this.normalStiffness[k] = override.normalStiffness;
        if (override.shearStiffness !== undefined) this.shearStiffness[k] = override.shearStiffness;
        this.friction[k] = override.friction ?? Math.min(A.friction, B.friction);
        this.rollingFriction[k] = Math.min(A.rollingFriction, B.rollingFriction);
        this.dampingRatio[k] = dampingRatioFromRestitution(override.restitution ?? Math.min(A.restitution, B.restitution));
        if (A.burgers && B.burgers) {
          burgers = true;
          this.burgers[k] = 1;
          const values = (e: NonNullable<Material['burgers']>['normal']) => [e.maxwellStiffness, e.maxwellViscosity, e.kelvinStiffness, e.kelvinViscosity];
          const mean = [...values(A.burgers.normal), ...values(A.burgers.shear)].map((v, q) => (v + [...values(B.burgers!.normal), ...values(B.burgers!.shear)][q]) / 2);
          this.burgersParameters.set(mean, 8 * k);
          this.normalStiffness[k] = mean[0];
          this.shearStiffness[k] = mean[4];
          this.dampingRatio[k] = 0;
        }
      }
    }
    this.hasBurgers = burgers;
    for (const law of LAWS) {
      for (const parameter of law.parameters) {
        if (parameter.pair === undefined) continue;
        const { combine, missing } = parameter.pair;
        const value = (x: Material) => ((x as unknown as Record<string, number | undefined>)[parameter.name] ?? missing);
        const table = new Float64Array(m * m);
        for (let a = 0; a < m; a++) {
          for (let b = 0; b < m; b++) {
            const va = value(materials[a]), vb = value(materials[b]);
            table[a * m + b] = combine === 'min' ? Math.min(va, vb) : combine === 'mean' ? (va + vb) / 2 : seriesStiffness(va, vb);
          }
        }
        this.lawTables[parameter.name] = table;
      }
    }
  }
}
