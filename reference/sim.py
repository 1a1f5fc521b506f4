"""Command line: python -m reference.sim SCENE.json [--steps N] [--every K] [--out FILE] [--csv FILE]

Runs a scene with the NumPy reference, prints a summary, writes the trace as the run goes (docs/trace-format.md).
Every output is opened before the scene is built. SIGINT and SIGTERM end the run between steps and close the
trace (a complete document up to the last sample). Exit codes: 0 done, 1 an internal error (one line), 2 a bad
scene, option or output path, 3 a guard stopped the run (the trace up to it is written), 130 SIGINT, 143 SIGTERM.
"""
from __future__ import annotations

import argparse
import signal
import sys
from pathlib import Path

from .run import run_scene
from .scene import SceneError, build_scene, read_scene
from .trace import TraceWriter, csv_header, sample_csv_rows


def _fmt(value) -> str:
    return "undefined" if value is None else f"{value:.6g}"


def summary_lines(scene, result) -> list[str]:
    last = result.last
    ledger = last.ledger
    lines = [
        f"scene: {scene.name} ({scene.particle_count} discs, {scene.wall_count} walls)",
        f"steps: {result.steps} ({result.stopped_by}), time: {result.time:.6g} s",
        f"dt: {last.dt:.6g} s, dt_crit: {last.dt_critical:.6g} s ({scene.time_step.mode})",
        f"contacts: {last.contact_count}, unbalanced ratio: {_fmt(last.ratio)}  (at step {last.step})",
        "energy (J): kinetic {:.6g}, gravitational {:.6g}, strain {:.6g}".format(
            ledger.kinetic, ledger.gravitational, ledger.strain),
        "  dashpot {:.6g}, slip {:.6g}, local damping {:.6g}, boundary work {:.6g}, residual {:.6g}".format(
            ledger.dashpot, ledger.slip, ledger.local_damping, ledger.boundary_work, ledger.residual),
    ]
    if scene.has_bonds:
        lines.append(f"bonds: {scene.bonds.count} made, {last.bond_count} intact at step {last.step}, "
                     f"{len(result.bond_breaks)} broken; released {ledger.bond_break:.6g} J")
    if scene.relax is not None:  # docs/model-decisions.md "Relaxing initial overlaps"
        lines.append(f"relax: {scene.relax['iterations']} iterations, deepest overlap {scene.relax['before']:.3g} -> "
                     f"{scene.relax['after']:.3g} of the smaller radius")
    for report in scene.assemblies:  # docs/model-decisions.md "Graded assemblies", "Report"
        target = "none" if report["targetPorosity"] is None else f"{report['targetPorosity']:.6g}"
        passing = ", ".join(f"{d:.6g} m: {'undefined' if a is None else f'{a:.4g}'} % ({p:.6g})"
                            for d, p, a in report["grading"])
        lines.append(f"assembly: group {report['group']}, {report['count']} discs, porosity "
                     f"{report['porosity']:.6g} (target {target}); passing {passing}")
    for record in result.stages:  # docs/model-decisions.md "Staged runs"
        lines.append(f"stage {record.name}: steps {record.start}-{record.end}, ended by {record.ended_by}")
    for w, (fx, fy) in enumerate(last.wall_force):
        lines.append(f"wall {w}: force ({fx:.6g}, {fy:.6g}) N")
    return lines


def _open_output(flag: str, path: str):
    try:
        return open(path, "w", encoding="utf-8")  # noqa: SIM115 (closed at the end of main)
    except (OSError, ValueError) as error:
        raise SceneError(f"{flag} {path}: cannot write there ({getattr(error, 'strerror', None) or error})") from None


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m reference.sim", description=__doc__.splitlines()[0])
    parser.add_argument("scene", help="scene file (JSON, version 1)")
    parser.add_argument("--steps", type=int, help="run N steps (overrides the scene's run)")
    parser.add_argument("--every", type=int, help="a trace sample every K steps (overrides record.every)")
    parser.add_argument("--out", help="write the trace JSON here")
    parser.add_argument("--csv", help="write the per-disc CSV here")
    args = parser.parse_args(argv)
    if args.steps is not None and args.steps < 1:
        parser.error("--steps must be >= 1")
    if args.every is not None and args.every < 1:
        parser.error("--every must be >= 1")
    opened = []
    try:
        spec = read_scene(args.scene)
        out = _open_output("--out", args.out) if args.out else None
        if out is not None:
            opened.append((args.out, out))
        csv = _open_output("--csv", args.csv) if args.csv else None
        if csv is not None:
            opened.append((args.csv, csv))
        scene = build_scene(spec)
    except SceneError as error:
        for path, file in opened:  # nothing was run: no output file is left behind
            file.close()
            Path(path).unlink(missing_ok=True)
        print(f"error: {error}", file=sys.stderr)
        return 2
    for warning in scene.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    trace = TraceWriter(out, scene) if out is not None else None
    if csv is not None:
        csv.write(csv_header(scene) + "\n")

    def on_sample(sample, stage=None) -> None:  # stage: a staged run's stage index (docs "Staged runs")
        if trace is not None:
            trace.sample(sample, stage)
        if csv is not None:
            csv.write(sample_csv_rows(scene, sample))

    received: list[str] = []

    def on_signal(number, _frame) -> None:
        received.append(signal.Signals(number).name)

    previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        result = run_scene(scene, steps=args.steps, every=args.every, on_sample=on_sample, keep_samples=False,
                           stop_requested=lambda: received[0] if received else None)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    if trace is not None:
        trace.close(result)
    for _, file in opened:
        file.close()
    if result.last is not None:
        print("\n".join(summary_lines(scene, result)))
    if result.stopped_by == "interrupted":
        print(f"stopped: {result.error}; the outputs hold the samples up to it", file=sys.stderr)
        return 143 if received[0] == "SIGTERM" else 130
    if result.error is not None:
        print(f"stopped: {result.error}", file=sys.stderr)
        return 3
    return 0


def run(argv: list[str] | None = None) -> int:
    """main() under the one top-level handler: whatever happens, one line on stderr, never a traceback."""
    try:
        return main(argv)
    except KeyboardInterrupt:  # before or after the run's own handler
        print("interrupted", file=sys.stderr)
        return 130
    except SystemExit:
        raise
    except BaseException as error:  # noqa: BLE001 (the documented exit code 1 for anything unforeseen)
        print(f"internal error: {type(error).__name__}: {error}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(run())
