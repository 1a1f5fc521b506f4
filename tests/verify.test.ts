// The verification checks (src/verify/checks.ts): every one within its tolerance, and `npm run verify` prints the
// table and says so by its exit code. A check compares the engine with a closed form, so it fails when the engine
// drifts; the closed form of the restitution checks is itself checked at its limits.
import { spawnSync } from 'node:child_process';
import { describe, expect, it } from 'vitest';
import { CHECK_LIST, runCheck } from '../src/verify/checks.ts';
import { springDashpotImpact } from '../src/verify/closed-forms.ts';

const root = new URL('..', import.meta.url).pathname;

describe('verification checks (Chung & Ooi 2011 in 2D)', () => {
  it.each(CHECK_LIST.map((c) => [c.id]))('%s is within its tolerance', (id) => {
    const r = runCheck(id);
    expect(r.error, `${r.title}: expected ${r.expected}, measured ${r.measured}`).toBeLessThanOrEqual(r.tolerance);
    expect(r.pass).toBe(true);
  });

  it('the clipped oscillator is the closed form the restitution checks use: e = 1 without damping, less with it', () => {
    expect(springDashpotImpact(1, 1e6, 0, 1, true).restitution).toBeCloseTo(1, 12);
    const unclipped = springDashpotImpact(1, 1e6, 0.2155, 1, false).restitution;
    expect(unclipped).toBeCloseTo(0.5, 3); // beta = -ln e / sqrt(pi^2 + ln^2 e) for e = 0.5
    expect(springDashpotImpact(1, 1e6, 0.2155, 1, true).restitution).toBeGreaterThan(unclipped); // the clip keeps more
  });

  it('npm run verify prints every check and exits 0', () => {
    const r = spawnSync(process.execPath, ['--import', 'tsx', 'src/cli/verify.ts'], { cwd: root, encoding: 'utf8' });
    expect(r.status, r.stderr).toBe(0);
    for (const { id } of CHECK_LIST) expect(r.stdout).toContain(id);
    expect(r.stdout).toMatch(new RegExp(`^${CHECK_LIST.length} passed, 0 failed$`, 'm'));
  }, 60_000);
});
