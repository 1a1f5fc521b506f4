"""Rolling resistance (`contactModel.rolling: "linear"`, PFC's rrlinear; docs/model-decisions.md "Rolling
resistance"): kernels by hand, the moment's signs, history, ledger, critical time step, loader, and a disc rolling
to rest on a floor against the closed form."""
from __future__ import annotations

import copy
from dataclasses import replace

import numpy as np
import pytest

from ref_helpers import GLASS, make_scene
from reference.contacts import find_contacts
from reference.forces import contact_forces, sum_loads
from reference.history import new_history
from reference.laws import rolling_linear, rolling_radius, rolling_stiffness, rolling_wall_radius
from reference.ledger import step_work
from reference.rolling import rolling_parameters
from reference.scene import SceneError, load_scene
from reference.step import initial_state, step

COULOMB_ROLLING = {"tangential": "coulomb", "rolling": "linear"}


def _material(**extra):
    material = copy.deepcopy(GLASS)
    material.update(extra)
    return material


def _pair_scene(rolling="linear", spin_j=10.0, mu_r=(0.1, 0.2), dt=1e-3):
    """Discs 0 and 1 (R = 0.01) overlapping by 1e-3 on the x axis, disc 1 spinning; no gravity, fixed dt."""
    return load_scene(make_scene(
        materials={"a": _material(rollingFriction=mu_r[0]), "b": _material(rollingFriction=mu_r[1])},
        contactModel={"tangential": "coulomb", "rolling": rolling},
        particles=[{"kind": "list", "material": "a", "discs": [
            {"x": 0, "y": 0, "radius": 0.01},
            {"x": 0.019, "y": 0, "radius": 0.01, "spin": spin_j, "material": "b"}]}],
        timeStep={"mode": "fixed", "dt": dt, "aboveCritical": "warn"}))


def _forces(scene, state=None):
    state = state or initial_state(scene)
    contacts = find_contacts(scene, state.position, state.wall_from, state.wall_to)
    forces = contact_forces(scene, state, contacts)
    return state, contacts, forces, sum_loads(scene, state, forces)


# ---------------------------------------------------------------- kernels by hand

def test_radius_stiffness_and_cap_by_hand():
    assert rolling_radius(0.01, 0.03) == pytest.approx(0.0075, rel=1e-15)
    assert rolling_radius(0.01, 0.01) == pytest.approx(0.005, rel=1e-15)
    assert rolling_wall_radius(0.02) == 0.02
    assert rolling_stiffness(2.5e5, 0.005) == pytest.approx(6.25, rel=1e-15)
    # sticking: M* = M_old - k_r dtheta within the cap
    moment, slipping, trial = rolling_linear(np.array([0.1]), np.array([0.01]), np.array([6.25]),
                                             np.array([0.25]))
    assert trial[0] == pytest.approx(0.1 - 0.0625) and moment[0] == trial[0] and not slipping[0]
    # slipping, either sign: M = sign(M*) cap
    moment, slipping, trial = rolling_linear(np.array([0.0, 0.0]), np.array([0.1, -0.1]),
                                             np.array([6.25, 6.25]), np.array([0.25, 0.25]))
    assert list(trial) == pytest.approx([-0.625, 0.625])
    assert list(moment) == [-0.25, 0.25] and slipping.all()
    # zero cap (mu_r = 0 or no overlap): no moment at all
    moment, slipping, _ = rolling_linear(np.array([0.0]), np.array([0.01]), np.array([6.25]), np.array([0.0]))
    assert moment[0] == 0.0


