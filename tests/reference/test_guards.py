"""The reference's step guards and initial-overlap policy (docs/model-decisions.md "Guards"): a guard stops the
run before anything moves, names the disc, and the run keeps its samples."""
from __future__ import annotations

import math

import numpy as np
import pytest

from reference.run import run_scene
from reference.scene import SceneError, build_scene, load_scene, validate_scene
from reference.state import SimulationError
from reference.step import initial_state, step

from ref_helpers import make_scene

FLOOR = {"from": [-1, 0], "to": [1, 0], "material": "glass"}


def test_non_finite_velocity_is_caught_naming_the_disc():
    # Three discs apart (a NaN velocity in a contact would make the partner's force NaN too: 0 * NaN = NaN).
    scene = load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": [
        {"x": 0.1 * k, "y": 0, "radius": 0.01} for k in range(3)]}]))
    state = initial_state(scene)
    velocity = state.velocity.copy()
    velocity[1, 0] = np.nan
    from dataclasses import replace
    with pytest.raises(SimulationError) as stop:
        step(scene, replace(state, velocity=velocity))
    assert stop.value.kind == "non-finite" and stop.value.disc == 1


def test_deep_overlap_stops_the_run_and_keeps_the_samples():
    # 5 m/s into a floor, K = 5e5 N/m, m = 0.785 kg: peak overlap 5 sqrt(m/K) = 0.0063 m = 0.63 R > 0.5 R.
    scene = load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": [
        {"x": 0, "y": 0.01, "radius": 0.01, "vy": -5}]}], walls=[FLOOR],
        timeStep={"mode": "auto", "fraction": 0.05}, run={"steps": 5000}, record={"every": 10}))
    result = run_scene(scene)
    assert result.stopped_by == "guard"
    assert "guards.maxOverlap = 0.5" in result.error
    assert result.samples and result.samples[-1].step < result.steps + 1


def test_a_step_longer_than_max_travel_stops_at_once():
    # 60 m/s with dt = 1e-4 s moves 0.006 m = 0.6 R per step (> 0.5).
    scene = load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": [
        {"x": 0, "y": 0.5, "radius": 0.01, "vx": 60}]}], timeStep={"mode": "fixed", "dt": 1e-4}))
    with pytest.raises(SimulationError) as stop:
        step(scene, initial_state(scene))
    assert stop.value.kind == "travel" and stop.value.step == 0


def test_leaving_the_domain_stops_at_the_first_step_outside():
    scene = load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": [
        {"x": 0.9, "y": 0.5, "radius": 0.01, "vx": 1}]}], guards={"domain": [-1, -1, 1, 1]},
        timeStep={"mode": "fixed", "dt": 1e-4}, run={"steps": 20000}))
    result = run_scene(scene)
    assert result.stopped_by == "guard" and "left the domain" in result.error
    assert 1 < result.final_state.position[0, 0] <= 1 + 1e-4 + 1e-12


def test_shallow_initial_overlaps_are_not_warned_but_still_refused():
    # docs "Guards": up to 0.01 of the smaller radius an initial overlap is a settled assembly's contact
    discs = [{"x": 0, "y": 0, "radius": 0.01}, {"x": 0.01995, "y": 0, "radius": 0.01}]
    scene = load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": discs}]))
    assert not any("overlap" in w for w in scene.warnings)
    with pytest.raises(SceneError, match=r"1 overlap at t = 0"):
        load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": discs}],
                              guards={"initialOverlap": "error"}))


def test_settled_initial_overlaps_are_counted_never_warned():
    # docs "Guards": "settled" runs them as a settled assembly's contacts, however deep (here 0.5 R, which "allow"
    # warns of, as the next test checks)
    discs = [{"x": 0, "y": 0, "radius": 0.01}, {"x": 0.015, "y": 0, "radius": 0.01}]
    scene = load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": discs}],
                                  guards={"initialOverlap": "settled"}))
    assert not any("overlap" in w for w in scene.warnings)
    allowed = load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": discs}]))
    assert any(w.startswith("1 overlap at t = 0") for w in allowed.warnings)


def test_initial_overlaps_are_listed_or_refused():
    discs = [{"x": 0, "y": 0, "radius": 0.01}, {"x": 0.015, "y": 0, "radius": 0.01},
             {"x": 0.2, "y": 0, "radius": 0.01}, {"x": 0.22, "y": 0, "radius": 0.01}]  # the last two only touch
    scene = load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": discs}]))
    assert any(w.startswith("1 overlap at t = 0") for w in scene.warnings)
    with pytest.raises(SceneError, match=r"particles.*1 overlap at t = 0.*disc 0 and disc 1 by 0\.5"):
        load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": discs}],
                              guards={"initialOverlap": "error"}))


@pytest.mark.parametrize("guards, field", [
    ({"maxOverlap": 0}, "guards.maxOverlap"),
    ({"maxTravel": -1}, "guards.maxTravel"),
    ({"warnTravel": 0.6}, "guards.warnTravel"),
    ({"initialOverlap": "push"}, "guards.initialOverlap"),
    # docs "Relaxing initial overlaps" / public/scene.schema.json: relaxIterations an integer in [1, 1e6]
    ({"relaxIterations": 0}, "guards.relaxIterations"),
    ({"relaxIterations": 1.5}, "guards.relaxIterations"),
    ({"relaxIterations": 1_000_001}, "guards.relaxIterations"),
    ({"domain": [1, 0, 0, 1]}, "guards.domain"),
    ({"colour": 1}, "guards"),
])
def test_bad_guards_name_the_field(guards, field):
    with pytest.raises(SceneError, match=field.replace(".", r"\.")):
        load_scene(make_scene(guards=guards))


