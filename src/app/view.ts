/**
 * Drawing a frame: discs, walls and force chains on a canvas. Pure view: it reads the frame buffers
 * (worker/protocol.ts strides) and one model-to-pixel transform (model in metres, y up); it computes no physics.
 */
import type { FrameBuffers } from '../../worker/protocol.ts';

export interface Transform {
  scale: number;
  offsetX: number;
  offsetY: number;
}

/** Fits the model rectangle [x0, y0, x1, y1] (m) into a canvas of width x height pixels, y up, with a margin. */
export function fitTransform(bounds: [number, number, number, number], width: number, height: number, margin = 0.05): Transform {
  const [x0, y0, x1, y1] = bounds;
  const w = Math.max(x1 - x0, 1e-9);
  const h = Math.max(y1 - y0, 1e-9);
  const scale = Math.min(width / (w * (1 + 2 * margin)), height / (h * (1 + 2 * margin)));
  return { scale, offsetX: width / 2 - ((x0 + x1) / 2) * scale, offsetY: height / 2 + ((y0 + y1) / 2) * scale };
}

export function toPixels(t: Transform, x: number, y: number): [number, number] {
  return [t.offsetX + x * t.scale, t.offsetY - y * t.scale];
}

export function drawFrame(ctx: CanvasRenderingContext2D, t: Transform, frame: FrameBuffers, discCount: number, contactCount: number, wallCount: number, maxForce: number): void {
  const { width, height } = ctx.canvas;
  ctx.clearRect(0, 0, width, height);
  ctx.fillStyle = '#c9d6df';
  ctx.strokeStyle = '#5b7083';
  ctx.lineWidth = 1;
  const d = frame.discs;
  for (let i = 0; i < discCount; i++) {
    const [px, py] = toPixels(t, d[4 * i], d[4 * i + 1]);
    const r = d[4 * i + 2] * t.scale;
    ctx.beginPath();
    ctx.arc(px, py, r, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    // a radius line shows the rotation
    const a = d[4 * i + 3];
    ctx.beginPath();
    ctx.moveTo(px, py);
    ctx.lineTo(px + r * Math.cos(a), py - r * Math.sin(a));
    ctx.stroke();
  }
  ctx.strokeStyle = '#c0392b';
  ctx.lineCap = 'round';
  const c = frame.contacts;
  const widthScale = maxForce > 0 ? 6 / maxForce : 0;
  for (let k = 0; k < contactCount; k++) {
    const f = c[5 * k + 4];
    if (f <= 0) continue;
    const [ax, ay] = toPixels(t, c[5 * k], c[5 * k + 1]);
    const [bx, by] = toPixels(t, c[5 * k + 2], c[5 * k + 3]);
    ctx.lineWidth = Math.max(0.5, f * widthScale);
    ctx.beginPath();
    ctx.moveTo(ax, ay);
    ctx.lineTo(bx, by);
    ctx.stroke();
  }
  ctx.strokeStyle = '#1b232b';
  ctx.lineWidth = 3;
  const w = frame.walls;
  for (let k = 0; k < wallCount; k++) {
    const [ax, ay] = toPixels(t, w[4 * k], w[4 * k + 1]);
    const [bx, by] = toPixels(t, w[4 * k + 2], w[4 * k + 3]);
    ctx.beginPath();
    ctx.moveTo(ax, ay);
    ctx.lineTo(bx, by);
    ctx.stroke();
  }
}
