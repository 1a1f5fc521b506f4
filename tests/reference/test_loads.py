"""Applied loads (docs/model-decisions.md "Bodies": `load: [F_x, F_y]` on a disc of a `list` group, PFC's force-app;
"Energy ledger": their work in the boundary work). Each test states its expected value, source and tolerance."""
import math

import numpy as np
import pytest

from ref_helpers import GLASS, make_scene
from reference.contacts import find_contacts
from reference.run import run_scene
from reference.scene import SceneError, load_scene
from reference.state import SimulationError
from reference.step import initial_state, step

EPS = np.finfo(float).eps
R = 0.01
MASS = 2500 * math.pi * R * R  # disc mass model, thickness 1: rho pi R^2 t = 0.785 kg
FLOOR = {"from": [-1, 0], "to": [1, 0], "material": "glass"}


def one_disc(disc: dict, **overrides) -> dict:
    return make_scene(particles=[{"kind": "list", "material": "glass", "discs": [{"radius": R, **disc}]}],
                      **overrides)


# ---------------------------------------------------------------- statics


def test_a_loaded_disc_on_a_floor_settles_at_the_static_overlap():
    # Static equilibrium of a disc on a floor (physics.md linear law, F_n = K_n delta at rest): the contact carries
    # the weight and the load, K_n delta = m g + F, so delta = (m g + F) / K_n. K_n is the disc-wall contact's as
    # the reference computes it (find_contacts), which for glass on glass is the series value
    # 1e6 * 1e6 / (1e6 + 1e6) = 5e5 N/m (docs "Contacts": a wall's material gives its k_n).
    # Only local damping (no dashpot), so at rest F_n is exactly K_n delta and the ratio of the step the run stops at
    # is r = |K_n delta - (m g + F)| / (K_n delta) (one disc, one contact; the load is in F_p, not in the
    # denominator): r < ratio bounds |delta - delta_eq| < r / (1 - r) delta_eq. Tolerance: 2 ratio delta_eq, plus
    # the round-off of delta = R - y (y ~ R: 10 eps R).
    g, load, ratio = 9.81, 10.0, 1e-9
    scene = load_scene(one_disc({"x": 0, "y": R, "load": [0, -load]}, gravity=[0, -g],
                                contactModel={"localDamping": 0.7}, walls=[FLOOR],
                                run={"untilEquilibrium": True, "ratio": ratio, "maxSteps": 50000}))
    result = run_scene(scene)
    assert result.stopped_by == "equilibrium" and result.last.ratio < ratio
    position = result.last.position
    contacts = find_contacts(scene, position, scene.wall_from0, scene.wall_to0)
    assert contacts.count == 1 and contacts.w[0] == 0
    kn = float(contacts.kn[0])
    assert kn == 1e6 * 1e6 / (1e6 + 1e6)
    expected = (MASS * g + load) / kn  # 3.54e-5 m, 0.35 % of R
    overlap = R - position[0, 1]
    assert abs(overlap - expected) <= 2 * ratio * expected + 10 * EPS * R
    # the load more than doubles the overlap of the disc under its weight alone
    assert overlap > 2 * MASS * g / kn
    # the floor carries weight plus load (the same balance, read from the wall force)
    wall_y = -result.last.wall_force[0, 1]
    assert abs(wall_y - (MASS * g + load)) <= 2 * ratio * (MASS * g + load)


