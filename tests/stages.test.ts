// Staged runs (docs/model-decisions.md "Staged runs"): each end condition, each change, the fields refused.
import { describe, expect, it } from 'vitest';
import { parseScene } from '../src/scenes/load.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { SceneError } from '../src/scenes/errors.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { runSimulation } from '../src/engine/run.ts';
import { StageRunner } from '../src/engine/stages.ts';

const R = 0.01;
/** A disc resting on a floor (wall 0, "floor"), a lid above it (wall 1, "lid"), a circle around the disc. */
function scene(stages: unknown[], extra: Partial<SceneInput> = {}): SceneInput {
  return {
    version: 1, name: 'stages',
    materials: { m: { density: 2500, normalStiffness: 1e6, shearStiffness: 5e5, friction: 0.3, restitution: 0.5 } },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0.7 },
    particles: [{ kind: 'list', material: 'm', discs: [{ x: 0, y: R, radius: R }, { x: 0.05, y: R, radius: R }] }],
    walls: [
      { name: 'floor', from: [-0.1, 0], to: [0.1, 0], material: 'm' },
      { name: 'lid', from: [0.1, 0.03], to: [-0.1, 0.03], material: 'm' },
    ],
    measure: [{ name: 'c', centre: [0, R], radius: 2 * R }],
    record: { every: 1000, particles: false, energy: false, walls: true },
    stages: stages as SceneInput['stages'],
    ...extra,
  };
}
const run = (input: SceneInput) => runSimulation(new Simulation(parseScene(input)));
const only = (input: SceneInput) => run(input).summary.stages![0];

