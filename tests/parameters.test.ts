// Live parameter changes and driving a disc (what the page's controls and mouse drag use): validated, applied
// between steps, and the running state is kept.
import { describe, expect, it } from 'vitest';
import { SceneError } from '../src/scenes/errors.ts';
import { discOnFloor, pileInBox } from '../src/scenes/library.ts';
import { simulate, stateHash } from './support/run.ts';

describe('setParameters', () => {
  it('a sliding disc decelerates at mu g; raising mu mid-run raises the deceleration to the new mu g', () => {
    // A disc sliding without spin on a floor under gravity: while it slides, a = -mu g (Coulomb), and its spin
    // grows at 2 mu g / R (disc inertia). Checked over 200 steps in each phase, well before it rolls.
    const scene = discOnFloor({ tangential: 'coulomb', friction: 0.2, tangentialSpeed: 2, speed: 0, fraction: 0.1 });
    scene.gravity = [0, -9.81];
    const group = scene.particles[0];
    if (group.kind !== 'list') throw new Error('discOnFloor gives a list');
    group.discs[0].y = 0.01 - (9.81 * 0.785398) / 5e5; // resting overlap m g / K_n
    const sim = simulate(scene);
    for (let n = 0; n < 300; n++) sim.step(); // settle the normal contact
    const measure = () => {
      const v0 = sim.discs.velX[0], t0 = sim.time;
      for (let n = 0; n < 200; n++) sim.step();
      return (sim.discs.velX[0] - v0) / (sim.time - t0);
    };
    // The normal force oscillates about mg (no damping): the mean deceleration is mu g within 2 %.
    expect(measure() / (-0.2 * 9.81)).toBeCloseTo(1, 1);
    sim.setParameters({ materials: { glass: { friction: 0.4 } } });
    expect(measure() / (-0.4 * 9.81)).toBeCloseTo(1, 1);
  });

  it('a stiffer material lowers dt_crit by sqrt of the ratio; a softer one raises it', () => {
    const sim = simulate(pileInBox({ count: 50 }));
    const before = sim.dtCritical;
    const p = sim.parameters();
    sim.setParameters({ materials: {
      sand: { normalStiffness: 4 * p.materials.sand.normalStiffness!, shearStiffness: 4 * p.materials.sand.shearStiffness! },
      steel: { normalStiffness: 4 * p.materials.steel.normalStiffness!, shearStiffness: 4 * p.materials.steel.shearStiffness! },
    } });
    // every stiffness x4: every sqrt(m/k) / 2
    expect(sim.dtCritical).toBeCloseTo(before / 2, 15);
    expect(sim.dt).toBeCloseTo(0.5 * sim.dtCritical, 15);
  });

  it('bad values are refused naming the field, and nothing changes', () => {
    const sim = simulate(pileInBox({ count: 50 }));
    for (let n = 0; n < 100; n++) sim.step();
    const hash = stateHash(sim);
    const params = JSON.stringify(sim.parameters());
    const cases: [Parameters<typeof sim.setParameters>[0], string][] = [
      [{ materials: { sand: { friction: -1 } } }, 'materials.sand.friction'],
      [{ materials: { sand: { restitution: 0 } } }, 'materials.sand.restitution'],
      [{ materials: { sand: { normalStiffness: NaN } } }, 'materials.sand.normalStiffness'],
      [{ materials: { clay: { friction: 1 } } }, 'materials.clay'],
      [{ gravity: [0, Infinity] }, 'gravity'],
      [{ localDamping: 1 }, 'contactModel.localDamping'],
      [{ fraction: 1.5 }, 'timeStep.fraction'],
    ];
    for (const [change, path] of cases) {
      let error: unknown;
      try { sim.setParameters(change); } catch (e) { error = e; }
      expect(error).toBeInstanceOf(SceneError);
      expect((error as SceneError).issues.map((i) => i.path)).toContain(path);
    }
    expect(JSON.stringify(sim.parameters())).toBe(params);
    expect(stateHash(sim)).toBe(hash);
  });
});

describe('drive (mouse drag)', () => {
  it('a driven disc moves at the given velocity; released, it moves under its forces', () => {
    const sim = simulate(pileInBox({ count: 100 }));
    for (let n = 0; n < 2000; n++) sim.step();
    const i = 0;
    sim.drive(i, [0.1, 0]);
    const x0 = sim.discs.posX[i];
    let t = 0;
    for (let n = 0; n < 500; n++) { t += sim.dt; sim.step(); }
    expect(sim.discs.posX[i] - x0).toBeCloseTo(0.1 * t, 12);
    expect(sim.drivenIds).toContain(i);
    sim.drive(i, null);
    expect(sim.drivenIds).not.toContain(i);
    const vy = sim.discs.velY[i];
    const dt = sim.dt;
    sim.step();
    // free again: central differences with its contact force and gravity (no local damping in this scene)
    expect(sim.discs.velY[i]).toBe(vy + (sim.discs.forceY[i] * sim.discs.invMass[i] - 9.81) * dt);
  });
});
