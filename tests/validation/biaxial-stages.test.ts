// Issue 18's bar: the dense biaxial preset expressed as stages (src/lab/biaxial.ts biaxialStaged) gives the same
// peak friction angle as the builder's preset (biaxialScene), within the seed-to-seed spread of the grading.
// The bar's measurement over seeds is bench/biaxial-stages.ts (minutes); this checks one seed against its spread.
import { describe, expect, it } from 'vitest';
import { builderPeak, stagedPeak } from '../../src/lab/biaxial-peak.ts';

// Measured by bench/biaxial-stages.ts (2026-12-21, seeds 35, 36, 37): builder 37.63, 37.63, 35.15 degrees (mean
// 36.80, sd 1.43); staged 37.74, 35.45, 33.73 (mean 35.64, sd 2.01). One seed's pair then differs by a draw of the
// two runs' scatter, sd sqrt(1.43^2 + 2.01^2) = 2.5 degrees, less the part the shared packing takes out: twice that
// is the bound.
const PAIR_SPREAD = Math.hypot(1.43, 2.01);

describe('the dense biaxial test as stages', () => {
  it('peaks at the builder\'s friction angle within the seed-to-seed spread (seed 35)', () => {
    const builder = builderPeak(35), staged = stagedPeak(35);
    console.log(`peak friction angle (degrees), seed 35: builder ${builder.toFixed(2)}, staged ${staged.toFixed(2)}`);
    expect(Math.abs(staged - builder)).toBeLessThan(2 * PAIR_SPREAD);
  }, 600_000);
});
