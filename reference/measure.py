"""Measurement circles (docs/model-decisions.md "Measurement circles"; seed 3.6, PFC's measure logic).

For each circle (centre c, radius r), at the sample's time t, from the positions at t and the forces of the step
(the contact store after stage 2, and the bonds that acted at it):
  porosity     n = 1 - (sum over discs of |disc cap circle|) / (pi r^2), the lens areas exact (overlaps between discs
               not subtracted);
  coordination C = (contacts of the discs inside) / (discs inside), a disc inside when |x_p - c| <= r: each contact
               of the step (a pair for both discs, a wall contact for its disc) and each acting contact bond (both
               discs; parallel bonds add nothing); None when no disc is inside;
  sliding      the fraction of the step's contacts with x_c inside (bonds excluded) that slid; None without any;
  stress       s_ab = -(1 - n) / (sum over discs inside of V_p) * sum over discs p inside, over p's contacts and
               acting bonds, (x_c - x_p)_a F_b, F the (applied) force on p at x_c, V_p = pi R_p^2 T (T the scene's
               thickness); bond and rolling moments add nothing. Compression positive. Zeros when no disc is inside.
Removed discs are never counted; fixed and prescribed discs are.

The sums are exact (math.fsum): their order is not specified, and a correctly rounded sum is the reference value any
order approaches.
"""
from __future__ import annotations

import math

import numpy as np

from .periodic import separation_rows


def lens_area(distance: np.ndarray, disc_radius: np.ndarray, r: float) -> np.ndarray:
    """Area of the intersection of discs (radius R, centre at `distance` D from the circle's centre) with a circle
    of radius r: 0 if D >= R + r; pi min(R, r)^2 if D <= |r - R|; else
    R^2 acos((D^2 + R^2 - r^2)/(2 D R)) + r^2 acos((D^2 + r^2 - R^2)/(2 D r))
    - 1/2 sqrt((-D + R + r)(D + R - r)(D - R + r)(D + R + r)), the acos arguments clamped to [-1, 1]."""
    d = np.asarray(distance, dtype=np.float64)
    big = np.asarray(disc_radius, dtype=np.float64)
    apart = d >= big + r
    within = d <= np.abs(r - big)
    smaller = np.minimum(big, r)
    partial = ~apart & ~within
    area = np.where(within, np.pi * smaller * smaller, 0.0)
    if partial.any():
        dd, rr = d[partial], big[partial]
        first = np.clip((dd * dd + rr * rr - r * r) / (2.0 * dd * rr), -1.0, 1.0)
        second = np.clip((dd * dd + r * r - rr * rr) / (2.0 * dd * r), -1.0, 1.0)
        product = (-dd + rr + r) * (dd + rr - r) * (dd - rr + r) * (dd + rr + r)
        area[partial] = (rr * rr * np.arccos(first) + r * r * np.arccos(second)
                         - 0.5 * np.sqrt(np.maximum(product, 0.0)))
    return area


