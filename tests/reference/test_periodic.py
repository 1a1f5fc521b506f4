"""Periodic boundaries (`periodic`; docs/model-decisions.md "Periodic boundaries"): wrapping with image counters, the
minimum-image separation (contacts, bonds and their making, the relax phase, initial overlaps, dt_crit, measurement
circles), the gravitational energy of the unwrapped positions, the trace's `images`, and the validation.

Several tests put a pair across the boundary and the same pair inside the period [8, 16). Their coordinates are
dyadic and every position and contact point of both cases lies in [8, 16), one binade (inside, disc i sits 2 to the
left of i across, and j 2 to the left of the image of j across, i.e. 6 to the right of j): then each sum x + s of the
two cases rounds alike (the shifts are on the binade's grid), each difference is exact, and the minimum image gives
bit for bit the separations, arms and forces of the pair inside, step after step; the tests compare with ==."""
from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from ref_helpers import ROOT, make_scene, states_of
from reference.bonds import make_bonds
from reference.contacts import find_contacts, find_disc_pairs
from reference.ledger import gravitational_energy
from reference.measure import lens_area
from reference.run import run_scene
from reference.scene import SceneError, load_scene
from reference.state import Periodic
from reference.forces import contact_forces, sum_loads
from reference.step import initial_state
from reference.trace import trace_document

R = 0.01
GLASS = {"density": 2500, "normalStiffness": 1e6, "shearStiffness": 5e5, "friction": 0.5, "restitution": 1}


def disc_scene(discs, periodic, **extra):
    return make_scene(particles=[{"kind": "list", "material": "glass", "discs": discs}], periodic=periodic, **extra)


# ---------------------------------------------------------------- wrapping and image counters

@pytest.mark.parametrize("axis, speed, start", [(0, 0.5, 0.0555), (0, -0.5, 0.0045), (1, 0.5, 0.0555),
                                                (1, -0.5, 0.0045)])
def test_a_disc_crossing_the_boundary_comes_back_at_the_other_side(axis, speed, start):
    # Source: docs "Periodic boundaries", "Positions": at the start of each step a disc with x >= x1 takes x - L and
    # n_x += 1, with x < x0 takes x + L and n_x -= 1 (y likewise); the velocity is not touched (no force acts here:
    # no gravity, no contact, so v stays exactly the initial one and x_{n+1} = x_n + v dt, docs "One step" stage 4).
    # The trace (the step results) holds the wrapped positions.
    lo, hi = 0.0, 0.06
    length = hi - lo
    velocity = [0.0, 0.0]
    velocity[axis] = speed
    position = [0.03, 0.03]
    position[axis] = start
    dt = 1e-3
    scene = load_scene(disc_scene([{"x": position[0], "y": position[1], "radius": R, "vx": velocity[0],
                                    "vy": velocity[1]}], {"x": [lo, hi], "y": [lo, hi]},
                                  timeStep={"mode": "fixed", "dt": dt}))
    states, results = states_of(scene, 30)
    x, images, crossed = start, 0, None
    for n, result in enumerate(results):
        if n > 0:
            x = x + speed * dt  # stage 4 of step n - 1
        if x >= hi:
            x, images, crossed = x - length, images + 1, n
        elif x < lo:
            x, images, crossed = x + length, images - 1, n
        assert result.position[0, axis] == x
        assert result.position[0, 1 - axis] == 0.03
        assert result.images[0, axis] == images and result.images[0, 1 - axis] == 0
        assert lo <= result.position[0, axis] < hi
        assert result.velocity[0, axis] == speed and result.velocity[0, 1 - axis] == 0.0  # unchanged by the wrap
        np.testing.assert_array_equal(states[n + 1].velocity, [velocity])
    assert crossed is not None and images == (1 if speed > 0 else -1)
    # the crossing step: the position moved by exactly one step, then by L
    before, after = results[crossed - 1].position[0, axis], results[crossed].position[0, axis]
    assert after == (before + speed * dt) - (length if speed > 0 else -length)


def test_a_corner_crossing_wraps_both_directions_and_driven_discs_wrap_too():
    # Source: docs "Periodic boundaries": x and y are wrapped independently at stage 0 (both counters change at the
    # step the disc crosses the corner); "Driven discs wrap too". A prescribed disc moves x += v dt with its given
    # velocity (docs "Bodies").
    dt = 1e-3
    scene = load_scene(disc_scene([{"x": 0.0585, "y": 0.0585, "radius": R, "vx": 0.5, "vy": 0.5},
                                   {"x": 0.002, "y": 0.03, "radius": R, "vx": -0.5, "motion": "prescribed"}],
                                  {"x": [0, 0.06], "y": [0, 0.06]}, timeStep={"mode": "fixed", "dt": dt}))
    _, results = states_of(scene, 6)
    first = [r.images[0].tolist() for r in results]
    assert first[:3] == [[0, 0]] * 3 and first[3:] == [[1, 1]] * 3  # 0.0585 + 3 * 5e-4 = 0.06 >= x1 at step 3
    assert results[3].position[0, 0] == results[3].position[0, 1] == (((0.0585 + 5e-4) + 5e-4) + 5e-4) - 0.06
    second = [r.images[1].tolist() for r in results]
    assert second[:5] == [[0, 0]] * 5 and second[5] == [-1, 0]  # 0.002 - 5 * 5e-4 < 0 at step 5
    x = 0.002
    for _ in range(5):
        x = x + (-0.5) * dt
    assert x < 0 and results[5].position[1, 0] == x + 0.06
    assert all(r.velocity[1, 0] == -0.5 for r in results)


