"""Clumps (docs/model-decisions.md "Clumps"; PFC's clump logic): rigid bodies made of member discs that may overlap.

- The body: mass, centre of mass and moment of inertia of the members' union, exact up to round-off, by Green's
  theorem over the arcs of the member circles no other member covers (`union_properties`, `clump_body`).
- Placement: explicit clumps (`explicit_clump`) and clumps generated from a template with mulberry32, the scale
  and angle drawn first, then the centre as a random group's (`random_clumps`).
- The step: the members' disc state is a function of the body's (`member_state`); their contact forces and moments
  are summed to the body in member order (`body_pass`, stages 3-4 with the body's local damping and central
  differences), the body moves (`move_clumps`, stage 6). Members of one clump are never a contact pair
  (`distinct_bodies`). The ledger, ratio and dt_crit terms of the bodies: `clump_energies`, `clump_out_of_balance`,
  `clump_critical_steps`.

Every function returns its input, or None, in a scene without clumps (`Scene.clumps` None).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .laws import local_damping
from .rng import mulberry32_next
from .state import Clumps, ClumpState, Scene, State

TWO_PI = 6.283185307179586  # the angle factor of a generated clump's draw (docs "Placement")
MAX_MEMBERS = 100


class ClumpError(ValueError):
    """A clump the loader refuses: (path, message), turned into a SceneError by scene.py."""

    def __init__(self, path: str, message: str):
        super().__init__(f"{path}: {message}")
        self.path = path
        self.message = message


# ---------------------------------------------------------------- the body (docs "The body's mass, centre of mass and
# moment of inertia (exact, from the members' union)")

def check_members(members: list[tuple[float, float, float]], path: str) -> None:
    """No member may lie within another of its clump: `d + r_k <= r_j` (k != j, d the centre distance) is refused,
    naming the member k (`path[k]`)."""
    for k, (ak, bk, rk) in enumerate(members):
        for j, (aj, bj, rj) in enumerate(members):
            if j == k:
                continue
            dx, dy = aj - ak, bj - bk
            d = math.sqrt(dx * dx + dy * dy)
            if d + rk <= rj:
                raise ClumpError(f"{path}[{k}]", f"lies within member {j} of its clump (a member inside another adds "
                                                 "nothing to the body)")


def covered_intervals(k: int, members: list[tuple[float, float, float]]) -> list[tuple[float, float]]:
    """The intervals [alpha - beta, alpha + beta] of member k's circle angle that another member covers:
    alpha = atan2(dy, dx), beta = acos(clamp((d^2 + r_k^2 - r_j^2) / (2 d r_k), -1, 1)); none for d >= r_k + r_j
    (touching members share a point of no measure). Containment is refused at load, so d > |r_k - r_j| here."""
    ak, bk, rk = members[k]
    out = []
    for j, (aj, bj, rj) in enumerate(members):
        if j == k:
            continue
        dx, dy = aj - ak, bj - bk
        d = math.sqrt(dx * dx + dy * dy)
        if d >= rk + rj:
            continue
        alpha = math.atan2(dy, dx)
        beta = math.acos(min(max((d * d + rk * rk - rj * rj) / (2.0 * d * rk), -1.0), 1.0))
        out.append((alpha - beta, alpha + beta))
    return out


def free_arcs(intervals: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """The complement on the circle of the union of the covered intervals, as arcs [phi_1, phi_2] in [0, 2 pi],
    counter-clockwise: each interval's start shifted into [0, 2 pi), one that passes 2 pi split in two, sorted by
    start, overlapping ones merged, the gaps taken (the whole circle when nothing covers it)."""
    pieces = []
    for low, high in intervals:
        start = math.fmod(low, TWO_PI)
        if start < 0.0:
            start += TWO_PI
        if start >= TWO_PI:  # (-tiny + 2 pi rounds to 2 pi)
            start = 0.0
        end = start + (high - low)
        if end > TWO_PI:
            pieces.append((start, TWO_PI))
            pieces.append((0.0, end - TWO_PI))
        else:
            pieces.append((start, end))
    pieces.sort()
    arcs = []
    cursor = 0.0
    for start, end in pieces:
        if start > cursor:
            arcs.append((cursor, start))
        cursor = max(cursor, end)
    if cursor < TWO_PI:
        arcs.append((cursor, TWO_PI))
    return arcs


def arc_integrals(a: float, b: float, r: float, phi_1: float, phi_2: float) -> tuple[float, float, float, float]:
    """(area, S_x, S_y, J) of one free arc of the circle of centre (a, b), radius r, from phi_1 to phi_2 (Green's
    theorem: A = 1/2 ∮ (x dy - y dx), S_x = ∮ x^2/2 dy, S_y = -∮ y^2/2 dx, J = ∮ (x^3/3 dy - y^3/3 dx)), with
    D = phi_2 - phi_1 and [f] = f(phi_2) - f(phi_1), each expression left to right as docs "Clumps" writes it."""
    s1, s2 = math.sin(phi_1), math.sin(phi_2)
    c1, c2 = math.cos(phi_1), math.cos(phi_2)
    big_d = phi_2 - phi_1
    d_sin = s2 - s1
    d_cos = c2 - c1
    d_sin2 = math.sin(2.0 * phi_2) - math.sin(2.0 * phi_1)
    d_sin4 = math.sin(4.0 * phi_2) - math.sin(4.0 * phi_1)
    d_sin_cube = (s2 - s2 * s2 * s2 / 3.0) - (s1 - s1 * s1 * s1 / 3.0)  # [sin - sin^3/3]
    d_cos_cube = (c2 * c2 * c2 / 3.0 - c2) - (c1 * c1 * c1 / 3.0 - c1)  # [cos^3/3 - cos]
    area = 0.5 * (r * r * big_d + a * r * d_sin - b * r * d_cos)
    sx = 0.5 * (a * a * r * d_sin + a * r * r * (big_d + d_sin2 / 2.0) + r * r * r * d_sin_cube)
    sy = 0.5 * (-b * b * r * d_cos + b * r * r * (big_d - d_sin2 / 2.0) + r * r * r * d_cos_cube)
    j = (a * a * a * r * d_sin + 3.0 * a * a * r * r * (big_d / 2.0 + d_sin2 / 4.0) + 3.0 * a * r * r * r * d_sin_cube
         - b * b * b * r * d_cos + 3.0 * b * b * r * r * (big_d / 2.0 - d_sin2 / 4.0) + 3.0 * b * r * r * r * d_cos_cube
         + r * r * r * r * (3.0 * big_d / 4.0 + d_sin4 / 16.0)) / 3.0
    return area, sx, sy, j


def union_properties(members: list[tuple[float, float, float]]) -> dict:
    """The members' union U, members (a_k, b_k, r_k) in body coordinates: A = area(U), the centre of mass
    c = S / A, the offsets o_k = p_k - c, J = ∫∫_U |x - c|^2 dA (area and S summed with the centres p_k, then J with
    the centres o_k over the same arcs, so J is about c with no cancellation) and the reaches
    rho_k = |o_k| + r_k. Members and arcs summed in order."""
    arcs = [free_arcs(covered_intervals(k, members)) for k in range(len(members))]
    area = sx = sy = 0.0
    for (a, b, r), arcs_k in zip(members, arcs):
        for phi_1, phi_2 in arcs_k:
            da, dsx, dsy, _ = arc_integrals(a, b, r, phi_1, phi_2)
            area += da
            sx += dsx
            sy += dsy
    cx, cy = sx / area, sy / area
    offsets = [(a - cx, b - cy) for a, b, _ in members]
    polar = 0.0
    for (ox, oy), (_, _, r), arcs_k in zip(offsets, members, arcs):
        for phi_1, phi_2 in arcs_k:
            polar += arc_integrals(ox, oy, r, phi_1, phi_2)[3]
    reach = [math.sqrt(ox * ox + oy * oy) + r for (ox, oy), (_, _, r) in zip(offsets, members)]
    return {"area": area, "centre": (cx, cy), "polar": polar, "offsets": offsets, "reach": reach}


def clump_body(members: list[tuple[float, float, float]], density: float, thickness: float) -> dict:
    """`union_properties` plus m = rho T A and I = rho T J (kg, kg m^2; the `disc` mass model)."""
    body = union_properties(members)
    body["mass"] = density * thickness * body["area"]
    body["inertia"] = density * thickness * body["polar"]
    return body


# ---------------------------------------------------------------- members from the body (docs "Members: rigid motion
# from the body")

def member_rows(position, angle: float, velocity, spin: float, offsets) -> tuple[list, list]:
    """One body's members: per member (x_k, y_k) = X + r_k and (vx_k, vy_k) = (V_x - w ry_k, V_y + w rx_k), with the
    arm rx_k = cos(theta) o_kx - sin(theta) o_ky, ry_k = sin(theta) o_kx + cos(theta) o_ky."""
    co, si = float(np.cos(angle)), float(np.sin(angle))  # as `arms` (numpy's cos and sin)
    places, velocities = [], []
    for ox, oy in offsets:
        rx = co * ox - si * oy
        ry = si * ox + co * oy
        places.append((position[0] + rx, position[1] + ry))
        velocities.append((velocity[0] - spin * ry, velocity[1] + spin * rx))
    return places, velocities


def arms(clumps: Clumps, angle: np.ndarray) -> np.ndarray:
    """(N, 2) each member's arm at the bodies' angles (B,): rx_k = co o_kx - si o_ky, ry_k = si o_kx + co o_ky
    (rows of 0 for the discs that are no member)."""
    member = clumps.member
    body = np.where(member, clumps.body, 0)
    co, si = np.cos(angle)[body], np.sin(angle)[body]
    ox, oy = clumps.offset[:, 0], clumps.offset[:, 1]
    arm = np.stack([co * ox - si * oy, si * ox + co * oy], axis=1)
    return np.where(member[:, None], arm, 0.0)


def member_velocities(clumps: Clumps, arm: np.ndarray, velocity: np.ndarray, spin: np.ndarray,
                      disc_velocity: np.ndarray, disc_spin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The discs' velocities and spins with the members' rows from their bodies': vx_k = V_x - w ry_k,
    vy_k = V_y + w rx_k, spin_k = w (arm given)."""
    member = clumps.member
    body = np.where(member, clumps.body, 0)
    w = spin[body]
    rigid = np.stack([velocity[body, 0] - w * arm[:, 1], velocity[body, 1] + w * arm[:, 0]], axis=1)
    return np.where(member[:, None], rigid, disc_velocity), np.where(member, w, disc_spin)


