"""Scene files (docs/scene-format.md, version 1): parse, validate, apply defaults, build the Scene.

Every object is strict (an unknown key is an error), every number finite; an invalid file raises `SceneError`
whose message starts with the path of the offending field, e.g. `materials.glass.density: must be > 0`.
The checks are written from scene-format.md, each with its own message; the engine's JSON Schema
(public/scene.schema.json, the `jsonschema` package) is the last gate, and the physical bounds
(reference/bounds.py) are checked before anything is built, so both loaders refuse the same files.
"""
from __future__ import annotations

import json
import math
import re
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from .assemblies import (SPATIAL_ORDER_MIN_COUNT, PlacementError, graded_assembly, grading_bin_caps,
                         hexagonal_packing, random_placement, spatial_order, square_packing)
from .bounds import MIN_TIME_STEP, BoundError, check_physical_bounds
from .bonds import MAX_BONDS, BondLimitError, initial_bond_state, contact_bond_keys, make_bonds
from .contacts import find_contacts
from .laws import mass_and_inertia
from .relax import relax_overlaps
from .state import (BURGERS_KEYS, ContactType, ContactTypes, GuardSettings, Growth, Materials, Periodic,
                    RecordSettings, RunSettings, Scene, TimeStepSettings)
from .timestep import critical_time_step

MAX_PARTICLES = 1_000_000
MAX_WALLS = 10_000
MAX_RUN_STEPS = 1_000_000_000
MATERIAL_NAME = re.compile(r"[A-Za-z0-9_-]{1,64}")
RESERVED_NAMES = ("__proto__", "constructor", "prototype")
MAX_MAGNITUDE = 1e100
MIN_POSITIVE = 1e-100
MIN_WALL_LENGTH = 1e-40  # its squared length stays a normal float64
MAX_BOND_SPECS = 100  # public/scene.schema.json: bonds maxItems
MAX_BOND_MATERIALS = 1000  # and bonds[k].materials maxItems
MAX_CIRCLES = 100  # docs/model-decisions.md "Measurement circles": at most 100
MAX_RELAX_ITERATIONS = 1_000_000  # public/scene.schema.json: guards.relaxIterations maximum


class SceneError(ValueError):
    """An invalid scene file; the message names the field path."""


# ---------------------------------------------------------------- primitive checks

def _fail(path: str, message: str):
    raise SceneError(f"{path or '(scene)'}: {message}")


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _object(value, path: str, required: tuple[str, ...], optional: tuple[str, ...]) -> dict:
    if not isinstance(value, dict):
        _fail(path, "must be an object")
    allowed = set(required) | set(optional)
    for key in value:
        if key not in allowed:
            _fail(_join(path, key), "unknown key")
    for key in required:
        if key not in value:
            _fail(_join(path, key), "is required")
    return value


def _number(value, path: str, *, gt=None, ge=None, lt=None, le=None) -> float:
    if not _is_number(value):
        _fail(path, "must be a number")
    try:
        number = float(value)
    except OverflowError:
        _fail(path, "must be a finite number")
    if not math.isfinite(number):
        _fail(path, "must be a finite number")
    # Magnitudes within 1e100 and positive sizes at least 1e-100 (docs/scene-format.md): products and squares of
    # valid numbers then stay finite and normal in float64.
    if abs(number) > MAX_MAGNITUDE:
        _fail(path, f"must be within +-{MAX_MAGNITUDE:g}")
    if gt == 0 and 0 < number < MIN_POSITIVE:
        _fail(path, f"must be >= {MIN_POSITIVE:g}")
    if gt is not None and not number > gt:
        _fail(path, f"must be > {gt}")
    if ge is not None and not number >= ge:
        _fail(path, f"must be >= {ge}")
    if lt is not None and not number < lt:
        _fail(path, f"must be < {lt}")
    if le is not None and not number <= le:
        _fail(path, f"must be <= {le}")
    return number


def _integer(value, path: str, *, ge=None, le=None) -> int:
    number = _number(value, path)
    if number != math.floor(number):
        _fail(path, "must be an integer")
    integer = int(value) if isinstance(value, int) else int(number)
    if ge is not None and integer < ge:
        _fail(path, f"must be >= {ge}")
    if le is not None and integer > le:
        _fail(path, f"must be <= {le}")
    return integer


def _string(value, path: str, *, min_length=0, max_length=None) -> str:
    if not isinstance(value, str):
        _fail(path, "must be a string")
    if len(value) < min_length:
        _fail(path, f"must have at least {min_length} character(s)")
    if max_length is not None and len(value) > max_length:
        _fail(path, f"must have at most {max_length} characters")
    return value


def _choice(value, path: str, options: tuple[str, ...]) -> str:
    if not isinstance(value, str) or value not in options:
        _fail(path, "must be one of " + ", ".join(json.dumps(o) for o in options))
    return value


def _boolean(value, path: str) -> bool:
    if not isinstance(value, bool):
        _fail(path, "must be true or false")
    return value


def _numbers(value, path: str, length: int) -> list[float]:
    if not isinstance(value, list) or len(value) != length:
        _fail(path, f"must be an array of {length} numbers")
    return [_number(item, f"{path}[{k}]") for k, item in enumerate(value)]


