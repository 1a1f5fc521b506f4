/**
 * Contact forces (physics.md "Kinematics of a contact" and "Contact laws"): for every candidate pair, the exact
 * contact test, then the kinematics at the contact point and the scene's laws, summed into the discs' forces and
 * moments and the walls' reactions. Positions at t, velocities at t - dt/2.
 *
 * Conventions: n from i to j (from the disc to the wall), t = (-n_y, n_x), overlap delta > 0 in compression,
 * v_n > 0 opening; the force on j is F_n n + F_s t, on i its opposite. With a_k = R_k - delta/2 the contact point
 * is x_i + a_i n = x_j - a_j n, so v_s = (v_j - v_i).t - w_i a_i - w_j a_j and the moment on each body is
 * -a_k F_s (the general cross(x_c - x_k, F_k) of eq. 36 written out for this geometry).
 *
 * The loops themselves are generated from the laws (src/engine/kernels.generated.ts, `npm run kernels`): this
 * file chooses one. Each combination the presets use (linear with Coulomb shear and viscous dashpots; the same with
 * rolling resistance; the linear spring alone) has its own flat loop over per-slot constants; every other scene
 * (bonds, Burgers pairs, Hertz, periodic boundaries, cohesion, ...) runs the general loop, each law behind its switch.
 */
import { discDiscGeneral, discWallGeneral, SPECIALISED } from './kernels.generated.ts';
import type { PairList } from './contacts.ts';
import type { ModelFlags } from './contact-model.ts';

/** A combination's loops (generated): its per-slot constants and its two loops. */
export type SpecialisedKernel = (typeof SPECIALISED)[number];

/** The specialised loops that compute this scene's disc-disc contacts, or null (the general loop). */
export function specialisedKernel(flags: ModelFlags, pairs: PairList, periodic: boolean): SpecialisedKernel | null {
  for (const kernel of SPECIALISED) if (kernel.applies(flags, pairs, periodic)) return kernel;
  return null;
}

export { discDiscGeneral, discWallGeneral };
