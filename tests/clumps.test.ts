// Clumps (docs/model-decisions.md "Clumps"): the union's mass properties against independent exact forms, a rigid
// dumbbell's impact on a floor against the rigid-body impulse, energy of an undamped spinning clump, the
// no-self-contact rule, placement of generated clumps, and the loader's refusals.
import { describe, expect, it } from 'vitest';
import { clumpGeometry } from '../src/scenes/clump.ts';
import { parseScene } from '../src/scenes/load.ts';
import type { SceneInput } from '../src/scenes/schema.ts';
import { SceneError } from '../src/scenes/errors.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { convergenceOrder } from './support/analytic.ts';
import { runThroughImpact, simulate } from './support/run.ts';

const DENSITY = 2500;
const member = (x: number, y: number, radius: number) => ({ x, y, radius });

/** Area and polar moment about the origin of the circular segment of a circle of radius r (centre at the
 *  origin) cut off by the chord at distance r cos(beta): the sector minus the triangle with apex at the centre
 *  (independent of the Green's-theorem arcs: polar integrals over the sector and the triangle). */
function segment(r: number, beta: number): { area: number; polar: number; centroid: number } {
  const h = r * Math.cos(beta), tan = Math.tan(beta);
  const area = r * r * beta - h * h * tan;
  const polar = (r ** 4 * beta) / 2 - (h ** 4 / 2) * (tan + tan ** 3 / 3);
  // first moment along the axis: sector 2/3 r^3 sin(beta), triangle 2/3 h^3 tan(beta)
  const centroid = ((2 / 3) * r ** 3 * Math.sin(beta) - (2 / 3) * h ** 3 * tan) / area;
  return { area, polar, centroid };
}

/** Union of two overlapping discs on the x axis (centres 0 and d): area, centre x, polar moment about it, from
 *  the two discs minus their lens (two segments), each moved by the parallel-axis theorem. */
function twoDiscUnion(r1: number, r2: number, d: number): { area: number; centre: number; polar: number } {
  const a = (d * d + r1 * r1 - r2 * r2) / (2 * d); // the chord's distance from centre 1
  const s1 = segment(r1, Math.acos(a / r1)); // the lens part inside disc 2's side, of circle 1
  const s2 = segment(r2, Math.acos((d - a) / r2));
  // moments about the origin (centre 1): sum over disc 1, disc 2, minus the segments (segment 2 points to -x from d)
  const area = Math.PI * r1 * r1 + Math.PI * r2 * r2 - s1.area - s2.area;
  const first = Math.PI * r2 * r2 * d - s1.area * s1.centroid - s2.area * (d - s2.centroid);
  // polar moments about the origin: J_P = J_O' + A (|P - O'|^2 - |c - O'|^2) + A |c - P|^2 = J_O' + A (|c - P|^2 - |c - O'|^2)
  const seg2 = s2.polar + s2.area * ((d - s2.centroid) ** 2 - s2.centroid ** 2);
  const polarOrigin = (Math.PI * r1 ** 4) / 2 + (Math.PI * r2 ** 4) / 2 + Math.PI * r2 * r2 * d * d - s1.polar - seg2;
  const centre = first / area;
  return { area, centre, polar: polarOrigin - area * centre * centre };
}

