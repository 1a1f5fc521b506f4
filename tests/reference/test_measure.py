"""Measurement circles (docs/model-decisions.md "Measurement circles"; seed 3.6, PFC's measure logic).

Expected values come from closed forms, each test naming its source: plane geometry for the lens areas, lattice
counting for the porosity of regular packings, and statics for the stress (Love's average: for a disc p with
contacts c, sum_c (x_c - x_p) (x) F_c; for a whole body in a circle that encloses it, the sum of its discs' terms is
sum over its internal contacts of (x_cj - x_ci) (x) F = the branch vector times the contact force).
"""
from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from ref_helpers import make_scene
from reference.measure import lens_area
from reference.run import run_scene
from reference.scene import SceneError, load_scene
from reference.trace import trace_document

R = 0.01
PI = math.pi


def measured(raw, steps=1, every=1):
    scene = load_scene(raw)
    result = run_scene(scene, steps=steps, every=every)
    return scene, result, trace_document(scene, result)


# ------------------------------------------------------------------ lens areas

def equal_lens(radius, distance):
    """Two circles of one radius at centre distance D: 2 R^2 acos(D/(2R)) - (D/2) sqrt(4 R^2 - D^2)."""
    return (2 * radius * radius * math.acos(distance / (2 * radius))
            - distance / 2 * math.sqrt(4 * radius * radius - distance * distance))


def lens_by_quadrature(radius, r, distance, samples=400_000):
    """The intersection by integrating, along the axis through both centres, the overlap of the two chords
    (midpoint rule; the chord lengths have square-root ends, so the error is O(h^1.5) ~ 1e-8 relative here)."""
    low, high = max(-r, distance - radius), min(r, distance + radius)
    if high <= low:
        return 0.0
    h = (high - low) / samples
    x = low + h * (np.arange(samples) + 0.5)
    half_circle = np.sqrt(np.maximum(r * r - x * x, 0.0))
    half_disc = np.sqrt(np.maximum(radius * radius - (x - distance) ** 2, 0.0))
    return float(np.sum(2 * np.minimum(half_circle, half_disc)) * h)


def test_lens_area_closed_forms():
    # Source: plane geometry. Apart or tangent from outside: 0; one inside the other (tangent from inside included):
    # the smaller's area; equal radii: 2 R^2 acos(D/2R) - D/2 sqrt(4R^2 - D^2); at D = R = r: (2 pi/3 - sqrt 3/2) R^2.
    assert lens_area(np.array([3.0, 2.0]), np.array([1.0, 1.0]), 1.0).tolist() == [0.0, 0.0]
    area = lens_area(np.array([0.0, 0.5, 1.0, 0.0, 1.5]), np.array([0.5, 0.5, 3.0, 2.0, 2.5]), 1.0)
    np.testing.assert_allclose(area, [PI * 0.25, PI * 0.25, PI, PI, PI], rtol=1e-15)
    distances = np.array([1e-6, 0.3, 1.0, 1.7, 1.999])
    np.testing.assert_allclose(lens_area(distances, np.ones(5), 1.0), [equal_lens(1.0, d) for d in distances],
                               rtol=1e-9)
    assert lens_area(np.array([R]), np.array([R]), R)[0] == pytest.approx((2 * PI / 3 - math.sqrt(3) / 2) * R * R,
                                                                            rel=1e-14)


@pytest.mark.parametrize("radius, r, distance", [(1.0, 2.0, 1.5), (1.0, 2.0, 2.9), (3.0, 1.0, 2.5),
                                                 (0.1, 5.0, 4.95), (2.0, 2.5, 0.7), (1.0, 1e3, 1e3 - 0.2)])
def test_lens_area_against_quadrature(radius, r, distance):
    # Source: the area as the integral of the chord overlap (independent of the formula of the docs).
    expected = lens_by_quadrature(radius, r, distance)
    assert lens_area(np.array([distance]), np.array([radius]), r)[0] == pytest.approx(expected, rel=2e-7)


