/**
 * Trace output: the JSON trace of docs/model-decisions.md (typed arrays as plain arrays, non-finite numbers as
 * null so no NaN or Infinity reaches a JSON reader), and the per-disc CSV.
 */
import type { Trace } from './run.ts';

export function traceToJson(trace: Trace): string {
  return JSON.stringify(trace, (_key, value: unknown) => {
    if (ArrayBuffer.isView(value) && !(value instanceof DataView)) return Array.from(value as Float64Array, finiteOrNull);
    if (typeof value === 'number') return finiteOrNull(value);
    return value;
  });
}

function finiteOrNull(v: number): number | null {
  return Number.isFinite(v) ? v : null;
}

/** One row per sample and disc: step,time,id,x,y,angle,vx,vy,spin. Samples without particle state are skipped. */
export function traceToCsv(trace: Trace): string {
  const rows = ['step,time,id,x,y,angle,vx,vy,spin'];
  for (const s of trace.samples) {
    if (!s.x || !s.y || !s.angle || !s.vx || !s.vy || !s.spin) continue;
    for (let i = 0; i < trace.particleCount; i++) {
      rows.push(`${s.step},${s.time},${i},${s.x[i]},${s.y[i]},${s.angle[i]},${s.vx[i]},${s.vy[i]},${s.spin[i]}`);
    }
  }
  return rows.join('\n') + '\n';
}
