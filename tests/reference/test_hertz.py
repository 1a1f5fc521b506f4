"""Hertz-Mindlin contact law (physics.md eq. 12-15; docs/model-decisions.md "Hertz-Mindlin"): the 3D sphere
formulas PFC2D uses, applied to discs. Kernels by hand, a head-on impact against Hertz theory, the lone-disc
critical time step by hand, and the loader's rules for the new material keys."""
import math

import numpy as np
import pytest

from ref_helpers import make_scene
from reference.contacts import find_contacts
from reference.laws import (hertz_coefficient, hertz_effective_radius, hertz_normal, hertz_wall_radius, mean,
                            mindlin_shear_stiffness)
from reference.run import run_scene
from reference.scene import SceneError, load_scene, validate_scene
from reference.forces import contact_forces
from reference.step import initial_state
from reference.timestep import damping_factor

GLASS_H = {"density": 2500, "shearModulus": 1e8, "poissonRatio": 0.25, "friction": 0.5}
HERTZ = {"normal": "hertz", "tangential": "coulomb"}


def close(a, b, rel=1e-13):
    return math.isclose(float(a), float(b), rel_tol=rel, abs_tol=0.0)


# ---------------------------------------------------------------- kernels

# The hand case: R_i = 0.015, R_j = 0.03 -> R* = 2 * 0.015 * 0.03 / 0.045 = 0.0009 / 0.045 = 0.02 m.
# G_i = 1e9, G_j = 3e9 -> G = 2e9 Pa; nu_i = 0.2, nu_j = 0.3 -> nu = 0.25.
# A = 2 G sqrt(2 R*) / (3 (1 - nu)) = 2 * 2e9 * sqrt(0.04) / (3 * 0.75) = 8e8 / 2.25 = 3.2e9/9 = 3.5556e8 N/m^1.5.
# delta = 1e-4 m: k_n = A sqrt(delta) = A * 1e-2 = 3.2e7/9; F_el = k_n delta = 3200/9 = 355.56 N;
# K_t = 3/2 k_n = 1.6e7/3 = 5.3333e6 N/m.
# K_s = 2 (3 G^2 (1 - nu) R*)^(1/3) / (2 - nu) F_el^(1/3) = 2 (3 * 4e18 * 0.75 * 0.02 * 3200/9)^(1/3) / 1.75
#     = 2 (1.8e17 * 3200/9)^(1/3) / 1.75 = 2 (6.4e19)^(1/3) / 1.75 = 2 * 4e6 / 1.75 = 3.2e7/7 = 4.5714e6 N/m.
# Tolerance: a few operations' round-off, 1e-13 relative.
R_STAR, G_MEAN, NU_MEAN, A_HAND, DELTA = 0.02, 2e9, 0.25, 3.2e9 / 9, 1e-4
F_EL_HAND, K_T_HAND, K_S_HAND = 3200 / 9, 1.6e7 / 3, 3.2e7 / 7


def test_kernels_by_hand():
    assert close(hertz_effective_radius(0.015, 0.03), R_STAR)
    assert hertz_wall_radius(0.01) == 0.02  # disc-wall: R* = 2 R_i
    assert mean(1e9, 3e9) == G_MEAN and close(mean(0.2, 0.3), NU_MEAN)
    coefficient = hertz_coefficient(G_MEAN, NU_MEAN, R_STAR)
    assert close(coefficient, A_HAND)
    elastic, tangent = hertz_normal(coefficient, DELTA)
    assert close(elastic, F_EL_HAND) and close(tangent, K_T_HAND)
    assert close(mindlin_shear_stiffness(G_MEAN, NU_MEAN, R_STAR, elastic), K_S_HAND)
    # zero overlap: no force, no stiffness (a touching Hertz contact is infinitely soft)
    elastic0, tangent0 = hertz_normal(coefficient, 0.0)
    assert elastic0 == 0.0 and tangent0 == 0.0
    assert mindlin_shear_stiffness(G_MEAN, NU_MEAN, R_STAR, 0.0) == 0.0


