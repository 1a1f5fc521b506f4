"""The layered elastic reference (reference/elastic): the Fourier-mode solution against Flamant's closed forms,
against itself (integral and series, interface conditions, symmetry, statics), and against the finite elements.

Stresses compression positive, z depth below the surface, tau_xz with Flamant's sign (reference/elastic/layered.py).
"""
from __future__ import annotations

import numpy as np
import pytest

from reference.elastic.layered import (Base, Layer, Strip, box_circle_mean, box_solution, flamant_strips,
                                       infinite_solution, layer_from_plane_strain, plane_strain_constants)

P = 8e5  # the tyre pressure, Pa: the scale of every absolute tolerance below
# the seed's pavement (table 3; Dondi et al. 2007) in the DEM's box: asphalt, base, subgrade on a rigid floor
PAVEMENT = [Layer(0.23, 2200e6, 0.35), Layer(0.30, 800e6, 0.45), Layer(0.05, 150e6, 0.47)]
WIDTH = 2.0
TWIN = [Strip(1 - 0.268, 1 - 0.05, P), Strip(1 + 0.05, 1 + 0.268, P)]
# the same tyres with shear tractions (a braking and a dragged wheel): q = 0.3 p and -0.2 p
BRAKING = [Strip(1 - 0.268, 1 - 0.05, P, 0.3 * P), Strip(1 + 0.05, 1 + 0.268, P, -0.2 * P)]
ONE = [Strip(-0.1, 0.1, 1.0)]
SHEAR = [Strip(-0.1, 0.1, 0.0, 1.0)]
# points below a 0.2 m strip, on and off its axis, where every component is well away from zero
XS = np.array([0.05, 0.1, 0.2, 0.4, -0.3, 0.15])
ZS = np.array([0.1, 0.2, 0.15, 0.3, 0.5, 0.05])


def _rel(a, b):
    return np.max(np.abs(a - b) / np.abs(b))


@pytest.mark.parametrize("strips", [ONE, SHEAR], ids=["pressure", "shear"])
def test_half_space_is_flamant_to_round_off(strips):
    # no layer, an elastic half-space: Flamant's strip exactly; the error is the quadrature's (Gauss-Legendre panels
    # on a smooth, exponentially decaying integrand): measured 2e-15, asserted 1e-9 of the load
    f = infinite_solution([], Base("elastic", 100e6, 0.3), strips, XS, ZS)
    ref = flamant_strips(strips, XS, ZS)
    for got, want in zip((f.sigma_zz, f.sigma_xx, f.tau_xz), ref):
        assert np.max(np.abs(got - want)) < 1e-9


def test_deep_layer_on_rigid_base_is_flamant():
    # one homogeneous layer 1 km deep (5000 strip widths) on a rigid bonded base: Flamant's strip within 0.5 % at
    # every point and component (the brief's bar). The base's constraint adds a uniform sigma_xx of about 0.41 P/H
    # (P = 0.2 p the strip's load; measured 8.3e-5 p at H = 1 km, 8.3e-4 p at 100 m): 0.17 % of the smallest
    # sigma_xx here; sigma_zz and tau_xz to 1e-6
    # k h reaches 8e5 here: no exponential may overflow or give NaN (they all decay: the module doc)
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        f = infinite_solution([Layer(1000.0, 100e6, 0.3)], Base("rigid"), ONE, XS, ZS)
    s_zz, s_xx, tau = flamant_strips(ONE, XS, ZS)
    assert _rel(f.sigma_zz, s_zz) < 0.005 and _rel(f.sigma_xx, s_xx) < 0.005 and _rel(f.tau_xz, tau) < 0.005
    assert np.max(np.abs(f.sigma_zz - s_zz)) < 1e-6 and np.max(np.abs(f.tau_xz - tau)) < 1e-6
    # and the shear strip the same way
    g = infinite_solution([Layer(1000.0, 100e6, 0.3)], Base("rigid"), SHEAR, XS, ZS)
    for got, want in zip((g.sigma_zz, g.sigma_xx, g.tau_xz), flamant_strips(SHEAR, XS, ZS)):
        assert _rel(got, want) < 0.005


