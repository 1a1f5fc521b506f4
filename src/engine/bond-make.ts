/**
 * Making a scene's bonds at load (docs/model-decisions.md "Bonds"): every pair of free discs whose surfaces are at
 * most a spec's gap apart gets the bond of the first spec whose materials hold both discs. The pairs come from a
 * neighbour search with the largest gap as its skin (so the cost is that of one contact search), and the exact
 * test `d - (R_i + R_j) <= gap` decides.
 */
import { MAX_BONDS, type Scene } from '../scenes/schema.ts';
import { SceneError } from '../scenes/errors.ts';
import { MOTION_FREE } from '../scenes/motion.ts';
import { NeighborSearch } from './contacts.ts';
import { BondState, type BondPair } from './bonds.ts';
import { minimumImage, type DiscState } from './discs.ts';
import type { WallState } from './walls.ts';

export function makeBonds(scene: Scene, discs: DiscState, walls: WallState, materialNames: readonly string[]): BondState | null {
  const specs = scene.bonds;
  if (specs.length === 0) return null;
  const allowed = specs.map((spec) => {
    const set = new Uint8Array(materialNames.length);
    materialNames.forEach((name, k) => { set[k] = spec.materials === undefined || spec.materials.includes(name) ? 1 : 0; });
    return set;
  });
  let gap = 0;
  for (const spec of specs) gap = Math.max(gap, spec.gap);
  let rmax = 0;
  for (let i = 0; i < discs.count; i++) rmax = Math.max(rmax, discs.radius[i]);
  // A little wider than the largest gap, so round-off in the squared test never drops a pair the exact test keeps.
  const search = new NeighborSearch(discs, walls, gap * (1 + 1e-9) + 1e-12 * rmax, { stride: 0, offset: {} });
  search.rebuild();
  const list = search.discPairs;
  const { posX, posY, radius, material, motion } = discs;
  const pairs: BondPair[] = [];
  for (let i = 0; i < discs.count; i++) {
    if (motion[i] !== MOTION_FREE) continue;
    for (let k = list.rowStart[i]; k < list.rowStart[i + 1]; k++) {
      const j = list.partner[k];
      if (motion[j] !== MOTION_FREE) continue;
      const dx = minimumImage(posX[j] - posX[i], discs.periodX), dy = minimumImage(posY[j] - posY[i], discs.periodY);
      const d = Math.sqrt(dx * dx + dy * dy);
      const surface = d - (radius[i] + radius[j]);
      for (let s = 0; s < specs.length; s++) {
        if (surface > specs[s].gap || allowed[s][material[i]] === 0 || allowed[s][material[j]] === 0) continue;
        if (pairs.length >= MAX_BONDS) throw SceneError.at('bonds', `more than ${MAX_BONDS} bonds: lower the gap`);
        pairs.push({ i, j, spec: specs[s], delta: -surface, rmin: Math.min(radius[i], radius[j]) });
        break;
      }
    }
  }
  return new BondState(pairs, discs.count, scene.thickness);
}
