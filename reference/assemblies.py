"""Particle assemblies: random sequential placement and regular packings (docs/model-decisions.md).

Random placement ("SSI" of seed 2.1): for each disc, r = rmin + (rmax - rmin) u1, then up to maxAttempts
candidate centres x = (xmin + r) + ((xmax - xmin) - 2r) u, y likewise (x drawn before y), the first one that
overlaps no disc placed before it (touching allowed) is kept. u are successive mulberry32 draws from `seed`.
"""
from __future__ import annotations

import math

import numpy as np

from .rng import mulberry32_next


class PlacementError(ValueError):
    """A disc found no place; the scene loader turns it into a SceneError naming the group."""


MAX_PLACEMENT_ATTEMPTS = 100_000_000  # for the whole scene: a hostile file is refused, not left to hang


def random_placement(placed_x: np.ndarray, placed_y: np.ndarray, placed_r: np.ndarray, count: int, seed: int,
                     box: list[float], rmin: float, rmax: float, max_attempts: int, attempts_before: int = 0):
    """Place `count` discs in box [xmin, ymin, xmax, ymax] avoiding the `placed` discs and each other.

    Returns lists (x, y, r) of the new discs, m, and the scene's attempts so far (`attempts_before` plus this
    group's). Raises PlacementError when a disc finds no place, or when the scene's attempts pass
    MAX_PLACEMENT_ATTEMPTS.
    """
    attempts = attempts_before
    xmin, ymin, xmax, ymax = box
    total = placed_x.size + count
    xs = np.empty(total)
    ys = np.empty(total)
    rs = np.empty(total)
    known = placed_x.size
    xs[:known], ys[:known], rs[:known] = placed_x, placed_y, placed_r
    state = seed & 0xFFFFFFFF
    for k in range(count):
        state, u = mulberry32_next(state)
        r = rmin + (rmax - rmin) * u
        for _ in range(max_attempts):
            attempts += 1
            if attempts > MAX_PLACEMENT_ATTEMPTS:
                raise PlacementError(f"needs more than {MAX_PLACEMENT_ATTEMPTS} attempts in all (placed {k} of {count})")
            state, ux = mulberry32_next(state)
            state, uy = mulberry32_next(state)
            x = (xmin + r) + ((xmax - xmin) - 2 * r) * ux
            y = (ymin + r) + ((ymax - ymin) - 2 * r) * uy
            dx = x - xs[:known]
            dy = y - ys[:known]
            reach = r + rs[:known]
            if np.all(dx * dx + dy * dy >= reach * reach):
                break
        else:
            raise PlacementError(f"disc {k} of {count} found no place in {max_attempts} attempts")
        xs[known], ys[known], rs[known] = x, y, r
        known += 1
    start = placed_x.size
    return xs[start:].tolist(), ys[start:].tolist(), rs[start:].tolist(), attempts


def hexagonal_packing(origin: list[float], rows: int, columns: int, radius: float):
    """x = x0 + 2 R b + (a odd ? R : 0), y = y0 + sqrt(3) R a; row by row (a), b ascending. Returns (xs, ys)."""
    x0, y0 = origin
    xs, ys = [], []
    for a in range(rows):
        for b in range(columns):
            x = x0 + 2 * radius * b
            if a % 2 == 1:
                x = x + radius
            xs.append(x)
            ys.append(y0 + math.sqrt(3) * radius * a)
    return xs, ys


def square_packing(origin: list[float], rows: int, columns: int, radius: float):
    """x = x0 + 2 R b, y = y0 + 2 R a; row by row (a), b ascending. Returns (xs, ys)."""
    x0, y0 = origin
    xs, ys = [], []
    for a in range(rows):
        for b in range(columns):
            xs.append(x0 + 2 * radius * b)
            ys.append(y0 + 2 * radius * a)
    return xs, ys
