"""Servo-controlled walls (docs/model-decisions.md "Servo-controlled walls"; docs/scene-format.md "Walls")."""
import math

import numpy as np
import pytest

from ref_helpers import make_scene
from reference.scene import SceneError, load_scene
from reference.step import initial_state, step
from reference.walls import servo_stress, wall_geometry

SERVO = {"stress": 2000, "gain": 1e-5, "maxSpeed": 0.005}
LID = {"from": [1, 1], "to": [0, 1], "material": "glass", "servo": SERVO}  # from right to left: normal points down


def servo_scene(wall):
    return make_scene(walls=[wall])


# ------------------------------------------------------------------ loader

@pytest.mark.parametrize("servo, message", [
    ({**SERVO, "colour": 1}, "walls[0].servo.colour: unknown key"),
    ({"gain": 1, "maxSpeed": 1}, "walls[0].servo.stress: is required"),
    ({"stress": 1, "maxSpeed": 1}, "walls[0].servo.gain: is required"),
    ({"stress": 1, "gain": 1}, "walls[0].servo.maxSpeed: is required"),
    ({**SERVO, "stress": 0}, "walls[0].servo.stress: must be > 0"),
    ({**SERVO, "gain": -1e-6}, "walls[0].servo.gain: must be > 0"),
    ({**SERVO, "maxSpeed": 0}, "walls[0].servo.maxSpeed: must be > 0"),
    ({**SERVO, "maxSpeed": 1e-200}, "walls[0].servo.maxSpeed: must be >= 1e-100"),
    ({**SERVO, "stress": 1e101}, "walls[0].servo.stress: must be within"),
    ({**SERVO, "gain": "1"}, "walls[0].servo.gain: must be a number"),
    ({**SERVO, "gain": True}, "walls[0].servo.gain: must be a number"),
    ([1, 2, 3], "walls[0].servo: must be an object"),
])
def test_bad_servo_is_refused(servo, message):
    with pytest.raises(SceneError) as error:
        load_scene(servo_scene({**LID, "servo": servo}))
    assert message in str(error.value)


def test_servo_wall_may_not_spin():
    with pytest.raises(SceneError) as error:
        load_scene(servo_scene({**LID, "spin": 0.5}))
    assert str(error.value).startswith("walls[0].spin:") and "servo wall may not spin" in str(error.value)


def test_servo_loaded():
    scene = load_scene(make_scene(walls=[{"from": [0, -1], "to": [1, -1], "material": "glass"},
                                         {**LID, "spin": 0, "velocity": [0, -0.01]}]))
    assert scene.wall_servo.tolist() == [False, True]
    assert scene.wall_servo_stress[1] == 2000 and scene.wall_servo_gain[1] == 1e-5
    assert scene.wall_servo_max_speed[1] == 0.005
    assert initial_state(scene).wall_velocity.tolist() == [[0, 0], [0, -0.01]]
    plain = load_scene(make_scene(walls=[{"from": [0, -1], "to": [1, -1], "material": "glass"}]))
    assert plain.wall_servo is None and initial_state(plain).wall_velocity is None


# ------------------------------------------------------------------ one step, by hand

def test_step_zero_forces_use_initial_velocity_then_servo_velocity_moves_and_works():
    # A disc just touching the lid (zero overlap, exact in binary) with viscous damping: the normal force at step 0 is only the
    # dashpot's c_n |v_n|, nonzero because the contact uses the lid's initial velocity (0, -0.01) m/s. The servo
    # velocity comes from that force, and it (not the initial one) moves the lid and books the boundary work.
    raw = make_scene(
        materials={"glass": {"density": 2500, "normalStiffness": 1e6, "shearStiffness": 5e5, "friction": 0.5,
                             "restitution": 0.5}},
        contactModel={"damping": "viscous"},
        particles=[{"kind": "list", "material": "glass", "discs": [{"x": 0.5, "y": 0.75, "radius": 0.25}]}],
        walls=[{"from": [1, 1], "to": [0, 1], "material": "glass", "velocity": [0, -0.01],
                "servo": {"stress": 200, "gain": 1e-3, "maxSpeed": 1}},
               {"from": [0, -1], "to": [1, -1], "material": "glass", "velocity": [0.2, 0]}],
        thickness=0.5, timeStep={"mode": "fixed", "dt": 1e-4})
    scene = load_scene(raw)
    state0 = initial_state(scene)
    state1, result0 = step(scene, state0)
    force = result0.wall_force[0]
    assert force[1] > 0 and force[0] == 0  # pushed up by the disc: only the dashpot of the approach
    sigma = -(force @ np.array([0.0, -1.0])) / (1.0 * 0.5)
    assert sigma == servo_stress(scene, state0.wall_from, state0.wall_to, result0.wall_force)[0]
    speed = min(max(1e-3 * (200 - sigma), -1), 1)
    assert 0 < speed < 1 and abs(speed - 0.01) > 1e-3  # below the target: it advances, not at its initial speed
    v = np.array([0.0, -speed])
    assert np.allclose(state1.wall_velocity[0], v, rtol=1e-15, atol=0)
    assert np.allclose(state1.wall_from[0], [1, 1 - speed * 1e-4], rtol=0, atol=1e-16)
    assert np.allclose(state1.wall_to[0], [0, 1 - speed * 1e-4], rtol=0, atol=1e-16)
    assert np.allclose(state1.wall_pivot[0], [0.5, 1 - speed * 1e-4], rtol=0, atol=1e-16)
    # the other wall keeps its exact rigid motion and its scene velocity
    exact_from, exact_to, exact_pivot = wall_geometry(scene, 1e-4)
    assert state1.wall_from[1].tolist() == exact_from[1].tolist() and state1.wall_to[1].tolist() == exact_to[1].tolist()
    assert state1.wall_velocity[1].tolist() == [0.2, 0]
    # boundary work of step 0: (-force on the wall) . v dt, with the servo velocity
    _, result1 = step(scene, state1)
    assert math.isclose(result1.ledger.boundary_work, -(force @ v) * 1e-4, rel_tol=1e-12)


