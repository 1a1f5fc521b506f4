"""Parameters per contact type (`contactTypes.discDisc` / `.discWall`; docs/model-decisions.md "Contacts", the bullet
"Per contact type"; physics.md "a scene may instead give K_n, K_s per contact type"): settled overlaps against load /
K_n of the type, the critical time step and its damping factor, the friction of a type, contact bonds, Burgers pairs
and the loader's checks."""
from __future__ import annotations

import copy
import math
from dataclasses import replace

import numpy as np
import pytest

from ref_helpers import GLASS, make_scene
from reference.bonds import bond_forces
from reference.contacts import find_contacts
from reference.laws import damping_ratio_from_restitution
from reference.run import run_scene
from reference.scene import SceneError, load_scene
from reference.forces import contact_forces
from reference.step import initial_state

R = 0.01
MASS = 2500 * math.pi * R * R  # the `disc` mass model, thickness 1
G = 9.81
FLOOR = [{"from": [-1, 0], "to": [1, 0], "material": "glass"}]


def material(**extra):
    out = copy.deepcopy(GLASS)
    out.update(extra)
    return out


def test_settled_overlaps_are_the_load_over_the_stiffness_of_the_type():
    # Source: statics. Two equal discs stacked on a floor (centres on one vertical line, so every force is vertical):
    # the upper contact carries m g, the floor 2 m g; at rest delta = load / K_n with K_n the type's
    # (discDisc 2e5, discWall 8e5 N/m), not the materials' series value 5e5. Local damping (alpha = 0.7) settles the
    # stack; the residual motion after 3000 steps is far below the tolerance (checked by the ratio).
    raw = make_scene(
        gravity=[0, -G], contactModel={"tangential": "coulomb", "localDamping": 0.7},
        contactTypes={"discDisc": {"normalStiffness": 2e5, "shearStiffness": 1e5},
                      "discWall": {"normalStiffness": 8e5}},
        particles=[{"kind": "list", "material": "glass", "discs": [
            {"x": 0, "y": R, "radius": R}, {"x": 0, "y": 3 * R, "radius": R}]}],
        walls=FLOOR)
    scene = load_scene(raw)
    result = run_scene(scene, steps=3000, every=1000)
    last = result.samples[-1]
    assert last.ratio < 1e-8
    floor_overlap = R - last.position[0, 1]
    pair_overlap = 2 * R - (last.position[1, 1] - last.position[0, 1])
    assert pair_overlap == pytest.approx(MASS * G / 2e5, rel=1e-6)
    assert floor_overlap == pytest.approx(2 * MASS * G / 8e5, rel=1e-6)
    # the floor carries the weight of both
    assert -last.wall_force[0, 1] == pytest.approx(2 * MASS * G, rel=1e-6)


def test_contacts_take_the_values_of_their_type():
    # Source: docs "Contacts", "Per contact type": a value given replaces, for every contact of that type, the one the
    # materials give (series stiffness, min friction, min restitution); the others keep the materials'.
    materials = {"glass": material(), "steel": material(normalStiffness=3e6, shearStiffness=2e6, friction=0.2,
                                                        restitution=0.6)}
    raw = make_scene(
        materials=materials, contactModel={"tangential": "coulomb", "damping": "viscous"},
        contactTypes={"discDisc": {"shearStiffness": 1.5e5, "restitution": 0.9}, "discWall": {"friction": 0.05}},
        particles=[{"kind": "list", "material": "glass", "discs": [
            {"x": 0, "y": 0.0099, "radius": R}, {"x": 0.0199, "y": 0.0099, "radius": R, "material": "steel"}]}],
        walls=[{"from": [-1, 0], "to": [1, 0], "material": "steel"}], timeStep={"mode": "fixed", "dt": 1e-5})
    scene = load_scene(raw)
    contacts = find_contacts(scene, scene.position0, scene.wall_from0, scene.wall_to0)
    assert contacts.pair_count == 1 and contacts.count == 3
    # disc pair: K_n the series value 1e6*3e6/4e6 (not given), K_s the type's, mu the min (0.2), e the type's
    assert contacts.kn[0] == pytest.approx(7.5e5, rel=1e-15)
    assert contacts.ks[0] == 1.5e5 and contacts.friction[0] == 0.2 and contacts.restitution[0] == 0.9
    # disc-wall: glass-steel and steel-steel, series stiffnesses, the type's friction, min restitution
    assert list(contacts.kn[1:]) == pytest.approx([7.5e5, 1.5e6], rel=1e-15)
    assert list(contacts.ks[1:]) == pytest.approx([5e5 * 2e6 / 2.5e6, 1e6], rel=1e-15)
    assert list(contacts.friction[1:]) == [0.05, 0.05]
    assert list(contacts.restitution[1:]) == [0.6, 0.6]
    # the damping ratio follows that restitution: c_n = 2 beta(e) sqrt(K_n m) (a contact at rest: F_n = K_n delta;
    # move disc 1 to check the dashpot)
    state = initial_state(scene)
    velocity = state.velocity.copy()
    velocity[1] = [0.1, 0.0]
    forces = contact_forces(scene, replace(state, velocity=velocity), contacts)
    mass = 1 / (2 / MASS)
    cn = 2 * float(damping_ratio_from_restitution(0.9)) * math.sqrt(7.5e5 * mass)
    assert forces.normal_force[0] == pytest.approx(7.5e5 * contacts.overlap[0] - cn * 0.1, rel=1e-12)


