"""Bonds (docs/model-decisions.md "Bonds"; physics.md "Contact bond" and "Parallel bond", seed 3.2.3).

Expected values come from closed forms, each test naming its source. Two recurring facts:
- Central differences (physics.md eq. 50-52) on a linear spring k between masses m_i, m_j give for the relative
  coordinate s the exact recurrence s_{n+1} - 2 s_n + s_{n-1} = -w^2 dt^2 s_n, w^2 = k/mu, mu = m_i m_j/(m_i + m_j);
  with s_0 = 0 and relative velocity v at -dt/2 (the scene's initial velocity) its solution is
  s_n = v dt sin(W n dt)/sin(W dt), cos(W dt) = 1 - w^2 dt^2/2.
- A parallel bond's force is incremental (Fb_n += kb_n A (-v_n dt), v_n at t - dt/2), so its step-n value holds the
  relative motion since t = -dt (the step-0 update uses the velocity at -dt/2): Fb_n = -kb_n A (s_n + v dt), and the
  stretch u_n = s_n + v dt obeys the same recurrence with u_0 = v dt: u_n = v dt sin(W (n + 1) dt)/sin(W dt).
"""
from __future__ import annotations

import copy
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from ref_helpers import ROOT, SCENES, make_scene, states_of
from reference.run import run_scene
from reference.scene import SceneError, load_scene
from reference.trace import trace_document

R = 0.01
GLASS = {"density": 2500, "normalStiffness": 1e6, "shearStiffness": 5e5, "friction": 0.5, "restitution": 1}
STIFF = {"density": 2500, "normalStiffness": 3e6, "shearStiffness": 1e6, "friction": 0.5, "restitution": 1}
STRONG = 1e12  # a strength no test load reaches


def pair_scene(discs, bonds, **overrides) -> dict:
    scene = make_scene(
        materials={"glass": copy.deepcopy(GLASS), "stiff": copy.deepcopy(STIFF)},
        contactModel={"tangential": "coulomb"},
        particles=[{"kind": "list", "material": "glass", "discs": discs}],
        bonds=bonds,
        timeStep={"mode": "fixed", "dt": 1e-5},
        run={"steps": 100},
    )
    scene.update(copy.deepcopy(overrides))
    return scene


def leapfrog_stretch(v, dt, omega, n):
    """s_n = v dt sin(W n dt)/sin(W dt), cos(W dt) = 1 - omega^2 dt^2/2 (see the module docstring)."""
    big_omega = math.acos(1.0 - omega * omega * dt * dt / 2.0) / dt
    return v * dt * np.sin(big_omega * n * dt) / math.sin(big_omega * dt)


def centre_distance(position):
    return float(np.hypot(position[1, 0] - position[0, 0], position[1, 1] - position[0, 1]))


# ------------------------------------------------------------------ (1) contact bond: stiffness and tension break

def test_contact_bond_pulled_apart_breaks_at_the_closed_form_step():
    # Source: docs "Bonds", contact bond F_el = K_n (delta - delta_0) with K_n in series (physics.md eq. 4-7); the
    # leapfrog recurrence of the module docstring; break at the first step with -F_el >= F_nc.
    v, dt = 0.5, 1e-5
    raw = pair_scene([{"x": -R, "y": 0, "radius": R, "vx": -v},
                      {"x": R, "y": 0, "radius": R, "vx": v, "material": "stiff"}],
                     [{"kind": "contact", "gap": 0, "normalStrength": 300, "shearStrength": STRONG}],
                     run={"steps": 120})
    scene = load_scene(raw)
    assert scene.bonds.count == 1 and scene.bonds.delta0[0] == 0.0  # touching: d - 2R = 0 <= gap 0
    kn = 1e6 * 3e6 / (1e6 + 3e6)  # series
    mass = 2500 * math.pi * R * R
    omega = math.sqrt(kn / (mass / 2.0))
    n = np.arange(200)
    force = kn * leapfrog_stretch(2 * v, dt, omega, n)  # the tension -F_el at step n
    expected = int(np.argmax(force >= 300))
    assert 300 - force[expected - 1] > 1e-6 * 300 and force[expected] - 300 > 1e-6 * 300  # no near tie
    # the continuous solution K_n (v/omega) sin(omega t) reaches F_nc within a step of it
    t_break = math.asin(300 * omega / (kn * 2 * v)) / omega
    assert abs(expected * dt - t_break) < 1.5 * dt

    result = run_scene(scene, every=1)
    trace = trace_document(scene, result)
    # the tension -K_n (delta - delta_0) from the sampled positions: below F_nc before the break, at or above it then
    tension = [kn * (centre_distance(np.column_stack([s.position[:, 0], s.position[:, 1]])) - 2 * R)
               for s in result.samples]
    np.testing.assert_allclose(tension[:expected + 1], force[:expected + 1], rtol=1e-9, atol=1e-9)
    assert max(tension[:expected]) < 300 <= tension[expected]
    breaks = trace["summary"]["bondBreaks"]
    assert len(breaks) == 1
    b = breaks[0]
    assert (b["bond"], b["i"], b["j"], b["step"], b["mode"]) == (0, 0, 1, expected, "tension")
    assert b["time"] == pytest.approx(expected * dt, rel=1e-12)
    # (x, y) = x_c = x_i + (R_i - delta/2) n at the break
    at = trace["samples"][expected]
    delta = 2 * R - (at["x"][1] - at["x"][0])
    assert b["x"] == pytest.approx(at["x"][0] + (R - delta / 2), abs=1e-15) and b["y"] == 0.0
    # the bond breaks at the step its force reaches F_nc and does not act at it: it acted at steps 0..expected-1
    assert [s["bonds"] for s in trace["samples"]] == [1] * expected + [0] * (len(trace["samples"]) - expected)
    # from the break step on an ordinary (open) pair: no contact, no force, so the velocity at t (the mean of the
    # half steps) is the same from the break step on, and equals the half-step velocity just before the break
    late = trace["samples"][expected:]
    assert all(s["contacts"] == 0 for s in late)
    assert len({(s["vx"][0], s["vx"][1]) for s in late}) == 1
    before = result.samples[expected - 1]  # vx at t_{expected-1} = (v_{-3/2} + v_{-1/2})/2: still pulled
    assert abs(late[0]["vx"][1]) < abs(before.velocity[1, 0])
    # the ratio: with only a bond, |F_p| = |F_b| on each disc (no gravity), so mean |F_p| / mean |F_b| = 1; at the
    # break step neither a contact nor a bond acts, so the ratio is undefined
    assert all(s["ratio"] == pytest.approx(1.0, rel=1e-12) for s in trace["samples"][1:expected])
    assert trace["samples"][0]["ratio"] is None  # step 0: the bond carries no force yet (0/0)
    assert trace["samples"][expected]["ratio"] is None
    # energy: the released energy is the bond's strain at the break step, K_n (delta - delta_0)^2/2 (no shear here)
    released = kn * (centre_distance(result.samples[expected].position) - 2 * R) ** 2 / 2
    # booked in the ledger of the break step itself (docs "Bonds", "Ledger": "the breaks of step n already in the
    # ledger of step n")
    assert result.samples[expected].ledger.bond_break == pytest.approx(released, rel=1e-12)
    assert result.samples[expected - 1].ledger.bond_break == 0.0
    assert result.samples[expected].ledger.strain == 0.0  # the broken bond's strain is not in E_s at its step


