"""Scene files (docs/scene-format.md, version 1): parse, validate, apply defaults, build the Scene.

Every object is strict (an unknown key is an error), every number finite; an invalid file raises `SceneError`
whose message starts with the path of the offending field, e.g. `materials.glass.density: must be > 0`.
Each field's type, range and default come from the engine's JSON Schema (reference/schema.py reads
public/scene.schema.json, generated from the TypeScript zod schema); the rules between fields are written out
here from scene-format.md; the physical bounds (reference/bounds.py) are checked before anything is built. So
the two loaders refuse the same files.
"""
from __future__ import annotations

import json
import math
import re
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from .assemblies import (MAX_PLACEMENT_ATTEMPTS, SPATIAL_ORDER_MIN_COUNT, PlacementError, graded_assembly, grading_bin_caps,
                         hexagonal_packing, random_placement, spatial_order, square_packing)
from .bounds import MIN_TIME_STEP, BoundError, check_physical_bounds
from .bonds import MAX_BONDS, BondLimitError, initial_bond_state, contact_bond_keys, make_bonds
from .clumps import (ClumpError, check_members, explicit_clump, make_clumps, member_rows, member_state, random_clumps,
                     template_members, template_reach)
from .contacts import find_contacts
from .laws import mass_and_inertia
from . import schema
from .relax import relax_overlaps
from .stages import peak_wall, wall_index
from .state import (BURGERS_KEYS, ClumpState, ContactType, ContactTypes, GuardSettings, Growth, Materials, Periodic,
                    RecordSettings, RunSettings, Scene, TimeStepSettings)
from .timestep import critical_time_step

MAX_PARTICLES = 1_000_000  # a sum over the groups (each group's own bounds are the schema's)
RESERVED_NAMES = ("__proto__", "constructor", "prototype")
MIN_WALL_LENGTH = 1e-40  # its squared length stays a normal float64
GENERATED_VELOCITY = ("vx", "vy", "spin")  # a generated group's velocity, given to each of its discs


class SceneError(ValueError):
    """An invalid scene file; the message names the field path."""


def _fail(path: str, message: str):
    raise SceneError(f"{path or '(scene)'}: {message}")


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _first_non_finite(value, path: str) -> str | None:
    """Path of the first number that is NaN or infinite (Python's json reads NaN, Infinity and 1e999)."""
    if isinstance(value, float):
        return None if math.isfinite(value) else path
    if isinstance(value, int) and not isinstance(value, bool):
        return None if abs(value) <= 1.7976931348623157e308 else path
    if isinstance(value, dict):
        for key, item in value.items():
            found = _first_non_finite(item, _join(path, str(key)))
            if found:
                return found
    if isinstance(value, list):
        for k, item in enumerate(value):
            found = _first_non_finite(item, f"{path}[{k}]")
            if found:
                return found
    return None


# ---------------------------------------------------------------- the format

# Material keys each normal law requires (docs/scene-format.md "Material"); the other law's are optional, unused.
MATERIAL_REQUIRED = {"linear": ("normalStiffness", "shearStiffness"), "hertz": ("shearModulus", "poissonRatio")}


def model_spec(spec: dict) -> dict:
    """The validated spec with its `scaling` applied (docs/model-decisions.md "Mass scaling and stiffness
    softening"): densities times s_m and gravity over s_m (every weight kept, every acceleration s_m times smaller);
    every contact stiffness times s_k (the materials' and contactTypes' k_n, k_s, Hertz's G, the parallel bonds'
    kb_n, kb_s, the Burgers elements' stiffnesses and viscosities). The spec itself when it has no `scaling`."""
    scaling = spec.get("scaling")
    if scaling is None or (scaling["mass"] == 1 and scaling["stiffness"] == 1):
        return spec
    s_m, s_k = scaling["mass"], scaling["stiffness"]
    out = dict(spec)
    out["materials"] = {}
    for name, material in spec["materials"].items():
        m = dict(material, density=material["density"] * s_m)
        for key in ("normalStiffness", "shearStiffness", "shearModulus"):
            if key in m:
                m[key] = m[key] * s_k
        if "burgers" in m:
            m["burgers"] = {side: {key: value * s_k for key, value in element.items()}
                            for side, element in m["burgers"].items()}
        out["materials"][name] = m
    out["gravity"] = [spec["gravity"][0] / s_m, spec["gravity"][1] / s_m]
    out["contactTypes"] = {kind: {key: (value * s_k if key in ("normalStiffness", "shearStiffness") else value)
                                  for key, value in values.items()}
                           for kind, values in spec["contactTypes"].items()}
    out["bonds"] = [dict(bond, normalStiffness=bond["normalStiffness"] * s_k,
                         shearStiffness=bond["shearStiffness"] * s_k) if bond["kind"] == "parallel" else bond
                    for bond in spec["bonds"]]
    return out


def validate_scene(raw: Any) -> dict:
    """Check a parsed scene file and return it with every default filled in (a plain dict): the numbers finite,
    the version, then every field against the JSON Schema (reference/schema.py), then the rules that relate fields
    to each other (`_cross_field_rules`, the zod schema's superRefine: docs/scene-format.md), the values the format
    derives (a disc's material, a wall's pivot, a grading group's bound on its count), then the physical bounds
    (reference/bounds.py)."""
    bad = _first_non_finite(raw, "")
    if bad is not None:
        _fail(bad, "must be a finite number")
    if not isinstance(raw, dict):
        _fail("", "must be an object")
    if "version" in raw and (not _is_number(raw["version"]) or raw["version"] != 1):
        _fail("version", "unknown version (only 1 is supported)")
    problem = schema.check(raw)
    if problem is not None:
        _fail(*problem)
    spec = schema.with_defaults(raw)
    _cross_field_rules(spec)
    if "stages" in raw and "run" in raw:  # docs/model-decisions.md "Staged runs": the stages end the run
        _fail("run", "a scene with stages ends by its stages: remove run (a stage's until and maxSteps say when "
                     "each ends)")
    _derived(spec)
    try:  # what the engine will compute from it (docs/scene-format.md "Physical bounds")
        check_physical_bounds(model_spec(spec))  # the numbers the engine computes with
    except BoundError as error:
        _fail(error.path, str(error).removeprefix(error.path + ": "))
    return spec