def test_a_disc_straddling_the_boundary_sees_its_contact_through_the_wrap():
    # Source: docs "Periodic boundaries", "Minimum image": a contact is a pair's, whatever the wrapped coordinates;
    # the contact history is keyed by (i, j) (docs "Contacts"), so the shear force of a sticking pair carries on when
    # one of its discs wraps. The same pair drifting inside a plain (non-periodic) scene, shifted by -0.02 in x,
    # is the reference: same forces to round-off at every step, and the unwrapped positions agree.
    # disc 0 just below x1 = 0.06, disc 1 through the boundary 0.01999 ahead (0.001 higher), closing at 0.1 m/s
    # with a shear velocity: a contact with shear history that lasts while disc 0 wraps (0.0595 + 7 * 8e-5 >= 0.06)
    discs = [{"x": 0.0595, "y": 0.03, "radius": R, "vx": 0.4, "vy": 0.01},
             {"x": 0.07949 - 0.06, "y": 0.031, "radius": R, "vx": 0.3, "vy": -0.01}]
    plain = [dict(discs[0], x=0.0395), dict(discs[1], x=0.05949)]
    common = dict(contactModel={"tangential": "coulomb", "damping": "viscous"}, timeStep={"mode": "fixed", "dt": 2e-4},
                  materials={"glass": dict(GLASS, restitution=0.7)})
    periodic = load_scene(disc_scene(discs, {"x": [0, 0.06]}, **common))
    reference = load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": plain}], **common))
    _, a = states_of(periodic, 60)
    _, b = states_of(reference, 60)
    wrapped = next(n for n, r in enumerate(a) if r.images[0, 0] == 1)
    assert a[wrapped - 1].contact_count == a[wrapped].contact_count == 1  # the contact lasts through the wrap
    assert a[wrapped].position[0, 0] < 0.001 and a[wrapped].position[1, 0] < 0.03
    for ra, rb in zip(a, b):
        assert ra.contact_count == rb.contact_count
        unwrapped = ra.position + ra.images * [0.06, 0.0] + [[0.0, 0.0], [0.06, 0.0]]
        np.testing.assert_allclose(unwrapped - [0.02, 0.0], rb.position, rtol=0, atol=1e-13)
        np.testing.assert_allclose(ra.velocity, rb.velocity, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(ra.spin, rb.spin, rtol=1e-9, atol=1e-9)
        assert ra.ledger.strain == pytest.approx(rb.ledger.strain, rel=1e-8, abs=1e-15)
        assert ra.ledger.residual == pytest.approx(rb.ledger.residual, rel=1e-6, abs=1e-13)
    assert any(r.contact_count == 0 for r in a)  # and it ends (the pair bounced apart)


# ---------------------------------------------------------------- translation invariance, exact

HALF = 0.5  # radius of the dyadic pairs (period [8, 16))
PAIR = dict(contactModel={"tangential": "coulomb", "damping": "viscous", "rolling": "linear"},
            materials={"glass": dict(GLASS, restitution=0.8, rollingFriction=0.1)}, gravity=[0, 0],
            timeStep={"mode": "auto", "fraction": 0.5})


def dyadic_pair(across: bool, axis: int = 0, periodic: bool = True, **extra):
    """Disc i at 15.5 and j at 15.5 + 63/64 - 8 = 8.484375 (across the boundary of [8, 16)), or i at 13.5 and j at
    14.484375 (inside); the other coordinate 1.0 and 1.125. Along `axis`; overlap ~0.0077."""
    ai, aj = (15.5, 8.484375) if across else (13.5, 14.484375)
    first = [ai, 1.0] if axis == 0 else [1.0, ai]
    second = [aj, 1.125] if axis == 0 else [1.125, aj]
    discs = [{"x": first[0], "y": first[1], "radius": HALF, "vx": 0.3, "vy": -0.2, "spin": 1.5},
             {"x": second[0], "y": second[1], "radius": HALF, "vx": -0.1, "vy": 0.4, "spin": -2.0}]
    options = dict(PAIR)
    options.update(extra)
    if periodic:
        options["periodic"] = {"x" if axis == 0 else "y": [8, 16]}
    return make_scene(particles=[{"kind": "list", "material": "glass", "discs": discs}], **options)


def stage_two(scene):
    state = initial_state(scene)
    contacts = find_contacts(scene, state.position, state.wall_from, state.wall_to)
    forces = contact_forces(scene, state, contacts)
    return contacts, forces, sum_loads(scene, state, forces)


@pytest.mark.parametrize("axis", [0, 1])
def test_two_discs_touching_across_the_boundary_feel_exactly_the_force_of_the_pair_inside(axis):
    # Source: docs "Periodic boundaries", "Minimum image": dx = x_j - x_i, dx -= L if dx > L/2, dx += L if dx < -L/2;
    # then everything is as in "Contacts" (n, delta, x_c = x_i + (R_i - delta/2) n) and "Kinematics of a contact"
    # (the arm x_c - x_j is a separation too). Translation invariance: the pair across the boundary (i at 15.5, j at
    # 8.484375, dx = -7.015625 + 8 = 0.984375, exact) and the pair inside (i at 13.5, j at 14.484375, dx = 0.984375)
    # give the same numbers bit for bit (see the module docstring), for 30 steps; the inside pair in a plain scene
    # too (the minimum image changes nothing inside). Coulomb, viscous damping and rolling resistance act.
    across = load_scene(dyadic_pair(True, axis))
    inside = load_scene(dyadic_pair(False, axis))
    plain = load_scene(dyadic_pair(False, axis, periodic=False))
    (ca, fa, la), (ci, fi, li), (cp, fp, lp) = stage_two(across), stage_two(inside), stage_two(plain)
    assert ca.count == ci.count == 1
    np.testing.assert_array_equal(ca.normal, ci.normal)
    np.testing.assert_array_equal(ca.overlap, ci.overlap)
    np.testing.assert_array_equal(fa.velocity_j, fi.velocity_j)
    np.testing.assert_array_equal(fa.force, fi.force)
    np.testing.assert_array_equal(fa.rolling_moment, fi.rolling_moment)
    np.testing.assert_array_equal(la.force, li.force)
    np.testing.assert_array_equal(la.moment, li.moment)
    np.testing.assert_array_equal(fi.force, fp.force)
    np.testing.assert_array_equal(li.moment, lp.moment)
    # the contact point x_i + (R_i - delta/2) n: 2 to the right of the inside pair's, just below x1 = 16
    assert ca.point[0, axis] - 2.0 == ci.point[0, axis] and ca.point[0, axis] < 16.0
    assert np.abs(la.force[0]).max() > 1.0 and la.moment[0] != 0.0  # a real contact, with shear and rolling moments
    assert across.dt_critical0 == inside.dt_critical0
    # 30 steps: the same velocities, spins, ledgers, critical steps; the positions 2 apart
    (sa, ra), (si, ri) = states_of(across, 30), states_of(inside, 30)
    shift = np.zeros((2, 2))
    shift[:, axis] = [2.0, -6.0]  # i: 15.5 vs 13.5; j: 8.484375 vs 14.484375
    for a, b in zip(sa, si):
        np.testing.assert_array_equal(a.velocity, b.velocity)
        np.testing.assert_array_equal(a.spin, b.spin)
        np.testing.assert_array_equal(a.position - shift, b.position)
        assert a.dt == b.dt
    for a, b in zip(ra, ri):
        assert a.ledger == b.ledger and a.contact_count == b.contact_count
    assert ra[0].contact_count == 1 and ra[-1].contact_count == 0  # the pair touched, then bounced apart


@pytest.mark.parametrize("kind", ["contact", "parallel"])
def test_a_bond_across_the_boundary_is_made_and_acts_as_the_bond_inside(kind):
    # Source: docs "Periodic boundaries" ("bonds and their making") and "Bonds": a pair with d - (R_i + R_j) <= g
    # is bonded, d the minimum-image distance; its kinematics "exactly a contact's", the arm x_c - x_j its minimum
    # image. The dyadic pair pulled apart (opposite velocities along x): the bond across and the bond inside store
    # and apply bit for bit the same forces at every step, and break at the same step.
    spec = ({"kind": "contact", "gap": 0.02, "normalStrength": 200.0, "shearStrength": 1e9} if kind == "contact" else
            {"kind": "parallel", "gap": 0.02, "normalStiffness": 1e6, "shearStiffness": 5e5,
             "tensileStrength": 400.0, "shearStrength": 1e9})
    def pulled(across):
        raw = dyadic_pair(across, bonds=[spec], contactModel={"tangential": "coulomb"},
                          materials={"glass": dict(GLASS)})
        first, second = raw["particles"][0]["discs"]
        first.update(vx=-0.2, vy=0.0, spin=0.0)
        second.update(vx=0.2, vy=0.0, spin=0.0)
        return load_scene(raw)
    across, inside = pulled(True), pulled(False)
    assert across.bonds.count == inside.bonds.count == 1
    assert (across.bonds.i[0], across.bonds.j[0]) == (0, 1)
    np.testing.assert_array_equal(across.bonds.delta0, inside.bonds.delta0)
    (sa, ra), (si, ri) = states_of(across, 40), states_of(inside, 40)
    for a, b in zip(sa, si):
        np.testing.assert_array_equal(a.bonds.shear, b.bonds.shear)
        np.testing.assert_array_equal(a.bonds.normal, b.bonds.normal)
        np.testing.assert_array_equal(a.velocity, b.velocity)
    for a, b in zip(ra, ri):
        assert a.ledger == b.ledger
    broken_a = [s.bonds.intact[0] for s in sa]
    broken_i = [s.bonds.intact[0] for s in si]
    assert broken_a == broken_i and not broken_a[-1]  # it broke, at the same step
    assert sa[-1].bond_breaks[0][:4] == si[-1].bond_breaks[0][:4]


@pytest.mark.parametrize("bonded", [False, True])
def test_a_measurement_circle_takes_the_minimum_image_arm_of_a_contact_across_the_boundary(bonded):
    # Source: docs "Periodic boundaries": measurement circles use the minimum-image separation (the arm x_c - x_p of
    # the stress) but are not periodic themselves (inside tests at the wrapped positions and contact points). A small
    # circle (radius R/2) on disc j: only j inside, its contact's (or contact bond's) x_c outside the circle in both
    # cases; the pair across and the pair inside then measure exactly the same (porosity 0, coordination 1, no
    # sliding fraction, the same Love stress; docs "Measurement circles"). With the raw arm x_c - x_j (7.5 instead of
    # -0.49 in x) s_xx would be about -15 times the value and of the wrong sign.
    def measured(across):
        extra = {}
        if bonded:
            extra = dict(bonds=[{"kind": "contact", "gap": 0.0, "normalStrength": 1e9, "shearStrength": 1e9}],
                         contactModel={"tangential": "coulomb"}, materials={"glass": dict(GLASS)})
        raw = dyadic_pair(across, **extra)
        j = raw["particles"][0]["discs"][1]
        raw["measure"] = [{"name": "j", "centre": [j["x"], j["y"]], "radius": HALF / 2}]
        result = states_of(load_scene(raw), 1)[1][0]
        assert result.contact_count == (0 if bonded else 1) and result.bond_count == (1 if bonded else None)
        return result.measurements[0]
    a, b = measured(True), measured(False)
    assert a == b
    assert a["porosity"] == 0.0 and a["coordination"] == 1.0 and a["slidingFraction"] is None
    assert a["stress"][0] > 0  # compression positive: the pair is pressed together along x
    # a circle on the boundary x0 = 8 is not periodic: it sees j (0.484 away) but not i at 15.5 (0.5 away through
    # the boundary, 7.5 away as placed): coordination 1, and the porosity from j's lens only
    raw = dyadic_pair(True)
    raw["measure"] = [{"name": "edge", "centre": [8.0, 1.0], "radius": 0.6}]
    edge = states_of(load_scene(raw), 1)[1][0].measurements[0]
    lens = lens_area(np.array([math.hypot(0.484375, 0.125)]), np.array([HALF]), 0.6)[0]
    assert edge["coordination"] == 1.0
    assert edge["porosity"] == pytest.approx(1 - lens / (math.pi * 0.36), rel=1e-14)


# ---------------------------------------------------------------- a periodic row

ROW_R = 1 / 128  # dyadic: centres R + 2 R b exact, neighbours exactly 2 R apart, the period 8 diameters = 0.125


@pytest.mark.parametrize("lid", [False, True])
def test_a_periodic_row_of_touching_discs_under_compression_is_uniform(lid):
    # Source: docs "Periodic boundaries": a row of N = 8 discs in a period of exactly N diameters (centres 2 R apart)
    # has N disc-disc contacts, the last and the first touching through the boundary (minimum image), so every disc
    # is alike. The radii are 1.001 R: every pair, the one across included, overlaps by the same 0.002 R (d = 2 R
    # exactly for all of them, dyadic), so every contact carries the same K_n delta (docs "Contacts") and each disc's
    # two forces cancel exactly: the row stays still, positions bit for bit, the strain energy N K_n delta^2/2 (docs
    # "Energy ledger"). lid=True: gravity on, the row between a floor and a lid (prescribed wall) moving down: every
    # disc stays alike (same height, same floor and lid forces; the lid's force is 8 times a disc's; their x fixed).
    radius = ROW_R * 1.001
    discs = [{"x": ROW_R + 2 * ROW_R * b, "y": ROW_R, "radius": radius} for b in range(8)]
    walls = [] if not lid else [{"from": [-1, 0], "to": [2, 0], "material": "glass"},
                                {"from": [2, 2 * ROW_R], "to": [-1, 2 * ROW_R], "material": "glass",
                                 "velocity": [0, -0.005]}]
    scene = load_scene(disc_scene(discs, {"x": [0, 0.125]}, walls=walls, gravity=[0, -9.81] if lid else [0, 0],
                                  contactModel={"tangential": "coulomb", "damping": "viscous"},
                                  materials={"glass": dict(GLASS, restitution=0.5)},
                                  timeStep={"mode": "auto", "fraction": 0.5}))
    states, results = states_of(scene, 200)
    last = states[-1]
    contacts = find_contacts(scene, last.position, last.wall_from, last.wall_to)
    p = contacts.pair_count
    pairs = [(int(i), int(j)) for i, j in zip(contacts.i[:p], contacts.j[:p])]
    assert pairs == [(0, 1), (0, 7), (1, 2), (2, 3), (3, 4), (4, 5), (5, 6), (6, 7)]
    assert contacts.normal[1].tolist() == [-1.0, 0.0]  # from disc 0 to the image of disc 7 at -R
    x0 = np.array([d["x"] for d in discs])
    kn = 5e5  # 1e6 in series with 1e6
    delta = 2 * radius - 2 * ROW_R
    if not lid:
        for state in states:
            np.testing.assert_array_equal(state.position[:, 0], x0)
            np.testing.assert_array_equal(state.velocity, 0.0)
        assert np.all(contacts.overlap == contacts.overlap[0])
        assert contacts.overlap[0] == pytest.approx(delta, rel=1e-12)
        assert results[-1].ledger.strain == pytest.approx(8 * kn * delta * delta / 2, rel=1e-11)
        return
    for result in results:
        np.testing.assert_allclose(result.position[:, 1], result.position[0, 1], rtol=1e-12)
        np.testing.assert_allclose(result.position[:, 0], x0, rtol=0, atol=1e-15)
    forces = contact_forces(scene, last, contacts)
    normal = forces.normal_force
    np.testing.assert_allclose(normal[:p], normal[0], rtol=1e-9)
    floor, top = normal[p:][contacts.w[p:] == 0], normal[p:][contacts.w[p:] == 1]
    assert floor.size == top.size == 8
    np.testing.assert_allclose(floor, floor[0], rtol=1e-12)
    np.testing.assert_allclose(top, top[0], rtol=1e-12)
    assert top[0] > 10.0 and floor[0] > top[0]  # pressed, the floor also carrying the weight
    lid_force = sum_loads(scene, last, forces).wall_force[1, 1]
    assert lid_force == pytest.approx(8 * top[0], rel=1e-12)


# ---------------------------------------------------------------- a periodic slope: energy with unwrapped positions

def test_a_disc_rolling_down_a_periodic_slope_accelerates_at_two_thirds_g_sin_theta():
    # Source: a disc (the `disc` mass model, I = m R^2/2) rolling without slip down a slope accelerates at
    # a = g sin(theta) / (1 + I/(m a_c^2)) = 2/3 g sin(theta) for a lever arm a_c = R; the contact's arm is
    # R - delta/2 (docs "Contacts", x_c), delta = m g cos(theta)/K_n, so the exact rigid-body value is
    # g sin(theta) / (1 + R^2/(2 (R - delta/2)^2)). Gravity tilted by theta, a floor spanning beyond the period
    # [0, 0.06) ("a wall that should bound a periodic cell must span it"); mu = 0.5 > tan(theta)/3 (no slip).
    # Energy: docs "Periodic boundaries", "Energy": E_g = -m g . (x + n_x L), so the ledger's residual stays at its
    # O(dt) level over the ten wraps (with the wrapped x each wrap would add m g sin(theta) L ~ 0.08 J).
    theta, g = math.radians(10), 9.81
    gravity = [g * math.sin(theta), -g * math.cos(theta)]
    mass = 2500 * math.pi * R * R
    kn = 5e5  # disc-wall: 1e6 in series with 1e6
    delta = mass * g * math.cos(theta) / kn
    length = 0.06
    scene = load_scene(disc_scene([{"x": 0.03, "y": R - delta, "radius": R}], {"x": [0, length]}, gravity=gravity,
                                  walls=[{"from": [-1, 0], "to": [2, 0], "material": "glass"}],
                                  contactModel={"tangential": "coulomb"},
                                  timeStep={"mode": "auto", "fraction": 0.5, "every": 10 ** 6},
                                  run={"steps": 2000}, record={"every": 10}))
    result = run_scene(scene)
    samples = result.samples
    assert result.images.tolist() == [[10, 0]]  # ten wraps
    t = np.array([s.time for s in samples])
    x = np.array([s.position[0, 0] + s.images[0, 0] * length for s in samples])
    assert all(0 <= s.position[0, 0] < length for s in samples)
    fitted = 2 * np.polyfit(t, x, 2)[0]
    assert fitted == pytest.approx(2 / 3 * g * math.sin(theta), rel=1e-3)
    arm = R - delta / 2
    assert fitted == pytest.approx(g * math.sin(theta) / (1 + R * R / (2 * arm * arm)), rel=1e-5)
    # the ledger's E_g is that of the unwrapped position; its residual stays small across the wraps
    mass = scene.mass[0]  # rho pi R^2 t, in the loader's order
    for s in samples:
        assert s.ledger.gravitational == -(mass * (gravity[0] * (s.position[0, 0] + s.images[0, 0] * length)
                                                   + gravity[1] * s.position[0, 1]))
    drop = samples[0].ledger.gravitational - samples[-1].ledger.gravitational
    assert drop == pytest.approx(mass * gravity[0] * (x[-1] - x[0]), rel=1e-3) and drop > 0.7
    assert max(abs(s.ledger.residual) for s in samples) < 1e-6 * drop
    assert samples[-1].ledger.kinetic == pytest.approx(drop, rel=1e-3)


def test_a_disc_falling_down_a_periodic_chute_loses_potential_energy_for_good():
    # Source: docs "Periodic boundaries", "Energy": "a disc falling down a periodic chute loses potential energy for
    # good": E_g = -m g . (x, y + n_y L). Free fall (no contact) with central differences conserves E_k + E_g up to
    # round-off (the velocity at t is the mean of the halves, docs "Energy ledger"); n_y counts the wraps down.
    scene = load_scene(disc_scene([{"x": 0.03, "y": 0.03, "radius": R}], {"y": [0, 0.06]}, gravity=[0, -9.81],
                                  timeStep={"mode": "fixed", "dt": 5e-4}))
    states, results = states_of(scene, 800)
    last = results[-1]
    mass = scene.mass[0]
    fallen = 0.03 - (last.position[0, 1] + last.images[0, 1] * 0.06)
    assert last.images[0, 1] <= -10 and fallen > 0.6
    assert last.ledger.gravitational == pytest.approx(mass * 9.81 * (0.03 - fallen), rel=1e-12)
    assert results[0].ledger.gravitational - last.ledger.gravitational == pytest.approx(mass * 9.81 * fallen,
                                                                                          rel=1e-12)
    assert abs(last.ledger.residual) < 1e-9 * mass * 9.81 * fallen
    # the plain formula with the counters, and the wrapped one that would not do
    assert gravitational_energy(scene, last.position, last.images) == last.ledger.gravitational
    assert gravitational_energy(scene, last.position) > 0


# ---------------------------------------------------------------- detection, relax, initial overlaps, dt

@pytest.mark.parametrize("period", [(0.3, 0.25), (0.06, 0.3), (0.045, 0.033)])
def test_the_periodic_cell_grid_finds_exactly_the_brute_force_pairs(period):
    # Source: physics.md "Contact detection" (the cell grid finds the same contacts as the definition) with the
    # minimum image (docs "Periodic boundaries"). Random discs in the period, periodic in x and y; the periods
    # include ones with fewer than three cells across (one cell across the period then). Bond candidates likewise:
    # make_bonds' pairs are those with minimum-image gap <= g by brute force.
    rng = np.random.default_rng(7)
    lx, ly = period
    count = 700
    position = np.column_stack([rng.uniform(0, lx, count), rng.uniform(0, ly, count)])
    radius = rng.uniform(0.0025, 0.0075, count)
    driven = np.zeros(count, dtype=bool)
    periodic = Periodic(x=(0.0, lx), y=(0.0, ly))
    grid = find_disc_pairs(position, radius, driven, use_grid=True, periodic=periodic)
    brute = find_disc_pairs(position, radius, driven, use_grid=False, periodic=periodic)
    assert grid.i.size > 50
    for field in ("i", "j", "normal", "overlap", "point"):
        np.testing.assert_array_equal(getattr(grid, field), getattr(brute, field))
    across = (np.abs(position[grid.j, 0] - position[grid.i, 0]) > lx / 2) | (
        np.abs(position[grid.j, 1] - position[grid.i, 1]) > ly / 2)
    assert across.any()  # some contacts are through the boundary
    gap = 0.003
    bonds = make_bonds([{"kind": "contact", "gap": gap, "normalStrength": 1, "shearStrength": 1}], position, radius,
                       driven, np.zeros(count, np.int64), ("glass",), 1.0, periodic=periodic)
    i, j = np.triu_indices(count, 1)
    dx = position[j, 0] - position[i, 0]
    dy = position[j, 1] - position[i, 1]
    dx = np.where(dx > lx / 2, dx - lx, np.where(dx < -lx / 2, dx + lx, dx))
    dy = np.where(dy > ly / 2, dy - ly, np.where(dy < -ly / 2, dy + ly, dy))
    bonded = np.sqrt(dx * dx + dy * dy) - (radius[i] + radius[j]) <= gap
    np.testing.assert_array_equal(bonds.i, i[bonded])
    np.testing.assert_array_equal(bonds.j, j[bonded])


def test_relax_pushes_a_pair_apart_through_the_boundary():
    # Source: docs "Relaxing initial overlaps" with the minimum image (docs "Periodic boundaries": "the relax
    # phase"): the pair across (x = 0.056 and 0.004 in [0, 0.06), 0.008 apart through the boundary) moves apart along
    # n = (+1, 0) (from i to j's image): i to lower x, j to higher x, exactly as the pair inside shifted by -0.03.
    # The relax phase moves positions only; it does not wrap them (the doc wraps at stage 0 of each step only).
    common = dict(guards={"initialOverlap": "relax"})
    across = load_scene(disc_scene([{"x": 0.056, "y": 0.03, "radius": R}, {"x": 0.004, "y": 0.03, "radius": R}],
                                   {"x": [0, 0.06]}, **common))
    inside = load_scene(disc_scene([{"x": 0.026, "y": 0.03, "radius": R}, {"x": 0.034, "y": 0.03, "radius": R}],
                                   {"x": [0, 0.06]}, **common))
    assert across.relax["iterations"] == inside.relax["iterations"] > 1
    assert across.relax["before"] == pytest.approx(1.2, rel=1e-12)
    moved_a = across.position0 - [[0.056, 0.03], [0.004, 0.03]]
    moved_i = inside.position0 - [[0.026, 0.03], [0.034, 0.03]]
    np.testing.assert_allclose(moved_a, moved_i, rtol=0, atol=1e-15)
    assert moved_a[0, 0] < 0 < moved_a[1, 0]
    assert not any("overlap" in w for w in across.warnings)


def test_relax_may_leave_a_disc_outside_the_period_until_step_0_wraps_it():
    # Source: docs "Periodic boundaries", "Positions": wrapping is stage 0 of a step; docs "Relaxing initial overlaps"
    # only moves discs. (A reading of ours: the relax phase does not wrap.) Disc 0 at 0.001, overlapping disc 1 at
    # 0.009 (both free: each moves half the overlap, capped at 0.1 R): disc 0 is pushed below x0 = 0, and the first
    # step wraps it (x + L, n_x = -1); its unwrapped position is the relaxed one.
    scene = load_scene(disc_scene([{"x": 0.001, "y": 0.03, "radius": R}, {"x": 0.009, "y": 0.03, "radius": R}],
                                  {"x": [0, 0.06]}, guards={"initialOverlap": "relax"}))
    assert scene.position0[0, 0] < 0
    _, results = states_of(scene, 1)
    assert results[0].images[:, 0].tolist() == [-1, 0]
    assert results[0].position[0, 0] == scene.position0[0, 0] + 0.06


def test_initial_overlaps_and_the_critical_time_step_see_contacts_through_the_boundary():
    # Source: docs "Periodic boundaries": "initial overlaps, the critical time step's contacts" use the minimum image.
    # docs "Guards": an overlap deeper than 1e-9 of the smaller radius at t = 0 is listed; "error" refuses the scene
    # (path particles). docs "Critical time step": a free disc's k_tran = sum over its contacts (K_n + K_s): the free
    # disc at 0.0390625 touches the fixed discs at 0.0234375 (directly) and at 0.0078125 (through the boundary of
    # [0, 0.046875), 6 R with R = 1/128), so k_tran = 2 (K_n + K_s) and dt_crit = sqrt(m / (2 (K_n + K_s))); the
    # rotation sqrt(I / (2 K_s R^2)) = sqrt(m / (4 K_s)) is longer. K_n = 5e5, K_s = 2.5e5 (1e6 and 5e5 in series).
    r = 1 / 128
    discs = [{"x": r, "y": 0.02, "radius": r, "motion": "fixed"},
             {"x": 3 * r, "y": 0.02, "radius": r, "motion": "fixed"},
             {"x": 5 * r, "y": 0.02, "radius": r}]
    scene = load_scene(disc_scene(discs, {"x": [0, 6 * r]}, contactModel={"tangential": "coulomb"}))
    mass = 2500 * math.pi * r * r
    assert scene.dt_critical0 == pytest.approx(math.sqrt(mass / (2 * (5e5 + 2.5e5))), rel=1e-14)
    contacts = find_contacts(scene, scene.position0, scene.wall_from0, scene.wall_to0)
    assert list(zip(contacts.i.tolist(), contacts.j.tolist())) == [(0, 2), (1, 2)]
    assert contacts.normal[0].tolist() == [-1.0, 0.0]  # from disc 0 to the image of disc 2 at -r
    # an overlap through the boundary is listed, and refused with "error"
    deep = [dict(discs[0], motion="free"), {"x": 6 * r - 0.9 * r, "y": 0.02, "radius": r}]
    warned = load_scene(disc_scene(deep, {"x": [0, 6 * r]}))
    assert any("1 overlap at t = 0" in w and "disc 0 and disc 1 by 0.1" in w for w in warned.warnings)
    with pytest.raises(SceneError, match=r"^particles: 1 overlap"):
        load_scene(disc_scene(deep, {"x": [0, 6 * r]}, guards={"initialOverlap": "error"}))


# ---------------------------------------------------------------- the trace and the CLI

def test_the_trace_summary_has_images_only_with_periodic(tmp_path):
    # Source: docs "Periodic boundaries", "Trace": with `periodic`, the summary has "images": [[n_x, n_y], ...] per
    # disc at the end of the run; without it the key is absent. The samples hold the wrapped positions.
    raw = disc_scene([{"x": 0.055, "y": 0.005, "radius": R, "vx": 0.5, "vy": -0.5},
                      {"x": 0.03, "y": 0.03, "radius": R}], {"x": [0, 0.06], "y": [0, 0.06]},
                     timeStep={"mode": "fixed", "dt": 1e-3}, run={"steps": 20}, record={"every": 5})
    path = tmp_path / "periodic.json"
    path.write_text(json.dumps(raw))
    out = tmp_path / "trace.json"
    done = subprocess.run([sys.executable, "-m", "reference.sim", str(path), "--out", str(out)], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    trace = json.loads(out.read_text())
    assert trace["summary"]["images"] == [[1, -1], [0, 0]]
    assert all(0 <= x < 0.06 for s in trace["samples"] for x in s["x"] + s["y"])
    plain = dict(raw)
    del plain["periodic"]
    assert "images" not in trace_document(load_scene(plain), run_scene(load_scene(plain)))["summary"]


def test_an_empty_periodic_object_changes_nothing_but_the_images_key():
    # Source: docs "Periodic boundaries": `periodic: { "x"?: ..., "y"?: ... }` (both optional); with neither
    # direction nothing is periodic. (A reading of ours: the trace still has "images", all [0, 0], since the scene
    # has `periodic`; guards.domain is allowed, as no direction is periodic.)
    discs = [{"x": -0.011, "y": 0, "radius": R, "vx": 1}, {"x": 0.011, "y": 0, "radius": R, "vx": -1}]
    common = dict(contactModel={"tangential": "coulomb", "damping": "viscous"}, run={"steps": 60},
                  guards={"domain": [-1, -1, 1, 1]}, materials={"glass": dict(GLASS, restitution=0.7)})
    empty = run_scene(load_scene(disc_scene(discs, {}, **common)))
    plain = run_scene(load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": discs}],
                                            **common)))
    for a, b in zip(empty.samples, plain.samples):
        np.testing.assert_array_equal(a.position, b.position)
        assert a.ledger == b.ledger
    assert empty.images.tolist() == [[0, 0], [0, 0]]


