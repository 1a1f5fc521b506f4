/**
 * Filling a frame for the page: discs, contacts (force chains) and walls into flat Float32Arrays with the
 * strides worker/protocol.ts documents. Float32 is enough to draw; the state itself stays float64.
 */
import type { Simulation } from './simulation.ts';

export interface FrameArrays {
  discs: Float32Array;
  contacts: Float32Array;
  walls: Float32Array;
}

export function frameCapacity(sim: Simulation): { discs: number; contacts: number; walls: number } {
  const n = sim.neighbors;
  return { discs: 4 * sim.discs.count, contacts: 5 * (n.discPairs.slotCount + n.wallPairs.slotCount + 16), walls: 4 * Math.max(1, sim.walls.count) };
}

function putContact(out: Float32Array, c: number, x1: number, y1: number, x2: number, y2: number, f: number): void {
  const o = 5 * c;
  out[o] = x1;
  out[o + 1] = y1;
  out[o + 2] = x2;
  out[o + 3] = y2;
  out[o + 4] = f;
}

export function fillFrame(sim: Simulation, out: FrameArrays): { contacts: number; maxNormalForce: number } {
  const d = sim.discs;
  for (let i = 0; i < d.count; i++) {
    out.discs[4 * i] = d.posX[i];
    out.discs[4 * i + 1] = d.posY[i];
    out.discs[4 * i + 2] = d.radius[i];
    out.discs[4 * i + 3] = d.angle[i];
  }
  let c = 0;
  let maxForce = 0;
  const dp = sim.neighbors.discPairs;
  const capacity = out.contacts.length / 5;
  for (let i = 0; i < d.count; i++) {
    for (let k = dp.rowStart[i]; k < dp.rowStart[i + 1] && c < capacity; k++) {
      if (!dp.active[k]) continue;
      const j = dp.partner[k];
      const f = dp.normalForce[k];
      putContact(out.contacts, c++, d.posX[i], d.posY[i], d.posX[j], d.posY[j], f);
      if (f > maxForce) maxForce = f;
    }
  }
  const wp = sim.neighbors.wallPairs;
  const w = sim.walls;
  for (let i = 0; i < d.count; i++) {
    for (let k = wp.rowStart[i]; k < wp.rowStart[i + 1] && c < capacity; k++) {
      if (!wp.active[k]) continue;
      const q = wp.partner[k];
      const ax = w.startX[q], ay = w.startY[q], ex = w.endX[q] - ax, ey = w.endY[q] - ay;
      let u = ((d.posX[i] - ax) * ex + (d.posY[i] - ay) * ey) / (ex * ex + ey * ey);
      u = u < 0 ? 0 : u > 1 ? 1 : u;
      const f = wp.normalForce[k];
      putContact(out.contacts, c++, d.posX[i], d.posY[i], ax + u * ex, ay + u * ey, f);
      if (f > maxForce) maxForce = f;
    }
  }
  w.copyEndpoints(out.walls);
  return { contacts: c, maxNormalForce: maxForce };
}
