"""Constant cohesion (docs/model-decisions.md "Cohesion"): TypeScript against NumPy on a wet cluster, the reference
reading the file as the engine does (`contactModel.cohesion`, each material's `cohesion`). Samples must agree to
round-off as in test_crosscheck.py (relative 1e-10 of each field's scale over 1,500 steps).
"""
from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from reference.run import run_scene
from reference.trace import trace_document
from reference.scene import load_scene

from test_crosscheck import SCENES, compare, run_typescript


def test_the_reference_reads_cohesion_from_the_file() -> None:
    raw = json.loads((SCENES / "cohesion-cluster.json").read_text())
    scene = load_scene(SCENES / "cohesion-cluster.json")
    assert scene.cohesion == raw["contactModel"]["cohesion"] == "constant"
    want = [raw["materials"][name].get("cohesion", 0.0) for name in scene.materials.names]
    assert scene.materials.cohesion is not None and np.array_equal(scene.materials.cohesion, want)
    assert any(v > 0 for v in want)


@pytest.fixture(scope="module")
def cluster_trace(tmp_path_factory) -> dict:
    """The TypeScript trace of the cluster, run once for both tests."""
    return run_typescript(SCENES / "cohesion-cluster.json", tmp_path_factory.mktemp("cohesion") / "ts.json")


def test_cohesion_cluster_agrees_to_round_off(cluster_trace: dict) -> None:
    path = SCENES / "cohesion-cluster.json"
    ts = cluster_trace
    scene = load_scene(path)
    py = trace_document(scene, run_scene(scene))
    worst = compare(ts, py)
    print("cohesion-cluster", json.dumps({k: f"{v:.2e}" for k, v in worst.items()}))
    worst.pop("energy.residual")
    for key, value in worst.items():
        assert value <= 1e-10, f"{key} differs by {value:.3e} (relative)"
    # and the pull did something: the wet discs are still in contact at the end (three wet contacts at least)
    assert ts["samples"][-1]["contacts"] >= 3


def test_without_cohesion_the_cluster_differs(cluster_trace: dict) -> None:
    """The comparison above could not pass with the law off in one engine: the runs part by far more than 1e-10."""
    path = SCENES / "cohesion-cluster.json"
    ts = cluster_trace
    scene = load_scene(path)
    py = trace_document(scene, run_scene(replace(scene, cohesion="none")))
    last_ts, last_py = np.array(ts["samples"][-1]["y"]), np.array(py["samples"][-1]["y"])
    assert np.max(np.abs(last_ts - last_py)) > 1e-6  # m: against discs of 5-6 mm
