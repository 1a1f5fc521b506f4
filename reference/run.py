"""A run: steps until the scene's stopping rule, with trace samples at steps n % every == 0 and the last one.

A caller that writes the samples out as they come (the CLI's streamed trace, docs/trace-format.md) passes
`on_sample` and `keep_samples=False`, so the run holds one sample at a time; `stop_requested` (asked between
steps: the CLI's SIGINT and SIGTERM) ends the run with stopped_by "interrupted".
"""
from __future__ import annotations

from dataclasses import dataclass

from .state import Scene, SimulationError, State
from .growth import ledger_started
from .stages import run_stages
from .step import StepResult, initial_state, step


@dataclass(frozen=True)
class RunResult:
    samples: list[StepResult]
    last: StepResult  # what the last step saw (at its time t)
    final_state: State  # after the last step
    steps: int  # steps done
    time: float  # t after the last step, s
    stopped_by: str  # "steps" | "equilibrium" | "guard" | "interrupted"
    error: str | None = None  # why a guard or a signal stopped the run (its samples up to then are kept)
    removals: tuple[tuple[int, int, float], ...] = ()  # discs taken out of the run: (disc, step, time)
    # bond breaks in order of breaking: (bond, i, j, step, time, mode, x, y); a guard stop keeps those of its step
    bond_breaks: tuple = ()
    # periodic scenes: the image counters (N, 2) of the state the run ends with (the trace summary's `images`)
    images: object = None
    # staged runs: the stages that started (reference/stages.py StageRecord), in order; empty without stages
    stages: tuple = ()


def run_scene(scene: Scene, steps: int | None = None, every: int | None = None,
              state: State | None = None, no_pull: bool = True, on_sample=None, keep_samples: bool = True,
              stop_requested=None) -> RunResult:
    """Run `scene` from its initial state (or `state`).

    steps: overrides the scene's run with a plain run of that many steps; every: overrides record.every.
    on_sample(result): called with each sample as it is taken; keep_samples False keeps none in the result.
    stop_requested(): asked before each step; a non-empty answer (e.g. "SIGINT") ends the run there.
    """
    if scene.stages:
        limit, threshold = steps, None
    elif steps is None and scene.run.until_equilibrium:
        limit, threshold = scene.run.steps, scene.run.ratio
    else:
        limit, threshold = (scene.run.steps if steps is None else steps), None
    if limit is not None and limit < 1:
        raise ValueError("a run needs at least one step")
    state = initial_state(scene) if state is None else state
    if scene.stages:  # docs/model-decisions.md "Staged runs": the stages end the run; `steps` caps it
        staged = run_stages(scene, state, steps, every, no_pull, on_sample, keep_samples, stop_requested)
        final = staged.state
        return RunResult(samples=staged.samples, last=staged.last, final_state=final, steps=final.step,
                         time=final.time, stopped_by=staged.stopped_by, error=staged.error, removals=final.removals,
                         bond_breaks=final.bond_breaks + tuple(staged.late_breaks), images=final.images,
                         stages=tuple(staged.records))
    every = scene.record.every if every is None else every
    samples = []
    stopped_by = "steps"
    error = None
    result = None
    late_breaks = ()
    for n in range(limit):
        reason = stop_requested() if stop_requested is not None else None
        if reason:
            stopped_by, error = "interrupted", f"interrupted at step {state.step} ({reason})"
            break
        try:
            state, result = step(scene, state, no_pull=no_pull)
        except SimulationError as stop:
            stopped_by, error = "guard", str(stop)
            late_breaks = stop.bond_breaks
            break
        # with a radius expansion, no equilibrium stop before step N_e (docs "Graded assemblies")
        in_equilibrium = (threshold is not None and result.ratio is not None and result.ratio < threshold
                          and ledger_started(scene, result.step))
        last = in_equilibrium or n == limit - 1
        if n % every == 0 or last:
            if keep_samples:
                samples.append(result)
            if on_sample is not None:
                on_sample(result)
        if in_equilibrium:
            stopped_by = "equilibrium"
        if last:
            break
    return RunResult(samples=samples, last=result, final_state=state, steps=state.step, time=state.time,
                     stopped_by=stopped_by, error=error, removals=state.removals,
                     bond_breaks=state.bond_breaks + tuple(late_breaks), images=state.images)