describe('clump mass properties (the members\' union, exact)', () => {
  it('one disc: pi r^2 and pi r^4 / 2 about its centre, to round-off', () => {
    const g = clumpGeometry([member(0.3, -0.2, 0.5)]);
    expect(g.area).toBeCloseTo(Math.PI * 0.25, 15);
    expect(Math.abs(g.centreX - 0.3)).toBeLessThan(1e-15);
    expect(Math.abs(g.polar / ((Math.PI * 0.5 ** 4) / 2) - 1)).toBeLessThan(1e-14);
  });

  it('separated members: the parallel-axis sum, to round-off', () => {
    const r1 = 0.01, r2 = 0.02, d = 0.1;
    const g = clumpGeometry([member(0, 0, r1), member(d, 0, r2)]);
    const a1 = Math.PI * r1 * r1, a2 = Math.PI * r2 * r2;
    const c = (a2 * d) / (a1 + a2);
    const expected = (a1 * r1 * r1) / 2 + (a2 * r2 * r2) / 2 + a1 * c * c + a2 * (d - c) * (d - c);
    expect(Math.abs(g.area / (a1 + a2) - 1)).toBeLessThan(1e-14);
    expect(Math.abs(g.centreX / c - 1)).toBeLessThan(1e-13);
    expect(Math.abs(g.polar / expected - 1)).toBeLessThan(1e-13);
    // and the engine's body: m = rho T A, I = rho T J (thickness 1)
    const sim = simulate(sceneWith([{ x: 0, y: 0.5, members: [member(0, 0, r1), member(d, 0, r2)] }]));
    expect(Math.abs(sim.clumps!.body.mass[0] / (DENSITY * (a1 + a2)) - 1)).toBeLessThan(1e-14);
    expect(Math.abs(sim.clumps!.body.inertia[0] / (DENSITY * expected) - 1)).toBeLessThan(1e-13);
  });

  it.each([[0.01, 0.01, 0.012], [0.01, 0.015, 0.02], [0.02, 0.01, 0.0125]])('two overlapping members r = %s, %s at %s: the discs minus their lens, to round-off', (r1, r2, d) => {
    const g = clumpGeometry([member(0, 0, r1), member(d, 0, r2)]);
    const exact = twoDiscUnion(r1, r2, d);
    expect(Math.abs(g.area / exact.area - 1)).toBeLessThan(1e-12);
    expect(Math.abs(g.centreX / exact.centre - 1)).toBeLessThan(1e-12);
    expect(Math.abs(g.centreY)).toBeLessThan(1e-16);
    expect(Math.abs(g.polar / exact.polar - 1)).toBeLessThan(1e-12);
  });

  it('a turned and moved clump has the same area and polar moment (the arcs do not depend on the frame)', () => {
    const base = [member(0, 0, 0.01), member(0.012, 0, 0.008), member(0.005, 0.009, 0.007)];
    const a = 0.7, cx = 0.3, cy = -0.1;
    const moved = base.map((m) => member(cx + Math.cos(a) * m.x - Math.sin(a) * m.y, cy + Math.sin(a) * m.x + Math.cos(a) * m.y, m.radius));
    const g0 = clumpGeometry(base), g1 = clumpGeometry(moved);
    expect(Math.abs(g1.area / g0.area - 1)).toBeLessThan(1e-13);
    expect(Math.abs(g1.polar / g0.polar - 1)).toBeLessThan(1e-10); // J about c, with c of the moved frame ~ 0.3 m off
  });

  it('three members with a triple overlap: against a midpoint-rule grid, within its bound perimeter * h', () => {
    const members = [member(0, 0, 0.01), member(0.012, 0, 0.008), member(0.005, 0.009, 0.007)];
    const g = clumpGeometry(members);
    const n = 1500, lo = -0.011, hi = 0.021, h = (hi - lo) / n;
    let area = 0, sx = 0, sy = 0, s2 = 0;
    for (let a = 0; a < n; a++) {
      const y = lo + (a + 0.5) * h;
      for (let b = 0; b < n; b++) {
        const x = lo + (b + 0.5) * h;
        if (members.some((m) => (x - m.x) ** 2 + (y - m.y) ** 2 <= m.radius ** 2)) { area++; sx += x; sy += y; s2 += x * x + y * y; }
      }
    }
    const A = area * h * h, cx = sx / area, cy = sy / area, J = s2 * h * h - A * (cx * cx + cy * cy);
    // a cell the boundary crosses is the only one the rule can get wrong: at most perimeter / h cells of h^2
    const perimeter = members.reduce((p, m) => p + 2 * Math.PI * m.radius, 0);
    const bound = perimeter * h * Math.SQRT2;
    expect(Math.abs(A - g.area)).toBeLessThan(bound);
    expect(Math.abs(J - g.polar)).toBeLessThan(bound * 0.021 ** 2);
    expect(Math.abs(cx - g.centreX) * A).toBeLessThan(bound * 0.021);
  });
});