def _cross_field_rules(spec: dict) -> None:
    """The rules no single field's schema states, in the order of src/scenes/schema.ts's superRefine."""
    materials = spec["materials"]
    if not materials:
        _fail("materials", "must have at least one material")
    for name in materials:
        if name in RESERVED_NAMES:
            _fail(_join("materials", name), "a reserved name (__proto__, constructor, prototype)")
    model = spec["contactModel"]
    normal = model["normal"]

    def known(name: str, path: str) -> None:
        if name not in materials:
            _fail(path, f"unknown material {json.dumps(name)}")

    if spec["bonds"]:  # docs/model-decisions.md "Bonds"
        if normal != "linear":
            _fail("bonds", 'bonds need contactModel.normal "linear"')
        if spec["guards"]["outside"] == "remove":
            _fail("bonds", 'bonds are refused with guards.outside "remove"')
        for k, group in enumerate(spec["particles"]):
            if group["kind"] == "grading" and "porosity" in group:
                _fail("bonds", f"bonds are refused with a grading group that has a target porosity (particles[{k}]: "
                               "its discs grow after t = 0)")
        for b, bond in enumerate(spec["bonds"]):
            for m, name in enumerate(bond.get("materials", ())):
                known(name, f"bonds[{b}].materials[{m}]")
    # rolling resistance takes its stiffness from the shear spring (docs/model-decisions.md "Rolling resistance")
    if model["rolling"] == "linear" and model["tangential"] != "coulomb":
        _fail("contactModel.rolling", '"linear" needs tangential: "coulomb" (its stiffness is K_s Rbar^2)')
    for name, material in materials.items():
        for key in MATERIAL_REQUIRED[normal]:
            if key not in material:
                _fail(f"materials.{name}.{key}", f'is required (by contactModel.normal "{normal}")')
    if normal != "linear":
        for kind, values in spec["contactTypes"].items():
            for key in ("normalStiffness", "shearStiffness"):
                if key in values:
                    _fail(f"contactTypes.{kind}.{key}",
                          'a stiffness per contact type needs contactModel.normal "linear"')
        for name, material in materials.items():
            if "burgers" in material:
                _fail(f"materials.{name}.burgers", 'Burgers contacts need contactModel.normal "linear"')
    total = 0.0
    for k, group in enumerate(spec["particles"]):
        at = f"particles[{k}]"
        known(group["material"], f"{at}.material")
        if group["kind"] == "list":
            for d, disc in enumerate(group["discs"]):
                if "material" in disc:
                    known(disc["material"], f"{at}.discs[{d}].material")
                if "load" in disc and disc["motion"] != "free":
                    _fail(f"{at}.discs[{d}].load", "a driven disc may not carry a load")
        if group["kind"] in ("random", "grading"):
            box = group["box"]
            if not box[0] < box[2]:
                _fail(f"{at}.box", "xmin must be < xmax")
            if not box[1] < box[3]:
                _fail(f"{at}.box", "ymin must be < ymax")
        if group["kind"] == "random":
            rmin, rmax = group["radius"]
            if not rmin <= rmax:
                _fail(f"{at}.radius", "rmin must be <= rmax")
            if box[2] - box[0] < 2 * rmax or box[3] - box[1] < 2 * rmax:
                _fail(f"{at}.box", f"narrower than 2 rmax = {2 * rmax} m (the largest disc does not fit)")
        if group["kind"] == "grading":
            _grading_rules(group, at)
        if group["kind"] in CLUMP_KINDS:
            _clump_rules(spec, group, at)
        total += _group_size(group)
        if not total <= MAX_PARTICLES:  # (a grading group's bound may be inf)
            _fail("particles", f"at most {MAX_PARTICLES} particles in a scene (got {total:.17g} or more)")
    guards = spec["guards"]
    domain = guards.get("domain")
    if domain is not None and (domain[2] <= domain[0] or domain[3] <= domain[1]):
        _fail("guards.domain", "xmax must exceed xmin and ymax ymin")
    if guards["warnTravel"] > guards["maxTravel"]:
        _fail("guards.warnTravel", "must not exceed maxTravel")
    if "periodic" in spec:  # docs/model-decisions.md "Periodic boundaries" (the checks that need discs: build_scene)
        for axis, span in spec["periodic"].items():
            if not span[1] > span[0]:
                _fail(f"periodic.{axis}", f"{axis}1 must be > {axis}0 (got [{span[0]!r}, {span[1]!r}])")
        if guards["outside"] == "remove":
            _fail("periodic", 'periodic boundaries are refused with guards.outside "remove"')
        for k, group in enumerate(spec["particles"]):
            if group["kind"] == "grading":
                _fail("periodic", f"periodic boundaries are refused with grading groups (particles[{k}]: its box is "
                                  "not periodic)")
        if domain is not None and spec["periodic"]:
            _fail("periodic", "guards.domain may not be given in a periodic direction (its check would see wrapped "
                              "positions)")
    circles: dict[str, int] = {}
    for k, circle in enumerate(spec["measure"]):
        if circle["name"] in circles:
            _fail(f"measure[{k}].name", f"the same name as measure[{circles[circle['name']]}] (names must be unique)")
        circles[circle["name"]] = k
    for k, profile in enumerate(spec["profiles"]):  # presentation only: checked, then not used
        for j, names in enumerate(profile["points"]):
            for c, name in enumerate(names):
                if name not in circles:
                    _fail(f"profiles[{k}].points[{j}][{c}]", f'no measurement circle named "{name}"')
        values = profile.get("reference", {}).get("values")
        if values is not None and len(values) != len(profile["points"]):
            _fail(f"profiles[{k}].reference.values",
                  f"one value per point: {len(profile['points'])}, not {len(values)}")
    if "stages" in spec:
        _stage_rules(spec, circles)
    seen: dict[tuple, int] = {}
    for k, wall in enumerate(spec["walls"]):
        start, end = wall["from"], wall["to"]
        known(wall["material"], f"walls[{k}].material")
        if start == end or math.hypot(end[0] - start[0], end[1] - start[1]) < MIN_WALL_LENGTH:
            _fail(f"walls[{k}]",
                  f"zero-length wall: from and to must be distinct points at least {MIN_WALL_LENGTH:g} m apart")
        if "servo" in wall and wall["spin"] != 0:  # docs/model-decisions.md "Servo-controlled walls"
            _fail(f"walls[{k}].spin", "a servo wall may not spin (spin must be 0)")
        ends = tuple(sorted([tuple(start), tuple(end)]))
        if ends in seen:
            _fail(f"walls[{k}]", f"the same segment as walls[{seen[ends]}]")
        seen[ends] = k


