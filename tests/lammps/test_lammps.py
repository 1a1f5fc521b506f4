"""Our engine against LAMMPS (issue 5): a scene exported by `npm run export:lammps` runs in LAMMPS (the PyPI build
with GRANULAR, installed into .venv by `npm test`) serially and on 2 MPI ranks, and agrees with our engine on the
kinetic energy's history; the 2-rank run equals the serial one. The deck is the way to scale out (README)."""
from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
VENV = ROOT / ".venv" / "bin"
TSX = ROOT / "node_modules" / ".bin" / "tsx"
SCENE = Path(__file__).resolve().parent / "drops.json"

pytestmark = pytest.mark.skipif(not (VENV / "lmp").exists(), reason="LAMMPS not installed (npm test installs it)")


def kinetic_from_log(log: Path) -> dict[int, float]:
    """step -> translational + rotational kinetic energy of the free discs, from the thermo table."""
    rows: dict[int, float] = {}
    table = False
    for line in log.read_text().splitlines():
        parts = line.split()
        if parts[:2] == ["Step", "Time"]:
            table = True
            continue
        if table and len(parts) == 4 and parts[0].isdigit():
            rows[int(parts[0])] = float(parts[2]) + float(parts[3])
        elif table and rows:
            table = False
    return rows


# The pip package's MPICH (ch4) polls for messages without yielding: on 2 cores shared with the suite's other runs,
# each of the 4-disc run's 8,000 steps waited for the other rank to be scheduled (measured beside 3 other jobs:
# 32 s of wall and 18 s of CPU against 0.2 s serially). Told to sleep after polls that find nothing (MPICH's progress
# throttle with its heavy yield), the same run took 6.7 s and 3.5 s of CPU: the answer is the same, only the wait
# changes. (bench/lammps-bench.ts, which measures speed, runs MPICH as shipped, on a quiet machine.)
MPI_YIELD = {"MPIR_CVAR_CH4_PROGRESS_THROTTLE": "1", "MPIR_CVAR_ENABLE_HEAVY_YIELD": "1"}


def run_lammps(deck: Path, ranks: int) -> dict[int, float]:
    log = deck / f"log.{ranks}"
    cmd = [str(VENV / "lmp"), "-in", "in.dem2d", "-log", log.name, "-screen", "none"]
    if ranks > 1:
        cmd = [str(VENV / "mpirun"), "-np", str(ranks)] + cmd
    subprocess.run(cmd, cwd=deck, check=True, capture_output=True, text=True, timeout=300, env={**os.environ, **MPI_YIELD})
    return kinetic_from_log(log)


def test_an_exported_scene_runs_in_lammps_serially_and_on_two_ranks_and_agrees(tmp_path: Path) -> None:
    deck = tmp_path / "deck"
    subprocess.run([str(TSX), str(ROOT / "src" / "cli" / "export-lammps.ts"), str(SCENE), str(deck)], cwd=ROOT, check=True,
                   capture_output=True, text=True)
    serial = run_lammps(deck, 1)
    parallel = run_lammps(deck, 2)
    ours_trace = tmp_path / "ours.json"
    subprocess.run([str(TSX), str(ROOT / "src" / "cli" / "sim.ts"), str(SCENE), "--out", str(ours_trace)], cwd=ROOT, check=True,
                   capture_output=True, text=True)
    ours = {s["step"]: s["energy"]["kinetic"] for s in json.loads(ours_trace.read_text())["samples"]}
    steps = sorted(set(ours) & set(serial))
    assert len(steps) >= 30
    # Domain decomposition does not change LAMMPS's answer here (4 discs; the same sums in the same order).
    for s in steps:
        assert parallel[s] == pytest.approx(serial[s], rel=1e-9)
    # Against our engine, over three bounces of each disc: within 2 % of the peak kinetic energy. The models agree
    # (same springs, friction, restitution, no pull), the integrators differ: leapfrog with the dashpot on
    # v(t - dt/2) and the scene's initial velocity at -dt/2 against LAMMPS's velocity Verlet, and LAMMPS's Coulomb
    # limit uses its own normal force. Measured: 0.75 % (the first bounce 0.03 %).
    peak = max(ours[s] for s in steps)
    worst = max(abs(serial[s] - ours[s]) for s in steps) / peak
    print("LAMMPS against dem2d, kinetic energy, worst relative to the peak:", worst)
    assert worst < 0.02