/** A scene of explicit clumps above a floor at y = 0, frictionless and undamped, gravity off unless given. */
function sceneWith(clumps: object[], extra: Partial<SceneInput> = {}): SceneInput {
  return {
    version: 1, name: 'clumps', gravity: [0, 0],
    materials: { glass: { density: DENSITY, normalStiffness: 2e8, shearStiffness: 1e8, friction: 0 } },
    contactModel: { normal: 'linear', tangential: 'none', damping: 'none', localDamping: 0 },
    particles: [{ kind: 'clump', material: 'glass', clumps } as SceneInput['particles'][number]],
    walls: [{ from: [-1, 0], to: [1, 0], material: 'glass' }],
    timeStep: { mode: 'auto', fraction: 0.05, every: 1_000_000 },
    run: { steps: 1 },
    ...extra,
  };
}

/** A dumbbell (two members r = 0.01 m, centres 0.016 m apart, overlapping) turned by `tilt`, its lowest point
 *  touching the floor at t = 0 (so the impact starts at a step), moving down at v. */
function dumbbell(tilt: number, v: number, fraction: number): Simulation {
  const half = 0.008, r = 0.01;
  const y = Math.abs(Math.sin(tilt)) * half + r;
  return simulate(sceneWith([{ x: 0, y, angle: tilt, vy: -v, members: [member(-half, 0, r), member(half, 0, r)] }], { timeStep: { mode: 'auto', fraction, every: 1_000_000 } }));
}

describe('a rigid dumbbell dropped on a frictionless floor (elastic linear contact)', () => {
  const v = 0.01;
  it('flat: both members land together, it rebounds at v with no spin; the error of second order in dt', () => {
    const errors: number[] = [], dts: number[] = [];
    for (const f of [0.1, 0.05, 0.025, 0.0125]) {
      const sim = dumbbell(0, v, f);
      runThroughImpact(sim);
      const c = sim.clumps!;
      // symmetric: the two members' moments cancel to round-off
      expect(Math.abs(c.body.angVel[0])).toBeLessThan(1e-12);
      errors.push(Math.abs(c.body.velY[0] / v - 1));
      dts.push(sim.dt);
    }
    // central differences on a conservative force: second order (as the disc-wall impact, tests/impact.test.ts)
    const order = convergenceOrder(dts, errors);
    expect(order).toBeGreaterThan(1.7);
    expect(order).toBeLessThan(2.5);
    expect(errors[3]).toBeLessThan(1e-4);
  });

  it('tilted 45 degrees, landing on one member: the rigid-body impulse P = 2 v / (1/m + d^2/I), the spin d P / I', () => {
    const sim = dumbbell(Math.PI / 4, v, 0.025);
    const c = sim.clumps!;
    const m = c.body.mass[0], I = c.body.inertia[0];
    const d = Math.min(c.armX[0], c.armX[1]); // the lower member's horizontal arm (the left one: negative)
    runThroughImpact(sim);
    // closed form of an instantaneous elastic frictionless impact at the arm d (the contact's point lies below the
    // member's centre): the contact point's normal velocity reverses, v_c' = V_y' + w' d = v
    const P = (2 * v) / (1 / m + (d * d) / I);
    const vyExact = -v + P / m, spinExact = (d * P) / I;
    // The spring's impact lasts t_c = pi sqrt(m_eff / K); the body turns by about w' t_c meanwhile, so the arm
    // (and so the impulse's moment) changes by that fraction: the closed form holds to it.
    const K = 1e8, mEff = 1 / (1 / m + (d * d) / I);
    const turn = Math.abs(spinExact) * Math.PI * Math.sqrt(mEff / K);
    expect(turn).toBeLessThan(1e-3);
    expect(spinExact).toBeLessThan(0); // hit under its left end, it turns clockwise
    expect(Math.sign(c.body.angVel[0])).toBe(-1);
    expect(Math.abs(c.body.angVel[0] / spinExact - 1)).toBeLessThan(turn);
    expect(Math.abs((c.body.velY[0] - vyExact) / v)).toBeLessThan(turn);
    expect(Math.abs(c.body.velX[0])).toBeLessThan(1e-15); // a frictionless floor pushes straight up
    // angular and linear impulse of the one contact: I dw = d m dV_y
    expect(Math.abs((I * c.body.angVel[0]) / (d * m * (c.body.velY[0] + v)) - 1)).toBeLessThan(turn);
    // elastic: kinetic energy back to 1/2 m v^2, to the integrator's error (second order, < 1e-4 as above)
    const kinetic = 0.5 * m * (c.body.velX[0] ** 2 + c.body.velY[0] ** 2) + 0.5 * I * c.body.angVel[0] ** 2;
    expect(Math.abs(kinetic / (0.5 * m * v * v) - 1)).toBeLessThan(1e-4);
  });
});

