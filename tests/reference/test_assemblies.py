"""Regular packings and random placement (docs/model-decisions.md, "Random placement", "Regular packings")."""
import math

import numpy as np

from ref_helpers import make_scene
from reference.rng import mulberry32_sequence
from reference.scene import load_scene


def test_hexagonal_packing_by_hand():
    # x = x0 + 2 R b + (a odd ? R : 0), y = y0 + sqrt(3) R a, row by row; neighbours touch (d = 2R).
    scene = load_scene(make_scene(particles=[{"kind": "hexagonal", "material": "glass", "origin": [0.01, 0.02],
                                              "rows": 3, "columns": 2, "radius": 0.01}]))
    h = math.sqrt(3) * 0.01
    expected = [(0.01, 0.02), (0.03, 0.02), (0.02, 0.02 + h), (0.04, 0.02 + h), (0.01, 0.02 + 2 * h),
                (0.03, 0.02 + 2 * h)]
    assert np.allclose(scene.position0, expected, atol=1e-17, rtol=0)
    assert abs(np.hypot(*(scene.position0[2] - scene.position0[0])) - 0.02) < 1e-16


def test_square_packing_by_hand():
    scene = load_scene(make_scene(particles=[{"kind": "square", "material": "glass", "origin": [0, 0], "rows": 2,
                                              "columns": 3, "radius": 0.5, "vx": 2}]))
    assert scene.position0.tolist() == [[0, 0], [1, 0], [2, 0], [0, 1], [1, 1], [2, 1]]
    assert scene.velocity0[:, 0].tolist() == [2.0] * 6


def test_random_first_disc_from_the_generator():
    # first disc: r = rmin + (rmax - rmin) u1; nothing placed before, so the first (x, y) is kept:
    # x = (xmin + r) + ((xmax - xmin) - 2 r) u2, y = (ymin + r) + ((ymax - ymin) - 2 r) u3. Exact.
    u1, u2, u3 = mulberry32_sequence(7, 3)
    scene = load_scene(make_scene(particles=[{"kind": "random", "material": "glass", "count": 1, "seed": 7,
                                              "box": [0, 0, 1, 2], "radius": [0.01, 0.015]}]))
    r = 0.01 + (0.015 - 0.01) * u1
    assert scene.radius[0] == r
    assert scene.position0[0].tolist() == [(0 + r) + ((1 - 0) - 2 * r) * u2, (0 + r) + ((2 - 0) - 2 * r) * u3]


def test_random_placement_avoids_all_earlier_discs_and_is_reproducible():
    groups = [{"kind": "list", "material": "glass", "discs": [{"x": 0.05, "y": 0.05, "radius": 0.04}]},
              {"kind": "random", "material": "glass", "count": 60, "seed": 3, "box": [0, 0, 0.2, 0.2],
               "radius": [0.005, 0.01]}]
    a = load_scene(make_scene(particles=groups))
    b = load_scene(make_scene(particles=groups))
    assert a.position0.tobytes() == b.position0.tobytes() and a.radius.tobytes() == b.radius.tobytes()
    pos, rad = a.position0, a.radius
    i, j = np.triu_indices(len(rad), 1)
    d2 = np.sum((pos[i] - pos[j]) ** 2, axis=1)
    assert np.all(d2 >= (rad[i] + rad[j]) ** 2)
    new = slice(1, None)
    assert np.all(pos[new] - rad[new, None] >= 0) and np.all(pos[new] + rad[new, None] <= 0.2)
    assert np.all((rad[new] >= 0.005) & (rad[new] <= 0.01))


# ------------------------------------------------------------------ graded assemblies (docs "Graded assemblies")

import copy  # noqa: E402

import pytest  # noqa: E402

from reference.run import run_scene  # noqa: E402
from reference.scene import SceneError  # noqa: E402
from dataclasses import replace  # noqa: E402

from reference.contacts import find_contacts  # noqa: E402
from reference.forces import contact_forces  # noqa: E402
from reference.growth import grown_scene  # noqa: E402
from reference.step import initial_state, step  # noqa: E402
from reference.trace import trace_document  # noqa: E402

