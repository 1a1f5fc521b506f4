/**
 * The contact model of a run, as the force loops see it: the laws' switches (ModelFlags), the sums of a step's
 * contact pass (ContactTotals) and the per-slot constants of a specialised loop (PairConstants). Types and small
 * helpers only: the generated loops (kernels.generated.ts), the bonds and the time step import them from here,
 * and forces.ts (which chooses a loop) imports the loops, so no file imports back.
 */
import { switchesOf } from '../laws/registry.ts';
import type { Scene } from '../scenes/schema.ts';
import type { DiscState } from './discs.ts';
import type { MaterialTable } from './materials.ts';
import type { PairList } from './contacts.ts';
import { HEAP, type Allocator } from './memory.ts';

/** What the scene's contact model turns on (each law's switch, constant in a run), and the guard. */
export interface ModelFlags {
  hertz: boolean;
  coulomb: boolean;
  viscous: boolean;
  rolling: boolean;
  /** Unbonded contacts may pull (no clip at F_n = 0). Not a scene option: only tests that measure the unclipped
   *  spring-dashpot of physics.md's restitution check use it. */
  pull: boolean;
  /** The overlap guard: an overlap above this fraction of the smaller radius is reported (guards.maxOverlap). */
  overlapLimit: number;
  /** Any other law's switch (Law.switch). */
  [law: string]: boolean | number;
}

/**
 * The switches of a scene's contactModel (src/laws/registry.ts switchesOf: each law's option), `burgers` when the
 * scene has Burgers materials, `pull` for the tests of the unclipped spring-dashpot only.
 */
export function modelFlags(scene: Scene, pull: boolean, burgers: boolean): ModelFlags {
  const on = switchesOf(scene.contactModel);
  return { ...on, hertz: on.hertz, coulomb: on.coulomb, viscous: on.viscous, rolling: on.rolling, burgers, pull, overlapLimit: scene.guards.maxOverlap };
}

/** Sums of one step's contact pass; reset by the caller. */
export interface ContactTotals {
  contacts: number;
  /** Sum over contacts of |F_c| (N), for the unbalanced force ratio. */
  forceMagnitude: number;
  /** Energy of this step (J): dashpot and slip dissipation, strain energy at t. */
  dashpotWork: number;
  slipWork: number;
  strainEnergy: number;
  /** The first contact whose overlap broke the guard: disc, partner (a disc, or -1 - wall), overlap (m). */
  overlapDisc: number;
  overlapPartner: number;
  overlapDepth: number;
}

export function resetTotals(t: ContactTotals): void {
  t.overlapDisc = -1;
  t.overlapPartner = -1;
  t.overlapDepth = 0;
  t.contacts = 0;
  t.forceMagnitude = 0;
  t.dashpotWork = 0;
  t.slipWork = 0;
  t.strainEnergy = 0;
}

/** What PairConstants.fill needs of a specialised loop (SpecialisedKernel in forces.ts). */
export interface ConstantsFiller {
  readonly constantsPerSlot: number;
  fill(discs: DiscState, pairs: PairList, table: MaterialTable, overlapLimit: number, values: Float64Array): void;
}

/**
 * What a team's contact pass (the `Rows` loops of kernels.generated.ts) stores instead of adding it to the discs,
 * for the per-disc sums of src/engine/gather.ts in the serial loop's order. Per disc-disc slot k: the force on j
 * (fx, fy; the force on i is its opposite), a_j F_s (the moment on j is minus it) and the rolling moment M_r;
 * per row i the sums the serial loop keeps in locals (rowFx, rowFy, rowTorque: the forces and moments on i of
 * the row's contacts). Per disc-wall slot: the force on the wall, a_i F_s, M_r and the force's moment about the
 * wall's pivot (wallLever). Sized to the pair lists' capacity (`fit`); slot k is written by its row's thread only.
 */
export class SlotForces {
  fx: Float64Array = new Float64Array(0);
  fy: Float64Array = new Float64Array(0);
  torque: Float64Array = new Float64Array(0);
  moment: Float64Array = new Float64Array(0);
  rowFx: Float64Array = new Float64Array(0);
  rowFy: Float64Array = new Float64Array(0);
  rowTorque: Float64Array = new Float64Array(0);
  wallFx: Float64Array = new Float64Array(0);
  wallFy: Float64Array = new Float64Array(0);
  wallTorque: Float64Array = new Float64Array(0);
  wallMoment: Float64Array = new Float64Array(0);
  wallLever: Float64Array = new Float64Array(0);
  /**
   * Per disc: 1 when every row with a slot of it as partner is computed by the disc's own row's thread, so that
   * thread adds its forces in place in the serial loop's order (no slot stored, no per-disc sum of slots:
   * src/engine/gather.ts markDirect); 0: its slots are stored and summed in its motion stage.
   */
  direct: Uint8Array = new Uint8Array(0);

  constructor(private readonly alloc: Allocator) {}

  /** Room for `slots` disc-disc slots, `discs` rows and `wallSlots` disc-wall slots; true when it reallocated. */
  fit(slots: number, discs: number, wallSlots: number): boolean {
    let grown = false;
    if (this.fx.length < slots) {
      const a = this.alloc;
      this.fx = a.f64(slots); this.fy = a.f64(slots); this.torque = a.f64(slots); this.moment = a.f64(slots);
      grown = true;
    }
    if (this.rowFx.length < discs) {
      const a = this.alloc;
      this.rowFx = a.f64(discs); this.rowFy = a.f64(discs); this.rowTorque = a.f64(discs); this.direct = a.u8(discs);
      grown = true;
    }
    if (this.wallFx.length < wallSlots) {
      const a = this.alloc;
      this.wallFx = a.f64(wallSlots); this.wallFy = a.f64(wallSlots); this.wallTorque = a.f64(wallSlots);
      this.wallMoment = a.f64(wallSlots); this.wallLever = a.f64(wallSlots);
      grown = true;
    }
    return grown;
  }
}

/**
 * A specialised loop's per-slot constants, filled after each rebuild of the candidate list (and after anything
 * that changes a pair's materials, masses or radii): the pair-level quantities of its laws (e.g. K_n, c_n, K_s,
 * c_s, mu K_n), the overlap guard's limit overlapLimit min(R_i, R_j), R_j and R_i + R_j. Each is the very
 * expression the general loop evaluates per contact and step, so the results are the same bits.
 */
export class PairConstants {
  values: Float64Array = new Float64Array(0);
  /** Where `values` lives (SHARED for a team of threads). */
  constructor(private readonly alloc: Allocator = HEAP) {}
  /** The neighbour build (NeighborStats.builds) the values are for; -1: stale. */
  build = -1;

  fill(kernel: ConstantsFiller, discs: DiscState, pairs: PairList, table: MaterialTable, overlapLimit: number, build: number): void {
    const size = kernel.constantsPerSlot * pairs.capacity;
    if (this.values.length < size) this.values = this.alloc.f64(size);
    kernel.fill(discs, pairs, table, overlapLimit, this.values);
    this.build = build;
  }
}

