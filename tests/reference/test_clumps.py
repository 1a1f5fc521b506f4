"""Clumps (docs/model-decisions.md "Clumps"; docs/scene-format.md `clump`, `randomClump`): the union's mass
properties, placement, rigid motion, no self-contact, impacts against rigid-body closed forms, the loader's refusals.
Each test states its expected value, source and tolerance."""
import copy
import math

import numpy as np
import pytest
from scipy import integrate

from ref_helpers import GLASS, make_scene
from reference.clumps import TWO_PI, clump_body, random_clumps, template_members, union_properties
from reference.contacts import find_contacts
from reference.rng import mulberry32_sequence
from reference.run import run_scene
from reference.scene import SceneError, build_scene, load_scene, read_scene
from reference.step import initial_state, step
from reference.trace import csv_header, trace_header

EPS = np.finfo(float).eps
DENSITY = GLASS["density"]


def clump_scene(clumps: list[dict], **overrides) -> dict:
    return make_scene(particles=[{"kind": "clump", "material": "glass", "clumps": clumps}], **overrides)


def dumbbell(x=0.0, y=0.0, angle=0.0, half=0.01, radius=0.01, **velocity) -> dict:
    """Two equal members at (-half, 0) and (half, 0) of the body frame."""
    return {"x": x, "y": y, "angle": angle, **velocity,
            "members": [{"x": -half, "y": 0.0, "radius": radius}, {"x": half, "y": 0.0, "radius": radius}]}


# ---------------------------------------------------------------- the union's mass properties

def slab_integrals(members):
    """(A, S_x, S_y, J about the origin) of the union of discs, integrated independently of the arcs: in x by
    adaptive quadrature (scipy quad, with every circle's ends and every pair's intersection abscissae as break
    points), in y exactly over the merged vertical chords."""
    def chords(x):
        spans = []
        for a, b, r in members:
            if abs(x - a) < r:
                h = math.sqrt(r * r - (x - a) ** 2)
                spans.append((b - h, b + h))
        spans.sort()
        merged = []
        for low, high in spans:
            if merged and low <= merged[-1][1]:
                merged[-1][1] = max(merged[-1][1], high)
            else:
                merged.append([low, high])
        return merged

    def moment(x, power_x, power_y):
        return sum(x ** power_x * (high ** (power_y + 1) - low ** (power_y + 1)) / (power_y + 1)
                   for low, high in chords(x))

    points = sorted({a + s * r for a, _, r in members for s in (-1, 1)} | set(_intersections(members)))
    low, high = points[0], points[-1]

    def quad(power_x, power_y):
        return integrate.quad(moment, low, high, args=(power_x, power_y), points=points[1:-1], limit=400,
                              epsabs=0.0, epsrel=1e-13)[0]

    return quad(0, 0), quad(1, 0), quad(0, 1), quad(2, 0) + quad(0, 2)


def _intersections(members):
    out = []
    for k, (a1, b1, r1) in enumerate(members):
        for a2, b2, r2 in members[k + 1:]:
            d = math.hypot(a2 - a1, b2 - b1)
            if abs(r1 - r2) < d < r1 + r2:
                along = (d * d + r1 * r1 - r2 * r2) / (2 * d)
                h = math.sqrt(r1 * r1 - along * along)
                ux, uy = (a2 - a1) / d, (b2 - b1) / d
                out += [a1 + along * ux - h * uy, a1 + along * ux + h * uy]
    return out


def test_one_member_is_a_disc():
    # docs "Clumps", checks: one disc gives A = pi r^2, J = pi r^4 / 2 (about its centre, wherever it is in the body
    # frame). Tolerance: a few ulps of the arc sums.
    r = 0.3
    body = union_properties([(0.7, -0.2, r)])
    assert body["area"] == pytest.approx(math.pi * r * r, rel=8 * EPS)
    assert body["polar"] == pytest.approx(math.pi * r ** 4 / 2, rel=16 * EPS)
    assert body["centre"] == pytest.approx((0.7, -0.2), rel=8 * EPS)
    assert body["reach"] == pytest.approx([r], rel=1e-12, abs=1e-15)


