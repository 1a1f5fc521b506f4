/**
 * A running simulation that cannot go on: a guard of the step found a non-finite force, an overlap or a step
 * length that means the motion is unresolved or unstable, or a disc outside the domain. The step that finds it
 * throws before it moves anything, so the state stays the last good one (positions at t, velocities at
 * t - dt/2; the contact history of that step's force pass may have advanced) and can be saved.
 */
export type GuardKind = 'non-finite' | 'overlap' | 'travel' | 'domain';

export class SimulationError extends Error {
  constructor(
    readonly kind: GuardKind,
    /** The step that stopped (its state is kept) and the disc(s) it names. */
    readonly step: number,
    readonly disc: number,
    message: string,
    readonly other = -1,
  ) {
    super(message);
    this.name = 'SimulationError';
  }
}
