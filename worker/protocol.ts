/**
 * The one source of the messages between the page and the engine's worker (a discriminated union on `type`).
 * Frame buffers travel as transferables and come back to be refilled (no allocation per frame once warm).
 */

/** Page -> worker. */
export type ToWorker =
  | { type: 'init'; sceneText: string }
  | { type: 'play' }
  | { type: 'pause' }
  | { type: 'step'; count: number }
  | { type: 'reset' }
  /** Hands drawn buffers back for reuse. */
  | { type: 'return'; buffers: FrameBuffers };

/** Worker -> page. */
export type FromWorker =
  | { type: 'ready'; name: string; description: string; discCount: number; wallCount: number; bounds: [number, number, number, number] }
  | { type: 'frame'; buffers: FrameBuffers; discCount: number; contactCount: number; stats: FrameStats }
  | { type: 'error'; message: string; issues: { path: string; message: string }[] };

export interface FrameBuffers {
  /** Discs, stride 4: x (m), y (m), radius (m), angle (rad). */
  discs: Float32Array;
  /** Contacts, stride 5: x1, y1, x2, y2 (m; centre to centre, or centre to the wall's contact point), F_n (N). */
  contacts: Float32Array;
  /** Walls, stride 4: x1, y1, x2, y2 (m). */
  walls: Float32Array;
}

export interface FrameStats {
  time: number;
  step: number;
  dt: number;
  dtCritical: number;
  contacts: number;
  kinetic: number | null;
  ratio: number | null;
  /** Largest normal force in the frame (N), for the force-chain scale. */
  maxNormalForce: number;
  stepsPerSecond: number;
  playing: boolean;
}