def test_two_overlapping_members_lose_their_lens():
    # Two members of radius r at distance d < 2 r: A = 2 pi r^2 - lens, the lens of two equal circles
    # 2 r^2 acos(d / 2r) - (d/2) sqrt(4 r^2 - d^2) (the circle-circle intersection area); c at the midpoint by
    # symmetry; J against the slab quadrature of the union (an independent integration, accurate to ~1e-12).
    r, d = 0.01, 0.012
    members = [(-d / 2 + 0.003, 0.001, r), (d / 2 + 0.003, 0.001, r)]
    lens = 2 * r * r * math.acos(d / (2 * r)) - d / 2 * math.sqrt(4 * r * r - d * d)
    body = union_properties(members)
    assert body["area"] == pytest.approx(2 * math.pi * r * r - lens, rel=1e-14)
    assert body["centre"] == pytest.approx((0.003, 0.001), rel=1e-13)
    area, sx, sy, polar_origin = slab_integrals(members)
    assert area == pytest.approx(body["area"], rel=1e-11)
    cx, cy = body["centre"]
    # J about c from the quadrature's moment about the origin: J_c = J_0 - A |c|^2
    assert body["polar"] == pytest.approx(polar_origin - area * (cx * cx + cy * cy), rel=1e-10)
    assert np.array(body["offsets"]) == pytest.approx(np.array([(-d / 2, 0.0), (d / 2, 0.0)]), abs=1e-15)


def test_separated_members_give_the_parallel_axis_sum():
    # docs "Clumps", checks: separated (or touching) members give J = sum_k (pi r_k^4 / 2 + pi r_k^2 |o_k|^2),
    # c the area-weighted mean of the centres. Tolerance: round-off of the arc sums (1e-14 relative).
    members = [(0.0, 0.0, 0.01), (0.03, 0.0, 0.02), (0.0, -0.01 - 0.005, 0.005)]  # the last one touches the first
    areas = [math.pi * r * r for _, _, r in members]
    area = sum(areas)
    cx = sum(w * a for w, (a, _, _) in zip(areas, members)) / area
    cy = sum(w * b for w, (_, b, _) in zip(areas, members)) / area
    polar = sum(math.pi * r ** 4 / 2 + math.pi * r * r * ((a - cx) ** 2 + (b - cy) ** 2) for a, b, r in members)
    body = union_properties(members)
    assert body["area"] == pytest.approx(area, rel=1e-14)
    assert body["centre"] == pytest.approx((cx, cy), rel=1e-13)
    assert body["polar"] == pytest.approx(polar, rel=1e-13)
    reach = [math.hypot(a - cx, b - cy) + r for a, b, r in members]
    assert body["reach"] == pytest.approx(reach, rel=1e-13)


def test_three_overlapping_members_against_the_slab_quadrature():
    # Three members overlapping pairwise and all together (a triple region), and a fourth one covered by the union
    # of two others though inside neither (no free arc: it adds nothing). Expected: the slab quadrature of the same
    # union (independent of the arcs); tolerance 1e-10 relative (the quadrature's accuracy).
    members = [(0.0, 0.0, 0.01), (0.012, 0.002, 0.009), (0.005, 0.009, 0.008)]
    body = union_properties(members)
    area, sx, sy, polar_origin = slab_integrals(members)
    assert body["area"] == pytest.approx(area, rel=1e-11)
    assert body["centre"] == pytest.approx((sx / area, sy / area), rel=1e-10)
    cx, cy = body["centre"]
    assert body["polar"] == pytest.approx(polar_origin - area * (cx * cx + cy * cy), rel=1e-10)
    pair = [(-0.6, 0.0, 1.0), (0.6, 0.0, 1.0)]
    covered = union_properties(pair + [(0.0, 0.0, 0.5)])
    alone = union_properties(pair)
    for key in ("area", "polar"):
        assert covered[key] == pytest.approx(alone[key], rel=1e-14)


def test_mass_and_inertia_are_density_times_thickness():
    # docs "Clumps": m = rho T A, I = rho T J (disc mass model). A member's mass in its contacts is its clump's.
    members = template_members(dumbbell(half=0.006)["members"])
    body = clump_body(members, DENSITY, 0.5)
    assert body["mass"] == DENSITY * 0.5 * body["area"]
    assert body["inertia"] == DENSITY * 0.5 * body["polar"]
    scene = load_scene(clump_scene([dumbbell(half=0.006)], thickness=0.5))
    assert scene.mass.tolist() == [body["mass"]] * 2
    assert scene.inv_mass.tolist() == [1.0 / body["mass"]] * 2
    assert scene.clumps.inertia.tolist() == [body["inertia"]]


# ---------------------------------------------------------------- placement and rigid motion

