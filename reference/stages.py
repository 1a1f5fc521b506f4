"""Staged runs (docs/model-decisions.md "Staged runs"; PFC's FISH workflow as data), written from that text.

A scene's `stages` run in order. A stage starts between steps and changes, in this order: the live parameters
(materials, gravity, local damping, fraction), the walls in index order (servo set or ended first, then the
velocity and spin, re-basing the wall's exact motion at the present time), the loads, the bonds ("make": the
scene's specs at the present positions), the sampling interval; with parameters or bonds changed, dt_crit is
re-estimated from the contacts of the last step. It ends at the first of its conditions, tested after each of its
steps on the values that step measured at its time t (the step's result), or at its step cap.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .bonds import contact_bond_keys, initial_bond_state, make_bonds
from .contacts import find_contacts
from .growth import grown_scene, ledger_started
from .guards import effective_scene, remove_outside
from .periodic import wrap_state
from .state import Scene, SimulationError, State
from .step import step
from .timestep import critical_time_step

DEFAULT_MAX_STEPS = 1_000_000  # a stage's step cap without `maxSteps`
LIVE_MATERIAL_KEYS = {"friction": "friction", "rollingFriction": "rolling_friction", "restitution": "restitution",
                      "normalStiffness": "normal_stiffness", "shearStiffness": "shear_stiffness"}


@dataclass
class StageRecord:
    """A stage that started: its run steps start..end-1, times (s), why it ended (None while it runs)."""

    name: str
    start: int
    end: int
    start_time: float
    end_time: float
    ended_by: str | None = None

    def as_trace(self) -> dict:
        return {"name": self.name, "start": self.start, "end": self.end, "startTime": self.start_time,
                "endTime": self.end_time, "endedBy": self.ended_by}


def wall_index(names: tuple, ref: str) -> int:
    """The wall a stage names: the first whose `name` is `ref`, else `ref` read as a decimal index; -1 for none."""
    if ref in names:
        return names.index(ref)
    if ref.isascii() and ref.isdigit() and (ref == "0" or not ref.startswith("0")) and int(ref) < len(names):
        return int(ref)
    return -1


def peak_wall(names: tuple, stage: dict) -> int:
    """The wall `peakDrop` watches: `peakWall`, else the one wall whose velocity the stage sets (-1: none/several)."""
    until = stage.get("until", {})
    if "peakWall" in until:
        return wall_index(names, until["peakWall"])
    moved = [ref for ref, change in stage.get("walls", {}).items() if "velocity" in change]
    return wall_index(names, moved[0]) if len(moved) == 1 else -1


def last_step_contacts(scene: Scene, state: State):
    """The contacts the step from `state` computed (stage 0-2 of step.py at that state), for the re-estimate of
    dt_crit at a stage's start; `state` the one before the last step (the initial state for stage 0)."""
    scene = grown_scene(scene, state.step)
    state = wrap_state(scene, remove_outside(scene, state))
    scene = effective_scene(scene, state)
    skip = contact_bond_keys(scene, state.bonds) if scene.bonds is not None else None
    return scene, find_contacts(scene, state.position, state.wall_from, state.wall_to, skip_pairs=skip)


def _rebase(scene: Scene, state: State, k: int, velocity, spin: float) -> Scene:
    """Wall k moves from the present time t_s at `velocity`, `spin`, from where it is: pivot_0 = p(t_s) - v t_s,
    each end_0 = pivot_0 + Rot(-w t_s)(end(t_s) - p(t_s))."""
    t = state.time
    back = -spin * t
    c, s = math.cos(back), math.sin(back)
    p = state.wall_pivot[k]
    px, py = p[0] - velocity[0] * t, p[1] - velocity[1] * t

    def relative(end):
        dx, dy = end[0] - p[0], end[1] - p[1]
        return [px + (c * dx - s * dy), py + (s * dx + c * dy)]

    arrays = {key: getattr(scene, key).copy() for key in ("wall_from0", "wall_to0", "wall_pivot0", "wall_velocity",
                                                            "wall_spin")}
    arrays["wall_from0"][k] = relative(state.wall_from[k])
    arrays["wall_to0"][k] = relative(state.wall_to[k])
    arrays["wall_pivot0"][k] = [px, py]
    arrays["wall_velocity"][k] = velocity
    arrays["wall_spin"][k] = spin
    return replace(scene, **arrays)