# ---------------------------------------------------------------- validation

GRADING = {"kind": "grading", "material": "glass", "seed": 1, "box": [0, 0, 0.05, 0.05],
           "curve": [[0.01, 0], [0.02, 100]]}
ONE = [{"x": 0.03, "y": 0.03, "radius": R}]

BAD = [
    (disc_scene(ONE, [0, 1]), r"^periodic: must be an object"),
    (disc_scene(ONE, {"z": [0, 1]}), r"^periodic\.z: unknown key"),
    (disc_scene(ONE, {"x": [0, 1], "shear": 1}), r"^periodic\.shear: unknown key"),
    (disc_scene(ONE, {"x": [0]}), r"^periodic\.x: must be an array of 2 numbers"),
    (disc_scene(ONE, {"x": 0.06}), r"^periodic\.x: must be an array of 2 numbers"),
    (disc_scene(ONE, {"y": [0, "1"]}), r"^periodic\.y\[1\]: must be a number"),
    (disc_scene(ONE, {"x": [0, float("inf")]}), r"^periodic\.x\[1\]: must be a finite number"),
    (disc_scene(ONE, {"x": [0.06, 0.06]}), r"^periodic\.x: x1 must be > x0"),
    (disc_scene(ONE, {"y": [0.1, 0.0]}), r"^periodic\.y: y1 must be > y0"),
    # centres at t = 0 in [x0, x1): x1 itself is outside
    (disc_scene([{"x": 0.06, "y": 0.03, "radius": R}], {"x": [0, 0.06]}), r"^particles: disc 0: x = 0\.06 is outside"),
    (disc_scene([{"x": 0.03, "y": -1e-9, "radius": R}], {"y": [0, 0.06]}), r"^particles: disc 0: y = -1e-09"),
    (disc_scene(ONE + [{"x": 0.06, "y": 0.01, "radius": R, "motion": "fixed"}], {"x": [0, 0.06]}),
     r"^particles: disc 1: x = 0\.06 is outside"),  # driven discs too
    (make_scene(particles=[{"kind": "hexagonal", "material": "glass", "origin": [0.01, 0.01], "rows": 2,
                            "columns": 4, "radius": R}], periodic={"x": [0, 0.0699]}),
     r"^particles: disc 3: x = 0\.0699"),  # 0.01 + 0.02 * 3 = 0.06999999999999999
    # L >= 3 (2 R_max + skin)
    (disc_scene(ONE, {"x": [0, 0.0599]}), r"^periodic\.x: the period"),
    (disc_scene(ONE, {"y": [0, 0.06]}, neighbor={"skin": 1e-4}), r"^periodic\.y: the period"),
    (disc_scene(ONE + [{"x": 0.01, "y": 0.01, "radius": 0.0101}], {"x": [0, 0.06]}), r"^periodic\.x: the period"),
    (disc_scene(ONE + [{"x": 0.01, "y": 0.01, "radius": 0.0101, "motion": "fixed"}], {"x": [0, 0.06]}),
     r"^periodic\.x: the period"),  # R_max over every disc, driven ones included
    # refused combinations
    (disc_scene(ONE, {"x": [0, 0.06]}, guards={"outside": "remove", "domain": [0, 0, 1, 1]}),
     r'^periodic: periodic boundaries are refused with guards\.outside "remove"'),
    (disc_scene(ONE, {}, guards={"outside": "remove"}), r'^periodic: .*guards\.outside "remove"'),
    (make_scene(particles=[GRADING], periodic={"x": [0, 0.06]}), r"^periodic: .*grading groups"),
    (disc_scene(ONE, {"x": [0, 0.06]}, guards={"domain": [-1, -1, 1, 1]}), r"^periodic: guards\.domain may not"),
    (disc_scene(ONE, {"y": [0, 0.06]}, guards={"domain": [-1, -1, 1, 1]}), r"^periodic: guards\.domain may not"),
]