def test_explicit_clump_places_its_members_from_the_centre_of_mass():
    # docs "Placement" and "Members": X = x + Rot(theta_0) c, members x_k = X + Rot(theta) o_k = x + Rot(theta) p_k
    # (to round-off), velocity V + w perp(Rot o_k), angle theta, ids consecutive in member order.
    members = [{"x": 0.0, "y": 0.0, "radius": 0.01}, {"x": 0.015, "y": 0.0, "radius": 0.006}]
    clump = {"x": 0.2, "y": 0.1, "angle": 0.7, "vx": 0.3, "vy": -0.1, "spin": 2.0, "members": members}
    scene = load_scene(clump_scene([clump]))
    co, si = math.cos(0.7), math.sin(0.7)
    expected = [(0.2 + co * m["x"] - si * m["y"], 0.1 + si * m["x"] + co * m["y"]) for m in members]
    assert scene.position0 == pytest.approx(np.array(expected), abs=1e-16)
    arm = scene.position0 - scene.clumps.position0[0]
    assert scene.velocity0 == pytest.approx(np.column_stack([0.3 - 2.0 * arm[:, 1], -0.1 + 2.0 * arm[:, 0]]), abs=1e-16)
    assert scene.angle0.tolist() == [0.7, 0.7] and scene.spin0.tolist() == [2.0, 2.0]
    assert scene.clumps.body.tolist() == [0, 0] and scene.radius.tolist() == [0.01, 0.006]


def test_generated_clumps_follow_the_draw_order():
    # docs "Placement": per clump s = s_min + (s_max - s_min) u1, theta = 6.283185307179586 u2, then X, Y drawn as
    # a random group's with the clump's reach rho (X first). The first clump of an empty scene is kept at its first
    # draw, so its u1..u4 are the first four of mulberry32(seed). Exact: the same float64 operations.
    template = [{"x": -0.003, "y": 0.0, "radius": 0.005}, {"x": 0.004, "y": 0.001, "radius": 0.004}]
    group = {"kind": "randomClump", "material": "glass", "count": 3, "seed": 7, "box": [0.0, 0.0, 0.2, 0.1],
             "scale": [0.8, 1.2], "template": template, "maxAttempts": 10000, "vx": 0.0, "vy": 0.0, "spin": 0.0}
    bodies, attempts = random_clumps(group, np.zeros(0), np.zeros(0), np.zeros(0), DENSITY, 1.0, 0, 10 ** 8,
                                     "particles[0]")
    u = mulberry32_sequence(7, 4)
    s = 0.8 + (1.2 - 0.8) * u[0]
    body = clump_body(template_members(template, s), DENSITY, 1.0)
    rho = max(body["reach"])
    assert bodies[0]["angle"] == TWO_PI * u[1]
    assert bodies[0]["position"] == ((0.0 + rho) + ((0.2 - 0.0) - 2 * rho) * u[2],
                                     (0.0 + rho) + ((0.1 - 0.0) - 2 * rho) * u[3])
    assert bodies[0]["radius"] == [s * 0.005, s * 0.004]
    assert attempts >= 3
    scene = load_scene(make_scene(particles=[group, {"kind": "random", "material": "glass", "count": 5, "seed": 1,
                                                     "box": [0.0, 0.0, 0.2, 0.1], "radius": [0.004, 0.006]}]))
    # no two discs of different bodies overlap at t = 0 (the later random group tests against the members too)
    contacts = find_contacts(scene, scene.position0, scene.wall_from0, scene.wall_to0)
    assert np.all(contacts.overlap <= 1e-15)
    assert scene.clumps.body.tolist() == [0, 0, 1, 1, 2, 2, -1, -1, -1, -1, -1]


def test_a_free_clump_moves_rigidly():
    # No contact, no gravity: V and w stay exactly as given (F = M = 0), theta(t) = theta_0 + w t step by step, and
    # each member stays at X + Rot(theta) o_k: its distance to the other member is constant to round-off.
    scene = load_scene(clump_scene([dumbbell(vx=0.5, vy=-0.2, spin=30.0, half=0.006)],
                                   timeStep={"mode": "fixed", "dt": 1e-4}))
    state = initial_state(scene)
    gap0 = np.linalg.norm(scene.position0[1] - scene.position0[0])
    energies = []
    for _ in range(500):
        state, result = step(scene, state)
        energies.append(result.ledger.kinetic)
    assert state.clumps.velocity.tolist() == [[0.5, -0.2]] and state.clumps.spin.tolist() == [30.0]
    assert np.linalg.norm(state.position[1] - state.position[0]) == pytest.approx(gap0, rel=1e-13)
    assert state.clumps.angle[0] == pytest.approx(500 * 30.0 * 1e-4, rel=1e-13)
    m, inertia = scene.clumps.mass[0], scene.clumps.inertia[0]
    assert energies == pytest.approx([0.5 * m * (0.25 + 0.04) + 0.5 * inertia * 900.0] * 500, rel=1e-14)
    assert result.contact_count == 0 and result.ratio is None


