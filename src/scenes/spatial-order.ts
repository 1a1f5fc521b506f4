/**
 * A spatial order of discs: in strips two mean diameters wide along the longer side of their bounding box, strip by
 * strip, each strip walked in alternate directions (a serpentine), so that discs near in space are near in id (and
 * in the engine's arrays). A scene saved in this order (`npm run sim -- SCENE --save-scene FILE --spatial-order`)
 * runs faster in large beds: a contact's two discs sit close in memory. Measured on the benchmark's 10,000-disc
 * bed, one process, CPU time, 40 alternating pairs: +8 to 10 % (median of pairs 1.08-1.10; a Hilbert curve over
 * cells of one diameter gave +5 %). LAMMPS sorts its atoms itself (atom_modify sort). The ids are renumbered; the
 * physics is the same up to the order of floating-point sums. The scene build numbers every `random` or `grading`
 * group of 4,096 discs or more in this order (src/scenes/build.ts, docs/model-decisions.md "Numbering of large
 * generated groups"), which the NumPy reference repeats to the bit: the sum of radii left to right, the comparisons
 * below exactly as written.
 */

/** The discs' ids in spatial order (a permutation of 0..N-1). */
export function spatialOrder(x: ArrayLike<number>, y: ArrayLike<number>, radius: ArrayLike<number>): Int32Array {
  const n = x.length;
  if (n < 2) return Int32Array.from({ length: n }, (_, i) => i);
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity, rsum = 0;
  for (let i = 0; i < n; i++) {
    x0 = Math.min(x0, x[i]); x1 = Math.max(x1, x[i]);
    y0 = Math.min(y0, y[i]); y1 = Math.max(y1, y[i]);
    rsum += radius[i];
  }
  const width = Math.max((4 * rsum) / n, 1e-300);
  // strips parallel to the longer side, stacked across the shorter one
  const along = x1 - x0 >= y1 - y0 ? x : y, across = along === x ? y : x;
  const low = along === x ? y0 : x0;
  const strip = new Float64Array(n);
  for (let i = 0; i < n; i++) strip[i] = Math.floor((across[i] - low) / width);
  const ids = Array.from({ length: n }, (_, i) => i);
  ids.sort((a, b) => strip[a] - strip[b] || (strip[a] % 2 === 0 ? along[a] - along[b] : along[b] - along[a]) || a - b);
  return Int32Array.from(ids);
}
