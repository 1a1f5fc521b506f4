"""Burgers contacts (docs/model-decisions.md "Burgers contacts"; physics.md "Burgers", seed eq. 66 and table 1): creep
under a constant load against the closed-form creep curve, relaxation at a held displacement against the closed form
of the linear ODE system, the ledger (its dissipation and residual), the pair rule, the critical time step and the
loader's checks."""
from __future__ import annotations

import copy
import math
from dataclasses import replace

import numpy as np
import pytest

from ref_helpers import GLASS, make_scene, states_of
from reference.bonds import bond_forces
from reference.contacts import find_contacts
from reference.laws import burgers_coefficients, burgers_creep, burgers_energy, burgers_force, burgers_kelvin
from reference.run import run_scene
from reference.scene import SceneError, load_scene
from reference.forces import contact_forces
from reference.step import initial_state, step


def element(km, cm, kk, ck):
    return {"maxwellStiffness": km, "maxwellViscosity": cm, "kelvinStiffness": kk, "kelvinViscosity": ck}


def burgers_material(normal, shear=None, **extra):
    material = copy.deepcopy(GLASS)
    material.update(extra)
    material["burgers"] = {"normal": element(*normal), "shear": element(*(shear or normal))}
    return material


# ---------------------------------------------------------------- the update by hand

def test_update_formulas_by_hand():
    # Source: docs "Burgers contacts", "Update": A = 1 + K_k h/(2 C_k), B = 1 - K_k h/(2 C_k),
    # Cc = h/(2 C_k A) + 1/K_m + h/(2 C_m), Dd = 1/K_m - h/(2 C_k A) - h/(2 C_m); F' = (du + (1 - B/A) u_k + Dd F)/Cc,
    # u_k' = (B u_k + h/(2 C_k)(F' + F))/A. Numbers: K_m = 1e6, C_m = 1e4, K_k = 5e5, C_k = 2e3, h = 1e-4:
    # K_k h/(2 C_k) = 0.0125, A = 1.0125, B = 0.9875, h/(2 C_k A) = 2.5e-8/1.0125, h/(2 C_m) = 5e-9.
    a, b, cc, dd = burgers_coefficients(1e6, 1e4, 5e5, 2e3, 1e-4)
    assert (a, b) == (pytest.approx(1.0125, rel=1e-15), pytest.approx(0.9875, rel=1e-15))
    assert cc == pytest.approx(2.5e-8 / 1.0125 + 1e-6 + 5e-9, rel=1e-15)
    assert dd == pytest.approx(1e-6 - 2.5e-8 / 1.0125 - 5e-9, rel=1e-15)
    du, force, kelvin = 2e-7, 0.3, 1e-7
    new = burgers_force(force, kelvin, du, a, b, cc, dd)
    assert new == pytest.approx((du + (1 - 0.9875 / 1.0125) * kelvin + dd * force) / cc, rel=1e-14)
    assert burgers_kelvin(kelvin, force, new, a, b, 2e3, 1e-4) == pytest.approx(
        (0.9875 * kelvin + 2.5e-8 * (new + force)) / 1.0125, rel=1e-14)
    # the trapezoid rule's own balance (derived from the two formulas): the work (F + F')/2 du put in equals the
    # change of the spring energy F^2/(2 K_m) + K_k u_k^2/2 plus the dashpots' h (F + F')^2/(4 C_m) + C_k du_k^2/h
    kelvin_new = burgers_kelvin(kelvin, force, new, a, b, 2e3, 1e-4)
    stored = burgers_energy(new, kelvin_new, 1e6, 5e5) - burgers_energy(force, kelvin, 1e6, 5e5)
    dashpots = 1e-4 * (force + new) ** 2 / (4 * 1e4) + 2e3 * (kelvin_new - kelvin) ** 2 / 1e-4
    assert (force + new) / 2 * du == pytest.approx(stored + dashpots, rel=1e-9)


# ---------------------------------------------------------------- creep and relaxation

CREEP = (1e6, 1e5, 1e6, 1e4)  # K_m, C_m, K_k, C_k: Maxwell time C_m/K_m = 0.1 s, Kelvin time C_k/K_k = 0.01 s


