"""Numbering of large generated groups in spatial order (docs/model-decisions.md "Numbering of large generated
groups (spatial order)").

A `random` or `grading` group of 4,096 discs or more is renumbered once the whole scene is placed: over the group's
discs k = 0..n-1 in placed order, w = 4 (r_0 + ... + r_{n-1}) / n (true radii, summed left to right), floored at
1e-300; the bounding box of the centres; strips along x when x_hi - x_lo >= y_hi - y_lo (else along y);
s_k = floor((across_k - low) / w); sorted by (s_k, along_k ascending in an even strip / descending in an odd one, k).
Smaller groups, and groups of other kinds, keep their order.
"""
import math

import numpy as np
import pytest

from ref_helpers import make_scene
from reference.assemblies import graded_assembly, random_placement, spatial_order
from reference.rng import mulberry32_sequence
from reference.run import run_scene
from reference.scene import load_scene, validate_scene
from reference.growth import grown_scene
from reference.trace import trace_document

EMPTY = np.empty(0)
SAND = {"density": 2650, "normalStiffness": 2e6, "shearStiffness": 1e6, "friction": 0.4, "restitution": 0.3}


# ---------------------------------------------------------------- the rule, written from the doc for the tests

def strips_of(xs, ys, radii, box=None):
    """(s_k, along_k) per placed disc, straight from the doc: w from a left-to-right sum, floored at 1e-300; the
    bounding box of the centres (or `box` = (x_lo, x_hi, y_lo, y_hi), to show another box gives another order);
    along x when x_hi - x_lo >= y_hi - y_lo."""
    total = 0.0
    for r in radii:
        total = total + float(r)
    w = max(4.0 * total / len(radii), 1e-300)
    x_lo, x_hi, y_lo, y_hi = box if box is not None else (min(xs), max(xs), min(ys), max(ys))
    if x_hi - x_lo >= y_hi - y_lo:
        along, across, low = list(xs), list(ys), y_lo
    else:
        along, across, low = list(ys), list(xs), x_lo
    return [math.floor((a - low) / w) for a in across], along


def first_violation(order, xs, ys, radii, box=None):
    """The first position m where `order` (order[m] = placed index k of the disc given id first + m) breaks the doc's
    order, or None: strips non-decreasing; within a strip along ascending (even strip) / descending (odd strip);
    equal along values by k ascending."""
    strip, along = strips_of(xs, ys, radii, box)
    for m in range(len(order) - 1):
        a, b = order[m], order[m + 1]
        if strip[a] != strip[b]:
            if strip[a] > strip[b]:
                return m
            continue
        if along[a] == along[b]:
            if not a < b:
                return m
        elif strip[a] % 2 == 0:
            if not along[a] < along[b]:
                return m
        elif not along[a] > along[b]:
            return m
    return None


def recover_order(scene_x, scene_y, placed_x, placed_y):
    """For each id of the group (in order), the placed index of the disc with that centre (centres are distinct)."""
    index = {(float(x), float(y)): k for k, (x, y) in enumerate(zip(placed_x, placed_y))}
    assert len(index) == len(placed_x)
    order = [index[(float(x), float(y))] for x, y in zip(scene_x, scene_y)]
    assert sorted(order) == list(range(len(placed_x)))  # a permutation of the placed discs
    return order


def random_group(count, seed, box, radius, **extra):
    return {"kind": "random", "material": "glass", "count": count, "seed": seed, "box": box, "radius": radius,
            **extra}


# ---------------------------------------------------------------- the order itself, by hand

def test_serpentine_along_x_by_hand():
    # radii 0.25 (6 discs): w = 4 * 1.5 / 6 = 1; the box is 5 wide, 2.9 tall: strips along x, low = y_lo = 0.
    # strip 0 (even, x ascending): k2 (x 2), k0 (x 5); strip 1 (odd, x descending): k3 (x 4), k1 (x 1);
    # strip 2 (y = 2.0 exactly: floor(2 / 1) = 2, even): k4 (x 0), k5 (x 3).
    xs = [5.0, 1.0, 2.0, 4.0, 0.0, 3.0]
    ys = [0.0, 1.5, 0.5, 1.2, 2.0, 2.9]
    assert spatial_order(xs, ys, [0.25] * 6) == [2, 0, 3, 1, 4, 5]