def test_contact_bond_static_force_is_series_stiffness_times_stretch():
    # Source: statics. Disc A rests on two ledges (wall end points), disc B hangs from it by a contact bond made across
    # a gap (delta_0 = -gap: unstressed at t = 0). At rest the bond carries m_B g, so its stretch from the made
    # state is m_B g / K_n with K_n = k_A k_B/(k_A + k_B); the ledges carry (m_A + m_B) g.
    ra, rb, ledge, gap = 0.01, 0.005, 0.006, 1e-4
    ya = math.sqrt(ra * ra - ledge * ledge)
    yb = ya - (ra + rb) - gap
    raw = make_scene(
        gravity=[0, -9.81],
        materials={"steel": {"density": 7800, "normalStiffness": 2e6, "shearStiffness": 1e6, "friction": 0.5,
                             "restitution": 0.2},
                   "glass": {"density": 2500, "normalStiffness": 1e6, "shearStiffness": 5e5, "friction": 0.5,
                             "restitution": 0.2}},
        contactModel={"tangential": "coulomb", "damping": "viscous", "localDamping": 0.7},
        particles=[{"kind": "list", "material": "steel", "discs": [
            {"x": 0, "y": ya, "radius": ra}, {"x": 0, "y": yb, "radius": rb, "material": "glass"}]}],
        walls=[{"from": [-0.03, 0], "to": [-ledge, 0], "material": "steel"},
               {"from": [ledge, 0], "to": [0.03, 0], "material": "steel"}],
        bonds=[{"kind": "contact", "gap": 2e-4, "normalStrength": 1e6, "shearStrength": 1e6}],
        timeStep={"mode": "auto", "fraction": 0.5},
        run={"untilEquilibrium": True, "ratio": 1e-9, "maxSteps": 5000})
    scene = load_scene(raw)
    assert scene.bonds.count == 1 and scene.bonds.delta0[0] == pytest.approx(-gap, rel=1e-9)
    result = run_scene(scene, every=1000)
    assert result.stopped_by == "equilibrium"
    position = result.final_state.position
    stretch = centre_distance(position) - (ra + rb) - gap
    kn = 2e6 * 1e6 / 3e6
    m_a, m_b = 7800 * math.pi * ra * ra, 2500 * math.pi * rb * rb
    assert kn * stretch == pytest.approx(m_b * 9.81, rel=1e-6)
    assert -result.last.wall_force[:, 1].sum() == pytest.approx((m_a + m_b) * 9.81, rel=1e-6)
    assert result.last.contact_count == 2 and result.last.bond_count == 1  # the bonded pair is not a contact


# ------------------------------------------------------------------ (2) parallel bond: tension, bending, shear

def parallel_spec(**overrides):
    spec = {"kind": "parallel", "gap": 2e-4, "radiusMultiplier": 0.8, "normalStiffness": 1e8,
            "shearStiffness": 5e7, "tensileStrength": STRONG, "shearStrength": STRONG}
    spec.update(overrides)
    return spec


