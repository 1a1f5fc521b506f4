/**
 * The angle of repose of a heap on a floor (the heap scene's question; tests/validation/scenes-classroom.test.ts
 * and the speed-accuracy study, bench/accuracy/granular.ts): the top of the discs in columns `bin` wide, a line
 * fitted by least squares to each flank's tops between 20 % and 80 % of the heap's height, the two angles averaged.
 * Removed discs (guards.outside "remove") are not counted. NaN when a flank has fewer than two columns.
 */
import type { Simulation } from '../engine/simulation.ts';
import { MOTION_REMOVED } from '../scenes/motion.ts';

/** Degrees; `bin` in m (about 2.4 mean radii). */
export function reposeAngle(sim: Simulation, bin: number): number {
  const d = sim.discs, tops = new Map<number, number>();
  for (let i = 0; i < d.count; i++) {
    if (d.motion[i] === MOTION_REMOVED) continue;
    const b = Math.floor(d.posX[i] / bin);
    tops.set(b, Math.max(tops.get(b) ?? 0, d.posY[i] + d.radius[i]));
  }
  const bins = [...tops.keys()].sort((a, b) => a - b);
  const H = Math.max(...tops.values());
  const peak = bins.find((b) => tops.get(b) === H)!;
  const flank = (side: number) => {
    const sel = bins.filter((b) => (side < 0 ? b < peak : b > peak) && tops.get(b)! > 0.2 * H && tops.get(b)! < 0.8 * H);
    if (sel.length < 2) return NaN;
    const xs = sel.map((b) => (b + 0.5) * bin), ys = sel.map((b) => tops.get(b)!);
    const mx = xs.reduce((a, b) => a + b) / xs.length, my = ys.reduce((a, b) => a + b) / ys.length;
    let num = 0, den = 0;
    xs.forEach((x, k) => { num += (x - mx) * (ys[k] - my); den += (x - mx) ** 2; });
    return (Math.atan(Math.abs(num / den)) * 180) / Math.PI;
  };
  return (flank(-1) + flank(1)) / 2;
}
