"""Periodic boundaries (`periodic`; docs/model-decisions.md "Periodic boundaries").

A scene periodic in x (and/or y) with period [x0, x1), L = x1 - x0:
  wrapping (stage 0 of every step, before the candidates, after removals and growth; driven discs too), once per
  step: x >= x1 takes x - L and n_x += 1; x < x0 takes x + L and n_x -= 1                      -> wrap, wrap_state
  minimum image of a separation (every pair's x_j - x_i: contacts, bonds and their making, the relax phase, the
  initial overlaps, the critical time step's contacts, the measurement circles' arms):
  dx -= L if dx > L/2, then dx += L if dx < -L/2                                                -> minimum_image
  gravitational energy from the unwrapped position x + n_x L                                    -> unwrapped
Disc-wall contacts and the measurement circles' inside tests use the plain (wrapped) positions; a contact point
x_c = x_i + (R_i - delta/2) n may lie outside the period.

With `periodic` absent (None) or a direction not periodic, every function here returns its input unchanged, so the
non-periodic code paths compute exactly what they did before.

The cell grid (`periodic_candidate_pairs`) is the reference's one cell grid (contacts.py calls it, periodic or
not): cells of width >= the reach, wrapped in the periodic directions; a direction with fewer than three such cells in the period is not cut at
all (one cell across), so no pair of cells is ever visited twice.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .state import Periodic, Scene, State

MAX_CELLS_PER_AXIS = 2 ** 30  # cell indices stay small integers (keys cy * columns + cx fit in int64)


def minimum_image(d: np.ndarray, length: float | None) -> np.ndarray:
    """One component of a separation in a direction of period `length` (None: not periodic, returned as is):
    d -= L if d > L/2, then d += L if d < -L/2."""
    if length is None:
        return d
    half = length / 2.0
    d = np.where(d > half, d - length, d)
    return np.where(d < -half, d + length, d)


def separation(periodic: Periodic | None, dx: np.ndarray, dy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The minimum image (dx, dy) of separations already computed as plain differences x_j - x_i."""
    if periodic is None:
        return dx, dy
    return minimum_image(dx, periodic.length(0)), minimum_image(dy, periodic.length(1))


def separation_rows(periodic: Periodic | None, difference: np.ndarray) -> np.ndarray:
    """The minimum image of an (K, 2) array of plain differences (e.g. arms x_c - x_k)."""
    if periodic is None or not periodic.any:
        return difference
    dx, dy = separation(periodic, difference[:, 0], difference[:, 1])
    return np.stack([dx, dy], axis=1).reshape(difference.shape)


def wrap(periodic: Periodic | None, position: np.ndarray, images: np.ndarray | None
         ) -> tuple[np.ndarray, np.ndarray | None]:
    """Stage 0: every disc with x >= x1 takes x - L (n_x += 1), with x < x0 takes x + L (n_x -= 1); y likewise.
    Once per step (no loop: the travel guard keeps a step below half a radius)."""
    if periodic is None or images is None:
        return position, images
    position = position.copy()
    images = images.copy()
    for axis in (0, 1):
        bounds = periodic.bounds(axis)
        if bounds is None:
            continue
        lo, hi = bounds
        length = hi - lo
        x = position[:, axis]
        over = x >= hi
        under = x < lo
        position[:, axis] = np.where(over, x - length, np.where(under, x + length, x))
        images[:, axis] = images[:, axis] + over.astype(np.int64) - under.astype(np.int64)
    return position, images


def wrap_state(scene: Scene, state: State) -> State:
    """Stage 0 of a periodic scene: the state with its positions wrapped and its image counters updated (`wrap`);
    the state itself without `periodic`."""
    if scene.periodic is None:
        return state
    position, images = wrap(scene.periodic, state.position, state.images)
    return replace(state, position=position, images=images)