def test_critical_time_step_reads_the_type_values():
    # Source: docs "Contacts", "Per contact type": the critical time step reads the contact's own values, a lone disc's
    # candidates too (a like disc with discDisc, each wall material with discWall); docs "Critical time step":
    # dt_crit = min(sqrt(m/k_tran), sqrt(I/k_rot)) with k_tran = K_n + K_s, k_rot = K_s R^2 per contact.
    inertia = MASS * R * R / 2
    types = {"discDisc": {"normalStiffness": 4e6, "shearStiffness": 1e6}, "discWall": {"normalStiffness": 2e5}}
    # (a) two discs in contact, no walls: each has one contact of the type
    pair = load_scene(make_scene(contactModel={"tangential": "coulomb"}, contactTypes=types,
                                 particles=[{"kind": "list", "material": "glass", "discs": [
                                     {"x": 0, "y": 0, "radius": R}, {"x": 0.0199, "y": 0, "radius": R}]}]))
    expected = min(math.sqrt(MASS / (4e6 + 1e6)), math.sqrt(inertia / (1e6 * R * R)))
    assert pair.dt_critical0 == pytest.approx(expected, rel=1e-14)
    # (b) a lone disc above a floor: like disc 4e6 + 1e6 against the wall 2e5 + 2.5e5 (K_s of the materials): the
    # like disc is the stiffest
    lone = load_scene(make_scene(contactModel={"tangential": "coulomb"}, contactTypes=types, walls=FLOOR,
                                 particles=[{"kind": "list", "material": "glass", "discs": [
                                     {"x": 0, "y": 0.5, "radius": R}]}]))
    assert lone.dt_critical0 == pytest.approx(expected, rel=1e-14)
    # (c) the same with a soft disc-disc type: now the wall candidate (discWall) is the stiffest
    soft = {"discDisc": {"normalStiffness": 1e4, "shearStiffness": 1e4}, "discWall": {"normalStiffness": 9e6}}
    lone = load_scene(make_scene(contactModel={"tangential": "coulomb"}, contactTypes=soft, walls=FLOOR,
                                 particles=[{"kind": "list", "material": "glass", "discs": [
                                     {"x": 0, "y": 0.5, "radius": R}]}]))
    expected = min(math.sqrt(MASS / (9e6 + 2.5e5)), math.sqrt(inertia / (2.5e5 * R * R)))
    assert lone.dt_critical0 == pytest.approx(expected, rel=1e-14)


