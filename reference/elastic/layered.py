"""Strip loads on a stack of bonded isotropic elastic layers in plane strain: the 2D counterpart of BISAR.

The layers lie on a rigid base (bonded: u = 0 under the last layer) or on an elastic half-space. Each Fourier mode
k of the surface load is solved exactly by the global-matrix form of the transfer-matrix method (Small & Booker
1984, part 1; Burmister 1945 in 2D), and the modes are summed two ways:

- `infinite_solution`: layers of infinite extent, a Fourier integral over k (Gauss-Legendre panels);
- `box_solution`, `box_circle_mean`: a box 0 <= x <= W with side rollers (u_x = 0, tau_xz = 0 at x = 0 and W), a
  Fourier cosine / sine series, exact for rollers (each term meets them): the DEM's box.

Frame and signs: x across, z depth below the surface (down); u_x, u_z along them. Inside, stresses are tension
positive (sigma^t); everything returned is **compression positive**, sigma = -sigma^t, for sigma_zz, sigma_xx and
tau_xz alike (so under a vertical strip tau_xz = (p/pi)(sin^2 theta_1 - sin^2 theta_2), Flamant's sign).
A strip's `pressure` p pushes down (+z), its `shear` q pushes along +x.

One mode (see reference/elastic/README.md for the derivation): u_x = U(z) sin kx, u_z = W(z) cos kx. In layer i
(shear modulus mu, Poisson's ratio nu, kappa = 3 - 4 nu, local depth zeta in [0, h], t = k zeta, s = k (h - zeta))
  2 mu k U = (A + B t) e^-t + (C + D s) e^-s
  2 mu k W = (A + (kappa + t) B) e^-t - (C + (kappa + s) D) e^-s
  sigma^t_zz = -(A + (2(1 - nu) + t) B) e^-t - (C + (2(1 - nu) + s) D) e^-s        (times cos kx)
  sigma^t_xx =  (A + (t - 2 nu) B) e^-t + (C + (s - 2 nu) D) e^-s                  (times cos kx)
  tau^t_xz   = -(A + (1 - 2 nu + t) B) e^-t + (C + (1 - 2 nu + s) D) e^-s          (times sin kx)
Every exponential decays away from the face it is measured from, so no term overflows however thick the layer or
high the wavenumber (the growing e^{kz} of the classic transfer matrix never appears). The half-space keeps A, B.
Conditions: sigma^t_zz = -P and tau^t_xz = -Q at the surface; U, W, sigma^t_zz, tau^t_xz continuous at each
interface; U = W = 0 on a rigid base. kappa and nu only (no lambda), so nu = 0.5 (the seed's half-space) is fine.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple, Sequence

import numpy as np

# e^-40 ~ 4e-18: a mode beyond k z = 40 adds nothing a float64 can hold (times a polynomial in k z of degree 1).
DECAY = 40.0


@dataclass(frozen=True)
class Layer:
    """One layer: thickness (m, > 0), Young's modulus (Pa, > 0), Poisson's ratio (-1 < nu <= 0.5). These are the
    3D constants; plane strain is built into the equations (kappa = 3 - 4 nu)."""
    thickness: float
    modulus: float
    poisson: float


@dataclass(frozen=True)
class Base:
    """What the layers rest on: 'rigid' (bonded, u = 0) or 'elastic' (a half-space with modulus Pa and poisson)."""
    kind: str = "rigid"
    modulus: float = 0.0
    poisson: float = 0.0


@dataclass(frozen=True)
class Strip:
    """A uniform strip load on the surface from x = start to x = end (m, start < end): pressure (Pa, pushing down,
    +z) and shear (Pa, pushing along +x)."""
    start: float
    end: float
    pressure: float = 0.0
    shear: float = 0.0


class Fields(NamedTuple):
    """Results at the points (arrays of the points' shape): stresses in Pa, compression positive (tau_xz too: see
    the module doc), displacements in m along +x and +z (down)."""
    sigma_zz: np.ndarray
    sigma_xx: np.ndarray
    tau_xz: np.ndarray
    u_x: np.ndarray
    u_z: np.ndarray


def plane_strain_constants(modulus: float, poisson: float) -> tuple[float, float]:
    """E' = E/(1 - nu^2), nu' = nu/(1 - nu): the constants a 2D (plane-strain) medium shows, what a 2D biaxial test
    of a DEM material measures (eps_xx = (sigma_xx - nu' sigma_zz)/E' in plane strain)."""
    return modulus / (1 - poisson ** 2), poisson / (1 - poisson)


def layer_from_plane_strain(thickness: float, modulus_2d: float, poisson_2d: float) -> Layer:
    """A layer from its plane-strain constants E' (Pa), nu' (0 <= nu' < 1 for 0 <= nu < 0.5): nu = nu'/(1 + nu'),
    E = E' (1 - nu^2); the inverse of `plane_strain_constants` (a calibrated DEM material's E', nu' go in here)."""
    if not (np.isfinite(poisson_2d) and -0.5 < poisson_2d):
        raise ValueError(f"poisson_2d: must be finite and > -0.5, got {poisson_2d}")
    poisson = poisson_2d / (1 + poisson_2d)
    return Layer(thickness, modulus_2d * (1 - poisson ** 2), poisson)


def _check_elastic(name: str, modulus: float, poisson: float) -> None:
    if not (np.isfinite(modulus) and modulus > 0):
        raise ValueError(f"{name}.modulus: must be a finite number > 0 (Pa), got {modulus}")
    if not (np.isfinite(poisson) and -1 < poisson <= 0.5):
        raise ValueError(f"{name}.poisson: must be in (-1, 0.5], got {poisson}")


def check_stack(layers: Sequence[Layer], base: Base) -> None:
    """Raises ValueError naming the field and the reason for a stack the solver cannot take."""
    for i, layer in enumerate(layers):
        if not (np.isfinite(layer.thickness) and layer.thickness > 0):
            raise ValueError(f"layers[{i}].thickness: must be a finite number > 0 (m), got {layer.thickness}")
        _check_elastic(f"layers[{i}]", layer.modulus, layer.poisson)
    if base.kind == "elastic":
        _check_elastic("base", base.modulus, base.poisson)
    elif base.kind == "rigid":
        if not layers:
            raise ValueError("layers: a rigid base needs at least one layer")
    else:
        raise ValueError(f"base.kind: must be 'rigid' or 'elastic', got {base.kind!r}")


def check_strips(strips: Sequence[Strip], width: float | None = None) -> None:
    if not strips:
        raise ValueError("strips: at least one strip load is needed")
    for j, s in enumerate(strips):
        for key in ("start", "end", "pressure", "shear"):
            if not np.isfinite(getattr(s, key)):
                raise ValueError(f"strips[{j}].{key}: must be finite, got {getattr(s, key)}")
        if not s.start < s.end:
            raise ValueError(f"strips[{j}]: start ({s.start}) must be below end ({s.end})")
        if width is not None and (s.start < 0 or s.end > width):
            raise ValueError(f"strips[{j}]: [{s.start}, {s.end}] must lie inside the box [0, {width}]")


def _materials(layers: Sequence[Layer], base: Base):
    """Shear modulus and nu of each solid: the layers, then the half-space if elastic."""
    solids = [(l.modulus, l.poisson) for l in layers]
    if base.kind == "elastic":
        solids.append((base.modulus, base.poisson))
    mu = np.array([e / (2 * (1 + nu)) for e, nu in solids])
    nu = np.array([nu for _, nu in solids])
    return mu, nu


def _mode_fields(nu, scale, t, s, a, b, c, d):
    """The one source of the mode's expressions (module doc): (U, W, s_zz^t, tau^t, s_xx^t) from coefficients
    A, B (decaying from the top, t = k zeta) and C, D (from the bottom, s = k (h - zeta); None for a half-space),
    U and W times `scale` (1/(2 mu k) gives metres per pascal)."""
    kappa = 3 - 4 * nu
    et = np.exp(-t)
    a1, b1 = (a + t * b) * et, b * et
    if c is None:
        c1 = d1 = 0.0 * a1
    else:
        es = np.exp(-s)
        c1, d1 = (c + s * d) * es, d * es
    return (scale * (a1 + c1),
            scale * (a1 + kappa * b1 - c1 - kappa * d1),
            -(a1 + 2 * (1 - nu) * b1) - (c1 + 2 * (1 - nu) * d1),
            -(a1 + (1 - 2 * nu) * b1) + (c1 + (1 - 2 * nu) * d1),
            a1 - 2 * nu * b1 + c1 - 2 * nu * d1)


def _face(k, at_bottom, thickness, mu, nu, mu_ref):
    """The columns (A, B, C, D; A, B for a half-space, thickness None) of one solid at its top or bottom face: rows
    (2 mu_ref k U, 2 mu_ref k W, s_zz^t, tau_xz^t), shape (nk, 4, ncols). Scaling U, W by 2 mu_ref k keeps all
    entries of one size, the stresses' (every exponential <= 1)."""
    ncols = 2 if thickness is None else 4
    depth = thickness if at_bottom else 0.0
    t = k * depth
    s = None if thickness is None else k * (thickness - depth)
    cols = np.zeros((k.size, 4, ncols))
    for j in range(ncols):
        unit = [np.full(k.size, float(j == m)) for m in range(4)]
        fields = _mode_fields(nu, mu_ref / mu, t, s, unit[0], unit[1], *((None, None) if thickness is None
                                                                         else (unit[2], unit[3])))
        for row in range(4):
            cols[:, row, j] = fields[row]
    return cols


def mode_coefficients(layers: Sequence[Layer], base: Base, k: np.ndarray) -> np.ndarray:
    """The coefficients (A, B, C, D) of every solid for unit surface loads, per wavenumber k (1/m, > 0):
    shape (nk, nsolids, 4, 2), last axis the load: vertical P = 1 (sigma^t_zz = -cos kx) and horizontal Q = 1
    (tau^t_xz = -sin kx). One dense solve per k of the global matrix (4 unknowns a layer, 2 for a half-space)."""
    k = np.asarray(k, dtype=float)
    mu, nu = _materials(layers, base)
    n_layers = len(layers)
    elastic = base.kind == "elastic"
    n = 4 * n_layers + (2 if elastic else 0)
    mu_ref = mu[0]
    matrix = np.zeros((k.size, n, n))
    rhs = np.zeros((k.size, n, 2))

    def block(i, at_bottom):
        """Rows (U, W, s_zz, tau) of solid i's columns at its top (or bottom) face: (nk, 4, ncols)."""
        h = None if i == n_layers else layers[i].thickness  # i == n_layers: the half-space, at its top
        return _face(k, at_bottom, h, mu[i], nu[i], mu_ref)

    # surface: rows 0, 1 are s_zz^t = -P, tau^t = -Q
    top = block(0, False)
    width0 = top.shape[-1]
    matrix[:, 0:2, 0:width0] = top[:, 2:4, :]
    rhs[:, 0, 0] = -1.0
    rhs[:, 1, 1] = -1.0
    row = 2
    for i in range(n_layers):
        below = i + 1
        here = block(i, True)
        col = 4 * i
        if below < n_layers or elastic:
            nxt = block(below, False)
            matrix[:, row:row + 4, col:col + 4] = here
            matrix[:, row:row + 4, col + 4:col + 4 + nxt.shape[-1]] = -nxt
            row += 4
        else:  # rigid base: U = W = 0
            matrix[:, row:row + 2, col:col + 4] = here[:, 0:2, :]
            row += 2
    assert row == n
    solution = np.linalg.solve(matrix, rhs)
    coefficients = np.zeros((k.size, n_layers + (1 if elastic else 0), 4, 2))
    for i in range(n_layers):
        coefficients[:, i] = solution[:, 4 * i:4 * i + 4]
    if elastic:
        coefficients[:, n_layers, 0:2] = solution[:, 4 * n_layers:]
    return coefficients


def locate(layers: Sequence[Layer], base: Base, z: np.ndarray, side: str = "below"):
    """The solid index and local depth of each depth z (m, >= 0). A point on an interface (within 1e-12 m) belongs
    to the layer below it (side 'below') or above it ('above'): sigma_xx jumps there, the rest is continuous."""
    if side not in ("below", "above"):
        raise ValueError(f"side: must be 'below' or 'above', got {side!r}")
    z = np.asarray(z, dtype=float)
    if not np.all(np.isfinite(z)):
        raise ValueError("z: every depth must be finite")
    if np.any(z < -1e-12):
        raise ValueError(f"z: depths are below the surface (z >= 0), got {z.min()}")
    tops = np.concatenate([[0.0], np.cumsum([l.thickness for l in layers])])
    total = tops[-1]
    if base.kind == "rigid" and np.any(z > total + 1e-12):
        raise ValueError(f"z: the rigid base is at depth {total} m, got a point at {z.max()}")
    if side == "below":
        index = np.searchsorted(tops, z + 1e-12, side="right") - 1
    else:
        index = np.searchsorted(tops, z - 1e-12, side="left") - 1
    index = np.clip(index, 0, len(layers) if base.kind == "elastic" else len(layers) - 1)
    local = np.clip(z - tops[index], 0.0, None)
    if base.kind == "rigid":
        local = np.minimum(local, np.array([l.thickness for l in layers])[index])
    return index, local


def _amplitudes(layers, base, k, coefficients, index, local):
    """Mode amplitudes at the points for one load's coefficients (nk, nsolids, 4): (npts, nk, 5 fields), fields
    (U, W, s_zz^t, tau^t, s_xx^t) with U, W in metres per pascal."""
    mu, nu = _materials(layers, base)
    out = np.zeros((index.size, k.size, 5))
    for i in np.unique(index):
        pick = np.nonzero(index == i)[0]
        t = k[None, :] * local[pick, None]
        coef = [coefficients[None, :, i, m] for m in range(4)]
        if i < len(layers):
            s = k[None, :] * (layers[i].thickness - local[pick, None])
            cd = coef[2], coef[3]
        else:  # the half-space: no C, D
            s, cd = None, (None, None)
        fields = _mode_fields(nu[i], 1 / (2 * mu[i] * k[None, :]), t, s, coef[0], coef[1], *cd)
        for f in range(5):
            out[pick, :, f] = fields[f]
    return out


def _compression(sigma_t_zz, sigma_t_xx, tau_t, u_x, u_z, shape) -> Fields:
    return Fields(-sigma_t_zz.reshape(shape), -sigma_t_xx.reshape(shape), -tau_t.reshape(shape),
                  u_x.reshape(shape), u_z.reshape(shape))


# ---------------------------------------------------------------------------------------------------------------
# The box with side rollers: a Fourier series


def _uniform_mode(layers, base, index, local, mean_pressure):
    """The n = 0 term: the mean pressure P_0 carried in confined (1D) compression, u_x = 0: sigma^t_zz = -P_0,
    sigma^t_xx = -P_0 nu/(1 - nu), u_z = P_0 * integral below the point of dz / M, M = 2 mu (1 - nu)/(1 - 2 nu)
    (rigid base; on a half-space it is unbounded: NaN)."""
    mu, nu = _materials(layers, base)
    s_zz = -mean_pressure * np.ones(index.shape)
    s_xx = -mean_pressure * nu[index] / (1 - nu[index])
    if base.kind == "elastic":
        return s_zz, s_xx, np.full(index.shape, np.nan)
    compliance = (1 - 2 * nu) / (2 * mu * (1 - nu))  # 1/M, per layer
    thickness = np.array([l.thickness for l in layers])
    below = np.concatenate([np.cumsum((thickness * compliance)[::-1])[::-1][1:], [0.0]])  # layers under layer i
    u_z = mean_pressure * (below[index] + (thickness[index] - local) * compliance[index])
    return s_zz, s_xx, u_z


def series_terms(width: float, depth_min: float, cap: int = 60000) -> int:
    """Terms of the series so that the last mode has decayed by e^-DECAY at the shallowest point: k_N z >= DECAY."""
    if depth_min <= 0:
        return cap
    return int(min(cap, max(64, np.ceil(DECAY * width / (np.pi * depth_min)))))


def _box_load_coefficients(strips, width, k):
    """P_n (cosine series of the pressure) and Q_n (sine series of the shear) for n >= 1, and P_0 = mean pressure."""
    p_n = np.zeros_like(k)
    q_n = np.zeros_like(k)
    mean = 0.0
    for s in strips:
        p_n += 2 * s.pressure / width * (np.sin(k * s.end) - np.sin(k * s.start)) / k
        q_n += 2 * s.shear / width * (np.cos(k * s.start) - np.cos(k * s.end)) / k
        mean += s.pressure * (s.end - s.start) / width
    return p_n, q_n, mean


def _box_sum(layers, base, strips, width, z, x_cos, x_sin, x_zero, terms, side, chunk=2_000_000):
    """The series at depths z with x-weights x_cos(k) (what multiplies cos kx: cos kx itself, or its mean over a
    chord) and x_sin(k); x_zero is the weight of the n = 0 term. Returns the tension-positive sums."""
    z = np.asarray(z, dtype=float).ravel()
    n = np.arange(1, terms + 1)
    k = n * np.pi / width
    coefficients = mode_coefficients(layers, base, k)
    p_n, q_n, mean = _box_load_coefficients(strips, width, k)
    index, local = locate(layers, base, z, side)
    s_zz0, s_xx0, u_z0 = _uniform_mode(layers, base, index, local, mean)
    totals = np.zeros((z.size, 5))
    combined = coefficients[..., 0] * p_n[:, None, None] + coefficients[..., 1] * q_n[:, None, None]
    step = max(1, chunk // (terms * 5))
    for lo in range(0, z.size, step):
        sl = slice(lo, lo + step)
        modal = _amplitudes(layers, base, k, combined, index[sl], local[sl])  # (pts, k, field)
        c, s = x_cos(k, sl), x_sin(k, sl)
        totals[sl, 0] = np.sum(modal[:, :, 0] * s, axis=1)   # U sin
        totals[sl, 1] = np.sum(modal[:, :, 1] * c, axis=1)   # W cos
        totals[sl, 2] = np.sum(modal[:, :, 2] * c, axis=1)   # s_zz cos
        totals[sl, 3] = np.sum(modal[:, :, 3] * s, axis=1)   # tau sin
        totals[sl, 4] = np.sum(modal[:, :, 4] * c, axis=1)   # s_xx cos
    w0 = x_zero(np.arange(z.size))
    totals[:, 1] += u_z0 * w0
    totals[:, 2] += s_zz0 * w0
    totals[:, 4] += s_xx0 * w0
    return totals


def box_solution(layers: Sequence[Layer], base: Base, strips: Sequence[Strip], width: float, x, z,
                 terms: int | None = None, side: str = "below") -> Fields:
    """The fields at points (x, z) of a box 0 <= x <= width (m) with side rollers. terms: the series' length
    (default: enough for the shallowest point, `series_terms`; at z = 0 the stresses' series converge only in the
    mean, Gibbs: give points below the surface, or terms). Compression positive (module doc)."""
    check_stack(layers, base)
    if not (np.isfinite(width) and width > 0):
        raise ValueError(f"width: must be a finite number > 0 (m), got {width}")
    check_strips(strips, width)
    x, z = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(z, dtype=float))
    shape = x.shape
    xf = x.ravel()
    if np.any((xf < -1e-12) | (xf > width + 1e-12)) or not np.all(np.isfinite(xf)):
        raise ValueError(f"x: points must lie in the box [0, {width}]")
    if terms is None:
        terms = series_terms(width, float(z.min()) if z.size else 1.0)
    totals = _box_sum(layers, base, strips, width, z, lambda k, sl: np.cos(np.outer(xf[sl], k)),
                      lambda k, sl: np.sin(np.outer(xf[sl], k)), lambda idx: np.ones(idx.size), terms, side)
    return _compression(totals[:, 2], totals[:, 4], totals[:, 3], totals[:, 0], totals[:, 1], shape)


def box_circle_mean(layers: Sequence[Layer], base: Base, strips: Sequence[Strip], width: float,
                    centre_x: float, centre_z: float, radius: float, angles: int = 48,
                    terms: int | None = None) -> Fields:
    """The mean of the fields over a disc (centre at depth centre_z, radius m), as the DEM's measurement circle
    averages its stress. Exact along x (each chord's integral of cos kx and sin kx is closed-form); across z, the
    substitution z = centre_z + radius sin(phi) (chord half-length radius cos(phi), smooth in phi) and Gauss-Legendre
    with `angles` nodes between each pair of interface crossings, so that no node straddles a jump of sigma_xx."""
    check_stack(layers, base)
    check_strips(strips, width)
    if not (radius > 0 and centre_x - radius >= -1e-12 and centre_x + radius <= width + 1e-12
            and centre_z - radius >= -1e-12):
        raise ValueError(f"circle: centre ({centre_x}, {centre_z}), radius {radius} must lie inside the box, "
                         f"below the surface")
    tops = np.cumsum([0.0] + [l.thickness for l in layers])
    breaks = [-np.pi / 2, np.pi / 2]
    for zi in tops:
        if abs(zi - centre_z) < radius:
            breaks.append(np.arcsin((zi - centre_z) / radius))
    breaks = np.unique(breaks)
    nodes, weights = np.polynomial.legendre.leggauss(angles)
    phi, w = [], []
    for lo, hi in zip(breaks[:-1], breaks[1:]):
        phi.append((hi - lo) / 2 * nodes + (hi + lo) / 2)
        w.append((hi - lo) / 2 * weights)
    phi, w = np.concatenate(phi), np.concatenate(w)
    half = radius * np.cos(phi)
    z = centre_z + radius * np.sin(phi)
    # area element: dz = radius cos(phi) dphi; the chord's x-integral carries the rest
    dz = radius * np.cos(phi) * w
    area = np.pi * radius ** 2

    def chord_cos(k, sl):  # integral over the chord of cos kx, times dz / area
        a, b = centre_x - half[sl, None], centre_x + half[sl, None]
        return (np.sin(k * b) - np.sin(k * a)) / k * (dz[sl, None] / area)

    def chord_sin(k, sl):
        a, b = centre_x - half[sl, None], centre_x + half[sl, None]
        return (np.cos(k * a) - np.cos(k * b)) / k * (dz[sl, None] / area)

    if terms is None:
        terms = series_terms(width, max(centre_z - radius, 1e-3))
    # the side of a node on an interface does not matter: a node never sits on one (Gauss nodes are interior)
    totals = _box_sum(layers, base, strips, width, z, chord_cos, chord_sin, lambda idx: 2 * half[idx] * dz[idx] / area,
                      terms, "below")
    sums = totals.sum(axis=0)
    return _compression(sums[2], sums[4], sums[3], sums[0], sums[1], ())


# ---------------------------------------------------------------------------------------------------------------
# Layers of infinite extent: a Fourier integral


def _k_nodes(depth_min, span, scale, points_per_panel=12):
    """Gauss-Legendre nodes and weights on [0, DECAY / depth_min]: panels growing geometrically from
    k = 0.01/scale (the stack's small-k structure) to dk = min(pi/span, 1/depth_min) (half an oscillation of
    sin k(x - a) for the farthest strip edge; the kernel's decay length), then uniform."""
    k_max = DECAY / depth_min
    dk = min(np.pi / span, 1.0 / depth_min)
    edges = [0.0]
    k = min(0.01 / scale, dk)
    while k < dk and k < k_max:
        edges.append(k)
        k *= 2
    edges.extend(np.arange(edges[-1] + dk, k_max + dk, dk))
    edges = np.asarray(edges)
    g, gw = np.polynomial.legendre.leggauss(points_per_panel)
    lo, hi = edges[:-1, None], edges[1:, None]
    nodes = ((hi - lo) / 2 * g + (hi + lo) / 2).ravel()
    weights = ((hi - lo) / 2 * gw).ravel()
    return nodes, weights


def infinite_solution(layers: Sequence[Layer], base: Base, strips: Sequence[Strip], x, z,
                      side: str = "below", points_per_panel: int = 12) -> Fields:
    """The fields at points (x, z), z > 0, for layers of infinite extent. The Fourier integral
      f(x, z) = (1/pi) int_0^inf sum_j [p_j F^P(k, z) Cs_j - q_j F^Q(k, z) Sn_j] dk    (f = sigma_zz, sigma_xx, u_z)
      g(x, z) = (1/pi) int_0^inf sum_j [p_j G^P(k, z) Sn_j + q_j G^Q(k, z) Cs_j] dk    (g = tau_xz, u_x)
    with Cs_j = (sin k(x - a_j) - sin k(x - b_j))/k and Sn_j = (cos k(x - b_j) - cos k(x - a_j))/k (a strip's
    integral of cos k(x - xi) and sin k(x - xi) over xi), by Gauss-Legendre panels to k z = DECAY. On an elastic
    half-space the displacements of a plane problem are unbounded (the log of Flamant's solution): NaN."""
    check_stack(layers, base)
    check_strips(strips)
    x, z = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(z, dtype=float))
    shape = x.shape
    xf, zf = x.ravel(), z.ravel()
    if np.any(zf <= 0):
        raise ValueError("z: the infinite variant needs points below the surface (z > 0): its integral converges "
                         "only there")
    edges = np.array([[s.start, s.end] for s in strips])
    span = max(np.max(np.abs(xf[:, None] - edges.ravel()[None, :])), 1e-3)
    scale = sum(l.thickness for l in layers) if layers else span
    k, wk = _k_nodes(float(zf.min()), span, max(scale, span), points_per_panel)
    coefficients = mode_coefficients(layers, base, k)
    index, local = locate(layers, base, zf, side)
    totals = np.zeros((zf.size, 5))
    step = max(1, 4_000_000 // (k.size * 10))
    for lo in range(0, zf.size, step):
        sl = slice(lo, lo + step)
        amp = np.stack([_amplitudes(layers, base, k, coefficients[..., load], index[sl], local[sl])
                        for load in (0, 1)], axis=-1)  # (pts, k, field, load)
        cs = np.zeros((xf[sl].size, k.size, 2))  # (pts, k, load): sum_j p_j Cs_j, sum_j q_j Cs_j
        sn = np.zeros_like(cs)
        for s in strips:
            c = (np.sin(np.outer(xf[sl] - s.start, k)) - np.sin(np.outer(xf[sl] - s.end, k))) / k
            d = (np.cos(np.outer(xf[sl] - s.end, k)) - np.cos(np.outer(xf[sl] - s.start, k))) / k
            cs[..., 0] += s.pressure * c
            cs[..., 1] += s.shear * c
            sn[..., 0] += s.pressure * d
            sn[..., 1] += s.shear * d
        even = amp[..., 0] * cs[..., 0:1] - amp[..., 1] * sn[..., 1:2]  # fields that go with cos kx
        odd = amp[..., 0] * sn[..., 0:1] + amp[..., 1] * cs[..., 1:2]   # fields that go with sin kx
        totals[sl, 0] = np.einsum("pk,k->p", odd[:, :, 0], wk)
        totals[sl, 1] = np.einsum("pk,k->p", even[:, :, 1], wk)
        totals[sl, 2] = np.einsum("pk,k->p", even[:, :, 2], wk)
        totals[sl, 3] = np.einsum("pk,k->p", odd[:, :, 3], wk)
        totals[sl, 4] = np.einsum("pk,k->p", even[:, :, 4], wk)
    totals /= np.pi
    if base.kind == "elastic":
        totals[:, 0:2] = np.nan
    return _compression(totals[:, 2], totals[:, 4], totals[:, 3], totals[:, 0], totals[:, 1], shape)


# ---------------------------------------------------------------------------------------------------------------
# The closed forms on a homogeneous half-plane (the tests' reference)


def flamant_strips(strips: Sequence[Strip], x, z) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """sigma_zz, sigma_xx, tau_xz (Pa, compression positive, z > 0) under uniform strips on a homogeneous elastic
    half-plane: Flamant's line loads integrated over each strip (Poulos & Davis 1974, 2.3 and 2.4; Johnson 1985,
    eqs. 2.15 and 2.19). With theta_1 = atan((x - a)/z), theta_2 = atan((x - b)/z), a vertical pressure p gives
      sigma_zz = (p/pi) [theta_1 - theta_2 + sin theta_1 cos theta_1 - sin theta_2 cos theta_2]
      sigma_xx = (p/pi) [theta_1 - theta_2 - sin theta_1 cos theta_1 + sin theta_2 cos theta_2]
      tau_xz   = (p/pi) [sin^2 theta_1 - sin^2 theta_2]
    and a shear q (along +x)
      sigma_zz = (q/pi) [sin^2 theta_1 - sin^2 theta_2]
      sigma_xx = (q/pi) [2 ln(cos theta_2 / cos theta_1) + cos^2 theta_1 - cos^2 theta_2]
      tau_xz   = (q/pi) [theta_1 - theta_2 - sin theta_1 cos theta_1 + sin theta_2 cos theta_2].
    Independent of the moduli (a plane problem with given tractions)."""
    x, z = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(z, dtype=float))
    s_zz = np.zeros(x.shape)
    s_xx = np.zeros(x.shape)
    tau = np.zeros(x.shape)
    for s in strips:
        t1, t2 = np.arctan((x - s.start) / z), np.arctan((x - s.end) / z)
        arc, sc = t1 - t2, np.sin(t1) * np.cos(t1) - np.sin(t2) * np.cos(t2)
        sin2 = np.sin(t1) ** 2 - np.sin(t2) ** 2
        s_zz += s.pressure / np.pi * (arc + sc) + s.shear / np.pi * sin2
        s_xx += s.pressure / np.pi * (arc - sc) + s.shear / np.pi * (
            2 * np.log(np.cos(t2) / np.cos(t1)) + np.cos(t1) ** 2 - np.cos(t2) ** 2)
        tau += s.pressure / np.pi * sin2 + s.shear / np.pi * (arc - sc)
    return s_zz, s_xx, tau
