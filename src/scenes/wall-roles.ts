/**
 * Walls and platens named by their role, for plots, exports and messages: a wall's own `name` in the scene file,
 * else its place in the scene (a horizontal wall below the discs' middle is a floor, above it a lid; a vertical
 * wall left of the middle is a left wall, right of it a right wall; anything slanted is a plain wall), and a platen
 * (a group of driven discs) by the side of the specimen it presses on. Several walls of one role (the two halves of
 * a silo floor) are numbered in the order they stand. Pure data: reads end points, writes roles; the page puts
 * them in its language.
 */

export type WallRole = 'floor' | 'lid' | 'left' | 'right' | 'wall';
export type PlatenRole = 'top' | 'bottom' | 'left' | 'right';

export interface WallLabel {
  role: WallRole;
  /** The scene file's `name`, if it gives one (then the role is only a hint). */
  name: string | null;
  /** 1, 2, ... among walls of the same role when there are several; 0 when it is the only one. */
  ordinal: number;
}

/** A wall whose direction is within this slope (|dy| / |dx|) of horizontal counts as horizontal (and likewise). */
const LEVEL = 0.1;

/**
 * Roles of the walls (end points x0, y0, x1, y1 in m) around the discs whose bounds' middle is (cx, cy) (m).
 */
export function wallLabels(walls: readonly { from: readonly number[]; to: readonly number[]; name?: string }[], cx: number, cy: number): WallLabel[] {
  const roles = walls.map((w): WallRole => {
    const dx = w.to[0] - w.from[0], dy = w.to[1] - w.from[1];
    const mx = (w.from[0] + w.to[0]) / 2, my = (w.from[1] + w.to[1]) / 2;
    if (Math.abs(dy) <= LEVEL * Math.abs(dx)) return my <= cy ? 'floor' : 'lid';
    if (Math.abs(dx) <= LEVEL * Math.abs(dy)) return mx <= cx ? 'left' : 'right';
    return 'wall';
  });
  const count = new Map<WallRole, number>();
  for (const r of roles) count.set(r, (count.get(r) ?? 0) + 1);
  // number walls of one role left to right (floors, lids) or bottom to top (side walls), ties by index
  const along = (k: number, r: WallRole) => {
    const w = walls[k];
    return r === 'left' || r === 'right' ? (w.from[1] + w.to[1]) / 2 : (w.from[0] + w.to[0]) / 2;
  };
  return roles.map((role, k) => {
    const name = walls[k].name ?? null;
    if ((count.get(role) ?? 0) < 2 && role !== 'wall') return { role, name, ordinal: 0 };
    const ordinal = 1 + roles.filter((r, j) => r === role && (along(j, r) < along(k, r) || (along(j, r) === along(k, r) && j < k))).length;
    return { role, name, ordinal };
  });
}

/** The side a platen presses on, from the centroid (px, py) of its discs and the middle (cx, cy) of the scene. */
export function platenRole(px: number, py: number, cx: number, cy: number): PlatenRole {
  const dx = px - cx, dy = py - cy;
  if (Math.abs(dy) >= Math.abs(dx)) return dy >= 0 ? 'top' : 'bottom';
  return dx >= 0 ? 'right' : 'left';
}

/** The discs' bounds x0, y0, x1, y1 (m; infinite without discs). */
export function discBounds(d: { count: number; posX: ArrayLike<number>; posY: ArrayLike<number>; radius: ArrayLike<number> }): [number, number, number, number] {
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (let i = 0; i < d.count; i++) {
    x0 = Math.min(x0, d.posX[i] - d.radius[i]); x1 = Math.max(x1, d.posX[i] + d.radius[i]);
    y0 = Math.min(y0, d.posY[i] - d.radius[i]); y1 = Math.max(y1, d.posY[i] + d.radius[i]);
  }
  return [x0, y0, x1, y1];
}

/** The middle of the discs' bounds (discBounds), which places the walls' roles (floor below it, lid above) and the
 *  platens' (the side they press on); 0, 0 without discs. */
export function discsMiddle(b: readonly [number, number, number, number]): [number, number] {
  return Number.isFinite(b[0]) ? [(b[0] + b[2]) / 2, (b[1] + b[3]) / 2] : [0, 0];
}