def _pair_scene(damping="none", restitution=1.0, vx_j=0.0, vy_j=0.0):
    """The hand case as a scene: disc 0 (R 0.015, "a": G 1e9, nu 0.2), disc 1 (R 0.03, "b": G 3e9, nu 0.3),
    overlap 1e-4 along x (d = 0.045 - 1e-4 = 0.0449)."""
    a = {"density": 2500, "shearModulus": 1e9, "poissonRatio": 0.2, "friction": 0.5, "restitution": restitution}
    b = {"density": 2500, "shearModulus": 3e9, "poissonRatio": 0.3, "friction": 0.4, "restitution": restitution}
    return load_scene(make_scene(
        materials={"a": a, "b": b}, contactModel=dict(HERTZ, damping=damping),
        particles=[{"kind": "list", "material": "a", "discs": [
            {"x": 0, "y": 0, "radius": 0.015},
            {"x": 0.0449, "y": 0, "radius": 0.03, "material": "b", "vx": vx_j, "vy": vy_j}]}]))


def test_contact_parameters_and_forces_of_a_pair():
    # find_contacts carries K_t (in kn), K_s and F_el of the hand case; the overlap 0.045 - 0.0449 is 1e-4 to
    # ~1e-13 relative (0.0449 is not exact in binary), and F_el ~ delta^1.5, K ~ delta^0.5: tolerance 1e-11.
    scene = _pair_scene()
    state = initial_state(scene)
    contacts = find_contacts(scene, state.position, state.wall_from, state.wall_to)
    assert contacts.count == 1
    assert close(contacts.overlap[0], DELTA, 1e-11)
    assert close(contacts.elastic[0], F_EL_HAND, 1e-11)
    assert close(contacts.kn[0], K_T_HAND, 1e-11)
    assert close(contacts.ks[0], K_S_HAND, 1e-11)
    # at rest, no damping: F_n = F_el pushes j along +x; no shear
    forces = contact_forces(scene, state, contacts)
    assert close(forces.normal_force[0], F_EL_HAND, 1e-11) and forces.shear_applied[0] == 0.0
    # strain energy 2/5 F_el delta = 0.4 * 3200/9 * 1e-4 = 0.0142222 J (the integral of A delta^1.5)
    result = run_scene(scene, steps=1)
    assert close(result.last.ledger.strain, 0.4 * F_EL_HAND * DELTA, 1e-11)


def test_dashpot_uses_the_tangent_stiffness_and_the_cap_is_mu_f_el():
    # e = 0.5: beta = 0.2154537619662468; m = m_i m_j / (m_i + m_j), m_k = 2500 pi R_k^2 (disc model, t = 1).
    # Disc 1 closes at v_n = -0.1 and slides along +y at v_s = 10 (far beyond sticking in one step):
    # F_n = F_el - c_n v_n with c_n = 2 beta sqrt(K_t m); shear capped at mu F_el, mu = min(0.5, 0.4) = 0.4,
    # sliding, so no shear dashpot; the trial F_s* = -K_s v_s dt is on the negative side: F_s = -0.4 F_el.
    scene = _pair_scene(damping="viscous", restitution=0.5, vx_j=-0.1, vy_j=10.0)
    state = initial_state(scene)
    contacts = find_contacts(scene, state.position, state.wall_from, state.wall_to)
    forces = contact_forces(scene, state, contacts)
    beta = 0.2154537619662468
    m0, m1 = 2500 * math.pi * 0.015 ** 2, 2500 * math.pi * 0.03 ** 2
    mass = m0 * m1 / (m0 + m1)
    cn = 2 * beta * math.sqrt(K_T_HAND * mass)
    assert close(forces.normal_force[0], F_EL_HAND + cn * 0.1, 1e-11)
    assert bool(forces.sliding[0])
    assert close(forces.shear[0], -0.4 * F_EL_HAND, 1e-11) and forces.shear_applied[0] == forces.shear[0]
    assert close(forces.shear_trial[0], -K_S_HAND * 10.0 * state.dt, 1e-11)


# ---------------------------------------------------------------- head-on impact against Hertz theory