def test_identical_layers_on_a_half_space_are_homogeneous():
    # three layers of the half-space's own material: the interface conditions must leave Flamant's field untouched
    same = Layer(0.1, 300e6, 0.4)
    f = infinite_solution([same, Layer(0.25, 300e6, 0.4), same], Base("elastic", 300e6, 0.4), ONE,
                          XS, ZS + 0.02)
    for got, want in zip((f.sigma_zz, f.sigma_xx, f.tau_xz), flamant_strips(ONE, XS, ZS + 0.02)):
        assert np.max(np.abs(got - want)) < 1e-9


def test_box_series_tends_to_the_infinite_integral():
    # the same stack, rigid base, in a box 100 m wide (the rollers 50 m from the load): the series and the integral
    # are two independent sums of the same modes; measured to 1e-10 p, asserted 1e-6 p (stresses) and 1e-6 relative
    # (displacements, ~1e-4 m)
    wide = 100.0
    c = wide / 2
    x = np.array([0.0, 0.159, 0.3, 0.6, -0.2])
    z = np.array([0.05, 0.23, 0.53, 0.3, 0.4])
    for twin in (TWIN, BRAKING):  # the pressures alone, then with the tyres' shear (the shear's series too)
        strips = [Strip(s.start - 1 + c, s.end - 1 + c, s.pressure, s.shear) for s in twin]
        f = box_solution(PAVEMENT, Base("rigid"), strips, wide, x + c, z)
        g = infinite_solution(PAVEMENT, Base("rigid"), [Strip(s.start - 1, s.end - 1, s.pressure, s.shear)
                                                        for s in twin], x, z)
        for name in ("sigma_zz", "sigma_xx", "tau_xz"):
            assert np.max(np.abs(getattr(f, name) - getattr(g, name))) < 1e-6 * P
        for name in ("u_x", "u_z"):
            assert np.max(np.abs(getattr(f, name) - getattr(g, name))) < 1e-6 * np.max(np.abs(g.u_z))


def test_surface_tractions_and_floor():
    # at the surface sigma_zz = p under a tyre and 0 between them, tau_xz = 0 (no shear applied): the series at 1 mm
    # depth, away from the strips' edges (Flamant's sigma_zz at 1 mm is within 2e-3 p of the surface value there)
    x = np.array([0.3, 0.841, 1.0, 1.159, 1.7])
    f = box_solution(PAVEMENT, Base("rigid"), TWIN, WIDTH, x, np.full(x.size, 1e-3))
    assert np.allclose(f.sigma_zz, [0, P, 0, P, 0], atol=2e-3 * P)
    assert np.max(np.abs(f.tau_xz)) < 2e-3 * P
    # the rigid bonded floor: no displacement at z = H
    g = box_solution(PAVEMENT, Base("rigid"), TWIN, WIDTH, x, np.full(x.size, 0.58))
    assert np.max(np.abs(g.u_x)) < 1e-15 and np.max(np.abs(g.u_z)) < 1e-15
    # side rollers: no u_x and no shear at the walls (each term is sin kx: exact)
    w = box_solution(PAVEMENT, Base("rigid"), TWIN, WIDTH, [0.0, WIDTH], [0.3, 0.3])
    assert np.max(np.abs(w.u_x)) < 1e-15 and np.max(np.abs(w.tau_xz)) < 1e-9 * P