def test_parallel_bond_in_tension_force_and_break():
    # Source: physics.md "Parallel bond": Rb = lambda min(R_i, R_j), A = 2 Rb T, Fb_n += kb_n A (-v_n dt), so the
    # bond is an axial spring kb_n A; sigma = -Fb_n/A breaks it at sigma_c. The stretch u_n of the module docstring.
    r_j, thickness, gap, v, dt = 0.008, 0.5, 1e-4, 0.4, 1e-5
    rb = 0.8 * min(R, r_j)
    area = 2 * rb * thickness
    sigma_c = 2.0e4  # the peak is kb_n v_rel/omega = 3.9e4 Pa
    raw = pair_scene([{"x": -R, "y": 0, "radius": R, "vx": -v}, {"x": r_j + gap, "y": 0, "radius": r_j, "vx": v}],
                     [parallel_spec(tensileStrength=sigma_c)], thickness=thickness)
    scene = load_scene(raw)
    bonds = scene.bonds
    assert bonds.parallel[0] and bonds.radius[0] == pytest.approx(rb) and bonds.area[0] == pytest.approx(area)
    assert bonds.inertia[0] == pytest.approx(2 / 3 * rb ** 3 * thickness)
    states, results = states_of(scene, 60)
    m_i, m_j = scene.mass
    omega = math.sqrt(1e8 * area * (m_i + m_j) / (m_i * m_j))
    n = np.arange(60)
    u_closed = leapfrog_stretch(2 * v, dt, omega, n + 1)
    sigma_closed = 1e8 * u_closed
    expected = int(np.argmax(sigma_closed >= sigma_c))
    assert 0 < expected < 59 and abs(sigma_closed[expected] - sigma_c) > 1e-6 * sigma_c
    d0 = centre_distance(states[0].position)
    for k in range(expected + 1):
        u = centre_distance(states[k].position) - d0 + 2 * v * dt  # the stretch since t = -dt
        fbn = states[k + 1].bonds.normal[0]
        assert fbn == pytest.approx(-1e8 * area * u, rel=1e-9)  # force = kb_n A x stretch
        assert u == pytest.approx(u_closed[k], rel=1e-9)
        assert states[k + 1].bonds.intact[0] == (k < expected)
    # it breaks at step `expected` and does not act there: it acted at the step before, not at the break step
    assert results[expected - 1].bond_count == 1 and results[expected].bond_count == 0
    (bond, i, j, at, _, mode, _, _), = states[-1].bond_breaks
    assert (bond, i, j, at, mode) == (0, 0, 1, expected, "tension")
    # nothing of it is applied at the break step: the velocities after it are those before it
    np.testing.assert_array_equal(states[expected + 1].velocity, states[expected].velocity)
    # docs "Bonds": the incremental spring leads the continuous solution (2 v/omega) sin(omega t) by one step's
    # displacement, so the break time is the continuous one within one step either way
    t_continuous = math.asin(sigma_c * omega / (1e8 * 2 * v)) / omega
    assert abs(at * dt - t_continuous) <= dt


def test_parallel_bond_in_bending_moment_and_break():
    # Source: physics.md "Parallel bond": Mb -= kb_n Ib (w_j - w_i) dt, Mb on j and -Mb on i; sigma = |Mb| Rb/Ib.
    # Equal discs spinning at -w and +w: v_n = v_s = 0 (the contact-point velocities w a_i t and -w a_j t cancel), so
    # the bond only bends: I phi'' = -2 kb_n Ib phi for phi = theta_j - theta_i, a rotational spring kb_n Ib per
    # disc (omega^2 = 2 kb_n Ib / I), and it breaks in "tension" when kb_n Rb |phi| reaches sigma_c.
    w, dt, thickness = 20.0, 1e-5, 1.0
    rb = 1.0 * R
    ib = 2 / 3 * rb ** 3 * thickness
    sigma_c = 1.5e4
    raw = pair_scene([{"x": -R - 5e-5, "y": 0, "radius": R, "spin": -w}, {"x": R + 5e-5, "y": 0, "radius": R, "spin": w}],
                     [parallel_spec(radiusMultiplier=1, tensileStrength=sigma_c)])
    scene = load_scene(raw)
    states, results = states_of(scene, 80)
    inertia = scene.inertia[0]
    omega = math.sqrt(2 * 1e8 * ib / inertia)
    n = np.arange(80)
    phi_closed = leapfrog_stretch(2 * w, dt, omega, n + 1)  # incremental: rotation since t = -dt
    expected = int(np.argmax(1e8 * rb * phi_closed >= sigma_c))
    assert 0 < expected < 79 and abs(1e8 * rb * phi_closed[expected] - sigma_c) > 1e-6 * sigma_c
    for k in range(expected + 1):
        angle = states[k].angle
        phi = (angle[1] - angle[0]) + 2 * w * dt
        assert states[k + 1].bonds.moment[0] == pytest.approx(-1e8 * ib * phi, rel=1e-9)  # moment = kb_n Ib x rotation
        assert phi == pytest.approx(phi_closed[k], rel=1e-9)
        assert abs(states[k + 1].bonds.normal[0]) < 1e-12 and abs(states[k + 1].bonds.shear[0]) < 1e-12
    np.testing.assert_array_equal(states[expected].position, states[0].position)  # the centres never move
    (bond, _, _, at, _, mode, _, _), = states[-1].bond_breaks
    assert (bond, at, mode) == (0, expected, "tension")
    assert results[expected - 1].bond_count == 1 and results[expected].bond_count == 0
    np.testing.assert_array_equal(states[expected + 1].spin, states[expected].spin)  # no moment at the break step
    # the continuous solution phi = (2 w/omega) sin(omega t) reaches sigma_c/(kb_n Rb) within one step either way
    t_continuous = math.asin(sigma_c / (1e8 * rb) * omega / (2 * w)) / omega
    assert abs(at * dt - t_continuous) <= dt


