/**
 * The verification checks: the 2D analogues of Chung & Ooi's (2011) benchmark tests for DEM codes (normal elastic
 * impacts of two discs and of a disc on a wall, normal impacts at several restitution coefficients, oblique impacts
 * on a wall over a range of angles, impacts of discs of unequal size and of different materials) and a disc rolling
 * and sliding down a slope, each run by the engine and compared with its closed form (src/verify/closed-forms.ts).
 * Shown as a table in the page's Checks panel (run in the engine's worker) and by `npm run verify`, in the style of
 * Kratos's nightly DEM benchmark log: what is checked, the expected value and where it comes from, the measured
 * value, the error, the tolerance and the run time. Impacts run at 0.005 of the critical time step (about 1,000
 * steps per contact): the dashpot reads the velocity half a step late (physics.md), an O(dt) error in the
 * restitution of 1.5 % at 0.05 dt_crit for e = 0.5 (docs/speed-vs-error.md) and 0.15 % here, and a contact's
 * duration is counted in whole steps (0.1 % here); each tolerance is a few times that error.
 */
import { parseScene } from '../scenes/load.ts';
import type { SceneInput } from '../scenes/schema.ts';
import { Simulation } from '../engine/simulation.ts';
import { GLASS, discOnFloor, discOnIncline, headOnPair } from '../scenes/library.ts';
import { inclineSpeed, obliqueRebound, springDashpotImpact } from './closed-forms.ts';

/** What a check is: its id, what it checks (English and Hungarian), the closed form's source, the quantity. */
interface CheckInfo {
  id: string;
  /** What is checked, in a sentence (English), and in Hungarian for the page. */
  title: string;
  titleHu: string;
  /** The closed form and where it comes from. */
  source: string;
  quantity: string;
  unit: string;
  tolerance: number;
}

export interface CheckResult extends CheckInfo {
  expected: number;
  measured: number;
  /** |measured - expected| / |expected| (or the absolute error where expected is 0). */
  error: number;
  pass: boolean;
  /** Wall seconds the check took. */
  seconds: number;
}

interface Check extends CheckInfo {
  /** Runs the engine; returns the expected and the measured value. */
  run: () => { expected: number; measured: number };
}

/** The time-step fraction of the impacts: about 1,000 steps per contact. */
const FRACTION = 0.005;

/** physics.md: the damping ratio that gives restitution e to an unclipped linear oscillator. */
function dampingRatio(e: number): number {
  if (e >= 1) return 0;
  const l = Math.log(e);
  return -l / Math.sqrt(l * l + Math.PI * Math.PI);
}

/** Steps until the first contact has come and gone; the time it lasted (from the step it appeared to the step it went). */
function throughImpact(sim: Simulation): number {
  let start = -1;
  for (let n = 0; n < 2_000_000; n++) {
    const t = sim.time;
    sim.step();
    if (sim.lastContacts > 0 && start < 0) start = t;
    if (sim.lastContacts === 0 && start >= 0) return t - start;
  }
  throw new Error('the impact did not end');
}

const simulate = (scene: SceneInput) => new Simulation(parseScene({ ...scene, timeStep: { mode: 'auto', fraction: FRACTION, every: 1 } }), { ledger: false });

/** K of two glass bodies in series (N/m): a contact of 1e6 and 1e6. */
const K_GLASS = GLASS.normalStiffness / 2;

function normalPair(e: number): Check {
  return {
    id: `normal-pair-e${e}`, title: `Two equal discs collide head-on at 1 m/s each, restitution e = ${e}`,
    titleHu: `Két egyforma korong frontális ütközése 1 m/s-mal, ütközési tényező e = ${String(e).replace('.', ',')}`,
    source: e === 1 ? 'linear spring: relative exit speed = entry speed (Chung & Ooi test 1)' : 'the clipped spring-dashpot oscillator, damping ratio from e (Chung & Ooi test 3; physics.md)',
    quantity: 'restitution coefficient', unit: '', tolerance: 5e-3,
    run: () => {
      const sim = simulate(headOnPair({ restitution: e, speed: 1 }));
      throughImpact(sim);
      const m = sim.discs.mass[0] / 2;
      const expected = springDashpotImpact(m, K_GLASS, dampingRatio(e), 2, true).restitution;
      return { expected, measured: (sim.discs.velX[1] - sim.discs.velX[0]) / 2 };
    },
  };
}

