/**
 * Per-material parameters and the pair tables a contact reads (index a*M + b): K_n and K_s in series
 * (seed eq. 6-7), mu = min, beta from min(e_a, e_b) (physics.md eq. 24; docs/model-decisions.md "Contacts").
 * Built once per scene so the contact loop does no parameter arithmetic but the sqrt of the dashpot.
 */
import { dampingRatioFromRestitution } from '../laws/damping-viscous.ts';
import { seriesStiffness } from '../laws/normal-linear.ts';
import type { Material } from '../scenes/schema.ts';

export class MaterialTable {
  readonly count: number;
  readonly density: Float64Array;
  readonly pairNormalStiffness: Float64Array;
  readonly pairShearStiffness: Float64Array;
  readonly pairFriction: Float64Array;
  readonly pairDampingRatio: Float64Array;

  constructor(materials: readonly Material[]) {
    const m = materials.length;
    this.count = m;
    this.density = Float64Array.from(materials, (x) => x.density);
    this.pairNormalStiffness = new Float64Array(m * m);
    this.pairShearStiffness = new Float64Array(m * m);
    this.pairFriction = new Float64Array(m * m);
    this.pairDampingRatio = new Float64Array(m * m);
    for (let a = 0; a < m; a++) {
      for (let b = 0; b < m; b++) {
        const k = a * m + b;
        const A = materials[a];
        const B = materials[b];
        this.pairNormalStiffness[k] = seriesStiffness(A.normalStiffness, B.normalStiffness);
        this.pairShearStiffness[k] = seriesStiffness(A.shearStiffness, B.shearStiffness);
        this.pairFriction[k] = Math.min(A.friction, B.friction);
        this.pairDampingRatio[k] = dampingRatioFromRestitution(Math.min(A.restitution, B.restitution));
      }
    }
  }
}
