/**
 * The state hash: FNV-1a (32 bits, hex) over the bytes of posX, posY, velX, velY, angle and angVel. Equal hashes
 * mean bit-identical states: the determinism checks (the same scene twice, Node against Chromium, a skin against
 * none) compare it.
 */
import type { Simulation } from './simulation.ts';

export function stateHash(sim: Simulation): string {
  const d = sim.discs;
  let h = 0x811c9dc5;
  for (const field of [d.posX, d.posY, d.velX, d.velY, d.angle, d.angVel]) {
    const bytes = new Uint8Array(field.buffer, field.byteOffset, field.byteLength);
    for (let k = 0; k < bytes.length; k++) h = Math.imul(h ^ bytes[k], 0x01000193);
  }
  return (h >>> 0).toString(16);
}
