/**
 * A running simulation's state as a scene file (`npm run sim -- SCENE --save-scene FILE`): the discs where they
 * are now, with their velocities (at t - dt/2, which a scene's initial velocity means) and spins, and the walls
 * where they are now. The usual workflow of a DEM lab: make an assembly (place, expand, relax), save it, then
 * load it as the specimen of a test (add bonds, walls, a load). Removed discs are left out; materials, contact
 * model, bonds, guards, time step and run are kept from the original scene, except that the guards say
 * `initialOverlap: "settled"` (the saved overlaps are the state's contacts).
 */
import type { Simulation } from '../engine/simulation.ts';
import { MOTION_FIXED, MOTION_PRESCRIBED, MOTION_REMOVED } from '../scenes/motion.ts';
import type { SceneInput } from '../scenes/schema.ts';
import { spatialOrder } from '../scenes/spatial-order.ts';

/** `spatialOrder`: list the discs in serpentine strips (src/scenes/spatial-order.ts; ids renumbered), else in id order. */
export function sceneOfState(sim: Simulation, options: { spatialOrder?: boolean } = {}): SceneInput {
  const d = sim.discs;
  const names = Object.keys(sim.scene.materials);
  const discs = [];
  const ids = options.spatialOrder ? spatialOrder(d.posX, d.posY, d.radius) : Int32Array.from({ length: d.count }, (_, i) => i);
  for (const i of ids) {
    if (d.motion[i] === MOTION_REMOVED) continue;
    const motion = d.motion[i] === MOTION_FIXED ? 'fixed' : d.motion[i] === MOTION_PRESCRIBED ? 'prescribed' : 'free';
    const loaded = d.hasLoads && motion === 'free' && (d.sceneLoadX[i] !== 0 || d.sceneLoadY[i] !== 0);
    discs.push({
      x: d.posX[i], y: d.posY[i], radius: d.radius[i], angle: d.angle[i],
      vx: d.velX[i], vy: d.velY[i], spin: d.angVel[i], motion, material: names[d.material[i]],
      ...(loaded ? { load: [d.sceneLoadX[i], d.sceneLoadY[i]] as [number, number] } : {}),
    } as const);
  }
  const w = sim.walls;
  const walls = sim.scene.walls.map((wall, k) => ({
    ...wall,
    from: [w.startX[k], w.startY[k]] as [number, number],
    to: [w.endX[k], w.endY[k]] as [number, number],
    pivot: [w.pivotX[k], w.pivotY[k]] as [number, number],
    velocity: [w.velX[k], w.velY[k]] as [number, number],
  }));
  const { version, name, description, massModel, thickness, gravity, materials, contactModel, neighbor, timeStep, run, record, measure, profiles, view, bonds } = sim.scene;
  // The saved overlaps are the state's contacts (docs/model-decisions.md "Guards"): "error" would refuse the file,
  // "relax" would push apart what the run settled, "allow" would warn of every confined assembly.
  const guards = { ...sim.scene.guards, initialOverlap: 'settled' as const };
  return {
    version, massModel, thickness, gravity, materials, contactModel, neighbor, guards, timeStep, run, record, measure, profiles, bonds,
    ...(view ? { view } : {}),
    ...(sim.scene.scaling ? { scaling: sim.scene.scaling } : {}), // the scene's own materials, so the same factors
    name: `${name} at t = ${sim.time.toPrecision(6)} s`.slice(0, 200),
    description: `Saved from "${name}" after ${sim.stepIndex} steps. ${description}`.slice(0, 5000),
    particles: discs.length > 0 ? [{ kind: 'list', material: names[0], discs }] : [],
    walls,
  };
}
