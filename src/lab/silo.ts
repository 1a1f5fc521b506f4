/**
 * The silo (issue 7, scene 6): grains poured into a tall bin and settled. Janssen: the walls' friction carries part
 * of the weight, so the vertical stress grows less and less with depth and saturates; a flat floor with an orifice
 * of width D discharges at a steady rate, Beverloo's law W ~ (D - k d)^(3/2) in 2D, whatever the fill height.
 * `npm run scenes` writes public/scenes/silo.json (the settled fill, the orifice open, 5 grain diameters wide).
 */
import type { SceneInput } from '../scenes/schema.ts';
import type { Simulation } from '../engine/simulation.ts';
import { settle } from './settle.ts';

export const SILO = { width: 0.06, grainDiameter: 0.005, orifice: 5 };

const GRAIN = { density: 2650, normalStiffness: 2e6, shearStiffness: 1e6, friction: 0.5, restitution: 0.3 };
const WALL = { density: 7800, normalStiffness: 2e6, shearStiffness: 1e6, friction: 0.5, restitution: 0.3 };

/** The fill: 800 grains poured from a loose placement into the closed bin, settled with a little local damping. */
function filled(): Simulation {
  const W = SILO.width;
  const scene: SceneInput = {
    version: 1, name: 'silo-fill', gravity: [0, -9.81],
    materials: { grain: GRAIN, steel: WALL },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0.3 },
    particles: [{ kind: 'random', material: 'grain', count: 800, seed: 1935, box: [0, 0, W, 0.75], radius: [0.002, 0.003] }],
    walls: [
      { from: [0, 0], to: [W, 0], material: 'steel' },
      { from: [0, 0.8], to: [0, 0], material: 'steel' },
      { from: [W, 0], to: [W, 0.8], material: 'steel' },
    ],
    neighbor: { skin: 0.0005 },
    run: { untilEquilibrium: true, ratio: 1e-3, maxSteps: 80_000 },
  };
  return settle(scene, 'the silo fill');
}

/** The silo scene with an orifice of `orifice` grain diameters in the middle of the floor (the fill as settled). */
export function siloScene(orifice = SILO.orifice): SceneInput {
  const sim = filled();
  const d = sim.discs;
  const W = SILO.width, D = orifice * SILO.grainDiameter;
  const discs = Array.from({ length: d.count }, (_, i) => ({ x: Math.round(d.posX[i] * 1e9) / 1e9, y: Math.round(d.posY[i] * 1e9) / 1e9, radius: d.radius[i] }));
  return {
    version: 1,
    name: 'silo and hopper',
    description:
      'Grains settled in a tall steel bin; the floor opens in the middle (5 grain diameters). The walls carry part of ' +
      'the weight by friction (Janssen): the pressure near the floor is far less than the weight of the grains ' +
      'above, so the outflow does not depend on how full the silo is. It runs at a steady rate (Beverloo: in 2D ' +
      'the rate grows as the orifice width to the power 3/2). Grains that fall out are counted and removed.',
    view: { eventDuration: 0.7, plots: ['walls', 'energy'] },
    gravity: [0, -9.81],
    materials: { grain: GRAIN, steel: WALL },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous', localDamping: 0 },
    particles: [{ kind: 'list', material: 'grain', discs }],
    walls: [
      { from: [0, 0], to: [(W - D) / 2, 0], material: 'steel' },
      { from: [(W + D) / 2, 0], to: [W, 0], material: 'steel' },
      { from: [0, 0.8], to: [0, 0], material: 'steel' },
      { from: [W, 0], to: [W, 0.8], material: 'steel' },
    ],
    measure: [0.04, 0.1, 0.16, 0.22, 0.28].map((y, k) => ({ name: `height${k}`, label: `${Math.round(100 * y)} cm above the outlet`, centre: [W / 2, y] as [number, number], radius: 0.02 })),
    neighbor: { skin: 0.0005 },
    guards: { domain: [-0.1, -0.2, W + 0.1, 1], outside: 'remove', initialOverlap: 'settled' },
    timeStep: { mode: 'auto', fraction: 0.5, every: 20 },
    run: { steps: 30_000 },
    record: { every: 500, particles: false, energy: true, walls: true },
  };
}
