"""A finite-element model of the layered box (scikit-fem): the independent check of `layered.box_solution`.

Plane strain, quadratic triangles (P2, 6 nodes), on the box 0 <= x <= W, 0 <= y <= H (y up, y = H - z): the layers
are subdomains (each element takes its layer's lambda, mu by its centroid), the interfaces and the strips' edges
are mesh lines, the side walls are rollers (u_x = 0), the floor is fixed (u = 0, the rigid bonded base), the top
edge carries the strips' tractions (0, -p) + (q, 0), integrated exactly on facets aligned with the strips' edges.

The mesh is a tensor grid cut into two triangles per cell: in x, cells of `size` over the loaded zone (the strips
and `margin` either side), growing by 15 % a cell to at most `coarse` towards the walls; in y, cells of `size` in
each layer (its thickness divided evenly). `refine` halves every cell that many times.

Stress recovery: the element stresses of P2 are linear in each element and jump between elements. They are
evaluated at each element's six nodes and averaged over the elements of one layer that share a node (nodal
averaging, layer by layer, so that sigma_xx keeps its jump across an interface), then interpolated with the P2
shape functions at the sample points. Stresses compression positive, in the layered module's frame (z down, tau_xz
as there), so that `Fields` from both compare term by term.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy.sparse.linalg import spsolve
from skfem import (Basis, ElementTriP2, ElementVector, FacetBasis, LinearForm, MeshTri, asm, condense)
from skfem.models.elasticity import linear_elasticity

from .layered import Fields, Layer, Strip, check_stack, check_strips, Base


def _graded_axis(width: float, fine_lo: float, fine_hi: float, size: float, coarse: float, marks) -> np.ndarray:
    """Node positions on [0, width]: uniform `size` over [fine_lo, fine_hi], growing by 1.15 a cell to `coarse`
    outwards, with every mark (strip edges) a node."""
    fine = [fine_lo]
    stops = sorted({fine_lo, fine_hi, *[m for m in marks if fine_lo < m < fine_hi]})
    for a, b in zip(stops[:-1], stops[1:]):
        n = max(1, int(np.ceil((b - a) / size - 1e-9)))
        fine.extend(np.linspace(a, b, n + 1)[1:])

    def grow(start, end):
        nodes, h, x = [], size, start
        direction = np.sign(end - start)
        while abs(end - x) > 1e-12:
            h = min(h * 1.15, coarse)
            if abs(end - x) < 1.5 * h:
                nodes.append(end)
                break
            x += direction * h
            nodes.append(x)
        return nodes

    left = grow(fine_lo, 0.0)[::-1]
    right = grow(fine_hi, width)
    return np.array(left + fine + right)


@dataclass
class FemSolution:
    """A solved box: the mesh, the displacement, the recovered stresses per layer (tension positive, P2 nodal
    values, shape (layers, 3 components xx, yy, xy, ndofs)), and the box's geometry."""
    mesh: MeshTri
    displacement: np.ndarray
    vector_basis: Basis
    scalar_basis: Basis
    stresses: np.ndarray
    layers: tuple
    width: float
    height: float

    def dofs(self) -> int:
        return int(self.displacement.size)

    def sample(self, x, z, side: str = "below") -> Fields:
        """The fields at points (x, depth z below the surface); a point on an interface is taken from the layer
        below (side 'below') or above ('above')."""
        if side not in ("below", "above"):
            raise ValueError(f"side: must be 'below' or 'above', got {side!r}")
        x, z = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(z, dtype=float))
        shape = x.shape
        xf, zf = x.ravel(), z.ravel()
        if np.any((xf < -1e-12) | (xf > self.width + 1e-12) | (zf < -1e-12) | (zf > self.height + 1e-12)):
            raise ValueError(f"x, z: points must lie in the box [0, {self.width}] x [0, {self.height}]")
        tops = np.cumsum([0.0] + [l.thickness for l in self.layers])
        if side == "below":
            index = np.searchsorted(tops, zf + 1e-12, side="right") - 1
        else:
            index = np.searchsorted(tops, zf - 1e-12, side="left") - 1
        index = np.clip(index, 0, len(self.layers) - 1)
        y = np.clip(self.height - zf, 0.0, self.height)
        points = np.vstack([np.clip(xf, 0.0, self.width), y])
        probe = self.scalar_basis.probes(points)
        s = np.zeros((3, xf.size))
        for i in np.unique(index):
            pick = index == i
            for c in range(3):
                s[c, pick] = (probe @ self.stresses[i, c])[pick]
        disp = self.vector_basis.probes(points) @ self.displacement  # all u_x, then all u_y
        u_x, u_y = disp[:xf.size], disp[xf.size:]
        # tension positive (x, y up) -> compression positive (x, z down): sigma_zz = -s_yy, tau_xz = -(-s_xy)
        return Fields((-s[1]).reshape(shape), (-s[0]).reshape(shape), s[2].reshape(shape), u_x.reshape(shape),
                      (-u_y).reshape(shape))