SAND = {"density": 2650, "normalStiffness": 2e6, "shearStiffness": 1e6, "friction": 0.4, "restitution": 0.3}
CURVE = [[0.002, 0], [0.003, 20], [0.005, 55], [0.008, 100]]


def grading(**overrides):
    group = {"kind": "grading", "material": "sand", "seed": 17, "box": [0, 0, 0.12, 0.1], "curve": CURVE}
    group.update(copy.deepcopy(overrides))
    return group


def grading_scene(*groups, **overrides):
    raw = make_scene(materials={"sand": dict(SAND)}, particles=list(groups), run={"steps": 1})
    raw.update(copy.deepcopy(overrides))
    return raw


def true_radii(scene):
    return scene.growth.final if scene.growth is not None else scene.radius


def test_grading_radii_by_hand():
    # Source: docs "Radii" and "Order", by hand: one bin [a, b] whose target holds the discs drawn until
    # A + s/2 > T_k; the draws d = a + (b - a) u are the generator's first ones; ids are sorted largest first.
    a, b = 0.004, 0.006
    box_area = 0.05 * 0.04
    solid = (1 - 0.9) * box_area  # placementPorosity 0.9 (no target porosity): discs at true size
    u = mulberry32_sequence(99, 200)
    kept, area = [], 0.0
    for value in u:
        r = (a + (b - a) * value) / 2
        s = math.pi * r * r
        if area + s / 2 > solid:
            break
        kept.append(r)
        area += s
    assert 5 < len(kept) < 20
    scene = load_scene(grading_scene(grading(seed=99, box=[0, 0, 0.05, 0.04], curve=[[a, 0], [b, 100]],
                                             placementPorosity=0.9)))
    assert scene.growth is None  # without a target porosity the discs are placed at their true size
    assert scene.radius.tolist() == sorted(kept, reverse=True)
    # the placement goes on from the generator: the first (largest) disc is placed at the first draw after the radii
    largest = max(kept)
    ux, uy = u[len(kept) + 1], u[len(kept) + 2]  # +1: the discarded draw that found the bin full
    assert scene.position0[0].tolist() == [largest + (0.05 - 2 * largest) * ux, largest + (0.04 - 2 * largest) * uy]


def bin_areas(radii, curve):
    """Solid area of the discs of each bin k = 2..K (diameter in (d_{k-1}, d_k]; the smallest also takes d = d_1)."""
    d = 2 * np.asarray(radii)
    out = []
    for k in range(1, len(curve)):
        low = -np.inf if k == 1 else curve[k - 1][0]
        chosen = (d > low) & (d <= curve[k][0])
        out.append(float(np.sum(np.pi * (d[chosen] / 2) ** 2)))
    return out


@pytest.mark.parametrize("seed, porosity", [(17, 0.3), (5, 0.25), (123456, None), (2 ** 32 - 1, 0.35)])
def test_achieved_grading_is_within_half_a_disc_per_bin(seed, porosity):
    # Source: docs "Radii": a disc is kept only while A + s/2 <= T_k, so after it A <= T_k + s/2; the bin stops on
    # A + s/2 > T_k (or at its cap, reached only with A > T_k - pi a^2/8), so |A_k - T_k| <= pi b^2/8 with
    # b = d_k the bin's largest diameter; hence the porosity 1 - sum A_k / A_box is within
    # sum_k pi (d_k/2)^2 / (2 A_box) of n. The report's achieved_k = 100 sum_{2r <= d_k} r^2 / sum r^2.
    extra = {"porosity": porosity, "expansionSteps": 10} if porosity is not None else {"placementPorosity": 0.6}
    raw = grading_scene(grading(seed=seed, **extra))
    scene = load_scene(raw)
    trace = trace_document(scene, run_scene(scene, steps=1))
    (report,) = trace["assemblies"]
    radii = np.array(trace["radius"])
    assert trace["radius"] == true_radii(scene).tolist()
    box_area = 0.12 * 0.1
    n = porosity if porosity is not None else 0.6
    solid = (1 - n) * box_area
    for k, area in enumerate(bin_areas(radii, CURVE), start=1):
        target = (CURVE[k][1] - CURVE[k - 1][1]) / 100 * solid
        assert abs(area - target) <= math.pi * CURVE[k][0] ** 2 / 8 * (1 + 1e-12), (k, area, target)
    bound = sum(math.pi * (d / 2) ** 2 for d, _ in CURVE[1:]) / (2 * box_area)
    assert abs(report["porosity"] - n) <= bound
    assert report["porosity"] == pytest.approx(1 - float(np.sum(np.pi * radii ** 2)) / box_area, rel=1e-13)
    assert report == {"group": 0, "count": len(radii), "targetPorosity": porosity, "porosity": report["porosity"],
                      "grading": report["grading"]}
    squares = float(np.sum(radii ** 2))
    for (d, p, achieved), (d_k, p_k) in zip(report["grading"], CURVE):
        assert (d, p) == (d_k, p_k)
        assert achieved == pytest.approx(100 * float(np.sum(radii[2 * radii <= d] ** 2)) / squares, rel=1e-12,
                                         abs=1e-12)
    # ids follow the radii, largest first; every disc in its bin's range of diameters
    assert np.all(np.diff(radii) <= 0)
    assert np.all((2 * radii >= CURVE[0][0]) & (2 * radii <= CURVE[-1][0]))


