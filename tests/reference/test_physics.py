"""Physics checks of whole steps and runs; each states its expected value, source and tolerance."""
import math

import numpy as np
import pytest

from ref_helpers import GLASS, make_scene
from reference.run import run_scene
from reference.scene import load_scene
from reference.step import initial_state, step

EPS = np.finfo(float).eps


def floor(material="glass", **extra):
    return {"from": [-1, 0], "to": [1, 0], "material": material, **extra}


def test_free_fall_matches_central_differences():
    # Expected (central differences, physics.md eq. 50-52, v(-dt/2) = v0 given): v(t_n + dt/2) = v0 + g dt (n+1),
    # y_n = y0 + n dt v0 + g dt^2 n (n+1) / 2, and the sampled velocity at t_n (mean of halves) = v0 + g dt (n+1/2).
    # Tolerance: n steps of round-off on |y| <= 1.1: 4 n eps.
    dt, n, y0, v0, g = 1e-4, 1000, 1.0, 0.5, -9.81
    scene = load_scene(make_scene(gravity=[0, g], particles=[{"kind": "list", "material": "glass", "discs": [
        {"x": 0, "y": y0, "radius": 0.01, "vy": v0}]}], timeStep={"mode": "fixed", "dt": dt},
        run={"steps": n + 1}, record={"every": n}))
    result = run_scene(scene)
    sample = result.samples[-1]
    assert sample.step == n
    assert abs(sample.position[0, 1] - (y0 + n * dt * v0 + g * dt * dt * n * (n + 1) / 2)) < 4 * n * EPS
    assert abs(sample.velocity[0, 1] - (v0 + g * dt * (n + 0.5))) < 4 * n * EPS * 10
    assert sample.position[0, 0] == 0.0 and sample.velocity[0, 0] == 0.0
    assert abs(sample.time - n * dt) < n * EPS * n * dt


def test_local_damping_reduces_gravity_while_falling():
    # seed eq. 54-59 / model-decisions stage 3: falling (v < 0) under F = m g gives F_d = -alpha sign(v) |m g|
    # = +alpha m |g|, so dv/dt = g (1 - alpha) once v < 0. Start with v0 = -1 (falling): v_n+1/2 = v0 + g (1-alpha)
    # dt (n+1). Tolerance: round-off over n steps, 40 n eps on |v| <= 1.5.
    dt, n, alpha, g = 1e-4, 500, 0.7, -9.81
    scene = load_scene(make_scene(gravity=[0, g], contactModel={"localDamping": alpha},
                                  particles=[{"kind": "list", "material": "glass", "discs": [
                                      {"x": 0, "y": 1, "radius": 0.01, "vy": -1}]}],
                                  timeStep={"mode": "fixed", "dt": dt}))
    result = run_scene(scene, steps=n)
    assert abs(result.final_state.velocity[0, 1] - (-1 + g * (1 - alpha) * dt * n)) < 40 * n * EPS


def _head_on(fraction, restitution=1.0, damping="none"):
    material = dict(GLASS, restitution=restitution)
    return load_scene(make_scene(
        materials={"glass": material}, contactModel={"damping": damping},
        particles=[{"kind": "list", "material": "glass", "discs": [
            {"x": -0.0102, "y": 0, "radius": 0.01, "vx": 1.0}, {"x": 0.0152, "y": 0, "radius": 0.015, "vx": -0.5}]}],
        timeStep={"mode": "auto", "fraction": fraction, "every": 1}))