@pytest.mark.parametrize("raw, message", BAD)
def test_bad_periodic_scenes_are_refused_naming_the_field(raw, message):
    # Source: docs "Periodic boundaries", "Validation" (paths periodic.x / periodic.y / particles / periodic) and
    # docs/scene-format.md (strict objects, [lo, hi] of finite numbers, messages starting with the field's path).
    with pytest.raises(SceneError, match=message):
        load_scene(raw)


def test_limits_of_the_validation_are_accepted():
    # Source: docs "Periodic boundaries", "Validation": L >= 3 (2 R_max + skin) accepts equality; x0 itself is
    # inside [x0, x1); a driven disc counts like any other; random groups and walls are allowed.
    r = 1 / 128
    load_scene(disc_scene([{"x": 0, "y": 0, "radius": r}], {"x": [0, 6 * r], "y": [-3 * r, 3 * r]}))
    load_scene(disc_scene([{"x": 0, "y": 0, "radius": r}], {"x": [0, 6 * r + 3 * r / 4]}, neighbor={"skin": r / 4}))
    load_scene(disc_scene([{"x": 0.03, "y": 0, "radius": R, "motion": "fixed"}, {"x": 0.01, "y": 0.5, "radius": R}],
                          {"x": [0, 0.06]}, walls=[{"from": [-1, 0.4], "to": [1, 0.4], "material": "glass"}]))
    load_scene(make_scene(particles=[{"kind": "random", "material": "glass", "count": 4, "seed": 2,
                                      "box": [0, 0, 0.1, 0.1], "radius": [0.005, 0.01]}], periodic={"x": [0, 0.1]}))