describe('end conditions', () => {
  it('steps: the stage does exactly N steps, and the next starts where it ended', () => {
    const s = run(scene([{ name: 'a', until: { steps: 5 } }, { name: 'b', until: { steps: 3 } }])).summary;
    expect(s.stages!.map((r) => [r.start, r.end, r.endedBy])).toEqual([[0, 5, 'steps'], [5, 8, 'steps']]);
    expect(s.stoppedBy).toBe('stages');
  });

  it('time counts from the stage start: the first step whose end reaches T', () => {
    const t = run(scene([{ name: 'a', until: { steps: 7 } }, { name: 'b', until: { time: 0.01 } }]));
    const b = t.summary.stages![1];
    expect(b.endTime - b.startTime).toBeGreaterThanOrEqual(0.01);
    expect(b.endTime - b.startTime - t.samples.at(-1)!.dt).toBeLessThan(0.01);
  });

  it('ratio: ends at the first step whose unbalanced ratio is below it; that step is sampled', () => {
    const t = run(scene([{ name: 'settle', until: { ratio: 1e-3 } }]));
    expect(t.summary.stages![0].endedBy).toBe('ratio');
    const last = t.samples.at(-1)!;
    expect(last.step).toBe(t.summary.steps - 1);
    expect(last.ratio).toBeLessThan(1e-3);
    expect(last.stage).toBe(0);
  });

  it('wallForce and wallDisplacement: a lid driven onto the disc', () => {
    const force = run(scene([{ name: 'press', walls: { lid: { velocity: [0, -0.5] } }, until: { wallForce: { wall: 'lid', above: 5 } } }]));
    const [fx, fy] = force.samples.at(-1)!.wallForces![1];
    expect(force.summary.stages![0].endedBy).toBe('wallForce');
    expect(Math.hypot(fx, fy)).toBeGreaterThan(5);
    const moved = run(scene([{ name: 'lower', walls: { lid: { velocity: [0, -0.5] } }, until: { wallDisplacement: { wall: 'lid', above: 0.002 } } }]));
    const r = moved.summary.stages![0];
    // the pivot at t of the last step is more than 2 mm below where it began, at the step before it was not
    const dt = moved.samples.at(-1)!.dt;
    expect(0.5 * (r.endTime - dt - r.startTime)).toBeGreaterThan(0.002 - 1e-12);
    expect(0.5 * (r.endTime - 2 * dt - r.startTime)).toBeLessThanOrEqual(0.002 + 1e-12);
  });

  it('stress and porosity of a circle, bondsBroken, maxSteps', () => {
    expect(only(scene([{ name: 'p', until: { porosity: { circle: 'c', below: 0.9 } } }])).end).toBe(1); // a disc of radius R in a circle of 2R: n = 0.75
    expect(only(scene([{ name: 's', until: { stress: { circle: 'c', component: 'yy', above: 1 } } }])).endedBy).toBe('stress');
    const never = only(scene([{ name: 'n', until: { porosity: { circle: 'c', above: 0.9 } }, maxSteps: 7 }]));
    expect([never.end, never.endedBy]).toEqual([7, 'maxSteps']);
    const pulled = scene([
      { name: 'bond', bonds: 'make' },
      { name: 'pull', loads: [{ disc: 1, force: [50, 0] }], until: { bondsBroken: 1 }, maxSteps: 20_000 },
    ], { bonds: [{ kind: 'contact', gap: 1e-6, normalStrength: 1, shearStrength: 1 }], gravity: [0, 0] });
    (pulled.particles[0] as { discs: { x: number }[] }).discs[1].x = 2 * R;
    const t = run(pulled);
    expect(t.summary.stages!.map((r) => r.endedBy)).toEqual(['instant', 'bondsBroken']);
    expect(t.summary.bondBreaks!.length).toBe(1);
    expect(t.summary.bondBreaks![0].step).toBe(t.summary.steps - 1);
  });

  it('peakDrop: the floor drawn away from under the resting disc, its load falls from its peak', () => {
    const t = run(scene([{ name: 'rest', until: { ratio: 1e-4 } }, { name: 'drop', walls: { floor: { velocity: [0, -0.2] } }, until: { peakDrop: 0.5 }, maxSteps: 5000 }]));
    const drop = t.summary.stages![1];
    expect(drop.endedBy).toBe('peakDrop');
    const weight = 2 * 2500 * Math.PI * R * R * 9.81; // both discs rest on the floor
    const [, fy] = t.samples.at(-1)!.wallForces![0];
    expect(Math.abs(fy)).toBeLessThan(0.5 * weight * 1.1);
  });

  it('a stage with neither until nor maxSteps runs no step; skip ends the running one', () => {
    const sim = new Simulation(parseScene(scene([{ name: 'set', gravity: [0, -1] }, { name: 'wait', until: { steps: 100 } }, { name: 'after', until: { steps: 2 } }])));
    const runner = new StageRunner(sim);
    runner.step(null, false);
    expect(runner.records.map((r) => r.endedBy)).toEqual(['instant', null]);
    expect(sim.parameters().gravity).toEqual([0, -1]);
    runner.skip();
    expect(runner.records[1]).toMatchObject({ start: 0, end: 1, endedBy: 'skipped' });
    while (runner.step(null, false));
    expect(runner.records.map((r) => r.endedBy)).toEqual(['instant', 'skipped', 'steps']);
    expect(sim.stepIndex).toBe(3);
  });
});