def _array(value, path: str, *, min_items=0) -> list:
    if not isinstance(value, list):
        _fail(path, "must be an array")
    if len(value) < min_items:
        _fail(path, f"must have at least {min_items} item(s)")
    return value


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

TOP_REQUIRED = ("version", "name", "materials", "particles")
TOP_OPTIONAL = ("description", "massModel", "thickness", "gravity", "contactModel", "contactTypes", "walls",
                "neighbor", "guards", "timeStep", "run", "record", "bonds", "measure", "periodic", "profiles", "view")
# Required material keys per normal law (docs/scene-format.md "Material"); the other law's keys are optional
# (checked when given, not used).
MATERIAL_REQUIRED = {
    "linear": ("density", "normalStiffness", "shearStiffness", "friction"),
    "hertz": ("density", "shearModulus", "poissonRatio", "friction"),
}
MATERIAL_KEYS = ("density", "normalStiffness", "shearStiffness", "friction", "restitution", "shearModulus",
                 "poissonRatio", "rollingFriction", "burgers")
GENERATED_VELOCITY = ("vx", "vy", "spin")


def _material(value, path: str, normal: str) -> dict:
    """A material for the scene's normal law ("linear" | "hertz"). The other law's keys are optional: checked when
    given (same bounds), not used, and left out of the result when absent."""
    required = MATERIAL_REQUIRED[normal]
    _object(value, path, required, tuple(k for k in MATERIAL_KEYS if k not in required))
    out = {"density": _number(value["density"], _join(path, "density"), gt=0)}
    for key in ("normalStiffness", "shearStiffness"):
        if key in value:
            out[key] = _number(value[key], _join(path, key), gt=0)
    out["friction"] = _number(value["friction"], _join(path, "friction"), ge=0)
    out["restitution"] = _restitution(value.get("restitution", 1), _join(path, "restitution"))
    out["rollingFriction"] = _number(value.get("rollingFriction", 0), _join(path, "rollingFriction"), ge=0)
    if "shearModulus" in value:
        out["shearModulus"] = _number(value["shearModulus"], _join(path, "shearModulus"), gt=0)
    if "poissonRatio" in value:
        nu = _number(value["poissonRatio"], _join(path, "poissonRatio"))
        if not (0 <= nu < 0.5):
            _fail(_join(path, "poissonRatio"), "must be in [0, 0.5)")
        out["poissonRatio"] = nu
    if "burgers" in value:
        out["burgers"] = _burgers(value["burgers"], _join(path, "burgers"), normal)
    return out


def _burgers(value, path: str, normal: str) -> dict:
    """A material's Burgers contact (docs/model-decisions.md "Burgers contacts"): { normal: B, shear: B }, B the four
    values K_m, C_m, K_k, C_k, all > 0 (and within the magnitude bound); only with the linear normal law."""
    if normal != "linear":
        _fail(path, 'Burgers contacts need contactModel.normal "linear"')
    _object(value, path, ("normal", "shear"), ())
    out = {}
    for direction in ("normal", "shear"):
        direction_path = _join(path, direction)
        element = _object(value[direction], direction_path, BURGERS_KEYS, ())
        out[direction] = {key: _number(element[key], _join(direction_path, key), gt=0) for key in BURGERS_KEYS}
    return out


CONTACT_TYPE_KEYS = ("normalStiffness", "shearStiffness", "friction", "restitution")


def _contact_types(value, path: str, normal: str) -> dict:
    """`contactTypes` (docs/model-decisions.md "Contacts", "Per contact type"): optional `discDisc`, `discWall`, each
    with optional normalStiffness, shearStiffness (N/m, > 0; refused with the Hertz law), friction (>= 0),
    restitution ((0, 1])."""
    _object(value, path, (), ("discDisc", "discWall"))
    out = {}
    for kind in ("discDisc", "discWall"):
        if kind not in value:
            continue
        kind_path = _join(path, kind)
        given = _object(value[kind], kind_path, (), CONTACT_TYPE_KEYS)
        values = {}
        for key in ("normalStiffness", "shearStiffness"):
            if key in given:
                if normal != "linear":
                    _fail(_join(kind_path, key), 'a stiffness per contact type needs contactModel.normal "linear"')
                values[key] = _number(given[key], _join(kind_path, key), gt=0)
        if "friction" in given:
            values["friction"] = _number(given["friction"], _join(kind_path, "friction"), ge=0)
        if "restitution" in given:
            values["restitution"] = _restitution(given["restitution"], _join(kind_path, "restitution"))
        out[kind] = values
    return out


def _restitution(value, path: str) -> float:
    number = _number(value, path)
    if not (0 < number <= 1):
        _fail(path, "must be in (0, 1]")
    return number


def _material_ref(value, path: str, materials: dict) -> str:
    name = _string(value, path)
    if name not in materials:
        _fail(path, f"unknown material {json.dumps(name)}")
    return name