def test_serpentine_along_y_and_ties_by_hand():
    # radii 0.5 (5 discs): w = 4 * 2.5 / 5 = 2; the box is 3 wide, 4 tall: strips along y, across = x, low = x_lo = 0.
    # strip 0 (x < 2; even, y ascending): k4 (y 0), k0 (y 3); strip 1 (odd, y descending): k2 (y 4), then k1 and k3
    # both at y 1: k ascending.
    xs = [0.0, 2.5, 2.5, 3.0, 1.0]
    ys = [3.0, 1.0, 4.0, 1.0, 0.0]
    assert spatial_order(xs, ys, [0.5] * 5) == [4, 0, 2, 1, 3]


def test_square_bounding_box_runs_the_strips_along_x():
    # x_hi - x_lo = y_hi - y_lo = 1: the strips run along x (>=). w = 4 * 0.5 / 4 = 0.5; y = 0 is strip 0, y = 1 is
    # strip 2 (even, ascending): [k0, k2, k3, k1]. Along y it would be [k0, k3, k2, k1].
    xs = [0.0, 1.0, 1.0, 0.0]
    ys = [0.0, 1.0, 0.0, 1.0]
    assert spatial_order(xs, ys, [0.125] * 4) == [0, 2, 3, 1]


def test_strip_width_sums_the_radii_left_to_right():
    # r = [1, 1e-16 x 15]: left to right, 1 + 1e-16 rounds back to 1 every time (1e-16 < half an ulp of 1), so the sum
    # is exactly 1 and w = 4 / 16 = 0.25; the exact sum (and numpy's pairwise np.sum, whose eight partial sums keep
    # the small terms) is larger, giving w > 0.25. Disc 1 sits at y = 0.25 exactly: strip floor(0.25 / 0.25) = 1 with
    # the left-to-right sum (last), strip 0 otherwise (between x = 9 and x = 11).
    radii = [1.0] + [1e-16] * 15
    assert float(np.sum(np.array(radii))) > 1.0 and math.fsum(radii) > 1.0  # the other sums do differ
    xs = [0.0, 10.0] + [float(k) for k in range(2, 16)]
    ys = [0.0, 0.25] + [0.1] * 14
    assert spatial_order(xs, ys, radii) == [0] + list(range(2, 16)) + [1]


def test_strip_width_is_floored_at_1e_300():
    # radii 1e-310 (subnormal): 4 * sum / n is about 4e-310, floored to w = 1e-300. Along x (extent 2e-299 against
    # 1.9e-300); k1 (y 1.5e-300) and k2 (y 1.9e-300) are both in strip 1 (odd): x descending, [k0, k2, k1]. Without
    # the floor they would be in strips 3.75e9 and 4.75e9: [k0, k1, k2].
    xs = [0.0, 1e-299, 2e-299]
    ys = [0.0, 1.5e-300, 1.9e-300]
    assert spatial_order(xs, ys, [1e-310] * 3) == [0, 2, 1]


# ---------------------------------------------------------------- in the scene build

def test_large_random_group_is_renumbered_in_serpentine_order():
    # 5,000 discs: the same discs as placed (docs "Random placement"), in the doc's order.
    box, radius = [0.0, 0.0, 2.0, 1.0], [0.002, 0.004]
    scene = load_scene(make_scene(particles=[random_group(5000, 5, box, radius, vx=0.25, spin=-3.0)]))
    xs, ys, rs, _ = random_placement(EMPTY, EMPTY, EMPTY, 5000, 5, box, *radius, 10_000)
    order = recover_order(scene.position0[:, 0], scene.position0[:, 1], xs, ys)
    assert order != list(range(5000))  # renumbered
    assert scene.radius.tolist() == [rs[k] for k in order]  # each radius moved with its centre
    assert first_violation(order, xs, ys, rs) is None
    assert first_violation(list(range(5000)), xs, ys, rs) is not None  # the placed order is not the spatial one
    strip, _ = strips_of(xs, ys, rs)
    assert len(set(strip)) > 10  # many strips (w = 4 * mean radius, about 0.012 m across 1 m)
    assert scene.velocity0.tolist() == [[0.25, 0.0]] * 5000 and scene.spin0.tolist() == [-3.0] * 5000


