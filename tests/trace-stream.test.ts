// The streamed trace (docs/trace-format.md): the document TraceWriter writes piece by piece is the document of the
// whole run built in memory, laid out one sample a line; the summary's bond breaks go out in chunks that join into
// one array.
import { describe, expect, it } from 'vitest';
import { RunLoop, runSimulation, traceHeader } from '../src/engine/run.ts';
import { traceJson, TraceWriter } from '../src/engine/trace.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { parseScene } from '../src/scenes/load.ts';
import { pileInBox } from '../src/scenes/library.ts';
import type { BondBreak } from '../src/engine/bonds.ts';

const scene = () => parseScene({ ...pileInBox({ count: 60 }), run: { steps: 120 }, record: { every: 25 } });

describe('the streamed trace', () => {
  it('is the in-memory trace, one sample a line between the header and the summary', () => {
    const whole = runSimulation(new Simulation(scene()));
    const pieces: string[] = [];
    const sim = new Simulation(scene());
    const writer = new TraceWriter((t) => pieces.push(t), traceHeader(sim));
    const loop = new RunLoop(sim, { onSample: (s) => writer.sample(s) });
    while (loop.advance(7));
    writer.close(loop.summary());
    const text = pieces.join('');
    expect(JSON.parse(text)).toEqual(JSON.parse(traceJson(whole)));
    const lines = text.trimEnd().split('\n');
    expect(whole.samples.map((s) => s.step)).toEqual([0, 25, 50, 75, 100, 119]);
    expect(lines.length).toBe(whole.samples.length + 2);
    expect(lines[0].endsWith('"samples":[')).toBe(true);
    lines.slice(1, -1).forEach((line, k) => expect(JSON.parse(k === 0 ? line : line.slice(1)).step).toBe(whole.samples[k].step));
    expect(lines.at(-1)!.startsWith('],"summary":')).toBe(true);
  });

  it('stop() ends the run between steps: stoppedBy "interrupted", the step named, the samples so far kept', () => {
    const sim = new Simulation(scene());
    const steps: number[] = [];
    const loop = new RunLoop(sim, { onSample: (s) => steps.push(s.step) });
    loop.advance(60);
    loop.stop('SIGINT');
    expect(loop.advance(10)).toBe(false);
    const summary = loop.summary();
    expect(summary).toMatchObject({ steps: 60, stoppedBy: 'interrupted', error: 'interrupted at step 60 (SIGINT)' });
    expect(steps).toEqual([0, 25, 50]);
  });

  it('writes 25,000 bond breaks in chunks that join into one valid array', () => {
    const pieces: string[] = [];
    const sim = new Simulation(scene());
    const writer = new TraceWriter((t) => pieces.push(t), traceHeader(sim));
    const breaks: BondBreak[] = Array.from({ length: 25_000 }, (_, k) => ({ bond: k, i: k, j: k + 1, step: 3, time: 1e-3, mode: k % 2 ? 'shear' : 'tension', x: k, y: NaN }));
    writer.close({ steps: 0, time: 0, stoppedBy: 'steps', removed: [], bondBreaks: breaks });
    expect(pieces.length).toBeGreaterThan(3); // the header, the summary's head, 3 chunks, the end
    const trace = JSON.parse(pieces.join(''));
    expect(trace.summary.bondBreaks.length).toBe(25_000);
    expect(trace.summary.bondBreaks[24_999]).toEqual({ bond: 24_999, i: 24_999, j: 25_000, step: 3, time: 1e-3, mode: 'shear', x: 24_999, y: null });
    expect(trace.samples).toEqual([]);
  });
});