describe('rigid motion and energy', () => {
  it('members never touch each other: a free overlapping clump keeps its velocity and spin exactly, with no contact', () => {
    const sim = simulate(sceneWith([{ x: 0, y: 0.5, vx: 0.1, spin: 3, members: [member(-0.005, 0, 0.01), member(0.005, 0, 0.01), member(0, 0.006, 0.008)] }], { walls: [] }));
    const c = sim.clumps!;
    for (let n = 0; n < 200; n++) { sim.step(); expect(sim.lastContacts).toBe(0); }
    expect(c.body.velX[0]).toBe(0.1);
    expect(c.body.angVel[0]).toBe(3);
    // the members stay where the body puts them: their distance is the body-frame one
    const dx = sim.discs.posX[1] - sim.discs.posX[0], dy = sim.discs.posY[1] - sim.discs.posY[0];
    expect(Math.abs(Math.hypot(dx, dy) - 0.01)).toBeLessThan(1e-15);
    expect(sim.neighbors.discPairs.slotCount).toBe(0);
  });

  it('two spinning clumps colliding without damping or friction: kinetic energy conserved to second order in dt', () => {
    const errors: number[] = [], dts: number[] = [];
    for (const f of [0.1, 0.05]) {
      const sim = simulate(sceneWith([
        { x: -0.03, y: 0.5, vx: 0.05, spin: 4, members: [member(-0.008, 0, 0.01), member(0.008, 0, 0.01)] },
        { x: 0.03, y: 0.503, vx: -0.05, spin: -2, members: [member(-0.006, 0, 0.01), member(0.006, 0, 0.012)] },
      ], { walls: [], timeStep: { mode: 'auto', fraction: f, every: 1_000_000 } }), { ledger: true });
      const c = sim.clumps!;
      const energy = () => { let e = 0; for (let b = 0; b < 2; b++) e += 0.5 * c.body.mass[b] * (c.body.velX[b] ** 2 + c.body.velY[b] ** 2) + 0.5 * c.body.inertia[b] * c.body.angVel[b] ** 2; return e; };
      const before = energy();
      runThroughImpact(sim, 1_000_000);
      // the ledger's kinetic energy is the bodies' (the members add none)
      expect(Math.abs(sim.energy!.kinetic / before - 1)).toBeLessThan(1e-2);
      expect(c.body.angVel[0]).not.toBe(4); // the impact did turn them
      errors.push(Math.abs(energy() / before - 1));
      dts.push(sim.dt);
    }
    const order = convergenceOrder(dts, errors);
    expect(order).toBeGreaterThan(1.5);
    expect(errors[1]).toBeLessThan(1e-3);
  });

  it('dt_crit is the clump\'s (its members\' contacts, its mass and inertia), also after a live change of stiffness', () => {
    const clump = { x: 0, y: 0.01, members: [member(-0.008, 0, 0.01), member(0.008, 0, 0.01)] };
    const sim = simulate(sceneWith([clump]));
    const c = sim.clumps!;
    // resting flat on the floor at t = 0 (touching): each member's floor contact K_n = 1e8 (series of 2e8, 2e8)
    // counts to k_tran = 2e8, k_rot = 2 * 1e8 * rho^2 with rho = 0.008 + 0.01 (tangential none: K_s = 0)
    const expected = Math.sqrt(Math.min(c.body.mass[0] / 2e8, c.body.inertia[0] / (2e8 * 0.018 ** 2)));
    expect(Math.abs(sim.dtCritical / expected - 1)).toBeLessThan(1e-14);
    sim.setParameters({ materials: { glass: { normalStiffness: 8e8 } } });
    // the floor is glass too: K_n = 4e8 a contact (the series of 8e8 and 8e8), k_tran = 8e8
    const stiffer = Math.sqrt(Math.min(c.body.mass[0] / 8e8, c.body.inertia[0] / (8e8 * 0.018 ** 2)));
    expect(Math.abs(sim.dtCritical / stiffer - 1)).toBeLessThan(1e-14);
  });

  it('a clump resting on the floor under gravity with local damping settles, the ratio counting the body', () => {
    const sim = simulate(sceneWith([{ x: 0, y: 0.01 + 0.008 * Math.sin(0.2) + 1e-5, angle: 0.2, members: [member(-0.008, 0, 0.01), member(0.008, 0, 0.01)] }],
      { gravity: [0, -9.81], contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0.7 }, materials: { glass: { density: DENSITY, normalStiffness: 2e8, shearStiffness: 1e8, friction: 0.5, restitution: 0.5 } }, timeStep: { mode: 'auto', fraction: 0.5, every: 10 } }));
    for (let n = 0; n < 40_000; n++) sim.step(null, false, 0);
    sim.step(null, true, 1e-9);
    // flat on the floor: both members touch, the centre of mass one radius up less the overlap m g / (2 K)
    const c = sim.clumps!;
    expect(Math.abs(c.body.angle[0])).toBeLessThan(1e-6);
    expect(sim.lastContacts).toBe(2);
    const overlap = (c.body.mass[0] * 9.81) / 2 / 1e8;
    expect(Math.abs(c.body.posY[0] - (0.01 - overlap))).toBeLessThan(1e-3 * overlap);
    expect(sim.ratio).not.toBeNull();
    expect(sim.ratio!).toBeLessThan(1e-3);
  });
});