def hertz_duration_constant() -> float:
    """C = 2 * integral_0^1 dx / sqrt(1 - x^(5/2)), by Gauss-Legendre after x = 1 - s^2 (which removes the
    inverse-square-root end point: the integrand becomes 2 s / sqrt(1 - (1 - s^2)^(5/2)), smooth at s = 0)."""
    s, weight = np.polynomial.legendre.leggauss(200)
    s = 0.5 * (s + 1.0)
    integrand = 2.0 * s / np.sqrt(1.0 - (1.0 - s * s) ** 2.5)
    return 2.0 * float(np.sum(0.5 * weight * integrand))


def test_duration_constant():
    # Closed form: integral_0^1 (1 - x^(5/2))^(-1/2) dx = (2/5) B(2/5, 1/2) = (2/5) Gamma(2/5) Gamma(1/2) / Gamma(9/10)
    # = 1.47161..., so C = 2.94322...; the quadrature converges algebraically (the (1 - s^2)^(5/2) end): 1e-6.
    exact = 2 * 0.4 * math.gamma(0.4) * math.gamma(0.5) / math.gamma(0.9)
    assert abs(hertz_duration_constant() - exact) < 1e-6
    assert abs(exact - 2.9432) < 1e-4


def test_head_on_hertz_impact_of_equal_discs():
    # Two equal discs, R = 0.01, rho = 2500 (m = 0.25 pi kg each, m_eff = m/2), G = 1e8, nu = 0.3, no damping,
    # approach speed v = 1 m/s. A = 2 G sqrt(2 R*) / (3 (1 - nu)) with R* = R. Energy: 1/2 m_eff v^2 = 2/5 A d^2.5,
    # so delta_max = (5 m_eff v^2 / (4 A))^(2/5) (= 1.058e-3 m, 0.106 R), t_c = C delta_max / v (= 3.115e-3 s).
    # dt = t_c / 1000 (fixed). The stiffest moment is the peak: omega = sqrt(K_t(delta_max) / m_eff), omega dt =
    # 4.03e-3 (omega t_c = sqrt(15/8) C = 4.03). Tolerances, from the leapfrog's O((omega dt)^2) relative error
    # (the Hertz force is C^1 at delta = 0, so entering and leaving the contact adds no O(dt) impulse):
    # - peak overlap: sampling at the steps adds at most a dt^2 / 8 (a the peak deceleration) = (omega dt)^2/12
    #   relative; tolerance (omega dt)^2 relative (1.6e-5; measured 2e-7);
    # - duration: counted in whole steps (contact_count per step), so +-dt, plus (omega dt)^2 t_c;
    # - restitution 1 and the energy ledger: (omega dt)^2 relative (measured 2e-8 and 1.5e-6).
    radius, shear_modulus, nu, v = 0.01, 1e8, 0.3, 1.0
    material = {"density": 2500, "shearModulus": shear_modulus, "poissonRatio": nu, "friction": 0.5}
    m = 2500 * math.pi * radius ** 2
    m_eff = m / 2
    a = 2 * shear_modulus * math.sqrt(2 * radius) / (3 * (1 - nu))
    delta_max = (5 * m_eff * v * v / (4 * a)) ** 0.4
    c = hertz_duration_constant()
    t_c = c * delta_max / v
    omega_dt = math.sqrt(1.5 * a * math.sqrt(delta_max) / m_eff) * t_c / 1000
    assert 4e-3 < omega_dt < 4.1e-3
    dt = t_c / 1000
    gap = 1e-5  # the discs start 10 um apart, so the contact begins between steps
    scene = load_scene(make_scene(
        materials={"glass": material}, contactModel={"normal": "hertz"},
        particles=[{"kind": "list", "material": "glass", "discs": [
            {"x": -radius - gap / 2, "y": 0, "radius": radius, "vx": v / 2},
            {"x": radius + gap / 2, "y": 0, "radius": radius, "vx": -v / 2}]}],
        timeStep={"mode": "fixed", "dt": dt}))
    result = run_scene(scene, steps=int(1.2 * (gap / v + t_c) / dt), every=1)
    overlap = np.array([2 * radius - (s.position[1, 0] - s.position[0, 0]) for s in result.samples])
    in_contact = np.array([s.contact_count for s in result.samples])
    tolerance = omega_dt ** 2
    assert abs(overlap.max() / delta_max - 1) < tolerance
    assert abs(in_contact.sum() * dt - t_c) < dt + tolerance * t_c
    # one contact period only, and the discs separate at the approach speed (e = 1)
    assert np.count_nonzero(np.diff(in_contact) != 0) == 2
    last = result.last
    assert last.contact_count == 0
    assert abs((last.velocity[1, 0] - last.velocity[0, 0]) / v - 1) < tolerance
    # ledger: 2/5 F_el delta makes E_k + E_s constant; at the peak nearly all energy is strain energy
    e0 = 0.5 * m_eff * v * v
    assert max(abs(s.ledger.residual) for s in result.samples) < tolerance * e0
    peak = result.samples[int(np.argmax(overlap))].ledger
    assert abs(peak.strain / e0 - 1) < 1e-3  # the kinetic energy left at the nearest step: (omega dt)^2 order
    assert last.ledger.dashpot == 0.0 and last.ledger.slip == 0.0