def test_threshold_is_4096_discs():
    # Source: "4,096 discs or more". Placement is sequential, so a 4,096-disc group's first 4,095 placed discs are
    # the 4,095-disc group's ones (same seed, box and radii); the 4,095-disc group keeps its placed order.
    box, radius = [0.0, 0.0, 1.5, 1.0], [0.002, 0.004]
    small = load_scene(make_scene(particles=[random_group(4095, 21, box, radius)]))
    big = load_scene(make_scene(particles=[random_group(4096, 21, box, radius)]))
    # the 4,095 group in placed order: its first disc is the generator's first draws (always accepted)
    u1, u2, u3 = mulberry32_sequence(21, 3)
    r = 0.002 + (0.004 - 0.002) * u1
    assert small.radius[0] == r
    assert small.position0[0].tolist() == [r + (1.5 - 2 * r) * u2, r + (1.0 - 2 * r) * u3]
    sx, sy, sr = small.position0[:, 0].tolist(), small.position0[:, 1].tolist(), small.radius.tolist()
    assert first_violation(list(range(4095)), sx, sy, sr) is not None  # it is not in spatial order
    # the 4,096 group: the 4,095 discs plus one, renumbered
    known = set(zip(sx, sy))
    extra = [k for k, p in enumerate(zip(big.position0[:, 0].tolist(), big.position0[:, 1].tolist()))
             if p not in known]
    assert len(extra) == 1
    placed_x = sx + [float(big.position0[extra[0], 0])]
    placed_y = sy + [float(big.position0[extra[0], 1])]
    placed_r = sr + [float(big.radius[extra[0]])]
    order = recover_order(big.position0[:, 0], big.position0[:, 1], placed_x, placed_y)
    assert big.radius.tolist() == [placed_r[k] for k in order]
    assert first_violation(order, placed_x, placed_y, placed_r) is None
    assert order != list(range(4096))


def test_only_the_large_group_is_renumbered_within_its_own_id_range():
    # A 100-disc random group (ids 0..99), a 5,000-disc one (ids 100..5099), a list disc (id 5100). The small group
    # keeps its placed order (the same discs as a scene with it alone); the big one is ordered over its own discs
    # (its own bounding box: the small group lies below it, down to y = -2, and to its left).
    small_group = random_group(100, 3, [0.0, -2.0, 0.5, 1.0], [0.003, 0.005])
    big_box, big_radius = [1.0, 0.0, 3.0, 1.0], [0.002, 0.004]
    tail = {"kind": "list", "material": "glass", "discs": [{"x": 5.0, "y": 5.0, "radius": 0.01, "vx": 1.0}]}
    scene = load_scene(make_scene(particles=[small_group, random_group(5000, 8, big_box, big_radius, vy=0.5), tail]))
    alone = load_scene(make_scene(particles=[small_group]))
    assert scene.position0[:100].tobytes() == alone.position0.tobytes()
    assert scene.radius[:100].tobytes() == alone.radius.tobytes()
    # the big group's placed discs: placed after (and around) the small group's ones
    xs, ys, rs, _ = random_placement(alone.position0[:, 0].copy(), alone.position0[:, 1].copy(), alone.radius.copy(),
                                     5000, 8, big_box, *big_radius, 10_000)
    order = recover_order(scene.position0[100:5100, 0], scene.position0[100:5100, 1], xs, ys)
    assert scene.radius[100:5100].tolist() == [rs[k] for k in order]
    assert first_violation(order, xs, ys, rs) is None
    # with the whole scene's bounding box (y_lo near -2) the strips would fall elsewhere: the box is the group's own
    all_x = alone.position0[:, 0].tolist() + xs
    all_y = alone.position0[:, 1].tolist() + ys
    scene_box = (min(all_x), max(all_x), min(all_y), max(all_y))
    assert first_violation(order, xs, ys, rs, box=scene_box) is not None
    assert scene.velocity0[100:5100].tolist() == [[0.0, 0.5]] * 5000
    assert scene.position0[5100].tolist() == [5.0, 5.0] and scene.velocity0[5100].tolist() == [1.0, 0.0]


def test_large_hexagonal_group_keeps_its_order():
    # Only random and grading groups: a 64 x 64 = 4,096-disc hexagonal packing keeps row by row, b ascending
    # (docs "Regular packings"): x = x0 + 2 R b + (a odd ? R : 0), y = y0 + sqrt(3) R a.
    R = 0.01
    scene = load_scene(make_scene(particles=[{"kind": "hexagonal", "material": "glass", "origin": [0.0, 0.0],
                                              "rows": 64, "columns": 64, "radius": R}]))
    a, b = np.divmod(np.arange(4096), 64)
    expected_x = [2 * R * bb + (R if aa % 2 == 1 else 0.0) for aa, bb in zip(a.tolist(), b.tolist())]
    expected_y = [math.sqrt(3) * R * aa for aa in a.tolist()]
    np.testing.assert_allclose(scene.position0[:, 0], expected_x, rtol=0, atol=1e-15)
    np.testing.assert_allclose(scene.position0[:, 1], expected_y, rtol=0, atol=1e-15)