def test_pair_contact_sticking_min_mu_r_and_moment_signs():
    """K_n = 5e5, K_s = 2.5e5 (series), delta = 1e-3, Rbar = 0.005: k_r = 6.25, cap = min(0.1, 0.2) Rbar K_n delta
    = 0.25 N m; w_j = 10, dt = 1e-3: M = -0.0625 (sticking). The moment is +M on j, -M on i."""
    scene = _pair_scene()
    _, contacts, forces, loads = _forces(scene)
    mu_r, rbar = rolling_parameters(scene, contacts)
    assert mu_r[0] == 0.1 and rbar[0] == pytest.approx(0.005, rel=1e-15)
    assert forces.rolling_stiffness[0] == pytest.approx(6.25, rel=1e-12)
    assert forces.rolling_moment[0] == pytest.approx(-0.0625, rel=1e-12)
    assert not forces.rolling_slipping[0]
    plain = replace(scene, rolling="none")
    _, _, plain_forces, plain_loads = _forces(plain)
    np.testing.assert_array_equal(forces.force, plain_forces.force)  # forces unchanged
    np.testing.assert_array_equal(loads.force, plain_loads.force)
    moment = forces.rolling_moment[0]
    assert loads.moment[1] - plain_loads.moment[1] == pytest.approx(moment, rel=1e-9)  # +M on j
    assert loads.moment[0] - plain_loads.moment[0] == pytest.approx(-moment, rel=1e-9)  # -M on i
    assert plain_forces.rolling_moment is None


def test_pair_contact_slipping_and_ledger():
    """w_j = 100: k_r dtheta = 0.625 > cap 0.25: M = -0.25, rolling slip |M| |M* - M| / k_r = 0.015 J,
    rolling strain M^2 / (2 k_r) = 0.005 J."""
    scene = _pair_scene(spin_j=100.0)
    state, contacts, forces, loads = _forces(scene)
    assert forces.rolling_slipping[0] and forces.rolling_moment[0] == pytest.approx(-0.25, rel=1e-12)
    assert forces.rolling_trial[0] == pytest.approx(-0.625, rel=1e-12)
    zeros2, zeros = np.zeros((2, 2)), np.zeros(2)
    work = step_work(scene, forces, zeros2, zeros, state.velocity, state.spin, state.dt)
    plain = replace(scene, rolling="none")
    _, _, plain_forces, _ = _forces(plain)
    plain_work = step_work(plain, plain_forces, zeros2, zeros, state.velocity, state.spin, state.dt)
    assert work.slip - plain_work.slip == pytest.approx(0.015, rel=1e-9)
    _, first = step(scene, state)
    _, plain_first = step(plain, initial_state(plain))
    assert first.ledger.strain - plain_first.ledger.strain == pytest.approx(0.005, rel=1e-9)


def test_history_is_carried_and_forgotten():
    scene = _pair_scene(dt=1e-5)
    state, contacts, forces, _ = _forces(scene)
    history = new_history(scene, forces)
    assert history.pair_rolling[0] == forces.rolling_moment[0]
    # the next step starts from the stored moment: M2 = M1 - k_r (w_j - w_i) dt (spins as integrated)
    state1, _ = step(scene, state)
    _, contacts1, forces1, _ = _forces(scene, state1)
    expected = forces.rolling_moment[0] - forces1.rolling_stiffness[0] * (state1.spin[1] - state1.spin[0]) * state1.dt
    assert forces1.rolling_moment[0] == pytest.approx(expected, rel=1e-12)
    # an opened contact is forgotten: moved apart and back, it starts at 0
    apart = replace(state1, position=state1.position + np.array([[0.0, 0.0], [0.01, 0.0]]))
    state2, _ = step(scene, apart)
    assert state2.history.pair_rolling.size == 0
    back = replace(state2, position=scene.position0.copy())
    _, _, forces3, _ = _forces(scene, back)
    assert forces3.rolling_moment[0] == pytest.approx(-forces3.rolling_stiffness[0]
                                                      * (back.spin[1] - back.spin[0]) * back.dt, rel=1e-12)