def _contact_model(value, path: str) -> dict:
    _object(value, path, (), ("normal", "tangential", "damping", "localDamping", "rolling"))
    local = _number(value.get("localDamping", 0), _join(path, "localDamping"))
    if not (0 <= local < 1):
        _fail(_join(path, "localDamping"), "must be in [0, 1)")
    out = {
        "normal": _choice(value.get("normal", "linear"), _join(path, "normal"), ("linear", "hertz")),
        "tangential": _choice(value.get("tangential", "none"), _join(path, "tangential"), ("none", "coulomb")),
        "damping": _choice(value.get("damping", "none"), _join(path, "damping"), ("none", "viscous")),
        "localDamping": local,
        "rolling": _choice(value.get("rolling", "none"), _join(path, "rolling"), ("none", "linear")),
    }
    # rolling resistance takes its stiffness from the shear spring (docs/model-decisions.md "Rolling resistance")
    if out["rolling"] == "linear" and out["tangential"] != "coulomb":
        _fail(_join(path, "rolling"), '"linear" needs tangential: "coulomb" (its stiffness is K_s Rbar^2)')
    return out


def _group_velocity(group: dict, path: str) -> dict:
    return {key: _number(group.get(key, 0), _join(path, key)) for key in GENERATED_VELOCITY}


def _group(value, path: str, materials: dict) -> dict:
    if not isinstance(value, dict):
        _fail(path, "must be an object")
    if "kind" not in value:
        _fail(_join(path, "kind"), "is required")
    kind = _choice(value["kind"], _join(path, "kind"), ("list", "random", "grading", "hexagonal", "square"))
    if kind == "grading":
        return _grading(value, path, materials)
    if kind == "list":
        _object(value, path, ("kind", "material", "discs"), ())
        material = _material_ref(value["material"], _join(path, "material"), materials)
        discs = _array(value["discs"], _join(path, "discs"))
        return {"kind": kind, "material": material,
                "discs": [_list_disc(d, f"{path}.discs[{k}]", materials, material) for k, d in enumerate(discs)]}
    if kind == "random":
        _object(value, path, ("kind", "material", "count", "seed", "box", "radius"),
                ("maxAttempts",) + GENERATED_VELOCITY)
        box = _numbers(value["box"], _join(path, "box"), 4)
        if not box[0] < box[2]:
            _fail(_join(path, "box"), "xmin must be < xmax")
        if not box[1] < box[3]:
            _fail(_join(path, "box"), "ymin must be < ymax")
        radius = _numbers(value["radius"], _join(path, "radius"), 2)
        if not radius[0] > 0:
            _fail(_join(path, "radius") + "[0]", "must be > 0")
        if not radius[0] <= radius[1]:
            _fail(_join(path, "radius"), "rmin must be <= rmax")
        return {"kind": kind,
                "material": _material_ref(value["material"], _join(path, "material"), materials),
                "count": _integer(value["count"], _join(path, "count"), ge=1),
                "seed": _integer(value["seed"], _join(path, "seed"), ge=0, le=2 ** 32 - 1),
                "box": box, "radius": radius,
                "maxAttempts": _integer(value.get("maxAttempts", 10_000), _join(path, "maxAttempts"), ge=1),
                **_group_velocity(value, path)}
    _object(value, path, ("kind", "material", "origin", "rows", "columns", "radius"), GENERATED_VELOCITY)
    return {"kind": kind,
            "material": _material_ref(value["material"], _join(path, "material"), materials),
            "origin": _numbers(value["origin"], _join(path, "origin"), 2),
            "rows": _integer(value["rows"], _join(path, "rows"), ge=1),
            "columns": _integer(value["columns"], _join(path, "columns"), ge=1),
            "radius": _number(value["radius"], _join(path, "radius"), gt=0),
            **_group_velocity(value, path)}


MAX_CURVE_POINTS = 100  # public/scene.schema.json: curve maxItems (the docs set no limit)
MAX_EXPANSION_STEPS = 10_000_000  # public/scene.schema.json: expansionSteps maximum
MAX_GRADING_ATTEMPTS = 1_000_000  # public/scene.schema.json: maxAttempts maximum