def test_members_never_touch_each_other():
    # docs "Members", "Contacts": two members of one clump are never a contact (deeply overlapping members here):
    # none at load (no initial-overlap warning), none in any step; the clump falls freely onto nothing.
    scene = load_scene(clump_scene([{"x": 0.0, "y": 0.0, "members": [
        {"x": 0.0, "y": 0.0, "radius": 0.01}, {"x": 0.004, "y": 0.0, "radius": 0.01},
        {"x": 0.002, "y": 0.004, "radius": 0.008}]}], gravity=[0, -9.81]))
    assert scene.warnings == ()
    assert find_contacts(scene, scene.position0, scene.wall_from0, scene.wall_to0).count == 0
    result = run_scene(scene, steps=200, every=50)
    assert all(s.contact_count == 0 for s in result.samples)
    # free fall of the body: V_y = -g n dt exactly after n steps of a fixed dt (central differences)
    dt = result.final_state.dt
    assert result.final_state.clumps.velocity[0, 1] == pytest.approx(-9.81 * 200 * dt, rel=1e-12)


def test_body_sums_are_the_moments_about_the_centre_of_mass():
    # docs "One step with clumps": F = sum_k F_k, M = sum_k (M_k + (rx_k F_ky - ry_k F_kx)); with M_k =
    # cross(x_c - x_k, f) that is sum over the members' contacts of cross(x_c - X, f), the moment about the centre of
    # mass. Checked against that cross product from the contact list (round-off: 1e-12 of the largest term), and the
    # body's step V' = V + ((F + Fd)/m + g) dt, w' = w + (M + Md)/I dt with Fd = -alpha sign(V) |F + m g|,
    # Md = -alpha sign(w) |M| (exact: the same operations). A clump pressed into a floor and a disc, turning.
    spec = make_scene(particles=[
        {"kind": "clump", "material": "glass", "clumps": [
            {"x": 0.0, "y": 0.0099, "vx": 0.1, "vy": -0.05, "spin": -2.0, "members": [
                {"x": -0.006, "y": 0.0, "radius": 0.01}, {"x": 0.007, "y": 0.002, "radius": 0.012}]}]},
        {"kind": "list", "material": "glass", "discs": [{"x": 0.0221, "y": 0.0206, "radius": 0.006}]}],
        gravity=[0, -9.81], walls=[FLOOR], contactModel={"tangential": "coulomb", "localDamping": 0.3})
    scene = load_scene(spec)
    state = initial_state(scene)
    from reference.clumps import body_pass
    from reference.forces import contact_forces, sum_loads
    contacts = find_contacts(scene, state.position, state.wall_from, state.wall_to)
    assert contacts.count >= 3  # both members on the floor, one touching the disc
    forces = contact_forces(scene, state, contacts)
    loads = sum_loads(scene, state, forces)
    bodies = body_pass(scene, state, loads.force, loads.moment)
    centre = state.clumps.position[0]
    force, moment = np.zeros(2), 0.0
    for c in range(contacts.count):
        on_i = -forces.force[c]  # the force on body i (a member is always i here: ids 0, 1 < the disc's 2)
        if scene.clumps.body[contacts.i[c]] == 0:
            arm = contacts.point[c] - centre
            force += on_i
            moment += arm[0] * on_i[1] - arm[1] * on_i[0]
    assert bodies.force[0] == pytest.approx(force, rel=1e-12)
    assert bodies.moment[0] == pytest.approx(moment, rel=1e-9, abs=1e-12 * np.abs(forces.force).max() * 0.02)
    m, inertia, g, dt = scene.clumps.mass[0], scene.clumps.inertia[0], scene.gravity, state.dt
    damping = -0.3 * np.sign(state.clumps.velocity[0]) * np.abs(bodies.force[0] + m * g)
    assert bodies.damping_force[0].tolist() == damping.tolist()
    assert bodies.velocity[0].tolist() == (state.clumps.velocity[0] + ((bodies.force[0] + damping) / m + g) * dt).tolist()
    spin = state.clumps.spin[0] + (bodies.moment[0] - 0.3 * np.sign(-2.0) * abs(bodies.moment[0])) / inertia * dt
    assert bodies.spin[0] == spin