# ------------------------------------------------------------------ a lid pressing a packing

R = 0.01
TARGET = 2000.0  # Pa; with L = 0.12 m, t = 1 m: 240 N on the lid, 40 N per column (overlaps ~ 1 % of R)
MAX_SPEED = 0.005


def lid_scene():
    top = 12 * R  # the lid starts touching the top row
    return load_scene(make_scene(
        materials={"glass": {"density": 2500, "normalStiffness": 1e6, "shearStiffness": 5e5, "friction": 0.5,
                             "restitution": 0.5}},
        contactModel={"localDamping": 0.7},
        particles=[{"kind": "square", "material": "glass", "origin": [R, R], "rows": 6, "columns": 6, "radius": R}],
        walls=[{"from": [0, 0], "to": [12 * R, 0], "material": "glass"},
               {"from": [0, 0.2], "to": [0, 0], "material": "glass"},
               {"from": [12 * R, 0], "to": [12 * R, 0.2], "material": "glass"},
               {"from": [12 * R, top], "to": [0, top], "material": "glass",
                "servo": {"stress": TARGET, "gain": 1e-5, "maxSpeed": MAX_SPEED}}],
        timeStep={"mode": "auto", "fraction": 0.5}))


def test_servo_lid_reaches_and_holds_the_target_stress():
    # The servo law's only rest point is sigma = s (v = G (s - sigma) = 0). With G = 1e-5 m/s/Pa and a packing of
    # stress stiffness ~ 3.6e6 Pa/m (6 columns of 7 springs of 5e5 N/m, over L = 0.12 m), sigma relaxes to s at a
    # rate ~ G 3.6e6 ~ 36/s, slow beside the columns' lowest mode (~ 130 rad/s), and local damping removes the
    # discs' oscillation; after ~ 0.5 s (1600 steps of ~ 3.1e-4 s, ~ 18 relaxation times) the error is tiny, so a
    # mean over the last quarter within 1 % of s is a loose bound (measured ~ 1e-6 relative).
    scene = lid_scene()
    state = initial_state(scene)
    sigma, speed = [], []
    steps = 1600
    for _ in range(steps):
        before = state
        state, result = step(scene, state)
        sigma.append(servo_stress(scene, before.wall_from, before.wall_to, result.wall_force)[3])
        v = state.wall_velocity[3]
        assert v[0] == 0  # it moves along its normal (0, -1) only
        speed.append(math.hypot(v[0], v[1]))
    sigma, speed = np.array(sigma), np.array(speed)
    assert speed.max() <= MAX_SPEED
    assert speed[0] == MAX_SPEED  # it starts clamped (G s = 0.02 m/s > maxSpeed)
    mean = sigma[-steps // 4:].mean()
    assert abs(mean / TARGET - 1) < 0.01, mean
    # the lid stays horizontal, the fixed walls where they were
    assert state.wall_from[3, 1] == state.wall_to[3, 1] == state.wall_pivot[3, 1] < 12 * R
    assert state.wall_from[:3].tolist() == scene.wall_from0[:3].tolist()
    # the ledger still balances: residual small beside the work the lid did
    ledger = result.ledger
    assert ledger.boundary_work > 0 and abs(ledger.residual) < 0.01 * ledger.boundary_work
