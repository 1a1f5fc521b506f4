/**
 * The registry of contact sub-models, and the dispatch: which laws a scene's `contactModel` (and its materials)
 * turn on. Each law is one file of src/laws/ (its parameters, history size and kernels); a scene names one per
 * role and the engine computes only those: `tangential: none` keeps no shear history and skips the shear
 * arithmetic, `damping: none` skips the dashpots, `localDamping: 0` skips local damping. The active laws' order
 * here is the order of their histories in a contact's slot (src/laws/law.ts historyLayout).
 */
import { historyLayout, type HistoryLayout, type Law, type LawSwitches } from './law.ts';
import { normalLinear } from './normal-linear.ts';
import { normalHertz } from './hertz-mindlin.ts';
import { normalBurgers } from './burgers.ts';
import { tangentialCoulomb } from './tangential-coulomb.ts';
import { dampingViscous } from './damping-viscous.ts';
import { rollingLinear } from './rolling-linear.ts';
import { localDamping } from './local-damping.ts';
import { contactBond } from './bond-contact.ts';
import { parallelBond } from './bond-parallel.ts';

/** Every law, in the order their histories are laid out. */
export const LAWS: readonly Law[] = [normalLinear, normalHertz, tangentialCoulomb, dampingViscous, rollingLinear, normalBurgers, localDamping, contactBond, parallelBond];

/** What a scene turns on: its switches (without the ledger, which is per step) and whether it has Burgers pairs. */
export function activeContactLaws(switches: Omit<LawSwitches, 'ledger'>, burgers: boolean): Law[] {
  const on = new Set<Law>();
  on.add(switches.hertz ? normalHertz : normalLinear);
  if (switches.coulomb) on.add(tangentialCoulomb);
  if (switches.viscous) on.add(dampingViscous);
  if (switches.rolling) on.add(rollingLinear);
  if (burgers) on.add(normalBurgers);
  return LAWS.filter((law) => on.has(law));
}

/** The contact store's history layout for a scene's laws. */
export function contactLayout(switches: Omit<LawSwitches, 'ledger'>, burgers: boolean): HistoryLayout {
  return historyLayout(activeContactLaws(switches, burgers));
}
