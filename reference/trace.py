"""Trace writers: the JSON trace of docs/trace-format.md and the per-disc CSV.

JSON never holds NaN or Infinity: an undefined ratio or an infinite critical step is written as null.
`TraceWriter` writes the trace as the run goes (the header and the opening of `samples` when it is made, one
sample at a time, the summary at the stop), so a run of any length holds one sample; `trace_document` is the
same document built whole in memory (tests).
"""
from __future__ import annotations

import json
import math

import numpy as np

from .measure import inertial_number
from .run import RunResult
from .state import Scene
from .step import StepResult


def finite_or_none(value):
    value = float(value)
    return value + 0.0 if math.isfinite(value) else None  # + 0.0: no "-0.0" in the file


def _list(array: np.ndarray) -> list:
    return [finite_or_none(v) for v in np.asarray(array, dtype=np.float64).reshape(-1)]


def sample_to_trace(scene: Scene, sample: StepResult, stage: int | None = None) -> dict:
    """A sample as the trace writes it; `stage`: a staged run's index of the stage its step belongs to."""
    out = {
        "step": sample.step,
        "time": finite_or_none(sample.time),
        "dt": finite_or_none(sample.dt),
        "dtCritical": finite_or_none(sample.dt_critical),
        "contacts": sample.contact_count,
        "ratio": None if sample.ratio is None else finite_or_none(sample.ratio),
    }
    if stage is not None:  # docs/model-decisions.md "Staged runs"
        out["stage"] = stage
    if scene.has_bonds:  # docs/model-decisions.md "Bonds": the intact bonds at t
        out["bonds"] = sample.bond_count
    if scene.record.particles:
        out.update({
            "x": _list(sample.position[:, 0]), "y": _list(sample.position[:, 1]), "angle": _list(sample.angle),
            "vx": _list(sample.velocity[:, 0]), "vy": _list(sample.velocity[:, 1]), "spin": _list(sample.spin),
        })
    if scene.record.energy:
        out["energy"] = {key: finite_or_none(value) for key, value in sample.ledger.as_trace().items()}
    if scene.has_measure:  # docs/model-decisions.md "Measurement circles" (whatever `record` says)
        out["measurements"] = [
            {"name": m["name"], "porosity": finite_or_none(m["porosity"]),
             "coordination": None if m["coordination"] is None else finite_or_none(m["coordination"]),
             "slidingFraction": None if m["slidingFraction"] is None else finite_or_none(m["slidingFraction"]),
             "stress": [finite_or_none(v) for v in m["stress"]]}
            for m in sample.measurements]
    if scene.record.walls:
        out["wallForces"] = [_list(row) for row in sample.wall_force]
        out["drivenForces"] = [_list(row) for row in sample.driven_force]
    return out


def assembly_to_trace(report: dict) -> dict:
    """A grading group's report: group, count, targetPorosity (null without one), porosity, grading [d, P, achieved]."""
    return {"group": report["group"], "count": report["count"],
            "targetPorosity": None if report["targetPorosity"] is None else finite_or_none(report["targetPorosity"]),
            "porosity": finite_or_none(report["porosity"]),
            "grading": [[finite_or_none(d), finite_or_none(p), None if a is None else finite_or_none(a)]
                        for d, p, a in report["grading"]]}


def trace_header(scene: Scene) -> dict:
    return {
        "format": "dem2d-trace",
        "version": 1,
        "engine": "numpy",
        "scene": scene.name,
        "particleCount": scene.particle_count,
        "wallCount": scene.wall_count,
        # the true radii: with a radius expansion, the sizes at its end (docs "Graded assemblies")
        "radius": _list(scene.growth.final if scene.growth is not None else scene.radius),
        "driven": [int(k) for k in np.flatnonzero(scene.driven)],
        # each disc's clump id, -1 for a disc that is no member (docs/model-decisions.md "Clumps"); only with clumps
        **({"clump": [int(b) for b in scene.clumps.body]} if scene.clumps is not None else {}),
        **({"assemblies": [assembly_to_trace(a) for a in scene.assemblies]} if scene.assemblies else {}),
        **({"scaling": {"mass": scene.scaling[0], "stiffness": scene.scaling[1]}} if scene.scaling is not None else {}),
        **({"inertialNumber": inertial} if (inertial := inertial_number(scene)) is not None else {}),
    }