def _with_walls(scene: Scene, state: State, stage: dict) -> tuple[Scene, State]:
    """Step 2 of a stage's start: each wall the stage names, in index order."""
    names = scene.wall_names
    changes = sorted((wall_index(names, ref), change) for ref, change in stage.get("walls", {}).items())
    if not changes:
        return scene, state
    count = scene.wall_count
    servo = scene.wall_servo.copy() if scene.wall_servo is not None else np.zeros(count, bool)
    fields = {key: (getattr(scene, key).copy() if getattr(scene, key) is not None else np.zeros(count))
              for key in ("wall_servo_stress", "wall_servo_gain", "wall_servo_max_speed")}
    # the velocity each wall moves at now: a servo wall's the state's, the others' the scene's
    now = state.wall_velocity.copy() if state.wall_velocity is not None else scene.wall_velocity.copy()
    for k, change in changes:
        if "servo" in change:
            target = change["servo"]
            servo[k] = target is not None
            fields["wall_servo_stress"][k] = target["stress"] if target is not None else 0.0
            fields["wall_servo_gain"][k] = target["gain"] if target is not None else 0.0
            fields["wall_servo_max_speed"][k] = target["maxSpeed"] if target is not None else 0.0
        if change.get("servo", False) is None:
            scene = _rebase(scene, state, k, change.get("velocity", [0.0, 0.0]), change.get("spin", 0.0))
        elif "velocity" in change or "spin" in change:
            scene = _rebase(scene, state, k, change.get("velocity", list(now[k])), change.get("spin", scene.wall_spin[k]))
        if not servo[k]:
            now[k] = scene.wall_velocity[k]
    scene = replace(scene, wall_servo=servo, **fields)
    return scene, replace(state, wall_velocity=now if scene.has_servo else None)


def _with_parameters(scene: Scene, stage: dict) -> Scene:
    """Step 1 of a stage's start: materials, gravity, local damping, fraction."""
    materials = scene.materials
    for name, change in stage.get("materials", {}).items():
        m = materials.names.index(name)
        updates = {}
        for key, value in change.items():
            array = getattr(materials, LIVE_MATERIAL_KEYS[key])
            array = np.zeros(len(materials.names)) if array is None else array.copy()
            array[m] = value
            updates[LIVE_MATERIAL_KEYS[key]] = array
        materials = replace(materials, **updates)
    scene = replace(scene, materials=materials)
    if "gravity" in stage:
        scene = replace(scene, gravity=np.array(stage["gravity"], dtype=np.float64))
    if "localDamping" in stage:
        scene = replace(scene, local_damping=stage["localDamping"])
    if "fraction" in stage:
        scene = replace(scene, time_step=replace(scene.time_step, fraction=stage["fraction"]))
    return scene


def start_stage(scene: Scene, state: State, before_last: State, stage: dict) -> tuple[Scene, State]:
    """A stage's changes, in the documented order; `before_last` is the state the last step started from."""
    live = any(key in stage for key in ("materials", "gravity", "localDamping", "fraction"))
    scene = _with_parameters(scene, stage)
    scene, state = _with_walls(scene, state, stage)
    if "loads" in stage:
        load = scene.load.copy() if scene.load is not None else np.zeros((scene.particle_count, 2))
        for entry in stage["loads"]:
            load[entry["disc"]] = entry["force"]
        scene = replace(scene, load=load)
    if stage.get("bonds") == "make":
        bonds = make_bonds(list(scene.bond_specs), state.position, scene.radius, scene.driven, scene.disc_material,
                           scene.materials.names, scene.thickness, periodic=scene.periodic)
        scene = replace(scene, bonds=bonds)
        state = replace(state, bonds=initial_bond_state(bonds), bond_breaks=())
    if live or stage.get("bonds") == "make":
        # the contacts of the last step, with the bonds intact now (a staged bond is not a contact)
        effective, contacts = last_step_contacts(scene, replace(before_last, bonds=state.bonds))
        dt_critical = critical_time_step(effective, contacts, state.bonds.intact if state.bonds is not None else None)
        dt = state.dt
        if scene.time_step.mode == "auto" and math.isfinite(dt_critical):
            dt = scene.time_step.fraction * dt_critical
        state = replace(state, dt=dt, dt_critical=dt_critical)
    return scene, state


