"""Simulation speed: what glbench's Python costs per physics step, against PyBullet's
own stepping in the same trials.

Each trial below runs twice in this process (the first run loads the modules and the
caches, as a pool worker's first trial does); the second is measured. Its cost per step
is the time of the control loop's ticks (read, estimate, control, drive, springs, step,
checks, the protocol's observers) over the number of physics steps; the in-loop
``stepSimulation`` time is PyBullet's stepping inside those very ticks, the same
scene with the same torques applied. Their ratio is the per-step overhead (issue
targets: at most 1.5× at ``transmission``, 1.1× at ``linkage``). The trial's wall
time is printed beside its stepping-only bound.

Run: ``.venv/bin/python benchmarks/sim_speed.py [--fidelity transmission|linkage|both]``
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import pybullet as pb

from glbench.bench.runner import expand, run_trial
from glbench.bench.spec import SuiteSpec, load_task
from glbench.trials.loop import ControlLoop

TRIALS = (
    ("squeeze-quick", "gl-robot/ms-lstm/force-feedback", 0),
    ("pullout-quick", "gl-robot/ms-lstm/force-feedback", 0),
    ("pullout-enveloping-quick", "gl-robot/model/current-limit", 0),
    ("pick-lift-quick", "gl-robot/model/current-limit", 0),
    ("pick-lift-quick", "gl-robot/ms-lstm/force-feedback", 1),
)
"""(task, entry, index of the entry's trial in the task): a transmission pinch, pull-outs
in both modes and two UR5 picks."""


class _Timer:
    """Seconds and calls accumulated inside a wrapped function."""

    def __init__(self) -> None:
        self.seconds = 0.0
        self.calls = 0

    def wrap(self, fn: Callable[..., Any]) -> Callable[..., Any]:
        def timed(*args: Any, **kwargs: Any) -> Any:
            t0 = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                self.seconds += time.perf_counter() - t0
                self.calls += 1

        return timed


@contextmanager
def timed_loop() -> Iterator[tuple[_Timer, _Timer]]:
    """(the control loop's ticks, PyBullet's steps), timed while the block runs."""
    ticks, steps = _Timer(), _Timer()
    real_tick, real_step = ControlLoop.tick, pb.stepSimulation
    ControlLoop.tick = ticks.wrap(real_tick)  # type: ignore[method-assign]
    pb.stepSimulation = steps.wrap(real_step)
    try:
        yield ticks, steps
    finally:
        ControlLoop.tick = real_tick  # type: ignore[method-assign]
        pb.stepSimulation = real_step


def _measure(task: str, entry: str, index: int, fidelity: str) -> None:
    trials = [t for t in expand(SuiteSpec("speed", (load_task(task),)), 0) if t.entry == entry]
    trial = trials[index]
    run_trial(trial, fidelity)  # warm: modules, meshes, the model file
    with timed_loop() as (ticks, steps):
        t0 = time.perf_counter()
        record = run_trial(trial, fidelity)
        wall = time.perf_counter() - t0
    n = max(1, steps.calls)
    print(
        f"{task:26s} {entry:34s} {record['outcome']:10s} {n:6d} steps  "
        f"loop {ticks.seconds / n * 1e6:6.0f} µs/step  stepSimulation {steps.seconds / n * 1e6:6.0f} µs/step  "
        f"overhead {ticks.seconds / steps.seconds:5.2f}×  trial {wall:6.2f} s (stepping alone {steps.seconds:5.2f} s)"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--fidelity", choices=("transmission", "linkage", "both"), default="both")
    args = parser.parse_args()
    fidelities = ("transmission", "linkage") if args.fidelity == "both" else (args.fidelity,)
    for fidelity in fidelities:
        print(f"fidelity {fidelity}:")
        for task, entry, index in TRIALS:
            _measure(task, entry, index, fidelity)


if __name__ == "__main__":
    main()
