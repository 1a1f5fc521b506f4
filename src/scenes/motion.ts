/**
 * The motion codes a built scene gives each disc (`DiscSpec.motion`, `Discs.motion`). Dependency-free on purpose:
 * the engine, the exporters and the page's frame reader take them from here without pulling in the scene loader.
 */
export const MOTION_FREE = 0;
export const MOTION_FIXED = 1;
export const MOTION_PRESCRIBED = 2;
/** Taken out of the run (it left the domain under guards.outside "remove"): in no contact, never moves. */
export const MOTION_REMOVED = 3;
/** A member of a clump (docs/model-decisions.md "Clumps"): it moves rigidly with its clump, which the engine
 *  integrates; in contacts it counts as free, with its clump's mass. */
export const MOTION_MEMBER = 4;