def test_the_ratio_counts_the_load_in_the_out_of_balance_force_only():
    # docs "Bodies": the unbalanced force is F_contact + F_load (+ m g), the denominator the contacts' forces alone.
    # Step 0 of a disc pressed into a floor by delta0 (at rest): F_c = K_n delta0 up, so
    # ratio = |K_n delta0 - F - m g| / (K_n delta0), delta0 the overlap the reference sees (R - y rounds: taken from
    # find_contacts). Tolerance: a few roundings, times the cancellation K delta0 / |K delta0 - F - m g| ~ 6: 1e-13.
    # (Were the load left out of F_p the ratio would be |K delta0 - m g| / (K delta0) = 0.23; were it put in the
    # denominator, 1.70 / 14.)
    g, load = 9.81, 4.0
    kn = 5e5
    scene = load_scene(one_disc({"x": 0, "y": R - 2e-5, "load": [0, -load]}, gravity=[0, -g], walls=[FLOOR]))
    delta0 = float(find_contacts(scene, scene.position0, scene.wall_from0, scene.wall_to0).overlap[0])
    assert delta0 == pytest.approx(2e-5, rel=1e-10)
    _, result = step(scene, initial_state(scene))
    contact = kn * delta0
    expected = abs(contact - load - MASS * g) / contact
    assert result.ratio == pytest.approx(expected, rel=1e-13, abs=0)
    # a sideways load counts with its full size: sqrt((K delta0 - m g)^2 + F^2) / (K delta0)
    scene = load_scene(one_disc({"x": 0, "y": R - 2e-5, "load": [load, 0]}, gravity=[0, -g], walls=[FLOOR]))
    _, result = step(scene, initial_state(scene))
    assert result.ratio == pytest.approx(math.hypot(contact - MASS * g, load) / contact, rel=1e-13, abs=0)


# ---------------------------------------------------------------- dynamics and the ledger


def test_a_constant_load_without_contacts_follows_central_differences_exactly():
    # Central differences (physics.md eq. 50-52, model-decisions "One step") for a free disc with F = F_load constant,
    # g = 0, no contact, from rest (v(-dt/2) = 0): v(t_k + dt/2) = v(t_k - dt/2) + a dt with a = F/m, so
    # v(t_k + dt/2) = (k + 1) a dt and x_n = x_0 + sum_{k<n} (k + 1) a dt^2 = x_0 + a dt^2 n (n + 1) / 2; the sampled
    # velocity at t_n (mean of the halves) is (n + 1/2) a dt.
    # Ledger: W_b of step n = sum_{k<n} F . v(t_k + dt/2) dt = F . (x_n - x_0) = m |a|^2 dt^2 n (n + 1)/2, and
    # E_k(t_n) - E_k(t_0) = 1/2 m |a|^2 dt^2 ((n + 1/2)^2 - 1/4) = the same: the residual is 0 up to round-off.
    # Tolerances: n steps of rounding on |x| <= 0.5: 4 n eps |x|max for x; 4 n eps |v|max for v; the energies
    # ~ n eps of the largest energy (each step adds one rounding to W_b; E_k is computed afresh).
    dt, n = 1e-4, 2000
    force = np.array([2.0, -1.5])
    x0 = np.array([0.3, -0.2])
    scene = load_scene(one_disc({"x": x0[0], "y": x0[1], "load": force.tolist()},
                                timeStep={"mode": "fixed", "dt": dt}, run={"steps": n + 1}, record={"every": 1}))
    np.testing.assert_array_equal(scene.load, [force])
    result = run_scene(scene)
    a = force / MASS
    largest_x = np.max(np.abs(x0 + a * dt * dt * n * (n + 1) / 2))
    largest_v = np.max(np.abs(a)) * dt * (n + 1)
    largest_energy = 0.5 * MASS * float(a @ a) * (dt * (n + 1)) ** 2
    first = result.samples[0].ledger
    assert first.kinetic == pytest.approx(0.5 * MASS * float(a @ a) * (dt / 2) ** 2, rel=1e-14)
    for sample in result.samples:
        k = sample.step
        expected = x0 + a * dt * dt * k * (k + 1) / 2
        assert np.all(np.abs(sample.position[0] - expected) <= 4 * n * EPS * largest_x), k
        assert np.all(np.abs(sample.velocity[0] - a * dt * (k + 0.5)) <= 4 * n * EPS * largest_v), k
        assert sample.spin[0] == 0.0 and sample.angle[0] == 0.0  # a load at the centre has no moment
        ledger = sample.ledger
        assert ledger.gravitational == 0.0 and ledger.strain == 0.0
        work = float(force @ (sample.position[0] - x0))
        assert abs(ledger.boundary_work - work) <= 4 * n * EPS * largest_energy, k
        assert abs((ledger.kinetic - first.kinetic) - ledger.boundary_work) <= 4 * n * EPS * largest_energy, k
        assert abs(ledger.residual) <= 4 * n * EPS * largest_energy, k
    assert result.last.step == n and result.last.ledger.boundary_work > 0.1 * largest_energy