def test_damping_factor_takes_the_largest_beta_of_either_type():
    # Source: docs "Contacts", "Per contact type": "the damping factor the largest beta of either type"; docs
    # "Critical time step": the factor sqrt(1 + beta^2) - beta, a type without a given restitution taking the largest
    # pair value beta(min(e_a, e_b)) over the scene's materials (here glass 0.8 and an unused material 0.4).
    materials = {"glass": material(restitution=0.8), "soft": material(restitution=0.4)}

    def dt(types):
        scene = load_scene(make_scene(materials=materials, contactModel={"damping": "viscous"}, contactTypes=types,
                                      walls=FLOOR, particles=[{"kind": "list", "material": "glass", "discs": [
                                          {"x": 0, "y": 0.5, "radius": R}]}]))
        return scene.dt_critical0

    def factor(e):
        beta = float(damping_ratio_from_restitution(e))
        return math.sqrt(1 + beta * beta) - beta

    undamped = math.sqrt(MASS / 5e5)  # like disc and floor alike: 5e5 (tangential none)
    assert dt({}) == pytest.approx(undamped * factor(0.4), rel=1e-14)
    # one type given: the other still takes the materials' largest value
    assert dt({"discDisc": {"restitution": 0.95}}) == pytest.approx(undamped * factor(0.4), rel=1e-14)
    # both given: the larger beta of the two (smaller e)
    assert dt({"discDisc": {"restitution": 0.95}, "discWall": {"restitution": 0.7}}) == pytest.approx(
        undamped * factor(0.7), rel=1e-14)
    assert dt({"discDisc": {"restitution": 0.3}, "discWall": {"restitution": 0.7}}) == pytest.approx(
        undamped * factor(0.3), rel=1e-14)


def test_friction_of_the_disc_wall_type_sets_the_sliding_deceleration():
    # Source: Coulomb's law with the type's mu = 0.1 (the materials' 0.5 would give five times as much): a disc sliding
    # on a floor (no spin at first) decelerates at mu g while it slides; friction spins it up at
    # dw/dt = mu m g R / I = 2 mu g / R, and it rolls (v = w R) at t* = v0 / (3 mu g), with v = v0/3.
    v0, mu = 0.3, 0.1
    raw = make_scene(gravity=[0, -G], contactModel={"tangential": "coulomb"},
                     contactTypes={"discWall": {"friction": mu}},
                     particles=[{"kind": "list", "material": "glass", "discs": [
                         {"x": 0, "y": R - MASS * G / 5e5, "radius": R, "vx": v0}]}],
                     walls=FLOOR, timeStep={"mode": "fixed", "dt": 2e-5})
    scene = load_scene(raw)
    result = run_scene(scene, steps=1000, every=50)
    for sample in result.samples[2:]:
        t = sample.time
        assert t < v0 / (3 * mu * G)  # still sliding (0.102 s) over the 0.02 s run
        # the normal force oscillates a little about m g (the disc starts at the static overlap but its weight is
        # taken up by the spring with a step's delay), hence 1e-3
        assert sample.velocity[0, 0] == pytest.approx(v0 - mu * G * t, rel=1e-3)
        assert -sample.spin[0] * R == pytest.approx(2 * mu * G * t, rel=1e-2)


def test_contact_bonds_follow_the_disc_disc_type():
    # Source: docs "Contacts", "Per contact type": the contact bonds' K_n, K_s are the disc-disc contact's, so they
    # follow discDisc; docs "Bonds": F_el = K_n (delta - delta_0) (no clip), applied shear F_s - c_s v_s.
    raw = make_scene(contactModel={"tangential": "coulomb"},
                     contactTypes={"discDisc": {"normalStiffness": 3e6, "shearStiffness": 7e5}},
                     particles=[{"kind": "list", "material": "glass", "discs": [
                         {"x": 0, "y": 0, "radius": R}, {"x": 0.0199, "y": 0, "radius": R, "vy": 0.1}]}],
                     bonds=[{"kind": "contact", "gap": 0, "normalStrength": 1e9, "shearStrength": 1e9}],
                     timeStep={"mode": "fixed", "dt": 1e-5})
    scene = load_scene(raw)
    bonds = bond_forces(scene, initial_state(scene))
    delta = 2 * R - 0.0199
    # force on j = F_n n + F_s t with n = +x, t = +y; F_s = -K_s v_s dt, v_s = 0.1
    np.testing.assert_allclose(bonds.force[0], [3e6 * delta, -7e5 * 0.1 * 1e-5], rtol=1e-9)