def _stage_rules(spec: dict, circles: dict) -> None:
    """docs/model-decisions.md "Staged runs": the names a stage gives exist, and what is a servo wall and what spins
    is followed through the stages in order."""
    walls = spec["walls"]
    names = tuple(w.get("name") for w in walls)
    servo = ["servo" in w for w in walls]
    spin = [w["spin"] for w in walls]
    seen, making = set(), None

    def wall_of(ref: str, path: str) -> int:
        k = wall_index(names, ref)
        if k < 0:
            _fail(path, f"no wall named {json.dumps(ref)}")
        return k

    for s, stage in enumerate(spec["stages"]):
        at = f"stages[{s}]"
        if stage["name"] in seen:
            _fail(f"{at}.name", f"a second stage named {json.dumps(stage['name'])}")
        seen.add(stage["name"])
        for name in stage.get("materials", {}):
            if name not in spec["materials"]:
                _fail(_join(f"{at}.materials", name), f"unknown material {json.dumps(name)}")
        if "fraction" in stage and spec["timeStep"]["mode"] != "auto":
            _fail(f"{at}.fraction", "the scene has a fixed time step")
        if stage.get("bonds") == "make":
            if not spec["bonds"]:
                _fail(f"{at}.bonds", "the scene lists no bonds to make")
            if making is not None:
                _fail(f"{at}.bonds", f"stage {making} makes the bonds already")
            making = s
        for ref, change in stage.get("walls", {}).items():
            k = wall_of(ref, _join(f"{at}.walls", ref))
            if "servo" in change:
                servo[k] = change["servo"] is not None
            if "spin" in change:
                spin[k] = change["spin"]
            if servo[k] and ("velocity" in change or "spin" in change):
                _fail(_join(f"{at}.walls", ref), 'a servo wall takes no velocity or spin (give "servo": null first)')
            elif servo[k] and spin[k] != 0:
                _fail(_join(f"{at}.walls", ref) + ".servo", 'a spinning wall cannot be a servo wall (give "spin": 0)')
            if change.get("servo", False) is None and "velocity" not in change:
                spin[k] = change.get("spin", 0)
        until = stage.get("until")
        if until is None:
            continue
        for key in ("wallForce", "wallDisplacement"):
            if key in until:
                wall_of(until[key]["wall"], f"{at}.until.{key}.wall")
        for key in ("stress", "porosity"):
            if key in until and until[key]["circle"] not in circles:
                _fail(f"{at}.until.{key}.circle", f"no measurement circle named {json.dumps(until[key]['circle'])}")
        if "peakWall" in until:
            wall_of(until["peakWall"], f"{at}.until.peakWall")
            if "peakDrop" not in until:
                _fail(f"{at}.until.peakWall", "only with peakDrop")
        elif "peakDrop" in until and peak_wall(names, stage) < 0:
            _fail(f"{at}.until.peakDrop", "name the wall (peakWall): the stage does not give exactly one wall a "
                                          "velocity")


def _grading_rules(group: dict, at: str) -> None:
    """A sieve curve (docs/model-decisions.md "Graded assemblies"): diameters strictly ascending, percent passing
    non-decreasing from 0 to 100; the largest size fits in the box; expansionSteps only with a porosity."""
    curve = group["curve"]
    for k in range(1, len(curve)):
        if not curve[k][0] > curve[k - 1][0]:
            _fail(f"{at}.curve[{k}][0]", "sieve sizes must ascend strictly")
        if curve[k][1] < curve[k - 1][1]:
            _fail(f"{at}.curve[{k}][1]", "percent passing must not decrease")
    if curve[0][1] != 0:
        _fail(f"{at}.curve[0][1]", "the smallest size must pass 0 %")
    if curve[-1][1] != 100:
        _fail(f"{at}.curve[{len(curve) - 1}][1]", "the largest size must pass 100 %")
    box, largest = group["box"], curve[-1][0]
    if box[2] - box[0] < largest or box[3] - box[1] < largest:
        # (a reading of ours, as random placement's 2 rmax rule: the largest disc must fit in the box)
        _fail(f"{at}.box", f"narrower than the largest sieve size {largest} m (the largest disc does not fit)")
    if "expansionSteps" in group and "porosity" not in group:
        _fail(f"{at}.expansionSteps",
              "only with a target porosity (without one the discs are placed at their true size)")


CLUMP_KINDS = ("clump", "randomClump")


