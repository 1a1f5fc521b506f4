// The library's three worked scripts (examples/, docs/api.md), each run as a user runs it: the package built
// (`npm run build:lib`: dist-lib with its types), the scripts type-checked against those types, then run through
// `import ... from 'dem2d'` (the package's exports map) in their --quick form.
import { spawnSync } from 'node:child_process';
import { beforeAll, describe, expect, it } from 'vitest';

const root = new URL('../..', import.meta.url).pathname;
const sh = (cmd: string, args: string[]) => {
  const r = spawnSync(cmd, args, { cwd: root, encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`${cmd} ${args.join(' ')}: ${r.stderr || r.stdout}`);
  return r.stdout;
};
const example = (name: string, ...args: string[]) => sh('npx', ['tsx', `examples/${name}.ts`, '--quick', ...args]);

describe('the library and its examples', () => {
  beforeAll(() => {
    sh('npx', ['tsc', '-p', 'tsconfig.lib.json']);
    sh('npx', ['tsc', '-p', 'examples/tsconfig.json']);
  }, 120_000);

  it('repose-sweep: the heap stands steeper with friction 0.6 than 0.1 (rolling friction 0.3)', () => {
    const rows = example('repose-sweep').trim().split('\n').slice(1).map((l) => l.trim().split(/\s+/).map(Number));
    expect(rows.map((r) => r[0])).toEqual([0.1, 0.6]);
    // tests/validation/scenes-classroom.test.ts: a 5 degree margin is well above a 300-grain heap's scatter
    expect(rows[1][2]).toBeGreaterThan(rows[0][2] + 5);
  }, 120_000);

  it('calibrate-stiffness: comes to the 0.5 % mean overlap within the scatter of a two-packing mean', () => {
    const lines = example('calibrate-stiffness').trim().split('\n');
    const trials = lines.slice(1, -1).map((l) => l.trim().split(/\s+/).map(Number));
    const final = Number(/mean overlap of ([\d.]+) %/.exec(lines.at(-1)!)![1]) / 100;
    expect(trials.length).toBeGreaterThanOrEqual(2);
    // the first trial (k_n = 1e5) is far off; the two-seed mean of one k_n scatters by about 15 % between seed sets
    expect(Math.abs(trials[0][2] / 0.005 - 1)).toBeGreaterThan(0.5);
    expect(Math.abs(final / 0.005 - 1)).toBeLessThan(0.15);
  }, 120_000);

  it('measure-to-csv: one row per 500 steps of coordination, sliding fraction, kinetic energy and floor load', () => {
    const lines = example('measure-to-csv').trim().split('\n');
    expect(lines[0]).toBe('time_s,coordination,sliding_fraction,kinetic_J,floor_load_N');
    expect(lines).toHaveLength(9);
    for (const line of lines.slice(1)) {
      const [t, z, sliding, kinetic, floor] = line.split(',').map(Number);
      expect([t, z, sliding, kinetic, floor].every(Number.isFinite)).toBe(true);
      expect(z).toBeGreaterThanOrEqual(0);
      expect(z).toBeLessThanOrEqual(6); // discs in 2D: at most 6 neighbours in contact on average
      expect(sliding).toBeGreaterThanOrEqual(0);
      expect(sliding).toBeLessThanOrEqual(1);
      expect(kinetic).toBeGreaterThanOrEqual(0);
    }
    const times = lines.slice(1).map((l) => Number(l.split(',')[0]));
    expect(times).toEqual([...times].sort((a, b) => a - b));
  }, 120_000);
});
