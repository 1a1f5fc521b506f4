"""Physical bounds (docs/scene-format.md "Physical bounds"), checked over the whole scene before a disc is placed.

The schema bounds each number; these rules bound what the engine will compute from them: masses and moments of
inertia that float64 can divide by, a bounded spread of radii and of the scene's extent over its smallest radius,
a skin and bond gaps no wider than the largest radius, and an estimate of the memory the contact lists will take.
The first broken rule refuses the scene, naming the field and the numbers (the same rules, in the same order, as
the TypeScript loader's src/scenes/bounds.ts).
"""
from __future__ import annotations

import math

MAX_RADIUS_RATIO = 1e4
MAX_EXTENT_RATIO = 1e8
MIN_BODY, MAX_BODY = 1e-300, 1e300  # kg and kg m^2
MIN_TIME_STEP = 1e-290  # s: the least dt a scene may have (checked where dt is first set)
MAX_CONTACT_MEMORY = 2 * 1024 ** 3  # bytes
BYTES_PER_PAIR, BYTES_PER_BOND, BYTES_PER_DISC = 128, 256, 512
DENSEST_PACKING = math.pi / (2 * math.sqrt(3))


class BoundError(ValueError):
    """A broken bound: (path, message)."""

    def __init__(self, path: str, message: str):
        super().__init__(f"{path}: {message}")
        self.path = path


def _uniform(count: float, a: float, b: float, rho: float, path: str) -> dict:
    """A group of `count` discs with radii as if uniform in [a, b]."""
    return {"count": count, "sum": count * (a + b) / 2, "sum_squares": count * (a * a + a * b + b * b) / 3,
            "min": min(a, b), "max": max(a, b), "bodies": [(a, rho, path), (b, rho, path)]}


def group_radii(spec: dict, g: int) -> dict:
    """A group's count, sum and sum of squares of radii, least and largest radius, and the (radius, density,
    path) of its lightest and heaviest bodies, from the validated spec alone."""
    group = spec["particles"][g]
    density = {name: m["density"] for name, m in spec["materials"].items()}
    at = f"particles.{g}"
    kind = group["kind"]
    if kind == "list":
        discs = group["discs"]
        radii = [d["radius"] for d in discs]
        extremes: dict[str, list[int]] = {}  # per material, its least and its largest disc
        for k, d in enumerate(discs):
            ends = extremes.setdefault(d.get("material") or group["material"], [k, k])
            if d["radius"] < discs[ends[0]]["radius"]:
                ends[0] = k
            if d["radius"] > discs[ends[1]]["radius"]:
                ends[1] = k
        bodies = [(discs[k]["radius"], density[m], f"{at}.discs.{k}.radius")
                  for m, ends in extremes.items() for k in dict.fromkeys(ends)]
        return {"count": len(radii), "sum": math.fsum(radii), "sum_squares": math.fsum(r * r for r in radii),
                "min": min(radii, default=math.inf), "max": max(radii, default=0.0), "bodies": bodies}
    rho = density[group["material"]]
    if kind in ("clump", "randomClump"):
        return _clump_radii(group, rho, at)
    if kind == "random":
        a, b = group["radius"]
        return _uniform(group["count"], a, b, rho, f"{at}.radius")
    if kind == "grading":  # its bound on the count, radii between the curve's ends' halves
        return _uniform(group["count"], group["curve"][0][0] / 2, group["curve"][-1][0] / 2, rho, f"{at}.curve")
    n, r = group["rows"] * group["columns"], group["radius"]
    return {"count": n, "sum": n * r, "sum_squares": n * r * r, "min": r, "max": r,
            "bodies": [(r, rho, f"{at}.radius")]}


def _clump_radii(group: dict, rho: float, at: str) -> dict:
    """A clump group's members as discs of their radii (docs/model-decisions.md "Clumps", "Physical bounds"): an
    explicit group's members, its least and largest; a generated group's count times the template's members, its
    lightest the least template radius scaled by s_min, its heaviest the largest scaled by s_max, and (a reading of
    ours) the sums of its radii as if s were uniform in [s_min, s_max]."""
    if group["kind"] == "clump":
        members = [(m["radius"], f"{at}.clumps.{c}.members.{k}.radius")
                   for c, clump in enumerate(group["clumps"]) for k, m in enumerate(clump["members"])]
        radii = [r for r, _ in members]
        ends = dict.fromkeys([min(range(len(radii)), key=radii.__getitem__),
                              max(range(len(radii)), key=radii.__getitem__)] if radii else [])
        return {"count": len(radii), "sum": math.fsum(radii), "sum_squares": math.fsum(r * r for r in radii),
                "min": min(radii, default=math.inf), "max": max(radii, default=0.0),
                "bodies": [(members[k][0], rho, members[k][1]) for k in ends]}
    radii = [m["radius"] for m in group["template"]]
    s_min, s_max = group["scale"]
    n = group["count"]
    return {"count": n * len(radii), "sum": n * math.fsum(radii) * (s_min + s_max) / 2,
            "sum_squares": n * math.fsum(r * r for r in radii) * (s_min * s_min + s_min * s_max + s_max * s_max) / 3,
            "min": s_min * min(radii), "max": s_max * max(radii),
            "bodies": [(s_min * min(radii), rho, f"{at}.template"), (s_max * max(radii), rho, f"{at}.template")]}


