"""Particle assemblies: random placement, graded assemblies and regular packings (docs/model-decisions.md).

Random placement ("SSI" of seed 2.1): for each disc, r = rmin + (rmax - rmin) u1, then up to maxAttempts
candidate centres x = (xmin + r) + ((xmax - xmin) - 2r) u, y likewise (x drawn before y), the first one that
overlaps no disc placed before it (touching allowed) is kept. u are successive mulberry32 draws from `seed`.

Graded assemblies ("Graded assemblies"): radii drawn bin by bin from a sieve curve until each bin's area is within
half a disc of its target, sorted largest first, then placed like random placement (the generator going on), at the
placement radii r' = c r when a target porosity is given (the run then grows them back to r, see step.grown_scene).
"""
from __future__ import annotations

import math

import numpy as np

from .rng import mulberry32_next


class PlacementError(ValueError):
    """A disc found no place; the scene loader turns it into a SceneError naming the group."""


MAX_PLACEMENT_ATTEMPTS = 100_000_000  # for the whole scene: a hostile file is refused, not left to hang


def _place_one(xs: np.ndarray, ys: np.ndarray, rs: np.ndarray, known: int, r: float, state: int, box: list[float],
               max_attempts: int, attempts: int, k: int, count: int) -> tuple[float, float, int, int]:
    """One disc of radius r by random sequential placement: up to max_attempts draws x = (xmin + r) +
    ((xmax - xmin) - 2r) u, then y likewise, the first free of the `known` discs kept. Returns (x, y, generator
    state, the scene's attempts); raises PlacementError when it finds no place or the scene's budget runs out."""
    xmin, ymin, xmax, ymax = box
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
            return x, y, state, attempts
    raise PlacementError(f"disc {k} of {count} (radius {r:.6g} m) found no place in {max_attempts} attempts")


def random_placement(placed_x: np.ndarray, placed_y: np.ndarray, placed_r: np.ndarray, count: int, seed: int,
                     box: list[float], rmin: float, rmax: float, max_attempts: int, attempts_before: int = 0):
    """Place `count` discs in box [xmin, ymin, xmax, ymax] avoiding the `placed` discs and each other.

    Returns lists (x, y, r) of the new discs, m, and the scene's attempts so far (`attempts_before` plus this
    group's). Raises PlacementError when a disc finds no place, or when the scene's attempts pass
    MAX_PLACEMENT_ATTEMPTS.
    """
    attempts = attempts_before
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
        x, y, state, attempts = _place_one(xs, ys, rs, known, r, state, box, max_attempts, attempts, k, count)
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


# ---------------------------------------------------------------- graded assemblies (docs "Graded assemblies")

def grading_bin_caps(curve: list[list[float]], solid_area: float) -> list[tuple[float, float, float, float]]:
    """Per bin k = 2..K of the sieve curve: (a, b, T_k, cap_k) with [a, b] = [d_{k-1}, d_k], T_k = f_k S,
    f_k = (P_k - P_{k-1})/100, and cap_k = floor(T_k / (pi a^2/4) + 1/2) discs (0 for a bin with f_k = 0; may be
    inf or huge for an absurd scene: the caller checks the scene's particle cap against the sum first)."""
    out = []
    for k in range(1, len(curve)):
        a, b = curve[k - 1][0], curve[k][0]
        fraction = (curve[k][1] - curve[k - 1][1]) / 100.0
        target = fraction * solid_area
        cap = 0.0 if fraction == 0 else math.floor(target / (math.pi * a * a / 4.0) + 0.5)
        out.append((a, b, target, cap))
    return out


def grading_radii(curve: list[list[float]], solid_area: float, seed: int) -> tuple[list[float], int]:
    """The radii of a grading group in drawn order, and the generator state after the draws (placement goes on
    from it). Bin by bin (k ascending), with the bin's area A = 0: draw d = a + (b - a) u, r = d/2, s = pi r^2; if
    A + s/2 > T_k the bin is full (the draw is discarded), else the disc is kept and A += s; a bin stops anyway, before
    drawing, once it holds cap_k discs. The caps must be finite (checked by the loader)."""
    state = seed & 0xFFFFFFFF
    radii: list[float] = []
    for a, b, target, cap in grading_bin_caps(curve, solid_area):
        area = 0.0
        kept = 0
        while kept < cap:
            state, u = mulberry32_next(state)
            d = a + (b - a) * u
            r = d / 2.0
            s = math.pi * r * r
            if area + s / 2.0 > target:
                break
            area += s
            kept += 1
            radii.append(r)
    return radii, state