def test_porosity_of_a_disc_cut_by_the_circle_in_the_trace():
    # Source: docs "Porosity": n = 1 - |disc cap circle| / (pi r^2); a disc whose centre lies on a circle of its own
    # radius covers (2 pi/3 - sqrt 3/2) R^2 of it; the disc is inside (|x_p - c| <= r) with no contact.
    radius = 2.0 ** -7  # binary fractions: |x_p - c| = r exactly
    raw = make_scene(particles=[{"kind": "list", "material": "glass", "discs": [{"x": 0.25, "y": 0.5,
                                                                                   "radius": radius}]}],
                     measure=[{"name": "edge", "centre": [0.25 + radius, 0.5], "radius": radius},
                              {"name": "far", "centre": [1, 1], "radius": 0.1}],
                     run={"steps": 3})
    _, _, trace = measured(raw, steps=3)
    for sample in trace["samples"]:
        edge, far = sample["measurements"]
        assert edge == {"name": "edge", "porosity": pytest.approx(1 - (2 / 3 - math.sqrt(3) / (2 * PI)), rel=1e-14),
                        "coordination": 0.0, "slidingFraction": None, "stress": [0.0, 0.0, 0.0, 0.0]}
        assert far == {"name": "far", "porosity": 1.0, "coordination": None, "slidingFraction": None,
                       "stress": [0.0, 0.0, 0.0, 0.0]}


# ------------------------------------------------------------------ porosity of regular packings

def lattice_bounds(r, radius, fraction, circumradius):
    """Bounds on the solid fraction 1 - n of a lattice packing (solid fraction phi, each disc inscribed in its own
    cell of circumradius h) in a circle of radius r centred anywhere inside it (the packing reaching r + R + h
    beyond the centre in every direction): the discs with centres within r - R lie inside the circle, and their
    cells cover the disc of radius r - R - h; the discs that meet the circle have centres within r + R, and their
    (disjoint) cells lie within r + R + h. So
        phi (1 - (R + h)/r)^2 <= 1 - n <= phi (1 + (R + h)/r)^2."""
    margin = (radius + circumradius) / r
    return fraction * (1 - margin) ** 2, fraction * (1 + margin) ** 2


@pytest.mark.parametrize("kind", ["square", "hexagonal"])
def test_porosity_of_a_regular_packing_in_a_large_circle(kind):
    # Source: lattice counting (see lattice_bounds): square packing phi = pi/4, hexagonal phi = pi/(2 sqrt 3); and
    # the direct bracket pi R^2 (discs fully inside) <= solid area <= pi R^2 (discs that meet the circle), counted
    # from the lattice coordinates.
    radius = 0.001
    r = 150 * radius
    if kind == "square":
        m = 154
        origin, rows, columns = [-2 * radius * m, -2 * radius * m], 2 * m + 1, 2 * m + 1
        fraction, circumradius = PI / 4, math.sqrt(2) * radius
    else:
        m, mc = 90, 155  # row 90 (even: no offset) holds the lattice point (0, 0) at column 155
        origin, rows, columns = [-2 * radius * mc, -math.sqrt(3) * radius * m], 2 * m + 1, 2 * mc + 1
        fraction, circumradius = PI / (2 * math.sqrt(3)), 2 * radius / math.sqrt(3)
    centre = [0.3 * radius, -0.2 * radius]  # anywhere: not on a symmetry point
    raw = make_scene(particles=[{"kind": kind, "material": "glass", "origin": origin, "rows": rows,
                                 "columns": columns, "radius": radius}],
                     measure=[{"name": "big", "centre": centre, "radius": r}])
    scene, result, _ = measured(raw)
    # the packing reaches beyond r + R + h from the centre on every side
    position = scene.position0
    reach = r + radius + circumradius
    assert position[:, 0].min() < centre[0] - reach and position[:, 0].max() > centre[0] + reach
    assert position[:, 1].min() < centre[1] - reach and position[:, 1].max() > centre[1] + reach
    porosity = result.samples[0].measurements[0]["porosity"]
    low, high = lattice_bounds(r, radius, fraction, circumradius)
    assert low <= 1 - porosity <= high, (1 - porosity, low, high)
    distance = np.hypot(position[:, 0] - centre[0], position[:, 1] - centre[1])
    full, meeting = np.count_nonzero(distance <= r - radius), np.count_nonzero(distance < r + radius)
    solid = (1 - porosity) * PI * r * r
    assert full * PI * radius ** 2 * (1 - 1e-12) <= solid <= meeting * PI * radius ** 2 * (1 + 1e-12)
    # (the bound is rigorous and loose: the actual error is far smaller)
    assert abs((1 - porosity) - fraction) < 0.05 * (high - low)


