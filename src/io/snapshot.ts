/**
 * The shapes the file writers read: one frame's discs, contacts and walls, as plain arrays in SI units. The page
 * builds them from a frame's buffers, the CLI from a trace sample and the engine's contact list; the writers do
 * not know which.
 */

export interface DiscSnapshot {
  count: number;
  x: ArrayLike<number>;
  y: ArrayLike<number>;
  radius: ArrayLike<number>;
  angle: ArrayLike<number>;
  vx: ArrayLike<number>;
  vy: ArrayLike<number>;
  spin: ArrayLike<number>;
  /** Material index per disc (into `materialNames` of the writer), optional. */
  material?: ArrayLike<number>;
  /** Mean stress per disc (Pa), optional. */
  stress?: ArrayLike<number>;
  /** Clump id per disc (-1: no member), only in a scene with clumps (docs/model-decisions.md "Clumps"). */
  clump?: ArrayLike<number>;
}

export interface ContactSnapshot {
  count: number;
  /** End points (m): the first disc's centre, and the partner's centre or the point on the wall. */
  x1: ArrayLike<number>;
  y1: ArrayLike<number>;
  x2: ArrayLike<number>;
  y2: ArrayLike<number>;
  /** N; compression positive. */
  normalForce: ArrayLike<number>;
  shearForce: ArrayLike<number>;
  /** 1 for a disc-wall contact, 0 for a disc pair. */
  wall: ArrayLike<number>;
  /** 1 while the contact slides. */
  sliding: ArrayLike<number>;
}

export interface WallSnapshot {
  count: number;
  /** x1, y1, x2, y2 per wall (m). */
  ends: ArrayLike<number>;
}

export interface FrameSnapshot {
  step: number;
  time: number;
  discs: DiscSnapshot;
  contacts: ContactSnapshot;
  walls: WallSnapshot;
}