def test_a_sample_holds_the_rigid_body_velocity_of_each_member():
    # docs "One step with clumps": a member's velocity in a sample, the mean of its two half steps, is the rigid
    # body's at t: Vbar + wbar perp(x_k - X) with Vbar, wbar the body's means (to round-off).
    spec = clump_scene([dumbbell(y=0.0099, vx=0.2, spin=0.5)], gravity=[0, -9.81], walls=[FLOOR],
                       contactModel={"tangential": "coulomb"})
    scene = load_scene(spec)
    state = initial_state(scene)
    touched = 0
    for _ in range(10):
        before = state
        state, result = step(scene, state)
        touched += result.contact_count
    v = 0.5 * (before.clumps.velocity[0] + state.clumps.velocity[0])
    w = 0.5 * (before.clumps.spin[0] + state.clumps.spin[0])
    arm = result.position - before.clumps.position[0]
    assert result.velocity == pytest.approx(np.column_stack([v[0] - w * arm[:, 1], v[1] + w * arm[:, 0]]), rel=1e-12)
    assert result.spin.tolist() == [w, w] and touched > 0  # it bounced off the floor in these steps


def test_bonds_never_join_a_member():
    # docs "Members", "Contacts": bonds join free discs only; a member touching a free disc gets none, two free
    # discs touching each other do.
    spec = make_scene(particles=[
        {"kind": "clump", "material": "glass", "clumps": [dumbbell(half=0.006)]},
        {"kind": "list", "material": "glass", "discs": [{"x": 0.026, "y": 0.0, "radius": 0.01},
                                                          {"x": 0.046, "y": 0.0, "radius": 0.01}]}],
        bonds=[{"kind": "contact", "gap": 1e-6, "normalStrength": 10, "shearStrength": 10}])
    scene = load_scene(spec)
    assert list(zip(scene.bonds.i.tolist(), scene.bonds.j.tolist())) == [(2, 3)]


# ---------------------------------------------------------------- impacts: rigid-body closed forms

FLOOR = {"from": [-1.0, 0.0], "to": [1.0, 0.0], "material": "glass"}
STIFF = {**GLASS, "normalStiffness": 2e8, "shearStiffness": 1e8, "friction": 0.0}


def impact(clump: dict, restitution: float, fraction: float = 0.02, no_pull: bool = False):
    """Run a clump onto the floor (no gravity, frictionless, fixed dt = fraction dt_crit) until its contacts have
    opened again; returns the scene and the bodies' state then."""
    material = {**STIFF, "restitution": restitution}
    spec = clump_scene([clump], materials={"glass": material}, walls=[FLOOR],
                       contactModel={"normal": "linear", "tangential": "coulomb", "damping": "viscous"},
                       timeStep={"mode": "auto", "fraction": fraction, "every": 1000000})
    scene = build_scene(read_scene(spec))
    state = initial_state(scene)
    touched = False
    for _ in range(200000):
        state, result = step(scene, state, no_pull=no_pull)
        if result.contact_count:
            touched = True
        elif touched:
            return scene, state.clumps
    raise AssertionError("the clump did not bounce")


def restitution_of(zeta: float) -> float:
    """The linear spring-dashpot's restitution at damping ratio zeta (unclipped): exp(-zeta pi / sqrt(1 - zeta^2))."""
    return math.exp(-zeta * math.pi / math.sqrt(1 - zeta * zeta))


def damping_ratio(e: float) -> float:
    return -math.log(e) / math.sqrt(math.log(e) ** 2 + math.pi ** 2)


def test_dumbbell_falling_on_end_rebounds_as_one_body():
    # On end (vertical, the lower member hits): the contact normal passes through the centre of mass, so the body
    # does not turn and the contact is a 1-DOF spring-dashpot of the clump's mass (its c_n uses the clump's mass,
    # docs "Members"): V' = -e V. Unclipped law (no_pull=False, physics.md: the clip changes e slightly).
    # Tolerance: the integrator's O(dt) error in e at dt = 0.02 dt_crit (measured below 2e-3; checked at 4e-3).
    v0, e = 0.5, 0.5
    scene, bodies = impact(dumbbell(y=0.0201, angle=math.pi / 2, vy=-v0), e)
    assert bodies.velocity[0, 1] == pytest.approx(e * v0, rel=4e-3)
    assert abs(bodies.spin[0]) < 1e-9 * v0 / 0.01
    assert abs(bodies.velocity[0, 0]) < 1e-12


