/**
 * Legend scales: "nice" numbers (1, 2, 5 times a power of ten) for a colour bar or an arrow scale, ticks on them,
 * and a scale maximum that follows the data with hysteresis, so colours and widths do not flicker frame to frame.
 */

/** The smallest 1, 2, 2.5, 5 or 10 times a power of ten that is >= v (v > 0); 0 for v <= 0 or non-finite. */
export function niceCeil(v: number): number {
  if (!(v > 0) || !Number.isFinite(v)) return 0;
  const p = Math.pow(10, Math.floor(Math.log10(v)));
  for (const m of [1, 2, 2.5, 5, 10]) if (m * p >= v * (1 - 1e-12)) return m * p;
  return 10 * p;
}

/**
 * The next scale maximum given the last one and this frame's largest value: grows at once to a nice ceiling of
 * the new value; shrinks only when the data fall below a quarter of it (hysteresis); never below `floor`.
 */
export function nextScaleMax(previous: number, frameMax: number, floor = 0): number {
  const m = Math.max(Number.isFinite(frameMax) ? Math.abs(frameMax) : 0, floor);
  if (m <= 0) return previous > 0 ? previous : 0;
  if (m > previous || m < 0.25 * previous) return niceCeil(m);
  return previous;
}

/** Ticks from lo to hi on a nice step, about `count` of them, both ends included when they are on the step. */
export function ticks(lo: number, hi: number, count = 4): number[] {
  if (!(hi > lo) || !Number.isFinite(lo) || !Number.isFinite(hi)) return [lo];
  const raw = (hi - lo) / Math.max(1, count);
  const p = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * p).find((s) => s >= raw * (1 - 1e-12)) ?? 10 * p;
  const out: number[] = [];
  const first = Math.ceil(lo / step - 1e-9) * step;
  for (let v = first; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : Number(v.toPrecision(12)));
  return out;
}
