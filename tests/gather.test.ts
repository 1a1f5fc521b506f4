/**
 * The band a team's thread moves last (src/engine/gather.ts markDirect, team-program.ts): every disc of thread t's
 * range from bandEnd[t] on must be a partner of thread t's rows only (a thread moves those discs while the other
 * threads are still in their contacts), and the band must end right after its last disc that is not.
 */
import { describe, expect, it } from 'vitest';
import { markDirect, PartnerIndex, splitRows } from '../src/engine/gather.ts';
import { HEAP } from '../src/engine/memory.ts';
import type { PairList } from '../src/engine/contacts.ts';

/** A candidate list as the engine lays it out (row i: partners j > i, ascending), each disc's partners within
 *  `reach` of it, from a fixed linear congruential sequence. */
function list(count: number, reach: number, seed: number): PairList {
  let state = seed;
  const next = () => (state = (state * 1103515245 + 12345) % 2147483648) / 2147483648;
  const rowStart = new Int32Array(count + 1), partners: number[] = [];
  for (let i = 0; i < count; i++) {
    rowStart[i] = partners.length;
    for (let j = i + 1; j < Math.min(count, i + reach + 1); j++) if (next() < 0.3) partners.push(j);
  }
  rowStart[count] = partners.length;
  return { rowStart, partner: Int32Array.from(partners) } as unknown as PairList;
}

describe('markDirect: the bands of a team', () => {
  for (const threads of [1, 2, 3, 4]) {
    it(`${threads} thread${threads > 1 ? 's' : ''}: the discs after each band are touched by their own thread's rows only`, () => {
      const count = 2000, pairs = list(count, 60, 7 + threads);
      const index = new PartnerIndex(HEAP, count);
      index.build(pairs, count);
      const split = new Int32Array(threads + 1), bandEnd = new Int32Array(threads), direct = new Uint8Array(count);
      splitRows(split, threads, count, (i) => pairs.rowStart[i] + 8 * i);
      markDirect(direct, bandEnd, index, split, threads, count);
      // the rows that have each disc as a partner, from the list itself
      const lowest = new Int32Array(count).fill(count);
      for (let i = 0; i < count; i++) {
        for (let k = pairs.rowStart[i]; k < pairs.rowStart[i + 1]; k++) lowest[pairs.partner[k]] = Math.min(lowest[pairs.partner[k]], i);
      }
      expect(bandEnd[0]).toBe(0);
      const wrong: string[] = [];
      for (let t = 0; t < threads; t++) {
        const first = split[t], last = split[t + 1];
        if (bandEnd[t] < first || bandEnd[t] > last) wrong.push(`thread ${t}: band end ${bandEnd[t]} outside ${first}..${last}`);
        for (let j = bandEnd[t]; j < last; j++) if (lowest[j] < first) wrong.push(`disc ${j} after thread ${t}'s band is row ${lowest[j]}'s partner`);
        if (bandEnd[t] > first && lowest[bandEnd[t] - 1] >= first) wrong.push(`thread ${t}'s band ends on a disc of its own rows`);
        for (let j = first; j < last; j++) if (direct[j] !== (lowest[j] >= first ? 1 : 0)) wrong.push(`disc ${j}: direct ${direct[j]}`);
        // partners within 60 rows: a band is at most that long
        if (bandEnd[t] - first > 60) wrong.push(`thread ${t}'s band is ${bandEnd[t] - first} discs long`);
      }
      expect(wrong).toEqual([]);
      if (threads > 1) expect(bandEnd[1]).toBeGreaterThan(split[1]);
    });
  }
});