def test_dumbbell_falling_flat_has_the_damping_ratio_of_two_contacts():
    # Flat (horizontal, both members hit at once): two contacts in parallel, each K_n and c_n = 2 beta sqrt(K_n m)
    # with m the clump's mass: m x'' = -2 K x - 2 c x', damping ratio zeta = 2c / (2 sqrt(2 K m)) = sqrt(2) beta,
    # so V' = -exp(-zeta pi / sqrt(1 - zeta^2)) V (0.366 for e = 0.5, not 0.5); and undamped (e = 1) V' = -V.
    # Tolerance as above (the integrator's O(dt) error).
    v0 = 0.5
    _, bodies = impact(dumbbell(y=0.0101, vy=-v0), 0.5)
    expected = restitution_of(math.sqrt(2) * damping_ratio(0.5))
    assert expected == pytest.approx(0.36604, abs=1e-5)
    assert bodies.velocity[0, 1] == pytest.approx(expected * v0, rel=4e-3)
    assert abs(bodies.spin[0]) < 1e-6
    _, bodies = impact(dumbbell(y=0.0101, vy=-v0), 1.0)
    assert bodies.velocity[0, 1] == pytest.approx(v0, rel=1e-4)


def tilted_impulse(m: float, inertia: float, arm_x: float, v0: float) -> tuple[float, float]:
    """A rigid body falling at V = (0, -v0), no spin, hits a frictionless floor at a point whose arm from the
    centre of mass has x component arm_x; elastic (e = 1) impulse: J = -(1 + e) u_n / (1/m + arm_x^2 / I) with
    u_n = -v0 the point's normal velocity; V_y' = -v0 + J/m, w' = arm_x J / I."""
    impulse = 2 * v0 / (1 / m + arm_x * arm_x / inertia)
    return -v0 + impulse / m, arm_x * impulse / inertia


def test_tilted_dumbbell_against_the_rigid_body_impulse():
    # Tilted by 30 degrees, the lower member hits first: the impulse of a rigid body at an off-centre point
    # (elastic, frictionless; tilted_impulse) gives V_y' and w'; kinetic energy is conserved. The DEM contact is
    # a stiff spring, not an impulse: during the contact (T_c = pi sqrt(m_eff / K), about 0.2 ms here) the body turns
    # by w' T_c / 2 ~ 4e-3 rad, changing the arm by that fraction of tan(30 deg): a relative error of a few 1e-3,
    # shrinking with sqrt(1/K). Checked at 1e-2 (measured 2e-3) and against a 16x stiffer floor: the error falls.
    v0, tilt, half, r = 0.5, math.pi / 6, 0.01, 0.01
    low_y = half * math.sin(tilt)
    clump = dumbbell(y=low_y + r + 1e-4, angle=tilt, vy=-v0, half=half, radius=r)
    scene, bodies = impact(clump, 1.0)
    m, inertia = scene.clumps.mass[0], scene.clumps.inertia[0]
    vy, w = tilted_impulse(m, inertia, -half * math.cos(tilt), v0)
    assert bodies.velocity[0, 1] == pytest.approx(vy, rel=1e-2)
    assert bodies.spin[0] == pytest.approx(w, rel=1e-2)
    kinetic = 0.5 * m * (bodies.velocity[0] ** 2).sum() + 0.5 * inertia * bodies.spin[0] ** 2
    assert kinetic == pytest.approx(0.5 * m * v0 * v0, rel=1e-4)
    errors = [abs(bodies.spin[0] / w - 1)]
    global STIFF
    saved = STIFF
    try:
        STIFF = {**saved, "normalStiffness": 16 * saved["normalStiffness"]}
        _, stiffer = impact(clump, 1.0)
    finally:
        STIFF = saved
    errors.append(abs(stiffer.spin[0] / w - 1))
    assert errors[1] < errors[0] / 2