def test_interfaces_bonded():
    # across each interface sigma_zz and tau_xz are continuous (equilibrium) and so is eps_xx = du_x/dx (bonded):
    # in plane strain eps_xx = [(1 - nu^2) s_xx - nu (1 + nu) s_zz]/E, so the jump of sigma_xx is fixed by the moduli
    x = np.linspace(0.1, 1.9, 13)
    for depth, upper, lower in ((0.23, PAVEMENT[0], PAVEMENT[1]), (0.53, PAVEMENT[1], PAVEMENT[2])):
        a = box_solution(PAVEMENT, Base("rigid"), TWIN, WIDTH, x, depth, side="above")
        b = box_solution(PAVEMENT, Base("rigid"), TWIN, WIDTH, x, depth, side="below")
        assert np.max(np.abs(a.sigma_zz - b.sigma_zz)) < 1e-9 * P
        assert np.max(np.abs(a.tau_xz - b.tau_xz)) < 1e-9 * P
        assert np.max(np.abs(a.u_x - b.u_x)) < 1e-15 and np.max(np.abs(a.u_z - b.u_z)) < 1e-15

        def strain(f, layer):
            nu, e = layer.poisson, layer.modulus
            return ((1 - nu ** 2) * f.sigma_xx - nu * (1 + nu) * f.sigma_zz) / e

        assert np.max(np.abs(strain(a, upper) - strain(b, lower))) < 1e-9 * np.max(np.abs(strain(a, upper)))
        assert np.max(np.abs(a.sigma_xx - b.sigma_xx)) > 0.05 * P  # and sigma_xx does jump (stiff over soft)


def test_symmetry_of_the_twin():
    # the twin tyre is symmetric about the box's centre: sigma_zz, sigma_xx and u_z even, tau_xz and u_x odd
    d = np.array([0.0, 0.03, 0.159, 0.4, 0.9])
    z = np.array([0.1, 0.23, 0.35, 0.53, 0.2])
    r = box_solution(PAVEMENT, Base("rigid"), TWIN, WIDTH, 1 + d, z)
    l = box_solution(PAVEMENT, Base("rigid"), TWIN, WIDTH, 1 - d, z)
    assert np.max(np.abs(r.sigma_zz - l.sigma_zz)) < 1e-9 * P and np.max(np.abs(r.sigma_xx - l.sigma_xx)) < 1e-9 * P
    assert np.max(np.abs(r.tau_xz + l.tau_xz)) < 1e-9 * P
    assert np.max(np.abs(r.u_x + l.u_x)) < 1e-15 and np.max(np.abs(r.u_z - l.u_z)) < 1e-15


def test_reciprocity():
    # Maxwell-Betti: the work of strip B's pressure on the deflection under strip A's equals the work of A's on B's,
    # int_B u_z^A dx = int_A u_z^B dx (unit pressures), for strips of different widths anywhere in the box: a check
    # of the whole solution's symmetry (the layers' stiffness operator is self-adjoint) that no single mode shows.
    # Gauss-Legendre on each strip (u_z is smooth there, the strips apart); measured 2e-10 (2e-7 with 2000 terms), asserted 1e-6 relative
    a, b = Strip(0.3, 0.5, 1.0), Strip(1.2, 1.65, 1.0)
    g, w = np.polynomial.legendre.leggauss(32)

    def work(load, on):
        x = (on.end - on.start) / 2 * g + (on.end + on.start) / 2
        u = box_solution(PAVEMENT, Base("rigid"), [load], WIDTH, x, 0 * x, terms=20000).u_z
        return np.sum(u * w) * (on.end - on.start) / 2

    ab, ba = work(a, b), work(b, a)
    assert abs(ab - ba) < 1e-6 * abs(ab)


def test_stiff_half_space_tends_to_the_rigid_base():
    # the seed's half-space, E = 1e12 Pa, nu = 0.5 (the incompressible limit is in the equations: kappa = 1): its
    # compliance is 1/7000 of the subgrade's, so the stresses differ from the rigid base's by about that (measured
    # 1.8e-4 p), asserted 1e-3 p; u is unbounded on a half-space in 2D, so NaN
    x = np.array([0.841, 1.0, 1.4])
    z = np.array([0.23, 0.53, 0.3])
    e = box_solution(PAVEMENT, Base("elastic", 1e12, 0.5), TWIN, WIDTH, x, z)
    r = box_solution(PAVEMENT, Base("rigid"), TWIN, WIDTH, x, z)
    for name in ("sigma_zz", "sigma_xx", "tau_xz"):
        assert np.max(np.abs(getattr(e, name) - getattr(r, name))) < 1e-3 * P
    assert np.all(np.isnan(e.u_z))


