"""Regular packings and random placement (docs/model-decisions.md, "Random placement", "Regular packings")."""
import math

import numpy as np

from ref_helpers import make_scene
from reference.rng import mulberry32_sequence
from reference.scene import load_scene


def test_hexagonal_packing_by_hand():
    # x = x0 + 2 R b + (a odd ? R : 0), y = y0 + sqrt(3) R a, row by row; neighbours touch (d = 2R).
    scene = load_scene(make_scene(particles=[{"kind": "hexagonal", "material": "glass", "origin": [0.01, 0.02],
                                              "rows": 3, "columns": 2, "radius": 0.01}]))
    h = math.sqrt(3) * 0.01
    expected = [(0.01, 0.02), (0.03, 0.02), (0.02, 0.02 + h), (0.04, 0.02 + h), (0.01, 0.02 + 2 * h),
                (0.03, 0.02 + 2 * h)]
    assert np.allclose(scene.position0, expected, atol=1e-17, rtol=0)
    assert abs(np.hypot(*(scene.position0[2] - scene.position0[0])) - 0.02) < 1e-16


def test_square_packing_by_hand():
    scene = load_scene(make_scene(particles=[{"kind": "square", "material": "glass", "origin": [0, 0], "rows": 2,
                                              "columns": 3, "radius": 0.5, "vx": 2}]))
    assert scene.position0.tolist() == [[0, 0], [1, 0], [2, 0], [0, 1], [1, 1], [2, 1]]
    assert scene.velocity0[:, 0].tolist() == [2.0] * 6


def test_random_first_disc_from_the_generator():
    # first disc: r = rmin + (rmax - rmin) u1; nothing placed before, so the first (x, y) is kept:
    # x = (xmin + r) + ((xmax - xmin) - 2 r) u2, y = (ymin + r) + ((ymax - ymin) - 2 r) u3. Exact.
    u1, u2, u3 = mulberry32_sequence(7, 3)
    scene = load_scene(make_scene(particles=[{"kind": "random", "material": "glass", "count": 1, "seed": 7,
                                              "box": [0, 0, 1, 2], "radius": [0.01, 0.015]}]))
    r = 0.01 + (0.015 - 0.01) * u1
    assert scene.radius[0] == r
    assert scene.position0[0].tolist() == [(0 + r) + ((1 - 0) - 2 * r) * u2, (0 + r) + ((2 - 0) - 2 * r) * u3]


def test_random_placement_avoids_all_earlier_discs_and_is_reproducible():
    groups = [{"kind": "list", "material": "glass", "discs": [{"x": 0.05, "y": 0.05, "radius": 0.04}]},
              {"kind": "random", "material": "glass", "count": 60, "seed": 3, "box": [0, 0, 0.2, 0.2],
               "radius": [0.005, 0.01]}]
    a = load_scene(make_scene(particles=groups))
    b = load_scene(make_scene(particles=groups))
    assert a.position0.tobytes() == b.position0.tobytes() and a.radius.tobytes() == b.radius.tobytes()
    pos, rad = a.position0, a.radius
    i, j = np.triu_indices(len(rad), 1)
    d2 = np.sum((pos[i] - pos[j]) ** 2, axis=1)
    assert np.all(d2 >= (rad[i] + rad[j]) ** 2)
    new = slice(1, None)
    assert np.all(pos[new] - rad[new, None] >= 0) and np.all(pos[new] + rad[new, None] <= 0.2)
    assert np.all((rad[new] >= 0.005) & (rad[new] <= 0.01))