def box_fem(layers: Sequence[Layer], strips: Sequence[Strip], width: float, size: float = 0.02,
            coarse: float = 0.08, margin: float = 0.3, refine: int = 0) -> FemSolution:
    """Solve the box (rigid floor, side rollers) by P2 finite elements; `size` (m) the cells over the loaded zone
    and through the layers, `coarse` the largest towards the walls, `refine` uniform halvings."""
    check_stack(layers, Base("rigid"))
    check_strips(strips, width)
    if not (size > 0 and coarse >= size):
        raise ValueError(f"size, coarse: need 0 < size <= coarse, got {size}, {coarse}")
    height = float(sum(l.thickness for l in layers))
    edges = sorted({e for s in strips for e in (s.start, s.end)})
    lo, hi = max(0.0, edges[0] - margin), min(width, edges[-1] + margin)
    xs = _graded_axis(width, lo, hi, size, coarse, edges)
    interfaces = height - np.cumsum([0.0] + [l.thickness for l in layers])  # y of the surface, ..., the floor
    ys = [0.0]
    for top, bottom in zip(interfaces[:-1][::-1], interfaces[1:][::-1]):
        n = max(2, int(np.ceil((top - bottom) / size - 1e-9)))
        ys.extend(np.linspace(bottom, top, n + 1)[1:])
    mesh = MeshTri.init_tensor(xs, np.array(ys))
    for _ in range(refine):
        mesh = mesh.refined()
    # each element's layer from its centroid's depth
    centroid_depth = height - mesh.p[1, mesh.t].mean(axis=0)
    tops = np.cumsum([0.0] + [l.thickness for l in layers])
    element_layer = np.clip(np.searchsorted(tops, centroid_depth, side="right") - 1, 0, len(layers) - 1)

    element = ElementVector(ElementTriP2())
    basis = Basis(mesh, element)
    stiffness = None
    lame = []
    for i, layer in enumerate(layers):
        lam = layer.modulus * layer.poisson / ((1 + layer.poisson) * (1 - 2 * layer.poisson))
        mu = layer.modulus / (2 * (1 + layer.poisson))
        lame.append((lam, mu))
        sub = Basis(mesh, element, elements=np.nonzero(element_layer == i)[0])
        part = asm(linear_elasticity(lam, mu), sub)
        stiffness = part if stiffness is None else stiffness + part

    top_facets = mesh.facets_satisfying(lambda p: np.isclose(p[1], height))
    facet_basis = FacetBasis(mesh, element, facets=top_facets)

    @LinearForm
    def traction(v, w):
        x = w.x[0]
        p = np.zeros_like(x)
        q = np.zeros_like(x)
        for s in strips:
            inside = (x > s.start) & (x < s.end)
            p = p + s.pressure * inside
            q = q + s.shear * inside
        return q * v[0] - p * v[1]

    load = asm(traction, facet_basis)
    walls = basis.get_dofs(lambda p: np.isclose(p[0], 0.0) | np.isclose(p[0], width))
    floor = basis.get_dofs(lambda p: np.isclose(p[1], 0.0))
    fixed = np.unique(np.concatenate([walls.all("u^1"), floor.all()]))
    displacement = np.zeros(basis.N)
    free = np.setdiff1d(np.arange(basis.N), fixed)
    a, b, _, _ = condense(stiffness, load, D=fixed)
    displacement[free] = spsolve(a.tocsc(), b)

    # stresses at each element's six P2 nodes, then nodal averaging within each layer
    scalar = Basis(mesh, ElementTriP2())
    local = ElementTriP2().doflocs.T  # (2, 6) reference coordinates, in the element's dof order
    at_nodes = Basis(mesh, element, quadrature=(local, np.ones(local.shape[1])))
    grad = at_nodes.interpolate(displacement).grad  # (2, 2, nel, 6)
    lam_e = np.array([lame[i][0] for i in element_layer])[:, None]
    mu_e = np.array([lame[i][1] for i in element_layer])[:, None]
    exx, eyy, exy = grad[0, 0], grad[1, 1], 0.5 * (grad[0, 1] + grad[1, 0])
    element_stress = np.stack([lam_e * (exx + eyy) + 2 * mu_e * exx, lam_e * (exx + eyy) + 2 * mu_e * eyy,
                               2 * mu_e * exy])  # (3, nel, 6)
    dofs = scalar.element_dofs  # (6, nel)
    stresses = np.zeros((len(layers), 3, scalar.N))
    for i in range(len(layers)):
        elems = np.nonzero(element_layer == i)[0]
        idx = dofs[:, elems].T.ravel()
        count = np.bincount(idx, minlength=scalar.N)
        for c in range(3):
            total = np.bincount(idx, weights=element_stress[c][elems].ravel(), minlength=scalar.N)
            stresses[i, c] = np.divide(total, count, out=np.zeros(scalar.N), where=count > 0)
    return FemSolution(mesh, displacement, basis, scalar, stresses, tuple(layers), float(width), height)