def test_kinetic_energy_of_a_spinning_clump_impact_is_kept_to_second_order():
    # A spinning, moving three-member clump hits a floor (no damping, no friction, no gravity): central differences
    # with a position-only force keep the energy to O(dt^2): the kinetic energy after the contact differs from the
    # one before by at most ~(omega dt)^2 = (2 fraction)^2 times a small factor; the contact's onset at an arbitrary
    # phase of a step gives the error a sign and size that vary from one dt to the next (measured 5e-6, 1e-6, 3e-5 of
    # E_k at 0.2, 0.1, 0.05 dt_crit, and 4e-4, 5e-4, 5e-5 from a 2 mm gap). Checked: below 0.05 fraction^2.
    clump = {"x": 0.0, "y": 0.0, "angle": 0.4, "vx": 0.1, "vy": -0.4, "spin": 15.0, "members": [
        {"x": -0.01, "y": 0.0, "radius": 0.01}, {"x": 0.008, "y": 0.004, "radius": 0.007},
        {"x": 0.0, "y": -0.008, "radius": 0.006}]}
    placed = load_scene(clump_scene([clump]))
    clump["y"] = 2e-4 - float(np.min(placed.position0[:, 1] - placed.radius))  # its lowest point 0.2 mm up
    for fraction in (0.2, 0.1, 0.05):
        scene, bodies = impact(clump, 1.0, fraction=fraction, no_pull=True)
        m, inertia = scene.clumps.mass[0], scene.clumps.inertia[0]
        before = 0.5 * m * (0.1 ** 2 + 0.4 ** 2) + 0.5 * inertia * 15.0 ** 2
        after = 0.5 * m * (bodies.velocity[0] ** 2).sum() + 0.5 * inertia * bodies.spin[0] ** 2
        assert abs(after / before - 1) < 0.05 * fraction ** 2
        assert abs(bodies.spin[0] - 15.0) > 1.0  # the off-centre impact turned it


def drop_residual(friction: float, fraction: float) -> tuple[float, float]:
    """The largest |residual| of the ledger over a dumbbell's drop onto a floor (0.02 m, turning), no dashpots,
    over the same time at each fraction of dt_crit; and m g h."""
    tangential = "coulomb" if friction > 0 else "none"
    spec = clump_scene([dumbbell(y=0.02, angle=0.3, spin=3.0)], gravity=[0, -9.81], walls=[FLOOR],
                       materials={"glass": {**GLASS, "friction": friction}},
                       contactModel={"normal": "linear", "tangential": tangential, "damping": "none"},
                       timeStep={"mode": "auto", "fraction": fraction, "every": 10})
    scene = load_scene(spec)
    result = run_scene(scene, steps=int(150 / fraction), every=50)
    assert any(s.contact_count for s in result.samples)
    return max(abs(s.ledger.residual) for s in result.samples), scene.clumps.mass[0] * 9.81 * 0.02


def test_ledger_residual_of_a_clump_drop_falls_with_dt():
    # docs "Clumps", "Energy ledger": the bodies' E_k (mean velocities) and E_g (centre of mass), the members adding
    # nothing. Without dashpots the residual is the integrator's energy error, sampled every 50 steps through the
    # bounces: measured 3.6e-3 of m g h at 0.1 dt_crit frictionless (6.3e-3 with friction), falling by 1.7 (2.0) when
    # dt halves: O(dt). With friction the slip is booked from v_s at t - dt/2 while the off-centre normal forces
    # change the spin, and so v_s, at the contact's own frequency. Checked: below 5e-3 (1e-2) and falling by > 1.4.
    for friction, bound in ((0.0, 5e-3), (0.3, 1e-2)):
        coarse, fine = (drop_residual(friction, f) for f in (0.1, 0.05))
        assert coarse[0] < bound * coarse[1]
        assert coarse[0] / fine[0] > 1.4


# ---------------------------------------------------------------- time step, ratio, trace

def test_lone_clump_critical_time_step():
    # docs "Clumps", "Critical time step": a clump with no contact counts one: k_tran = max_k lone_tran_k,
    # k_rot = max_k (lone_tran_k rho_k^2 + lone_rot_k); glass alone (no wall): lone_tran = K_n + K_s of a like pair
    # (series: k/2 each), lone_rot = K_s r^2. dt_crit = min(sqrt(m/k_tran), sqrt(I/k_rot)).
    scene = load_scene(clump_scene([dumbbell(half=0.006)], contactModel={"tangential": "coulomb"}))
    kt = GLASS["normalStiffness"] / 2 + GLASS["shearStiffness"] / 2
    rho = 0.006 + 0.01
    rot = kt * rho * rho + GLASS["shearStiffness"] / 2 * 0.01 ** 2
    m, inertia = scene.clumps.mass[0], scene.clumps.inertia[0]
    assert scene.dt_critical0 == pytest.approx(min(math.sqrt(m / kt), math.sqrt(inertia / rot)), rel=1e-14)