def test_head_on_impact_conserves_momentum_and_restores_speed():
    # No damping, e = 1: momentum m1 v1 + m2 v2 is conserved to round-off (equal and opposite contact forces,
    # physics.md "force on i = -(force on j)"): tolerance 1e-13 of m|v| summed over ~400 steps of rounding.
    # After the impact the relative speed equals the approach speed 1.5 m/s (elastic): the leapfrog's error in
    # the exit speed of a linear contact entered at an arbitrary phase is O((omega dt)^2); omega dt <= 0.05 here
    # (dt = 0.05 dt_crit, omega <= 1/dt_crit), so the tolerance is (0.05)^2 relative.
    scene = _head_on(0.05)
    m1, m2 = scene.mass
    p0 = m1 * 1.0 + m2 * -0.5
    result = run_scene(scene, steps=2000, every=1)
    assert max(s.contact_count for s in result.samples) == 1
    for sample in result.samples:
        momentum = m1 * sample.velocity[0, 0] + m2 * sample.velocity[1, 0]
        assert abs(momentum - p0) < 1e-13 * (m1 + m2)
    final = result.last
    assert final.contact_count == 0
    relative = final.velocity[1, 0] - final.velocity[0, 0]
    assert relative > 0 and abs(relative - 1.5) < 0.05 ** 2 * 1.5
    # energy ledger of an elastic run: residual = change of E_k + E_s, also O((omega dt)^2) relative to E_k
    assert abs(final.ledger.residual) < 0.05 ** 2 * final.ledger.kinetic
    assert final.ledger.dashpot == 0.0 and final.ledger.slip == 0.0


def _drop_on_wall(restitution, fraction):
    material = dict(GLASS, restitution=restitution)
    return load_scene(make_scene(
        materials={"glass": material}, contactModel={"damping": "viscous"},
        particles=[{"kind": "list", "material": "glass", "discs": [{"x": 0, "y": 0.0105, "radius": 0.01,
                                                                    "vy": -1.0}]}],
        walls=[floor()], timeStep={"mode": "auto", "fraction": fraction}))


@pytest.mark.parametrize("no_pull", [False, True])
def test_restitution_with_viscous_damping(no_pull):
    # A disc hits a wall at 1 m/s, e = 0.5, beta = 0.21545 (physics.md eq. 24 corrected), effective mass m.
    # Clipping off (the contact may pull until the overlap is 0): exit speed = e exactly for the continuous
    # spring-dashpot (e = exp(-beta pi / sqrt(1 - beta^2)) is how beta is defined).
    # Clipping on (model): the force is clipped when K delta + c delta' = 0, i.e. when delta'' = 0; solving the
    # damped oscillator, that happens at omega_d t* = pi - 2 asin(beta) and the exit speed is
    # exp(-beta omega t*) = exp(-beta (pi - 2 asin beta) / sqrt(1 - beta^2)) = 0.55028.
    # Tolerance: the dashpot uses v at t - dt/2 and the contact ends mid-step: an O(dt) error bounded by one
    # step's dashpot impulse, c v dt / m = 2 beta omega dt v = 0.43 * 0.02 here (omega dt = fraction = 0.02,
    # since dt_crit = sqrt(m / K_n) for this contact). The two expected values differ by 0.05, 6x that.
    e, fraction = 0.5, 0.02
    beta = -math.log(e) / math.sqrt(math.log(e) ** 2 + math.pi ** 2)
    expected = math.exp(-beta * (math.pi - 2 * math.asin(beta)) / math.sqrt(1 - beta ** 2)) if no_pull else e
    scene = _drop_on_wall(e, fraction)
    omega_dt = math.sqrt(scene.materials.normal_stiffness[0] / 2 / scene.mass[0]) * fraction * scene.dt_critical0
    # dt_crit = sqrt(m / K_n) times the damping factor sqrt(1 + beta^2) - beta (the damped stability bound)
    assert abs(omega_dt - fraction * (math.sqrt(1 + beta * beta) - beta)) < 1e-12
    result = run_scene(scene, steps=int(20 / fraction), every=10 ** 9, no_pull=no_pull)
    assert result.last.contact_count == 0
    tolerance = 2 * beta * omega_dt
    assert abs(result.last.velocity[0, 1] - expected) < tolerance
    # the dashpot took the lost kinetic energy: residual O(dt) too (bounded by the same relative size)
    ledger = result.last.ledger
    assert ledger.dashpot > 0
    assert abs(ledger.residual) < tolerance * 0.5 * scene.mass[0]


