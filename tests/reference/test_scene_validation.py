"""Scene validation (docs/scene-format.md): every bad input raises SceneError naming the field path."""
import json

import pytest

from ref_helpers import make_scene
from reference.scene import SceneError, load_scene, parse_scene_text, validate_scene


def with_(path_value_pairs, base=None):
    """A valid scene with values set at paths like ("materials", "glass", "density")."""
    scene = make_scene() if base is None else base
    for path, value in path_value_pairs:
        target = scene
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value
    return scene


DISC = ("particles", 0, "discs", 0)
GLASS = ("materials", "glass")
RANDOM = {"kind": "random", "material": "glass", "count": 3, "seed": 1, "box": [0, 0, 1, 1], "radius": [0.01, 0.02]}
HEX = {"kind": "hexagonal", "material": "glass", "origin": [0, 0], "rows": 2, "columns": 2, "radius": 0.01}
WALL = {"from": [0, -1], "to": [1, -1], "material": "glass"}

BAD = [
    # unknown keys, at every level
    (with_([(("colour",), "red")]), "colour: unknown key"),
    (with_([(GLASS + ("colour",), 1)]), "materials.glass.colour: unknown key"),
    (with_([(DISC + ("mass",), 1)]), "particles[0].discs[0].mass: unknown key"),
    (with_([(("particles", 0, "vx"), 1)]), "particles[0].vx: unknown key"),  # list groups have no group vx
    (make_scene(particles=[dict(RANDOM, colour=1)]), "particles[0].colour: unknown key"),
    (make_scene(particles=[dict(HEX, seed=1)]), "particles[0].seed: unknown key"),
    (make_scene(contactModel={"colour": "none"}), "contactModel.colour: unknown key"),  # (was "rolling", now a key)
    (make_scene(walls=[dict(WALL, mass=1)]), "walls[0].mass: unknown key"),
    (make_scene(neighbor={"skin": 0, "cell": 1}), "neighbor.cell: unknown key"),
    (make_scene(timeStep={"mode": "auto", "dt": 1e-6}), "timeStep.dt: unknown key"),
    (make_scene(timeStep={"mode": "fixed", "dt": 1e-6, "fraction": 0.5}), "timeStep.fraction: unknown key"),
    (make_scene(run={"steps": 10, "untilEquilibrium": True, "maxSteps": 5}), "run.steps: unknown key"),
    (make_scene(record={"every": 1, "forces": True}), "record.forces: unknown key"),
    # version
    (with_([(("version",), 2)]), "version: unknown version"),
    (with_([(("version",), "1")]), "version: unknown version"),
    # non-finite numbers (Python's json reads NaN, Infinity and 1e999 = inf)
    (with_([(DISC + ("x",), float("nan"))]), "particles[0].discs[0].x: must be a finite number"),
    (with_([(GLASS + ("density",), float("inf"))]), "materials.glass.density: must be a finite number"),
    (with_([(("gravity",), [0, float("-inf")])]), "gravity[1]: must be a finite number"),
    # ranges
    (with_([(DISC + ("radius",), 0)]), "particles[0].discs[0].radius: must be > 0"),
    (with_([(DISC + ("radius",), -0.1)]), "particles[0].discs[0].radius: must be > 0"),
    (with_([(GLASS + ("density",), 0)]), "materials.glass.density: must be > 0"),
    (with_([(GLASS + ("normalStiffness",), -1)]), "materials.glass.normalStiffness: must be > 0"),
    (with_([(GLASS + ("shearStiffness",), 0)]), "materials.glass.shearStiffness: must be > 0"),
    (with_([(GLASS + ("restitution",), 0)]), "materials.glass.restitution: must be in (0, 1]"),
    (with_([(GLASS + ("restitution",), 1.01)]), "materials.glass.restitution: must be in (0, 1]"),
    (with_([(GLASS + ("friction",), -0.1)]), "materials.glass.friction: must be >= 0"),
    (make_scene(contactModel={"localDamping": 1}), "contactModel.localDamping: must be in [0, 1)"),
    (make_scene(contactModel={"localDamping": -0.1}), "contactModel.localDamping: must be in [0, 1)"),
    (make_scene(particles=[dict(RANDOM, radius=[0, 0.01])]), "particles[0].radius[0]: must be > 0"),
    (make_scene(particles=[dict(RANDOM, radius=[0.02, 0.01])]), "particles[0].radius: rmin must be <= rmax"),
    (make_scene(particles=[dict(HEX, radius=0)]), "particles[0].radius: must be > 0"),
    (make_scene(particles=[dict(RANDOM, seed=2 ** 32)]), "particles[0].seed: must be in [0, 4294967295]"),
    (make_scene(particles=[dict(HEX, rows=1.5)]), "particles[0].rows: must be an integer"),
    (make_scene(thickness=0), "thickness: must be > 0"),
    (make_scene(timeStep={"mode": "auto", "fraction": 0}), "timeStep.fraction: must be in (0, 1]"),
    (make_scene(timeStep={"mode": "auto", "fraction": 1.5}), "timeStep.fraction: must be in (0, 1]"),
    (make_scene(timeStep={"mode": "fixed", "dt": 0}), "timeStep.dt: must be > 0"),
    (make_scene(run={"steps": 0}), "run.steps: must be in [1, 1000000000]"),
    (make_scene(record={"every": 0}), "record.every: must be in [1, 1000000000]"),
    # wrong types
    (with_([(("name",), 5)]), "name: must be a string"),
    (with_([(("name",), "")]), "name: must have at least 1"),
    (with_([(GLASS + ("density",), "2500")]), "materials.glass.density: must be a number"),
    (with_([(GLASS + ("density",), True)]), "materials.glass.density: must be a number"),
    (with_([(("gravity",), [0])]), "gravity: must be an array of 2 numbers"),
    (with_([(("particles",), {})]), "particles: must be an array"),
    (with_([(("particles",), [])]), "particles: must have at least 1"),
    (with_([(("materials",), {})]), "materials: must have at least one"),
    (with_([(("materials",), {"bad name": {"density": 1, "normalStiffness": 1, "shearStiffness": 1,
                                           "friction": 0}})]), "materials.bad name: name must be"),
    (with_([(("massModel",), "cube")]), "massModel: must be one of"),
    (with_([(DISC + ("motion",), "flying")]), "particles[0].discs[0].motion: must be one of"),
    (with_([(("particles", 0, "kind"), "grid")]), "particles[0].kind: must be one of"),
    (make_scene(contactModel={"tangential": "hertz"}), "contactModel.tangential: must be one of"),
    (make_scene(record={"particles": 1}), "record.particles: must be true or false"),
    (make_scene(run={"untilEquilibrium": False, "maxSteps": 5}), "run.untilEquilibrium: must be true"),
    (make_scene(run={"untilEquilibrium": True}), "run.maxSteps: is required"),
    (make_scene(timeStep={"fraction": 0.5}), "timeStep.mode: is required"),
    # required keys
    (with_([(GLASS, {"density": 1, "normalStiffness": 1, "shearStiffness": 1})]),
     "materials.glass.friction: is required"),
    (with_([(DISC, {"x": 0, "y": 0})]), "particles[0].discs[0].radius: is required"),
    # unknown material names
    (with_([(("particles", 0, "material"), "steel")]), 'particles[0].material: unknown material "steel"'),
    (with_([(DISC + ("material",), "steel")]), 'particles[0].discs[0].material: unknown material "steel"'),
    (make_scene(walls=[dict(WALL, material="steel")]), 'walls[0].material: unknown material "steel"'),
    # size limits
    (make_scene(particles=[dict(RANDOM, count=1_000_001)]), "particles[0].count: must be in [1, 1000000]"),
    (make_scene(particles=[dict(HEX, rows=1000, columns=600), dict(HEX, rows=1000, columns=401)]),
     "particles: at most 1000000 particles"),
    (make_scene(walls=[WALL] * 10_001), "walls: must have at most 10000 items"),
    # zero-length wall
    (make_scene(walls=[dict(WALL, to=[0, -1])]), "walls[0]: zero-length wall"),
    # random placement that cannot succeed, and a box narrower than 2 rmax
    (make_scene(particles=[dict(RANDOM, count=50, box=[0, 0, 0.1, 0.1], radius=[0.02, 0.02], maxAttempts=100)]),
     "particles[0]: random placement failed"),
    (make_scene(particles=[dict(RANDOM, box=[0, 0, 0.03, 1])]), "particles[0].box: narrower than 2 rmax"),
    (make_scene(particles=[dict(RANDOM, box=[1, 0, 0, 1])]), "particles[0].box: xmin must be < xmax"),
    # a fixed dt above the critical step (1.2533e-3 s for the default disc, see test_physics)
    (make_scene(timeStep={"mode": "fixed", "dt": 2e-3}), "timeStep.dt: dt = 0.002 s exceeds the critical"),
    # auto with no free disc
    (with_([(DISC + ("motion",), "fixed")]), "timeStep.mode: auto needs at least one free disc"),
]