def test_ratio_counts_the_clumps_and_trace_names_them():
    # docs "Clumps", "Ratio": numerator (sum |F + m g| over free discs and clumps) / (their count); "Trace": header
    # `clump` after `driven`, CSV column `clump`.
    spec = make_scene(particles=[
        {"kind": "clump", "material": "glass", "clumps": [dumbbell(y=0.0099, half=0.006)]},
        {"kind": "list", "material": "glass", "discs": [{"x": 0.05, "y": 0.0099, "radius": 0.01}]}],
        gravity=[0, -9.81], walls=[FLOOR])
    scene = load_scene(spec)
    state, result = step(scene, initial_state(scene))
    contacts = find_contacts(scene, scene.position0, scene.wall_from0, scene.wall_to0)
    assert contacts.count == 3
    header = trace_header(scene)
    assert list(header)[list(header).index("driven") + 1] == "clump" and header["clump"] == [0, 0, -1]
    assert csv_header(scene).endswith(",spin,clump")
    assert result.ratio is not None and result.ratio > 0


# ---------------------------------------------------------------- the loader's refusals

def refused(spec: dict, message: str) -> None:
    with pytest.raises(SceneError) as error:
        load_scene(spec)
    assert str(error.value).startswith(message), str(error.value)


MEMBER = {"x": 0.0, "y": 0.0, "radius": 0.01}


@pytest.mark.parametrize("clump, message", [
    ({"x": 0, "y": 0, "members": []}, "particles[0].clumps[0].members: must have at least 1 item"),
    ({"x": 0, "y": 0, "members": [MEMBER] * 101}, "particles[0].clumps[0].members: must have at most 100 items"),
    ({"x": 0, "y": 0, "members": [{"x": 0, "y": 0, "radius": 0}]}, "particles[0].clumps[0].members[0].radius: must be > 0"),
    ({"x": 0, "y": 0, "motion": "fixed", "members": [MEMBER]}, "particles[0].clumps[0].motion: unknown key"),
    ({"x": 0, "y": 0, "load": [0, 1], "members": [MEMBER]}, "particles[0].clumps[0].load: unknown key"),
    ({"y": 0, "members": [MEMBER]}, "particles[0].clumps[0].x: is required"),
    ({"x": 0, "y": 0, "members": [MEMBER, MEMBER]}, "particles[0].clumps[0].members[0]: lies within member 1"),
    ({"x": 0, "y": 0, "members": [MEMBER, {"x": 0.002, "y": 0, "radius": 0.005}]},
     "particles[0].clumps[0].members[1]: lies within member 0"),
])
def test_bad_clumps_are_refused_naming_the_field(clump, message):
    refused(clump_scene([clump]), message)


@pytest.mark.parametrize("overrides, message", [
    ({"massModel": "sphere"}, 'particles[0]: clumps are refused with massModel "sphere"'),
    ({"guards": {"outside": "remove", "domain": [-1, -1, 1, 1]}}, 'particles[0]: clumps are refused with guards.outside'),
    ({"guards": {"initialOverlap": "relax"}}, 'particles[0]: clumps are refused with guards.initialOverlap "relax"'),
    ({"periodic": {"x": [-1, 1]}}, "particles[0]: clumps are refused with periodic boundaries"),
])
def test_clumps_are_refused_with_what_they_do_not_support(overrides, message):
    refused(clump_scene([dumbbell()], **overrides), message)


GROUP = {"kind": "randomClump", "material": "glass", "count": 3, "seed": 1, "box": [0, 0, 0.2, 0.2],
         "template": [{"x": -0.005, "y": 0, "radius": 0.01}, {"x": 0.005, "y": 0, "radius": 0.01}]}


@pytest.mark.parametrize("change, message", [
    ({"box": [0, 0, 0.029, 0.2]}, "particles[0].box: narrower than 2 rho"),
    ({"scale": [1.2, 0.8]}, "particles[0].scale: s_min must be <= s_max"),
    ({"scale": [0, 1]}, "particles[0].scale[0]: must be > 0"),
    ({"box": [0.2, 0, 0, 0.2]}, "particles[0].box: xmin must be < xmax"),
    ({"template": [{"x": 0, "y": 0, "radius": 0.01}] * 2}, "particles[0].template[0]: lies within member 1"),
    ({"count": 0}, "particles[0].count: must be in [1, 1000000]"),
    ({"count": 400, "maxAttempts": 50}, "particles[0]: random clump placement failed"),
    ({"spin": "fast"}, "particles[0].spin: must be a number"),
])
def test_bad_generated_groups_are_refused_naming_the_field(change, message):
    group = copy.deepcopy(GROUP)
    group.update(change)
    refused(make_scene(particles=[group]), message)