def test_oblique_damped_frictional_hertz_impact_on_a_wall_books_its_energy():
    # A spinning disc hits a steel wall obliquely, viscous (e = 0.5) and Coulomb: the dashpot and slip take energy,
    # and the ledger residual is O(dt) (the dashpot uses v at t - dt/2): halving dt must roughly halve it
    # (measured ratio 0.485; the bound 0.6 leaves room for the O(1) part of F_s^2 / (2 K_s), which is not a
    # potential while K_s changes with F_el).
    glass = dict(GLASS_H, poissonRatio=0.3, friction=0.3, restitution=0.5)
    steel = {"density": 7800, "shearModulus": 8e9, "poissonRatio": 0.28, "friction": 0.5, "restitution": 0.8}

    def run(dt):
        scene = load_scene(make_scene(
            materials={"glass": glass, "steel": steel}, contactModel=dict(HERTZ, damping="viscous"),
            particles=[{"kind": "list", "material": "glass", "discs": [
                {"x": 0, "y": 0.0101, "radius": 0.01, "vx": 0.8, "vy": -1.0, "spin": -30}]}],
            walls=[{"from": [-1, 0], "to": [1, 0], "material": "steel"}],
            timeStep={"mode": "fixed", "dt": dt}))
        result = run_scene(scene, steps=int(0.004 / dt), every=1)
        e0 = result.samples[0].ledger.kinetic
        return result, max(abs(s.ledger.residual) for s in result.samples) / e0, e0

    coarse, residual_coarse, e0 = run(3e-5)
    fine, residual_fine, _ = run(1.5e-5)
    for result in (coarse, fine):
        ledger = result.last.ledger
        assert result.last.contact_count == 0 and result.last.velocity[0, 1] > 0
        assert 0 < ledger.dashpot < e0 and 0 < ledger.slip < e0
        assert all(np.isfinite(s.ledger.strain) for s in result.samples)
    assert residual_fine < 0.6 * residual_coarse
    assert residual_fine < 0.02


# ---------------------------------------------------------------- critical time step

