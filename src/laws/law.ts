/**
 * What a contact law declares (LAMMPS GRANULAR's sub-models: each declares its `size_history` and gets a
 * `history_index`), and the conventions its kernels follow so that `npm run kernels` (tools/kernels.ts) can
 * compose them into flat loops (src/engine/kernels.generated.ts). docs/implementation-notes.md "Adding a law".
 *
 * A kernel is an exported function of a law file tagged `@stage S` (where in a contact it acts: the stages run in
 * the order of `STAGES`, kernels of one stage in file order unless `@after K` puts one after kernel K) and
 * optionally `@when a && !b` (the scene's switches it needs, a conjunction of the laws' `switch` names, `pull`
 * and `ledger`). Its parameters are read by name from the contact's vocabulary (docs/implementation-notes.md):
 * the geometry (delta, vn, vs, dw, rbar, effectiveMass, dt), the switches, the pair tables of MaterialTable
 * (`friction` is table.friction[p]), the outputs of earlier kernels, and `history` with `h`, the index of this
 * law's first history value in the contact's slot. It writes only `history[h + i]` (i < historySize) and
 * `out.name` (a result of this contact, or += to the step's sums strainEnergy, dashpotWork, slipWork); no return,
 * no closure, no allocation. A test calls it as a function; the generated loops paste its body in place.
 */

/** The stages of one contact, in order. */
export const STAGES = ['normal', 'damping', 'force', 'tangential', 'shearDamping', 'tangentialLedger', 'moment', 'ledger'] as const;
export type Stage = (typeof STAGES)[number];

/** The scene's switches a kernel's `@when` may name (constant in a run): each law's `switch`, and two more. */
export interface LawSwitches {
  hertz: boolean;
  coulomb: boolean;
  viscous: boolean;
  rolling: boolean;
  /** Unbonded contacts may pull (tests of the unclipped spring-dashpot only). */
  pull: boolean;
  /** The energy ledger is kept at this step. */
  ledger: boolean;
  /** A law added later: its switch (Law.switch). */
  [law: string]: boolean;
}

export interface LawParameter {
  /** The scene file's name (materials.NAME), which is also the pair table's (MaterialTable.NAME). */
  name: string;
  unit: string;
  range: string;
  /**
   * For a law's own pair table (MaterialTable.lawTables.NAME, built from every material's NAME): how a pair's
   * value comes from its two materials', and the value of a material that does not give it.
   */
  pair?: { combine: 'min' | 'mean' | 'series'; missing: number };
}

export interface Law {
  /** normal, tangential, damping, rolling, local, bond, or a new law's own (e.g. cohesion). */
  role: string;
  name: string;
  /** The equation in the kernel's symbols, and where it comes from. */
  equation: string;
  parameters: LawParameter[];
  /** Values this law keeps per contact between steps (its slice of the contact's history). */
  historySize: number;
  /** The name its kernels' `@when` use, and the scene's contactModel option that turns it on. */
  switch?: string;
  enabledBy?: { option: string; value: string };
}

/** The history layout of a contact store: stride = the sum of the active laws' sizes, each law an offset. */
export interface HistoryLayout {
  stride: number;
  /** Offset of each active law's history in a slot, by law name ("role/name"); absent: not active. */
  offset: Record<string, number>;
}

export function lawKey(law: Law): string {
  return `${law.role}/${law.name}`;
}

/** Lays out the active laws' histories one after the other, in the order given. */
export function historyLayout(active: readonly Law[]): HistoryLayout {
  const offset: Record<string, number> = {};
  let stride = 0;
  for (const law of active) {
    if (law.historySize === 0) continue;
    offset[lawKey(law)] = stride;
    stride += law.historySize;
  }
  return { stride, offset };
}

/** The offset of a law in a layout, or -1 when it is not active. */
export function historyOffset(layout: HistoryLayout, law: Law): number {
  return layout.offset[lawKey(law)] ?? -1;
}