def test_settled_column_wall_reaction_equals_weight():
    # Five discs stacked on a floor, local damping 0.7, run until the unbalanced ratio < 1e-7.
    # Expected: the force on the floor = -(total weight) (statics). Tolerance: the discs' out-of-balance forces
    # sum to |wall_y + W| <= N mean|F_p + m g| = N ratio mean|F_c| <= N ratio W (each contact force <= W in a
    # column), plus round-off.
    scene = load_scene(make_scene(
        gravity=[0, -9.81], contactModel={"localDamping": 0.7},
        particles=[{"kind": "square", "material": "glass", "origin": [0, 0.01], "rows": 5, "columns": 1,
                    "radius": 0.01}],
        walls=[floor()], run={"untilEquilibrium": True, "ratio": 1e-7, "maxSteps": 20000}))
    result = run_scene(scene)
    assert result.stopped_by == "equilibrium"
    assert result.last.ratio < 1e-7
    weight = float(np.sum(scene.mass) * 9.81)
    wall_force = result.last.wall_force[0]
    assert abs(wall_force[0]) < 1e-12 * weight
    assert abs(wall_force[1] + weight) <= 5 * result.last.ratio * weight + 1e-12 * weight


def test_critical_time_step_single_free_disc():
    # By hand (model-decisions, "Critical time step"): R = 0.01, rho = 2500, disc model t = 1:
    # m = 2500 pi 1e-4 = 0.7853981634 kg, I = m R^2 / 2 = 3.926990817e-5 kg m^2. No contact: one like contact,
    # K_n = 1e6/2 = 5e5, K_s = 5e5/2 = 2.5e5: k_tran = 7.5e5, k_rot = 2.5e5 * 1e-4 = 25.
    # sqrt(m/k_tran) = 1.0233267079e-3 s, sqrt(I/k_rot) = 1.2533141373e-3 s -> dt_crit = 1.0233267079e-3 s.
    # Tolerance 1e-13 relative (round-off of a few operations).
    m = 2500 * math.pi * 1e-4
    scene = load_scene(make_scene(contactModel={"tangential": "coulomb"}))
    assert abs(scene.dt_critical0 - math.sqrt(m / 7.5e5)) < 1e-13 * scene.dt_critical0
    assert abs(scene.dt_critical0 - 1.0233267079e-3) < 1e-12
    # tangential none: K_s = 0 everywhere, the rotation term is left out: sqrt(m / 5e5) = 1.2533141373e-3 s
    scene = load_scene(make_scene())
    assert abs(scene.dt_critical0 - math.sqrt(m / 5e5)) < 1e-13 * scene.dt_critical0
    # a wall of a stiffer material is a stiffer contact: series(1e6, 9e6) = 9e5, series(5e5, 4.5e6) = 4.5e5:
    # k_tran = 1.35e6; k_rot = 4.5e5 * 1e-4 = 45: dt = min(sqrt(m/1.35e6), sqrt(I/45)) = sqrt(m/1.35e6)
    steel = {"density": 7800, "normalStiffness": 9e6, "shearStiffness": 4.5e6, "friction": 0.3}
    scene = load_scene(make_scene(materials={"glass": GLASS, "steel": steel}, contactModel={"tangential": "coulomb"},
                                  walls=[{"from": [5, 5], "to": [6, 5], "material": "steel"}]))
    assert abs(scene.dt_critical0 - math.sqrt(m / 1.35e6)) < 1e-13 * scene.dt_critical0
    # sphere mass model: m = 4/3 pi rho R^3, I = 2/5 m R^2: sqrt(I / 25) = sqrt(0.4 m 1e-4 / 25) vs sqrt(m/7.5e5):
    # 0.4e-4/25 = 1.6e-6 > 1/7.5e5 = 1.333e-6, so translation governs: sqrt(m_s / 7.5e5)
    m_s = 4 / 3 * math.pi * 2500 * 1e-6
    scene = load_scene(make_scene(massModel="sphere", contactModel={"tangential": "coulomb"}))
    assert abs(scene.dt_critical0 - math.sqrt(m_s / 7.5e5)) < 1e-13 * scene.dt_critical0


def test_critical_time_step_from_contacts_and_auto_dt():
    # Disc 1 touches discs 0 and 2 (tangential none): k_tran = 2 K_n = 1e6 -> sqrt(m/1e6) governs.
    # In auto mode every sample has dt = fraction * dtCritical (stage 7 and the initial estimate).
    m = 2500 * math.pi * 1e-4
    scene = load_scene(make_scene(particles=[{"kind": "square", "material": "glass", "origin": [0, 0], "rows": 1,
                                              "columns": 3, "radius": 0.01}],
                                  timeStep={"mode": "auto", "fraction": 0.5, "every": 3}))
    assert abs(scene.dt_critical0 - math.sqrt(m / 1e6)) < 1e-13 * scene.dt_critical0
    result = run_scene(scene, steps=10, every=1)
    for sample in result.samples:
        assert sample.dt == 0.5 * sample.dt_critical