def test_circle_mean_against_a_grid():
    # the mean over a circle that crosses an interface (exact along x, Gauss in the angle) against the midpoint rule
    # of the point solution on a 100 x 100 grid whose rows are cut at the interface (so that no cell straddles the
    # jump of sigma_xx): the grid's error is its ragged edge on the circle, measured 1.5e-4 p (and 2.5e-5 p on
    # sigma_zz, 1e-5 p on tau_xz at 1/200); asserted 5e-4 p
    cx, cz, r, interface = 0.841, 0.2, 0.08, 0.23
    mean = box_circle_mean(PAVEMENT, Base("rigid"), TWIN, WIDTH, cx, cz, r)
    n = 100
    h = 2 * r / n
    rows = interface + (np.arange(-n - 2, n + 2) + 0.5) * h
    cols = cx - r + (np.arange(n) + 0.5) * h
    x, z = np.meshgrid(cols, rows)
    inside = (x - cx) ** 2 + (z - cz) ** 2 <= r * r
    f = box_solution(PAVEMENT, Base("rigid"), TWIN, WIDTH, x[inside], z[inside])
    for name in ("sigma_zz", "sigma_xx", "tau_xz"):
        assert abs(float(getattr(mean, name)) - np.mean(getattr(f, name))) < 5e-4 * P
    assert abs(float(mean.u_z) - np.mean(f.u_z)) < 1e-3 * abs(float(mean.u_z))  # measured 1.4e-4
    # and the Gauss rule is converged: twice the nodes change nothing above 1e-12 p
    twice = box_circle_mean(PAVEMENT, Base("rigid"), TWIN, WIDTH, cx, cz, r, angles=96)
    assert all(abs(float(a) - float(b)) < 1e-12 * P for a, b in zip(mean[:3], twice[:3]))


def test_uniform_load_is_confined_compression():
    # the whole surface loaded in the box (one strip wall to wall): every mode but n = 0 vanishes, the layers are in
    # 1D confined compression: sigma_zz = p, sigma_xx = nu/(1 - nu) p = nu' p (the plane-strain Poisson's ratio of
    # plane_strain_constants), u_z at the surface = p sum h_i (1 - 2 nu_i)(1 + nu_i)/(E_i (1 - nu_i))
    f = box_solution(PAVEMENT, Base("rigid"), [Strip(0.0, WIDTH, P)], WIDTH, [0.5, 1.3, 0.7], [0.1, 0.4, 0.55])
    assert np.allclose(f.sigma_zz, P, rtol=1e-9)
    nu2d = [plane_strain_constants(l.modulus, l.poisson)[1] for l in (PAVEMENT[0], PAVEMENT[1], PAVEMENT[2])]
    assert np.allclose(f.sigma_xx, np.array(nu2d) * P, rtol=1e-9)
    top = box_solution(PAVEMENT, Base("rigid"), [Strip(0.0, WIDTH, P)], WIDTH, [1.0], [0.0]).u_z[0]
    squash = sum(l.thickness * (1 - 2 * l.poisson) * (1 + l.poisson) / (l.modulus * (1 - l.poisson))
                 for l in PAVEMENT)
    assert abs(top - P * squash) < 1e-9 * P * squash
    # and a calibrated 2D material's constants come back as the 3D ones
    layer = layer_from_plane_strain(0.3, *plane_strain_constants(800e6, 0.45))
    assert abs(layer.modulus - 800e6) < 1e-3 and abs(layer.poisson - 0.45) < 1e-12