def body_mass(spec: dict, r: float, rho: float) -> tuple[float, float]:
    """m and I (physics.md "Bodies")."""
    if spec["massModel"] == "sphere":
        m = 4.0 / 3.0 * math.pi * rho * r * r * r
        return m, 0.4 * m * r * r
    m = rho * math.pi * r * r * spec["thickness"]
    return m, 0.5 * m * r * r


def scene_extent(spec: dict) -> float:
    """The largest |coordinate| the scene gives: disc extents (a group's box or lattice), walls, domain, periods."""
    values = []
    for group in spec["particles"]:
        if group["kind"] == "list":
            for d in group["discs"]:
                values += [d["x"] - d["radius"], d["x"] + d["radius"], d["y"] - d["radius"], d["y"] + d["radius"]]
        elif group["kind"] in ("random", "grading", "randomClump"):
            values += list(group["box"])
        elif group["kind"] == "clump":  # its members at t = 0: x + Rot(angle) p_k, to round-off
            for c in group["clumps"]:
                co, si = math.cos(c["angle"]), math.sin(c["angle"])
                for m in c["members"]:
                    x = c["x"] + (co * m["x"] - si * m["y"])
                    y = c["y"] + (si * m["x"] + co * m["y"])
                    values += [x - m["radius"], x + m["radius"], y - m["radius"], y + m["radius"]]
        else:
            r, (x0, y0) = group["radius"], group["origin"]
            pitch = math.sqrt(3) * r if group["kind"] == "hexagonal" else 2 * r
            values += [x0 - r, x0 + 2 * r * group["columns"] + r, y0 - r, y0 + pitch * (group["rows"] - 1) + r]
    for w in spec["walls"]:
        values += list(w["from"]) + list(w["to"])
    values += list(spec["guards"].get("domain") or [])
    periodic = spec.get("periodic") or {}
    values += list(periodic.get("x") or []) + list(periodic.get("y") or [])
    return max((abs(v) for v in values), default=0.0)


def pair_estimate(count: float, total: float, squares: float, reach: float) -> float:
    """Candidate pairs within `reach` beyond contact for the densest packing: disc i meets the discs whose centres
    lie within R_i + 2 Rbar + reach, DENSEST_PACKING (R_i + 2 Rbar + reach)^2 / <R^2> of them; each pair once."""
    if count == 0:
        return 0.0
    c = 2 * total / count + reach
    return 0.5 * DENSEST_PACKING * (squares + 2 * c * total + count * c * c) / (squares / count)


def check_physical_bounds(spec: dict) -> None:
    """Raise BoundError at the first broken rule."""
    groups = [group_radii(spec, g) for g in range(len(spec["particles"]))]
    count = sum(q["count"] for q in groups)
    if count == 0:
        return
    total = sum(q["sum"] for q in groups)
    squares = sum(q["sum_squares"] for q in groups)
    rmin = min(q["min"] for q in groups)
    rmax = max(q["max"] for q in groups)
    for q in groups:
        for r, rho, path in q["bodies"]:
            m, inertia = body_mass(spec, r, rho)
            if not (MIN_BODY <= m <= MAX_BODY and MIN_BODY <= inertia <= MAX_BODY):
                raise BoundError(path, f"a disc of radius {r:.6g} m and density {rho:.6g} kg/m^3 has mass {m:.6g} kg "
                                       f"and moment of inertia {inertia:.6g} kg m^2: both must lie in [{MIN_BODY}, "
                                       f"{MAX_BODY}] for float64 to compute its motion (change the unit of length or mass)")
    if rmax / rmin > MAX_RADIUS_RATIO:
        raise BoundError("particles", f"the radii span {rmin:.6g} to {rmax:.6g} m, a ratio of {rmax / rmin:.3g}: at most "
                                      f"{MAX_RADIUS_RATIO:g} (the time step is set by the smallest disc and the cell grid "
                                      "by the largest)")
    extent = scene_extent(spec)
    if extent / rmin > MAX_EXTENT_RATIO:
        raise BoundError("particles", f"the scene reaches {extent:.6g} m from the origin, {extent / rmin:.3g} times its "
                                      f"smallest radius {rmin:.6g} m: at most {MAX_EXTENT_RATIO:g} (positions so far out "
                                      "lose the digits an overlap needs)")
    skin = spec["neighbor"]["skin"]
    if skin > rmax:
        raise BoundError("neighbor.skin", f"{skin:.6g} m is more than the largest radius {rmax:.6g} m: a skin beyond a "
                                          "radius only lengthens the candidate lists (0.1-0.5 of the mean radius is usual)")
    gap = -1.0
    for b, bond in enumerate(spec["bonds"]):
        if bond["gap"] > rmax:
            raise BoundError(f"bonds.{b}.gap", f"{bond['gap']:.6g} m is more than the largest radius {rmax:.6g} m: a "
                                               "bond joins discs that (nearly) touch")
        gap = max(gap, bond["gap"])
    estimate = (pair_estimate(count, total, squares, skin) * BYTES_PER_PAIR
                + (pair_estimate(count, total, squares, gap) * BYTES_PER_BOND if gap >= 0 else 0.0)
                + count * BYTES_PER_DISC)
    if estimate > MAX_CONTACT_MEMORY:
        raise BoundError("particles", f"{count:.0f} discs with a skin of {skin:.6g} m need about "
                                      f"{estimate / 1024 ** 3:.2f} GiB for their contact lists"
                                      f"{', bonds' if gap >= 0 else ''} and state (estimated for the densest packing): "
                                      f"more than the cap of {MAX_CONTACT_MEMORY / 1024 ** 3:g} GiB; lower the count or the skin")
