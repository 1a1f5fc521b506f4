/**
 * The plotted histories: rows (src/io/csv.ts HistoryRow) kept for the whole run in bounded memory. When full, every
 * other row is dropped and from then on only every 2nd (4th, ...) row offered is kept: the record always spans
 * the run from its start, at a resolution that halves as it grows.
 */
import type { HistoryRow } from '../io/csv.ts';

export class History {
  rows: HistoryRow[] = [];
  private stride = 1;
  private offered = 0;

  constructor(readonly capacity = 4000) {
    if (capacity < 2) throw new RangeError('capacity must be at least 2');
  }

  clear(): void {
    this.rows = [];
    this.stride = 1;
    this.offered = 0;
  }

  /** Offers a row; keeps it when it falls on the current stride. A row at or before the last kept step is skipped. */
  push(row: HistoryRow): void {
    const last = this.rows[this.rows.length - 1];
    if (last && row.step <= last.step) return;
    if (this.offered++ % this.stride !== 0) return;
    if (this.rows.length >= this.capacity) {
      this.rows = this.rows.filter((_, i) => i % 2 === 0);
      this.stride *= 2;
    }
    this.rows.push(row);
  }
}