def test_bad_input_names_the_field():
    with pytest.raises(ValueError, match=r"layers\[1\]\.poisson"):
        box_solution([Layer(0.1, 1e8, 0.3), Layer(0.1, 1e8, 0.7)], Base("rigid"), TWIN, WIDTH, 1.0, 0.1)
    with pytest.raises(ValueError, match=r"layers\[0\]\.thickness"):
        box_solution([Layer(0.0, 1e8, 0.3)], Base("rigid"), TWIN, WIDTH, 1.0, 0.1)
    with pytest.raises(ValueError, match=r"base\.modulus"):
        infinite_solution(PAVEMENT, Base("elastic", -1.0, 0.3), ONE, 0.0, 0.1)
    with pytest.raises(ValueError, match=r"strips\[0\]"):
        box_solution(PAVEMENT, Base("rigid"), [Strip(0.5, 0.4, P)], WIDTH, 1.0, 0.1)
    with pytest.raises(ValueError, match=r"strips\[1\]: .* inside the box"):
        box_solution(PAVEMENT, Base("rigid"), [TWIN[0], Strip(1.9, 2.1, P)], WIDTH, 1.0, 0.1)
    with pytest.raises(ValueError, match=r"z: the rigid base"):
        box_solution(PAVEMENT, Base("rigid"), TWIN, WIDTH, 1.0, 0.7)
    with pytest.raises(ValueError, match=r"z: the infinite variant"):
        infinite_solution(PAVEMENT, Base("rigid"), ONE, 0.0, 0.0)
    with pytest.raises(ValueError, match=r"base\.kind"):
        box_solution(PAVEMENT, Base("floating"), TWIN, WIDTH, 1.0, 0.1)


# ---------------------------------------------------------------------------------------------------------------
# The finite elements (scikit-fem) against the series: the same box, side rollers, rigid floor


@pytest.fixture(scope="module")
def fem_meshes():
    from reference.elastic.fem import box_fem
    # 2 cm cells over the loaded zone and through the layers, and the same halved (1 cm): 19k and 75k dofs, ~5 s
    return box_fem(PAVEMENT, TWIN, WIDTH, size=0.02), box_fem(PAVEMENT, TWIN, WIDTH, size=0.02, refine=1)


def _comparison_points():
    """(x, z, side) of the comparison: planes bb (asphalt/base, z = 0.23) and cc (base/subgrade, 0.53) across the
    box, each side of the interface; the axis under a tyre (x = 0.841) and between the tyres (x = 1) in depth."""
    x = np.linspace(0.1, 1.9, 19)
    sets = [(x, np.full(x.size, depth), side) for depth in (0.23, 0.53) for side in ("above", "below")]
    z = np.linspace(0.02, 0.56, 28)
    sets += [(np.full(z.size, xa), z, "below") for xa in (0.841, 1.0)]
    return sets


def _errors(fem):
    out = []
    for x, z, side in _comparison_points():
        exact = box_solution(PAVEMENT, Base("rigid"), TWIN, WIDTH, x, z, side=side)
        got = fem.sample(x, z, side=side)
        for name in ("sigma_zz", "sigma_xx", "tau_xz"):
            out.append((getattr(got, name), getattr(exact, name)))
    return out


def test_fem_agrees_with_the_series(fem_meshes):
    # the brief's bar: within 2 % at the interfaces and on the axes, where a stress is not near zero (above 5 % of p;
    # measured at most 0.9 %, sigma_xx on the tyre's axis); everywhere within 0.5 % of p (measured 0.19 %)
    _, fine = fem_meshes
    for got, exact in _errors(fine):
        big = np.abs(exact) > 0.05 * P
        assert np.max(np.abs(got - exact)[big] / np.abs(exact[big]), initial=0) < 0.02
        assert np.max(np.abs(got - exact)) < 0.005 * P
    # the surface deflection (u_z at z = 0), measured to 1e-5 relative, asserted 1e-3
    x = np.linspace(0.1, 1.9, 10)
    exact = box_solution(PAVEMENT, Base("rigid"), TWIN, WIDTH, x, 0 * x, terms=20000).u_z
    assert np.max(np.abs(fine.sample(x, 0 * x).u_z - exact)) < 1e-3 * np.max(np.abs(exact))


def test_fem_mesh_converged(fem_meshes):
    coarse, fine = fem_meshes
    # the two meshes agree at the interfaces to 2.5e-3 p (the stress in units of p to two decimals; measured 1.6e-3)
    for (a, _), (b, _) in list(zip(_errors(coarse), _errors(fine)))[:12]:
        assert np.max(np.abs(a - b)) < 2.5e-3 * P
    # and halving the cells cuts the largest error against the series at least 3-fold (P2 stresses: 4-fold
    # expected; measured 10-fold, 0.020 p -> 0.0019 p, the worst point near the surface between the tyres)
    worst = [max(np.max(np.abs(g - e)) for g, e in _errors(m)) for m in fem_meshes]
    assert worst[1] < worst[0] / 3