def grading_placement(placed_x: np.ndarray, placed_y: np.ndarray, placed_r: np.ndarray, radii: list[float],
                      state: int, box: list[float], max_attempts: int, attempts_before: int = 0):
    """Place discs of the given radii (id order) as random placement does, the generator going on from `state`:
    up to max_attempts draws x = (xmin + r) + ((xmax - xmin) - 2 r) u, then y likewise, the first (x, y) free of
    every disc placed before (earlier groups at their radius at t = 0, this group's earlier discs) kept.
    Returns (xs, ys, attempts of the scene so far); raises PlacementError."""
    attempts = attempts_before
    known = placed_x.size
    total = known + len(radii)
    xs, ys, rs = np.empty(total), np.empty(total), np.empty(total)
    xs[:known], ys[:known], rs[:known] = placed_x, placed_y, placed_r
    for k, r in enumerate(radii):
        x, y, state, attempts = _place_one(xs, ys, rs, known, r, state, box, max_attempts, attempts, k, len(radii))
        xs[known], ys[known], rs[known] = x, y, r
        known += 1
    start = placed_x.size
    return xs[start:].tolist(), ys[start:].tolist(), attempts


def graded_assembly(group: dict, placed_x: np.ndarray, placed_y: np.ndarray, placed_r: np.ndarray,
                    attempts_before: int = 0) -> dict:
    """A grading group (validated): its radii (sorted, largest first, a stable sort), placement radii
    r' = c r with c = sqrt((1 - n_p) A_box / sum(pi r^2)) when a target porosity is given (else r' = r), centres,
    the scene's attempts so far, and its report (docs "Graded assemblies", "Report"). Raises PlacementError."""
    xmin, ymin, xmax, ymax = group["box"]
    box_area = (xmax - xmin) * (ymax - ymin)
    target = group.get("porosity")
    porosity = target if target is not None else group["placementPorosity"]
    solid = (1.0 - porosity) * box_area
    drawn, state = grading_radii(group["curve"], solid, group["seed"])
    order = sorted(range(len(drawn)), key=lambda k: -drawn[k])  # Python's sort is stable
    radii = [drawn[k] for k in order]
    area = 0.0
    for r in radii:
        area += math.pi * r * r
    if target is not None and radii:
        scale = math.sqrt((1.0 - group["placementPorosity"]) * box_area / area)
        placement = [scale * r for r in radii]
    else:
        placement = list(radii)
    xs, ys, attempts = grading_placement(placed_x, placed_y, placed_r, placement, state, group["box"],
                                         group["maxAttempts"], attempts_before)
    squares = 0.0
    for r in radii:
        squares += r * r
    grading = []
    for d_k, p_k in group["curve"]:
        passing = 0.0
        for r in radii:
            if 2.0 * r <= d_k:
                passing += r * r
        grading.append([d_k, p_k, 100.0 * passing / squares if squares > 0 else None])
    report = {"count": len(radii), "targetPorosity": target, "porosity": 1.0 - area / box_area, "grading": grading}
    return {"radius": radii, "placement": placement, "x": xs, "y": ys, "attempts": attempts, "report": report}


# ---------------------------------------------------------------- spatial numbering (docs "Numbering of large
# generated groups (spatial order)")

SPATIAL_ORDER_MIN_COUNT = 4096  # a random or grading group of this many discs or more is renumbered


def spatial_order(xs: list[float], ys: list[float], radii: list[float]) -> list[int]:
    """The serpentine strip order of a group's discs k = 0..n-1 (placed order), centres (xs, ys) at t = 0 and true
    radii: returns `order`, the placed index k of the disc that takes position m (id first + m).

    w = 4 (r_0 + ... + r_{n-1}) / n (summed left to right, Python floats), floored at 1e-300; the bounding box of
    the centres; strips along x when x_hi - x_lo >= y_hi - y_lo (along = x, across = y, low = y_lo), else along y
    (across = x, low = x_lo); s_k = floor((across_k - low) / w); sorted by (s_k ascending, along_k ascending in an
    even strip and descending in an odd one, k ascending)."""
    n = len(radii)
    if n == 0:
        return []
    total = 0.0
    for r in radii:  # left to right, not numpy's pairwise sum
        total += float(r)
    w = max(4.0 * total / n, 1e-300)
    xs = [float(x) for x in xs]
    ys = [float(y) for y in ys]
    x_lo, x_hi, y_lo, y_hi = min(xs), max(xs), min(ys), max(ys)
    if x_hi - x_lo >= y_hi - y_lo:
        along, across, low = xs, ys, y_lo
    else:
        along, across, low = ys, xs, x_lo

    def key(k: int):
        q = (across[k] - low) / w
        # q >= 0 and finite for any real scene. An overflow to inf (random radii under ~1e-200 in a box ~1e100 wide)
        # is a reading of ours, the doc being silent: an inf strip (floor(inf) = inf, after every finite one), not
        # even (inf mod 2 is NaN), so walked descending.
        strip = math.floor(q) if math.isfinite(q) else q
        even = strip % 2 == 0
        return (strip, along[k] if even else -along[k], k)

    return sorted(range(n), key=key)