def test_lone_disc_critical_time_step_by_hand():
    # Disc R = 0.01, rho = 2500, disc model: m = 0.25 pi = 0.78539816 kg, I = m R^2 / 2 = 3.9269908e-5 kg m^2.
    # delta_ref = 0.01 R = 1e-4 m, sqrt(delta_ref) = 0.01.
    # Like disc: R* = 0.01, G = 1e8, nu = 0.25: A = 2e8 sqrt(0.02) / 2.25 = 1.2570787e7; k_n = 1.2570787e5;
    #   K_t = 1.8856181e5; F_el = 12.570787 (= 20 sqrt 2 / 2.25); 3 G^2 (1 - nu) R* F_el = 2.25e14 * 12.570787
    #   = 2 sqrt(2) e15, cube root sqrt(2) e5: K_s = 2 sqrt(2) e5 / 1.75 = 1.6162441e5; K_t + K_s = 3.5018622e5.
    # Steel wall (G 3e8, nu 0.35): means G = 2e8, nu = 0.3, R* = 2 R = 0.02: A = 4e8 * 0.2 / 2.1 = 3.8095238e7;
    #   K_t = 1.5 A 0.01 = 4e6/7 = 5.7142857e5; F_el = A 1e-6 = 800/21; 3 * 4e16 * 0.7 * 0.02 * 800/21 = 6.4e16,
    #   cube root 4e5: K_s = 8e5 / 1.7 = 4.7058824e5; K_t + K_s = 1.0420168e6 -- the stiffest, both in k_tran and K_s.
    # sqrt(m / 1.0420168e6) = 8.6818e-4 s; sqrt(I / (4.7058824e5 * 1e-4)) = 9.1351e-4 s: dt_crit = 8.6818e-4 s.
    # Tolerance 1e-13 relative (round-off of a few operations).
    m = 2500 * math.pi * 1e-4
    inertia = m * 1e-4 / 2
    kt_like, ks_like = 1.5 * 2e8 * math.sqrt(0.02) / 2.25 * 0.01, 2 * math.sqrt(2) * 1e5 / 1.75
    kt_wall, ks_wall = 4e6 / 7, 8e5 / 1.7
    assert kt_wall + ks_wall > kt_like + ks_like and ks_wall > ks_like
    expected = min(math.sqrt(m / (kt_wall + ks_wall)), math.sqrt(inertia / (ks_wall * 1e-4)))
    assert abs(expected - 8.6818e-4) < 1e-8
    steel = {"density": 7800, "shearModulus": 3e8, "poissonRatio": 0.35, "friction": 0.3}
    wall = {"from": [5, 5], "to": [6, 5], "material": "steel"}
    scene = load_scene(make_scene(materials={"glass": GLASS_H, "steel": steel}, contactModel=HERTZ, walls=[wall]))
    assert close(scene.dt_critical0, expected)
    # without the wall: the like disc, sqrt(m / 3.5018622e5) = 1.4976e-3 s (rotation: sqrt(I / 16.162) = 1.5588e-3)
    scene = load_scene(make_scene(materials={"glass": GLASS_H}, contactModel=HERTZ))
    assert close(scene.dt_critical0, math.sqrt(m / (kt_like + ks_like)))
    assert abs(scene.dt_critical0 - 1.4976e-3) < 1e-7
    # tangential none: K_s = 0, only K_t: sqrt(m / 1.8856181e5)
    scene = load_scene(make_scene(materials={"glass": GLASS_H}, contactModel={"normal": "hertz"}))
    assert close(scene.dt_critical0, math.sqrt(m / kt_like))
    # viscous damping: times sqrt(1 + beta^2) - beta, beta of e = 0.5
    damped = dict(GLASS_H, restitution=0.5)
    scene = load_scene(make_scene(materials={"glass": damped}, contactModel=dict(HERTZ, damping="viscous")))
    beta = 0.2154537619662468
    assert close(damping_factor(scene), math.sqrt(1 + beta * beta) - beta)
    assert close(scene.dt_critical0, math.sqrt(m / (kt_like + ks_like)) * (math.sqrt(1 + beta * beta) - beta))


def test_critical_time_step_from_a_hertz_contact():
    # The hand pair (overlap 1e-4) counts at max(delta, 0.01 min(R_i, R_j)) = 1.5e-4 (docs/model-decisions.md):
    # K_t ~ delta^(1/2) and K_s ~ F_el^(1/3) ~ delta^(1/2), so both are the hand values times sqrt(1.5):
    # k_tran = (1.6e7/3 + 3.2e7/7) sqrt(1.5) N/m; the rotational term sqrt(m_p / (2 K_s)) is longer, and the lighter
    # disc (R 0.015, m = 2500 pi 2.25e-4) governs. Tolerance as the overlap's.
    scene = _pair_scene()
    m_small = 2500 * math.pi * 0.015 ** 2
    assert close(scene.dt_critical0, math.sqrt(m_small / ((K_T_HAND + K_S_HAND) * math.sqrt(1.5))), 1e-11)


# ---------------------------------------------------------------- loader