GRADED = {"kind": "grading", "material": "sand", "seed": 17, "box": [0.0, 0.0, 0.25, 0.2],
          "curve": [[0.002, 0], [0.003, 40], [0.004, 100]], "porosity": 0.3, "placementPorosity": 0.75,
          "expansionSteps": 5, "vx": 0.1}


def test_large_grading_group_carries_its_expansion_radii():
    # A grading group with a target porosity, over 4,096 discs: each disc keeps its pair (r', r) = (c r, r) with
    # c = sqrt((1 - n_p) A_box / sum(pi r^2)) (docs "Placement"), and its centre; the order uses the true radii r;
    # the expansion ends at exactly R = r in the new ids (docs "Expansion"), and the trace header's radius is r.
    raw = make_scene(materials={"sand": dict(SAND)}, particles=[dict(GRADED)], run={"steps": 1})
    scene = load_scene(raw)
    n = scene.particle_count
    assert n >= 4096
    start, final = scene.radius, scene.growth.final
    area = 0.0
    for r in final.tolist():
        area += math.pi * r * r
    c = math.sqrt((1 - 0.75) * (0.25 * 0.2) / area)
    np.testing.assert_allclose(start / final, c, rtol=1e-15, atol=0)  # r' / r = c for every disc
    assert np.any(np.diff(final) > 0)  # no longer largest first: renumbered
    # the same (x, y, r', r) rows as the group's placement (ids sorted largest first, docs "Order")
    made = graded_assembly(validate_scene(raw)["particles"][0], EMPTY, EMPTY, EMPTY)
    order = recover_order(scene.position0[:, 0], scene.position0[:, 1], made["x"], made["y"])
    assert start.tolist() == [made["placement"][k] for k in order]
    assert final.tolist() == [made["radius"][k] for k in order]
    assert first_violation(order, made["x"], made["y"], made["radius"]) is None
    # (the placement radii would give other strips: w is c times smaller)
    assert strips_of(made["x"], made["y"], made["placement"])[0] != strips_of(made["x"], made["y"], made["radius"])[0]
    # the expansion: R = r' at step 0, exactly r from step N_e = 5 on, masses from R (density fixed)
    assert grown_scene(scene, 0).radius.tolist() == start.tolist()
    grown = grown_scene(scene, 5)
    assert grown.radius.tolist() == final.tolist()
    np.testing.assert_allclose(grown.mass, 2650 * np.pi * final ** 2 * 1.0, rtol=1e-14)
    trace = trace_document(scene, run_scene(scene, steps=1))
    assert trace["radius"] == final.tolist()
    assert trace["assemblies"][0]["count"] == n
    assert scene.velocity0.tolist() == [[0.1, 0.0]] * n


def test_grading_group_counts_its_discs_not_its_bound():
    # "A group of 4,096 discs or more": its disc count. This group's bound (the particle cap's check) is over 4,096,
    # but it draws fewer discs: it keeps the grading order, largest first.
    group = dict(GRADED, box=[0.0, 0.0, 0.1, 0.1], curve=[[0.001, 0], [0.004, 100]])
    raw = make_scene(materials={"sand": dict(SAND)}, particles=[group], run={"steps": 1})
    assert validate_scene(raw)["particles"][0]["count"] >= 4096
    scene = load_scene(raw)
    assert scene.particle_count < 4096
    assert np.all(np.diff(scene.growth.final) <= 0)
    made = graded_assembly(validate_scene(raw)["particles"][0], EMPTY, EMPTY, EMPTY)
    assert scene.position0[:, 0].tolist() == made["x"] and scene.position0[:, 1].tolist() == made["y"]


@pytest.mark.parametrize("count", [4095, 4096])
def test_renumbering_is_reproducible(count):
    group = random_group(count, 77, [0.0, 0.0, 1.0, 1.5], [0.002, 0.004])
    a = load_scene(make_scene(particles=[group]))
    b = load_scene(make_scene(particles=[group]))
    assert a.position0.tobytes() == b.position0.tobytes() and a.radius.tobytes() == b.radius.tobytes()