def test_fem_agrees_with_the_series_under_shear():
    # the tyres with shear tractions, on the 2 cm mesh (0.7 s): the series' sine coefficients Q_n against the FEM's
    # facet load q. At the interfaces within 2 % where a stress exceeds 5 % of p (measured 1.35 %) and 0.5 % of p
    # everywhere there (measured 0.18 %)
    from reference.elastic.fem import box_fem
    fem = box_fem(PAVEMENT, BRAKING, WIDTH, size=0.02)
    for x, z, side in _comparison_points()[:4]:
        exact = box_solution(PAVEMENT, Base("rigid"), BRAKING, WIDTH, x, z, side=side)
        got = fem.sample(x, z, side=side)
        for name in ("sigma_zz", "sigma_xx", "tau_xz"):
            e, g = getattr(exact, name), getattr(got, name)
            big = np.abs(e) > 0.05 * P
            assert np.max(np.abs(g - e)[big] / np.abs(e[big]), initial=0) < 0.02
            assert np.max(np.abs(g - e)) < 0.005 * P


def test_fem_floor_carries_the_load(fem_meshes):
    # statics of the FEM itself: sigma_zz integrated across the box at any depth is the tyres' 348.8 kN/m
    # (Simpson on 2 mm steps of the recovered stress; measured within 1e-4, asserted 1e-3)
    _, fine = fem_meshes
    total = sum(s.pressure * (s.end - s.start) for s in TWIN)
    x = np.linspace(0, WIDTH, 1001)
    for depth in (0.1, 0.3, 0.5):
        s = fine.sample(x, np.full(x.size, depth)).sigma_zz
        integral = (x[1] - x[0]) / 3 * (s[0] + s[-1] + 4 * s[1:-1:2].sum() + 2 * s[2:-1:2].sum())
        assert abs(integral - total) < 1e-3 * total


# ---------------------------------------------------------------------------------------------------------------
# The committed reference of the pavement scene (tools/pavement-reference.py)


def _tool():
    import importlib.util
    from ref_helpers import ROOT
    spec = importlib.util.spec_from_file_location("pavement_reference", ROOT / "tools" / "pavement-reference.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_pavement_reference_not_stale():
    # recomputed from public/scenes/pavement.json, the committed file must match to 1e-8 (10 digits are written);
    # stale after `npm run scenes` rebuilds the pavement: then run .venv/bin/python tools/pavement-reference.py
    import json
    tool = _tool()
    committed = json.loads(tool.OUT.read_text())
    fresh = tool.compute(json.loads(tool.SCENE.read_text()))
    assert tool.same(committed, fresh), f"{tool.OUT} is stale: run .venv/bin/python tools/pavement-reference.py"


def test_pavement_reference_statics():
    # what the file says must hold whatever the scene: the tyres carry the scene's loads (2 x 174.4 kN/m at 0.8 MPa
    # on 0.218 m), sigma_yy under a tyre 1 cm down is within 1 % of the tyre pressure (Flamant's decay over 1 cm
    # of a 0.218 m strip: 0.1 %; the layers' effect that close to the surface: small), and the interfaces' sigma_yy
    # and sigma_xy are continuous while sigma_xx jumps
    import json
    tool = _tool()
    data = json.loads(tool.OUT.read_text())
    assert [round(s["pressure"] * (s["to"] - s["from"])) for s in data["strips"]] == [174400, 174400]
    line = data["lines"][0]
    assert abs(line["sigma_yy"][0] - 8e5) < 0.01 * 8e5
    planes = {(p["name"], p.get("side")): p for p in data["planes"]}
    for name in ("bb", "cc"):
        above, below = planes[(name, "above")], planes[(name, "below")]
        assert np.allclose(above["sigma_yy"], below["sigma_yy"], rtol=0, atol=1e-6 * P)
        assert np.allclose(above["sigma_xy"], below["sigma_xy"], rtol=0, atol=1e-6 * P)
        assert np.max(np.abs(np.subtract(above["sigma_xx"], below["sigma_xx"]))) > 0.05 * P