const CHECKS: Check[] = [
  normalPair(1),
  {
    id: 'normal-pair-duration', title: 'Two equal discs collide head-on, elastic: how long they touch',
    titleHu: 'Két egyforma korong rugalmas frontális ütközése: az érintkezés ideje',
    source: 'linear spring on the reduced mass m* = m/2: t_c = pi sqrt(m*/K) (Chung & Ooi test 1)',
    quantity: 'contact time', unit: 's', tolerance: 5e-3,
    run: () => {
      const sim = simulate(headOnPair({ restitution: 1 }));
      const measured = throughImpact(sim);
      return { expected: Math.PI * Math.sqrt(sim.discs.mass[0] / 2 / K_GLASS), measured };
    },
  },
  {
    id: 'normal-wall', title: 'A disc hits a wall head-on at 1 m/s, elastic: its rebound speed',
    titleHu: 'Egy korong 1 m/s-mal merőlegesen falnak ütközik, rugalmasan: a visszapattanás sebessége',
    source: 'linear spring on the disc\'s mass: exit speed = entry speed (Chung & Ooi test 2)',
    quantity: 'rebound speed', unit: 'm/s', tolerance: 2e-3,
    run: () => {
      const sim = simulate(discOnFloor({ restitution: 1, speed: 1 }));
      throughImpact(sim);
      return { expected: 1, measured: sim.discs.velY[0] };
    },
  },
  normalPair(0.8),
  normalPair(0.5),
  normalPair(0.2),
  ...[10, 30, 45, 60].map((angle): Check => {
    const V = 0.02, mu = 0.3, R = 0.01;
    const theta = (angle * Math.PI) / 180;
    const u0 = V * Math.sin(theta), vn = V * Math.cos(theta);
    const want = obliqueRebound(u0, vn, mu, R);
    return {
      id: `oblique-${angle}`, title: `A disc hits a wall at ${angle} degrees from the normal (0.02 m/s, mu = 0.3, K_s = K_n/3): its spin after`,
      titleHu: `Egy korong a normálistól ${angle} fokban ütközik falnak (0,02 m/s, μ = 0,3, K_s = K_n/3): a forgása utána`,
      source: `${want.sticking ? 'sticking' : 'sliding'} throughout: the tangential impulse from the shared normal and tangential period (Chung & Ooi test 4; tests/oblique.test.ts)`,
      quantity: 'spin after impact', unit: 'rad/s', tolerance: 5e-3,
      run: () => {
        const sim = simulate(discOnFloor({ tangential: 'coulomb', friction: mu, restitution: 1, tangentialSpeed: u0, speed: vn, radius: R }));
        throughImpact(sim);
        return { expected: want.spin, measured: sim.discs.angVel[0] };
      },
    };
  }),
  {
    id: 'unequal-pair', title: 'A disc of radius 1 cm meets one of 2 cm of a stiffer material, elastic: how long they touch',
    titleHu: 'Egy 1 cm sugarú korong egy 2 cm-es, merevebb anyagú koronggal ütközik, rugalmasan: az érintkezés ideje',
    source: 'linear spring of the two stiffnesses in series on the reduced mass m1 m2 / (m1 + m2): t_c = pi sqrt(m*/K) (Chung & Ooi tests 7 and 8)',
    quantity: 'contact time', unit: 's', tolerance: 5e-3,
    run: () => {
      const steel = { ...GLASS, density: 7800, normalStiffness: 4e6, shearStiffness: 4e6 / 3 };
      const scene: SceneInput = {
        ...headOnPair({ restitution: 1 }),
        materials: { glass: GLASS, steel },
        particles: [{ kind: 'list', material: 'glass', discs: [{ x: -0.01, y: 0, radius: 0.01, vx: 1 }] }, { kind: 'list', material: 'steel', discs: [{ x: 0.02, y: 0, radius: 0.02, vx: -0.5 }] }],
      };
      const sim = simulate(scene);
      const measured = throughImpact(sim);
      const m1 = sim.discs.mass[0], m2 = sim.discs.mass[1];
      const k = (GLASS.normalStiffness * steel.normalStiffness) / (GLASS.normalStiffness + steel.normalStiffness);
      return { expected: Math.PI * Math.sqrt((m1 * m2) / (m1 + m2) / k), measured };
    },
  },
  ...[{ mu: 0.5, name: 'rolls', hu: 'gördül' }, { mu: 0.05, name: 'slides', hu: 'csúszik' }].map(({ mu, name, hu }): Check => ({
    id: `incline-${name}`, title: `A disc ${name} from rest down a 20 degree slope (mu = ${mu}) for 0.2 s: its speed`,
    titleHu: `Egy korong nyugalomból ${hu} le egy 20 fokos lejtőn (μ = ${String(mu).replace('.', ',')}) 0,2 s-ig: a sebessége`,
    source: mu >= Math.tan((20 * Math.PI) / 180) / 3 ? 'rolling without slip: v = 2/3 g sin(theta) t (disc, I = m R^2/2)' : 'sliding: v = g (sin(theta) - mu cos(theta)) t',
    quantity: 'speed', unit: 'm/s', tolerance: 5e-3,
    run: () => {
      const theta = (20 * Math.PI) / 180;
      const scene = discOnIncline(theta, mu);
      const sim = new Simulation(parseScene({ ...scene, timeStep: { mode: 'auto', fraction: 0.2, every: 10 } }), { ledger: false });
      while (sim.time < 0.2) sim.step();
      // the velocities are at t - dt/2 (leapfrog)
      return { expected: inclineSpeed(theta, mu, 9.81, sim.time - sim.dt / 2), measured: Math.hypot(sim.discs.velX[0], sim.discs.velY[0]) };
    },
  })),
];

/** The checks' ids and titles, in the order they run. */
export const CHECK_LIST: readonly { id: string; title: string; titleHu: string }[] = CHECKS.map((c) => ({ id: c.id, title: c.title, titleHu: c.titleHu }));

/** Runs check `id`; `clock` gives milliseconds (performance.now where there is one). */
export function runCheck(id: string, clock: () => number = () => performance.now()): CheckResult {
  const check = CHECKS.find((c) => c.id === id);
  if (!check) throw new Error(`no check named ${id}`);
  const start = clock();
  const { expected, measured } = check.run();
  const seconds = (clock() - start) / 1000;
  const error = expected === 0 ? Math.abs(measured) : Math.abs(measured - expected) / Math.abs(expected);
  return {
    id: check.id, title: check.title, titleHu: check.titleHu, source: check.source, quantity: check.quantity, unit: check.unit,
    expected, measured, error, tolerance: check.tolerance, pass: Number.isFinite(error) && error <= check.tolerance, seconds,
  };
}