def test_placement_at_the_placement_porosity_inside_the_box_without_overlap():
    # Source: docs "Placement": with a porosity, r' = c r, c = sqrt((1 - n_p) A_box / sum(pi r^2)), so the placed
    # discs cover 1 - n_p of the box; each centre drawn in [xmin + r', xmax - r'] x [ymin + r', ymax - r'], free of
    # every disc placed before it (earlier groups included) at its radius at t = 0.
    earlier = {"kind": "list", "material": "sand", "discs": [{"x": 0.06, "y": 0.05, "radius": 0.01}]}
    raw = grading_scene(earlier, grading(porosity=0.3, placementPorosity=0.7, vx=0.1, spin=2))
    scene = load_scene(raw)
    start, final = scene.radius[1:], scene.growth.final[1:]
    c = math.sqrt((1 - 0.7) * 0.012 / float(np.sum(np.pi * final ** 2)))
    np.testing.assert_allclose(start, c * final, rtol=1e-15)
    assert float(np.sum(np.pi * start ** 2)) == pytest.approx((1 - 0.7) * 0.012, rel=1e-12)
    pos = scene.position0
    i, j = np.triu_indices(scene.particle_count, 1)
    d2 = np.sum((pos[i] - pos[j]) ** 2, axis=1)
    assert np.all(d2 >= (scene.radius[i] + scene.radius[j]) ** 2)
    assert np.all(pos[1:, 0] - start >= 0) and np.all(pos[1:, 0] + start <= 0.12)
    assert np.all(pos[1:, 1] - start >= 0) and np.all(pos[1:, 1] + start <= 0.1)
    assert scene.velocity0[1:, 0].tolist() == [0.1] * (scene.particle_count - 1) and scene.spin0[1] == 2
    assert scene.growth.steps.tolist() == [0] + [2000] * (scene.particle_count - 1)  # default expansionSteps
    (report,) = scene.assemblies
    assert report["group"] == 1 and report["count"] == scene.particle_count - 1


def test_graded_assemblies_are_reproducible():
    # Source: docs "Graded assemblies": mulberry32 seeded with `seed` draws the radii, then the positions.
    raw = grading_scene(grading(porosity=0.3), grading(seed=18, box=[0.2, 0, 0.3, 0.1], placementPorosity=0.8))
    a, b = load_scene(raw), load_scene(copy.deepcopy(raw))
    assert a.position0.tobytes() == b.position0.tobytes() and a.radius.tobytes() == b.radius.tobytes()
    assert a.growth.final.tobytes() == b.growth.final.tobytes() and a.assemblies == b.assemblies
    other = load_scene(grading_scene(grading(seed=16, porosity=0.3), grading(seed=18, box=[0.2, 0, 0.3, 0.1],
                                                                             placementPorosity=0.8)))
    assert other.radius.tobytes() != a.radius.tobytes()
    assert [r["group"] for r in a.assemblies] == [0, 1] and a.assemblies[1]["targetPorosity"] is None