def test_spinning_wall_uses_its_spin_and_books_the_moment_work():
    """A disc at rest pressed 1e-4 into a wall spinning at w_w = 2: M = -k_r w_w dt (Rbar = R), boundary work
    gains -M w_w dt (the wall's moment +M times its spin)."""
    def scene_for(rolling):
        return load_scene(make_scene(
            materials={"glass": _material(rollingFriction=0.3)},
            contactModel={"tangential": "coulomb", "rolling": rolling},
            particles=[{"kind": "list", "material": "glass", "discs": [{"x": 0, "y": 0.0099, "radius": 0.01}]}],
            walls=[{"from": [-1, 0], "to": [1, 0], "material": "glass", "spin": 2.0, "pivot": [0, 0]}],
            timeStep={"mode": "fixed", "dt": 1e-4}))
    scene, plain = scene_for("linear"), scene_for("none")
    state, contacts, forces, loads = _forces(scene)
    kr = 2.5e5 * 0.01 ** 2
    assert forces.rolling_stiffness[0] == pytest.approx(kr, rel=1e-12)
    assert forces.rolling_moment[0] == pytest.approx(-kr * 2.0 * 1e-4, rel=1e-9)
    _, _, plain_forces, plain_loads = _forces(plain)
    assert loads.moment[0] - plain_loads.moment[0] == pytest.approx(-forces.rolling_moment[0], rel=1e-9)
    zeros2, zeros = np.zeros((1, 2)), np.zeros(1)
    work = step_work(scene, forces, zeros2, zeros, state.velocity, state.spin, state.dt)
    plain_work = step_work(plain, plain_forces, zeros2, zeros, state.velocity, state.spin, state.dt)
    assert work.boundary_work - plain_work.boundary_work == pytest.approx(
        -forces.rolling_moment[0] * 2.0 * 1e-4, rel=1e-9)


def test_hertz_rolling_stiffness_is_mindlin_ks():
    scene = load_scene(make_scene(
        materials={"h": {"density": 2500, "shearModulus": 1e8, "poissonRatio": 0.25, "friction": 0.5,
                         "rollingFriction": 0.1}},
        contactModel={"normal": "hertz", "tangential": "coulomb", "rolling": "linear"},
        particles=[{"kind": "list", "material": "h", "discs": [
            {"x": 0, "y": 0, "radius": 0.01}, {"x": 0.0199, "y": 0, "radius": 0.01, "spin": 5.0}]}],
        timeStep={"mode": "fixed", "dt": 1e-7}))
    _, contacts, forces, _ = _forces(scene)
    assert forces.rolling_stiffness[0] == pytest.approx(contacts.ks[0] * 0.005 ** 2, rel=1e-15)
    cap = 0.1 * 0.005 * contacts.elastic[0]
    expected = -forces.rolling_stiffness[0] * 5.0 * 1e-7
    assert abs(expected) < cap and forces.rolling_moment[0] == pytest.approx(expected, rel=1e-12)


# ---------------------------------------------------------------- critical time step

def test_critical_time_step_counts_k_r():
    """k_n = k_s = 1e6 per body: K_n = K_s = 5e5 for like discs (so k_tran = 1e6). Lone disc without rolling:
    sqrt(I/(K_s R^2)) = sqrt(m/(2 K_s)) = sqrt(m/1e6), as the translation; with rolling k_rot = K_s R^2 +
    K_s (R/2)^2 = 1.25 K_s R^2 and the rotation governs: sqrt(m/(2.5 K_s)) (I = m R^2 / 2)."""
    stiff = _material(shearStiffness=1e6)

    def scene_for(rolling, walls=(), discs=({"x": 0, "y": 0, "radius": 0.01},)):
        return load_scene(make_scene(materials={"glass": stiff},
                                     contactModel={"tangential": "coulomb", "rolling": rolling},
                                     particles=[{"kind": "list", "material": "glass", "discs": list(discs)}],
                                     walls=list(walls)))
    m = 2500 * np.pi * 0.01 ** 2
    ks = 5e5
    assert scene_for("none").dt_critical0 == pytest.approx(np.sqrt(m / 1e6), rel=1e-12)
    assert scene_for("linear").dt_critical0 == pytest.approx(np.sqrt(m / (2.5 * ks)), rel=1e-12)
    # a wall of the same material: K_s = 5e5, Rbar = R: k_rot = 2 K_s R^2 -> sqrt(m / (4 K_s))
    wall = {"from": [-1, -1], "to": [1, -1], "material": "glass"}
    assert scene_for("linear", [wall]).dt_critical0 == pytest.approx(np.sqrt(m / (4 * ks)), rel=1e-12)
    assert scene_for("none", [wall]).dt_critical0 == pytest.approx(np.sqrt(m / 1e6), rel=1e-12)
    # a contact: two touching discs, each k_rot = K_s R^2 + K_s (R/2)^2
    pair = ({"x": 0, "y": 0, "radius": 0.01}, {"x": 0.02, "y": 0, "radius": 0.01})
    assert scene_for("linear", discs=pair).dt_critical0 == pytest.approx(np.sqrt(m / (2.5 * ks)), rel=1e-12)
    assert scene_for("none", discs=pair).dt_critical0 == pytest.approx(np.sqrt(m / 1e6), rel=1e-12)