def test_local_damping_sees_the_load():
    # Stage 3: F_d = -alpha sign(v) |F| per component with F = F_contact + F_load + m g = F_load here (g = 0, no
    # contact). Step 0 from rest: sign(0) = 0, v(dt/2) = a dt; afterwards v points along the load, so
    # F_d = -alpha F_load and v(t_k + dt/2) = a dt (1 + (1 - alpha) k). Tolerance: 40 n eps |v| (the local-damping
    # free-fall test's bound).
    dt, n, alpha = 1e-4, 500, 0.7
    force = np.array([-3.0, 1.0])
    scene = load_scene(one_disc({"x": 0, "y": 0, "load": force.tolist()}, contactModel={"localDamping": alpha},
                                timeStep={"mode": "fixed", "dt": dt}))
    result = run_scene(scene, steps=n)
    a = force / MASS
    expected = a * dt * (1 + (1 - alpha) * (n - 1))
    assert np.all(np.abs(result.final_state.velocity[0] - expected) <= 40 * n * EPS * np.max(np.abs(expected)))
    # the local damping's dissipation is booked: alpha of the load's work, up to O(1/n) (step 0 is undamped, and the
    # damping's work reads vbar at t where the load's reads v(t + dt/2)): tolerance 2/n relative
    ledger = result.last.ledger
    assert ledger.local_damping == pytest.approx(alpha * ledger.boundary_work, rel=2 / n)


def test_the_travel_guard_sees_the_load():
    # docs "Bodies": the guards see F_contact + F_load. Predicted step |v'| dt with v' = (F/m) dt from rest:
    # F = 1e5 N, m = 0.785 kg, dt = 1e-3 s: 0.127 m > maxTravel 0.5 R = 0.005 m: the run stops at step 0.
    scene = load_scene(one_disc({"x": 0, "y": 0, "load": [1e5, 0]}, timeStep={"mode": "fixed", "dt": 1e-3}))
    with pytest.raises(SimulationError) as stop:
        step(scene, initial_state(scene))
    assert stop.value.kind == "travel" and stop.value.disc == 0 and stop.value.step == 0


def test_a_removed_disc_carries_no_load():
    # docs "Bodies": a disc that leaves the run (guards.outside "remove") carries no load any more. A load pushes a
    # disc out of the domain; from its removal on it stays where it was and its load books no more work.
    scene = load_scene(one_disc({"x": 0, "y": 0, "load": [5.0, 0]}, timeStep={"mode": "fixed", "dt": 1e-4},
                                guards={"domain": [-0.05, -0.05, 0.02, 0.05], "outside": "remove"}))
    result = run_scene(scene, steps=3000, every=1)
    assert len(result.removals) == 1
    _, removed_at, _ = result.removals[0]
    after = [s for s in result.samples if s.step >= removed_at]
    assert len(after) > 100
    work = after[0].ledger.boundary_work
    assert work > 0
    for sample in after:
        assert sample.ledger.boundary_work == work
        np.testing.assert_array_equal(sample.position[0], after[0].position[0])


