/**
 * Trace output (docs/trace-format.md): the JSON trace written as the run goes, and the per-disc CSV. Typed arrays
 * are written as plain arrays and non-finite numbers as null, so no NaN or Infinity reaches a JSON reader.
 *
 * `TraceWriter` writes one JSON document in pieces to a sink (the CLI's file descriptor): the header and the
 * opening of `samples` at once, then each sample as it is taken, then at the stop the end of `samples` and the
 * summary, so the writer holds one sample at a time. The bond breaks of the summary go out in chunks, so that no
 * single string grows with the run (V8 caps a string at 2^29 - 24 characters).
 */
import type { Sample } from './simulation.ts';
import type { Trace, TraceHeader, TraceSummary } from './run.ts';

function replacer(_key: string, value: unknown): unknown {
  if (ArrayBuffer.isView(value) && !(value instanceof DataView)) return Array.from(value as Float64Array, finiteOrNull);
  if (typeof value === 'number') return finiteOrNull(value);
  return value;
}

/** JSON text of any trace part: typed arrays as arrays, non-finite numbers as null. */
export function traceJson(value: unknown): string {
  return JSON.stringify(value, replacer);
}

export function traceToJson(trace: Trace): string {
  return traceJson(trace);
}

function finiteOrNull(v: number): number | null {
  return Number.isFinite(v) ? v : null;
}

/** Bond breaks per piece of the summary's text: 10,000 breaks are about 1.3 MB. */
const BREAKS_PER_CHUNK = 10_000;

export class TraceWriter {
  private readonly write: (text: string) => void;
  private samples = 0;
  private closed = false;

  /** Writes the header and opens `samples`. */
  constructor(write: (text: string) => void, header: TraceHeader) {
    this.write = write;
    const head = traceJson(header);
    write(`${head.slice(0, -1)},"samples":[`);
  }

  get sampleCount(): number {
    return this.samples;
  }

  sample(sample: Sample): void {
    if (this.closed) throw new Error('the trace is closed');
    this.write(`${this.samples === 0 ? '\n' : '\n,'}${traceJson(sample)}`);
    this.samples++;
  }

  /** Ends `samples` and writes the summary: the document is complete. */
  close(summary: TraceSummary): void {
    if (this.closed) return;
    this.closed = true;
    const { bondBreaks, ...rest } = summary;
    const text = traceJson(rest);
    if (bondBreaks === undefined) {
      this.write(`\n],"summary":${text}}\n`);
      return;
    }
    this.write(`\n],"summary":${text.slice(0, -1)},"bondBreaks":[`);
    for (let k = 0; k < bondBreaks.length; k += BREAKS_PER_CHUNK) {
      const part = traceJson(bondBreaks.slice(k, k + BREAKS_PER_CHUNK));
      this.write(`${k === 0 ? '' : ','}${part.slice(1, -1)}`);
    }
    this.write(']}}\n');
  }
}

export const CSV_HEADER = 'step,time,id,x,y,angle,vx,vy,spin\n';

/** The per-disc CSV's header: with clumps a last column, each disc's clump id (docs/model-decisions.md "Clumps"). */
export function csvHeader(clump?: ArrayLike<number>): string {
  return clump ? 'step,time,id,x,y,angle,vx,vy,spin,clump\n' : CSV_HEADER;
}

/** One sample's rows of the per-disc CSV (empty without particle state); `clump`: the clump id column. */
export function sampleToCsv(s: Sample, particleCount: number, clump?: ArrayLike<number>): string {
  if (!s.x || !s.y || !s.angle || !s.vx || !s.vy || !s.spin) return '';
  const rows: string[] = [];
  for (let i = 0; i < particleCount; i++) {
    rows.push(`${s.step},${s.time},${i},${s.x[i]},${s.y[i]},${s.angle[i]},${s.vx[i]},${s.vy[i]},${s.spin[i]}${clump ? `,${clump[i]}` : ''}\n`);
  }
  return rows.join('');
}

/** One row per sample and disc: step,time,id,x,y,angle,vx,vy,spin (and clump). Samples without particle state are skipped. */
export function traceToCsv(trace: Trace): string {
  return csvHeader(trace.clump) + trace.samples.map((s) => sampleToCsv(s, trace.particleCount, trace.clump)).join('');
}