def _grading(value, path: str, materials: dict) -> dict:
    """A graded assembly (docs/model-decisions.md "Graded assemblies"): a sieve curve of diameters d_k (m, > 0,
    strictly ascending, K >= 2) against percent passing P_k (in [0, 100], non-decreasing, P_1 = 0, P_K = 100);
    porosity n_t and placementPorosity n_p in (0, 1); expansionSteps only with a porosity. Its `count` is the upper
    bound sum_k floor(T_k / (pi a^2/4) + 1/2) the particle cap is checked against before any draw."""
    _object(value, path, ("kind", "material", "seed", "box", "curve"),
            ("porosity", "placementPorosity", "expansionSteps", "maxAttempts") + GENERATED_VELOCITY)
    material = _material_ref(value["material"], _join(path, "material"), materials)
    seed = _integer(value["seed"], _join(path, "seed"), ge=0, le=2 ** 32 - 1)
    box = _numbers(value["box"], _join(path, "box"), 4)
    if not box[0] < box[2]:
        _fail(_join(path, "box"), "xmin must be < xmax")
    if not box[1] < box[3]:
        _fail(_join(path, "box"), "ymin must be < ymax")
    curve_path = _join(path, "curve")
    points = _array(value["curve"], curve_path, min_items=2)
    if len(points) > MAX_CURVE_POINTS:
        _fail(curve_path, f"at most {MAX_CURVE_POINTS} points (got {len(points)})")
    curve = []
    for k, point in enumerate(points):
        point_path = f"{curve_path}[{k}]"
        if not isinstance(point, list) or len(point) != 2:
            _fail(point_path, "must be an array of 2 numbers [diameter (m), percent passing]")
        size = _number(point[0], f"{point_path}[0]", gt=0)
        passing = _number(point[1], f"{point_path}[1]", ge=0, le=100)
        if curve and not size > curve[-1][0]:
            _fail(f"{point_path}[0]", "sieve sizes must ascend strictly")
        if curve and passing < curve[-1][1]:
            _fail(f"{point_path}[1]", "percent passing must not decrease")
        curve.append([size, passing])
    if curve[0][1] != 0:
        _fail(f"{curve_path}[0][1]", "the smallest size must pass 0 %")
    if curve[-1][1] != 100:
        _fail(f"{curve_path}[{len(curve) - 1}][1]", "the largest size must pass 100 %")
    largest = curve[-1][0]
    if box[2] - box[0] < largest or box[3] - box[1] < largest:
        # (a reading of ours, as random placement's 2 rmax rule: the largest disc must fit in the box)
        _fail(_join(path, "box"), f"narrower than the largest sieve size {largest} m (the largest disc does not fit)")

    def fraction(key):
        number = _number(value[key], _join(path, key))
        if not (0 < number < 1):
            _fail(_join(path, key), "must be in (0, 1)")
        return number

    porosity = fraction("porosity") if "porosity" in value else None
    placement = fraction("placementPorosity") if "placementPorosity" in value else 0.75
    group = {"kind": "grading", "material": material, "seed": seed, "box": box, "curve": curve,
             "porosity": porosity, "placementPorosity": placement,
             "maxAttempts": _integer(value.get("maxAttempts", 10_000), _join(path, "maxAttempts"), ge=1,
                                     le=MAX_GRADING_ATTEMPTS),
             **_group_velocity(value, path)}
    if "expansionSteps" in value:
        if porosity is None:
            _fail(_join(path, "expansionSteps"), "only with a target porosity (without one the discs are placed at "
                                                 "their true size)")
        group["expansionSteps"] = _integer(value["expansionSteps"], _join(path, "expansionSteps"), ge=1,
                                           le=MAX_EXPANSION_STEPS)
    elif porosity is not None:
        group["expansionSteps"] = 2000
    box_area = (box[2] - box[0]) * (box[3] - box[1])
    solid = (1.0 - (porosity if porosity is not None else placement)) * box_area
    bound = 0.0
    for _, _, _, cap in grading_bin_caps(curve, solid):
        bound += cap  # a float: an absurd scene gives inf or a huge number, refused by the caller
    group["count"] = bound
    return group


def _list_disc(value, path: str, materials: dict, group_material: str) -> dict:
    _object(value, path, ("x", "y", "radius"), ("angle", "vx", "vy", "spin", "motion", "material", "load"))
    material = group_material
    if "material" in value:
        material = _material_ref(value["material"], _join(path, "material"), materials)
    disc = {
        "x": _number(value["x"], _join(path, "x")),
        "y": _number(value["y"], _join(path, "y")),
        "radius": _number(value["radius"], _join(path, "radius"), gt=0),
        "angle": _number(value.get("angle", 0), _join(path, "angle")),
        "vx": _number(value.get("vx", 0), _join(path, "vx")),
        "vy": _number(value.get("vy", 0), _join(path, "vy")),
        "spin": _number(value.get("spin", 0), _join(path, "spin")),
        "motion": _choice(value.get("motion", "free"), _join(path, "motion"), ("free", "fixed", "prescribed")),
        "material": material,
    }
    if "load" in value:  # docs/model-decisions.md "Bodies": [F_x, F_y] (N), a constant force on a free disc
        disc["load"] = _numbers(value["load"], _join(path, "load"), 2)
        if disc["motion"] != "free":
            _fail(_join(path, "load"), "a driven disc may not carry a load")
    return disc


def _wall(value, path: str, materials: dict) -> dict:
    _object(value, path, ("from", "to", "material"), ("velocity", "spin", "pivot", "servo"))
    start = _numbers(value["from"], _join(path, "from"), 2)
    end = _numbers(value["to"], _join(path, "to"), 2)
    if start == end or math.hypot(end[0] - start[0], end[1] - start[1]) < MIN_WALL_LENGTH:
        _fail(path, f"zero-length wall: from and to must be distinct points at least {MIN_WALL_LENGTH:g} m apart")
    wall = {
        "from": start, "to": end,
        "material": _material_ref(value["material"], _join(path, "material"), materials),
        "velocity": _numbers(value.get("velocity", [0, 0]), _join(path, "velocity"), 2),
        "spin": _number(value.get("spin", 0), _join(path, "spin")),
    }
    if "pivot" in value:
        wall["pivot"] = _numbers(value["pivot"], _join(path, "pivot"), 2)
    else:
        wall["pivot"] = [(start[0] + end[0]) / 2.0, (start[1] + end[1]) / 2.0]
    if "servo" in value:  # docs/model-decisions.md "Servo-controlled walls"
        servo_path = _join(path, "servo")
        servo = _object(value["servo"], servo_path, ("stress", "gain", "maxSpeed"), ())
        wall["servo"] = {key: _number(servo[key], _join(servo_path, key), gt=0)
                         for key in ("stress", "gain", "maxSpeed")}
        if wall["spin"] != 0:
            _fail(_join(path, "spin"), "a servo wall may not spin (spin must be 0)")
    return wall