def creep_run(fraction: float, t_end: float = 0.03):
    """A light disc (rho = 1, R = 0.01: m = pi 1e-4 kg, so sqrt(K_m/m) = 5.6e4 rad/s, far above the creep rates) at
    rest on a Burgers floor under gravity g = 10 (load F = m g). It starts at the instantaneous overlap F/K_m and at
    the creep velocity of t = 0, F (1/C_m + 1/C_k), so that no oscillation of the disc on the contact is launched
    but the one of the step-0 mismatch (below). No other damping (alpha = 0, no viscous damping on a Burgers contact)."""
    km, cm, kk, ck = CREEP
    radius, g = 0.01, 10.0
    load = 1.0 * math.pi * radius * radius * g
    raw = make_scene(materials={"asphalt": burgers_material(CREEP, density=1)}, gravity=[0, -g],
                     contactModel={"damping": "viscous"},
                     particles=[{"kind": "list", "material": "asphalt", "discs": [
                         {"x": 0, "y": radius - load / km, "radius": radius, "vy": -load * (1 / cm + 1 / ck)}]}],
                     walls=[{"from": [-1, 0], "to": [1, 0], "material": "asphalt"}],
                     timeStep={"mode": "auto", "fraction": fraction, "every": 1_000_000})
    scene = load_scene(raw)
    h = fraction * scene.dt_critical0
    assert int(t_end / h) < 1_000_000  # dt_crit is never re-estimated: dt stays h
    result = run_scene(scene, steps=int(t_end / h), every=1)
    return scene, result, load, h


