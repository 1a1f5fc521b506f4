"""reference/cohesion.py against hand values (docs/model-decisions.md "Cohesion"): F_c = min of the two bodies'
cohesion, F_n = the spring-dashpot force minus F_c, U = -F_c delta."""
from dataclasses import replace

import numpy as np

from reference.cohesion import contact_cohesion
from reference.laws import cohesion_constant, cohesion_energy
from reference.scene import load_scene

from ref_helpers import make_scene


def test_pair_cohesion_is_the_smaller_and_zero_without_a_table():
    scene = load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": [{"x": 0, "y": 0, "radius": 0.01}]}]))
    i, j = np.array([0, 0]), np.array([0, 0])
    assert np.array_equal(contact_cohesion(scene, i, j), [0.0, 0.0])
    wet = replace(scene, materials=replace(scene.materials, cohesion=np.array([3.0])))
    assert np.array_equal(contact_cohesion(wet, i, j), [3.0, 3.0])
    two = replace(scene, materials=replace(scene.materials, cohesion=np.array([3.0, 1.5])))
    assert np.array_equal(contact_cohesion(two, np.array([0, 1]), np.array([1, 0])), [1.5, 1.5])


def test_pull_and_potential():
    # F_n = 5 - 2 = 3 N and 0 - 2 = -2 N (the spring clipped at 0, the bridge still pulls); U = -(2 * 1e-4 + 2 * 3e-4)
    assert np.array_equal(cohesion_constant(np.array([5.0, 0.0]), np.array([2.0, 2.0])), [3.0, -2.0])
    assert cohesion_energy(np.array([2.0, 2.0]), np.array([1e-4, 3e-4])) == -(2 * 1e-4 + 2 * 3e-4)
