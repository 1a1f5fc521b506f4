/**
 * Live parameter changes (the page's controls): what `Simulation.setParameters` may change while a scene runs,
 * validated before anything changes. A change of stiffness re-estimates dt_crit at once (auto mode); a fixed dt
 * that the change makes unstable is refused like a scene file's.
 */
import { SceneError } from '../scenes/errors.ts';
import { materialSchema, type Material, type Scene } from '../scenes/schema.ts';
import { MaterialTable } from './materials.ts';
import { modelScene, scaleMaterial, type Scaling } from '../scenes/scaling.ts';
import { CriticalStep } from './timestep.ts';
import type { ClumpState } from './clumps.ts';
import type { BondState } from './bonds.ts';
import type { NeighborSearch } from './contacts.ts';
import type { DiscState } from './discs.ts';
import type { ModelFlags } from './contact-model.ts';
import type { WallState } from './walls.ts';

/** What `setParameters` may change while a scene runs. */
export interface ParameterChange {
  materials?: Record<string, Partial<Material>>;
  gravity?: [number, number];
  localDamping?: number;
  fraction?: number;
}

/** The state a change is checked against. */
export interface ParameterContext {
  scene: Scene;
  materialList: Material[];
  materialNames: readonly string[];
  discs: DiscState;
  walls: WallState;
  neighbors: NeighborSearch;
  bonds: BondState | null;
  clumps: ClumpState | null;
  flags: ModelFlags;
  dt: number;
  /** The scene's scaling: a change is given in the scene's own values, and the tables hold the scaled ones. */
  scaling: Scaling;
}

/** The new material tables and critical step of a valid change; throws a SceneError naming each bad field. */
export function planParameterChange(c: ParameterContext, change: ParameterChange): { materialList: Material[]; table: MaterialTable; wallTable: MaterialTable; critical: CriticalStep; dtCritical: number } {
  const issues: { path: string; message: string }[] = [];
  const next = c.materialList.map((m) => ({ ...m }));
  for (const [name, partial] of Object.entries(change.materials ?? {})) {
    const index = c.materialNames.indexOf(name);
    if (index < 0) { issues.push({ path: `materials.${name}`, message: `unknown material "${name}"` }); continue; }
    const merged = materialSchema.safeParse({ ...scaleMaterial(next[index], c.scaling, true), ...partial });
    if (!merged.success) {
      for (const issue of merged.error.issues) issues.push({ path: ['materials', name, ...issue.path].join('.'), message: issue.message });
    } else next[index] = scaleMaterial(merged.data, c.scaling);
  }
  const finite = (v: unknown) => typeof v === 'number' && Number.isFinite(v);
  if (change.gravity !== undefined && !(Array.isArray(change.gravity) && change.gravity.length === 2 && change.gravity.every(finite))) {
    issues.push({ path: 'gravity', message: 'expected two finite numbers (m/s^2)' });
  }
  if (change.localDamping !== undefined && !(finite(change.localDamping) && change.localDamping >= 0 && change.localDamping < 1)) {
    issues.push({ path: 'contactModel.localDamping', message: 'expected a number in [0, 1)' });
  }
  if (change.fraction !== undefined) {
    if (c.scene.timeStep.mode !== 'auto') issues.push({ path: 'timeStep.fraction', message: 'the scene has a fixed time step' });
    else if (!(finite(change.fraction) && change.fraction > 0 && change.fraction <= 1)) issues.push({ path: 'timeStep.fraction', message: 'expected a number in (0, 1]' });
  }
  if (issues.length > 0) throw new SceneError(issues);
  const model = modelScene(c.scene);
  const table = new MaterialTable(next, model.contactTypes.discDisc);
  const wallTable = new MaterialTable(next, model.contactTypes.discWall);
  const critical = new CriticalStep(c.discs, c.walls, table, c.flags, wallTable);
  const dtCritical = critical.estimate(c.discs, c.neighbors.discPairs, c.neighbors.wallPairs, c.walls, c.bonds, c.clumps);
  if (c.scene.timeStep.mode === 'fixed' && c.dt > dtCritical) {
    throw SceneError.at('materials', `with these stiffnesses the critical time step is ${dtCritical} s, below the scene's fixed dt ${c.dt} s`);
  }
  return { materialList: next, table, wallTable, critical, dtCritical };
}
