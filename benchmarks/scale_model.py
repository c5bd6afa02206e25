"""Scale model: the ``paper`` suite's wall time on clusters of 1–64 nodes of 2–16 cores,
projected from trial times measured here and the runner's scheduling.

1. Measure: a sample of the suite's trials, ``--per-group`` of each (task, entry) group
   spread over its points, run at two workers on this machine (as a pool runs them);
   a worker's start (its imports, before its first trial) is measured once.
2. Project: every trial of the suite takes its group's mean measured time; the trials
   are handed out longest first by the runner's cost estimate (as ``run_suite`` orders
   them, for either backend) to whichever of the cluster's cores is free first; each
   core pays the worker's start once. The makespan is the projected wall time.

The projection assumes cores as fast as this machine's and no contention between trials
on a node; it ignores the scheduler's latency (Ray's is milliseconds against trials of
seconds). ``--times FILE`` saves the measurement, and reuses it when the file exists.

Run: ``.venv/bin/python benchmarks/scale_model.py [--per-group 2] [--times times.json]``
"""

from __future__ import annotations

import argparse
import heapq
import json
import statistics
import subprocess
import sys
import time
from collections import defaultdict
from pathlib import Path

from glbench.bench.backends import BackendOptions, local_pool
from glbench.bench.runner import Trial, expand, trial_cost
from glbench.bench.spec import load_suite

NODES = (1, 2, 4, 8, 16, 32, 64)
CORES = (2, 4, 8, 16)
TARGET_S = 15 * 60.0
"""The wall time to fit: 15 minutes."""


def _group(trial: Trial) -> str:
    return f"{trial.task.name} {trial.entry}"


def _sample(trials: list[Trial], per_group: int) -> list[Trial]:
    by_group: dict[str, list[Trial]] = defaultdict(list)
    for t in trials:
        by_group[_group(t)].append(t)
    sample = []
    for members in by_group.values():
        k = min(per_group, len(members))
        sample += [members[round(i * (len(members) - 1) / max(1, k - 1))] for i in range(k)]
    return sample


def _worker_start_s() -> float:
    """A fresh interpreter's imports before its first trial [s]."""
    code = "import glbench.bench.kinds, glbench.bench.entries, glbench.sim.arm, glbench.sensing.ms_lstm"
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True)
    return time.perf_counter() - t0


def _measure(trials: list[Trial], per_group: int) -> dict[str, object]:
    sample = _sample(trials, per_group)
    print(f"measuring {len(sample)} trials ({per_group} per group) at 2 workers ...", flush=True)
    times: dict[str, list[float]] = defaultdict(list)
    by_id = {t.trial_id: t for t in sample}
    options = BackendOptions(fidelity="transmission", workers=2, address=None, plugins=())
    with local_pool(options) as session:
        for record in session.map(sorted(sample, key=lambda t: -trial_cost(t))):
            times[_group(by_id[record["trial_id"]])].append(float(record["wall_s"]))
    return {"worker_start_s": _worker_start_s(), "group_times_s": dict(times)}


def makespan(durations: list[float], slots: int, start_s: float) -> float:
    """The wall time of ``durations`` handed out in order to whichever of ``slots`` cores is
    free first, each core starting at ``start_s``."""
    free = [start_s] * slots
    heapq.heapify(free)
    for d in durations:  # already in the runner's order: longest first by its cost estimate
        heapq.heappush(free, heapq.heappop(free) + d)
    return max(free)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--per-group", type=int, default=2, help="trials measured per (task, entry) group")
    parser.add_argument("--times", type=Path, default=None, help="save the measurement here; reuse it if it exists")
    args = parser.parse_args()
    trials = expand(load_suite("paper"), 0)
    if args.times is not None and args.times.is_file():
        measured = json.loads(args.times.read_text())
        print(f"measurement read from {args.times}")
    else:
        measured = _measure(trials, args.per_group)
        if args.times is not None:
            args.times.write_text(json.dumps(measured, indent=1))
    group_s = {g: statistics.fmean(v) for g, v in measured["group_times_s"].items()}
    start_s = float(measured["worker_start_s"])
    ordered = sorted(trials, key=lambda t: (-trial_cost(t), t.trial_id))
    durations = [group_s[_group(t)] for t in ordered]
    total = sum(durations)
    print(
        f"paper suite: {len(trials)} trials, {total / 3600:.2f} CPU-hours projected "
        f"(longest trial {max(durations):.1f} s; a worker's start {start_s:.1f} s)"
    )
    print(f"{'nodes':>6} " + " ".join(f"{c:>2} cores/node" for c in CORES) + "   [projected wall time, min]")
    best: tuple[int, int, int, float] | None = None  # (total cores, nodes, cores, wall)
    for n in NODES:
        cells = []
        for c in CORES:
            wall = makespan(durations, n * c, start_s)
            cells.append(f"{wall / 60:13.1f}")
            if wall <= TARGET_S and (best is None or (n * c, n) < (best[0], best[1])):
                best = (n * c, n, c, wall)
        print(f"{n:>6} " + " ".join(cells))
    if best is None:
        print(f"no cluster in the table runs it within {TARGET_S / 60:.0f} min")
    else:
        print(
            f"smallest cluster within {TARGET_S / 60:.0f} min: {best[1]} node(s) × {best[2]} cores "
            f"({best[0]} cores): {best[3] / 60:.1f} min"
        )


if __name__ == "__main__":
    main()