def _clump_rules(spec: dict, group: dict, at: str) -> None:
    """A clump group (docs/model-decisions.md "Clumps", "Validation" and "Placement"): refused with the sphere mass
    model, guards.outside "remove", guards.initialOverlap "relax" and periodic boundaries (path particles[k]); no
    member within another of its clump; a generated group's box xmin < xmax, ymin < ymax, s_min <= s_max, and the
    box at least 2 rho wide and high for the largest scale (rho the template's reach times s_max)."""
    refusals = ((spec["massModel"] == "sphere", 'massModel "sphere" (a clump\'s mass is its union\'s area times '
                                                'the density and the thickness: the disc mass model)'),
                (spec["guards"]["outside"] == "remove", 'guards.outside "remove"'),
                (spec["guards"]["initialOverlap"] == "relax", 'guards.initialOverlap "relax"'),
                (bool(spec.get("periodic")), "periodic boundaries"))
    for refused, what in refusals:
        if refused:
            _fail(at, f"clumps are refused with {what}")
    try:
        if group["kind"] == "clump":
            for c, clump in enumerate(group["clumps"]):
                check_members(template_members(clump["members"]), f"{at}.clumps[{c}].members")
            return
        check_members(template_members(group["template"]), f"{at}.template")
    except ClumpError as error:
        _fail(error.path, error.message)
    box = group["box"]
    if not box[0] < box[2]:
        _fail(f"{at}.box", "xmin must be < xmax")
    if not box[1] < box[3]:
        _fail(f"{at}.box", "ymin must be < ymax")
    s_min, s_max = group["scale"]
    if not s_min <= s_max:
        _fail(f"{at}.scale", "s_min must be <= s_max")
    reach = template_reach(group["template"]) * s_max
    if box[2] - box[0] < 2 * reach or box[3] - box[1] < 2 * reach:
        _fail(f"{at}.box", f"narrower than 2 rho = {2 * reach} m (rho the template's reach times s_max: the largest "
                           "clump does not fit)")


def _grading_bound(group: dict) -> float:
    """The upper bound sum_k floor(T_k / (pi a^2/4) + 1/2) of a grading group's count, the particle cap is checked
    against before any draw (a float: an absurd scene gives inf or a huge number, refused by the caller)."""
    box = group["box"]
    porosity = group.get("porosity")
    area = (box[2] - box[0]) * (box[3] - box[1])
    solid = (1.0 - (porosity if porosity is not None else group["placementPorosity"])) * area
    return float(sum(cap for _, _, _, cap in grading_bin_caps(group["curve"], solid)))


def _group_size(group: dict) -> float:
    """The group's disc count; for a grading group the upper bound of its count (docs "Graded assemblies")."""
    if group["kind"] == "list":
        return len(group["discs"])
    if group["kind"] == "random":
        return group["count"]
    if group["kind"] == "grading":
        return _grading_bound(group)
    if group["kind"] == "clump":  # members are discs (docs "Clumps")
        return sum(len(clump["members"]) for clump in group["clumps"])
    if group["kind"] == "randomClump":
        return group["count"] * len(group["template"])
    return group["rows"] * group["columns"]


def _derived(spec: dict) -> dict:
    """What the format derives once the file is valid: a list disc's material (its group's by default), a wall's
    pivot (its midpoint), a grading group's porosity (None), expansionSteps (2000 with a porosity) and `count` (its
    bound); the domain as a tuple (None without one); `periodic` as {x, y} with None for a direction not periodic
    (None without periodic boundaries)."""
    for group in spec["particles"]:
        if group["kind"] == "list":
            for disc in group["discs"]:
                disc.setdefault("material", group["material"])
        if group["kind"] == "grading":
            group.setdefault("porosity", None)
            if group["porosity"] is not None:
                group.setdefault("expansionSteps", 2000)
            group["count"] = _grading_bound(group)
    for wall in spec["walls"]:
        wall.setdefault("pivot", [(wall["from"][0] + wall["to"][0]) / 2.0, (wall["from"][1] + wall["to"][1]) / 2.0])
    domain = spec["guards"].get("domain")
    spec["guards"]["domain"] = tuple(domain) if domain is not None else None
    if "periodic" in spec:
        spec["periodic"] = {axis: tuple(spec["periodic"][axis]) if axis in spec["periodic"] else None for axis in "xy"}
    else:
        spec["periodic"] = None
    return spec


def _check_periodic(periodic: dict, position: np.ndarray, radius: np.ndarray, skin: float) -> None:
    """The checks of `periodic` that need the discs: every centre at t = 0 inside [x0, x1) (path particles) and
    L >= 3 (2 R_max + skin), R_max the largest radius (path periodic.x / periodic.y)."""
    for axis, name in ((0, "x"), (1, "y")):
        bounds = periodic[name]
        if bounds is None:
            continue
        lo, hi = bounds
        outside = np.flatnonzero(~((position[:, axis] >= lo) & (position[:, axis] < hi)))
        if outside.size:
            k = int(outside[0])
            _fail("particles", f"disc {k}: {name} = {float(position[k, axis])!r} is outside the period [{lo!r}, {hi!r}) of "
                               f"periodic.{name}")
    r_max = float(radius.max()) if radius.size else 0.0
    for name in ("x", "y"):
        bounds = periodic[name]
        if bounds is None:
            continue
        length = bounds[1] - bounds[0]
        needed = 3.0 * (2.0 * r_max + skin)
        if not length >= needed:
            _fail(f"periodic.{name}", f"the period {length!r} is shorter than 3 (2 R_max + skin) = {needed!r} (R_max "
                                      f"{r_max!r}, skin {skin!r})")


# Initial overlaps up to this fraction of the smaller radius are a settled assembly's contacts: listed, not warned
# (docs/model-decisions.md "Guards").
SHALLOW_OVERLAP = 0.01


def _initial_overlaps(scene: Scene, contacts) -> tuple[int, list[tuple[int, str, float]]]:
    """Overlaps at t = 0 deeper than 1e-9 of the smaller radius, deepest first: (disc, partner, fraction)."""
    found = []
    for k in range(contacts.count):
        i = int(contacts.i[k])
        if contacts.j[k] >= 0:
            j = int(contacts.j[k])
            fraction = float(contacts.overlap[k]) / min(scene.radius[i], scene.radius[j])
            partner = f"disc {j}"
        else:
            fraction = float(contacts.overlap[k]) / scene.radius[i]
            partner = f"wall {int(contacts.w[k])}"
        if fraction > 1e-9:
            found.append((i, partner, fraction))
    found.sort(key=lambda x: -x[2])
    return len(found), found


