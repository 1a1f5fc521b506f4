"""Both CLIs as a long or careless run meets them (issue 19, docs/trace-format.md): memory flat however many samples
the trace gets, Ctrl-C or SIGTERM leaving a complete trace up to the last sample, a bad output path refused before
the first step. Each case runs the TypeScript CLI (node with tsx's loader: one process, so the signal reaches it)
and the NumPy reference's.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TS = ["node", "--import", "tsx", str(ROOT / "src" / "cli" / "sim.ts")]
PY = [sys.executable, "-m", "reference.sim"]
ENGINES = {"typescript": TS, "numpy": PY}


def falling_discs(count: int, steps: int, every: int) -> dict:
    """`count` sand grains raining into a box (the pile preset's materials), a trace sample every `every` steps."""
    pile = json.loads((ROOT / "public" / "scenes" / "pile.json").read_text())
    pile["particles"][0].update(count=count, radius=[0.0008, 0.0012], box=[0, 0.02, 0.3, 0.9])
    for wall in pile["walls"]:
        for end in ("from", "to"):
            wall[end][1] = 1.0 if wall[end][1] == 0.5 else wall[end][1]
    pile.update(neighbor={"skin": 0.0002}, run={"steps": steps}, record={"every": every})
    return pile


def peak_rss_mb(command: list[str]) -> tuple[int, float, subprocess.CompletedProcess]:
    """Run `command` under a fresh Python whose only child it is: that child's peak RSS (MB), the wall time (s)."""
    probe = ("import json, resource, subprocess, sys, time; t = time.time(); "
             "r = subprocess.run(sys.argv[1:], capture_output=True, text=True); "
             "print(json.dumps([resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, time.time() - t, "
             "r.returncode, r.stderr[-2000:]]))")
    done = subprocess.run([sys.executable, "-c", probe, *command], cwd=ROOT, capture_output=True, text=True, timeout=600)
    rss_kb, seconds, code, stderr = json.loads(done.stdout)
    return rss_kb // 1024, seconds, subprocess.CompletedProcess(command, code, "", stderr)


def check_streamed(path: Path, samples: int) -> None:
    """The file's layout, line by line (a 1 GB trace is not loaded whole): the header, one sample a line, the end.
    Every line is a sample of the next step (read from its head); the first and the last are parsed whole (parsing
    all of 300 MB of JSON would be most of this test's time, and the writer writes every line alike)."""
    with path.open() as f:
        header = f.readline()
        assert header.startswith('{"format":"dem2d-trace"') and header.rstrip("\n").endswith('"samples":[')
        count, line, previous = 0, "", ""
        for line in f:
            if line.startswith("],"):
                summary = json.loads("{" + line[2:])["summary"]
                break
            text = line[1:] if count else line
            assert text.startswith('{"step":%d,' % count) and text.rstrip("\n").endswith("}"), f"sample {count}"
            if count == 0:
                assert json.loads(text)["step"] == 0
            previous = text
            count += 1
    assert count == samples and line.startswith("],")
    last = json.loads(previous)
    assert summary["stoppedBy"] == "steps" and summary["steps"] == last["step"] + 1


# Memory: 5,000 discs, a sample every step (0.33 MB of JSON each in TypeScript: 500 steps write 165 MB). The
# trace held in memory would grow by 0.24 MB a sample (six float64 arrays of 5,000) and more as text: 400 samples
# about 100 MB, 2.4 times the 40 MB bound. Streamed, the peak RSS after 500 samples is that after 100 within 40 MB
# (measured with 10,000 discs and 2,000 samples: 131 and 132 MB after 200 and 2,000; the reference 47 MB after 40 and
# after 200). The reference steps 5,000 discs about 30 times a second here, so it runs 40 and 300 steps: 260 samples
# held would be over 60 MB. (The 20,000-disc bar: bench/robustness-bench.ts.)
MEMORY = {"typescript": (100, 500), "numpy": (40, 300)}


@pytest.mark.parametrize("engine", list(ENGINES))
def test_memory_stays_flat_however_many_samples(engine: str, tmp_path: Path) -> None:
    scene = tmp_path / "rain.json"
    scene.write_text(json.dumps(falling_discs(5_000, 10, 1)))
    out = tmp_path / "trace.json"
    peaks = []
    for steps in MEMORY[engine]:
        rss, seconds, done = peak_rss_mb(ENGINES[engine] + [str(scene), "--steps", str(steps), "--out", str(out)])
        assert done.returncode == 0, done.stderr
        check_streamed(out, steps)
        peaks.append(rss)
        print(f"{engine}: {steps} samples of 5,000 discs, peak RSS {rss} MB, {seconds:.1f} s, "
              f"trace {out.stat().st_size / 1e6:.0f} MB")
        out.unlink()
    assert peaks[1] < peaks[0] + 40, f"{engine}: peak RSS {peaks[0]} MB after {MEMORY[engine][0]} samples, {peaks[1]} MB after {MEMORY[engine][1]}"
    assert peaks[1] < 300


def wait_for_samples(path: Path, lines: int, timeout: float) -> None:
    end = time.time() + timeout
    while time.time() < end:
        if path.exists() and path.read_text().count("\n") >= lines:
            return
        time.sleep(0.1)
    raise AssertionError(f"no {lines - 1} samples in {path} after {timeout} s")


@pytest.mark.parametrize("engine, sig", [("typescript", signal.SIGINT), ("typescript", signal.SIGTERM),
                                         ("numpy", signal.SIGINT), ("numpy", signal.SIGTERM)])
def test_a_signal_leaves_a_complete_trace_up_to_the_last_sample(engine: str, sig: signal.Signals, tmp_path: Path) -> None:
    scene = tmp_path / "rain.json"
    scene.write_text(json.dumps(falling_discs(600, 10_000_000, 20)))  # a run that would take days
    out, csv = tmp_path / "trace.json", tmp_path / "trace.csv"
    started = time.time()
    run = subprocess.Popen(ENGINES[engine] + [str(scene), "--out", str(out), "--csv", str(csv)], cwd=ROOT,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_for_samples(out, 3, 60)  # the header line and two samples
        time.sleep(max(0.0, 1.0 - (time.time() - started)))  # "Ctrl-C after a second"
        run.send_signal(sig)
        stdout, stderr = run.communicate(timeout=60)
    finally:
        if run.poll() is None:
            run.kill()
    assert run.returncode == (130 if sig == signal.SIGINT else 143), stderr
    assert "Traceback" not in stderr
    trace = json.loads(out.read_text())  # a complete document
    summary = trace["summary"]
    assert summary["stoppedBy"] == "interrupted"
    assert summary["error"] == f"interrupted at step {summary['steps']} ({sig.name})"
    assert f"interrupted at step {summary['steps']}" in stderr
    steps = [s["step"] for s in trace["samples"]]
    assert len(steps) >= 2 and steps == list(range(0, 20 * len(steps), 20)) and steps[-1] < summary["steps"]
    rows = csv.read_text().splitlines()
    assert rows[0] == "step,time,id,x,y,angle,vx,vy,spin" and len(rows) == 1 + 600 * len(steps)


@pytest.mark.parametrize("engine", list(ENGINES))
@pytest.mark.parametrize("flag", ["--out", "--csv"])
def test_a_bad_output_path_is_refused_before_the_first_step(engine: str, flag: str, tmp_path: Path) -> None:
    scene = tmp_path / "rain.json"
    scene.write_text(json.dumps(falling_discs(600, 1_000_000_000, 100)))  # a run that would never end
    for bad in (tmp_path / "no" / "such" / "dir" / "trace.json", tmp_path):  # a missing folder, a folder
        started = time.time()
        done = subprocess.run(ENGINES[engine] + [str(scene), flag, str(bad)], cwd=ROOT, capture_output=True,
                              text=True, timeout=120)
        assert done.returncode == 2, done.stderr
        assert f"{flag} {bad}: cannot write there" in done.stderr and "Traceback" not in done.stderr
        assert done.stdout == ""  # no summary: no step was run
        assert time.time() - started < 60


@pytest.mark.parametrize("engine", list(ENGINES))
def test_no_traceback_for_hostile_files_through_the_cli(engine: str, tmp_path: Path) -> None:
    base = (ROOT / "public" / "scenes" / "two-discs.json").read_text()
    cases = {
        "surrogate.json": base.replace('"name": "two-discs"', '"name": "a\\ud800b"').encode(),
        "bigint.json": base.replace('"version": 1', '"version": 1, "thickness": 1' + "0" * 5000).encode(),
        "latin1.json": base.replace("two-discs", "two-d\xefscs").encode("latin-1"),
        "tiny.json": base.replace('"radius": 0.01', '"radius": 1e-100').encode(),
    }
    for name, data in cases.items():
        (tmp_path / name).write_bytes(data)
        done = subprocess.run(ENGINES[engine] + [str(tmp_path / name)], cwd=ROOT, capture_output=True, text=True,
                              timeout=120)
        assert done.returncode == 2, (name, done.stderr)
        assert "Traceback" not in done.stderr and "    at " not in done.stderr, (name, done.stderr)
