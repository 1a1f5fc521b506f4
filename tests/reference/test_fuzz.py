"""Property-based fuzzing of the reference's scene loader (hypothesis): random and hostile scene files only ever
give a Scene or a SceneError naming a field; nothing else is raised, nothing hangs (issue 6, "Bad input")."""
from __future__ import annotations

import copy
import json
import os
import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings, strategies as st

from reference.scene import SceneError, load_scene

from ref_helpers import make_scene


def cases(n: int) -> int:
    """1,000 cases in all in CI; DEM2D_FUZZ_SCALE=10 (bench/robustness-bench.ts) runs ten times as many."""
    return round(n * float(os.environ.get("DEM2D_FUZZ_SCALE", "1")))

BASE = make_scene(
    gravity=[0, -9.81],
    contactModel={"tangential": "coulomb", "damping": "viscous", "localDamping": 0.1},
    particles=[{"kind": "random", "material": "glass", "count": 20, "seed": 3, "box": [0, 0, 0.2, 0.2],
                "radius": [0.005, 0.01]},
               {"kind": "list", "material": "glass", "discs": [{"x": 0.5, "y": 0.5, "radius": 0.01, "vx": 1}]}],
    walls=[{"from": [0, 0], "to": [1, 0], "material": "glass"}],
    timeStep={"mode": "auto", "fraction": 0.5},
    run={"steps": 10},
)

json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=True, allow_infinity=True) | st.text(max_size=20),
    lambda children: st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=8), children, max_size=4),
    max_leaves=12,
)
hostile = st.sampled_from([0, -1, -1e-300, 1e-320, 1e308, 1e101, float("nan"), float("inf"), "", "x" * 10_000,
                           "__proto__", None, True, [], {}, [[[[]]]], 2 ** 53 + 1, 1e9]) | json_values


def paths(value, prefix=()):
    yield prefix
    if isinstance(value, list):
        for k, v in enumerate(value):
            yield from paths(v, prefix + (k,))
    elif isinstance(value, dict):
        for k, v in value.items():
            yield from paths(v, prefix + (k,))


def replaced(base, path, value):
    if not path:
        return value
    out = copy.copy(base)
    out[path[0]] = replaced(base[path[0]], path[1:], value)
    return out


def outcome(source) -> str:
    try:
        load_scene(source)
        return "ok"
    except SceneError as error:
        assert str(error)
        return "scene-error"


ALL_PATHS = list(paths(BASE))


@settings(max_examples=cases(400), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(min_value=0, max_value=len(ALL_PATHS) - 1), hostile)
def test_one_value_replaced_gives_a_scene_or_a_scene_error(pick, value):
    outcome(replaced(BASE, ALL_PATHS[pick], value))


@settings(max_examples=cases(300), deadline=None)
@given(json_values)
def test_arbitrary_json_is_refused_with_a_scene_error(value):
    assert outcome(value) == "scene-error"


SCRATCH = Path(tempfile.mkdtemp(prefix="dem2d-fuzz-")) / "scene.json"


@settings(max_examples=cases(200), deadline=None)
@given(st.integers(min_value=0, max_value=len(json.dumps(BASE)) - 1))
def test_truncated_files_are_refused(cut):
    SCRATCH.write_text(json.dumps(BASE)[:cut])
    assert outcome(SCRATCH) == "scene-error"


@settings(max_examples=cases(100), deadline=None)
@given(st.binary(max_size=200))
def test_invalid_utf8_and_random_bytes_are_refused(data):
    SCRATCH.write_bytes(data)
    assert outcome(SCRATCH) == "scene-error"


def test_deep_nesting_and_reserved_names():
    SCRATCH.write_text("[" * 200_000 + "]" * 200_000)
    assert outcome(SCRATCH) == "scene-error"
    scene = copy.deepcopy(BASE)
    scene["materials"]["__proto__"] = scene["materials"]["glass"]
    assert outcome(scene) == "scene-error"