def test_creep_under_a_constant_load_follows_the_closed_form_creep_curve():
    # Source: docs "Burgers contacts": under a constant force F the displacement is the creep curve
    # u(t) = F (1/K_m + t/C_m + (1 - exp(-t K_k/C_k))/K_k). The disc's weight is the constant load; its overlap is u.
    # Error budget: at step 0 the contact is new (all history 0, du = delta), so its first force is delta/Cc, short of
    # F by eps = K_m h (1/(2 C_k A) + 1/(2 C_m)) relative (Cc = 1/K_m + h/(2 C_k A) + h/(2 C_m)); that mismatch
    # launches an oscillation of the disc of amplitude at most 2 eps u(0) (a suddenly applied force overshoots twice
    # its static deflection), which the Burgers dashpots damp; equivalently the scheme's creep path runs half a step
    # ahead of the curve (u offset by ~ (h/2) u'(0) = eps u(0)) and the disc oscillates about that path from eps u(0)
    # below it. So |u - u_exact| <= 2 eps u(0) <= 2 eps u_exact to first order, and the error halves with dt; the
    # margin of 10 % covers the higher-order terms (omega dt = 0.5 here: leapfrog's amplitude error is ~3 %).
    km, cm, kk, ck = CREEP
    worst = []
    for fraction in (0.5, 0.25):
        scene, result, load, h = creep_run(fraction)
        a = 1 + kk * h / (2 * ck)
        eps = km * h * (1 / (2 * ck * a) + 1 / (2 * cm))
        errors = []
        for sample in result.samples:
            u = 0.01 - sample.position[0, 1]
            exact = burgers_creep(load, sample.time, km, cm, kk, ck)
            errors.append(abs(u - exact) / exact)
            assert sample.contact_count == 1
        assert result.samples[-1].time > 2.9 * ck / kk  # three Kelvin times: most of the delayed creep is there
        assert u > 2.2 * load / km  # the creep more than doubled the instantaneous overlap F/K_m
        assert max(errors) <= 2.2 * eps
        assert max(errors[len(errors) // 2:]) <= eps  # and the oscillation has decayed in the second half
        worst.append(max(errors))
    assert 1.6 < worst[0] / worst[1] < 2.4  # first order: the step-0 mismatch is proportional to h


def held_run(h: float, steps: int):
    """A free disc squeezed between two fixed discs (R = 0.01, each pair overlapping by u0 = 1e-4) on the x axis, no
    gravity: by symmetry the free disc never moves (its two forces cancel bit for bit), so both contacts hold their
    displacement u0 from t = 0 on. K_m = 1e6, C_m = 1e4, K_k = 5e5, C_k = 2e3 in both directions; viscous damping is
    on in the scene and restitution 0.5, which a Burgers contact ignores."""
    material = burgers_material((1e6, 1e4, 5e5, 2e3), restitution=0.5)
    raw = make_scene(materials={"asphalt": material}, contactModel={"tangential": "coulomb", "damping": "viscous"},
                     particles=[{"kind": "list", "material": "asphalt", "discs": [
                         {"x": -0.0199, "y": 0, "radius": 0.01, "motion": "fixed"}, {"x": 0, "y": 0, "radius": 0.01},
                         {"x": 0.0199, "y": 0, "radius": 0.01, "motion": "fixed"}]}],
                     timeStep={"mode": "fixed", "dt": h})
    scene = load_scene(raw)
    states, results = states_of(scene, steps)
    return scene, states, results


def relaxation_closed_form(km, cm, kk, ck, u0):
    """F(t) of a Burgers element held at u0 from t = 0 (F(0) = K_m u0, u_k(0) = 0). With u = F/K_m + u_m + u_k fixed:
    dF/dt = -K_m (F/C_m + (F - K_k u_k)/C_k), du_k/dt = (F - K_k u_k)/C_k, a linear system whose matrix has trace
    -(K_m/C_m + K_m/C_k + K_k/C_k) and determinant K_m K_k/(C_m C_k); F = c1 exp(l1 t) + c2 exp(l2 t) with
    c1 + c2 = F(0), l1 c1 + l2 c2 = F'(0) = -K_m (1/C_m + 1/C_k) F(0). Returns (F, l1, l2)."""
    trace = -(km / cm + km / ck + kk / ck)
    det = km * kk / (cm * ck)
    root = math.sqrt(trace * trace - 4 * det)
    l1, l2 = (trace + root) / 2, (trace - root) / 2
    f0 = km * u0
    df0 = -km * (1 / cm + 1 / ck) * f0
    c1 = (df0 - l2 * f0) / (l1 - l2)
    c2 = f0 - c1
    return (lambda t: c1 * math.exp(l1 * t) + c2 * math.exp(l2 * t)), l1, l2


def test_relaxation_at_a_held_displacement_follows_the_closed_form():
    # Source: the closed form of the linear ODE system (relaxation_closed_form) against the force on the right-hand
    # fixed disc (drivenForces: the force on body j of pair (1, 2) is F_n n, n = +x). The contacts are new at step 0
    # with all history 0, so du = u0 at step 0: the trapezoid rule treats that as a ramp over the step before t = 0,
    # i.e. (to first order) as the load applied at t = -h/2; against F(t + h/2) the scheme is second order, with an
    # error of order (h l2)^2 / 12 of F(0) (l2 the fast eigenvalue). Against F(t) itself it is off by ~ h |F'| / 2.
    h, steps = 2e-5, 2500
    km, cm, kk, ck = 1e6, 1e4, 5e5, 2e3
    scene, states, results = held_run(h, steps)
    u0 = 0.02 - 0.0199  # the overlap as the scene computes it: R_i + R_j - d
    delta = float(find_contacts(scene, scene.position0, scene.wall_from0, scene.wall_to0).overlap[0])
    assert delta == pytest.approx(u0, rel=1e-12)
    force_of, l1, l2 = relaxation_closed_form(km, cm, kk, ck, delta)
    f0 = km * delta
    shifted, plain = [], []
    for result in results[::25]:
        force = result.driven_force[1, 0]
        shifted.append(abs(force - force_of(result.time + h / 2)) / f0)
        plain.append(abs(force - force_of(result.time)) / f0)
    assert max(shifted) <= (h * l2) ** 2 / 4
    assert max(plain) > 10 * max(shifted)  # (the half-step shift is real)
    # by then the force has relaxed to a fraction of K_m u0 (the slow mode exp(l1 t), l1 = -30.5/s)
    assert results[-1].driven_force[1, 0] < 0.3 * f0
    # the free disc never moved and the two forces on it cancel exactly
    assert all(np.array_equal(s.position[1], [0.0, 0.0]) and np.array_equal(s.velocity[1], [0.0, 0.0]) for s in states)
    assert np.array_equal(results[-1].driven_force[0, :2], -results[-1].driven_force[1, :2])


def test_held_relaxation_ledger_books_the_dashpots_and_its_residual_is_the_first_step_dissipation():
    # Source: docs "Burgers contacts", "Ledger": strain F_n^2/(2 K_m) + K_k u_kn^2/2 (+ the shear's, 0 here), the
    # dissipation of each step ((F_old + F_new)/2) du - (E_new - E_old) into `dashpot`. Nothing moves, so no work is
    # done on the bodies and E_s + D_dash should stay constant; by the trapezoid balance (test_update_formulas_by_hand)
    # each step's dissipation is h (F + F')^2/(4 C_m) + C_k du_k^2/h per contact. The residual (docs "Energy ledger")
    # = E_s(n) - E_s(0) + D_dash(0..n-1), E_s(n) the strain after step n's update. With du = 0 after step 0, step k >= 1
    # books D(k) = -(E_s(k) - E_s(k - 1)), so the sum telescopes: residual(n) = D(0) + E_s(n) - E_s(n - 1). E_s(0) is
    # taken after step 0 has loaded the contacts, while D_dash books step 0's dissipation
    # D(0) = F_1 u0/2 - E_1 = h F_1^2 (1/(4 C_m) + 1/(4 C_k A^2)) per contact (u_k1 = h F_1/(2 C_k A), F_1 = u0/Cc);
    # E_s(n) - E_s(n - 1) is this step's change not yet booked. Both are O(h).
    h, steps = 2e-5, 200
    km, cm, kk, ck = 1e6, 1e4, 5e5, 2e3
    scene, states, results = held_run(h, steps)
    delta = float(find_contacts(scene, scene.position0, scene.wall_from0, scene.wall_to0).overlap[0])
    a, b, cc, dd = burgers_coefficients(km, cm, kk, ck, h)
    f1 = delta / cc
    d0 = h * f1 * f1 * (1 / (4 * cm) + 1 / (4 * ck * a * a))
    assert results[0].ledger.residual == 0.0
    strain0 = results[0].ledger.strain
    for before, result in zip(results[:-1], results[1:]):
        change = result.ledger.strain - before.ledger.strain
        assert result.ledger.residual == pytest.approx(2 * d0 + change, rel=1e-6, abs=1e-12 * strain0)
    # small: O(h), 2 D(0)/E_s(0) ~ h K_m (1/(2 C_m) + 1/(2 C_k)) = 6e-3 here
    assert 2 * d0 < 0.01 * strain0
    # strain: the springs' energy from the stored history, both contacts alike
    history = states[-1].history
    fn, ukn = history.pair_burgers[:, 0], history.pair_burgers[:, 1]
    assert results[-1].ledger.strain == pytest.approx(float(np.sum(burgers_energy(fn, ukn, km, kk))), rel=1e-12)
    # the dashpot term, step by step from the stored forces and Kelvin displacements: the ledger of step n holds the
    # work of steps 0..n-1, step k going from states[k] (history before it; none before step 0) to states[k + 1]
    expected = 0.0
    for before, after in zip(states[:-2], states[1:-1]):
        old = before.history.pair_burgers if before.history.pair_burgers.shape[0] else np.zeros((2, 4))
        new = after.history.pair_burgers
        expected += float(np.sum(h * (old[:, 0] + new[:, 0]) ** 2 / (4 * cm) + ck * (new[:, 1] - old[:, 1]) ** 2 / h))
    assert results[-1].ledger.dashpot == pytest.approx(expected, rel=1e-9)
    assert results[-1].ledger.slip == 0.0 and results[-1].ledger.boundary_work == 0.0


def ledger_scene(fraction: float):
    """Three Burgers discs dropped with spins onto a Burgers floor: impacts, rebounds and sliding (mu = 0.3)."""
    material = burgers_material((2e6, 5e3, 1e6, 2e2), (8e5, 3e3, 4e5, 1e2), friction=0.3, restitution=0.5)
    return load_scene(make_scene(
        materials={"asphalt": material}, gravity=[0, -9.81],
        contactModel={"tangential": "coulomb", "damping": "viscous"},
        particles=[{"kind": "list", "material": "asphalt", "discs": [
            {"x": 0, "y": 0.0102, "radius": 0.01, "vx": 0.3, "vy": -0.5, "spin": -20},
            {"x": 0.03, "y": 0.0115, "radius": 0.0115, "vx": -0.2, "vy": -0.2, "spin": 10},
            {"x": 0.012, "y": 0.035, "radius": 0.008, "vy": -0.3}]}],
        walls=[{"from": [-0.1, 0], "to": [0.1, 0], "material": "asphalt"}],
        measure=[{"name": "all", "centre": [0.01, 0.0], "radius": 0.1}],
        timeStep={"mode": "fixed", "dt": fraction * 1e-4}))


def test_ledger_residual_of_impacts_and_sliding_is_small_and_first_order():
    # Source: docs "Energy ledger" (an O(dt) residual) and "Burgers contacts", "Ledger" (a Burgers contact books all
    # it dissipates, its slip under the Coulomb cap included, in `dashpot`; `slip` stays 0). Halving dt halves it.
    worst = []
    for fraction in (1.0, 0.5):
        scene = ledger_scene(fraction)
        result = run_scene(scene, steps=int(round(0.03 / (fraction * 1e-4))), every=5)
        energy0 = result.samples[0].ledger.kinetic
        assert max(s.contact_count for s in result.samples) >= 2
        assert any(s.measurements[0]["slidingFraction"] for s in result.samples)  # the cap was reached
        last = result.samples[-1].ledger
        assert last.slip == 0.0 and last.dashpot > 0.3 * energy0  # the Burgers dashpots did dissipate
        worst.append(max(abs(s.ledger.residual) for s in result.samples) / energy0)
    assert worst[0] < 0.03
    assert 1.6 < worst[0] / worst[1] < 2.4, worst


# ---------------------------------------------------------------- the pair rule

PAIR_A = ((1e6, 2e4, 5e5, 1e3), (4e5, 1e4, 2e5, 5e2))
PAIR_B = ((3e6, 1e4, 1e6, 3e3), (1e6, 4e4, 3e5, 9e2))


def pair_scene(rolling="none"):
    """Discs: 0 (A) touching 1 (A) and 2 (B); 3 (C, linear) touching 2; all on a floor of A, disc 3 also on a wall of
    C; viscous damping with restitution < 1, rolling friction on every material."""
    materials = {"A": burgers_material(*PAIR_A, restitution=0.5, rollingFriction=0.1),
                 "B": burgers_material(*PAIR_B, restitution=0.6, rollingFriction=0.1),
                 "C": dict(GLASS, restitution=0.7, rollingFriction=0.1)}
    return load_scene(make_scene(
        materials=materials, gravity=[0, -9.81],
        contactModel={"tangential": "coulomb", "damping": "viscous", "rolling": rolling},
        particles=[{"kind": "list", "material": "A", "discs": [
            {"x": 0, "y": 0.0099, "radius": 0.01, "vx": 0.1, "spin": 3},
            {"x": 0.0199, "y": 0.0099, "radius": 0.01, "spin": -2},
            {"x": -0.0199, "y": 0.0099, "radius": 0.01, "material": "B", "vx": 0.2},
            {"x": -0.0398, "y": 0.0099, "radius": 0.01, "material": "C", "spin": 5}]}],
        walls=[{"from": [-0.2, 0], "to": [0.2, 0], "material": "A"},
               {"from": [-0.0497, -0.1], "to": [-0.0497, 0.1], "material": "C"}],
        timeStep={"mode": "fixed", "dt": 1e-5}))


def test_the_pair_rule_means_of_the_two_bodies_and_no_viscous_damping():
    # Source: docs "Burgers contacts": a contact between two bodies (discs or a wall) whose materials both give
    # `burgers` is a Burgers contact, each parameter the mean (a + b)/2 of the two bodies'; any other contact keeps
    # the linear law; a Burgers contact has no viscous damping and no rolling resistance.
    scene = pair_scene()
    state = initial_state(scene)
    contacts = find_contacts(scene, state.position, state.wall_from, state.wall_to)
    pairs = [(int(i), int(j), int(w)) for i, j, w in zip(contacts.i, contacts.j, contacts.w)]
    assert pairs == [(0, 1, -1), (0, 2, -1), (2, 3, -1), (0, -1, 0), (1, -1, 0), (2, -1, 0), (3, -1, 0), (3, -1, 1)]
    # A-A, A-B, B-C (linear), A-floor, A-floor, B-floor, C-floor (linear), C-wall (linear)
    assert list(contacts.burgers) == [True, True, False, True, True, True, False, False]
    a = np.array(PAIR_A).reshape(8)
    b = np.array(PAIR_B).reshape(8)
    np.testing.assert_array_equal(contacts.burgers_params[0], a)  # mean of A and A
    np.testing.assert_allclose(contacts.burgers_params[1], (a + b) / 2, rtol=1e-15)
    np.testing.assert_allclose(contacts.burgers_params[5], (b + a) / 2, rtol=1e-15)
    assert not contacts.burgers_params[[2, 6, 7]].any()
    # the linear contacts keep the series stiffness: B-C is 1e6 in series with 1e6 (B's normalStiffness is GLASS's)
    assert contacts.kn[2] == pytest.approx(5e5, rel=1e-15) and contacts.kn[6] == pytest.approx(5e5, rel=1e-15)
    # a Burgers contact's force is the Burgers update alone: F_n = max(F', 0) from a new contact (du = delta), no
    # dashpot c_n v_n although damping is viscous and e < 1
    forces = contact_forces(scene, state, contacts)
    km, cm, kk, ck = a[:4]
    _, _, cc, _ = burgers_coefficients(km, cm, kk, ck, state.dt)
    assert forces.normal_force[0] == pytest.approx(contacts.overlap[0] / cc, rel=1e-13)
    assert forces.normal_velocity[0] != 0.0  # (a dashpot would have mattered)
    # the linear B-C contact does have its dashpot: disc 2 moves away from disc 3 (v_n != 0), F_n != K_n delta
    assert forces.normal_force[2] != pytest.approx(contacts.kn[2] * contacts.overlap[2], rel=1e-9)
    # applied shear of a Burgers contact = its stored F_s (no dashpot part)
    burgers = contacts.burgers
    np.testing.assert_array_equal(forces.shear_applied[burgers], forces.shear[burgers])


def test_no_rolling_resistance_on_a_burgers_contact():
    # Source: docs "Burgers contacts": "no rolling resistance"; docs "Rolling resistance" for the others.
    scene = pair_scene(rolling="linear")
    state = initial_state(scene)
    contacts = find_contacts(scene, state.position, state.wall_from, state.wall_to)
    forces = contact_forces(scene, state, contacts)
    assert np.all(forces.rolling_moment[contacts.burgers] == 0.0)
    assert np.all(forces.rolling_stiffness[contacts.burgers] == 0.0)
    assert np.all(forces.rolling_moment[~contacts.burgers] != 0.0)  # the linear ones do resist (spins differ)


def test_history_is_kept_and_forgotten_like_the_shear_force():
    # Source: docs "Burgers contacts", "History": F_n, u_kn, delta_prev and with coulomb F_s, u_ks, kept and forgotten
    # like the shear force; a new contact starts with all 0 (so its first du is its whole overlap).
    scene = pair_scene()
    state = initial_state(scene)
    state, _ = step(scene, state)
    history = state.history
    contacts = find_contacts(scene, scene.position0, scene.wall_from0, scene.wall_to0)
    np.testing.assert_array_equal(history.pair_burgers[:, 2], np.where(contacts.burgers[:3], contacts.overlap[:3], 0))
    assert history.pair_burgers[0, 0] > 0 and history.pair_burgers[0, 1] > 0  # F_n and the Kelvin displacement
    assert history.pair_burgers[0, 3] != 0 and history.pair_shear[0] != 0  # shear: disc 0 spins against disc 1
    # a contact that opens is forgotten: move disc 3 (linear) and disc 2 apart from everything
    far = state.position.copy()
    far[2] += [0, 1.0]
    far[3] += [0, 2.0]
    state = replace(state, position=far)
    state, _ = step(scene, state)
    assert [(int(i), int(j)) for i, j in zip(state.history.pair_i, state.history.pair_j)] == [(0, 1)]
    assert list(state.history.wall_i) == [0, 1]


def test_history_exists_without_coulomb():
    # Source: docs "Burgers contacts", "History": F_n, u_kn, delta_prev are kept whatever `tangential` says (with
    # "none" there is no shear history and the shear part is not computed).
    material = burgers_material(*PAIR_A)
    scene = load_scene(make_scene(materials={"A": material},
                                  particles=[{"kind": "list", "material": "A", "discs": [
                                      {"x": 0, "y": 0, "radius": 0.01}, {"x": 0.0199, "y": 0, "radius": 0.01}]}],
                                  timeStep={"mode": "fixed", "dt": 1e-5}))
    state, first = step(scene, initial_state(scene))
    assert state.history.pair_burgers.shape == (1, 4) and state.history.pair_burgers[0, 0] > 0
    assert state.history.pair_shear[0] == 0.0 and state.history.pair_burgers[0, 3] == 0.0
    # the second step starts from the stored state: du = delta - delta_prev
    km, cm, kk, ck = PAIR_A[0]
    a, b, cc, dd = burgers_coefficients(km, cm, kk, ck, 1e-5)
    fn, ukn, dprev, _ = state.history.pair_burgers[0]
    contacts = find_contacts(scene, state.position, state.wall_from, state.wall_to)
    expected = max(burgers_force(fn, ukn, contacts.overlap[0] - dprev, a, b, cc, dd), 0.0)
    forces = contact_forces(scene, state, contacts)
    assert forces.normal_force[0] == pytest.approx(expected, rel=1e-13)


def test_critical_time_step_counts_the_maxwell_stiffness():
    # Source: docs "Burgers contacts", "Critical time step": a Burgers contact counts K_m,n + K_m,s into k_tran and
    # K_m,s R_p^2 into k_rot; a lone disc's candidates include Burgers pairs with its own material and the walls'.
    # A disc (A) resting on a floor of B: k_tran = (K_m,n(A) + K_m,n(B))/2 + (K_m,s(A) + K_m,s(B))/2.
    materials = {"A": burgers_material(*PAIR_A), "B": burgers_material(*PAIR_B)}
    base = dict(materials=materials, contactModel={"tangential": "coulomb"},
                walls=[{"from": [-1, 0], "to": [1, 0], "material": "B"}], timeStep={"mode": "auto"})
    radius = 0.01
    mass = 2500 * math.pi * radius ** 2
    inertia = mass * radius ** 2 / 2
    kn = (PAIR_A[0][0] + PAIR_B[0][0]) / 2
    ks = (PAIR_A[1][0] + PAIR_B[1][0]) / 2
    resting = load_scene(make_scene(particles=[{"kind": "list", "material": "A", "discs": [
        {"x": 0, "y": 0.0099, "radius": radius}]}], **base))
    expected = min(math.sqrt(mass / (kn + ks)), math.sqrt(inertia / (ks * radius ** 2)))
    assert resting.dt_critical0 == pytest.approx(expected, rel=1e-14)
    # the same disc in the air: its candidates are a like disc (A-A: 1e6 + 4e5) and the floor (the mean, above):
    # the stiffest is the floor, 2e6 + 7e5
    lone = load_scene(make_scene(particles=[{"kind": "list", "material": "A", "discs": [
        {"x": 0, "y": 0.5, "radius": radius}]}], **base))
    assert lone.dt_critical0 == pytest.approx(expected, rel=1e-14)
    # without coulomb the shear spring is not used anywhere (docs "Contacts": "K_s is not used anywhere")
    base["contactModel"] = {"tangential": "none"}
    resting = load_scene(make_scene(particles=[{"kind": "list", "material": "A", "discs": [
        {"x": 0, "y": 0.0099, "radius": radius}]}], **base))
    assert resting.dt_critical0 == pytest.approx(math.sqrt(mass / kn), rel=1e-14)


def test_contact_bond_of_a_burgers_pair_uses_the_maxwell_stiffness_and_no_dashpot():
    # Source: docs "Bonds": a contact bond's K_n, K_s, c_n, c_s, mu are "the pair's as for a contact"; for a pair of
    # Burgers materials the contact is a Burgers contact: no viscous damping ("Burgers contacts"), and its
    # stiffnesses (those of its dt_crit) are the Maxwell ones. (A reading of ours, which the TypeScript engine shares.)
    materials = {"A": burgers_material(*PAIR_A, restitution=0.3)}
    scene = load_scene(make_scene(
        materials=materials, contactModel={"tangential": "coulomb", "damping": "viscous"},
        particles=[{"kind": "list", "material": "A", "discs": [
            {"x": 0, "y": 0, "radius": 0.01, "vx": -0.1}, {"x": 0.0201, "y": 0, "radius": 0.01, "vy": 0.2}]}],
        bonds=[{"kind": "contact", "gap": 2e-4, "normalStrength": 1e9, "shearStrength": 1e9}],
        timeStep={"mode": "fixed", "dt": 1e-5}))
    state = initial_state(scene)
    bonds = bond_forces(scene, state)
    # delta = -1e-4 (a gap): delta_0 = delta, so F_el = 0 and F_n = -c_n v_n would be the dashpot alone: it is 0
    np.testing.assert_allclose(bonds.force[0], [0.0, -PAIR_A[1][0] * 0.2 * 1e-5], atol=1e-18)


# ---------------------------------------------------------------- the loader

@pytest.mark.parametrize("change, field", [
    (lambda m: m["burgers"]["normal"].update(maxwellStiffness=0), "materials.A.burgers.normal.maxwellStiffness"),
    (lambda m: m["burgers"]["shear"].update(kelvinViscosity=-1), "materials.A.burgers.shear.kelvinViscosity"),
    (lambda m: m["burgers"]["shear"].update(kelvinStiffness=2e100), "materials.A.burgers.shear.kelvinStiffness"),
    (lambda m: m["burgers"]["normal"].pop("maxwellViscosity"), "materials.A.burgers.normal.maxwellViscosity"),
    (lambda m: m["burgers"].pop("shear"), "materials.A.burgers.shear"),
    (lambda m: m["burgers"].update(extra=1), "materials.A.burgers.extra"),
    (lambda m: m["burgers"]["normal"].update(colour=1), "materials.A.burgers.normal.colour"),
])
def test_bad_burgers_values_name_the_field(change, field):
    # Source: docs "Burgers contacts", "Scene": all > 0; docs/scene-format.md: magnitudes at most 1e100, strict objects
    material = burgers_material(*PAIR_A)
    change(material)
    with pytest.raises(SceneError, match=field.replace(".", r"\.")):
        load_scene(make_scene(materials={"A": material},
                              particles=[{"kind": "list", "material": "A", "discs": [{"x": 0, "y": 0, "radius": 0.01}]}]))


def test_burgers_is_refused_with_the_hertz_law():
    # Source: docs "Burgers contacts": only with contactModel.normal "linear" (path materials.NAME.burgers)
    material = burgers_material(*PAIR_A, shearModulus=1e7, poissonRatio=0.3)
    with pytest.raises(SceneError, match=r"^materials\.A\.burgers: "):
        load_scene(make_scene(materials={"A": material}, contactModel={"normal": "hertz"},
                              particles=[{"kind": "list", "material": "A", "discs": [{"x": 0, "y": 0, "radius": 0.01}]}]))


def test_scene_without_burgers_is_unchanged():
    # Source: docs "Burgers contacts": "any other contact keeps the linear law": a material that gives `burgers`
    # paired with one that does not makes an ordinary contact, bit for bit the scene without the `burgers` key.
    with_key = {"A": burgers_material(*PAIR_A), "C": copy.deepcopy(GLASS)}
    without = {"A": copy.deepcopy(GLASS), "C": copy.deepcopy(GLASS)}
    traces = []
    for materials in (with_key, without):
        scene = load_scene(make_scene(materials=materials, contactModel={"tangential": "coulomb", "damping": "viscous"},
                                      particles=[{"kind": "list", "material": "A", "discs": [
                                          {"x": 0, "y": 0, "radius": 0.01, "vx": 0.5},
                                          {"x": 0.0205, "y": 0.003, "radius": 0.01, "material": "C"}]}],
                                      timeStep={"mode": "fixed", "dt": 1e-5}))
        result = run_scene(scene, steps=300, every=10)
        traces.append([(s.position.tolist(), s.velocity.tolist(), s.spin.tolist(), s.ledger) for s in result.samples])
    assert traces[0] == traces[1]