# ---------------------------------------------------------------- loader

def test_loader_rolling_needs_coulomb_and_non_negative_mu_r():
    with pytest.raises(SceneError, match=r"^contactModel\.rolling:"):
        load_scene(make_scene(contactModel={"rolling": "linear"}))  # tangential defaults to "none"
    with pytest.raises(SceneError, match=r"^contactModel\.rolling:"):
        load_scene(make_scene(contactModel={"tangential": "none", "rolling": "linear"}))
    with pytest.raises(SceneError, match=r"^contactModel\.rolling:"):
        load_scene(make_scene(contactModel={"tangential": "coulomb", "rolling": "quadratic"}))
    with pytest.raises(SceneError, match=r"^materials\.glass\.rollingFriction: must be >= 0"):
        load_scene(make_scene(materials={"glass": _material(rollingFriction=-0.1)}))
    with pytest.raises(SceneError, match=r"^materials\.glass\.rollingFriction:"):
        load_scene(make_scene(materials={"glass": _material(rollingFriction=1e101)}))
    with pytest.raises(SceneError, match=r"^materials\.glass\.rollingFriction:"):
        load_scene(make_scene(materials={"glass": _material(rollingFriction="0.1")}))
    scene = load_scene(make_scene(contactModel=COULOMB_ROLLING))
    assert scene.rolling == "linear" and scene.materials.rolling_friction[0] == 0.0
    assert load_scene(make_scene()).rolling == "none"


def test_rolling_none_ignores_rolling_friction():
    """rolling "none" (the default): a material's rollingFriction changes nothing, bit for bit."""
    def run(material):
        scene = load_scene(make_scene(
            gravity=[0, -9.81], materials={"glass": material}, contactModel={"tangential": "coulomb"},
            particles=[{"kind": "list", "material": "glass", "discs": [
                {"x": 0, "y": 0.0099, "radius": 0.01, "vx": 0.1, "spin": 3.0}]}],
            walls=[{"from": [-1, 0], "to": [1, 0], "material": "glass"}]))
        state = initial_state(scene)
        for _ in range(50):
            state, result = step(scene, state)
        return state, result
    a, ra = run(_material())
    b, rb = run(_material(rollingFriction=0.4))
    np.testing.assert_array_equal(a.position, b.position)
    np.testing.assert_array_equal(a.spin, b.spin)
    assert ra.ledger == rb.ledger and a.dt == b.dt


# ---------------------------------------------------------------- a disc rolling to rest

R, RHO, K, G, V0, MU, MU_R = 0.05, 1000.0, 1e8, 9.81, 0.5, 0.5, 0.05