def _time_step(value, path: str) -> dict:
    if not isinstance(value, dict):
        _fail(path, "must be an object")
    if "mode" not in value:
        _fail(_join(path, "mode"), "is required")
    mode = _choice(value["mode"], _join(path, "mode"), ("auto", "fixed"))
    if mode == "auto":
        _object(value, path, ("mode",), ("fraction", "every"))
        fraction = _number(value.get("fraction", 0.8), _join(path, "fraction"))
        if not (0 < fraction <= 1):
            _fail(_join(path, "fraction"), "must be in (0, 1]")
        return {"mode": mode, "fraction": fraction,
                "every": _integer(value.get("every", 10), _join(path, "every"), ge=1)}
    _object(value, path, ("mode", "dt"), ("aboveCritical",))
    return {"mode": mode, "dt": _number(value["dt"], _join(path, "dt"), gt=0),
            "aboveCritical": _choice(value.get("aboveCritical", "error"), _join(path, "aboveCritical"),
                                     ("error", "warn"))}


def _run(value, path: str) -> dict:
    if not isinstance(value, dict):
        _fail(path, "must be an object")
    if "untilEquilibrium" in value:
        _object(value, path, ("untilEquilibrium", "maxSteps"), ("ratio",))
        if value["untilEquilibrium"] is not True:
            _fail(_join(path, "untilEquilibrium"), "must be true")
        return {"untilEquilibrium": True,
                "ratio": _number(value.get("ratio", 1e-5), _join(path, "ratio"), gt=0),
                "maxSteps": _integer(value["maxSteps"], _join(path, "maxSteps"), ge=1, le=MAX_RUN_STEPS)}
    if "steps" not in value:
        _fail(path, "must be { steps } or { untilEquilibrium, ratio, maxSteps }")
    _object(value, path, ("steps",), ())
    return {"steps": _integer(value["steps"], _join(path, "steps"), ge=1, le=MAX_RUN_STEPS)}


def _record(value, path: str) -> dict:
    _object(value, path, (), ("every", "particles", "energy", "walls"))
    return {"every": _integer(value.get("every", 100), _join(path, "every"), ge=1),
            "particles": _boolean(value.get("particles", True), _join(path, "particles")),
            "energy": _boolean(value.get("energy", True), _join(path, "energy")),
            "walls": _boolean(value.get("walls", True), _join(path, "walls"))}


def _group_size(group: dict) -> float:
    """The group's disc count; for a grading group the upper bound of its count (docs "Graded assemblies")."""
    if group["kind"] == "list":
        return len(group["discs"])
    if group["kind"] in ("random", "grading"):
        return group["count"]
    return group["rows"] * group["columns"]


SCHEMA_FILE = Path(__file__).resolve().parents[1] / "public" / "scene.schema.json"
_validator = None


def _schema_validator():
    """The engine's JSON Schema (generated from its zod schema by `npm run schema`): one refusal rule per field."""
    global _validator  # noqa: PLW0603 (read once: the file does not change while the program runs)
    if _validator is None:
        import jsonschema  # noqa: PLC0415 (only the loader needs it)

        schema = json.loads(SCHEMA_FILE.read_text(encoding="utf-8"))
        _validator = jsonschema.validators.validator_for(schema)(schema)
    return _validator


def _schema_path(error) -> str:
    return ".".join(str(p) for p in error.absolute_path)


def check_schema(raw: Any) -> None:
    """Refuse what public/scene.schema.json refuses, naming the field of the most relevant error (for a value that
    matches none of a union's forms: the form it came nearest to, as the TypeScript loader does)."""
    import jsonschema  # noqa: PLC0415

    error = jsonschema.exceptions.best_match(_schema_validator().iter_errors(raw))
    while error is not None and error.context:  # a union: the branch whose discriminant matched, else the nearest
        branches: dict = {}
        for inner in error.context:
            branches.setdefault(inner.relative_schema_path[0], []).append(inner)
        matched = [b for b in branches.values() if not any(e.validator == "const" for e in b)]
        error = jsonschema.exceptions.best_match(min(matched or list(branches.values()), key=len))
    if error is not None:
        _fail(_schema_path(error), error.message)


