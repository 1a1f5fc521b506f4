"""Convergence: the integrator's order (2) and the energy ledger residual's order (1), from fitted slopes."""
import math

import numpy as np

from ref_helpers import GLASS, make_scene
from reference.run import run_scene
from reference.scene import load_scene
from reference.forces import contact_forces
from reference.step import initial_state, step
from reference.contacts import find_contacts


def slope(dts, errors):
    return float(np.polyfit(np.log(dts), np.log(errors), 1)[0])


def test_central_differences_are_second_order():
    # A disc resting on a floor oscillates about its static overlap delta_s = m g / K_n with amplitude
    # a = delta_s / 2 (the contact never opens, so the motion is the linear oscillator
    # y(t) = y_s - a cos(omega t), omega = sqrt(K_n / m), K_n = 5e5 against a glass wall).
    # v(-dt/2) is set to the exact y'(-dt/2) = -a omega sin(omega dt / 2) so the start is consistent.
    # Central differences (seed eq. 48-52) are second order: the fitted slope of max |y_n - y(t_n)| against dt
    # is 2; tolerance 0.15 on the slope (the error constant varies slightly with omega dt = 0.02 .. 0.08).
    g, kn = 9.81, 5e5
    m = 2500 * math.pi * 1e-4
    omega = math.sqrt(kn / m)
    delta_s = m * g / kn
    a = delta_s / 2
    y_s = 0.01 - delta_s
    T = 0.02
    dts, errors = [], []
    for n in (200, 400, 800):
        dt = T / n
        scene = load_scene(make_scene(
            gravity=[0, -g], particles=[{"kind": "list", "material": "glass", "discs": [
                {"x": 0, "y": y_s - a, "radius": 0.01, "vy": -a * omega * math.sin(omega * dt / 2)}]}],
            walls=[{"from": [-1, 0], "to": [1, 0], "material": "glass"}], timeStep={"mode": "fixed", "dt": dt}))
        result = run_scene(scene, steps=n, every=1)
        t = np.array([s.time for s in result.samples])
        y = np.array([s.position[0, 1] for s in result.samples])
        assert all(s.contact_count == 1 for s in result.samples)
        dts.append(dt)
        errors.append(np.max(np.abs(y - (y_s - a * np.cos(omega * t)))))
    assert abs(slope(dts, errors) - 2.0) < 0.15


def test_energy_ledger_residual_is_first_order():
    # A spinning disc dropped on a moving frictional floor, with dashpots (e = 0.3), Coulomb slip, local
    # damping 0.3 and boundary work: every term of the ledger is exercised. docs/model-decisions.md: the
    # residual is O(dt); the fitted slope of |residual at t = 0.1 s| against dt is 1, tolerance 0.15.
    material = dict(GLASS, restitution=0.3)
    dts, residuals = [], []
    for dt in (2e-4, 1e-4, 5e-5):
        scene = load_scene(make_scene(
            gravity=[0, -9.81], materials={"glass": material},
            contactModel={"tangential": "coulomb", "damping": "viscous", "localDamping": 0.3},
            particles=[{"kind": "list", "material": "glass", "discs": [
                {"x": 0, "y": 0.02, "radius": 0.01, "vx": 0.5, "spin": 30}]}],
            walls=[{"from": [-1, 0], "to": [1, 0], "material": "glass", "velocity": [0.1, 0.05]}],
            timeStep={"mode": "fixed", "dt": dt}))
        ledger = run_scene(scene, steps=round(0.1 / dt), every=10 ** 9).last.ledger
        assert ledger.dashpot > 0 and ledger.slip > 0 and ledger.local_damping > 0 and ledger.boundary_work > 0
        dts.append(dt)
        residuals.append(abs(ledger.residual))
    assert abs(slope(dts, residuals) - 1.0) < 0.15


def test_shear_history_persists_and_is_forgotten():
    # Free disc 0 at rest touching prescribed disc 1 that slides along t = (0, 1) (n = (1, 0)) at v = 0.1:
    # v_s = 0.1, so after step 0 the stored F_s = -K_s v_s dt (K_s = 2.5e5, exact inputs, tolerance ulps).
    # The history is keyed by the ordered pair (0, 1); once the pair separates it is forgotten.
    scene = load_scene(make_scene(contactModel={"tangential": "coulomb"}, particles=[
        {"kind": "list", "material": "glass", "discs": [
            {"x": 0, "y": 0, "radius": 0.01}, {"x": 0.0199, "y": 0, "radius": 0.01, "vx": 1, "vy": 0.1,
                                               "motion": "prescribed"}]}],
        timeStep={"mode": "fixed", "dt": 1e-5}))
    state = initial_state(scene)
    state, _ = step(scene, state)
    history = state.history
    assert history.pair_i.tolist() == [0] and history.pair_j.tolist() == [1]
    assert abs(history.pair_shear[0] - (-2.5e5 * 0.1 * 1e-5)) < 1e-15
    contacts = find_contacts(scene, state.position, state.wall_from, state.wall_to)
    forces = contact_forces(scene, state, contacts)
    assert forces.shear_trial[0] < history.pair_shear[0] < 0  # grows from the stored value
    for _ in range(20):  # disc 1 leaves at 1 m/s: 0.01 mm per step
        state, result = step(scene, state)
    assert result.contact_count == 0 and state.history.pair_i.size == 0