def trace_summary(scene: Scene, result: RunResult) -> dict:
    return {"steps": result.steps, "time": finite_or_none(result.time), "stoppedBy": result.stopped_by,
            **({"error": result.error} if result.error is not None else {}),
            "removed": [{"id": i, "step": n, "time": t} for i, n, t in result.removals],
            # guards.initialOverlap "relax" (docs/model-decisions.md "Relaxing initial overlaps")
            **({"relax": {"iterations": scene.relax["iterations"], "before": finite_or_none(scene.relax["before"]),
                          "after": finite_or_none(scene.relax["after"])}}
               if scene.relax is not None else {}),
            **({"bondBreaks": [{"bond": k, "i": i, "j": j, "step": n, "time": finite_or_none(t), "mode": mode,
                                "x": finite_or_none(x), "y": finite_or_none(y)}
                               for k, i, j, n, t, mode, x, y in result.bond_breaks]}
               if scene.has_bonds else {}),
            # periodic boundaries (docs/model-decisions.md "Periodic boundaries"): [n_x, n_y] per disc
            **({"images": [[int(nx), int(ny)] for nx, ny in result.images]}
               if scene.periodic is not None else {}),
            # staged runs (docs/model-decisions.md "Staged runs"): each stage that started
            **({"stages": [record.as_trace() for record in result.stages]} if scene.stages else {})}


def trace_document(scene: Scene, result: RunResult) -> dict:
    return {**trace_header(scene), "samples": [sample_to_trace(scene, s) for s in result.samples],
            "summary": trace_summary(scene, result)}


def _dumps(value) -> str:
    return json.dumps(value, allow_nan=False, separators=(",", ":"))


class TraceWriter:
    """The trace written as the run goes to an open text file (the CLI opens it before the build, so a bad path
    is found before the first step): `sample` writes one sample; `close` ends `samples` and writes the summary."""

    def __init__(self, file, scene: Scene):
        self.scene = scene
        self.file = file
        self.count = 0
        self.file.write(_dumps(trace_header(scene))[:-1] + ',"samples":[')

    def sample(self, sample: StepResult, stage: int | None = None) -> None:
        self.file.write(("\n" if self.count == 0 else "\n,") + _dumps(sample_to_trace(self.scene, sample, stage)))
        self.count += 1

    def close(self, result: RunResult) -> None:
        self.file.write('\n],"summary":' + _dumps(trace_summary(self.scene, result)) + "}\n")


CSV_HEADER = "step,time,id,x,y,angle,vx,vy,spin"


def csv_header(scene: Scene) -> str:
    """The per-disc CSV's header: with clumps a last column `clump` (docs/model-decisions.md "Clumps")."""
    return CSV_HEADER + (",clump" if scene.clumps is not None else "")


def sample_csv_rows(scene: Scene, s: StepResult) -> str:
    """One sample's rows of the per-disc CSV (repr of float64: round-trips), each ending in a line break; with
    clumps each row ends in the disc's clump id."""
    columns = (s.position[:, 0], s.position[:, 1], s.angle, s.velocity[:, 0], s.velocity[:, 1], s.spin)
    clump = [f",{int(b)}" for b in scene.clumps.body] if scene.clumps is not None else [""] * scene.particle_count
    return "".join(f"{s.step},{float(s.time)!r},{disc},{','.join(repr(float(c[disc])) for c in columns)}"
                   f"{clump[disc]}\n" for disc in range(scene.particle_count))