describe('changes at a stage start', () => {
  it('parameters, a wall re-based where it is, a servo set and ended, a load, the sampling interval', () => {
    const sim = new Simulation(parseScene(scene([
      { name: 'a', walls: { lid: { servo: { stress: 100, gain: 1e-4, maxSpeed: 0.1 } } }, until: { steps: 20 } },
      { name: 'b', materials: { m: { friction: 0.1 } }, localDamping: 0.1, walls: { lid: { servo: null, velocity: [0.1, 0] } }, loads: [{ disc: 1, force: [0, -1] }], record: { every: 3 }, until: { steps: 10 } },
    ])));
    const runner = new StageRunner(sim);
    for (let k = 0; k < 20; k++) runner.step(null, false);
    expect(sim.walls.servo[1]).toBe(1);
    const y = sim.walls.startY[1], x = sim.walls.startX[1], t0 = sim.time;
    expect(y).toBeLessThan(0.03); // the servo lowered the lid toward the disc
    runner.step(null, false);
    expect(sim.walls.servo[1]).toBe(0);
    expect(sim.parameters().materials.m.friction).toBe(0.1);
    expect(sim.localDamping).toBe(0.1);
    expect(sim.discs.loadY[1]).toBe(-1);
    expect(runner.every).toBe(3);
    while (runner.step(null, false));
    // from where it stood at the stage start, at 0.1 m/s along x only
    expect(sim.walls.startY[1]).toBeCloseTo(y, 15);
    expect(sim.walls.startX[1] - x).toBeCloseTo(0.1 * (sim.time - t0), 12);
  });

  it('bonds "make": none at load, made between the discs that touch at the stage start', () => {
    const input = scene([{ name: 'wait', until: { steps: 3 } }, { name: 'bond', bonds: 'make' }], { bonds: [{ kind: 'parallel', gap: 1e-6, normalStiffness: 1e9, shearStiffness: 1e9, tensileStrength: 1e6, shearStrength: 1e6 }] });
    (input.particles[0] as { discs: { x: number }[] }).discs[1].x = 2 * R;
    const sim = new Simulation(parseScene(input));
    expect(sim.bonds!.count).toBe(0);
    const runner = new StageRunner(sim);
    while (runner.step(null, false));
    expect(sim.bonds!.count).toBe(1);
  });
});

describe('bad stage fields are refused, naming the field', () => {
  const refused = (input: SceneInput, path: string, words: string) => {
    let error: unknown;
    try { new Simulation(parseScene(input)); } catch (e) { error = e; }
    expect(error).toBeInstanceOf(SceneError);
    expect((error as Error).message).toContain(path);
    expect((error as Error).message).toContain(words);
  };
  it('names, walls, circles, servo and spin, loads, bonds, run', () => {
    refused(scene([{ name: 'a' }, { name: 'b' }, { name: 'c', walls: { top: { velocity: [0, -1] } } }]), 'stages.2.walls.top', 'no wall named "top"');
    refused(scene([{ name: 'a', until: { wallForce: { wall: '7', above: 1 } } }]), 'stages.0.until.wallForce.wall', 'no wall named "7"');
    refused(scene([{ name: 'a', until: { porosity: { circle: 'x', below: 1 } } }]), 'stages.0.until.porosity.circle', 'no measurement circle');
    refused(scene([{ name: 'a', until: { wallForce: { wall: 'lid', above: 1, below: 2 } } }]), 'stages.0.until.wallForce', '');
    refused(scene([{ name: 'a', until: { peakDrop: 0.2 } }]), 'stages.0.until.peakDrop', 'peakWall');
    refused(scene([{ name: 'a' }, { name: 'a' }]), 'stages.1.name', 'a second stage');
    refused(scene([{ name: 'a', walls: { lid: { servo: { stress: 1, gain: 1, maxSpeed: 1 } } } }, { name: 'b', walls: { lid: { velocity: [0, 1] } } }]), 'stages.1.walls.lid', 'servo wall');
    refused(scene([{ name: 'a', walls: { lid: { spin: 1 } } }, { name: 'b', walls: { lid: { servo: { stress: 1, gain: 1, maxSpeed: 1 } } } }]), 'stages.1.walls.lid.servo', 'spinning');
    refused(scene([{ name: 'a', bonds: 'make' }]), 'stages.0.bonds', 'no bonds');
    refused(scene([{ name: 'a', loads: [{ disc: 2, force: [0, 1] }] }]), 'stages.0.loads.0.disc', 'not a free disc');
    refused(scene([{ name: 'a', materials: { glass: { friction: 1 } } }]), 'stages.0.materials.glass', 'unknown material');
    refused(scene([{ name: 'a', until: { ratio: 'x < 1' } }]), 'stages.0.until.ratio', '');
    refused({ ...scene([{ name: 'a' }]), run: { steps: 10 } }, 'run', 'stages');
  });
});
