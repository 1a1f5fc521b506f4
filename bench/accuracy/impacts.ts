/**
 * The few-body questions with closed forms (src/verify/closed-forms.ts): a head-on impact's restitution, an
 * oblique impact's spin, a disc rolling and one sliding down a slope. Two discs cost nothing; their cost columns
 * are the cost of starting as much as of stepping, and the study keeps them for their errors.
 */
import type { Simulation } from '../../src/engine/simulation.ts';
import { dampingRatioFromRestitution } from '../../src/laws/damping-viscous.ts';
import { discOnFloor, discOnIncline, headOnPair } from '../../src/scenes/library.ts';
import { inclineSpeed, obliqueRebound, springDashpotImpact } from '../../src/verify/closed-forms.ts';
import { DEFAULT, measureRun, type Question } from './study.ts';

/** Steps until the first contact has come and gone. */
function throughImpact(sim: Simulation): void {
  let seen = false;
  for (let n = 0; n < 10_000_000; n++) {
    sim.step();
    if (sim.lastContacts > 0) seen = true;
    else if (seen) return;
  }
  throw new Error('the impact did not end');
}

const IMPACT_KNOBS = { fraction: [0.002, 0.01, 0.05, 0.2, 0.5, 0.8, 1], stiffness: [0.1, 0.01], mass: [10, 100] };
const K_GLASS = 5e5; // the series stiffness of two GLASS bodies, N/m

const THETA = (20 * Math.PI) / 180;
const incline = (mu: number): Question => ({
  id: mu >= Math.tan(THETA) / 3 ? 'rolling-on-an-incline' : 'sliding-on-an-incline',
  title: mu >= Math.tan(THETA) / 3 ? 'rolling on an incline' : 'sliding on an incline',
  what: `a disc from rest down a 20 degree slope, mu = ${mu}, for 0.2 s (of the scene's own time): its speed`,
  unit: 'm/s',
  presets: ['slope.json'],
  closedForm: { value: inclineSpeed(THETA, mu, 9.81, 0.2), source: mu >= Math.tan(THETA) / 3 ? 'v = 2/3 g sin(theta) t (rolling without slip)' : 'v = g (sin(theta) - mu cos(theta)) t (sliding)' },
  reference: { ...DEFAULT, fraction: 0.01 },
  knobs: { fraction: [0.05, 0.2, 0.5, 1], stiffness: [0.1, 0.01], mass: [10, 100], damping: [0.05, 0.3, 0.7] },
  seeds: [0],
  run: (s) => measureRun({ ...discOnIncline(THETA, mu), timeStep: { mode: 'auto', fraction: 1, every: 10 } }, s, (sim) => {
    while (sim.time + sim.dt / 2 < 0.2) sim.step();
    // the velocity is at t - dt/2 (leapfrog): interpolate to t = 0.2 s along the constant acceleration
    const v = Math.hypot(sim.discs.velX[0], sim.discs.velY[0]);
    return (v * 0.2) / (sim.time - sim.dt / 2);
  }),
});

export const IMPACT_QUESTIONS: Question[] = [
  {
    id: 'head-on-impact',
    title: 'head-on impact',
    what: 'two glass discs meet head-on at 1 m/s each, e = 0.5 (viscous dashpot, no pull): the restitution coefficient',
    unit: '(restitution)',
    presets: ['two-discs.json', 'bounce.json', 'cradle.json'],
    closedForm: { value: springDashpotImpact(glassHalfMass(), K_GLASS, dampingRatioFromRestitution(0.5), 2, true).restitution, source: 'the exact clipped spring-dashpot oscillator (src/verify/closed-forms.ts)' },
    reference: { ...DEFAULT, fraction: 0.0005 },
    knobs: IMPACT_KNOBS,
    seeds: [0],
    smoke: true,
    run: (s) => measureRun(headOnPair({ restitution: 0.5 }), s, (sim) => {
      throughImpact(sim);
      return (sim.discs.velX[1] - sim.discs.velX[0]) / 2;
    }),
  },
  {
    id: 'oblique-impact',
    title: 'oblique impact',
    what: 'a disc hits a floor at v_n = 0.01 m/s with slip 0.006 m/s, mu = 0.5, K_s = K_n/3: its spin after the impact',
    unit: 'rad/s',
    presets: ['bounce.json'],
    closedForm: { value: obliqueRebound(0.006, 0.01, 0.5, 0.01).spin, source: 'sticking throughout, the slip reverses: R w = -4/3 u0 (tests/oblique.test.ts)' },
    reference: { ...DEFAULT, fraction: 0.0005 },
    knobs: IMPACT_KNOBS,
    seeds: [0],
    smoke: true,
    run: (s) => measureRun(discOnFloor({ tangential: 'coulomb', friction: 0.5, tangentialSpeed: 0.006, speed: 0.01 }), s, (sim) => {
      throughImpact(sim);
      return sim.discs.angVel[0];
    }),
  },
  incline(0.5),
  incline(0.05),
];

/** Half the mass of a GLASS disc of 1 cm (the pair's effective mass), kg. */
function glassHalfMass(): number {
  return (2500 * Math.PI * 0.01 * 0.01) / 2;
}
