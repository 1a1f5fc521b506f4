/**
 * The registry of contact sub-models, and the dispatch: which laws a scene's `contactModel` (and its materials)
 * turn on. Each law is one file of src/laws/ (its parameters, history size, switch and kernels); the list is
 * generated from the files (index.generated.ts, `npm run kernels`), so a new law needs no line here. A scene names
 * one per role and the engine computes only those: `tangential: none` keeps no shear history and skips the shear
 * arithmetic, `damping: none` skips the dashpots, `localDamping: 0` skips local damping. The active laws' order
 * (file order) is the order of their histories in a contact's slot (src/laws/law.ts historyLayout).
 */
import { historyLayout, type HistoryLayout, type Law } from './law.ts';
import { ALL_LAWS } from './index.generated.ts';

/** Every law, in the order their histories are laid out. */
export const LAWS: readonly Law[] = ALL_LAWS;

/** The laws of the contact loops that the switches turn on (bond and body laws act elsewhere). */
export function activeContactLaws(switches: Readonly<Record<string, boolean | number>>, laws: readonly Law[] = LAWS): Law[] {
  return laws.filter((law) => law.role !== 'bond' && law.role !== 'local' && law.switch !== undefined && switches[law.switch] === true);
}

/** The contact store's history layout for a scene's switches. */
export function contactLayout(switches: Readonly<Record<string, boolean | number>>): HistoryLayout {
  return historyLayout(activeContactLaws(switches));
}

/** Each law's switch from the scene's contactModel (the option it is enabled by); a law without one: false. */
export function switchesOf(contactModel: Readonly<Record<string, unknown>>): Record<string, boolean> {
  const on: Record<string, boolean> = {};
  for (const law of LAWS) if (law.switch !== undefined) on[law.switch] = law.enabledBy !== undefined && contactModel[law.enabledBy.option] === law.enabledBy.value;
  return on;
}