def test_parallel_bond_in_shear_breaks_in_shear_mode():
    # Source: physics.md "Parallel bond": tau = |Fb_s|/A >= tau_c breaks it ("shear" when sigma < sigma_c).
    v, dt = 0.3, 1e-5
    tau_c = 1e4
    raw = pair_scene([{"x": -R - 5e-5, "y": 0, "radius": R, "vy": -v}, {"x": R + 5e-5, "y": 0, "radius": R, "vy": v}],
                     [parallel_spec(shearStrength=tau_c)])
    scene = load_scene(raw)
    area = scene.bonds.area[0]
    states, _ = states_of(scene, 40)
    taus = [abs(s.bonds.shear[0]) / area for s in states[1:]]
    (bond, _, _, at, _, mode, _, _), = states[-1].bond_breaks
    assert mode == "shear" and max(taus[:at]) < tau_c <= taus[at]
    assert not states[at + 1].bonds.intact[0] and states[at].bonds.intact[0]
    # the shear spring kb_s A: the shear displacement u_s = (y_j - y_i) - 2 a theta (a = R + 5e-5 the arm; both discs
    # turn alike under the moments -a Fb_s, so the bond does not bend) obeys u_s'' = -kb_s A (2/m + 2 a^2/I) u_s, so
    # tau = kb_s (2 v/omega) sin(omega t) (continuous, small angles); the break time is within one step either way
    # of it (docs "Bonds": the incremental spring leads by one step's displacement)
    m, inertia, arm = scene.mass[0], scene.inertia[0], R + 5e-5
    omega = math.sqrt(5e7 * area * (2 / m + 2 * arm * arm / inertia))
    t_continuous = math.asin(tau_c * omega / (5e7 * 2 * v)) / omega
    assert abs(at * dt - t_continuous) <= dt


# ------------------------------------------------------------------ (3) energy

def bonded_oscillators(dt, steps):
    """A parallel-bonded pair (stretching, bending and shearing at once) and a contact-bonded pair (stretching and
    shearing), undamped, no gravity, no breaks."""
    return pair_scene(
        [{"x": -R, "y": 0, "radius": R, "vx": -0.1, "vy": 0.05, "spin": -5},
         {"x": 0.8 * R + 1.5e-4, "y": 0, "radius": 0.8 * R, "vx": 0.1, "vy": -0.05, "spin": 8},
         {"x": -R, "y": 0.1, "radius": R, "vx": -0.2, "vy": 0.1},
         {"x": R, "y": 0.1, "radius": R, "vx": 0.2, "vy": -0.1, "spin": 3, "material": "stiff"}],
        [{"kind": "parallel", "gap": 2e-4, "normalStiffness": 1e8, "shearStiffness": 5e7, "tensileStrength": STRONG,
          "shearStrength": STRONG, "materials": ["glass"]},
         {"kind": "contact", "gap": 0, "normalStrength": STRONG, "shearStrength": STRONG}],
        timeStep={"mode": "fixed", "dt": dt}, run={"steps": steps})


def test_energy_residual_of_an_elastic_bonded_run_is_second_order():
    # Source: docs "Energy ledger": central differences on a conservative system (the bond forces have a strain
    # energy whose rate is minus their power) leave a bounded residual of O(dt^2): halving dt quarters it.
    worst = []
    for dt, steps in ((2e-5, 300), (1e-5, 600)):
        scene = load_scene(bonded_oscillators(dt, steps))
        assert scene.bonds.count == 2 and list(scene.bonds.parallel) == [True, False]
        result = run_scene(scene, every=1)
        assert not result.bond_breaks and all(s.contact_count == 0 for s in result.samples)
        energy0 = result.samples[0].ledger.kinetic
        assert max(s.ledger.strain for s in result.samples) > 0.3 * energy0  # the bonds really work
        worst.append(max(abs(s.ledger.residual) for s in result.samples) / energy0)
    assert worst[0] < 1e-2
    assert 3.0 < worst[0] / worst[1] < 5.0, worst