def test_damping_factor_in_the_critical_step():
    # e = 0.5: beta = 0.21545, factor sqrt(1 + beta^2) - beta = 0.80749; lone disc, K_n = 5e5 (like disc).
    glass = {"density": 2500, "normalStiffness": 1e6, "shearStiffness": 5e5, "friction": 0.5, "restitution": 0.5}
    scene = load_scene(make_scene(materials={"glass": glass}, contactModel={"damping": "viscous"}))
    beta = -math.log(0.5) / math.sqrt(math.log(0.5) ** 2 + math.pi ** 2)
    expected = math.sqrt(2500 * math.pi * 1e-4 / 5e5) * (math.sqrt(1 + beta * beta) - beta)
    assert abs(scene.dt_critical0 - expected) < 1e-13 * expected


@pytest.mark.parametrize("walls, message", [
    ([{"from": [0, 0], "to": [1e-200, 0], "material": "glass"}], r"walls\[0\].*at least 1e-40 m apart"),
    ([FLOOR, {"from": FLOOR["to"], "to": FLOOR["from"], "material": "glass"}], r"walls\[1\].*same segment as walls\[0\]"),
])
def test_degenerate_and_duplicate_walls_are_refused(walls, message):
    with pytest.raises(SceneError, match=message):
        load_scene(make_scene(walls=walls))


def test_outside_remove_takes_discs_out_and_books_their_energy():
    # A disc moving at 1 m/s from x = 0.5 leaves the domain [-1, 1] after 0.5 s (5,000 steps of 1e-4 s): removed
    # at the first step outside, with its kinetic energy 1/2 m v^2 = 0.3927 J (no gravity) booked as removed.
    scene = load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": [
        {"x": 0.5, "y": 0, "radius": 0.01, "vx": 1}, {"x": 0, "y": 0, "radius": 0.01}]}],
        guards={"domain": [-1, -1, 1, 1], "outside": "remove"}, timeStep={"mode": "fixed", "dt": 1e-4},
        run={"steps": 6000}, record={"every": 1000}))
    result = run_scene(scene)
    assert result.stopped_by == "steps"
    (disc, step_removed, _), = result.removals
    assert disc == 0 and 5000 <= step_removed <= 5002
    m = 2500 * math.pi * 1e-4
    assert abs(result.last.ledger.removed - 0.5 * m) < 1e-12
    assert abs(result.last.ledger.residual) < 1e-12
    assert result.final_state.position[0, 0] == pytest.approx(1.0, abs=2e-4)


def test_non_finite_spin_of_a_tiny_disc_is_caught():
    # Issue 19: radius 1e-80 m gives I = m R^2/2 = 3.9e-317 kg m^2 (m = 2500 pi 1e-160 kg), 1/I = inf and a spin of
    # 0 * inf = NaN at the first step; the guard names the disc before anything moves.
    # the loader now refuses such a disc (docs/scene-format.md "Physical bounds"); the guard is the last line behind
    # it, so the disc is put into a checked spec past the loader
    spec = validate_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": [
        {"x": 0, "y": 0, "radius": 0.01}]}]))
    spec["particles"][0]["discs"][0]["radius"] = 1e-80
    with np.errstate(over="ignore"):  # 1/I overflows to inf, which is the point
        scene = build_scene(spec)
    state = initial_state(scene)
    with pytest.raises(SimulationError) as stop, np.errstate(all="ignore"):
        step(scene, state)
    assert stop.value.kind == "non-finite" and stop.value.disc == 0
    assert "spin" in str(stop.value)


def test_non_finite_angle_is_caught():
    scene = load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": [
        {"x": 0.1 * k, "y": 0, "radius": 0.01} for k in range(3)]}]))
    state = initial_state(scene)
    angle = state.angle.copy()
    angle[2] = np.inf
    from dataclasses import replace
    with pytest.raises(SimulationError) as stop:
        step(scene, replace(state, angle=angle))
    assert stop.value.kind == "non-finite" and stop.value.disc == 2


def test_when_the_last_free_disc_is_removed_the_step_keeps_its_dt():
    # docs/model-decisions.md "Critical time step": the one disc starts outside the domain and leaves the run at step 0;
    # the re-estimate at step 10 sees no free disc (dt_crit = inf) and dt stays fraction * dt_crit at load, so the
    # time after 20 steps is 20 dt (it used to become dt = inf, time = inf, with the run ending "steps").
    scene = load_scene(make_scene(guards={"domain": [10, 10, 11, 11], "outside": "remove"},
                                  timeStep={"mode": "auto", "fraction": 0.5, "every": 10}))
    result = run_scene(scene, steps=20, every=1)
    assert result.stopped_by == "steps" and len(result.removals) == 1
    dt = 0.5 * scene.dt_critical0
    assert [s.dt for s in result.samples] == [dt] * 20
    assert math.isinf(result.samples[-1].dt_critical)
    assert result.time == pytest.approx(20 * dt, rel=1e-14)