describe('generated clumps and the loader', () => {
  const template = [member(-0.004, 0, 0.006), member(0.004, 0, 0.006), member(0, 0.005, 0.004)];
  const generated = (extra: object = {}): SceneInput => sceneWith([], {
    particles: [{ kind: 'randomClump', material: 'glass', template, count: 40, seed: 11, box: [0, 0, 0.3, 0.3], scale: [0.8, 1.2], ...extra } as SceneInput['particles'][number]],
    walls: [],
  });

  it('places count clumps inside the box, members of different clumps not overlapping, the same from the same seed', () => {
    const a = new Simulation(parseScene(generated())), b = new Simulation(parseScene(generated()));
    const d = a.discs, c = a.clumps!;
    expect(c.count).toBe(40);
    expect(d.count).toBe(120);
    expect(Array.from(b.discs.posX)).toEqual(Array.from(d.posX));
    for (let i = 0; i < d.count; i++) {
      expect(d.posX[i] - d.radius[i]).toBeGreaterThanOrEqual(-1e-15);
      expect(d.posX[i] + d.radius[i]).toBeLessThanOrEqual(0.3 + 1e-15);
      for (let j = i + 1; j < d.count; j++) {
        if (c.clump[i] === c.clump[j]) continue;
        expect(Math.hypot(d.posX[j] - d.posX[i], d.posY[j] - d.posY[i])).toBeGreaterThanOrEqual(d.radius[i] + d.radius[j] - 1e-15);
      }
    }
    // scaled copies: each clump's members' radii are s times the template's, s in [0.8, 1.2]
    for (let k = 0; k < 40; k++) {
      const s = d.radius[3 * k] / 0.006;
      expect(s).toBeGreaterThanOrEqual(0.8);
      expect(s).toBeLessThanOrEqual(1.2);
      expect(Math.abs(d.radius[3 * k + 2] / 0.004 - s)).toBeLessThan(1e-14);
      expect(c.clump[3 * k]).toBe(k);
    }
  });

  it('refuses a member inside another, sphere mass, relax and a box too small, naming the field', () => {
    const refused = (scene: SceneInput): string => {
      try { parseScene(scene); } catch (e) { if (e instanceof SceneError) return e.message; throw e; }
      return 'accepted';
    };
    expect(refused(sceneWith([{ x: 0, y: 0.5, members: [member(0, 0, 0.01), member(0.002, 0, 0.005)] }]))).toMatch(/particles\.0\.clumps\.0\.members\.1.*within member 0/);
    expect(refused({ ...sceneWith([{ x: 0, y: 0.5, members: [member(0, 0, 0.01)] }]), massModel: 'sphere' })).toMatch(/particles\.0.*massModel/);
    expect(refused(sceneWith([{ x: 0, y: 0.5, members: [member(0, 0, 0.01)] }], { guards: { initialOverlap: 'relax' } }))).toMatch(/guards\.initialOverlap/);
    expect(refused(generated({ box: [0, 0, 0.02, 0.3] }))).toMatch(/particles\.0\.box/);
    expect(refused(sceneWith([{ x: 0, y: 0.5, members: [] }]))).toMatch(/particles\.0\.clumps\.0\.members/);
  });
});