def validate_scene(raw: Any) -> dict:
    """Check a parsed scene file and return it with every default filled in (a plain dict). The checks below,
    written from scene-format.md, give each field's message; the JSON Schema is the last gate, so that the
    reference refuses every file the TypeScript loader's schema refuses (one refusal rule for both)."""
    bad = _first_non_finite(raw, "")
    if bad is not None:
        _fail(bad, "must be a finite number")
    _object(raw, "", TOP_REQUIRED, TOP_OPTIONAL)
    if not _is_number(raw["version"]) or raw["version"] != 1:
        _fail("version", "unknown version (only 1 is supported)")
    spec: dict[str, Any] = {"version": 1}
    spec["name"] = _string(raw["name"], "name", min_length=1, max_length=200)
    spec["description"] = _string(raw.get("description", ""), "description", max_length=5000)
    spec["massModel"] = _choice(raw.get("massModel", "disc"), "massModel", ("disc", "sphere"))
    spec["thickness"] = _number(raw.get("thickness", 1), "thickness", gt=0)
    spec["gravity"] = _numbers(raw.get("gravity", [0, -9.81]), "gravity", 2)

    # the contact model first: it decides which material keys are required
    spec["contactModel"] = _contact_model(raw.get("contactModel", {}), "contactModel")
    normal = spec["contactModel"]["normal"]

    materials_raw = raw["materials"]
    if not isinstance(materials_raw, dict):
        _fail("materials", "must be an object of name -> material")
    if len(materials_raw) < 1:
        _fail("materials", "must have at least one material")
    materials = {}
    for name, material in materials_raw.items():
        if not MATERIAL_NAME.fullmatch(name):
            _fail(_join("materials", name), "name must be 1-64 characters of [A-Za-z0-9_-]")
        if name in RESERVED_NAMES:
            _fail(_join("materials", name), "a reserved name (__proto__, constructor, prototype)")
        materials[name] = _material(material, _join("materials", name), normal)
    spec["materials"] = materials
    spec["contactTypes"] = _contact_types(raw.get("contactTypes", {}), "contactTypes", normal)

    groups = _array(raw["particles"], "particles", min_items=1)
    total = 0
    checked = []
    for k, group in enumerate(groups):
        checked.append(_group(group, f"particles[{k}]", materials))
        total += _group_size(checked[-1])
        if not total <= MAX_PARTICLES:  # (a grading group's bound may be inf)
            _fail("particles", f"at most {MAX_PARTICLES} particles in a scene (got {total:.17g} or more)")
    spec["particles"] = checked

    walls = _array(raw.get("walls", []), "walls")
    if len(walls) > MAX_WALLS:
        _fail("walls", f"at most {MAX_WALLS} walls in a scene (got {len(walls)})")
    spec["walls"] = [_wall(w, f"walls[{k}]", materials) for k, w in enumerate(walls)]
    seen: dict[tuple, int] = {}
    for k, w in enumerate(spec["walls"]):
        ends = tuple(sorted([tuple(w["from"]), tuple(w["to"])]))
        if ends in seen:
            _fail(f"walls[{k}]", f"the same segment as walls[{seen[ends]}]")
        seen[ends] = k

    neighbor = _object(raw.get("neighbor", {}), "neighbor", (), ("skin",))
    spec["neighbor"] = {"skin": _number(neighbor.get("skin", 0), "neighbor.skin", ge=0)}
    spec["guards"] = _guards(raw.get("guards", {}), "guards")
    spec["timeStep"] = _time_step(raw.get("timeStep", {"mode": "auto", "fraction": 0.8}), "timeStep")
    spec["run"] = _run(raw.get("run", {"steps": 1000}), "run")
    spec["record"] = _record(raw.get("record", {"every": 100}), "record")
    spec["bonds"] = _bonds(raw.get("bonds", []), "bonds", materials, spec)
    spec["measure"] = _measure(raw.get("measure", []), "measure")
    spec["periodic"] = _periodic(raw["periodic"], "periodic", spec) if "periodic" in raw else None
    _profiles(raw.get("profiles", []), "profiles", {c["name"] for c in spec["measure"]})
    if "view" in raw:
        _view(raw["view"], "view")
    check_schema(raw)
    return spec


def _view(value, path: str) -> None:
    """Presentation only (how the page opens the scene; no physics): checked like every key, then not used.
    { speed?: "realtime" | "slow" | "slower" | "fast" }."""
    _object(value, path, (), ("speed",))
    if "speed" in value and value["speed"] not in ("realtime", "slow", "slower", "fast"):
        _fail(_join(path, "speed"), 'must be "realtime", "slow", "slower" or "fast"')


def _profiles(value, path: str, circles: set[str]) -> None:
    """Presentation only (the page plots them; no physics): checked like every key, then not used. At most 10 of
    { name, stress?: xx | yy | xy, surface, points: [[circle name, ...], ...], reference?: { label, values } }."""
    items = _array(value, path)
    if len(items) > 10:
        _fail(path, f"at most 10 profiles (got {len(items)})")
    for k, item in enumerate(items):
        at = f"{path}[{k}]"
        _object(item, at, ("name", "surface", "points"), ("stress", "reference"))
        _string(item["name"], _join(at, "name"), min_length=1, max_length=100)
        if item.get("stress", "yy") not in ("xx", "yy", "xy"):
            _fail(_join(at, "stress"), 'must be "xx", "yy" or "xy"')
        _number(item["surface"], _join(at, "surface"))
        points = _array(item["points"], _join(at, "points"))
        if not 2 <= len(points) <= 100:
            _fail(_join(at, "points"), "2 to 100 points")
        for j, names in enumerate(points):
            names = _array(names, f"{_join(at, 'points')}[{j}]")
            if not 1 <= len(names) <= 20:
                _fail(f"{_join(at, 'points')}[{j}]", "1 to 20 circle names")
            for c, name in enumerate(names):
                if _string(name, f"{_join(at, 'points')}[{j}][{c}]") not in circles:
                    _fail(f"{_join(at, 'points')}[{j}][{c}]", f'no measurement circle named "{name}"')
        if "reference" in item:
            ref = _object(item["reference"], _join(at, "reference"), ("label", "values"), ())
            _string(ref["label"], _join(at, "reference.label"), min_length=1, max_length=100)
            values = _array(ref["values"], _join(at, "reference.values"))
            for j, v in enumerate(values):
                _number(v, f"{_join(at, 'reference.values')}[{j}]")
            if len(values) != len(points):
                _fail(_join(at, "reference.values"), f"one value per point: {len(points)}, not {len(values)}")