# ---------------------------------------------------------------- building

PER_DISC_KEYS = ("x", "y", "radius", "angle", "vx", "vy", "spin", "material", "driven", "final", "steps", "load",
                 "clump")


def _disc_list(spec: dict, material_id: dict) -> dict[str, list]:
    """All discs in id order: groups in order, discs in group order; then every random or grading group of 4,096
    discs or more renumbered in spatial order within its id range (docs/model-decisions.md "Numbering of large
    generated groups (spatial order)")."""
    out = {key: [] for key in PER_DISC_KEYS}
    spatial = []  # (first id, count) of the groups to renumber once the whole scene is placed
    out["assemblies"] = []  # the reports of the grading groups, in group order
    out["bodies"], out["first"] = [], []  # the clumps (docs "Clumps") in clump order, and each one's first disc id
    attempts = 0  # random placement attempts of the whole scene (MAX_PLACEMENT_ATTEMPTS)

    def add(x, y, radius, material, angle=0.0, vx=0.0, vy=0.0, spin=0.0, motion="free", final=None, steps=0,
            load=None, clump=-1):
        if motion == "fixed":
            vx = vy = spin = 0.0
        for key, val in (("x", x), ("y", y), ("radius", radius), ("angle", angle), ("vx", vx), ("vy", vy),
                         ("spin", spin), ("material", material_id[material]), ("driven", motion != "free"),
                         ("final", radius if final is None else final), ("steps", steps), ("load", load),
                         ("clump", clump)):
            out[key].append(val)

    def add_clump(body: dict, material: str) -> None:  # its members, in member order, from the body at t = 0
        places, velocities = member_rows(body["position"], body["angle"], body["velocity"], body["spin"],
                                         body["offsets"])
        out["first"].append(len(out["x"]))
        for (x, y), (vx, vy), r in zip(places, velocities, body["radius"]):
            add(x, y, float(r), material, body["angle"], vx, vy, body["spin"], clump=len(out["bodies"]))
        out["bodies"].append(body)

    for k, group in enumerate(spec["particles"]):
        path = f"particles[{k}]"
        kind = group["kind"]
        velocity = {key: group.get(key, 0.0) for key in GENERATED_VELOCITY}
        if kind == "list":
            for disc in group["discs"]:
                add(disc["x"], disc["y"], disc["radius"], disc["material"], disc["angle"], disc["vx"], disc["vy"],
                    disc["spin"], disc["motion"], load=disc.get("load"))
            continue
        if kind in CLUMP_KINDS:  # docs/model-decisions.md "Clumps", "Placement"
            density = spec["materials"][group["material"]]["density"]
            if kind == "clump":
                bodies = [explicit_clump(clump, density, spec["thickness"]) for clump in group["clumps"]]
            else:
                try:
                    bodies, attempts = random_clumps(group, np.array(out["x"], dtype=np.float64),
                                                     np.array(out["y"], dtype=np.float64),
                                                     np.array(out["radius"], dtype=np.float64), density,
                                                     spec["thickness"], attempts, MAX_PLACEMENT_ATTEMPTS, path)
                except ClumpError as error:
                    _fail(error.path, error.message)
            for body in bodies:
                add_clump(body, group["material"])
            continue
        if kind == "grading":  # docs/model-decisions.md "Graded assemblies"
            try:
                made = graded_assembly(group, np.array(out["x"], dtype=np.float64),
                                       np.array(out["y"], dtype=np.float64),
                                       np.array(out["radius"], dtype=np.float64), attempts)
            except PlacementError as error:
                _fail(path, f"grading placement failed: {error}")
            attempts = made["attempts"]
            steps = group.get("expansionSteps", 0) if group["porosity"] is not None else 0
            for x, y, start, final in zip(made["x"], made["y"], made["placement"], made["radius"]):
                add(float(x), float(y), float(start), group["material"], 0.0, velocity["vx"], velocity["vy"],
                    velocity["spin"], final=float(final), steps=steps)
            out["assemblies"].append({"group": k, **made["report"]})
            if len(made["radius"]) >= SPATIAL_ORDER_MIN_COUNT:
                spatial.append((len(out["x"]) - len(made["radius"]), len(made["radius"])))
            continue
        if kind == "random":
            box, (rmin, rmax) = group["box"], group["radius"]
            if box[2] - box[0] < 2 * rmax or box[3] - box[1] < 2 * rmax:
                _fail(_join(path, "box"), f"narrower than 2 rmax = {2 * rmax} (the largest disc does not fit)")
            try:
                xs, ys, rs, attempts = random_placement(
                    np.array(out["x"], dtype=np.float64), np.array(out["y"], dtype=np.float64),
                    np.array(out["radius"], dtype=np.float64), group["count"], group["seed"], box, rmin, rmax,
                    group["maxAttempts"], attempts)
            except PlacementError as error:
                _fail(path, f"random placement failed: {error}")
        else:
            packing = hexagonal_packing if kind == "hexagonal" else square_packing
            xs, ys = packing(group["origin"], group["rows"], group["columns"], group["radius"])
            rs = [group["radius"]] * len(xs)
        for x, y, r in zip(xs, ys, rs):
            add(float(x), float(y), float(r), group["material"], 0.0, velocity["vx"], velocity["vy"],
                velocity["spin"])
        if kind == "random" and len(xs) >= SPATIAL_ORDER_MIN_COUNT:
            spatial.append((len(out["x"]) - len(xs), len(xs)))
    for first, count in spatial:  # after every group's placement (the later groups saw the placed order)
        ids = range(first, first + count)
        # centres at t = 0 and true radii r ("final": r of a grading group's expansion, the radius otherwise)
        order = spatial_order([out["x"][i] for i in ids], [out["y"][i] for i in ids], [out["final"][i] for i in ids])
        for key in PER_DISC_KEYS:  # every per-disc property moves with its disc (r' in "radius", r in "final")
            values = out[key][first:first + count]
            out[key][first:first + count] = [values[k] for k in order]
    return out


