"""HTML report speed and size: the time to build ``report.html`` from a results folder,
split into its parts (the page without Fig. 6, Fig. 6's two simulated closings), and the
page's size — for a real run's folder, and for that run's trials repeated ``--scale``
times under fresh ids (a page as large as a bigger suite's, to time the drawing: its
figures are the same run's, repeated, so read only its timings).

Run: ``.venv/bin/python benchmarks/report_speed.py RESULTS_DIR [--scale 155]``
(the quick suite's 49 trials × 155 ≈ the paper suite's 7,592).
"""

from __future__ import annotations

import argparse
import hashlib
import tempfile
import time
from pathlib import Path

from glbench.bench.report import load_report
from glbench.report import render_report
from glbench.report.traces import switch_traces


def _scaled(report: dict, scale: int) -> dict:
    trials = [
        {**t, "trial_id": hashlib.sha256(f"{t['trial_id']}:{k}".encode()).hexdigest()[:16]}
        for k in range(scale)
        for t in report["trials"]
    ]
    return {**report, "trials": trials}


def main() -> None:
    """Time the page's build at scale 1 and ``--scale``; print the figures."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("results", type=Path, help="a run's folder (holding report.json)")
    parser.add_argument("--scale", type=int, default=155, help="repeat the trials this many times (default 155)")
    args = parser.parse_args()
    report = load_report(args.results / "report.json")
    switch = next((t for t in report["tasks"] if t["kind"] == "mode-switch"), None)
    closings = None
    if switch is not None:
        t0 = time.perf_counter()
        closings = switch_traces(switch["params"], int(report["seed"]), str(report["fidelity"]))
        print(f"Fig. 6's two closings, simulated: {time.perf_counter() - t0:.1f} s")
    for scale in (1, args.scale):
        board = report if scale == 1 else _scaled(report, scale)
        t0 = time.perf_counter()
        page = render_report(board, traces=closings)
        took = time.perf_counter() - t0
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "report.html"
            path.write_text(page)
            size = path.stat().st_size
        print(f"{len(board['trials']):6d} trials: page drawn in {took:5.1f} s, {size / 1e3:6.0f} kB")


if __name__ == "__main__":
    main()
