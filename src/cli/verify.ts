/**
 * `npm run verify`: runs every verification check (src/verify/checks.ts: the 2D analogues of Chung & Ooi's 2011
 * DEM benchmark tests, and rolling and sliding on a slope) and prints the table the page's Checks panel shows:
 * each check's expected value and its source, the measured value, the relative error, the tolerance and the run
 * time. Exits 1 when a check is outside its tolerance, 0 when all pass.
 */
import { CHECK_LIST, runCheck } from '../verify/checks.ts';

const g = (v: number) => (Number.isFinite(v) ? v.toPrecision(6) : String(v));
console.log('check                     expected        measured        error      tolerance  pass  seconds  source');
let failed = 0;
for (const { id } of CHECK_LIST) {
  const r = runCheck(id);
  if (!r.pass) failed++;
  console.log(`${r.id.padEnd(25)} ${g(r.expected).padEnd(15)} ${g(r.measured).padEnd(15)} ${r.error.toExponential(2).padEnd(10)} ${r.tolerance.toExponential(0).padEnd(10)} ${r.pass ? 'yes ' : 'NO  '}  ${r.seconds.toFixed(3).padStart(7)}  ${r.source}`);
}
console.log(`${CHECK_LIST.length - failed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
