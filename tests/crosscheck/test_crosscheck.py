"""TypeScript engine against the NumPy reference, from the same scene files.

Few-body scenes must agree sample by sample to float64 round-off (relative 1e-10 of each field's scale over
1,000 steps): the two codes implement physics.md and docs/model-decisions.md independently, and only the order of
floating-point operations differs between them, which leaves differences of order 1e-16 per operation. A
200-disc frictional pile is chaotic (round-off grows exponentially with collisions), so it must agree step by step
over its first steps and afterwards only in its statistics.
"""
from __future__ import annotations

import contextlib
import io
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
SCENES = Path(__file__).resolve().parent / "scenes"
TSX = ROOT / "node_modules" / ".bin" / "tsx"

FIELDS = ("x", "y", "angle", "vx", "vy", "spin")
ENERGY = ("kinetic", "gravitational", "strain", "dashpot", "slip", "localDamping", "boundaryWork", "removed", "bondBreak", "residual")


def run_typescript(scene: Path, out: Path, steps: int | None = None) -> dict:
    cmd = [str(TSX), str(ROOT / "src" / "cli" / "sim.ts"), str(scene), "--out", str(out)]
    if steps is not None:
        cmd += ["--steps", str(steps)]
    subprocess.run(cmd, check=True, cwd=ROOT, capture_output=True, text=True)
    return json.loads(out.read_text())


def run_numpy(scene: Path, out: Path, steps: int | None = None) -> dict:
    cmd = [sys.executable, "-m", "reference.sim", str(scene), "--out", str(out)]
    if steps is not None:
        cmd += ["--steps", str(steps)]
    subprocess.run(cmd, check=True, cwd=ROOT, capture_output=True, text=True)
    return json.loads(out.read_text())


def run_numpy_here(scene: Path, out: Path, steps: int | None = None) -> dict:
    """run_numpy in this process: the reference CLI's own main (the same trace file), without a start of Python
    and NumPy per scene."""
    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    from reference.sim import main as reference_main

    args = [str(scene), "--out", str(out)] + (["--steps", str(steps)] if steps is not None else [])
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        code = reference_main(args)
    assert code == 0, f"reference.sim {' '.join(args)} exited {code}"
    return json.loads(out.read_text())


