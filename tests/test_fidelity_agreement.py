"""Slow studies: the quick suite's GL-Robot trials at fidelity ``transmission`` against the
``linkage`` reference, and the reference against itself at twice its solver iterations
(a converged reference gives the same figures there). Every force, payload and estimate
a trial reports must lie within :data:`TOLERANCE` of the reference's, with the same
outcome. Each prints every pair it compares, and names each one outside the tolerance
when it fails.

Run: ``pytest -m slow -s tests/test_fidelity_agreement.py`` (about 4 and 8 minutes on two
cores).
"""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from glbench.bench.report import load_report
from glbench.bench.runner import run_suite
from glbench.bench.spec import load_suite

TOLERANCE = 0.05
"""What the transmission fidelity may differ from the linkage by: 5 % of the linkage's figure."""
ENTRIES = (
    "gl-robot/ms-lstm/force-feedback",
    "gl-robot/model/current-limit",
    "gl-robot/current-linear/current-limit",
    "gl-robot/oracle/force-feedback",
)
"""GL-Robot's entries in the quick suite: the baselines' simulation has one fidelity only."""
DIFFERENCES = ("deviation_n", "abs_deviation_n", "estimate_error_n", "ring_force_deviation_n")
"""Figures that are differences of two forces: 5 % of a difference near zero means
nothing (the forces they subtract are compared themselves)."""


def _forces(figures: dict[str, object]) -> dict[str, float]:
    """The forces, payloads and estimates of one trial's figures [N]."""
    return {
        k: float(v)  # type: ignore[arg-type]
        for k, v in figures.items()
        if k.endswith("_n") and k != "set_force_n" and k not in DIFFERENCES and isinstance(v, int | float)
    }


def _agreement(reports: dict[str, dict], under_test: str, reference: str) -> None:
    """Assert that every trial of ``reports[under_test]`` has its reference trial's
    outcome and forces within :data:`TOLERANCE` (printing each pair)."""

    def key(t: dict) -> tuple[str, str, str, int]:
        return (t["task"], t["entry"], json.dumps(t["point"], sort_keys=True), t["repeat"])

    by_key = {key(t): t for t in reports[reference]["trials"]}
    compared = within = 0
    outside: list[str] = []
    for trial in reports[under_test]["trials"]:
        ref = by_key[key(trial)]
        label = f"{trial['task']} {trial['entry']} {trial['point']}"
        if trial["outcome"] != ref["outcome"]:
            outside.append(f"{label}: {trial['outcome']} at {under_test}, {ref['outcome']} at {reference}")
            continue
        ours, theirs = _forces(trial["figures"]), _forces(ref["figures"])
        for name in sorted(ours.keys() & theirs.keys()):
            a, b = ours[name], theirs[name]
            compared += 1
            off = abs(a - b) / abs(b) if b else (0.0 if a == 0.0 else float("inf"))
            print(f"{label} {name}: {under_test} {a:.2f}, {reference} {b:.2f} ({100 * off:.1f} %)")
            if off <= TOLERANCE:
                within += 1
            else:
                outside.append(f"{label} {name}: {a:.2f} against {b:.2f} ({100 * off:.1f} %)")
    print(f"{within} of {compared} figures within {TOLERANCE:.0%}")
    assert compared > 0
    assert not outside, f"{len(outside)} outside {TOLERANCE:.0%} or with another outcome:\n" + "\n".join(outside)


@pytest.mark.slow
def test_the_quick_suite_at_transmission_agrees_with_the_linkage(tmp_path):
    suite = dataclasses.replace(load_suite("quick"), entries=ENTRIES)
    reports = {
        fidelity: load_report(run_suite(suite, tmp_path / fidelity, fidelity=fidelity, workers=2, progress=None))
        for fidelity in ("linkage", "transmission")
    }
    _agreement(reports, "transmission", "linkage")


FINER_ITERATIONS = 1000
"""Twice the linkage's solver iterations (``LINKAGE_SETTINGS``: 500)."""
FINER_PLUGIN = """\"\"\"The linkage at {n} solver iterations: the convergence study's plugin.\"\"\"
import glbench.sim.settings as settings

settings.LINKAGE_SETTINGS = settings.LINKAGE_SETTINGS.with_(solver_iterations={n})
"""


@pytest.mark.slow
def test_the_linkage_reference_is_converged(tmp_path):
    """The reference the transmission is held to must not be a matter of the solver's
    iterations: at twice them the linkage gives the same outcomes and figures within
    the tolerance. The finer run is ``glbench run`` with a plugin that sets them, in
    its own processes (the settings of this one stay as they are)."""
    suite = dataclasses.replace(load_suite("quick"), entries=ENTRIES)
    default = load_report(run_suite(suite, tmp_path / "default", fidelity="linkage", workers=2, progress=None))
    (tmp_path / "linkage_finer.py").write_text(FINER_PLUGIN.format(n=FINER_ITERATIONS))
    finer = tmp_path / "finer"
    subprocess.run(
        [sys.executable, "-m", "glbench", "run", "quick", "--fidelity", "linkage", "--entries", ",".join(ENTRIES),
         "--plugin", "linkage_finer", "--workers", "2", "--out", str(finer)],
        env={**os.environ, "PYTHONPATH": str(tmp_path)}, check=True, capture_output=True, timeout=3600,
    )  # fmt: skip
    reports = {"linkage": default, f"linkage at {FINER_ITERATIONS} iterations": load_report(Path(finer, "report.json"))}
    _agreement(reports, f"linkage at {FINER_ITERATIONS} iterations", "linkage")
