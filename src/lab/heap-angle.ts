/**
 * The angle of repose of a heap on a floor (degrees): the top of the discs in columns `bin` wide, a line fitted
 * by least squares to the column tops between 20 % and 80 % of the heap's height on each side of its peak, and
 * the mean of the two flanks' angles. Removed discs are left out. Used by the heap's validation test and the
 * library's example sweep.
 */
import { MOTION_REMOVED } from '../scenes/motion.ts';
import type { DiscState } from '../engine/discs.ts';

export function heapAngle(d: DiscState, bin: number): number {
  const tops = new Map<number, number>();
  for (let i = 0; i < d.count; i++) {
    if (d.motion[i] === MOTION_REMOVED) continue;
    const b = Math.floor(d.posX[i] / bin);
    tops.set(b, Math.max(tops.get(b) ?? 0, d.posY[i] + d.radius[i]));
  }
  const bins = [...tops.keys()].sort((a, b) => a - b);
  const H = Math.max(...tops.values());
  const peak = bins.find((b) => tops.get(b) === H)!;
  const flankAngle = (side: number) => {
    const sel = bins.filter((b) => (side < 0 ? b < peak : b > peak) && tops.get(b)! > 0.2 * H && tops.get(b)! < 0.8 * H);
    const xs = sel.map((b) => (b + 0.5) * bin), ys = sel.map((b) => tops.get(b)!);
    const mx = xs.reduce((a, b) => a + b) / xs.length, my = ys.reduce((a, b) => a + b) / ys.length;
    let num = 0, den = 0;
    xs.forEach((x, k) => { num += (x - mx) * (ys[k] - my); den += (x - mx) ** 2; });
    return (Math.atan(Math.abs(num / den)) * 180) / Math.PI;
  };
  return (flankAngle(-1) + flankAngle(1)) / 2;
}
