"""Run a task from Python and read its report: each entry's outcomes and mean figures.

.venv/bin/python examples/run_task.py [TASK] [--entries E1,E2] [--out DIR]
"""

from __future__ import annotations

import argparse
import dataclasses

from glbench.bench.report import load_report
from glbench.bench.runner import run_suite
from glbench.bench.spec import parse_entries, resolve


def main() -> None:
    """Run the task (resuming what ``--out`` holds) and print its aggregates."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("task", nargs="?", default="squeeze-quick", help="a task or suite (`glbench list tasks`)")
    parser.add_argument("--entries", default="gl-robot/ms-lstm/force-feedback", help="comma-separated entries")
    parser.add_argument("--out", default="results/example", help="output folder")
    args = parser.parse_args()
    suite = resolve(args.task)
    suite = dataclasses.replace(suite, entries=parse_entries("--entries", args.entries.split(","), "entry"))
    report = load_report(run_suite(suite, args.out, workers=1, progress=None))
    for agg in report["aggregates"]:
        means = {k: round(v["mean"], 3) for k, v in agg["figures"].items()}
        print(agg["task"], agg["entry"], agg["point"], agg["outcomes"], means)


if __name__ == "__main__":
    main()