def test_released_energy_at_a_break_is_the_bonds_strain_energy():
    # Source: docs "Bonds": a bond whose strength is reached at step n breaks at n and does not act at n; a parallel
    # bond, or a contact bond broken with delta < 0, releases its whole strain energy at t_n (from the forces just
    # computed) into `bondBreak`, "the breaks of step n already in the ledger of step n" ("Ledger"). E_s at step n
    # holds only the bonds that acted, and bondBreak of step n holds the released energy, so the residual shows no
    # dip at n. Across the break (n - 1 to n, and to n + 1) the residual moves by the leapfrog's one-step energy
    # error of a force switched off, |F| |v_n| dt / 2 to first order (the shadow energy
    # 1/2 mu v_{n+1/2}^2 + 1/2 k s_n s_{n+1} of central differences on a spring), bounded here by |F| |v_n| dt.
    for spec, v in ((parallel_spec(tensileStrength=2e4), 0.4),
                    ({"kind": "contact", "gap": 2e-4, "normalStrength": 150, "shearStrength": STRONG}, 0.5)):
        raw = pair_scene([{"x": -R, "y": 0, "radius": R, "vx": -v}, {"x": R + 1e-4, "y": 0, "radius": R, "vx": v}],
                         [spec], run={"steps": 200})
        scene = load_scene(raw)
        states, results = states_of(scene, 120)
        (_, _, _, at, _, mode, _, _), = states[-1].bond_breaks
        assert mode == "tension"
        before, during, after = results[at - 1].ledger, results[at].ledger, results[at + 1].ledger
        assert before.bond_break == 0.0 and before.strain > 0
        assert during.strain == 0.0  # it did not act at its break step
        assert centre_distance(states[at].position) > 2 * R  # delta < 0: no ordinary contact is left behind
        if spec["kind"] == "parallel":  # Fb_n^2/(2 kb_n A), Fb_n computed at the break step (stored)
            area = scene.bonds.area[0]
            fbn = states[at + 1].bonds.normal[0]
            strain = fbn * fbn / (2.0 * 1e8 * area)
            force = abs(fbn)
        else:  # K_n (delta - delta_0)^2/2 with -F_el = K_n (d - 2R - gap), K_n = 5e5 (glass on glass)
            stretch = centre_distance(states[at].position) - 2 * R - 1e-4
            strain = 5e5 * stretch * stretch / 2
            force = 5e5 * stretch
        # all of it, booked at the break step itself, and nothing more after it
        assert during.bond_break == pytest.approx(strain, rel=1e-11)
        assert after.bond_break == during.bond_break and after.strain == 0.0
        bound = force * 2 * v * scene.time_step.dt  # |F| |v_n| dt, v_n = 2 v
        assert abs(after.residual - before.residual) <= bound
        assert abs(during.residual - before.residual) <= bound  # no dip at the break step
        assert strain > 10 * bound  # (so a dip of the released energy would show)


def test_contact_bond_broken_in_shear_hands_its_clamped_shear_to_the_contact():
    # Source: docs "Bonds": a contact bond whose shear strength is reached at step n with delta >= 0 does not act at n;
    # its pair is an ordinary contact already at n, whose old shear (to which the contact loop adds this step's
    # increment) is F_h = clamp(F_s_old, -mu K_n delta, mu K_n delta), F_s_old the bond's stored F_s of step n - 1;
    # it releases its strain at t (F_s = F_s_old - K_s v_s dt) minus K_n delta^2/2 + F_h^2/(2 K_s). Two discs closing
    # (compression) and sliding past each other.
    dt = 1e-5
    raw = pair_scene([{"x": -R, "y": 0, "radius": R, "vx": 0.05, "vy": -0.3},
                      {"x": R, "y": 0, "radius": R, "vx": -0.05, "vy": 0.3}],
                     [{"kind": "contact", "gap": 0, "normalStrength": STRONG, "shearStrength": 40}],
                     materials={"glass": dict(GLASS, friction=0.05), "stiff": STIFF})
    scene = load_scene(raw)
    states, results = states_of(scene, 60)
    (_, _, _, at, _, mode, _, _), = states[-1].bond_breaks
    assert mode == "shear"
    kn, ks, mu = 5e5, 2.5e5, 0.05
    start = states[at]
    position, velocity, spin = start.position, start.velocity, start.spin
    d = centre_distance(position)
    delta = 2 * R - d
    assert delta > 0
    old = start.bonds.shear[0]  # F_s_old: the bond's stored F_s after step at - 1
    shear = states[at + 1].bonds.shear[0]  # the bond's F_s computed at the break step
    assert abs(shear) >= 40 and abs(old) < 40
    # v_s at t - dt/2 as a contact's: n from 0 to 1, t = perp(n), arms a = R - delta/2 (equal discs)
    n = (position[1] - position[0]) / d
    t = np.array([-n[1], n[0]])
    arm = R - delta / 2
    vs = float(np.dot((velocity[1] - spin[1] * arm * t) - (velocity[0] + spin[0] * arm * t), t))
    assert shear == pytest.approx(old - ks * vs * dt, rel=1e-12)
    handed = float(np.clip(old, -mu * kn * delta, mu * kn * delta))
    assert abs(handed) < abs(old)  # the cap matters here
    # the ordinary contact of the break step: Coulomb from F_h (trial F_h - K_s v_s dt, capped at mu K_n delta)
    assert results[at].contact_count == 1 and results[at].bond_count == 0
    trial = handed - ks * vs * dt
    cap = mu * kn * delta
    expected_shear = math.copysign(cap, trial) if abs(trial) > cap else trial
    history = states[at + 1].history
    assert list(history.pair_i) == [0] and list(history.pair_j) == [1]
    assert history.pair_shear[0] == pytest.approx(expected_shear, rel=1e-9)
    released = kn * delta ** 2 / 2 + shear ** 2 / (2 * ks) - (kn * delta ** 2 / 2 + handed ** 2 / (2 * ks))
    # booked in the ledger of the break step itself (docs "Bonds", "Ledger")
    assert results[at].ledger.bond_break == pytest.approx(released, rel=1e-9)
    assert results[at - 1].ledger.bond_break == 0.0
    # the ledger of the break step already holds the ordinary contact's strain K_n delta^2/2 + F_s^2/(2 K_s)
    assert results[at].ledger.strain == pytest.approx(kn * delta ** 2 / 2 + expected_shear ** 2 / (2 * ks), rel=1e-9)
    # the contact's force acts at the break step: the discs' velocities change by it (the bond's would differ)
    assert not np.array_equal(states[at + 1].velocity, states[at].velocity)


