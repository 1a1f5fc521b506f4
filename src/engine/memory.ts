/**
 * Where the engine's typed arrays live: ordinary ArrayBuffers (one thread), or SharedArrayBuffers that worker
 * threads read and write in place (issue 17: the parallel step, src/engine/team.ts). Every array a thread of the
 * team touches is made through an Allocator, so the change for threads is where an array is allocated, not how
 * it is read: the loops see plain Float64Array, Int32Array and Uint8Array either way.
 */
export interface Allocator {
  readonly shared: boolean;
  f64(length: number): Float64Array;
  i32(length: number): Int32Array;
  u8(length: number): Uint8Array;
}

export const HEAP: Allocator = {
  shared: false,
  f64: (n) => new Float64Array(n),
  i32: (n) => new Int32Array(n),
  u8: (n) => new Uint8Array(n),
};

/** SharedArrayBuffer-backed arrays (a page needs cross-origin isolation for them: `crossOriginIsolated`). */
export const SHARED: Allocator = {
  shared: true,
  f64: (n) => new Float64Array(new SharedArrayBuffer(8 * n)),
  i32: (n) => new Int32Array(new SharedArrayBuffer(4 * n)),
  u8: (n) => new Uint8Array(new SharedArrayBuffer(n)),
};

/** A copy of `values` in an array of the allocator's. */
export function f64From(alloc: Allocator, values: ArrayLike<number>): Float64Array {
  const a = alloc.f64(values.length);
  for (let i = 0; i < values.length; i++) a[i] = values[i];
  return a;
}
export function i32From(alloc: Allocator, values: ArrayLike<number>): Int32Array {
  const a = alloc.i32(values.length);
  for (let i = 0; i < values.length; i++) a[i] = values[i];
  return a;
}
export function u8From(alloc: Allocator, values: ArrayLike<number>): Uint8Array {
  const a = alloc.u8(values.length);
  for (let i = 0; i < values.length; i++) a[i] = values[i];
  return a;
}