def unwrapped(periodic: Periodic | None, position: np.ndarray, images: np.ndarray | None) -> np.ndarray:
    """x + n_x L (and y + n_y L) in the periodic directions; the plain position elsewhere."""
    if periodic is None or images is None:
        return position
    out = position.copy()
    for axis in (0, 1):
        length = periodic.length(axis)
        if length is not None:
            out[:, axis] = position[:, axis] + images[:, axis] * length
    return out


def _axis_cells(periodic: Periodic | None, axis: int, coordinate: np.ndarray, reach: float
                ) -> tuple[np.ndarray, int, bool]:
    """(cell index per point, cell count, wraps) along one axis for cells at least `reach` wide."""
    bounds = periodic.bounds(axis) if periodic is not None else None
    if bounds is not None:
        lo, hi = bounds
        length = hi - lo
        # a margin (1e-6 relative) so that the rounding of x / w cannot push a pair within reach two cells apart
        count = min(int(np.floor(length / (reach * (1.0 + 1e-6)))), MAX_CELLS_PER_AXIS)
        if count < 3:  # too few cells to tell the neighbours on either side apart: one cell across the period
            return np.zeros(coordinate.shape[0], np.int64), 1, True
        width = length / count
        return np.mod(np.floor((coordinate - lo) / width).astype(np.int64), count), count, True
    origin = float(coordinate.min())
    span = float(coordinate.max()) - origin
    size = max(reach, span / MAX_CELLS_PER_AXIS) * (1.0 + 1e-6)
    cell = np.floor((coordinate - origin) / size).astype(np.int64)
    return cell, int(cell.max()) + 1, False


def periodic_candidate_pairs(position: np.ndarray, reach: float, periodic: Periodic | None,
                             ids: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Pairs (i, j), i < j, sorted by (i, j), of the points `ids` (all when None) that lie in the same or adjacent
    cells of a grid of cells at least `reach` wide, wrapped in the periodic directions: every pair whose
    minimum-image separation is within `reach` is among them, and each pair appears once."""
    ids = np.arange(position.shape[0], dtype=np.int64) if ids is None else np.asarray(ids, dtype=np.int64)
    if ids.size < 2:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    pos = position[ids]
    cx, nx, wrap_x = _axis_cells(periodic, 0, pos[:, 0], reach)
    cy, ny, wrap_y = _axis_cells(periodic, 1, pos[:, 1], reach)
    key = cy * nx + cx
    order = np.argsort(key, kind="stable")
    sorted_key = key[order]
    offsets_x = (-1, 0, 1) if nx > 1 else (0,)
    offsets_y = (-1, 0, 1) if ny > 1 else (0,)
    # own cell, then half of the distinct neighbours (oy > 0, or oy = 0 and ox > 0): each pair of cells once
    offsets = [(ox, oy) for oy in offsets_y for ox in offsets_x if oy > 0 or (oy == 0 and ox > 0)]
    first, second = [], []
    count = ids.size
    for ox, oy in [(0, 0)] + offsets:
        tx, ty = cx + ox, cy + oy
        valid = np.ones(count, dtype=bool)
        if wrap_x:
            tx = np.mod(tx, nx)
        else:
            valid &= (tx >= 0) & (tx < nx)
        if wrap_y:
            ty = np.mod(ty, ny)
        else:
            valid &= (ty >= 0) & (ty < ny)
        target = ty * nx + tx
        low = np.searchsorted(sorted_key, target, side="left")
        high = np.searchsorted(sorted_key, target, side="right")
        counts = np.where(valid, high - low, 0)
        total = int(counts.sum())
        if total == 0:
            continue
        owner = np.repeat(np.arange(count), counts)
        run_start = np.repeat(np.cumsum(counts) - counts, counts)
        other = order[np.repeat(low, counts) + (np.arange(total) - run_start)]
        if ox == 0 and oy == 0:
            keep = owner < other
            owner, other = owner[keep], other[keep]
        a, b = ids[owner], ids[other]
        first.append(np.minimum(a, b))
        second.append(np.maximum(a, b))
    if not first:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    i = np.concatenate(first)
    j = np.concatenate(second)
    sort = np.lexsort((j, i))
    return i[sort], j[sort]