def _measure_fields(circles: list[dict]) -> dict:
    if not circles:
        return {}
    return dict(measure_names=tuple(c["name"] for c in circles),
                measure_centre=np.array([c["centre"] for c in circles], dtype=np.float64).reshape(len(circles), 2),
                measure_radius=np.array([c["radius"] for c in circles], dtype=np.float64))


def _burgers_table(table: dict, names: tuple[str, ...]) -> np.ndarray | None:
    """(M, 8): normal K_m, C_m, K_k, C_k, then shear; NaN rows for materials without `burgers`; None if none has it."""
    if not any("burgers" in table[n] for n in names):
        return None
    rows = []
    for n in names:
        b = table[n].get("burgers")
        rows.append([np.nan] * 8 if b is None else [b[d][k] for d in ("normal", "shear") for k in BURGERS_KEYS])
    return np.array(rows, dtype=np.float64).reshape(len(names), 8)


def _contact_type_settings(types: dict) -> ContactTypes:
    def one(values: dict | None) -> ContactType:
        values = values or {}
        return ContactType(normal_stiffness=values.get("normalStiffness"), shear_stiffness=values.get("shearStiffness"),
                           friction=values.get("friction"), restitution=values.get("restitution"))
    return ContactTypes(disc_disc=one(types.get("discDisc")), disc_wall=one(types.get("discWall")))


