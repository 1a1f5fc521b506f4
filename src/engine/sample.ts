/**
 * A sample of the state at the start time t of a step (positions at t, velocities at t as the mean of the two
 * half steps), as the trace and the page record it (README "The trace").
 */
import type { EnergyLedger } from './ledger.ts';
import { measureCircles, type MeasuredState, type Measurement } from './measure.ts';

export interface Sample {
  step: number;
  time: number;
  dt: number;
  dtCritical: number;
  contacts: number;
  /** Bonds that acted at t (intact after the step's breaks); only in a scene with bonds. */
  bonds?: number;
  ratio: number | null;
  /** A staged run: the index of the stage this step belongs to (src/engine/stages.ts). */
  stage?: number;
  x?: Float64Array;
  y?: Float64Array;
  angle?: Float64Array;
  vx?: Float64Array;
  vy?: Float64Array;
  spin?: Float64Array;
  energy?: EnergyLedger;
  wallForces?: [number, number][];
  drivenForces?: [number, number, number][];
  /** One per measurement circle of the scene. */
  measurements?: Measurement[];
}

export interface SampleRequest {
  particles: boolean;
  energy: boolean;
  walls: boolean;
}

/** The velocities at t - dt/2, kept by the step for the mean velocity at t. */
export interface OldVelocities {
  x: Float64Array;
  y: Float64Array;
  spin: Float64Array;
}

/** What a sample reads of a run (a Simulation is one). */
export interface SampledState extends MeasuredState {
  readonly stepIndex: number;
  readonly time: number;
  readonly dt: number;
  readonly dtCritical: number;
  readonly ratio: number | null;
  readonly energy: EnergyLedger | null;
  readonly drivenIds: Int32Array;
}

/** The sample at t of the step `sim` is in (between its velocities and its positions), `contacts` and `bonds` its counts. */
export function takeSample(sim: SampledState, request: SampleRequest, old: OldVelocities, contacts: number, bonds: number): Sample {
  const d = sim.discs;
  const s: Sample = {
    step: sim.stepIndex,
    time: sim.time,
    dt: sim.dt,
    dtCritical: sim.dtCritical,
    contacts,
    ...(sim.bonds !== null ? { bonds } : {}),
    ratio: sim.ratio,
  };
  if (request.particles) {
    const mean = (a: Float64Array, b: Float64Array) => Float64Array.from(a, (v, i) => (v + b[i]) / 2);
    s.x = Float64Array.from(d.posX);
    s.y = Float64Array.from(d.posY);
    s.angle = Float64Array.from(d.angle);
    s.vx = mean(old.x, d.velX);
    s.vy = mean(old.y, d.velY);
    s.spin = mean(old.spin, d.angVel);
  }
  const ledger = sim.energy;
  if (request.energy && ledger) s.energy = { ...ledger };
  if (sim.scene.measure.length > 0) s.measurements = measureCircles(sim);
  if (request.walls) {
    const w = sim.walls;
    s.wallForces = Array.from({ length: w.count }, (_, k) => [w.forceX[k], w.forceY[k]] as [number, number]);
    s.drivenForces = Array.from(sim.drivenIds, (i) => [d.forceX[i], d.forceY[i], d.torque[i]] as [number, number, number]);
  }
  return s;
}
