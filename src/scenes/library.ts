/**
 * Scene builders shared by the tests, the benchmark and the page (Box2D's `shared/`): each returns a plain
 * scene-file object (SceneInput), so whatever a test checks is also a file a user can open.
 */
import type { SceneInput } from './schema.ts';

export interface MaterialInput {
  density: number;
  normalStiffness: number;
  shearStiffness: number;
  friction: number;
  restitution?: number;
}

export const GLASS: MaterialInput = { density: 2500, normalStiffness: 1e6, shearStiffness: 1e6 / 3, friction: 0.5, restitution: 1 };

export interface ImpactOptions {
  radius?: number;
  speed?: number;
  restitution?: number;
  friction?: number;
  fraction?: number;
  steps?: number;
  every?: number;
  tangential?: 'none' | 'coulomb';
  damping?: 'none' | 'viscous';
}

/** What the impact scenes share: one GLASS material with the asked restitution and friction, the laws, the run. */
function impactScene(name: string, description: string, o: ImpactOptions): Omit<SceneInput, 'particles'> {
  const e = o.restitution ?? 1;
  return {
    version: 1,
    name,
    description,
    gravity: [0, 0],
    materials: { glass: { ...GLASS, restitution: e, friction: o.friction ?? GLASS.friction } },
    contactModel: { normal: 'linear', tangential: o.tangential ?? 'none', damping: o.damping ?? (e < 1 ? 'viscous' : 'none') },
    timeStep: { mode: 'auto', fraction: o.fraction ?? 0.1, every: 1 },
    run: { steps: o.steps ?? 2000 },
    record: { every: o.every ?? 1, particles: true, energy: true, walls: true },
  };
}

/** Two equal discs touching at t = 0 (zero overlap), closing head-on at `speed` each. */
export function headOnPair(o: ImpactOptions = {}): SceneInput {
  const r = o.radius ?? 0.01;
  const v = o.speed ?? 1;
  return {
    ...impactScene('head-on-pair', 'Two equal discs collide head-on; they touch at t = 0.', o),
    particles: [{ kind: 'list', material: 'glass', discs: [{ x: -r, y: 0, radius: r, vx: v }, { x: r, y: 0, radius: r, vx: -v }] }],
  };
}

export interface WallImpactOptions extends ImpactOptions {
  /** Tangential velocity (m/s) along the wall, in +x. */
  tangentialSpeed?: number;
  spin?: number;
}

/** A disc touching a floor (y = 0) at t = 0, moving down at `speed` and along it at `tangentialSpeed`. */
export function discOnFloor(o: WallImpactOptions = {}): SceneInput {
  const r = o.radius ?? 0.01;
  return {
    ...impactScene('disc-on-floor', 'A disc hits a fixed floor; it touches the floor at t = 0.', o),
    particles: [{ kind: 'list', material: 'glass', discs: [{ x: 0, y: r, radius: r, vx: o.tangentialSpeed ?? 0, vy: -(o.speed ?? 1), spin: o.spin ?? 0 }] }],
    walls: [{ from: [-1, 0], to: [1, 0], material: 'glass' }],
  };
}

export interface BoxOptions {
  count?: number;
  seed?: number;
  width?: number;
  height?: number;
  radius?: [number, number];
  friction?: number;
  restitution?: number;
  localDamping?: number;
  fraction?: number;
  steps?: number;
  skin?: number;
  every?: number;
  tangential?: 'none' | 'coulomb';
  damping?: 'none' | 'viscous';
  gravity?: [number, number];
}