def test_expansion_grows_radii_and_masses_and_starts_the_ledger_at_its_end():
    # Source: docs "Expansion": R = r' + (r - r') n / N_e at the start of step n < N_e, r from N_e on, mass and moment
    # of inertia from R; the ledger of a step n < N_e is all 0, its residual's step-0 energies are those of step N_e
    # (so its residual is 0 there); dt is estimated from the masses of the step (auto, every step: a disc with no
    # contact has the lone-contact estimate sqrt(m/K_n), K_n = k/2 of a like disc, K_s = 0 without friction).
    steps = 40
    raw = grading_scene(grading(box=[0, 0, 0.2, 0.2], curve=[[0.005, 0], [0.008, 100]], porosity=0.99,
                                placementPorosity=0.999, expansionSteps=steps, vx=0.05),
                        timeStep={"mode": "auto", "fraction": 0.5, "every": 1})
    scene = load_scene(raw)
    start, final = scene.radius, scene.growth.final
    state = initial_state(scene)
    results = []
    for n in range(steps + 5):
        grown = grown_scene(scene, n)
        expected = start + (final - start) * n / steps if n < steps else final
        np.testing.assert_allclose(grown.radius, expected, rtol=1e-15)
        np.testing.assert_allclose(grown.mass, 2650 * np.pi * expected ** 2, rtol=1e-15)
        np.testing.assert_allclose(grown.inertia, grown.mass * expected ** 2 / 2, rtol=1e-15)
        np.testing.assert_allclose(grown.inv_mass, 1 / grown.mass, rtol=1e-15)
        if n >= steps:
            assert grown.radius.tobytes() == final.tobytes()
        state, result = step(scene, state)
        results.append(result)
    assert all(r.contact_count == 0 for r in results)  # placed sparse: nothing touches, the discs glide at vx
    for n, r in enumerate(results):
        energies = r.ledger.as_trace()
        if n < steps:
            assert set(energies.values()) == {0.0}
        else:
            mass = 2650 * np.pi * final ** 2
            assert r.ledger.kinetic == pytest.approx(float(np.sum(0.5 * mass * 0.05 ** 2)), rel=1e-12)
            assert r.ledger.residual == pytest.approx(0.0, abs=1e-15)
        # the dt estimated at the end of step n (used by step n + 1) from the masses of step n
        mass_n = 2650 * np.pi * (start + (final - start) * n / steps if n < steps else final) ** 2
        lone = np.sqrt(mass_n / 1e6)  # tangential "none": K_s = 0, K_n = 2e6/2
        if n + 1 < len(results):
            assert results[n + 1].dt_critical == pytest.approx(float(lone.min()), rel=1e-12)


def test_an_equilibrium_run_does_not_stop_before_the_expansion_ends():
    # Source: docs "Expansion": an untilEquilibrium run does not stop before step N_e. With a threshold every step
    # meets once discs touch, it stops right at step N_e.
    raw = grading_scene(grading(box=[0, 0, 0.04, 0.04], porosity=0.25, expansionSteps=120),
                        contactModel={"tangential": "coulomb", "damping": "viscous", "localDamping": 0.7},
                        run={"untilEquilibrium": True, "ratio": 0.9, "maxSteps": 1000},
                        walls=[{"from": [0, 0], "to": [0.04, 0], "material": "sand"}])
    scene = load_scene(raw)
    result = run_scene(scene, every=1)
    assert result.stopped_by == "equilibrium" and result.steps == 121
    below = [s.step for s in result.samples if s.ratio is not None and s.ratio < 0.9]
    assert below[0] < 60 and below[-1] == 120  # it would have stopped long before


