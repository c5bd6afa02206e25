"""Suite speed: trials per second at 1 and 2 workers (parallel efficiency) on a fixed
set of trials, and the wall time of the ``quick`` suite (and, with ``--paper``, of the
``paper`` suite: tens of minutes on two cores), printed beside PyBullet's stepping-only
bound for the quick suite: every trial run once more in this process with
``stepSimulation`` timed, and those stepping times handed out in the runner's order
(longest first by its cost estimate) to as many cores — what the suite would take if
glbench added nothing to PyBullet's steps.

Each run writes into a fresh temporary folder, so nothing is resumed.

Run: ``.venv/bin/python benchmarks/suite_speed.py [--paper]``
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

from scale_model import makespan  # the benchmarks' folder is on the path when run as a script
from sim_speed import timed_loop

from glbench.bench.runner import expand, run_suite, run_trial, trial_cost
from glbench.bench.spec import SuiteSpec, load_suite, load_task

EFFICIENCY_TASKS = ("squeeze-quick", "pullout-quick")
"""The trials the efficiency is measured on: 20 of them, 0.4–4 s each."""


def _timed(suite: SuiteSpec, workers: int) -> tuple[int, float]:
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        run_suite(suite, Path(tmp) / "run", seed=0, workers=workers, progress=None)
        return len(expand(suite, 0)), time.perf_counter() - t0


def _stepping_bound_s(suite: SuiteSpec, cores: int) -> tuple[float, float]:
    """(PyBullet's stepping time summed over the suite's trials, its makespan on
    ``cores`` in the runner's order) [s]."""
    stepping = []
    for trial in sorted(expand(suite, 0), key=lambda t: (-trial_cost(t), t.trial_id)):
        with timed_loop() as (_, steps):
            run_trial(trial, "transmission")
        stepping.append(steps.seconds)
    return sum(stepping), makespan(stepping, cores, 0.0)


def _reference_s() -> float:
    """A fixed pure-Python loop's time [s]: the machine's speed at the time of the run
    (on a shared VM it varies; compare suite times only at like reference times)."""
    t0 = time.perf_counter()
    total = 0
    for i in range(5_000_000):
        total += i * i
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--paper", action="store_true", help="also time the paper suite")
    args = parser.parse_args()
    print(f"machine: {os.cpu_count()} cores; reference loop {_reference_s():.2f} s")
    probe = SuiteSpec("probe", tuple(load_task(t) for t in EFFICIENCY_TASKS))
    rates = {}
    for workers in (1, 2):
        n, wall = _timed(probe, workers)
        rates[workers] = n / wall
        print(f"  {n} trials at {workers} worker(s): {wall:6.1f} s, {rates[workers]:.2f} trials/s")
    print(f"  parallel efficiency at 2 workers: {rates[2] / (2 * rates[1]) * 100:.0f} %")
    suites = ["quick", "paper"] if args.paper else ["quick"]
    cores = os.cpu_count() or 1
    for name in suites:
        suite = load_suite(name)
        n, wall = _timed(suite, cores)
        print(f"  suite {name}: {n} trials in {wall:.1f} s ({n / wall:.2f} trials/s) at {cores} workers")
        if name == "quick":
            total, bound = _stepping_bound_s(suite, cores)
            print(f"    PyBullet's stepping alone: {total:.1f} s over its trials, {bound:.1f} s at {cores} workers")
    print(f"reference loop after: {_reference_s():.2f} s")


if __name__ == "__main__":
    main()