def test_elastic_bounce_off_a_moving_wall():
    # A wall moving at V = +0.2 m/s hits a disc at rest (no damping, no gravity): the disc leaves at 2V
    # (elastic collision with an infinite mass). The boundary work booked equals the kinetic energy gained,
    # 1/2 m (2V)^2: the residual is O((omega dt)^2) of it; tolerance (omega dt)^2 with omega dt <= 0.05.
    V = 0.2
    scene = load_scene(make_scene(walls=[{"from": [-1, -0.0105], "to": [1, -0.0105], "material": "glass",
                                          "velocity": [0, V]}], timeStep={"mode": "auto", "fraction": 0.05}))
    result = run_scene(scene, steps=3000, every=10 ** 9)
    last = result.last
    assert last.contact_count == 0 and last.velocity[0, 1] > 0
    assert abs(last.velocity[0, 1] - 2 * V) < 0.05 ** 2 * 2 * V
    gained = 0.5 * scene.mass[0] * (2 * V) ** 2
    assert abs(last.ledger.boundary_work - gained) < 0.05 ** 2 * gained
    assert abs(last.ledger.residual) < 0.05 ** 2 * gained
    # the wall moved with its prescribed velocity: at time t its ends are at y = -0.0105 + V t
    state = result.final_state
    assert np.allclose(state.wall_from[:, 1], -0.0105 + V * state.time, atol=1e-15, rtol=0)


def test_prescribed_and_fixed_discs():
    # A prescribed disc moving at V = 0.2 hits a free disc of the same size at rest: same as a wall, 2V.
    # Its velocity never changes; the force the free disc puts on it is reported (drivenForces) and is the
    # opposite of the force on the free disc (tolerance: exact, both come from the same contact force).
    V = 0.2
    scene = load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": [
        {"x": -0.0201, "y": 0, "radius": 0.01, "vx": V, "motion": "prescribed"},
        {"x": 0, "y": 0, "radius": 0.01},
        {"x": 0.5, "y": 0, "radius": 0.01, "vx": 3, "spin": 2, "motion": "fixed"}]}],
        timeStep={"mode": "auto", "fraction": 0.05}))
    assert scene.driven.tolist() == [True, False, True]
    state = initial_state(scene)
    assert state.velocity[2].tolist() == [0.0, 0.0] and state.spin[2] == 0.0  # fixed: velocity zeroed
    touched = False
    while state.step < 3000:
        state, result = step(scene, state)
        assert result.velocity[0].tolist() == [V, 0.0]
        if result.contact_count:
            touched = True
            assert result.driven_force.shape == (2, 3)
            assert result.driven_force[0, 0] < 0  # the free disc pushes back on the driver
    assert touched
    assert abs(state.velocity[1, 0] - 2 * V) < 0.05 ** 2 * 2 * V
    assert state.position[2].tolist() == [0.5, 0.0]
    # kinetic energy counts free discs only
    assert abs(result.ledger.kinetic - 0.5 * scene.mass[1] * np.sum(result.velocity[1] ** 2)) < 1e-15