/** Discs placed at random in an open-topped box (floor and two side walls), falling under gravity. */
export function pileInBox(o: BoxOptions = {}): SceneInput {
  const w = o.width ?? 0.2;
  const h = o.height ?? 0.3;
  const e = o.restitution ?? 0.5;
  return {
    version: 1,
    name: 'pile-in-box',
    description: 'Discs rain into a box and settle into a pile.',
    gravity: o.gravity ?? [0, -9.81],
    materials: {
      sand: { density: 2650, normalStiffness: 1e6, shearStiffness: 5e5, friction: o.friction ?? 0.5, restitution: e },
      steel: { density: 7800, normalStiffness: 1e7, shearStiffness: 5e6, friction: o.friction ?? 0.5, restitution: e },
    },
    contactModel: {
      normal: 'linear',
      tangential: o.tangential ?? 'coulomb',
      damping: o.damping ?? (e < 1 ? 'viscous' : 'none'),
      localDamping: o.localDamping ?? 0,
    },
    particles: [{ kind: 'random', material: 'sand', count: o.count ?? 200, seed: o.seed ?? 1, box: [0, 0, w, h], radius: o.radius ?? [0.004, 0.006] }],
    walls: [
      { from: [0, 0], to: [w, 0], material: 'steel' },
      { from: [0, h * 2], to: [0, 0], material: 'steel' },
      { from: [w, 0], to: [w, h * 2], material: 'steel' },
    ],
    neighbor: { skin: o.skin ?? 0 },
    timeStep: { mode: 'auto', fraction: o.fraction ?? 0.5 },
    run: { steps: o.steps ?? 5000 },
    record: { every: o.every ?? 100, particles: true, energy: true, walls: true },
  };
}

/** A wall-free gas of discs with random velocities: momentum must be conserved to round-off. */
export function discGas(o: BoxOptions & { speed?: number } = {}): SceneInput {
  const w = o.width ?? 0.2;
  const count = o.count ?? 100;
  const speed = o.speed ?? 0.5;
  // Velocities from a fixed pattern (no RNG needed): a disc's velocity depends on its id only.
  const discs = [] as { x: number; y: number; radius: number; vx: number; vy: number; spin: number }[];
  const side = Math.ceil(Math.sqrt(count));
  const pitch = w / side;
  for (let k = 0; k < count; k++) {
    const a = k % side, b = Math.floor(k / side);
    const r = pitch * (0.3 + 0.15 * ((k * 7) % 5) / 4);
    discs.push({ x: (a + 0.5) * pitch, y: (b + 0.5) * pitch, radius: r, vx: speed * Math.cos(k * 2.399), vy: speed * Math.sin(k * 2.399), spin: 10 * Math.sin(k) });
  }
  return {
    version: 1,
    name: 'disc-gas',
    description: 'Colliding discs with no walls and no gravity.',
    gravity: [0, 0],
    materials: { glass: { ...GLASS, friction: o.friction ?? 0.3, restitution: o.restitution ?? 1 } },
    contactModel: { normal: 'linear', tangential: o.tangential ?? 'coulomb', damping: o.damping ?? 'none' },
    particles: [{ kind: 'list', material: 'glass', discs }],
    neighbor: { skin: o.skin ?? 0 },
    timeStep: { mode: 'auto', fraction: o.fraction ?? 0.2 },
    run: { steps: o.steps ?? 2000 },
    record: { every: o.every ?? 100, particles: true, energy: true, walls: true },
  };
}

/**
 * A disc at rest on a straight slope of angle theta (rad) through the origin, touching it (the overlap
 * m g cos(theta) / K_n is 1e-7 R with these stiff bodies, negligible): the rolling-and-sliding benchmark.
 */
export function discOnIncline(theta: number, friction: number, radius = 0.01): SceneInput {
  const stiff = { ...GLASS, normalStiffness: 1e9, shearStiffness: 1e9 / 3, friction };
  const nx = Math.sin(theta), ny = Math.cos(theta);
  return {
    version: 1, name: 'incline', gravity: [0, -9.81],
    materials: { glass: stiff },
    contactModel: { normal: 'linear', tangential: 'coulomb', damping: 'viscous' },
    particles: [{ kind: 'list', material: 'glass', discs: [{ x: nx * radius, y: ny * radius, radius }] }],
    walls: [{ from: [-2 * Math.cos(theta), 2 * Math.sin(theta)], to: [2 * Math.cos(theta), -2 * Math.sin(theta)], material: 'glass' }],
  };
}