def test_a_disc_removed_during_the_expansion_is_not_booked():
    # Source: docs "Expansion": the ledger starts at step N_e, the work of the steps before it is not booked and the
    # residual's step-0 energies are those of step N_e; a disc that left the run before N_e (guards.outside "remove")
    # is in neither, so `removed` stays 0 (booking it would offset the residual by its energy for good). A disc that
    # leaves after N_e is booked as usual: E_k + E_g at the start of its removal step (docs "Guards").
    steps = 30
    raw = grading_scene(grading(box=[0, 0, 0.2, 0.2], curve=[[0.005, 0], [0.008, 100]], porosity=0.99,
                                placementPorosity=0.999, expansionSteps=steps),
                        {"kind": "list", "material": "sand", "discs": [
                            {"x": 0.2049, "y": 0.3, "radius": 0.002, "vx": 10.0},
                            {"x": 0.2045, "y": 0.35, "radius": 0.002, "vx": 1.0}]},
                        guards={"domain": [-0.1, -0.1, 0.205, 0.5], "outside": "remove"},
                        timeStep={"mode": "fixed", "dt": 1e-5})
    scene = load_scene(raw)
    result = run_scene(scene, steps=80, every=1)
    (early, early_step, _), (late, late_step, _) = result.removals
    assert early_step < steps < late_step
    samples = {s.step: s for s in result.samples}
    assert samples[steps].ledger.removed == 0.0 and samples[steps].ledger.residual == 0.0
    assert samples[late_step - 1].ledger.removed == 0.0
    mass = 2650 * math.pi * 0.002 ** 2
    assert samples[late_step].ledger.removed == pytest.approx(0.5 * mass * 1.0 ** 2, rel=1e-12)
    assert abs(samples[79].ledger.residual) < 1e-15  # nothing else happens: the ledger balances exactly


def test_a_small_graded_assembly_expands_and_relaxes_to_equilibrium():
    # Source: docs "Graded assemblies" (seed 2.1: densification by radius expansion, cycling with local damping to
    # equilibrium). Placed at n_p = 0.75 in a walled box, grown to the target n = 0.3 over 300 steps, damped to a
    # ratio of 1e-3: the discs keep their true sizes (the report's porosity, measured by a circle holding the box),
    # the ledger starts at N_e (0 before, residual 0 at N_e), and the walls hold the assembly in balance.
    box = [0, 0, 0.03, 0.03]
    corners = [[0, 0], [0.03, 0], [0.03, 0.03], [0, 0.03]]
    walls = [{"from": corners[k], "to": corners[(k + 1) % 4], "material": "sand"} for k in range(4)]
    raw = grading_scene(grading(seed=7, box=box, curve=[[0.003, 0], [0.005, 50], [0.006, 100]], porosity=0.3,
                                expansionSteps=300),
                        contactModel={"tangential": "coulomb", "damping": "viscous", "localDamping": 0.7},
                        walls=walls, timeStep={"mode": "auto", "fraction": 0.5, "every": 10},
                        measure=[{"name": "box", "centre": [0.015, 0.015], "radius": 0.025}],
                        run={"untilEquilibrium": True, "ratio": 1e-3, "maxSteps": 20000})
    scene = load_scene(raw)
    assert 20 <= scene.particle_count <= 60
    result = run_scene(scene, every=100)
    assert result.stopped_by == "equilibrium" and result.steps > 300
    trace = trace_document(scene, result)
    (report,) = trace["assemblies"]
    assert abs(report["porosity"] - 0.3) <= sum(math.pi * (d / 2) ** 2 for d in (0.005, 0.006)) / (2 * 0.0009)
    samples = {s.step: s for s in result.samples}
    assert all(set(samples[n].ledger.as_trace().values()) == {0.0} for n in (0, 100, 200))
    assert samples[300].ledger.residual == 0.0 and samples[300].ledger.strain > 0
    # at rest (no gravity) the walls hold the assembly in balance: sum_w F_w = -sum_p F_p, and
    # |sum_p F_p| <= N mean |F_p| = N ratio mean_c |F_c| (docs "Mean unbalanced force ratio")
    last = result.last
    contacts = find_contacts(scene_at_end := grown_scene(scene, last.step), last.position,
                             result.final_state.wall_from, result.final_state.wall_to)
    forces = contact_forces(scene_at_end, replace(result.final_state, position=last.position), contacts)
    mean_contact = float(np.mean(np.hypot(forces.force[:, 0], forces.force[:, 1])))
    total = np.hypot(*last.wall_force.sum(axis=0))
    assert total <= scene.particle_count * last.ratio * mean_contact * 1.1
    assert np.abs(last.wall_force).sum() > 100 * total  # the walls do carry load
    # the circle holds the whole box: the grading's solid fraction (true radii; every disc fully in the circle)
    measured = last.measurements[0]
    assert measured["porosity"] == pytest.approx(1 - (1 - report["porosity"]) * 0.0009 / (math.pi * 0.025 ** 2),
                                                 rel=1e-12)
    assert measured["coordination"] > 2


