/**
 * The critical time step (physics.md "Time step", seed eq. 60-65):
 * dt_crit = min over free discs p of min(sqrt(m_p/k_tran), sqrt(I_p/k_rot)), k_tran = sum over p's contacts of
 * (K_n + K_s), k_rot = sum of K_s R_p^2 (K_s = 0 without a shear law). A free disc with no contact counts one: the
 * stiffest it could form with a disc of its own material and radius or with any wall's material (else free fall
 * gives an infinite step and the first impact explodes). Fixed and prescribed discs do not integrate: skipped.
 * With viscous damping the estimate is multiplied by sqrt(1 + beta^2) - beta for the largest beta of any material
 * pair (physics.md: a damped 1-DOF oscillator under central differences with the dashpot at t - dt/2 is stable
 * for omega dt < 2 (sqrt(1 + beta^2) - beta)); the factor is 1 without damping.
 */
import type { DiscState } from './discs.ts';
import type { MaterialTable } from './materials.ts';
import type { PairList } from './contacts.ts';
import type { WallState } from './walls.ts';
import { MOTION_FREE } from '../scenes/build.ts';

export class CriticalStep {
  private readonly kTran: Float64Array;
  private readonly kShear: Float64Array;
  /** Per material: the stiffest single contact's K_n + K_s and K_s (like disc, or any wall material). */
  private readonly loneTran: Float64Array;
  private readonly loneShear: Float64Array;
  /** sqrt(1 + beta^2) - beta for the largest damping ratio of the scene (1 without viscous damping). */
  readonly dampingFactor: number;

  constructor(discs: DiscState, walls: WallState, private readonly table: MaterialTable, private readonly shear: boolean, viscous: boolean) {
    let beta = 0;
    if (viscous) for (const b of table.pairDampingRatio) beta = Math.max(beta, b);
    this.dampingFactor = Math.sqrt(1 + beta * beta) - beta;
    this.kTran = new Float64Array(discs.count);
    this.kShear = new Float64Array(discs.count);
    const m = table.count;
    this.loneTran = new Float64Array(m);
    this.loneShear = new Float64Array(m);
    for (let a = 0; a < m; a++) {
      const partners = [a, ...Array.from(walls.material)];
      for (const b of partners) {
        const kn = table.pairNormalStiffness[a * m + b];
        const ks = shear ? table.pairShearStiffness[a * m + b] : 0;
        this.loneTran[a] = Math.max(this.loneTran[a], kn + ks);
        this.loneShear[a] = Math.max(this.loneShear[a], ks);
      }
    }
  }

  /** dt_crit (s) from the pairs marked active; +Infinity when no disc is free. */
  estimate(discs: DiscState, discPairs: PairList, wallPairs: PairList, walls: WallState): number {
    const { kTran, kShear, table, shear } = this;
    const m = table.count;
    const kn = table.pairNormalStiffness;
    const ks = table.pairShearStiffness;
    const material = discs.material;
    kTran.fill(0);
    kShear.fill(0);
    const n = discs.count;
    for (let i = 0; i < n; i++) {
      const row = material[i] * m;
      for (let k = discPairs.rowStart[i], e = discPairs.rowStart[i + 1]; k < e; k++) {
        if (discPairs.active[k] === 0) continue;
        const j = discPairs.partner[k];
        const p = row + material[j];
        const s = shear ? ks[p] : 0;
        kTran[i] += kn[p] + s;
        kTran[j] += kn[p] + s;
        kShear[i] += s;
        kShear[j] += s;
      }
      for (let k = wallPairs.rowStart[i], e = wallPairs.rowStart[i + 1]; k < e; k++) {
        if (wallPairs.active[k] === 0) continue;
        const p = row + walls.material[wallPairs.partner[k]];
        const s = shear ? ks[p] : 0;
        kTran[i] += kn[p] + s;
        kShear[i] += s;
      }
    }
    let dt = Infinity;
    for (let i = 0; i < n; i++) {
      if (discs.motion[i] !== MOTION_FREE) continue;
      let tran = kTran[i];
      let rot = kShear[i];
      if (tran === 0) {
        tran = this.loneTran[material[i]];
        rot = this.loneShear[material[i]];
      }
      const r = discs.radius[i];
      const t = Math.sqrt(discs.mass[i] / tran);
      if (t < dt) dt = t;
      if (rot > 0) {
        const tr = Math.sqrt(discs.inertia[i] / (rot * r * r));
        if (tr < dt) dt = tr;
      }
    }
    return dt * this.dampingFactor;
  }
}