def build_scene(spec: dict) -> Scene:
    """Build the Scene (constants and initial kinematics) from a validated spec; checks the time step once
    estimated. (A test that needs a state the loader refuses builds from a spec changed after validate_scene.)
    The scene's `scaling` is applied here, once, to the numbers read (`model_spec`): the step never sees it."""
    scaling = spec.get("scaling")
    spec = model_spec(spec)
    names = tuple(spec["materials"])
    material_id = {name: k for k, name in enumerate(names)}
    table = spec["materials"]
    materials = Materials(
        names=names,
        density=np.array([table[n]["density"] for n in names], dtype=np.float64),
        normal_stiffness=np.array([table[n].get("normalStiffness", np.nan) for n in names], dtype=np.float64),
        shear_stiffness=np.array([table[n].get("shearStiffness", np.nan) for n in names], dtype=np.float64),
        friction=np.array([table[n]["friction"] for n in names], dtype=np.float64),
        restitution=np.array([table[n]["restitution"] for n in names], dtype=np.float64),
        shear_modulus=np.array([table[n].get("shearModulus", np.nan) for n in names], dtype=np.float64),
        poisson_ratio=np.array([table[n].get("poissonRatio", np.nan) for n in names], dtype=np.float64),
        rolling_friction=np.array([table[n].get("rollingFriction", 0.0) for n in names], dtype=np.float64),
        burgers=_burgers_table(table, names),
        # contactModel.cohesion "constant" (docs/model-decisions.md "Cohesion"): each material's F_c (N), 0 without it
        cohesion=(np.array([table[n].get("cohesion", 0.0) for n in names], dtype=np.float64)
                  if spec["contactModel"].get("cohesion", "none") == "constant" else None),
    )
    discs = _disc_list(spec, material_id)
    radius = np.array(discs["radius"], dtype=np.float64)
    disc_material = np.array(discs["material"], dtype=np.int64)
    density = materials.density[disc_material]
    mass, inertia = mass_and_inertia(spec["massModel"], density, radius, spec["thickness"])
    driven = np.array(discs["driven"], dtype=bool)
    clumps = None
    if discs["bodies"]:  # docs/model-decisions.md "Clumps": a member's mass and inertia are its clump's
        clumps = make_clumps(discs["bodies"], discs["first"], len(radius))
        body = np.where(clumps.member, clumps.body, 0)
        mass = np.where(clumps.member, clumps.mass[body], mass)
        inertia = np.where(clumps.member, clumps.inertia[body], inertia)
    growth_steps = np.array(discs["steps"], dtype=np.int64)
    periodic = None
    if spec.get("periodic") is not None:  # docs/model-decisions.md "Periodic boundaries"
        _check_periodic(spec["periodic"],
                        np.column_stack([np.array(discs["x"], dtype=np.float64),
                                         np.array(discs["y"], dtype=np.float64)]).reshape(len(radius), 2),
                        radius, spec["neighbor"]["skin"])
        periodic = Periodic(x=spec["periodic"]["x"], y=spec["periodic"]["y"])
    load = None
    if any(value is not None for value in discs["load"]):  # docs "Bodies": a scene without loads has no load array
        load = np.array([value if value is not None else [0.0, 0.0] for value in discs["load"]],
                        dtype=np.float64).reshape(len(radius), 2)
    growth = None
    if growth_steps.any():  # a grading group with a target porosity: its discs grow during the run
        growth = Growth(start=radius.copy(), final=np.array(discs["final"], dtype=np.float64), steps=growth_steps,
                        density=density, ledger_start=int(growth_steps.max()))
    walls = spec["walls"]

    def wall_array(key):
        return np.array([w[key] for w in walls], dtype=np.float64).reshape(len(walls), 2)

    servo = np.array([("servo" in w) for w in walls], dtype=bool)

    def servo_array(key):
        return np.array([w["servo"][key] if "servo" in w else 0.0 for w in walls], dtype=np.float64)

    servo_fields = {}
    if servo.any():
        servo_fields = dict(wall_servo=servo, wall_servo_stress=servo_array("stress"),
                            wall_servo_gain=servo_array("gain"), wall_servo_max_speed=servo_array("maxSpeed"))
    ts = spec["timeStep"]
    run = spec["run"]
    rec = spec["record"]
    cm = spec["contactModel"]
    scene = Scene(
        name=spec["name"], description=spec["description"], mass_model=spec["massModel"],
        thickness=spec["thickness"], gravity=np.array(spec["gravity"], dtype=np.float64), materials=materials,
        normal=cm["normal"], tangential=cm["tangential"], damping=cm["damping"], local_damping=cm["localDamping"],
        rolling=cm["rolling"], cohesion=cm.get("cohesion", "none"),
        skin=spec["neighbor"]["skin"],
        radius=radius, mass=mass, inertia=inertia,
        inv_mass=np.where(driven, 0.0, 1.0 / mass), inv_inertia=np.where(driven, 0.0, 1.0 / inertia),
        disc_material=disc_material, driven=driven,
        wall_from0=wall_array("from"), wall_to0=wall_array("to"), wall_pivot0=wall_array("pivot"),
        wall_velocity=wall_array("velocity"), wall_spin=np.array([w["spin"] for w in walls], dtype=np.float64),
        wall_material=np.array([material_id[w["material"]] for w in walls], dtype=np.int64),
        position0=np.column_stack([np.array(discs["x"], dtype=np.float64),
                                   np.array(discs["y"], dtype=np.float64)]).reshape(len(radius), 2),
        angle0=np.array(discs["angle"], dtype=np.float64),
        velocity0=np.column_stack([np.array(discs["vx"], dtype=np.float64),
                                   np.array(discs["vy"], dtype=np.float64)]).reshape(len(radius), 2),
        spin0=np.array(discs["spin"], dtype=np.float64),
        time_step=TimeStepSettings(mode=ts["mode"], fraction=ts.get("fraction", 0.8), every=ts.get("every", 10),
                                   dt=ts.get("dt", 0.0), above_critical=ts.get("aboveCritical", "error")),
        run=RunSettings(until_equilibrium=run.get("untilEquilibrium", False),
                        steps=run["maxSteps"] if "maxSteps" in run else run["steps"],
                        ratio=run.get("ratio", 1e-5)),
        record=RecordSettings(every=rec["every"], particles=rec["particles"], energy=rec["energy"],
                              walls=rec["walls"]),
        dt_critical0=float("inf"),
        guards=GuardSettings(max_overlap=spec["guards"]["maxOverlap"], max_travel=spec["guards"]["maxTravel"],
                             warn_travel=spec["guards"]["warnTravel"], initial_overlap=spec["guards"]["initialOverlap"],
                             relax_iterations=spec["guards"]["relaxIterations"],
                             domain=spec["guards"]["domain"], outside=spec["guards"]["outside"]),
        contact_types=_contact_type_settings(spec.get("contactTypes", {})),
        **servo_fields,
        **_measure_fields(spec.get("measure", [])),
        growth=growth,
        assemblies=tuple(discs["assemblies"]),
        periodic=periodic,
        load=load,
        clumps=clumps,
        scaling=None if scaling is None else (float(scaling["mass"]), float(scaling["stiffness"])),
    )
    if clumps is not None:  # the members' state at t = 0 from their bodies', as every step sets it
        position0, angle0, velocity0, spin0 = member_state(
            clumps, ClumpState(clumps.position0, clumps.angle0, clumps.velocity0, clumps.spin0), scene.position0,
            scene.angle0, scene.velocity0, scene.spin0)
        scene = replace(scene, position0=position0, angle0=angle0, velocity0=velocity0, spin0=spin0)
    warnings = []
    if spec["guards"]["initialOverlap"] == "relax":
        # docs/model-decisions.md "Relaxing initial overlaps": before the bonds, the overlap listing and the first dt
        position0, report = relax_overlaps(scene)
        scene = replace(scene, position0=position0, relax=report)
        if report["remaining"]:
            warnings.append(f"guards.initialOverlap relax: {report['remaining']} overlap"
                            f"{'s' if report['remaining'] > 1 else ''} remain after {report['iterations']} "
                            f"iterations (guards.relaxIterations); the deepest is {report['after']:.3g} of the smaller "
                            f"radius (it was {report['before']:.3g})")
    contacts0 = find_contacts(scene, scene.position0, scene.wall_from0, scene.wall_to0)
    bond_specs = spec.get("bonds", [])
    stages = spec.get("stages", [])
    scene = replace(scene, stages=tuple(stages), wall_names=tuple(w.get("name") for w in walls),
                    bond_specs=tuple(bond_specs))
    for s, stage in enumerate(stages):  # what only the built scene tells: a load's disc is a free disc
        for j, entry in enumerate(stage.get("loads", [])):
            if entry["disc"] >= len(radius) or driven[entry["disc"]]:
                _fail(f"stages[{s}].loads[{j}].disc",
                      f"disc {entry['disc']} is not a free disc of the scene ({len(radius)} discs)")
    # a stage that makes the bonds (docs/model-decisions.md "Staged runs"): none at load (no disc is eligible)
    deferred = any(stage.get("bonds") == "make" for stage in stages)
    if bond_specs:  # made at load from the initial positions (docs/model-decisions.md "Bonds")
        try:
            # bonds join free discs only: never a driven disc, never a clump's member (none at load when a stage makes them)
            bonds = make_bonds(bond_specs, scene.position0, radius, ~scene.free | deferred, disc_material, names,
                               spec["thickness"], periodic=scene.periodic)
        except BondLimitError:
            _fail("bonds", f"more than {MAX_BONDS} bonds would be made (at most {MAX_BONDS})")
        scene = replace(scene, bonds=bonds)
        # the contact loop skips the intact contact bonds' pairs: the estimate sees them as bonds, not contacts
        bonded_contacts0 = find_contacts(scene, scene.position0, scene.wall_from0, scene.wall_to0,
                                         skip_pairs=contact_bond_keys(scene, initial_bond_state(bonds)))
        dt_critical = critical_time_step(scene, bonded_contacts0)
    else:
        dt_critical = critical_time_step(scene, contacts0)
    count, overlaps = _initial_overlaps(scene, contacts0)
    if count:
        listed = "; ".join(f"disc {i} and {p} by {f:.3g}" for i, p, f in overlaps[:5])
        message = f"{count} overlap{'s' if count > 1 else ''} at t = 0 (deepest, as a fraction of the smaller radius: {listed})"
        if spec["guards"]["initialOverlap"] == "error":
            _fail("particles", message + '; set guards.initialOverlap to "allow" to run anyway')
        if overlaps[0][2] > SHALLOW_OVERLAP and spec["guards"]["initialOverlap"] != "settled":
            warnings.append(message)  # "settled": a settled assembly's contacts, never warned of
    if ts["mode"] == "auto" and not math.isfinite(dt_critical):
        _fail("timeStep.mode", "auto needs at least one free disc or clump (the critical time step is infinite)")
    dt = ts["fraction"] * dt_critical if ts["mode"] == "auto" else ts["dt"]
    if not (dt >= MIN_TIME_STEP and math.isfinite(dt)):  # docs/scene-format.md "Physical bounds" (m / K underflows)
        _fail("timeStep", f"the time step would be {dt:.6g} s (dt_crit {dt_critical:.6g} s): at least "
                          f"{MIN_TIME_STEP} s and finite; the masses are too small for the stiffnesses (change the units)")
    if ts["mode"] == "fixed" and ts["dt"] > dt_critical:
        message = (f"dt = {ts['dt']:.6g} s exceeds the critical time step {dt_critical:.6g} s estimated at load")
        if ts["aboveCritical"] == "error":
            _fail("timeStep.dt", message + ' (set "aboveCritical": "warn" to run anyway)')
        warnings.append("timeStep.dt: " + message)
    return replace(scene, dt_critical0=dt_critical, warnings=tuple(warnings))


