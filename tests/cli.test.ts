// The headless CLI: runs a scene file, prints the summary, writes the JSON trace (and CSV); a bad file exits 2
// with the field named.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';

const root = new URL('..', import.meta.url).pathname;
const tsx = join(root, 'node_modules', '.bin', 'tsx');

function sim(args: string[]) {
  return spawnSync(tsx, [join(root, 'src/cli/sim.ts'), ...args], { cwd: root, encoding: 'utf8' });
}

describe('npm run sim', () => {
  it('says a run is scaled and prints its inertial number (docs/model-decisions.md "Mass scaling and stiffness softening")', () => {
    const r = sim(['tests/crosscheck/scenes/scaled-mix.json', '--steps', '5']);
    expect(r.status).toBe(0);
    expect(r.stdout).toMatch(/^scaling +masses x40 \(gravity \/ 40, weights kept\), contact stiffnesses x0\.05$/m);
    // I = (v / H) d sqrt(rho s_m / p) = 0.004 / 0.03626 x 0.01 x sqrt(2600 x 40 / 2e4) = 2.5156e-3: H the discs'
    // extent (0 to the top row's centre 0.0226 + sqrt(3) R, plus R), rho the mean of 2500 and 2700
    expect(r.stdout).toMatch(/^inertial +I = 2\.516e-3 at t = 0/m);
    expect(sim(['public/scenes/two-discs.json', '--steps', '5']).stdout).not.toMatch(/^(scaling|inertial) /m);
  });

  it('runs a scene, prints the summary and writes the trace in the documented format', () => {
    const dir = mkdtempSync(join(tmpdir(), 'dem2d-'));
    const out = join(dir, 'trace.json');
    const csv = join(dir, 'trace.csv');
    const r = sim(['public/scenes/two-discs.json', '--steps', '50', '--every', '10', '--out', out, '--csv', csv]);
    expect(r.status).toBe(0);
    expect(r.stdout).toMatch(/steps\s+50 \(stopped by steps\)/);
    expect(r.stdout).toMatch(/residual/);
    const trace = JSON.parse(readFileSync(out, 'utf8'));
    expect(trace.format).toBe('dem2d-trace');
    expect(trace.engine).toBe('typescript');
    expect(trace.samples.map((s: { step: number }) => s.step)).toEqual([0, 10, 20, 30, 40, 49]);
    for (const key of ['time', 'dt', 'dtCritical', 'contacts', 'x', 'y', 'angle', 'vx', 'vy', 'spin', 'energy', 'wallForces']) {
      expect(trace.samples[0]).toHaveProperty(key);
    }
    const lines = readFileSync(csv, 'utf8').trim().split('\n');
    expect(lines[0]).toBe('step,time,id,x,y,angle,vx,vy,spin');
    expect(lines.length).toBe(1 + 6 * 2);
  });

  it('a bad scene exits with code 2 and names the field', () => {
    const dir = mkdtempSync(join(tmpdir(), 'dem2d-'));
    const file = join(dir, 'bad.json');
    const scene = JSON.parse(readFileSync(join(root, 'public/scenes/two-discs.json'), 'utf8'));
    scene.materials.glass.restitution = 1.5;
    writeFileSync(file, JSON.stringify(scene));
    const r = sim([file]);
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/materials\.glass\.restitution/);
  });

  it('bad options are refused with the usage', () => {
    const r = sim(['public/scenes/two-discs.json', '--steps', '-3']);
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/--steps: expected a whole number/);
    const lone = sim(['public/scenes/two-discs.json', '--spatial-order']);
    expect(lone.status).toBe(2);
    expect(lone.stderr).toMatch(/--spatial-order goes with --save-scene/);
  });
});