# ------------------------------------------------------------------ coordination

def compressed_lattice(kind, count=7, squeeze=1e-6):
    """A count x count lattice of discs of radius R at spacing 2R (1 - squeeze): every neighbour pair overlaps."""
    spacing = 2 * R * (1 - squeeze)
    discs = []
    for a in range(count):
        for b in range(count):
            if kind == "square":
                x, y = spacing * b, spacing * a
            else:
                x, y = spacing * b + (spacing / 2 if a % 2 else 0.0), spacing * math.sqrt(3) / 2 * a
            discs.append({"x": x, "y": y, "radius": R})
    centre = [spacing * (count // 2), spacing * (count // 2) * (1 if kind == "square" else math.sqrt(3) / 2)]
    return discs, centre


@pytest.mark.parametrize("kind, expected", [("square", 4.0), ("hexagonal", 6.0)])
def test_coordination_of_a_compressed_regular_packing(kind, expected):
    # Source: lattice geometry: in a square (hexagonal) packing squeezed so that neighbours overlap, every disc away
    # from the edge has 4 (6) contacts; the circle holds only such discs. Docs "Coordination": contact bonds count
    # (their pairs are not contacts), parallel bonds add nothing (their pairs' contacts count).
    discs, centre = compressed_lattice(kind)
    circle = [{"name": "core", "centre": centre, "radius": 2.5 * R}]
    base = make_scene(particles=[{"kind": "list", "material": "glass", "discs": discs}], measure=circle,
                      guards={"initialOverlap": "allow"})
    _, result, trace = measured(base)
    core = trace["samples"][0]["measurements"][0]
    assert core["coordination"] == expected
    assert core["slidingFraction"] == 0.0  # tangential "none": nothing slides
    bonded = dict(base, bonds=[{"kind": "contact", "gap": 0, "normalStrength": 1e9, "shearStrength": 1e9}])
    _, result, trace = measured(bonded)
    assert trace["samples"][0]["contacts"] == 0 and trace["samples"][0]["bonds"] > 0
    assert trace["samples"][0]["measurements"][0]["coordination"] == expected
    assert trace["samples"][0]["measurements"][0]["slidingFraction"] is None  # bonds excluded: no contact inside
    parallel = dict(base, bonds=[{"kind": "parallel", "gap": 0, "normalStiffness": 1e9, "shearStiffness": 1e9,
                                  "tensileStrength": 1e9, "shearStrength": 1e9}])
    _, result, trace = measured(parallel)
    assert trace["samples"][0]["contacts"] == trace["samples"][0]["bonds"] > 0
    assert trace["samples"][0]["measurements"][0]["coordination"] == expected


# ------------------------------------------------------------------ stress

def test_stress_of_a_frictionless_square_packing_pressed_by_walls():
    # Source: statics of the square lattice. Columns x rows = 6 x 4 discs (spacing 2R) in a box whose walls overlap
    # the outer discs by e_x (left, right) and e_y (bottom, top); frictionless, no gravity, damped to rest. Each row
    # is a chain of n_x + 1 equal springs (disc-disc and disc-wall K_n = k/2 alike), so at rest each contact carries
    # F_x = K_n delta_x, delta_x = 2 e_x/(n_x + 1), the spacing is a_x = 2R - delta_x, and a wall carries n_y F_x.
    # Love's sum of a disc is -a_x F_x (xx) and -a_y F_y (yy), so the circle measures
    #   s_xx = (1 - n) a_x F_x / (pi R^2 T) = sigma_x (1 - n) / phi,  sigma_x = F_wall / (n_y a_y T)
    # (the wall's stress over the lattice's period), phi = pi R^2/(a_x a_y) the lattice's solid fraction: pi/4 at
    # a = 2R, so s = sigma (1 - n)/(pi/4) to within (2R)^2/(a_x a_y) - 1.
    nx, ny, ex, ey, thickness = 6, 4, 1e-5, 2e-5, 0.5
    kn = 5e5  # glass (1e6) in series with glass
    width, height = 2 * R * nx, 2 * R * ny
    raw = make_scene(
        thickness=thickness,
        materials={"glass": {"density": 2500, "normalStiffness": 1e6, "shearStiffness": 5e5, "friction": 0,
                             "restitution": 1}},
        contactModel={"tangential": "none", "localDamping": 0.7},
        particles=[{"kind": "square", "material": "glass", "origin": [R, R], "rows": ny, "columns": nx,
                    "radius": R}],
        walls=[{"from": [ex, -R], "to": [ex, height + R], "material": "glass"},
               {"from": [width - ex, -R], "to": [width - ex, height + R], "material": "glass"},
               {"from": [-R, ey], "to": [width + R, ey], "material": "glass"},
               {"from": [-R, height - ey], "to": [width + R, height - ey], "material": "glass"}],
        measure=[{"name": "middle", "centre": [width / 2, height / 2], "radius": 1.9 * R},
                 {"name": "all", "centre": [width / 2, height / 2], "radius": 10 * R}],
        timeStep={"mode": "auto", "fraction": 0.8},
        run={"untilEquilibrium": True, "ratio": 1e-11, "maxSteps": 20000})
    scene = load_scene(raw)
    result = run_scene(scene, every=100000)
    assert result.stopped_by == "equilibrium"
    last = result.last
    dx, dy = 2 * ex / (nx + 1), 2 * ey / (ny + 1)
    ax, ay = 2 * R - dx, 2 * R - dy
    fx, fy = kn * dx, kn * dy
    np.testing.assert_allclose(np.abs(last.wall_force[:, 0][:2]), [ny * fx] * 2, rtol=1e-7)
    np.testing.assert_allclose(np.abs(last.wall_force[:, 1][2:]), [nx * fy] * 2, rtol=1e-7)
    sigma_x = abs(last.wall_force[1, 0]) / (ny * ay * thickness)
    sigma_y = abs(last.wall_force[3, 1]) / (nx * ax * thickness)
    phi = PI * R * R / (ax * ay)
    for m in last.measurements:
        n = m["porosity"]
        s_xx, s_xy, s_yx, s_yy = m["stress"]
        assert s_xx > 0 and s_yy > 0  # compression positive
        assert s_xx == pytest.approx((1 - n) * ax * fx / (PI * R * R * thickness), rel=1e-7)
        assert s_xx == pytest.approx(sigma_x * (1 - n) / phi, rel=1e-7)
        assert s_yy == pytest.approx(sigma_y * (1 - n) / phi, rel=1e-7)
        lattice_error = (2 * R) ** 2 / (ax * ay) - 1
        assert abs(s_xx / (sigma_x * (1 - n) / (PI / 4)) - 1) <= lattice_error + 1e-7
        assert abs(s_xy) < 1e-9 * s_xx and abs(s_yx) < 1e-9 * s_xx
    assert last.measurements[0]["coordination"] == 4.0
    # the large circle holds every disc (the corner discs touch two walls, the edge discs one: still 4 each)
    assert last.measurements[1]["coordination"] == 4.0
    assert last.measurements[1]["porosity"] == pytest.approx(1 - nx * ny * PI * R * R / (PI * 100 * R * R), rel=1e-12)


@pytest.mark.parametrize("mass_model", ["disc", "sphere"])
def test_stress_of_a_pair_is_branch_vector_times_force_over_the_area(mass_model):
    # Source: Love's average for a circle that encloses both discs of a pair: n = 1 - 2 pi R^2/(pi r^2), and the
    # two discs' sums add to the branch vector times the force on j, d F_n (x x), so
    #   s_xx = -(1 - n)/(2 pi R^2 T) * (-(d F_n)) ... = d F_n/(pi r^2 T)   (F_n the normal force on j, along +x):
    # positive for a compressed contact (F_n > 0), negative for a contact bond in tension. T the scene's thickness
    # whatever the mass model (docs "Stress").
    thickness, r = 0.25, 5 * R
    kn = 5e5
    for bonds, v in (([], -0.2), ([{"kind": "contact", "gap": 0, "normalStrength": 1e9, "shearStrength": 1e9}], 0.2)):
        raw = make_scene(massModel=mass_model, thickness=thickness,
                         particles=[{"kind": "list", "material": "glass", "discs": [
                             {"x": -R, "y": 0, "radius": R, "vx": -v}, {"x": R, "y": 0, "radius": R, "vx": v}]}],
                         bonds=bonds, measure=[{"name": "pair", "centre": [0, 0], "radius": r}],
                         timeStep={"mode": "fixed", "dt": 1e-6})
        _, result, _ = measured(raw, steps=40)
        for sample in result.samples[1:]:
            d = float(np.hypot(*(sample.position[1] - sample.position[0])))
            force = kn * (2 * R - d)  # F_n on j (undamped linear law; a bond may pull)
            m = sample.measurements[0]
            assert m["porosity"] == pytest.approx(1 - 2 * R * R / (r * r), rel=1e-14)
            s_xx, s_xy, s_yx, s_yy = m["stress"]
            assert s_xx == pytest.approx(d * force / (PI * r * r * thickness), rel=1e-10)
            assert (s_xx > 0) == (v < 0)  # closing: compression (positive); a bond pulled apart: tension
            assert s_xy == s_yx == s_yy == 0.0


def test_sliding_fraction_counts_the_contacts_whose_point_is_inside():
    # Source: docs "Sliding fraction": of the contacts with x_c inside, the fraction capped by Coulomb. A disc
    # pushed along a floor with mu = 0.1 slides (|F_s| = mu K_n delta); one resting there sticks; a circle that holds
    # a disc's centre but not its contact point sees no contact (null), though the disc is inside (coordination 1).
    g = 9.81
    mass = 2500 * PI * R * R
    y = R - mass * g / 5e5  # resting overlap
    raw = make_scene(gravity=[0, -g],
                     materials={"glass": {"density": 2500, "normalStiffness": 1e6, "shearStiffness": 5e5,
                                          "friction": 0.1, "restitution": 1}},
                     contactModel={"tangential": "coulomb"},
                     particles=[{"kind": "list", "material": "glass", "discs": [
                         {"x": 0, "y": y, "radius": R, "vx": 1.0}, {"x": 0.5, "y": y, "radius": R}]}],
                     walls=[{"from": [-1, 0], "to": [1, 0], "material": "glass"}],
                     measure=[{"name": "sliding", "centre": [0, 0], "radius": 0.2},
                              {"name": "resting", "centre": [0.5, 0], "radius": 0.2},
                              {"name": "centre-only", "centre": [0.5, y + 0.5 * R], "radius": 0.8 * R},
                              {"name": "both", "centre": [0.25, 0], "radius": 0.4}],
                     timeStep={"mode": "fixed", "dt": 1e-5})
    _, result, _ = measured(raw, steps=20)
    for sample in result.samples[1:]:
        sliding, resting, centre_only, both = sample.measurements
        assert sliding["slidingFraction"] == 1.0 and resting["slidingFraction"] == 0.0
        assert centre_only["slidingFraction"] is None and centre_only["coordination"] == 1.0
        assert both["slidingFraction"] == 0.5 and both["coordination"] == 1.0


def test_driven_discs_count_and_removed_discs_do_not():
    # Source: docs "Measurement circles": removed discs are never counted; fixed and prescribed discs are. A free
    # disc leaves the domain (guards.outside "remove") and then sits in a circle that no longer counts it; a fixed
    # disc covers a smaller circle at its centre (n = 0) and its contact with a free disc counts.
    raw = make_scene(particles=[{"kind": "list", "material": "glass", "discs": [
                         {"x": 0.0, "y": 0, "radius": R, "motion": "fixed"},
                         {"x": 2 * R * (1 - 1e-4), "y": 0, "radius": R},
                         {"x": 0.95, "y": 0, "radius": R, "vx": 10.0}]}],
                     guards={"domain": [-1, -1, 1, 1], "outside": "remove"},
                     measure=[{"name": "fixed", "centre": [0, 0], "radius": 0.9 * R},
                              {"name": "gone", "centre": [1.0, 0], "radius": 0.2}],
                     timeStep={"mode": "fixed", "dt": 1e-4})
    scene, result, _ = measured(raw, steps=200, every=1)
    (disc, step_removed, _), = result.removals
    assert disc == 2
    for sample in result.samples:
        fixed, gone = sample.measurements
        if sample.step < 5:  # before the free disc has been pushed away
            assert fixed["coordination"] == 1.0 and fixed["porosity"] == 0.0
        if sample.step >= step_removed:
            assert gone == {"name": "gone", "porosity": 1.0, "coordination": None, "slidingFraction": None,
                            "stress": [0.0, 0.0, 0.0, 0.0]}
        elif abs(sample.position[2, 0] - 1.0) < 0.2 - R:
            assert gone["coordination"] == 0.0 and gone["porosity"] < 1.0


# ------------------------------------------------------------------ the trace and validation

def test_measurements_appear_only_with_circles():
    raw = make_scene(run={"steps": 2})
    for measure in (None, []):
        if measure is not None:
            raw["measure"] = measure
        _, _, trace = measured(raw, steps=2)
        assert all("measurements" not in s for s in trace["samples"])
    raw["measure"] = [{"name": "a", "centre": [0, 0], "radius": 1}, {"name": "b", "centre": [5, 0], "radius": 1}]
    raw["record"] = {"particles": False, "energy": False, "walls": False}
    _, _, trace = measured(raw, steps=2)
    assert [[m["name"] for m in s["measurements"]] for s in trace["samples"]] == [["a", "b"]] * 2
    assert list(trace["samples"][0]["measurements"][0]) == ["name", "porosity", "coordination", "slidingFraction",
                                                             "stress"]


CIRCLE = {"name": "a", "centre": [0, 0], "radius": 1}
BAD = [
    ({"name": "a"}, "measure: must be an array"),
    ([CIRCLE] * 0 + [dict(CIRCLE, name=f"c{k}") for k in range(101)], "measure: must have at most 100 items"),
    ([1], "measure[0]: must be an object"),
    ([dict(CIRCLE, colour=1)], "measure[0].colour: unknown key"),
    ([{"centre": [0, 0], "radius": 1}], "measure[0].name: is required"),
    ([{"name": "a", "radius": 1}], "measure[0].centre: is required"),
    ([{"name": "a", "centre": [0, 0]}], "measure[0].radius: is required"),
    ([dict(CIRCLE, radius=0)], "measure[0].radius: must be > 0"),
    ([dict(CIRCLE, radius=-1)], "measure[0].radius: must be > 0"),
    ([dict(CIRCLE, centre=[0, 0, 0])], "measure[0].centre: must be an array of 2 numbers"),
    ([dict(CIRCLE, centre=[0, "1"])], "measure[0].centre[1]: must be a number"),
    ([dict(CIRCLE, centre=[0, float("inf")])], "measure[0].centre[1]: must be a finite number"),
    ([dict(CIRCLE, centre=[0, float("nan")])], "measure[0].centre[1]: must be a finite number"),
    ([CIRCLE, dict(CIRCLE, centre=[1, 1])], "measure[1].name: the same name as measure[0]"),
    ([dict(CIRCLE, name="")], "measure[0].name: name must be 1-64"),
    ([dict(CIRCLE, name="a b")], "measure[0].name: name must be 1-64"),
    ([dict(CIRCLE, name=3)], "measure[0].name: must be a string"),
]


@pytest.mark.parametrize("measure, message", BAD, ids=[m for _, m in BAD])
def test_bad_circles_are_refused_naming_the_field(measure, message):
    raw = make_scene(measure=copy.deepcopy(measure))
    with pytest.raises(SceneError) as error:
        load_scene(raw)
    assert str(error.value).startswith(message), str(error.value)


def test_a_hundred_circles_are_accepted():
    raw = make_scene(measure=[dict(CIRCLE, name=f"c{k}") for k in range(100)], run={"steps": 1})
    _, _, trace = measured(raw)
    assert len(trace["samples"][0]["measurements"]) == 100
