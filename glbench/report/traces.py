"""The current traces of the paper's Fig. 6: GL-Robot closing in parallel mode and
closing through the switch onto a graded cylinder (enveloping), each on the headline
entry.

Where the run stored its trials' traces (``glbench run --traces``), they are the run's
own: the headline entry's first parallel squeeze and its first mode-switch closing
(:func:`traces_from_run`). Otherwise the report closes two grasps itself
(:func:`switch_traces`: a block pinch and the mode-switch task's first cylinder, at its
speed and set force and the run's seed and fidelity; 2 × :data:`RUN_S` of simulated
time). A trace holds what the driver reported and what the estimator said (the
estimate's mode), and the ground-truth first proximal or intermediate contact (the true
switch) for comparison; the true switch is read from the simulator, never by the
estimator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from glbench.bench.kinds.mode_switch import ModeSwitch

__all__ = ["OPEN_DEG", "PINCH_THETA1_DEG", "RUN_S", "SwitchTrace", "switch_traces", "traces_from_run"]

OPEN_DEG = 3.0
"""Both closings start 3° of θ1 before their contact, as the mode-switch kind's: about
1.5 s of free closing at 60 rpm (θ1 turns about 2°/s there), enough to show the
free-closing current's spread before the contact."""
PINCH_THETA1_DEG = 50.0
"""The pinched block's θ1 (the force sensor's middle pose, Table III)."""
RUN_S = 3.0
"""Each closing runs 3 s, as the mode-switch kind's: the free closing, the contact
(about 1.6 s in) and the force loop's rise."""


@dataclass(frozen=True)
class SwitchTrace:
    """One closing's trace.

    Attributes:
        label: what was grasped, and how (and where the trace comes from).
        t_s: tick times [s].
        current_a: the driver's current [A].
        enveloping: per tick, whether the estimator said ``enveloping``.
        detected_s: when the estimator first said ``enveloping`` [s], or None.
        true_switch_s: the first proximal or intermediate contact (ground truth) [s], or None.
    """

    label: str
    t_s: tuple[float, ...]
    current_a: tuple[float, ...]
    enveloping: tuple[bool, ...]
    detected_s: float | None
    true_switch_s: float | None


def switch_traces(mode_switch_params: dict[str, Any], seed: int, fidelity: str) -> list[SwitchTrace]:
    """Fig. 6's two closings for a mode-switch task's parameters (its first speed and
    cylinder), on :data:`~glbench.report.view.HEADLINE_ENTRY`.
    """
    from glbench.trials.pull import gl_block_bench, gl_cylinder_bench

    speed = float(mode_switch_params["speed_rpm"][0])
    cylinder = round(float(mode_switch_params["theta1_deg"][0]))
    force = float(mode_switch_params["set_force_n"])
    pinch = gl_block_bench(PINCH_THETA1_DEG, speed, fidelity, seed, open_deg=OPEN_DEG)
    wrap = gl_cylinder_bench(f"cylinder_switch_{cylinder}deg", speed, fidelity, seed, start_before_deg=OPEN_DEG)
    return [
        _close(
            pinch,
            f"parallel: a block pinched at θ1 = {PINCH_THETA1_DEG:g}°, {speed:g} rpm, {force:g} N set",
            force,
            speed,
        ),
        _close(wrap, f"enveloping: the {cylinder}° cylinder, {speed:g} rpm, {force:g} N set", force, speed),
    ]


def _close(bench: Any, label: str, force_n: float, speed_rpm: float) -> SwitchTrace:
    from glbench.bench.entries import make_controller, make_estimator, parse_entry
    from glbench.report.view import HEADLINE_ENTRY
    from glbench.sim.fixtures import Holder
    from glbench.trials.loop import ControlLoop

    entry = parse_entry(HEADLINE_ENTRY)
    rig = bench.squeeze.rig
    t: list[float] = []
    current: list[float] = []
    enveloping: list[bool] = []
    true_switch: float | None = None
    try:
        estimator = make_estimator(entry, bench.squeeze.setup, bench.normal_force_n)
        controller = make_controller(entry, estimator, force_n, speed_rpm)
        Holder(rig.world, bench.obj)
        loop = ControlLoop(rig, estimator, controller)

        def observe(reading: Any) -> None:
            nonlocal true_switch
            t.append(reading.t)
            current.append(reading.current_a)
            enveloping.append(loop.estimate is not None and loop.estimate.mode == "enveloping")
            if true_switch is None and rig.switch_contact_n() > ModeSwitch.CONTACT_N:
                true_switch = reading.t

        loop.observers.append(observe)
        loop.run(RUN_S)
    finally:
        rig.world.close()
    detected = next((ti for ti, e in zip(t, enveloping, strict=True) if e), None)
    t0 = t[0] if t else 0.0
    return SwitchTrace(
        label,
        tuple(ti - t0 for ti in t),
        tuple(current),
        tuple(enveloping),
        None if detected is None else detected - t0,
        None if true_switch is None or math.isnan(true_switch) else true_switch - t0,
    )


def traces_from_run(results: Path, report: dict[str, Any]) -> list[SwitchTrace] | None:
    """Fig. 6's two closings from the run's stored traces (``results/traces``): the
    headline entry's first parallel squeeze and first mode-switch closing; None unless
    the run stored both.
    """
    import numpy as np

    from glbench.bench.runner import TRACES_DIR
    from glbench.columnar import read_parquet
    from glbench.report.view import HEADLINE_ENTRY, RunView

    view = RunView(report)
    chosen = [
        ("parallel", view.trials("squeeze", entry=HEADLINE_ENTRY, grasp="parallel")),
        ("enveloping", view.trials("mode-switch", entry=HEADLINE_ENTRY)),
    ]
    out = []
    for mode, trials in chosen:
        paths = [results / TRACES_DIR / f"{t['trial_id']}.parquet" for t in trials]
        found = next(((t, p) for t, p in zip(trials, paths, strict=True) if p.is_file()), None)
        if found is None:
            return None
        trial, path = found
        columns, _ = read_parquet(path)
        rows = columns["loop"] == columns["loop"].max()  # the closing's loop (a set-up may come first)
        t = columns["t"][rows]
        enveloping = columns["estimate_mode"][rows] == "enveloping"
        zero = np.zeros(len(columns["t"]))
        switching = np.max(
            [columns.get(f"{f}_{p}_normal_n", zero) for f in ("r", "l") for p in ("proximal", "intermediate")], axis=0
        )  # a proximal or intermediate contact switches the grasp
        touched = np.flatnonzero(switching[rows] > ModeSwitch.CONTACT_N)
        point = ", ".join(f"{k} {v}" for k, v in trial["point"].items())
        out.append(
            SwitchTrace(
                f"{mode}: {trial['task']} ({point}), this run's trace",
                tuple(float(v - t[0]) for v in t),
                tuple(float(v) for v in columns["current_a"][rows]),
                tuple(bool(v) for v in enveloping),
                float(t[np.argmax(enveloping)] - t[0]) if enveloping.any() else None,
                float(t[touched[0]] - t[0]) if touched.size else None,
            )
        )
    return out