def _periodic(value, path: str, spec: dict) -> dict:
    """`periodic: { "x"?: [x0, x1], "y"?: [y0, y1] }` (docs/model-decisions.md "Periodic boundaries"): x1 > x0 (path
    periodic.x / periodic.y); refused with guards.outside "remove", with grading groups, and with guards.domain when a
    direction is periodic (path periodic). The checks that need the discs (centres inside [x0, x1), L >= 3 (2 R_max +
    skin)) are made by build_scene (`_check_periodic`)."""
    _object(value, path, (), ("x", "y"))
    out = {"x": None, "y": None}
    for axis in ("x", "y"):
        if axis in value:
            axis_path = _join(path, axis)
            lo, hi = _numbers(value[axis], axis_path, 2)
            if not hi > lo:
                _fail(axis_path, f"{axis}1 must be > {axis}0 (got [{lo!r}, {hi!r}])")
            out[axis] = (lo, hi)
    if spec["guards"]["outside"] == "remove":
        _fail(path, 'periodic boundaries are refused with guards.outside "remove"')
    for k, group in enumerate(spec["particles"]):
        if group["kind"] == "grading":
            _fail(path, f"periodic boundaries are refused with grading groups (particles[{k}]: its box is not periodic)")
    if spec["guards"]["domain"] is not None and (out["x"] is not None or out["y"] is not None):
        _fail(path, "guards.domain may not be given in a periodic direction (its check would see wrapped positions)")
    return out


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


def _measure(value, path: str) -> list[dict]:
    """The measurement circles (docs/model-decisions.md "Measurement circles"): at most 100 of
    { name, centre: [x, y], radius > 0 }, names unique (1-64 characters of [A-Za-z0-9_-], as material names)."""
    items = _array(value, path)
    if len(items) > MAX_CIRCLES:
        _fail(path, f"at most {MAX_CIRCLES} measurement circles (got {len(items)})")
    out, seen = [], {}
    for k, item in enumerate(items):
        item_path = f"{path}[{k}]"
        _object(item, item_path, ("name", "centre", "radius"), ())
        name = _string(item["name"], _join(item_path, "name"))
        if not MATERIAL_NAME.fullmatch(name):
            _fail(_join(item_path, "name"), "name must be 1-64 characters of [A-Za-z0-9_-]")
        if name in seen:
            _fail(_join(item_path, "name"), f"the same name as {path}[{seen[name]}] (names must be unique)")
        seen[name] = k
        out.append({"name": name, "centre": _numbers(item["centre"], _join(item_path, "centre"), 2),
                    "radius": _number(item["radius"], _join(item_path, "radius"), gt=0)})
    return out


BOND_KEYS = {
    "contact": (("kind", "gap", "normalStrength", "shearStrength"), ("materials",)),
    "parallel": (("kind", "gap", "normalStiffness", "shearStiffness", "tensileStrength", "shearStrength"),
                 ("radiusMultiplier", "materials")),
}


def _bonds(value, path: str, materials: dict, spec: dict) -> list[dict]:
    """The bond specs (docs/model-decisions.md "Bonds"): each a contact or a parallel bond; they need the linear
    normal law and are refused with guards.outside "remove" (path `bonds`)."""
    items = _array(value, path)
    if len(items) > MAX_BOND_SPECS:
        _fail(path, f"at most {MAX_BOND_SPECS} bond specs (got {len(items)})")
    out = []
    for k, item in enumerate(items):
        item_path = f"{path}[{k}]"
        if not isinstance(item, dict):
            _fail(item_path, "must be an object")
        if "kind" not in item:
            _fail(_join(item_path, "kind"), "is required")
        kind = _choice(item["kind"], _join(item_path, "kind"), ("contact", "parallel"))
        required, optional = BOND_KEYS[kind]
        _object(item, item_path, required, optional)
        bond = {"kind": kind, "gap": _number(item["gap"], _join(item_path, "gap"), ge=0)}
        for key in required[2:]:
            bond[key] = _number(item[key], _join(item_path, key), gt=0)
        if kind == "parallel":
            bond["radiusMultiplier"] = _number(item.get("radiusMultiplier", 1), _join(item_path, "radiusMultiplier"),
                                               gt=0)
        if "materials" in item:
            names_path = _join(item_path, "materials")
            names = _array(item["materials"], names_path, min_items=1)
            if len(names) > MAX_BOND_MATERIALS:
                _fail(names_path, f"at most {MAX_BOND_MATERIALS} names (got {len(names)})")
            bond["materials"] = [_material_ref(name, f"{names_path}[{m}]", materials) for m, name in enumerate(names)]
        out.append(bond)
    if out and spec["contactModel"]["normal"] != "linear":
        _fail(path, 'bonds need contactModel.normal "linear"')
    if out and spec["guards"]["outside"] == "remove":
        _fail(path, 'bonds are refused with guards.outside "remove"')
    for k, group in enumerate(spec["particles"]):
        if out and group["kind"] == "grading" and group["porosity"] is not None:
            _fail(path, f"bonds are refused with a grading group that has a target porosity (particles[{k}]: its "
                        "discs grow after t = 0)")
    return out