def measure_circles(scene, position: np.ndarray, contacts, forces, bonds=None) -> tuple[dict, ...]:
    """The measurements of every circle of `scene` (in list order) at t.

    scene: the step's effective scene (current radii, `removed` set when discs left the run); position (N, 2) at t;
    contacts, forces: stage 2's `Contacts` and `ContactForces`; bonds: stage 2's `BondForces` or None."""
    count = scene.particle_count
    radius = scene.radius
    present = ~scene.removed if scene.removed is not None else np.ones(count, dtype=bool)
    p = contacts.pair_count
    f = forces.force  # force on body j
    # every (disc, x_c, force on that disc) term of the step: pairs (i: -f, j: +f), wall contacts (i: -f), then
    # the acting bonds (both kinds: i -f_b, j +f_b)
    term_disc = [contacts.i[:p], contacts.j[:p], contacts.i[p:]]
    term_point = [contacts.point[:p], contacts.point[:p], contacts.point[p:]]
    term_force = [-f[:p], f[:p], -f[p:]]
    # coordination: each contact for its disc(s), each acting contact bond for both discs
    coordination_discs = [contacts.i[:p], contacts.j[:p], contacts.i[p:]]
    if bonds is not None:
        acting = bonds.acting
        b_i, b_j = bonds.i[acting], bonds.j[acting]
        b_point, b_force = bonds.point[acting], bonds.force[acting]
        term_disc += [b_i, b_j]
        term_point += [b_point, b_point]
        term_force += [-b_force, b_force]
        contact_bond = ~bonds.parallel[acting]
        coordination_discs += [b_i[contact_bond], b_j[contact_bond]]
    term_disc = np.concatenate(term_disc)
    term_point = np.concatenate(term_point).reshape(-1, 2)
    term_force = np.concatenate(term_force).reshape(-1, 2)
    contact_number = np.bincount(np.concatenate(coordination_discs), minlength=count)[:count]
    # x_c - x_p is a pair's separation: its minimum image in a periodic direction (docs "Periodic boundaries"); the
    # inside tests below use the plain (wrapped) positions and contact points: the circles are not periodic
    arm = separation_rows(scene.periodic, term_point - position[term_disc])

    out = []
    for name, centre, r in zip(scene.measure_names, scene.measure_centre, scene.measure_radius):
        r = float(r)
        dx = position[:, 0] - centre[0]
        dy = position[:, 1] - centre[1]
        distance = np.sqrt(dx * dx + dy * dy)
        areas = lens_area(distance[present], radius[present], r)
        porosity = 1.0 - math.fsum(areas) / (math.pi * r * r)
        inside = present & (distance <= r)
        inside_count = int(np.count_nonzero(inside))
        coordination = (float(np.sum(contact_number[inside])) / inside_count) if inside_count else None
        # sliding fraction of the contacts with x_c inside
        cx = contacts.point[:, 0] - centre[0]
        cy = contacts.point[:, 1] - centre[1]
        point_inside = np.sqrt(cx * cx + cy * cy) <= r
        seen = int(np.count_nonzero(point_inside))
        sliding = (int(np.count_nonzero(forces.sliding & point_inside)) / seen) if seen else None
        if inside_count:
            chosen = inside[term_disc]
            a, force = arm[chosen], term_force[chosen]
            volume = math.fsum(np.pi * radius[inside] ** 2 * scene.thickness)
            factor = -(1.0 - porosity) / volume
            stress = [factor * math.fsum(a[:, 0] * force[:, 0]), factor * math.fsum(a[:, 0] * force[:, 1]),
                      factor * math.fsum(a[:, 1] * force[:, 0]), factor * math.fsum(a[:, 1] * force[:, 1])]
        else:
            stress = [0.0, 0.0, 0.0, 0.0]
        out.append({"name": name, "porosity": porosity, "coordination": coordination, "slidingFraction": sliding,
                    "stress": stress})
    return tuple(out)


def inertial_number(scene) -> float | None:
    """The inertial number I = gamma_dot d sqrt(rho / p) of a strain-controlled test at t = 0 (docs/model-decisions.md
    "Mass scaling and stiffness softening"), or None where it is not defined: p the mean servo target stress (no servo
    wall: None); gamma_dot = |v . n| / H of the platen (a moving wall without servo, not spinning) with the largest
    normal speed, n its unit normal, H the free discs' extent along n (no platen: None); d the free discs' mean
    diameter, rho their mean density as the engine computes with it (mass scaling included)."""
    if scene.wall_servo is None or not scene.wall_servo.any():
        return None
    free = ~scene.driven
    if not free.any():
        return None
    radius = (scene.growth.final if scene.growth is not None else scene.radius)[free]
    position = scene.position0[free]
    rate = 0.0
    for k in range(scene.wall_count):
        if scene.wall_servo[k] or scene.wall_spin[k] != 0:
            continue
        edge = scene.wall_to0[k] - scene.wall_from0[k]
        normal = np.array([-edge[1], edge[0]]) / math.hypot(edge[0], edge[1])
        speed = abs(float(scene.wall_velocity[k] @ normal))
        if speed == 0:
            continue
        along = position @ normal
        extent = float(np.max(along + radius) - np.min(along - radius))
        if extent > 0:
            rate = max(rate, speed / extent)
    if rate == 0:
        return None
    pressure = float(np.mean(scene.wall_servo_stress[scene.wall_servo]))
    density = float(np.mean(scene.materials.density[scene.disc_material[free]]))
    return rate * float(np.mean(2 * radius)) * math.sqrt(density / pressure)
