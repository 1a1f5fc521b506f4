"""Trace writers: the JSON trace of docs/model-decisions.md ("The trace") and the per-disc CSV.

JSON never holds NaN or Infinity: an undefined ratio or an infinite critical step is written as null.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from .run import RunResult
from .state import Scene
from .step import StepResult


def finite_or_none(value):
    value = float(value)
    return value + 0.0 if math.isfinite(value) else None  # + 0.0: no "-0.0" in the file


def _list(array: np.ndarray) -> list:
    return [finite_or_none(v) for v in np.asarray(array, dtype=np.float64).reshape(-1)]


def sample_to_trace(scene: Scene, sample: StepResult) -> dict:
    out = {
        "step": sample.step,
        "time": finite_or_none(sample.time),
        "dt": finite_or_none(sample.dt),
        "dtCritical": finite_or_none(sample.dt_critical),
        "contacts": sample.contact_count,
        "ratio": None if sample.ratio is None else finite_or_none(sample.ratio),
    }
    if scene.record.particles:
        out.update({
            "x": _list(sample.position[:, 0]), "y": _list(sample.position[:, 1]), "angle": _list(sample.angle),
            "vx": _list(sample.velocity[:, 0]), "vy": _list(sample.velocity[:, 1]), "spin": _list(sample.spin),
        })
    if scene.record.energy:
        out["energy"] = {key: finite_or_none(value) for key, value in sample.ledger.as_trace().items()}
    if scene.record.walls:
        out["wallForces"] = [_list(row) for row in sample.wall_force]
        out["drivenForces"] = [_list(row) for row in sample.driven_force]
    return out


def trace_document(scene: Scene, result: RunResult) -> dict:
    return {
        "format": "dem2d-trace",
        "version": 1,
        "engine": "numpy",
        "scene": scene.name,
        "particleCount": scene.particle_count,
        "wallCount": scene.wall_count,
        "radius": _list(scene.radius),
        "driven": [int(k) for k in np.flatnonzero(scene.driven)],
        "samples": [sample_to_trace(scene, s) for s in result.samples],
        "summary": {"steps": result.steps, "time": finite_or_none(result.time), "stoppedBy": result.stopped_by,
                    **({"error": result.error} if result.error is not None else {}),
                    "removed": [{"id": i, "step": n, "time": t} for i, n, t in result.removals]},
    }


def write_trace_json(path: str | Path, scene: Scene, result: RunResult) -> None:
    text = json.dumps(trace_document(scene, result), allow_nan=False, separators=(",", ":"))
    Path(path).write_text(text + "\n", encoding="utf-8")


def write_trace_csv(path: str | Path, scene: Scene, result: RunResult) -> None:
    """One row per sample and disc: step,time,id,x,y,angle,vx,vy,spin (repr of float64: round-trips)."""
    lines = ["step,time,id,x,y,angle,vx,vy,spin"]
    for s in result.samples:
        columns = (s.position[:, 0], s.position[:, 1], s.angle, s.velocity[:, 0], s.velocity[:, 1], s.spin)
        for disc in range(scene.particle_count):
            values = ",".join(repr(float(c[disc])) for c in columns)
            lines.append(f"{s.step},{float(s.time)!r},{disc},{values}")
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")