def test_disc_rolls_at_two_thirds_of_its_sliding_speed():
    # A disc (solid cylinder, I = m R^2 / 2) sliding on a frictional floor with v0 and no spin ends rolling at
    # v0 / (1 + I/(m R^2)) = 2/3 v0 (angular momentum about the contact point is conserved: every contact force
    # acts there), spinning clockwise (w = -v/R). This checks the shear sign, the torque sign and the Coulomb
    # cap together. Viscous damping (e = 0.3) lets the shear spring's oscillation after sticking die out.
    # Start at the static overlap delta = m g / K_n. Tolerance 0.5% of v0: the contact point rises and falls
    # with the normal spring, so the lever arm R - delta/2 differs from R by delta/2R = 1.5e-4, plus an O(dt)
    # integration error of the sliding phase (about 170 steps).
    g, v0 = 9.81, 0.5
    m = 2500 * math.pi * 1e-4
    delta = m * g / 5e5
    material = dict(GLASS, restitution=0.3)
    scene = load_scene(make_scene(gravity=[0, -g], materials={"glass": material},
                                  contactModel={"tangential": "coulomb", "damping": "viscous"},
                                  particles=[{"kind": "list", "material": "glass", "discs": [
                                      {"x": 0, "y": 0.01 - delta, "radius": 0.01, "vx": v0}]}],
                                  walls=[floor()], timeStep={"mode": "auto", "fraction": 0.2}))
    result = run_scene(scene, steps=4000, every=10 ** 9)
    v, w = result.last.velocity[0, 0], result.last.spin[0]
    assert abs(v - 2 / 3 * v0) < 0.005 * v0
    assert abs(w * 0.01 + v) < 0.005 * v0
    assert result.last.ledger.slip > 0
    assert result.last.contact_count == 1


def test_wall_spins_about_its_pivot():
    # model-decisions stage 6: p(t) = p0 + v t, ends p(t) + Rot(w t)(end0 - p0). A wall from (0,0) to (1,0)
    # spinning at 1 rad/s about its midpoint moving with (0.1, 0): compare with the formula at the final time.
    scene = load_scene(make_scene(particles=[{"kind": "list", "material": "glass", "discs": [
        {"x": 0, "y": 5, "radius": 0.01}]}],
        walls=[{"from": [0, 0], "to": [1, 0], "material": "glass", "spin": 1, "velocity": [0.1, 0]}],
        timeStep={"mode": "fixed", "dt": 1e-4}))
    state = run_scene(scene, steps=100).final_state
    t = state.time
    pivot = np.array([0.5 + 0.1 * t, 0.0])
    expected_to = pivot + np.array([0.5 * math.cos(t), 0.5 * math.sin(t)])
    assert np.allclose(state.wall_to[0], expected_to, atol=1e-15, rtol=0)
    assert np.allclose(state.wall_pivot[0], pivot, atol=1e-15, rtol=0)


def test_ratio_undefined_without_contact():
    result = run_scene(load_scene(make_scene()), steps=2, every=1)
    assert all(s.ratio is None for s in result.samples)


def test_determinism_bit_identical(tmp_path):
    # same input, same output: run the 200-disc pile twice and compare every array bit for bit
    from ref_helpers import SCENES
    scene = load_scene(SCENES / "pile-200.json")
    a = run_scene(scene, steps=150, every=50)
    b = run_scene(load_scene(SCENES / "pile-200.json"), steps=150, every=50)
    for sa, sb in zip(a.samples, b.samples):
        assert sa.position.tobytes() == sb.position.tobytes()
        assert sa.velocity.tobytes() == sb.velocity.tobytes()
        assert sa.spin.tobytes() == sb.spin.tobytes()
        assert sa.ledger == sb.ledger
    assert a.final_state.history.pair_shear.tobytes() == b.final_state.history.pair_shear.tobytes()


def test_critical_time_step_lone_disc_against_a_wall_with_non_integer_series_stiffness():
    # Regression (found by the TypeScript cross-check): with no contact anywhere the per-disc stiffness sums were
    # int64 and a lone disc's best stiffness was truncated. Series(2e5, 2e6) = 181818.18..., series(1e5, 1e6) =
    # 90909.09...: k_tran = 272727.27... N/m, dt_crit = sqrt(m/k_tran) to round-off (1e-13 relative).
    sand = {"density": 2650, "normalStiffness": 2e5, "shearStiffness": 1e5, "friction": 0.3}
    steel = {"density": 7800, "normalStiffness": 2e6, "shearStiffness": 1e6, "friction": 0.5}
    scene = load_scene(make_scene(materials={"glass": sand, "steel": steel}, contactModel={"tangential": "coulomb"},
                                  walls=[{"from": [5, 5], "to": [6, 5], "material": "steel"}]))
    m = 2650 * math.pi * 1e-4
    k_tran = 2e5 * 2e6 / 2.2e6 + 1e5 * 1e6 / 1.1e6
    assert abs(scene.dt_critical0 - math.sqrt(m / k_tran)) < 1e-13 * scene.dt_critical0