# ------------------------------------------------------------------ (4) invariances

def stack(bonded: bool) -> dict:
    """Disc 1 rests on disc 0, which rests on a floor, both at their static overlaps, nudged sideways; friction high
    enough that nothing slides, viscous damping. With a contact bond between 0 and 1 (delta_0 = 0: overlapping)."""
    g = 9.81
    mass = 2500 * math.pi * R * R
    y0 = R - 2 * mass * g / 5e5  # floor contact: K_n = 5e5 (glass on glass)
    y1 = y0 + 2 * R - mass * g / 5e5
    return pair_scene([{"x": 0, "y": y0, "radius": R}, {"x": 0, "y": y1, "radius": R, "vx": 0.01, "spin": 0.5}],
                      [{"kind": "contact", "gap": 0, "normalStrength": STRONG, "shearStrength": STRONG}] if bonded
                      else [],
                      gravity=[0, -g],
                      materials={"glass": dict(GLASS, friction=10, restitution=0.5)},
                      contactModel={"tangential": "coulomb", "damping": "viscous"},
                      walls=[{"from": [-1, 0], "to": [1, 0], "material": "glass"}],
                      timeStep={"mode": "fixed", "dt": 2e-5}, run={"steps": 400})


def test_an_unbroken_compressed_sticking_contact_bond_is_the_ordinary_contact():
    # Source: docs "Bonds": a contact bond's law is the linear contact's without the no-pull clip and the Coulomb cap
    # (delta_0 = 0 for a pair made overlapping), so while the pair stays in compression and sticks, the run is the
    # unbonded run, to round-off (only the count of contacts and the bond keys differ).
    plain_scene, bonded_scene = load_scene(stack(False)), load_scene(stack(True))
    assert bonded_scene.bonds.count == 1
    plain = trace_document(plain_scene, run_scene(plain_scene, every=20))
    bonded = trace_document(bonded_scene, run_scene(bonded_scene, every=20))
    assert not bonded["summary"]["bondBreaks"]
    for a, b in zip(plain["samples"], bonded["samples"]):
        assert a["contacts"] == 2 and b["contacts"] == 1 and b["bonds"] == 1
        for key in ("x", "y", "angle", "vx", "vy", "spin"):
            np.testing.assert_allclose(b[key], a[key], rtol=1e-11, atol=1e-13 * (1 if key in "xy" else 1e3))
        for key in ("kinetic", "gravitational", "strain", "dashpot", "slip", "residual"):
            assert b["energy"][key] == pytest.approx(a["energy"][key], rel=1e-9, abs=1e-15)
        assert b["energy"]["slip"] == 0.0 and b["energy"]["bondBreak"] == 0.0
        if a["ratio"] is not None:
            assert b["ratio"] == pytest.approx(a["ratio"], rel=1e-9)
        np.testing.assert_allclose(b["wallForces"], a["wallForces"], rtol=1e-11)
    assert max(abs(s["vx"][1]) for s in plain["samples"]) > 1e-3  # it did rock


def test_bond_specs_that_bond_nothing_leave_the_trace_unchanged():
    # Source: docs "Bonds": bonds are made only for free pairs within the gap whose materials a spec lists; without
    # any bond no code path changes, so the trace equals the unbonded one bit for bit, bar the two bond keys.
    raw = json.loads((SCENES / "two-discs.json").read_text())  # discs 2 mm apart, colliding head on
    plain_scene = load_scene(raw)
    raw["bonds"] = [{"kind": "contact", "gap": 1e-3, "normalStrength": 1, "shearStrength": 1},
                    {"kind": "parallel", "gap": 0.01, "normalStiffness": 1, "shearStiffness": 1, "tensileStrength": 1,
                     "shearStrength": 1, "materials": ["glass"]}]
    raw["materials"]["rubber"] = dict(raw["materials"]["glass"])
    raw["bonds"][1]["materials"] = ["rubber"]  # no rubber disc
    bonded_scene = load_scene(raw)
    assert bonded_scene.bonds.count == 0
    plain = trace_document(plain_scene, run_scene(plain_scene, steps=300, every=10))
    bonded = trace_document(bonded_scene, run_scene(bonded_scene, steps=300, every=10))
    assert bonded["summary"].pop("bondBreaks") == []
    assert all(s.pop("bonds") == 0 for s in bonded["samples"])
    assert max(s["contacts"] for s in plain["samples"]) == 1  # they did collide
    assert json.dumps(plain) == json.dumps(bonded)


# ------------------------------------------------------------------ making bonds, dt_crit

