"""Contact detection and contact geometry (physics.md eq. 25-28; docs/model-decisions.md, "Contacts")."""
import math

import numpy as np

from ref_helpers import make_scene
from reference.contacts import (candidate_pairs_brute_force, candidate_pairs_cell_grid, find_contacts,
                                find_disc_pairs, find_disc_wall_contacts)
from reference.scene import load_scene
from reference.forces import contact_forces
from reference.step import initial_state


def test_pair_geometry_by_hand():
    # discs at (0,0) R=0.01 and (0.012, 0.016) R=0.015: d = 0.02 (3-4-5), n = (0.6, 0.8), delta = 0.005,
    # x_c = x_i + (R_i - delta/2) n = (0.0075 * 0.6, 0.0075 * 0.8). Tolerance: a few ulps of 0.02.
    pos = np.array([[0.0, 0.0], [0.012, 0.016]])
    c = find_disc_pairs(pos, np.array([0.01, 0.015]), np.array([False, False]))
    assert c.i.tolist() == [0] and c.j.tolist() == [1]
    assert np.allclose(c.normal[0], [0.6, 0.8], atol=1e-15, rtol=0)
    assert abs(c.overlap[0] - 0.005) < 1e-17
    assert np.allclose(c.point[0], [0.0045, 0.006], atol=1e-17, rtol=0)


def test_touching_counts_and_gap_does_not():
    # d^2 <= (R_i + R_j)^2: exactly touching (0.25 + 0.25 = 0.5, all exact) is a contact with zero overlap
    pos = np.array([[0.0, 0.0], [0.5, 0.0], [1.0 + 1e-12, 0.0]])
    c = find_disc_pairs(pos, np.array([0.25, 0.25, 0.25]), np.zeros(3, bool))
    assert c.i.tolist() == [0] and c.j.tolist() == [1] and c.overlap[0] == 0.0


def test_coincident_centres_use_unit_x():
    c = find_disc_pairs(np.zeros((2, 2)), np.array([0.1, 0.1]), np.zeros(2, bool))
    assert c.normal[0].tolist() == [1.0, 0.0] and c.overlap[0] == 0.2


def test_driven_pairs_never_touch():
    pos = np.array([[0.0, 0.0], [0.015, 0.0]])
    c = find_disc_pairs(pos, np.array([0.01, 0.01]), np.array([True, True]))
    assert c.i.size == 0


def test_wall_closest_point_interior_and_end():
    # wall from (0,0) to (1,0); disc at (0.3, 0.008) R 0.01: q = (0.3, 0), d = 0.008, n = (0, -1) (disc -> wall),
    # delta = 0.002, x_c = x + (R - delta/2) n = (0.3, 0.008 - 0.009). Disc at (-0.006, 0.008): closest point the
    # end (0, 0), d = 0.01 -> touching, n = (0.6, -0.8). Tolerance: ulps of the coordinates.
    pos = np.array([[0.3, 0.008], [-0.006, 0.008], [0.5, 0.02]])
    c = find_disc_wall_contacts(pos, np.full(3, 0.01), np.array([[0.0, 0.0]]), np.array([[1.0, 0.0]]),
                                np.zeros(3, bool))
    assert c.i.tolist() == [0, 1] and c.w.tolist() == [0, 0]
    assert np.allclose(c.normal, [[0.0, -1.0], [0.6, -0.8]], atol=1e-15, rtol=0)
    assert np.allclose(c.overlap, [0.002, 0.0], atol=1e-17, rtol=0)
    assert np.allclose(c.point[0], [0.3, -0.001], atol=1e-17, rtol=0)


def test_wall_centre_on_segment_uses_right_normal():
    # unit direction (0, 1) -> right normal (1, 0): n points from the disc to the wall, the disc is on the left
    c = find_disc_wall_contacts(np.array([[0.0, 0.5]]), np.array([0.01]), np.array([[0.0, 0.0]]),
                                np.array([[0.0, 2.0]]), np.zeros(1, bool))
    assert c.normal[0].tolist() == [1.0, 0.0] and c.overlap[0] == 0.01


