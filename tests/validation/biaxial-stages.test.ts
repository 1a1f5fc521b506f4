// Issue 18's bar: the dense biaxial preset expressed as stages (src/lab/biaxial.ts biaxialStaged) gives the same
// peak friction angle as the builder's preset (biaxialScene), within the seed-to-seed spread of the grading.
import { describe, expect, it } from 'vitest';
import { builderPeak, stagedPeak } from '../support/biaxial-peak.ts';

// Measured (3 seeds, 2026-12-21): builder 37.63, 37.63, 35.15 degrees (mean 36.80, sd 1.43); staged 37.74, 35.45,
// 33.73 (mean 35.64, sd 2.01): 1.2 degrees lower on average, inside the spread (the staged shear holds sigma_3 over
// the right wall's first length, about 3 % more confinement). Each builder run takes 100-160 s, a staged one 20-40 s.
const SEEDS = [35, 36, 37];

describe('the dense biaxial test as stages', () => {
  it('peaks at the builder\'s friction angle within the seed-to-seed spread', () => {
    const builder = SEEDS.map(builderPeak), staged = SEEDS.map(stagedPeak);
    const mean = (v: number[]) => v.reduce((a, b) => a + b) / v.length;
    const sd = (v: number[]) => Math.sqrt(v.reduce((a, b) => a + (b - mean(v)) ** 2, 0) / (v.length - 1));
    console.log('peak friction angle (degrees): builder', builder.map((p) => p.toFixed(2)), 'staged', staged.map((p) => p.toFixed(2)));
    // the two means differ by less than twice the standard error of their difference from the seeds' spread
    const spread = Math.sqrt((sd(builder) ** 2 + sd(staged) ** 2) / SEEDS.length);
    expect(Math.abs(mean(staged) - mean(builder))).toBeLessThan(2 * spread);
  }, 1_800_000);
});
