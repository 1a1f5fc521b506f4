/**
 * `npx tsx bench/biaxial-stages.ts [--seeds 35,36,37]`: issue 18's bar, the dense biaxial preset expressed as stages
 * (src/lab/biaxial.ts biaxialStaged) against the builder's preset (biaxialScene): the peak friction angle of each
 * seed, the means, the seed-to-seed spread and whether the means differ by less than twice the standard error of
 * their difference. Minutes of runs (a builder's run 100-160 s): the CI test checks one seed against this spread.
 */
import { builderPeak, stagedPeak } from '../src/lab/biaxial-peak.ts';
import { option } from './options.ts';

const seeds = option('--seeds', '35,36,37').split(',').map(Number);
const builder = seeds.map(builderPeak), staged = seeds.map(stagedPeak);
const mean = (v: number[]) => v.reduce((a, b) => a + b) / v.length;
const sd = (v: number[]) => Math.sqrt(v.reduce((a, b) => a + (b - mean(v)) ** 2, 0) / Math.max(1, v.length - 1));
console.log('seed   builder (deg)   staged (deg)');
seeds.forEach((s, k) => console.log(`${String(s).padEnd(6)} ${builder[k].toFixed(2).padEnd(15)} ${staged[k].toFixed(2)}`));
const spread = Math.sqrt((sd(builder) ** 2 + sd(staged) ** 2) / seeds.length);
console.log(`mean   ${mean(builder).toFixed(2)} ± ${sd(builder).toFixed(2)}    ${mean(staged).toFixed(2)} ± ${sd(staged).toFixed(2)}`);
console.log(`difference ${(mean(staged) - mean(builder)).toFixed(2)} deg; twice its standard error ${(2 * spread).toFixed(2)} deg: ${Math.abs(mean(staged) - mean(builder)) < 2 * spread ? 'within' : 'outside'}`);