def test_hertz_needs_shear_modulus_and_poisson_ratio():
    for missing in ("shearModulus", "poissonRatio"):
        material = {k: v for k, v in GLASS_H.items() if k != missing}
        with pytest.raises(SceneError) as error:
            load_scene(make_scene(materials={"glass": material}, contactModel={"normal": "hertz"}))
        assert str(error.value).startswith(f"materials.glass.{missing}: is required"), str(error.value)
    # every material, also one no disc uses (here a wall-only material without G)
    steel = {"density": 7800, "normalStiffness": 1e7, "shearStiffness": 5e6, "friction": 0.3}
    with pytest.raises(SceneError, match=r"^materials\.steel\.shearModulus: is required"):
        load_scene(make_scene(materials={"glass": GLASS_H, "steel": steel}, contactModel={"normal": "hertz"}))


def test_linear_still_needs_the_stiffnesses():
    linear_only_g = {k: v for k, v in GLASS_H.items()}
    with pytest.raises(SceneError, match=r"^materials\.glass\.normalStiffness: is required"):
        load_scene(make_scene(materials={"glass": linear_only_g}))
    with pytest.raises(SceneError, match=r"^materials\.glass\.shearStiffness: is required"):
        load_scene(make_scene(materials={"glass": dict(GLASS_H, normalStiffness=1e6)},
                              contactModel={"normal": "linear"}))


def test_hertz_without_stiffnesses_is_valid_and_the_unused_keys_are_optional():
    scene = load_scene(make_scene(materials={"glass": GLASS_H}, contactModel={"normal": "hertz"}))
    assert scene.normal == "hertz" and np.isnan(scene.materials.normal_stiffness[0])
    # linear with G and nu given as well: valid, G and nu unused (the lone disc's dt is the linear one)
    both = dict(GLASS_H, normalStiffness=1e6, shearStiffness=5e5)
    scene = load_scene(make_scene(materials={"glass": both}))
    assert scene.normal == "linear"
    assert close(scene.dt_critical0, math.sqrt(2500 * math.pi * 1e-4 / 5e5))
    spec = validate_scene(make_scene(materials={"glass": GLASS_H}, contactModel={"normal": "hertz"}))
    assert spec["contactModel"]["normal"] == "hertz"
    assert spec["materials"]["glass"]["shearModulus"] == 1e8 and spec["materials"]["glass"]["poissonRatio"] == 0.25


@pytest.mark.parametrize("key, value, message", [
    ("shearModulus", 0, "must be > 0"),
    ("shearModulus", -1e9, "must be > 0"),
    ("shearModulus", 1e-101, "must be >= 1e-100"),
    ("shearModulus", 1e101, "must be within"),
    ("shearModulus", "1e9", "must be a number"),
    ("poissonRatio", 0.5, "must be in [0, 0.5)"),
    ("poissonRatio", -0.1, "must be in [0, 0.5)"),
    ("poissonRatio", True, "must be a number"),
    ("normalStiffness", -1, "must be > 0"),  # unused with hertz, still checked when given
])
def test_bad_hertz_material_values_name_the_field(key, value, message):
    with pytest.raises(SceneError) as error:
        load_scene(make_scene(materials={"glass": dict(GLASS_H, **{key: value})}, contactModel={"normal": "hertz"}))
    assert str(error.value).startswith(f"materials.glass.{key}: {message}"), str(error.value)
    # the same bounds apply under the linear law, where G and nu are optional
    if key != "normalStiffness":
        linear = dict(GLASS_H, normalStiffness=1e6, shearStiffness=5e5, **{key: value})
        with pytest.raises(SceneError, match=rf"^materials\.glass\.{key}: "):
            load_scene(make_scene(materials={"glass": linear}))


def test_poisson_ratio_zero_is_allowed_and_unknown_normal_refused():
    load_scene(make_scene(materials={"glass": dict(GLASS_H, poissonRatio=0)}, contactModel={"normal": "hertz"}))
    with pytest.raises(SceneError, match=r"^contactModel\.normal: must be one of"):
        load_scene(make_scene(contactModel={"normal": "mindlin"}))