def _guards(value, path: str) -> dict:
    g = _object(value, path, (), ("maxOverlap", "maxTravel", "warnTravel", "initialOverlap", "relaxIterations",
                                  "domain", "outside"))
    out = {
        "maxOverlap": _number(g.get("maxOverlap", 0.5), _join(path, "maxOverlap"), gt=0, lt=1),
        "maxTravel": _number(g.get("maxTravel", 0.5), _join(path, "maxTravel"), gt=0, lt=1),
        "warnTravel": _number(g.get("warnTravel", 0.1), _join(path, "warnTravel"), gt=0, lt=1),
        "initialOverlap": _choice(g.get("initialOverlap", "allow"), _join(path, "initialOverlap"),
                                  ("allow", "error", "relax", "settled")),
        # docs/model-decisions.md "Relaxing initial overlaps": at most this many iterations (default 1000)
        "relaxIterations": _integer(g.get("relaxIterations", 1000), _join(path, "relaxIterations"), ge=1,
                                    le=MAX_RELAX_ITERATIONS),
        "outside": _choice(g.get("outside", "error"), _join(path, "outside"), ("error", "remove")),
        "domain": None,
    }
    if out["warnTravel"] > out["maxTravel"]:
        _fail(_join(path, "warnTravel"), "must not exceed maxTravel")
    if "domain" in g:
        box = _numbers(g["domain"], _join(path, "domain"), 4)
        if box[2] <= box[0] or box[3] <= box[1]:
            _fail(_join(path, "domain"), "xmax must exceed xmin and ymax ymin")
        out["domain"] = tuple(box)
    return out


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

PER_DISC_KEYS = ("x", "y", "radius", "angle", "vx", "vy", "spin", "material", "driven", "final", "steps", "load")


def _disc_list(spec: dict, material_id: dict) -> dict[str, list]:
    """All discs in id order: groups in order, discs in group order; then every random or grading group of 4,096
    discs or more renumbered in spatial order within its id range (docs/model-decisions.md "Numbering of large
    generated groups (spatial order)")."""
    out = {key: [] for key in PER_DISC_KEYS}
    spatial = []  # (first id, count) of the groups to renumber once the whole scene is placed
    out["assemblies"] = []  # the reports of the grading groups, in group order
    attempts = 0  # random placement attempts of the whole scene (MAX_PLACEMENT_ATTEMPTS)

    def add(x, y, radius, material, angle=0.0, vx=0.0, vy=0.0, spin=0.0, motion="free", final=None, steps=0,
            load=None):
        if motion == "fixed":
            vx = vy = spin = 0.0
        for key, val in (("x", x), ("y", y), ("radius", radius), ("angle", angle), ("vx", vx), ("vy", vy),
                         ("spin", spin), ("material", material_id[material]), ("driven", motion != "free"),
                         ("final", radius if final is None else final), ("steps", steps), ("load", load)):
            out[key].append(val)

    for k, group in enumerate(spec["particles"]):
        path = f"particles[{k}]"
        kind = group["kind"]
        velocity = {key: group.get(key, 0.0) for key in GENERATED_VELOCITY}
        if kind == "list":
            for disc in group["discs"]:
                add(disc["x"], disc["y"], disc["radius"], disc["material"], disc["angle"], disc["vx"], disc["vy"],
                    disc["spin"], disc["motion"], load=disc.get("load"))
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
    """Build the Scene (constants and initial kinematics) from a validated spec; checks the physical bounds
    (reference/bounds.py) before anything is placed, and the time step once estimated."""
    try:
        check_physical_bounds(spec)
    except BoundError as error:
        _fail(error.path, str(error).removeprefix(error.path + ": "))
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
    )
    discs = _disc_list(spec, material_id)
    radius = np.array(discs["radius"], dtype=np.float64)
    disc_material = np.array(discs["material"], dtype=np.int64)
    density = materials.density[disc_material]
    mass, inertia = mass_and_inertia(spec["massModel"], density, radius, spec["thickness"])
    driven = np.array(discs["driven"], dtype=bool)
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
        rolling=cm["rolling"],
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
    )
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
    if bond_specs:  # made at load from the initial positions (docs/model-decisions.md "Bonds")
        try:
            bonds = make_bonds(bond_specs, scene.position0, radius, driven, disc_material, names, spec["thickness"],
                               periodic=scene.periodic)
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
        _fail("timeStep.mode", "auto needs at least one free disc (the critical time step is infinite)")
    dt = ts["fraction"] * dt_critical if ts["mode"] == "auto" else ts["dt"]
    if not (dt >= MIN_TIME_STEP and math.isfinite(dt)):  # docs/scene-format.md "Physical bounds" (m / K underflows)
        _fail("timeStep", f"the time step would be {dt:.6g} s (dt_crit {dt_critical:.6g} s): at least {MIN_TIME_STEP} s "
                          "and finite; the masses are too small for the stiffnesses (change the units)")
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
            raise SceneError(f"(scene): not UTF-8: invalid byte 0x{data[error.start]:02x} at byte offset {error.start}") from None
        raw = parse_scene_text(text.removeprefix("\ufeff"))
    else:
        raw = source
    return validate_scene(raw)


def load_scene(source: str | Path | Any) -> Scene:
    """read_scene, then build_scene."""
    return build_scene(read_scene(source))