FUZZ_BASE = disc_scene([{"x": 0.03, "y": 0.03, "radius": R, "vx": 1}, {"x": 0.01, "y": 0.05, "radius": R}],
                       {"x": [0, 0.06], "y": [0, 0.06]}, run={"steps": 3})


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from([("periodic",), ("periodic", "x"), ("periodic", "y"), ("periodic", "x", 0), ("periodic", "x", 1),
                        ("periodic", "y", 0), ("periodic", "z")]),
       st.none() | st.booleans() | st.floats(allow_nan=True, allow_infinity=True) | st.integers()
       | st.text(max_size=4) | st.lists(st.floats(allow_nan=False, allow_infinity=False, width=64), max_size=3)
       | st.dictionaries(st.sampled_from(["x", "y", "z"]), st.lists(st.floats(-1, 1), max_size=3), max_size=3))
def test_hostile_periodic_values_give_a_scene_or_a_scene_error(path, value):
    # Source: docs/scene-format.md ("Every object is strict", every number finite) and docs "Periodic boundaries",
    # "Validation": whatever is put at `periodic`, the loader answers with a scene (and the scene runs) or a SceneError
    # naming a field; nothing else is raised.
    raw = json.loads(json.dumps(FUZZ_BASE))
    target = raw
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    try:
        scene = load_scene(raw)
    except SceneError as error:
        assert str(error).split(":")[0] in ("periodic", "periodic.x", "periodic.y", "periodic.z", "particles",
                                            "periodic.x[0]", "periodic.x[1]", "periodic.y[0]", "periodic.y[1]")
        return
    run_scene(scene)