def test_zero_loads_change_nothing():
    # A load of [0, 0] adds exact zeros at the start of the force sums and to the boundary work: the run is bit for
    # bit that of the scene without the key (a settling cluster with friction, dashpots and local damping).
    def scene(with_loads: bool):
        discs = [{"x": 0.021 * k - 0.03, "y": 0.011 + 0.004 * (k % 2), "radius": R, "vx": 0.05 * (k - 1)}
                 for k in range(4)]
        if with_loads:
            for disc in discs:
                disc["load"] = [0, 0]
        return load_scene(make_scene(
            gravity=[0, -9.81], materials={"glass": dict(GLASS, restitution=0.5)},
            contactModel={"tangential": "coulomb", "damping": "viscous", "localDamping": 0.2},
            particles=[{"kind": "list", "material": "glass", "discs": discs}], walls=[FLOOR]))

    plain, zero = scene(False), scene(True)
    assert plain.load is None and zero.load is not None
    a, b = run_scene(plain, steps=400, every=1), run_scene(zero, steps=400, every=1)
    for x, y in zip(a.samples, b.samples):
        np.testing.assert_array_equal(x.position, y.position)
        np.testing.assert_array_equal(x.velocity, y.velocity)
        assert x.ledger == y.ledger and x.ratio == y.ratio


# ---------------------------------------------------------------- the scene file


def test_loads_are_read_from_list_discs_only_and_default_to_none():
    scene = load_scene(make_scene(particles=[
        {"kind": "square", "material": "glass", "origin": [0, 0], "rows": 1, "columns": 2, "radius": R},
        {"kind": "list", "material": "glass", "discs": [{"x": 0.1, "y": 0, "radius": R},
                                                        {"x": 0.2, "y": 0, "radius": R, "load": [1.5, -2]}]}]))
    np.testing.assert_array_equal(scene.load, [[0, 0], [0, 0], [0, 0], [1.5, -2]])
    assert load_scene(make_scene()).load is None


@pytest.mark.parametrize("motion", ["fixed", "prescribed"])
def test_a_driven_disc_with_a_load_is_refused_naming_the_field(motion):
    spec = make_scene(particles=[
        {"kind": "list", "material": "glass", "discs": [{"x": 0, "y": 0, "radius": R}]},
        {"kind": "list", "material": "glass", "discs": [
            {"x": 0.1, "y": 0, "radius": R}, {"x": 0.2, "y": 0, "radius": R, "load": [0, 0]},
            {"x": 0.3, "y": 0, "radius": R, "motion": motion, "vx": 0.1, "load": [0, -1]}]}])
    with pytest.raises(SceneError) as error:
        load_scene(spec)
    assert str(error.value) == "particles[1].discs[2].load: a driven disc may not carry a load"


@pytest.mark.parametrize("load, message", [
    ([1], "particles[0].discs[0].load: must be an array of 2 numbers"),
    ([1, 2, 3], "particles[0].discs[0].load: must be an array of 2 numbers"),
    ({"x": 1}, "particles[0].discs[0].load: must be an array of 2 numbers"),
    ([1, "2"], "particles[0].discs[0].load[1]: must be a number"),
    ([True, 0], "particles[0].discs[0].load[0]: must be a number"),
    ([float("nan"), 0], "particles[0].discs[0].load[0]: must be a finite number"),
    ([0, 1e101], "particles[0].discs[0].load[1]: must be within"),
])
def test_a_malformed_load_is_refused_naming_the_field(load, message):
    with pytest.raises(SceneError) as error:
        load_scene(one_disc({"x": 0, "y": 0, "load": load}))
    assert str(error.value).startswith(message)


def test_a_load_on_a_generated_group_is_an_unknown_key():
    spec = make_scene(particles=[{"kind": "square", "material": "glass", "origin": [0, 0], "rows": 1, "columns": 2,
                                  "radius": R, "load": [0, 1]}])
    with pytest.raises(SceneError) as error:
        load_scene(spec)
    assert str(error.value).startswith("particles[0].load: unknown key")
