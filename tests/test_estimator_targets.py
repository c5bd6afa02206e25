"""Slow study: the shipped MS-LSTM off its training set, against issue 16's targets
(item 5), on the ``sensing`` suite's held-out squeezes and the paper's own pinches.

Each trial is the suite's (the same tasks, points and seeds as ``glbench run sensing``
at seed 0), with force feedback on ``ms-lstm``; the study also notes every mode the
estimator said. Per task it prints the force's deviation rate — |sensor − set| / set,
the figure the paper's 1.6 % (Table III) and 2.15 % (Table IV) are — and the held
estimate's error against the sensor, |estimate − sensor| / sensor.

The targets:

* no pinch at 52, 60 or 78 rpm, frictionless or with friction, is ever read as enveloping;
* the deviation rate's mean ≤ 1.6 % on the frictionless sensor at 52, 60 and 78 rpm,
  ≤ 3 % with friction 0.3 and 0.9 on its faces, ≤ 5 % on the square and hexagonal prisms.

Run: ``pytest -m slow -s tests/test_estimator_targets.py`` (about 2 minutes on two cores).
"""

from __future__ import annotations

import dataclasses
import multiprocessing
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import pytest

from glbench.bench import entries as entries_module
from glbench.bench.kinds import KINDS
from glbench.bench.runner import expand
from glbench.bench.spec import load_suite
from tests.conftest import ModesSaid

ENTRY = "gl-robot/ms-lstm/force-feedback"
TARGETS = {
    "squeeze-parallel": 0.016,
    "squeeze-parallel-52rpm": 0.016,
    "squeeze-parallel-78rpm": 0.016,
    "squeeze-parallel-friction-03": 0.03,
    "squeeze-parallel-friction-09": 0.03,
    "squeeze-enveloping-square": 0.05,
    "squeeze-enveloping-hexagon": 0.05,
}
"""Each task's target for the mean deviation rate."""
PINCHES = tuple(t for t in TARGETS if t.startswith("squeeze-parallel"))
"""The tasks where a mode other than parallel is a false switch."""


def _trial(args: tuple[str, str, dict, dict, int]) -> tuple[str, dict, str, dict, set]:
    task, kind, params, point, seed = args
    make = entries_module.make_estimator
    made: list[ModesSaid] = []

    def noted(*a: Any, **k: Any) -> ModesSaid:  # the entry's estimator, noting its modes
        made.append(ModesSaid(make(*a, **k)))
        return made[-1]

    entries_module.make_estimator = noted  # type: ignore[assignment]
    try:
        r = KINDS[kind].run(params, point, seed, "transmission", entries_module.parse_entry(ENTRY))
    finally:
        entries_module.make_estimator = make
    return task, point, r.outcome, r.figures, set().union(*(m.modes for m in made))


@pytest.mark.slow
def test_the_estimator_meets_its_targets_off_its_training_set():
    sensing = load_suite("sensing")
    tasks = tuple(dataclasses.replace(t, repeats=1) for t in sensing.tasks if t.name in TARGETS)
    suite = dataclasses.replace(sensing, tasks=tasks, entries=(ENTRY,))
    jobs = [(t.task.name, t.task.kind, t.task.params, t.point, t.seed) for t in expand(suite, 0)]
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("fork")) as pool:
        results = list(pool.map(_trial, jobs))
    missed: list[str] = []
    for name, target in TARGETS.items():
        rows = [r for r in results if r[0] == name]
        assert rows, name
        failed = [f"{p} {o}" for _, p, o, _, _ in rows if o != "success"]
        deviation = [f["deviation_rate"] for _, _, o, f, _ in rows if o == "success"]
        error = [abs(f["estimate_error_n"]) / f["measured_force_n"] for _, _, o, f, _ in rows if o == "success"]
        switched = [p for _, p, _, _, said in rows if said - {"parallel", None}] if name in PINCHES else []
        mean = sum(deviation) / max(len(deviation), 1)
        print(
            f"{name}: {len(rows)} squeezes; deviation rate mean {100 * mean:.2f} % (max {100 * max(deviation):.1f} %, "
            f"target {100 * target:.1f} %); estimate error mean {100 * sum(error) / len(error):.2f} % "
            f"(max {100 * max(error):.1f} %); {len(switched)} read as enveloping; {len(failed)} not successes"
        )
        if failed:
            missed.append(f"{name}: {failed}")
        if switched:
            missed.append(f"{name}: read as enveloping at {switched}")
        if mean > target:
            missed.append(f"{name}: deviation rate {100 * mean:.2f} % > {100 * target:.1f} %")
    assert not missed, "\n".join(missed)
