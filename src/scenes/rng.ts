/**
 * mulberry32: the seeded generator of the scene generators. Chosen because it is exactly reproducible in
 * any language with 32-bit integer arithmetic (the NumPy reference implements the same recurrence), not for
 * statistical strength; `docs/model-decisions.md` gives the recurrence.
 */
export class Mulberry32 {
  private state: number;

  constructor(seed: number) {
    this.state = seed >>> 0;
  }

  /** The next uniform number in [0, 1), a multiple of 2^-32. */
  next(): number {
    this.state = (this.state + 0x6d2b79f5) >>> 0;
    let t = Math.imul(this.state ^ (this.state >>> 15), this.state | 1);
    t = (t + Math.imul(t ^ (t >>> 7), t | 61)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  }
}