def test_bonds_are_made_for_free_pairs_by_first_matching_spec_in_pair_order():
    # Source: docs "Bonds", "Making them".
    discs = [{"x": 0.0, "y": 0, "radius": R},                         # 0
             {"x": 0.0205, "y": 0, "radius": R},                      # 1: 0.5 mm from 0
             {"x": 0.0405, "y": 0, "radius": R, "material": "stiff"},  # 2: 0 mm from 1 (touching)
             {"x": 0.0600, "y": 0, "radius": R, "material": "stiff"},  # 3: overlaps 2 by 0.5 mm
             {"x": 0.0, "y": 0.02, "radius": R, "motion": "fixed"},   # 4: driven, touching 0: never bonded
             {"x": 0.0, "y": -0.0203, "radius": R}]                   # 5: 0.3 mm below 0
    specs = [{"kind": "parallel", "gap": 1e-4, "normalStiffness": 1, "shearStiffness": 1, "tensileStrength": 1,
              "shearStrength": 1, "materials": ["stiff"]},
             {"kind": "contact", "gap": 4e-4, "normalStrength": 1, "shearStrength": 2},
             {"kind": "contact", "gap": 1e-3, "normalStrength": 3, "shearStrength": 4, "materials": ["glass"]}]
    scene = load_scene(pair_scene(discs, specs))
    b = scene.bonds
    assert list(zip(b.i.tolist(), b.j.tolist())) == [(0, 1), (0, 5), (1, 2), (2, 3)]
    # (0, 1): 0.5 mm, only the third spec's gap; (0, 5): 0.3 mm, the second; (1, 2): glass-stiff touching, the second
    # (the first needs both stiff); (2, 3): both stiff, overlapping, the first
    assert list(b.normal_strength) == [3, 1, 1, 1] and list(b.parallel) == [False, False, False, True]
    np.testing.assert_allclose(b.delta0, [-5e-4, -3e-4, 0.0, 0.0], atol=1e-15)


def test_critical_time_step_adds_the_bond_stiffness_to_the_lone_contact():
    # Source: docs "Bonds", "Critical time step": a contact bond adds K_n + K_s and K_s R_p^2, a parallel bond
    # (kb_n + kb_s) A and kb_s A R_p^2 + kb_n Ib; a disc with no contact also counts its lone contact (a like disc:
    # K_n + K_s = 5e5 + 2.5e5, K_s R^2). dt_crit = min(sqrt(m/k_tran), sqrt(I/k_rot)) (physics.md eq. 65).
    mass = 2500 * math.pi * R * R
    inertia = mass * R * R / 2
    lone_tran, lone_rot = 7.5e5, 2.5e5 * R * R
    touching = [{"x": -R, "y": 0, "radius": R}, {"x": R, "y": 0, "radius": R}]
    scene = load_scene(pair_scene(touching, [{"kind": "contact", "gap": 0, "normalStrength": 1, "shearStrength": 1}]))
    expected = min(math.sqrt(mass / (7.5e5 + lone_tran)), math.sqrt(inertia / (2.5e5 * R * R + lone_rot)))
    assert scene.dt_critical0 == pytest.approx(expected, rel=1e-12)
    kbn, kbs, area, ib = 4e7, 1e7, 2 * R, 2 / 3 * R ** 3
    scene = load_scene(pair_scene(touching, [parallel_spec(radiusMultiplier=1, normalStiffness=kbn,
                                                           shearStiffness=kbs)]))
    # the parallel-bonded pair also touches: an ordinary contact, so no lone contact
    tran = (kbn + kbs) * area + 7.5e5
    rot = kbs * area * R * R + kbn * ib + 2.5e5 * R * R
    assert scene.dt_critical0 == pytest.approx(min(math.sqrt(mass / tran), math.sqrt(inertia / rot)), rel=1e-12)
    # a bond broken in a step no longer counts in the estimate at its end (auto mode, every step)
    v = 0.5
    raw = pair_scene([{"x": -R, "y": 0, "radius": R, "vx": -v}, {"x": R, "y": 0, "radius": R, "vx": v}],
                     [{"kind": "contact", "gap": 0, "normalStrength": 100, "shearStrength": STRONG}],
                     timeStep={"mode": "auto", "fraction": 0.05, "every": 1}, run={"steps": 100})
    scene = load_scene(raw)
    result = run_scene(scene, every=1)
    (_, _, _, at, *_), = result.bond_breaks
    with_bond = min(math.sqrt(mass / (7.5e5 + lone_tran)), math.sqrt(inertia / (2.5e5 * R * R + lone_rot)))
    alone = min(math.sqrt(mass / lone_tran), math.sqrt(inertia / lone_rot))
    assert result.samples[at].dt_critical == pytest.approx(with_bond, rel=1e-12)
    assert result.samples[at + 1].dt_critical == pytest.approx(alone, rel=1e-12)


# ------------------------------------------------------------------ guards, trace, CLI

def test_a_guard_stop_keeps_the_breaks_of_its_step():
    # Source: docs "Bonds", "Guards": the breaks of the stopping step stay booked (they are listed in the summary).
    raw = pair_scene([{"x": -R, "y": 0, "radius": R, "vx": -0.1}, {"x": R, "y": 0, "radius": R, "vx": 0.1},
                      {"x": 1, "y": 1, "radius": R, "vx": 1e4}],
                     [parallel_spec(tensileStrength=1e-100, materials=["glass"])])
    scene = load_scene(raw)
    result = run_scene(scene, every=1)
    trace = trace_document(scene, result)
    assert trace["summary"]["stoppedBy"] == "guard" and trace["samples"] == []
    assert [(b["bond"], b["step"], b["mode"]) for b in trace["summary"]["bondBreaks"]] == [(0, 0, "tension")]


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "reference.sim", *map(str, args)], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)