def stage_ended(scene: Scene, stage: dict, steps: int, start: State, before: State, after: State, result,
                peak: list[float]) -> str | None:
    """Why the stage ends after this step (None: it goes on): `steps` its steps so far this one included, `start`
    the state at the stage's start, `before` and `after` this step's states, `result` what it measured at t;
    `peak` holds the largest load of the stage so far (updated here)."""
    until = stage.get("until")
    names = scene.wall_names
    ended = None
    if until is not None:
        def force(ref_index: int) -> float:
            fx, fy = result.wall_force[ref_index]
            return math.sqrt(fx * fx + fy * fy)

        def crosses(value: float, threshold: dict) -> bool:
            return value > threshold["above"] if "above" in threshold else value < threshold["below"]

        if "steps" in until and steps >= until["steps"]:
            ended = "steps"
        elif "time" in until and before.time + before.dt - start.time >= until["time"]:
            ended = "time"
        elif ("ratio" in until and result.ratio is not None and result.ratio < until["ratio"]
              and ledger_started(scene, result.step)):
            ended = "ratio"
        elif "wallForce" in until and crosses(force(wall_index(names, until["wallForce"]["wall"])), until["wallForce"]):
            ended = "wallForce"
        elif "wallDisplacement" in until:
            k = wall_index(names, until["wallDisplacement"]["wall"])
            dx, dy = before.wall_pivot[k] - start.wall_pivot[k]
            if math.sqrt(dx * dx + dy * dy) > until["wallDisplacement"]["above"]:
                ended = "wallDisplacement"
        if ended is None and ("stress" in until or "porosity" in until):
            circle = (until.get("stress") or until.get("porosity"))["circle"]
            m = result.measurements[scene.measure_names.index(circle)]
            if "stress" in until:
                xx, xy, _, yy = m["stress"]
                component = until["stress"]["component"]
                value = {"xx": xx, "yy": yy, "xy": xy}.get(component, (xx + yy) / 2)
                if crosses(value, until["stress"]):
                    ended = "stress"
            if ended is None and "porosity" in until and crosses(m["porosity"], until["porosity"]):
                ended = "porosity"
        if (ended is None and "bondsBroken" in until
                and len(after.bond_breaks) - len(start.bond_breaks) >= until["bondsBroken"]):
            ended = "bondsBroken"
        if "peakDrop" in until:
            load = force(peak_wall(names, stage))
            peak[0] = max(peak[0], load)
            if ended is None and peak[0] > 0 and load < (1 - until["peakDrop"]) * peak[0]:
                ended = "peakDrop"
    if ended is None and steps >= stage.get("maxSteps", DEFAULT_MAX_STEPS):
        ended = "maxSteps"
    return ended


@dataclass
class StagedRun:
    """What `run_stages` returns to run.py: the scene and state at the end, the last result, the records."""

    scene: Scene
    state: State
    last: object
    samples: list
    records: list[StageRecord]
    stopped_by: str
    error: str | None
    late_breaks: tuple


def run_stages(scene: Scene, state: State, limit: int | None, every: int | None, no_pull: bool, on_sample,
               keep_samples: bool, stop_requested) -> StagedRun:
    """The stages in order (docs/model-decisions.md "Staged runs"); `limit` caps the run's steps (--steps)."""
    stages = scene.stages
    every = scene.record.every if every is None else every
    records: list[StageRecord] = []
    samples = []
    result = None
    before_last = state
    stopped_by, error, late_breaks = "stages", None, ()
    done = 0
    for index, stage in enumerate(stages):
        scene, state = start_stage(scene, state, before_last, stage)
        every = stage.get("record", {}).get("every", every)
        record = StageRecord(stage["name"], state.step, state.step, state.time, state.time)
        records.append(record)
        if "until" not in stage and "maxSteps" not in stage:
            record.ended_by = "instant"
            continue
        start, steps, peak = state, 0, [0.0]
        while record.ended_by is None:
            reason = stop_requested() if stop_requested is not None else None
            if reason:
                stopped_by, error = "interrupted", f"interrupted at step {state.step} ({reason})"
                record.ended_by = "interrupted"
                break
            try:
                after, result = step(scene, state, no_pull=no_pull)
            except SimulationError as stop:
                stopped_by, error, late_breaks = "guard", str(stop), stop.bond_breaks
                record.ended_by = "guard"
                break
            steps += 1
            done += 1
            ended = stage_ended(scene, stage, steps, start, state, after, result, peak)
            last = limit is not None and done >= limit
            if result.step % every == 0 or ended is not None or last:
                if keep_samples:
                    samples.append(result)
                if on_sample is not None:
                    on_sample(result, index)
            before_last, state = state, after
            record.end, record.end_time = state.step, state.time
            record.ended_by = ended
            if last:  # the run's cap: it ends here, in this stage or at its end
                if ended is None:
                    record.ended_by = "runSteps"
                if ended is None or index < len(stages) - 1:
                    stopped_by = "steps"
                break
        if stopped_by != "stages":
            break
    return StagedRun(scene, state, result, samples, records, stopped_by, error, late_breaks)