def test_burgers_pairs_keep_their_own_parameters():
    # Source: docs "Contacts", "Per contact type": the stiffnesses "do not change Burgers pairs"; docs/scene-format.md:
    # "Burgers pairs keep their own parameters". The friction of the type is the contact's mu, Burgers or not (a
    # reading of ours, shared by the TypeScript engine in tests/crosscheck/scenes/burgers-mix.json).
    burgers = {"normal": {"maxwellStiffness": 2e6, "maxwellViscosity": 1e4, "kelvinStiffness": 1e6,
                          "kelvinViscosity": 1e3},
               "shear": {"maxwellStiffness": 9e5, "maxwellViscosity": 1e4, "kelvinStiffness": 1e6,
                         "kelvinViscosity": 1e3}}
    raw = make_scene(materials={"glass": dict(material(), burgers=burgers)}, contactModel={"tangential": "coulomb"},
                     contactTypes={"discWall": {"normalStiffness": 1e7, "shearStiffness": 1e7, "friction": 0.05}},
                     particles=[{"kind": "list", "material": "glass", "discs": [{"x": 0, "y": 0.0099, "radius": R}]}],
                     walls=FLOOR)
    scene = load_scene(raw)
    contacts = find_contacts(scene, scene.position0, scene.wall_from0, scene.wall_to0)
    assert contacts.burgers[0] and contacts.kn[0] == 2e6 and contacts.ks[0] == 9e5
    assert contacts.friction[0] == 0.05
    inertia = MASS * R * R / 2
    assert scene.dt_critical0 == pytest.approx(min(math.sqrt(MASS / 2.9e6), math.sqrt(inertia / (9e5 * R * R))),
                                               rel=1e-14)


def test_hertz_takes_friction_and_restitution_of_a_type():
    # Source: docs "Contacts", "Per contact type": only the stiffnesses need the linear law
    hertz = material(shearModulus=1e8, poissonRatio=0.3)
    scene = load_scene(make_scene(materials={"glass": hertz}, contactModel={"normal": "hertz", "tangential": "coulomb"},
                                  contactTypes={"discDisc": {"friction": 0.11, "restitution": 0.5}},
                                  particles=[{"kind": "list", "material": "glass", "discs": [
                                      {"x": 0, "y": 0, "radius": R}, {"x": 0.0199, "y": 0, "radius": R}]}]))
    contacts = find_contacts(scene, scene.position0, scene.wall_from0, scene.wall_to0)
    assert contacts.friction[0] == 0.11 and contacts.restitution[0] == 0.5


@pytest.mark.parametrize("types, contact_model, field", [
    ({"discDisc": {"normalStiffness": 1e6}}, {"normal": "hertz"}, "contactTypes.discDisc.normalStiffness"),
    ({"discWall": {"shearStiffness": 1e6}}, {"normal": "hertz"}, "contactTypes.discWall.shearStiffness"),
    ({"discWall": {"normalStiffness": 0}}, {}, "contactTypes.discWall.normalStiffness"),
    ({"discDisc": {"friction": -0.1}}, {}, "contactTypes.discDisc.friction"),
    ({"discDisc": {"restitution": 0}}, {}, "contactTypes.discDisc.restitution"),
    ({"discDisc": {"restitution": 1.5}}, {}, "contactTypes.discDisc.restitution"),
    ({"discDisc": {"normalStiffness": 2e100}}, {}, "contactTypes.discDisc.normalStiffness"),
    ({"discDisc": {"damping": 1}}, {}, "contactTypes.discDisc.damping"),
    ({"wallWall": {}}, {}, "contactTypes.wallWall"),
    ([], {}, "contactTypes"),
])
def test_bad_contact_types_name_the_field(types, contact_model, field):
    # Source: docs "Contacts", "Per contact type" (stiffnesses refused with Hertz); docs/scene-format.md (strict
    # objects, ranges of the material keys, magnitudes at most 1e100)
    materials = {"glass": material(shearModulus=1e8, poissonRatio=0.3)}
    with pytest.raises(SceneError, match="^" + field.replace(".", r"\.") + ": "):
        load_scene(make_scene(materials=materials, contactModel=contact_model, contactTypes=types))