def _rolling_disc(rolling: str):
    """A disc (disc mass model) rolling without slip on a floor: v0 = 0.5 m/s, spin -v0/R, placed at its resting
    overlap m g / K_n (no bounce), gravity, no damping of any kind but what the rolling law gives; per-body
    stiffnesses 1e8 (K_n = K_s = 5e7), dt = 0.8 dt_crit held."""
    m = RHO * np.pi * R * R
    delta = m * G / (K / 2)
    material = {"density": RHO, "normalStiffness": K, "shearStiffness": K, "friction": MU, "rollingFriction": MU_R}
    return load_scene({
        "version": 1, "name": "rolling-disc", "gravity": [0, -G], "materials": {"m": material},
        "contactModel": {"tangential": "coulomb", "rolling": rolling},
        "particles": [{"kind": "list", "material": "m", "discs": [
            {"x": 0, "y": R - delta, "radius": R, "vx": V0, "spin": -V0 / R}]}],
        "walls": [{"from": [-1, 0], "to": [3, 0], "material": "m"}],
        "timeStep": {"mode": "auto", "fraction": 0.8, "every": 1_000_000}})


def test_rolling_disc_stops_at_the_closed_form_distance():
    """Closed form (model-decisions): a = M R/(I + m R^2) with M = mu_r R m g -> a = 2/3 mu_r g, distance
    s = 3 v0^2 / (4 mu_r g) = 0.38226 m. Tolerance 1e-3 relative; the known departures are far smaller:
    the contact point sits at R - delta/2 from the centre (the friction's lever arm and the no-slip radius), which
    changes a by a factor ~ 1 + delta/(6 R) (5e-6 here); the rolling spring winds up over a roll of
    mu_r m g / K_s = 8e-8 m before the moment is fully mobilised (2e-7); and central differences with this dt are
    O(v0 dt / s) = 2e-4. Measured: s = 0.382217 m, -1.2e-4 of the closed form.
    'Stopped': the speed first falls below 1e-3 v0 there, and afterwards the disc stays put (within 1e-6 m over
    the next 0.15 s) with only the undamped elastic ringing of the shear and rolling springs left, of order
    (2/3) mu_r g sqrt(m / K_s) = 1.3e-4 m/s (2.6e-4 v0) per mode (measured peaks below 1e-3 v0)."""
    scene = _rolling_disc("linear")
    state = initial_state(scene)
    distance = 3 * V0 ** 2 / (4 * MU_R * G)
    stopped = None
    tail_speed = 0.0
    tail_x = []
    for _ in range(20_000):
        state, result = step(scene, state)
        speed = float(np.hypot(*result.velocity[0]))
        if stopped is None:
            if speed < 1e-3 * V0:
                stopped = result
        else:
            tail_speed = max(tail_speed, speed)
            tail_x.append(float(result.position[0, 0]))
            if result.time > stopped.time + 0.15:
                break
    assert stopped is not None, "the disc never stopped"
    measured = float(stopped.position[0, 0])
    assert measured == pytest.approx(distance, rel=1e-3)
    assert stopped.time == pytest.approx(V0 / (2 / 3 * MU_R * G), rel=2e-3)
    assert tail_speed < 1e-3 * V0
    assert max(abs(x - measured) for x in tail_x) < 1e-6
    # no sliding at the contact: the slip is the rolling slip, which took the whole kinetic energy
    m = scene.mass[0]
    assert result.ledger.slip == pytest.approx(0.75 * m * V0 ** 2, rel=1e-3)
    assert abs(result.ledger.residual) < 1e-3 * 0.75 * m * V0 ** 2


def test_rolling_disc_without_rolling_resistance_keeps_rolling():
    scene = _rolling_disc("none")
    state = initial_state(scene)
    for _ in range(2_000):
        state, result = step(scene, state)
    assert result.time > 0.3
    assert result.velocity[0, 0] == pytest.approx(V0, rel=1e-3)
    assert result.spin[0] * R == pytest.approx(-V0, rel=1e-3)
    assert result.position[0, 0] == pytest.approx(V0 * result.time, rel=1e-3)