def run_typescript_batch(jobs: list[tuple[Path, Path, int | None]], folder: Path) -> None:
    """run_typescript for many scenes in one Node process (tests/support/run-traces.ts: the CLI's own code path)."""
    listing = folder / "jobs.json"
    listing.write_text(json.dumps([[str(scene), "--out", str(out)] + (["--steps", str(steps)] if steps is not None else [])
                                   for scene, out, steps in jobs]))
    done = subprocess.run(["node", "--import", "tsx", str(ROOT / "tests" / "support" / "run-traces.ts"), str(listing)],
                          cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    codes = json.loads(done.stdout.rsplit("@@exit-codes ", 1)[1])
    assert codes == [0] * len(jobs), (codes, done.stderr)


def relative_difference(a, b) -> float:
    """max |a - b| over the largest |a| or |b| (the field's scale over the compared samples); 0 when all zero."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if a.size == 0:
        return 0.0
    scale = max(np.max(np.abs(a)), np.max(np.abs(b)))
    if scale == 0:
        return 0.0
    return float(np.max(np.abs(a - b)) / scale)


def compare(ts: dict, py: dict, upto: int | None = None) -> dict[str, float]:
    """Largest difference per field over the samples (up to step `upto`), relative to the field's scale over
    those samples (a per-sample scale would call 1e-18 against 1e-16 a 1 % error in an angle just starting)."""
    assert ts["particleCount"] == py["particleCount"]
    assert ts["wallCount"] == py["wallCount"]
    np.testing.assert_array_equal(ts["radius"], py["radius"])
    assert [s["step"] for s in ts["samples"]] == [s["step"] for s in py["samples"]]
    pairs = [(a, b) for a, b in zip(ts["samples"], py["samples"]) if upto is None or a["step"] <= upto]
    for a, b in pairs:
        assert a["contacts"] == b["contacts"], f"step {a['step']}: {a['contacts']} contacts against {b['contacts']}"
        assert a.get("stage") == b.get("stage"), f"step {a['step']}: stage {a.get('stage')} against {b.get('stage')}"
    worst: dict[str, float] = {}
    for key in FIELDS + ("dt", "dtCritical", "time"):
        worst[key] = relative_difference([a[key] for a, _ in pairs], [b[key] for _, b in pairs])
    for key in ENERGY:
        worst["energy." + key] = relative_difference([a["energy"][key] for a, _ in pairs], [b["energy"][key] for _, b in pairs])
    # Bonds: the same number acting in every sample, the same breaks (bond, discs, step, mode; place to round-off).
    assert [a.get("bonds") for a, _ in pairs] == [b.get("bonds") for _, b in pairs]
    ts_breaks, py_breaks = ts["summary"].get("bondBreaks"), py["summary"].get("bondBreaks")
    assert (ts_breaks is None) == (py_breaks is None)
    if ts_breaks is not None:
        assert [(x["bond"], x["i"], x["j"], x["step"], x["mode"]) for x in ts_breaks] == \
            [(x["bond"], x["i"], x["j"], x["step"], x["mode"]) for x in py_breaks]
        if ts_breaks:
            worst["bondBreaks.place"] = relative_difference([[x["x"], x["y"]] for x in ts_breaks], [[x["x"], x["y"]] for x in py_breaks])
    # Measurement circles: every value of every circle in every sample.
    if "measurements" in pairs[0][0] or "measurements" in pairs[0][1]:
        for field in ("porosity", "coordination", "slidingFraction"):
            for a, b in pairs:
                for ma, mb in zip(a["measurements"], b["measurements"]):
                    assert (ma[field] is None) == (mb[field] is None), f"step {a['step']}: {field} defined in one engine only"
            values = [(ma[field], mb[field]) for a, b in pairs for ma, mb in zip(a["measurements"], b["measurements"]) if ma[field] is not None]
            worst["measure." + field] = relative_difference([v[0] for v in values], [v[1] for v in values]) if values else 0.0
        worst["measure.stress"] = relative_difference([ma["stress"] for a, _ in pairs for ma in a["measurements"]],
                                                      [mb["stress"] for _, b in pairs for mb in b["measurements"]])
    # Graded assemblies: the same report (counts exact, values to round-off).
    assert (ts.get("assemblies") is None) == (py.get("assemblies") is None)
    for ra, rb in zip(ts.get("assemblies") or [], py.get("assemblies") or []):
        assert (ra["group"], ra["count"], ra["targetPorosity"]) == (rb["group"], rb["count"], rb["targetPorosity"])
        worst["assemblies"] = max(worst.get("assemblies", 0.0), relative_difference(
            [ra["porosity"]] + [g[2] for g in ra["grading"]], [rb["porosity"]] + [g[2] for g in rb["grading"]]))
    for key in ("wallForces", "drivenForces"):
        # per sample the lists may differ in length over a run (a driven disc that leaves it): flatten each
        for a, b in pairs:
            assert len(a[key]) == len(b[key]), f"step {a['step']}: {key} lists differ in length"
        flat_a = [v for a, _ in pairs for row in a[key] for v in row]
        flat_b = [v for _, b in pairs for row in b[key] for v in row]
        if flat_a:
            worst[key] = relative_difference(flat_a, flat_b)
    return worst


FEW_BODY = ["oblique-pair", "wall-slide", "mixed-cluster", "remove-outside", "hertz-mix", "rolling-mix", "servo-box",
            "bonded-mix", "graded-relax", "burgers-mix", "relax-overlaps", "periodic-shear", "loads-mix", "numbered-groups",
            "staged-box", "clumps-drop", "scaled-mix"]


# The fast tier (npm run test:fast) compares the first QUICK_STEPS steps of each scene, every feature's first
# contacts included; the full suite runs each scene to its end (its own `run`, 60 to 2,500 steps) and leaves the
# shortened runs out (marker `quick`, tests/conftest.py). A scene no longer than QUICK_STEPS runs whole in both.
QUICK_STEPS = 300


def scene_steps(name: str) -> int | None:
    return json.loads((SCENES / f"{name}.json").read_text()).get("run", {}).get("steps")


def few_body_cases():
    for name in FEW_BODY:
        steps = scene_steps(name)
        if steps is not None and steps <= QUICK_STEPS:
            yield pytest.param(name, None, id=name)
            continue
        yield pytest.param(name, QUICK_STEPS, id=f"{name}-first-{QUICK_STEPS}", marks=pytest.mark.quick)
        yield pytest.param(name, None, id=name, marks=pytest.mark.slow)


@pytest.fixture(scope="module")
def typescript_traces(request, tmp_path_factory) -> dict[tuple[str, int | None], dict]:
    """The TypeScript traces of every few-body case this session runs, made in one Node process."""
    wanted = sorted({(item.callspec.params["name"], item.callspec.params["steps"]) for item in request.session.items
                     if item.originalname == "test_few_body_scenes_agree_to_round_off"}, key=str)
    folder = tmp_path_factory.mktemp("typescript-traces")
    jobs = [(SCENES / f"{name}.json", folder / f"{name}-{steps}.json", steps) for name, steps in wanted]
    run_typescript_batch(jobs, folder)
    return {case: json.loads(out.read_text()) for case, (_, out, _) in zip(wanted, jobs)}


@pytest.mark.parametrize("name,steps", list(few_body_cases()))
def test_few_body_scenes_agree_to_round_off(name: str, steps: int | None, typescript_traces, tmp_path: Path) -> None:
    scene = SCENES / f"{name}.json"
    ts = typescript_traces[(name, steps)]
    py = run_numpy_here(scene, tmp_path / "py.json", steps)
    assert ts["summary"]["steps"] == py["summary"]["steps"]
    assert [r["id"] for r in ts["summary"]["removed"]] == [r["id"] for r in py["summary"]["removed"]]
    assert [r["step"] for r in ts["summary"]["removed"]] == [r["step"] for r in py["summary"]["removed"]]
    assert ts["summary"].get("images") == py["summary"].get("images")
    assert ("relax" in ts["summary"]) == ("relax" in py["summary"])
    # a staged run (docs/model-decisions.md "Staged runs"): the same stages, ended at the same steps for the same reasons
    assert ts["summary"]["stoppedBy"] == py["summary"]["stoppedBy"]
    ts_stages, py_stages = ts["summary"].get("stages"), py["summary"].get("stages")
    assert [(r["name"], r["start"], r["end"], r["endedBy"]) for r in ts_stages or []] == \
        [(r["name"], r["start"], r["end"], r["endedBy"]) for r in py_stages or []]
    for a, b in zip(ts_stages or [], py_stages or []):
        assert abs(a["endTime"] - b["endTime"]) <= 1e-10 * ts["summary"]["time"]
    if "relax" in ts["summary"]:
        a, b = ts["summary"]["relax"], py["summary"]["relax"]
        assert a["iterations"] == b["iterations"]
        assert abs(a["before"] - b["before"]) <= 1e-10 * a["before"] and abs(a["after"] - b["after"]) <= 1e-10
    assert ts.get("scaling") == py.get("scaling")  # the header says the run is scaled, in both (docs/trace-format.md)
    assert ("inertialNumber" in ts) == ("inertialNumber" in py)
    if "inertialNumber" in ts:
        assert abs(ts["inertialNumber"] - py["inertialNumber"]) <= 1e-12 * ts["inertialNumber"]
    worst = compare(ts, py)
    print(name, json.dumps({k: f"{v:.2e}" for k, v in worst.items()}))
    # The energy residual is itself a small difference of large terms: compare it on the scale of the energies.
    worst.pop("energy.residual")
    for key, value in worst.items():
        assert value <= 1e-10, f"{name}: {key} differs by {value:.3e} (relative)"
    scale = max(abs(s["energy"][k]) for s in ts["samples"] for k in ("kinetic", "dashpot", "gravitational"))
    residual_abs = max(abs(a["energy"]["residual"] - b["energy"]["residual"]) for a, b in zip(ts["samples"], py["samples"]))
    assert residual_abs <= 1e-10 * scale, f"{name}: energy residual differs by {residual_abs:.3e} J"


def test_pile_agrees_step_by_step_then_in_statistics(tmp_path: Path) -> None:
    scene = SCENES / "pile-200.json"
    ts = run_typescript(scene, tmp_path / "ts.json")
    py = run_numpy(scene, tmp_path / "py.json")
    # Over the first 400 steps (the first collisions, before they multiply round-off), step by step.
    early = compare(ts, py, upto=400)
    for key in FIELDS:
        assert early[key] <= 1e-10, f"pile: {key} differs by {early[key]:.3e} in the first 400 steps"

    def stats(trace: dict) -> dict[str, float]:
        last = trace["samples"][-1]
        r = np.asarray(trace["radius"])
        y = np.asarray(last["y"])
        late = trace["samples"][3 * len(trace["samples"]) // 4:]
        return {
            "kinetic": last["energy"]["kinetic"],
            # the floor's load averaged over the last quarter of the run (an instant's value rattles)
            "floor": float(np.mean([-s["wallForces"][0][1] for s in late])),
            # packing fraction of the bed below its 90th-percentile top, within the box width
            "packing": float(np.pi * np.sum(r[y < np.quantile(y, 0.9)] ** 2) / (0.2 * np.quantile(y, 0.9))),
            "dissipated": last["energy"]["dashpot"] + last["energy"]["slip"],
        }

    a, b = stats(ts), stats(py)
    print("pile statistics", a, b)
    r = np.asarray(ts["radius"])
    weight = float(np.sum(2650 * np.pi * r**2) * 9.81)
    # After 6,000 steps the pile has landed: both floors carry most of the weight (the side walls the rest), on
    # average over the last quarter within 5 % of the weight of each other; the packing fractions agree within
    # 0.02; the dissipated energies within 5 %.
    assert abs(a["floor"] - b["floor"]) < 0.05 * weight
    assert abs(a["packing"] - b["packing"]) < 0.02
    assert abs(a["dissipated"] - b["dissipated"]) < 0.05 * max(a["dissipated"], b["dissipated"])
    # kinetic energy has decayed by orders of magnitude in both, from ~20 J released
    assert a["kinetic"] < 1e-2 and b["kinetic"] < 1e-2

    def decay(trace: dict) -> tuple[float, float, list[float]]:
        ke = np.array([s["energy"]["kinetic"] for s in trace["samples"]])
        time = np.array([s["time"] for s in trace["samples"]])
        peak = int(np.argmax(ke))
        below = peak + int(np.nonzero(ke[peak:] < 0.1 * ke[peak])[0][0])
        windows = [float(np.mean(w)) for w in np.array_split(np.log10(ke[peak:]), 4)]
        return ke[peak], time[below], windows

    (peak_a, t_a, win_a), (peak_b, t_b, win_b) = decay(ts), decay(py)
    # The kinetic energy decay: the same peak (the first impacts, before chaos: 1e-6), the same time to fall to
    # 10 % of it (within 2 %), and the same level in each quarter of the decay after the peak, on average over the
    # quarter, within half a decade, for the quarters whose mean is above 1e-3 of the peak. Below that the energy
    # is a few rattling grains of a chaotic pile (3e-4 against 1.7e-3 J of a 19 J peak in the last quarter): a
    # round-off difference anywhere (the two engines sum in different orders) decides which grains still rattle.
    assert abs(peak_a - peak_b) < 1e-6 * peak_a
    assert abs(t_a - t_b) < 0.02 * t_a
    floor = np.log10(1e-3 * peak_a)
    compared = [(a_w, b_w) for a_w, b_w in zip(win_a, win_b) if min(a_w, b_w) > floor]
    assert len(compared) >= 3
    for a_w, b_w in compared:
        assert abs(a_w - b_w) < 0.5


def test_a_guard_stops_both_engines_at_the_same_step(tmp_path: Path) -> None:
    scene = SCENES / "guard-stop.json"
    ts_out, py_out = tmp_path / "ts.json", tmp_path / "py.json"
    ts_run = subprocess.run([str(TSX), str(ROOT / "src" / "cli" / "sim.ts"), str(scene), "--out", str(ts_out)],
                            cwd=ROOT, capture_output=True, text=True)
    py_run = subprocess.run([sys.executable, "-m", "reference.sim", str(scene), "--out", str(py_out)],
                            cwd=ROOT, capture_output=True, text=True)
    # exit code 3: stopped by a guard, the trace up to the stop written
    assert ts_run.returncode == 3 and py_run.returncode == 3, (ts_run.stderr, py_run.stderr)
    ts, py = json.loads(ts_out.read_text()), json.loads(py_out.read_text())
    assert ts["summary"]["stoppedBy"] == py["summary"]["stoppedBy"] == "guard"
    assert ts["summary"]["steps"] == py["summary"]["steps"] > 0
    assert "maxOverlap" in ts["summary"]["error"] and "maxOverlap" in py["summary"]["error"]
    worst = compare(ts, py)
    for key in FIELDS:
        assert worst[key] <= 1e-10, f"guard-stop: {key} differs by {worst[key]:.3e}"