def test_cell_grid_finds_exactly_the_brute_force_contacts():
    rng = np.random.default_rng(3)  # test data only; seeds are passed in
    for count in (2, 50, 700):
        pos = rng.uniform(-0.3, 0.3, size=(count, 2))
        radius = rng.uniform(0.005, 0.02, size=count)
        driven = rng.uniform(size=count) < 0.1
        brute = find_disc_pairs(pos, radius, driven, use_grid=False)
        grid = find_disc_pairs(pos, radius, driven, use_grid=True)
        assert brute.i.size > 0 or count == 2
        assert np.array_equal(brute.i, grid.i) and np.array_equal(brute.j, grid.j)
        assert np.array_equal(brute.overlap, grid.overlap)
    # candidates are unique and sorted by (i, j)
    i, j = candidate_pairs_cell_grid(pos, radius)
    key = i * count + j
    assert np.all(i < j) and np.all(np.diff(key) > 0)
    assert candidate_pairs_brute_force(4)[0].tolist() == [0, 0, 0, 1, 1, 2]


def test_relative_velocity_sign_conventions():
    # i at rest at origin, j at (0.019, 0) moving with (-1, 2): n = (1, 0), t = (0, 1);
    # v_n = v_rel . n = -1 (closing), v_s = v_rel . t = 2. With spin w_i = 10 on i, the contact point
    # (x_c - x_i = (0.0095, 0)) moves at w perp(0.0095, 0) = (0, 0.095): v_s = 2 - 0.095.
    raw = make_scene(particles=[{"kind": "list", "material": "glass", "discs": [
        {"x": 0, "y": 0, "radius": 0.01, "spin": 10}, {"x": 0.019, "y": 0, "radius": 0.01, "vx": -1, "vy": 2}]}],
        contactModel={"tangential": "coulomb"})
    scene = load_scene(raw)
    state = initial_state(scene)
    contacts = find_contacts(scene, state.position, state.wall_from, state.wall_to)
    forces = contact_forces(scene, state, contacts)
    assert forces.normal_velocity[0] == -1.0
    assert abs(forces.shear_velocity[0] - (2 - 0.095)) < 1e-15
    # force on j = F_n n + F_s t: pushes j along +x, friction along -t (opposing v_s > 0)
    assert forces.force[0, 0] > 0 and forces.force[0, 1] < 0
    # K_n = 1e6 in series with 1e6 = 5e5, delta = 0.02 - 0.019 = 1e-3 (rounded: 1e-12 relative), no dashpot
    assert math.isclose(forces.normal_force[0], 5e5 * 0.001, rel_tol=1e-12)


def test_torques_are_the_exact_2d_form_and_a_normal_force_has_no_moment():
    # Source: docs/model-decisions.md "One step", stage 2: torque on disc k = cross(x_c - x_k, force on k), computed in
    # the exact 2D form -(R_k - delta/2) F_s (F_s the applied shear): x_c - x_k is parallel to n, so the normal force
    # has exactly zero moment (a literal cross product leaves ~1e-20 of round-off whose sign local damping would read).
    # Discs at an angle that no float represents exactly, resting on an inclined wall, and a pair.
    from reference.forces import sum_loads
    angle = 0.7
    n = np.array([math.cos(angle), math.sin(angle)])
    discs = [{"x": 0.1, "y": 0.2, "radius": 0.01, "spin": 1},
             {"x": 0.1 + 0.0195 * n[0], "y": 0.2 + 0.0195 * n[1], "radius": 0.01, "vx": 0.3, "spin": 2}]
    wall = [{"from": [0.05, 0.2 - 0.0099 - 0.05 * math.tan(0.3)], "to": [0.15, 0.2 - 0.0099 + 0.05 * math.tan(0.3)],
             "material": "glass"}]
    for tangential, expect_zero in (("none", True), ("coulomb", False)):
        scene = load_scene(make_scene(contactModel={"tangential": tangential, "damping": "viscous"},
                                      particles=[{"kind": "list", "material": "glass", "discs": discs}], walls=wall,
                                      materials={"glass": {"density": 2500, "normalStiffness": 1e6,
                                                           "shearStiffness": 5e5, "friction": 0.5,
                                                           "restitution": 0.7}}))
        state = initial_state(scene)
        contacts = find_contacts(scene, state.position, state.wall_from, state.wall_to)
        assert contacts.pair_count == 1 and contacts.count == 2
        forces = contact_forces(scene, state, contacts)
        loads = sum_loads(scene, state, forces)
        if expect_zero:
            assert np.all(forces.normal_force > 0)
            assert loads.moment.tolist() == [0.0, 0.0]  # exactly
        else:
            fs = forces.shear_applied
            delta = contacts.overlap
            pair = -(0.01 - delta[0] / 2) * fs[0]
            on_wall = -(0.01 - delta[1] / 2) * fs[1]
            assert loads.moment[1] == pair  # disc 1 (j of the pair) has only the pair contact
            assert loads.moment[0] == pair + on_wall  # disc 0: the pair (i), then its wall contact
            assert fs[0] != 0 and fs[1] != 0
