/**
 * A running simulation's state as a scene file (`npm run sim -- SCENE --save-scene FILE`): the discs where they
 * are now, with their velocities (at t - dt/2, which a scene's initial velocity means) and spins, and the walls
 * where they are now. The usual workflow of a DEM lab: make an assembly (place, expand, relax), save it, then
 * load it as the specimen of a test (add bonds, walls, a load). Removed discs are left out; materials, contact
 * model, bonds, guards, time step and run are kept from the original scene, except that the guards say
 * `initialOverlap: "settled"` (the saved overlaps are the state's contacts).
 */
import type { Simulation } from '../engine/simulation.ts';
import { MOTION_FIXED, MOTION_MEMBER, MOTION_PRESCRIBED, MOTION_REMOVED } from '../scenes/motion.ts';
import type { SceneInput } from '../scenes/schema.ts';
import { spatialOrder } from '../scenes/spatial-order.ts';

/** `spatialOrder`: list the discs in serpentine strips (src/scenes/spatial-order.ts; ids renumbered), else in id order. */
export function sceneOfState(sim: Simulation, options: { spatialOrder?: boolean } = {}): SceneInput {
  const d = sim.discs;
  const names = Object.keys(sim.scene.materials);
  const discs = [];
  const ids = options.spatialOrder ? spatialOrder(d.posX, d.posY, d.radius) : Int32Array.from({ length: d.count }, (_, i) => i);
  for (const i of ids) {
    if (d.motion[i] === MOTION_REMOVED || d.motion[i] === MOTION_MEMBER) continue;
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
    particles: [...(discs.length > 0 ? [{ kind: 'list' as const, material: names[0], discs }] : []), ...clumpGroups(sim, names)],
    walls,
  };
}

/**
 * The state at the end of a stage (a stage's `save`, docs/model-decisions.md "Staged runs"): as `sceneOfState`,
 * with the parameters and wall motions in force then (a stage may have changed them), no stages, and the bond
 * specs only once the bonds exist (`bondsMade`), so that the saved file loads as the state it is.
 */
export function sceneOfStage(sim: Simulation, bondsMade: boolean): SceneInput {
  const saved = sceneOfState(sim);
  const p = sim.parameters(), w = sim.walls;
  const walls = (saved.walls ?? []).map((wall, k) => {
    const { servo: _, ...rest } = wall;
    return {
      ...rest, spin: w.spin[k],
      ...(w.servo[k] === 1 ? { servo: { stress: w.servoStress[k], gain: w.servoGain[k], maxSpeed: w.servoMaxSpeed[k] } } : {}),
    };
  });
  const timeStep = sim.scene.timeStep.mode === 'auto' && p.fraction !== null ? { ...sim.scene.timeStep, fraction: p.fraction } : sim.scene.timeStep;
  return {
    ...saved, walls, timeStep, materials: p.materials, gravity: p.gravity,
    contactModel: { ...sim.scene.contactModel, localDamping: p.localDamping },
    bonds: bondsMade ? sim.scene.bonds : [],
  };
}

/**
 * The clumps where they are now, one `clump` group per material in clump order: each clump at its centre of mass
 * and angle (its body frame's origin there), its members at their offsets from it, its velocity and spin at
 * t - dt/2. Loaded again, the union's centre comes out at the origin to round-off.
 */
function clumpGroups(sim: Simulation, names: string[]): SceneInput['particles'] {
  const c = sim.clumps;
  if (c === null) return [];
  const d = sim.discs;
  const groups = new Map<number, { x: number; y: number; angle: number; vx: number; vy: number; spin: number; members: { x: number; y: number; radius: number }[] }[]>();
  for (let b = 0; b < c.count; b++) {
    const first = c.first[b], material = d.material[first];
    const members = [];
    for (let i = first; i < first + c.size[b]; i++) members.push({ x: c.offsetX[i], y: c.offsetY[i], radius: d.radius[i] });
    const list = groups.get(material) ?? [];
    list.push({ x: c.body.posX[b], y: c.body.posY[b], angle: c.body.angle[b], vx: c.body.velX[b], vy: c.body.velY[b], spin: c.body.angVel[b], members });
    groups.set(material, list);
  }
  return Array.from(groups, ([material, clumps]) => ({ kind: 'clump' as const, material: names[material], clumps }));
}