def member_state(clumps: Clumps, bodies: ClumpState, position: np.ndarray, angle: np.ndarray,
                 velocity: np.ndarray, spin: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The discs' state with the members' rows set from the bodies' (set at load and after every move):
    x_k = X + r_k, angle_k = theta, and the velocities of `member_velocities` with the arm at this angle."""
    member = clumps.member
    body = np.where(member, clumps.body, 0)
    arm = arms(clumps, bodies.angle)
    place = bodies.position[body] + arm
    velocity, spin = member_velocities(clumps, arm, bodies.velocity, bodies.spin, velocity, spin)
    return (np.where(member[:, None], place, position), np.where(member, bodies.angle[body], angle), velocity, spin)


def initial_clump_state(scene: Scene) -> ClumpState | None:
    clumps = scene.clumps
    if clumps is None:
        return None
    return ClumpState(position=clumps.position0.copy(), angle=clumps.angle0.copy(), velocity=clumps.velocity0.copy(),
                      spin=clumps.spin0.copy())


def distinct_bodies(scene: Scene, i: np.ndarray, j: np.ndarray) -> np.ndarray | None:
    """Which disc pairs (i, j) are not two members of one clump (those are never a contact, not even candidates);
    None without clumps."""
    if scene.clumps is None:
        return None
    body = scene.clumps.body
    return (body[i] < 0) | (body[i] != body[j])


# ---------------------------------------------------------------- one step (docs "One step with clumps")

@dataclass(frozen=True)
class ClumpStep:
    """Stages 3-4 of the bodies: the force and moment sums (B, 2), (B,), local damping Fd, Md, the velocity and spin
    at t + dt/2, and the members' arms at t (N, 2)."""

    force: np.ndarray
    moment: np.ndarray
    damping_force: np.ndarray
    damping_moment: np.ndarray
    velocity: np.ndarray
    spin: np.ndarray
    arm: np.ndarray


def members_in_order(clumps: Clumps):
    """(bodies, member ids) for k = 0, 1, ...: the k-th member of every clump that has one, so that a sum over
    these in turn adds each body's members in id order (sequential within a body, the bodies side by side)."""
    for k in range(int(clumps.count.max()) if clumps.body_count else 0):
        bodies = np.flatnonzero(clumps.count > k)
        yield bodies, clumps.first[bodies] + k


def body_sums(clumps: Clumps, arm: np.ndarray, force: np.ndarray, moment: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per clump, members in id order: F_x += F_kx; F_y += F_ky; M += M_k + (rx_k F_ky - ry_k F_kx), from 0."""
    count = clumps.body_count
    total_force = np.zeros((count, 2))
    total_moment = np.zeros(count)
    for bodies, member in members_in_order(clumps):
        fx, fy = force[member, 0], force[member, 1]
        total_force[bodies, 0] += fx
        total_force[bodies, 1] += fy
        total_moment[bodies] += moment[member] + (arm[member, 0] * fy - arm[member, 1] * fx)
    return total_force, total_moment


def body_pass(scene: Scene, state: State, force: np.ndarray, moment: np.ndarray) -> ClumpStep | None:
    """Stages 3-4 for each clump, after the discs' pass: the sums of the members' forces F_k and moments M_k of
    stage 2 (`body_sums`, arms at t), local damping Fd = -alpha sign(V) |F + m g| per component,
    Md = -alpha sign(w) |M| (V, w at t - dt/2), then V' = V + ((F + Fd)/m + g) dt, w' = w + (M + Md)/I dt."""
    clumps = scene.clumps
    if clumps is None:
        return None
    bodies = state.clumps
    arm = arms(clumps, bodies.angle)
    total_force, total_moment = body_sums(clumps, arm, force, moment)
    mass, inertia = clumps.mass, clumps.inertia
    alpha = scene.local_damping
    if alpha == 0.0:
        damping_force, damping_moment = np.zeros_like(total_force), np.zeros_like(total_moment)
    else:
        damping_force, damping_moment = local_damping(
            bodies.velocity, bodies.spin, total_force + mass[:, None] * scene.gravity[None, :], total_moment, alpha)
    dt = state.dt
    velocity = bodies.velocity + ((total_force + damping_force) / mass[:, None] + scene.gravity[None, :]) * dt
    spin = bodies.spin + (total_moment + damping_moment) / inertia * dt
    return ClumpStep(force=total_force, moment=total_moment, damping_force=damping_force,
                     damping_moment=damping_moment, velocity=velocity, spin=spin, arm=arm)


def with_member_velocities(scene: Scene, step: ClumpStep | None, velocity: np.ndarray,
                           spin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The discs' velocities at t + dt/2 with the members' from their bodies' V', w' and the arm at t, so that the
    mean of the two half steps is the rigid body's velocity at t. Unchanged without clumps."""
    if step is None:
        return velocity, spin
    return member_velocities(scene.clumps, step.arm, step.velocity, step.spin, velocity, spin)


def move_clumps(scene: Scene, state: State, step: ClumpStep | None, position: np.ndarray, angle: np.ndarray,
                velocity: np.ndarray, spin: np.ndarray):
    """Stage 6: X += V' dt, theta += w' dt, then the members from the bodies at t + dt. Returns the discs' position,
    angle, velocity and spin and the bodies' new ClumpState (None without clumps, the arrays unchanged)."""
    if step is None:
        return position, angle, velocity, spin, None
    bodies = state.clumps
    moved = ClumpState(position=bodies.position + step.velocity * state.dt, angle=bodies.angle + step.spin * state.dt,
                       velocity=step.velocity, spin=step.spin)
    return (*member_state(scene.clumps, moved, position, angle, velocity, spin), moved)


# ---------------------------------------------------------------- ledger, ratio, time step

def clump_energies(scene: Scene, state: State, step: ClumpStep | None) -> tuple[float, float, float]:
    """(E_k, E_g, the local damping's work of this step) of the clumps: per clump 1/2 m |Vbar|^2 + 1/2 I wbar^2,
    -m g . (X, Y) (centre of mass at t) and -(Fd . Vbar + Md wbar) dt, Vbar and wbar the means of the two half
    steps. (0, 0, 0) without clumps."""
    if step is None:
        return 0.0, 0.0, 0.0
    clumps, bodies = scene.clumps, state.clumps
    mean_velocity = 0.5 * (bodies.velocity + step.velocity)
    mean_spin = 0.5 * (bodies.spin + step.spin)
    kinetic = np.sum(0.5 * clumps.mass * (mean_velocity[:, 0] * mean_velocity[:, 0]
                                          + mean_velocity[:, 1] * mean_velocity[:, 1])
                     + 0.5 * clumps.inertia * mean_spin * mean_spin)
    g = scene.gravity
    gravitational = -np.sum(clumps.mass * (g[0] * bodies.position[:, 0] + g[1] * bodies.position[:, 1]))
    local = -np.sum((step.damping_force[:, 0] * mean_velocity[:, 0] + step.damping_force[:, 1] * mean_velocity[:, 1]
                     + step.damping_moment * mean_spin) * state.dt)
    return float(kinetic), float(gravitational), float(local)


def clump_out_of_balance(scene: Scene, step: ClumpStep | None) -> np.ndarray | None:
    """|F + m g| per clump (the ratio's numerator joins them to the free discs'); None without clumps."""
    if step is None:
        return None
    out = step.force + scene.clumps.mass[:, None] * scene.gravity[None, :]
    return np.sqrt(out[:, 0] ** 2 + out[:, 1] ** 2)


def clump_critical_steps(scene: Scene, k_tran: np.ndarray, k_rot: np.ndarray, contact_count: np.ndarray,
                         lone_stiffness) -> np.ndarray | None:
    """Per clump min(sqrt(m/k_tran_b), sqrt(I/k_rot_b)) (a term with zero stiffness omitted, inf), from each disc's
    sums over its contacts k_tran_k, k_rot_k (N,): k_tran_b = sum_k k_tran_k, k_rot_b = sum_k (k_tran_k rho_k^2 +
    k_rot_k) (members in id order); a clump none of whose members has a contact counts one, k_tran_b = max_k
    lone_tran_k, k_rot_b = max_k (lone_tran_k rho_k^2 + lone_rot_k), with `lone_stiffness(mask)` -> (lone_tran,
    lone_rot) of a free disc's lone contact for these discs' materials and radii. None without clumps."""
    clumps = scene.clumps
    if clumps is None:
        return None
    count = clumps.body_count
    reach_sq = clumps.reach * clumps.reach
    tran = np.zeros(count)
    rot = np.zeros(count)
    contacts = np.zeros(count)
    for bodies, member in members_in_order(clumps):
        tran[bodies] += k_tran[member]
        rot[bodies] += k_tran[member] * reach_sq[member] + k_rot[member]
        contacts[bodies] += contact_count[member]
    lonely = contacts == 0
    if lonely.any():
        mask = clumps.member & lonely[np.where(clumps.member, clumps.body, 0)]
        lone_tran, lone_rot = lone_stiffness(mask)
        ids = np.flatnonzero(mask)
        body = clumps.body[ids]
        best_tran = np.full(count, -np.inf)
        best_rot = np.full(count, -np.inf)
        np.maximum.at(best_tran, body, lone_tran)
        np.maximum.at(best_rot, body, lone_tran * reach_sq[ids] + lone_rot)
        tran = np.where(lonely, best_tran, tran)
        rot = np.where(lonely, best_rot, rot)
    translation = np.where(tran > 0, np.sqrt(clumps.mass / np.where(tran > 0, tran, 1.0)), np.inf)
    rotation = np.where(rot > 0, np.sqrt(clumps.inertia / np.where(rot > 0, rot, 1.0)), np.inf)
    return np.minimum(translation, rotation)


# ---------------------------------------------------------------- placement (docs "Placement")

def template_members(members: list[dict], scale: float = 1.0) -> list[tuple[float, float, float]]:
    """(s x, s y, s r) of each listed member {x, y, radius}, in order."""
    return [(scale * m["x"], scale * m["y"], scale * m["radius"]) for m in members]


def explicit_clump(clump: dict, density: float, thickness: float) -> dict:
    """A clump of a `clump` group: its body (`clump_body`) at the centre of mass X = x + (cos(theta_0) c_x -
    sin(theta_0) c_y), Y = y + (sin(theta_0) c_x + cos(theta_0) c_y), angle theta_0, velocity (vx, vy) of its centre
    of mass and spin."""
    body = clump_body(template_members(clump["members"]), density, thickness)
    theta = clump["angle"]
    co, si = float(np.cos(theta)), float(np.sin(theta))
    cx, cy = body["centre"]
    body.update(position=(clump["x"] + (co * cx - si * cy), clump["y"] + (si * cx + co * cy)), angle=theta,
                velocity=(clump["vx"], clump["vy"]), spin=clump["spin"], radius=[m["radius"] for m in clump["members"]])
    return body


def template_reach(template: list[dict]) -> float:
    """The template's reach rho = max_k (|o_k| + r_k), unscaled."""
    return max(union_properties(template_members(template))["reach"])


def random_clumps(group: dict, placed_x: np.ndarray, placed_y: np.ndarray, placed_r: np.ndarray, density: float,
                  thickness: float, attempts_before: int, max_attempts_scene: int, path: str) -> tuple[list[dict], int]:
    """The clumps of a `randomClump` group, from mulberry32 seeded with `seed`: per clump s = s_min + (s_max -
    s_min) u1, theta = 6.283185307179586 u2, the template's members scaled by s and its body; then up to
    `maxAttempts` draws X = (xmin + rho) + ((xmax - xmin) - 2 rho) u, Y likewise (X first), the first whose members
    (in member order) each keep (x_k - x_q)^2 + (y_k - y_q)^2 >= (r_k + r_q)^2 from every disc q placed before this
    clump. Returns the bodies and the scene's attempts so far; raises ClumpError (naming the group) when a clump finds
    no place or the scene's attempts pass `max_attempts_scene`."""
    xmin, ymin, xmax, ymax = group["box"]
    s_min, s_max = group["scale"]
    state = group["seed"] & 0xFFFFFFFF
    attempts = attempts_before
    known = placed_x.size
    members_per = len(group["template"])
    total = known + group["count"] * members_per
    xs, ys, rs = np.empty(total), np.empty(total), np.empty(total)
    xs[:known], ys[:known], rs[:known] = placed_x, placed_y, placed_r
    bodies = []
    for c in range(group["count"]):
        state, u = mulberry32_next(state)
        s = s_min + (s_max - s_min) * u
        state, u = mulberry32_next(state)
        theta = TWO_PI * u
        members = template_members(group["template"], s)
        check_members(members, f"{path}.template")
        body = clump_body(members, density, thickness)
        rho = max(body["reach"])
        radii = np.array([r for _, _, r in members])
        for _ in range(group["maxAttempts"]):
            attempts += 1
            if attempts > max_attempts_scene:
                raise ClumpError(path, f"random clump placement failed: needs more than {max_attempts_scene} attempts "
                                       f"in all (placed {c} of {group['count']} clumps)")
            state, ux = mulberry32_next(state)
            state, uy = mulberry32_next(state)
            position = ((xmin + rho) + ((xmax - xmin) - 2 * rho) * ux, (ymin + rho) + ((ymax - ymin) - 2 * rho) * uy)
            places, _ = member_rows(position, theta, (0.0, 0.0), 0.0, body["offsets"])
            mx = np.array([p[0] for p in places])
            my = np.array([p[1] for p in places])
            dx = mx[:, None] - xs[None, :known]
            dy = my[:, None] - ys[None, :known]
            reach = radii[:, None] + rs[None, :known]
            if np.all(dx * dx + dy * dy >= reach * reach):
                break
        else:
            raise ClumpError(path, f"random clump placement failed: clump {c} of {group['count']} (scale {s:.6g}) "
                                   f"found no place in {group['maxAttempts']} attempts")
        body.update(position=position, angle=theta, velocity=(group["vx"], group["vy"]), spin=group["spin"],
                    radius=list(radii))
        bodies.append(body)
        xs[known:known + members_per], ys[known:known + members_per] = mx, my
        rs[known:known + members_per] = radii
        known += members_per
    return bodies, attempts


def make_clumps(bodies: list[dict], first_ids: list[int], particle_count: int) -> Clumps:
    """The scene's Clumps from the bodies in clump order (each with its first member's disc id)."""
    body = np.full(particle_count, -1, np.int64)
    offset = np.zeros((particle_count, 2))
    reach = np.zeros(particle_count)
    for b, (made, first) in enumerate(zip(bodies, first_ids)):
        n = len(made["offsets"])
        body[first:first + n] = b
        offset[first:first + n] = np.array(made["offsets"], dtype=np.float64).reshape(n, 2)
        reach[first:first + n] = made["reach"]
    count = len(bodies)

    def column(key, width=None):
        values = np.array([made[key] for made in bodies], dtype=np.float64)
        return values.reshape(count, width) if width else values.reshape(count)

    return Clumps(body=body, offset=offset, reach=reach, first=np.array(first_ids, dtype=np.int64),
                  count=np.array([len(made["offsets"]) for made in bodies], dtype=np.int64),
                  mass=column("mass"), inertia=column("inertia"), position0=column("position", 2),
                  angle0=column("angle"), velocity0=column("velocity", 2), spin0=column("spin"))
