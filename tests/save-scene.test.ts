// Saving a running state as a scene file (src/scenes/save.ts; `npm run sim -- --save-scene`): the saved scene
// is valid and, for a memoryless contact law, continues the run bit for bit.
import { describe, expect, it } from 'vitest';
import { parseScene } from '../src/scenes/load.ts';
import { sceneOfState } from '../src/io/save-scene.ts';
import { Simulation } from '../src/engine/simulation.ts';
import type { SceneInput } from '../src/scenes/schema.ts';

const scene: SceneInput = {
  version: 1, name: 'box', gravity: [0, -9.81],
  materials: { glass: { density: 2500, normalStiffness: 1e6, shearStiffness: 5e5, friction: 0.3 }, steel: { density: 7800, normalStiffness: 2e6, shearStiffness: 1e6, friction: 0.3 } },
  contactModel: { normal: 'linear', tangential: 'none', damping: 'none', localDamping: 0.3 },
  particles: [
    { kind: 'random', material: 'glass', count: 40, seed: 3, box: [0, 0, 0.2, 0.2], radius: [0.008, 0.012] },
    { kind: 'list', material: 'steel', discs: [{ x: 0.1, y: 0.3, radius: 0.01, vx: 0.5, spin: 2 }] },
  ],
  walls: [
    { from: [0, 0], to: [0.2, 0], material: 'steel', velocity: [0.01, 0] },
    { from: [0, 0.5], to: [0, 0], material: 'steel' },
    { from: [0.2, 0], to: [0.2, 0.5], material: 'steel' },
  ],
  timeStep: { mode: 'fixed', dt: 2e-5 },
};

describe('saving the state as a scene', () => {
  it('gives a valid scene that continues the run bit for bit (no contact history in this law)', () => {
    const a = new Simulation(parseScene(scene));
    for (let n = 0; n < 500; n++) a.step();
    const saved = parseScene(JSON.parse(JSON.stringify(sceneOfState(a))));
    const b = new Simulation(saved);
    expect(b.discs.count).toBe(a.discs.count);
    expect(Array.from(b.discs.material)).toEqual(Array.from(a.discs.material));
    for (let n = 0; n < 300; n++) { a.step(); b.step(); }
    expect(Array.from(b.discs.posX)).toEqual(Array.from(a.discs.posX));
    expect(Array.from(b.discs.angVel)).toEqual(Array.from(a.discs.angVel));
    // a moving wall's exact motion p0 + v t restarts from the saved p0: equal to round-off, not bit for bit
    for (let k = 0; k < a.walls.count; k++) expect(Math.abs(b.walls.startX[k] - a.walls.startX[k])).toBeLessThan(1e-15);
  });

  it('keeps the presentation (view) and says its overlaps are the settled contacts', () => {
    const a = new Simulation(parseScene({ ...scene, view: { speed: 'slow' } }));
    for (let n = 0; n < 500; n++) a.step();
    const saved = sceneOfState(a);
    expect(saved.view).toEqual({ speed: 'slow' });
    expect(saved.guards?.initialOverlap).toBe('settled');
    expect(sceneOfState(new Simulation(parseScene(scene))).view).toBeUndefined();
  });
});