G = grading(porosity=0.3)
BAD_GRADING = [
    ({"box": [0, 0, 0, 1]}, "particles[0].box: xmin must be < xmax"),
    ({"box": [0, 0, 0.007, 1]}, "particles[0].box: narrower than the largest sieve size"),
    ({"curve": [[0.002, 0]]}, "particles[0].curve: must have at least 2"),
    ({"curve": [[0.001 * (k + 1), 0 if k == 0 else 100] for k in range(101)]}, "particles[0].curve: must have at most 100 items"),
    ({"curve": [[0.002, 0], [0.002, 50], [0.008, 100]]}, "particles[0].curve[1][0]: sieve sizes must ascend"),
    ({"curve": [[0.002, 0], [0.004, 60], [0.005, 50], [0.008, 100]]},
     "particles[0].curve[2][1]: percent passing must not"),
    ({"curve": [[0.002, 5], [0.008, 100]]}, "particles[0].curve[0][1]: the smallest size must pass 0 %"),
    ({"curve": [[0.002, 0], [0.008, 99]]}, "particles[0].curve[1][1]: the largest size must pass 100 %"),
    ({"curve": [[0.002, 0], [0.008, 101]]}, "particles[0].curve[1][1]: must be in [0, 100]"),
    ({"curve": [[0, 0], [0.008, 100]]}, "particles[0].curve[0][0]: must be > 0"),
    ({"curve": [[0.002, 0, 1], [0.008, 100]]}, "particles[0].curve[0]: must be an array of 2 numbers"),
    ({"curve": [[0.002, 0], [0.008, "100"]]}, "particles[0].curve[1][1]: must be a number"),
    ({"porosity": 0}, "particles[0].porosity: must be in (0, 1)"),
    ({"porosity": 1}, "particles[0].porosity: must be in (0, 1)"),
    ({"placementPorosity": 1.5}, "particles[0].placementPorosity: must be in (0, 1)"),
    ({"expansionSteps": 0}, "particles[0].expansionSteps: must be in [1, 10000000]"),
    ({"expansionSteps": 2.5}, "particles[0].expansionSteps: must be an integer"),
    ({"expansionSteps": 10_000_001}, "particles[0].expansionSteps: must be in [1, 10000000]"),
    ({"porosity": None, "expansionSteps": 100}, "particles[0].expansionSteps: only with a target porosity"),
    ({"maxAttempts": 0}, "particles[0].maxAttempts: must be in [1, 1000000]"),
    ({"seed": -1}, "particles[0].seed: must be in [0, 4294967295]"),
    ({"seed": 2 ** 32}, "particles[0].seed: must be in [0, 4294967295]"),
    ({"material": "rock"}, 'particles[0].material: unknown material "rock"'),
    ({"count": 3}, "particles[0].count: unknown key"),
    ({"curve": None}, "particles[0].curve: is required"),
    ({"curve": [[1e-6, 0], [0.008, 100]]}, "particles: at most 1000000 particles"),
    ({"placementPorosity": 0.05, "maxAttempts": 50}, "particles[0]: grading placement failed"),
]


@pytest.mark.parametrize("change, message", BAD_GRADING, ids=[m for _, m in BAD_GRADING])
def test_bad_grading_groups_are_refused_naming_the_field(change, message):
    group = copy.deepcopy(G)
    for key, value in change.items():
        if value is None:
            group.pop(key, None)
        else:
            group[key] = value
    with pytest.raises(SceneError) as error:
        load_scene(grading_scene(group))
    assert str(error.value).startswith(message), str(error.value)


def test_bonds_are_refused_with_a_grading_group_that_has_a_target_porosity():
    # Source: docs "Bonds": refused with a grading group that has a target porosity (path `bonds`); a grading group
    # placed at its true size may be bonded.
    bonds = [{"kind": "contact", "gap": 1e-3, "normalStrength": 1, "shearStrength": 1}]
    with pytest.raises(SceneError) as error:
        load_scene(grading_scene(grading(porosity=0.3), bonds=bonds))
    assert str(error.value).startswith("bonds: bonds are refused with a grading group that has a target porosity")
    scene = load_scene(grading_scene(grading(placementPorosity=0.6), bonds=bonds))
    assert scene.bonds.count > 0