describe('exports and a saved state', () => {
  it('the CSV and VTK carry a clump id per member; a saved state loads back to the same bodies', async () => {
    const { particlesCsv } = await import('../src/io/csv.ts');
    const { discsVtp } = await import('../src/io/vtk.ts');
    const { sceneOfState } = await import('../src/io/save-scene.ts');
    const sim = simulate(sceneWith([
      { x: 0, y: 0.5, angle: 0.4, vx: 0.2, spin: 1.5, members: [member(-0.005, 0, 0.01), member(0.005, 0, 0.01)] },
      { x: 0.1, y: 0.5, members: [member(0, 0, 0.01), member(0.012, 0, 0.006), member(0.005, 0.009, 0.007)] },
    ]));
    for (let n = 0; n < 10; n++) sim.step();
    const d = sim.discs, c = sim.clumps!;
    const snapshot = { count: d.count, x: d.posX, y: d.posY, radius: d.radius, angle: d.angle, vx: d.velX, vy: d.velY, spin: d.angVel, clump: c.clump };
    const rows = particlesCsv(0, 0, snapshot).trim().split('\n');
    expect(rows[0].endsWith(',clump')).toBe(true);
    expect(rows.slice(1).map((r) => r.split(',').at(-1))).toEqual(['0', '0', '1', '1', '1']);
    expect(discsVtp(snapshot)).toContain('Name="clump"');
    const again = new Simulation(parseScene(sceneOfState(sim)));
    const c2 = again.clumps!;
    expect(c2.count).toBe(2);
    for (let b = 0; b < 2; b++) {
      expect(Math.abs(c2.body.posX[b] - c.body.posX[b])).toBeLessThan(1e-15);
      expect(Math.abs(c2.body.mass[b] / c.body.mass[b] - 1)).toBeLessThan(1e-13);
      expect(Math.abs(c2.body.inertia[b] / c.body.inertia[b] - 1)).toBeLessThan(1e-12);
      expect(c2.body.angVel[b]).toBe(c.body.angVel[b]);
    }
    for (let i = 0; i < d.count; i++) expect(Math.abs(again.discs.posX[i] - d.posX[i])).toBeLessThan(1e-15);
  });

  it('the LAMMPS export refuses a clump scene, naming why', async () => {
    const { lammpsDeck } = await import('../src/io/lammps.ts');
    const sim = simulate(sceneWith([{ x: 0, y: 0.5, members: [member(-0.005, 0, 0.01), member(0.005, 0, 0.01)] }]));
    expect(() => lammpsDeck(sim, 100, 10)).toThrow(/clumps are not exported/);
  });
});
