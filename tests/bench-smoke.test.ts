// The benchmark keeps running (issue 5: CI keeps a short smoke version): a 1,000-disc bed for 100 steps, the
// table printed with a positive speed and the exponent line. Speed itself is measured by `npm run bench`, not here.
import { spawnSync } from 'node:child_process';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';

const root = new URL('..', import.meta.url).pathname;

describe('npm run bench (smoke)', () => {
  it('settles and measures a 1,000-disc bed and prints its table', () => {
    const r = spawnSync(join(root, 'node_modules', '.bin', 'tsx'), ['bench/bench.ts', '--sizes', '1000', '--steps', '100', '--no-poly'], { cwd: root, encoding: 'utf8' });
    expect(r.status).toBe(0);
    const row = r.stdout.split('\n').find((l) => l.startsWith('1000 '));
    expect(row).toBeDefined();
    const rate = Number(/([\d.]+) M/.exec(row!)![1]);
    expect(rate).toBeGreaterThan(0);
    expect(r.stdout).toMatch(/bytes\/disc/);
  }, 120_000);
});