MAX_SCENE_BYTES = 128 * 1024 * 1024  # as the TypeScript loader


MAX_JSON_DEPTH = 64  # as the TypeScript loader: a scene is at most 6 deep
LONGEST_INTEGER = 4000  # digits: longer integer literals are read as floats (Python's int() stops at 4,300)
LONE_SURROGATE = re.compile(r"[\ud800-\udbff](?![\udc00-\udfff])|(?<![\ud800-\udbff])[\udc00-\udfff]")


def _unique_keys(pairs: list) -> dict:
    """json's object hook: a key given twice in one object, or the key "__proto__", is refused (json would keep
    the last one; a JavaScript object built from it would drop "__proto__")."""
    seen = {}
    for key, value in pairs:
        if key == "__proto__":
            raise SceneError(f"{key}: a reserved name (__proto__, constructor, prototype)")
        if key in seen:
            raise SceneError(f"{key}: duplicate key \"{key}\" (a key is given once per object)")
        seen[key] = value
    return seen


def _check_strings(value: Any) -> None:
    """No string (key or value) holds a lone surrogate, nothing is nested more than MAX_JSON_DEPTH deep."""
    stack = [(value, "", 1)]
    while stack:
        item, path, depth = stack.pop()
        if isinstance(item, (dict, list)) and depth > MAX_JSON_DEPTH:
            raise SceneError(f"(scene): nested more than {MAX_JSON_DEPTH} deep")
        if isinstance(item, str) and LONE_SURROGATE.search(item):
            raise SceneError(f"{path or '(scene)'}: a string holding a lone surrogate (\\ud800-\\udfff without its "
                             "pair) is not Unicode text")
        if isinstance(item, dict):
            for key, child in item.items():
                if LONE_SURROGATE.search(key):
                    raise SceneError(f"{path or '(scene)'}: a key holding a lone surrogate is not Unicode text")
                stack.append((child, _join(path, key), depth + 1))
        elif isinstance(item, list):
            stack.extend((child, f"{path}.{k}" if path else str(k), depth + 1) for k, child in enumerate(item))


def parse_scene_text(text: str) -> Any:
    """JSON text -> a value, refusing what json.loads lets through (docs/scene-format.md, top): duplicate keys,
    "__proto__", lone surrogates, nesting deeper than 64; an integer literal too long for int() is a float (inf
    once past 1e308, refused as non-finite)."""
    if len(text) > MAX_SCENE_BYTES:
        raise SceneError(f"(scene): {len(text)} characters, more than the cap of {MAX_SCENE_BYTES}")
    try:
        value = json.loads(text, object_pairs_hook=_unique_keys,
                           parse_int=lambda digits: int(digits) if len(digits) <= LONGEST_INTEGER else float(digits))
    except json.JSONDecodeError as error:
        raise SceneError(f"(scene): invalid JSON: {error}") from None
    except RecursionError:
        raise SceneError(f"(scene): nested more than {MAX_JSON_DEPTH} deep") from None
    _check_strings(value)
    return value


def read_scene(source: str | Path | Any) -> dict:
    """Read and validate a scene from a file path (str or Path) or an already parsed JSON value: the checked spec
    with every default filled in; raises SceneError when it is invalid (including unreadable, oversize or
    non-UTF-8 files)."""
    if isinstance(source, (str, Path)):
        path = Path(source)
        try:
            if path.stat().st_size > MAX_SCENE_BYTES:
                raise SceneError(f"(scene): {path} is larger than the cap of {MAX_SCENE_BYTES} bytes")
            data = path.read_bytes()
        except OSError as error:
            raise SceneError(f"(scene): cannot read {source}: {error.strerror}") from None
        except ValueError as error:  # e.g. a NUL byte in the path
            raise SceneError(f"(scene): not a usable file name: {error}") from None
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as error:
            bad = data[error.start]
            raise SceneError(f"(scene): not UTF-8: invalid byte 0x{bad:02x} at byte offset {error.start}") from None
        raw = parse_scene_text(text.removeprefix("\ufeff"))
    else:
        raw = source
    return validate_scene(raw)


def load_scene(source: str | Path | Any) -> Scene:
    """read_scene, then build_scene."""
    return build_scene(read_scene(source))