@pytest.mark.parametrize("scene, message", BAD, ids=[m.split(":")[0] + "|" + m.split(": ")[1][:20] for _, m in BAD])
def test_bad_scene_is_refused_naming_the_field(scene, message):
    with pytest.raises(SceneError) as error:
        load_scene(scene)
    assert str(error.value).startswith(message), str(error.value)
    assert isinstance(error.value, ValueError)


def test_non_finite_literals_in_json_text():
    for literal in ("NaN", "Infinity", "-Infinity", "1e999"):
        text = json.dumps(make_scene()).replace('"radius": 0.01', f'"radius": {literal}')
        with pytest.raises(SceneError, match=r"^particles\[0\]\.discs\[0\]\.radius: must be a finite number"):
            load_scene(parse_scene_text(text))


def test_invalid_json_and_missing_file(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{ not json")
    with pytest.raises(SceneError, match="invalid JSON"):
        load_scene(bad)
    with pytest.raises(SceneError, match="cannot read"):
        load_scene(tmp_path / "missing.json")


def test_fixed_dt_above_critical_may_warn():
    scene = load_scene(make_scene(timeStep={"mode": "fixed", "dt": 2e-3, "aboveCritical": "warn"}))
    assert scene.time_step.dt == 2e-3
    assert scene.warnings and scene.warnings[0].startswith("timeStep.dt:")


def test_defaults_are_applied():
    spec = validate_scene(make_scene(walls=[WALL], particles=[RANDOM]))
    assert spec["description"] == "" and spec["massModel"] == "disc" and spec["thickness"] == 1
    assert spec["contactModel"] == {"normal": "linear", "tangential": "none", "damping": "none",
                                    "localDamping": 0, "rolling": "none"}
    assert spec["materials"]["glass"]["restitution"] == 1
    assert spec["materials"]["glass"]["rollingFriction"] == 0
    assert spec["neighbor"] == {"skin": 0}
    assert spec["timeStep"] == {"mode": "auto", "fraction": 0.8, "every": 10}
    assert spec["run"] == {"steps": 1000}
    assert spec["record"] == {"every": 100, "particles": True, "energy": True, "walls": True}
    assert spec["walls"][0]["velocity"] == [0, 0] and spec["walls"][0]["spin"] == 0
    assert spec["walls"][0]["pivot"] == [0.5, -1.0]
    group = spec["particles"][0]
    assert group["maxAttempts"] == 10_000 and (group["vx"], group["vy"], group["spin"]) == (0, 0, 0)
    raw = make_scene()
    del raw["gravity"]
    assert validate_scene(raw)["gravity"] == [0, -9.81]
    run = validate_scene(make_scene(run={"untilEquilibrium": True, "maxSteps": 10}))["run"]
    assert run == {"untilEquilibrium": True, "ratio": 1e-5, "maxSteps": 10}
    disc = validate_scene(make_scene())["particles"][0]["discs"][0]
    assert disc["motion"] == "free" and disc["angle"] == 0 and disc["material"] == "glass"


def test_scene_files_in_tests_are_valid():
    from ref_helpers import SCENES
    for path in sorted(SCENES.glob("*.json")):
        load_scene(path)