def test_cli_writes_the_bond_keys(tmp_path):
    # Source: docs "Bonds", "Trace": `bonds` per sample, `bondBreaks` in the summary, `bondBreak` in the energy.
    out = tmp_path / "trace.json"
    done = run_cli(SCENES / "bonded-pair.json", "--steps", 150, "--every", 50, "--out", out)
    assert done.returncode == 0, done.stderr
    assert "bonds: 2 made" in done.stdout
    trace = json.loads(out.read_text())
    assert [s["bonds"] for s in trace["samples"]] == [2, 1, 1, 1]
    assert all("bondBreak" in s["energy"] for s in trace["samples"])
    (b,) = trace["summary"]["bondBreaks"]
    assert set(b) == {"bond", "i", "j", "step", "time", "mode", "x", "y"} and b["mode"] == "tension"
    last = trace["samples"][-1]["energy"]
    assert last["bondBreak"] > 0
    assert abs(last["residual"]) < 0.05 * trace["samples"][0]["energy"]["kinetic"]


# ------------------------------------------------------------------ (5) validation

HERTZ_GLASS = {"density": 2500, "shearModulus": 1e9, "poissonRatio": 0.3, "friction": 0.5}
BASE = pair_scene([{"x": -R, "y": 0, "radius": R}, {"x": R, "y": 0, "radius": R}],
                  [{"kind": "contact", "gap": 0, "normalStrength": 1, "shearStrength": 1}])


def bad(change):
    scene = copy.deepcopy(BASE)
    change(scene)
    return scene


BAD = [
    (bad(lambda s: (s["contactModel"].update(normal="hertz"), s.update(materials={"glass": HERTZ_GLASS}))),
     'bonds: bonds need contactModel.normal "linear"'),
    (bad(lambda s: s.update(guards={"domain": [-1, -1, 1, 1], "outside": "remove"})),
     'bonds: bonds are refused with guards.outside "remove"'),
    (bad(lambda s: s["bonds"][0].update(materials=["glass", "steel"])), 'bonds[0].materials[1]: unknown material "steel"'),
    (bad(lambda s: s["bonds"][0].update(materials=[])), "bonds[0].materials: must have at least 1"),
    (bad(lambda s: s["bonds"][0].update(colour=1)), "bonds[0].colour: unknown key"),
    (bad(lambda s: s["bonds"][0].update(radiusMultiplier=1)), "bonds[0].radiusMultiplier: unknown key"),
    (bad(lambda s: s["bonds"][0].update(kind="glue")), "bonds[0].kind: must be one of"),
    (bad(lambda s: s["bonds"][0].pop("kind")), "bonds[0].kind: is required"),
    (bad(lambda s: s["bonds"][0].pop("normalStrength")), "bonds[0].normalStrength: is required"),
    (bad(lambda s: s["bonds"][0].update(gap=-1e-3)), "bonds[0].gap: must be >= 0"),
    (bad(lambda s: s["bonds"][0].update(shearStrength=0)), "bonds[0].shearStrength: must be > 0"),
    (bad(lambda s: s["bonds"].append(parallel_spec(radiusMultiplier=0))), "bonds[1].radiusMultiplier: must be > 0"),
    (bad(lambda s: s["bonds"].append(parallel_spec(normalStiffness=-1))), "bonds[1].normalStiffness: must be > 0"),
    (bad(lambda s: s["bonds"].append({"kind": "parallel", "gap": 0})), "bonds[1].normalStiffness: is required"),
    (bad(lambda s: s.update(bonds={})), "bonds: must be an array"),
    (bad(lambda s: s.update(bonds=[1])), "bonds[0]: must be an object"),
    (bad(lambda s: s.update(bonds=s["bonds"] * 101)), "bonds: must have at most 100 items"),
]


@pytest.mark.parametrize("scene, message", BAD, ids=[m.split(": ")[0] + "|" + m.split(": ")[1][:24] for _, m in BAD])
def test_bad_bond_specs_are_refused_naming_the_field(scene, message):
    with pytest.raises(SceneError) as error:
        load_scene(scene)
    assert str(error.value).startswith(message), str(error.value)


def test_an_empty_bond_list_is_no_bonds_whatever_the_contact_model():
    scene = bad(lambda s: (s["contactModel"].update(normal="hertz"), s.update(bonds=[], materials={"glass": HERTZ_GLASS})))
    assert load_scene(scene).bonds is None


def test_a_gap_wider_than_the_largest_radius_is_refused_before_any_bond_is_made():
    # docs/scene-format.md "Physical bounds": a gap of 10 m over 3600 discs of 1 mm would bond all 6,478,200 pairs
    # (above MAX_BONDS, which a gap of at most the largest radius can no longer reach under MAX_PARTICLES).
    raw = pair_scene([], [{"kind": "contact", "gap": 10, "normalStrength": 1, "shearStrength": 1}],
                     particles=[{"kind": "square", "material": "glass", "origin": [0, 0], "rows": 60, "columns": 60,
                                 "radius": 0.001}])
    with pytest.raises(SceneError, match=r"^bonds\.0\.gap: 10 m is more than the largest radius 0\.001 m"):
        load_scene(raw)
