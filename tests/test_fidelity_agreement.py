"""Slow study: the quick suite's GL-Robot trials at fidelity ``transmission`` against the
``linkage`` reference. Every force, payload and estimate a trial reports must lie within
:data:`TOLERANCE` of the reference's, with the same outcome. It prints every pair it
compares, and names each one outside the tolerance when it fails.

Run: ``pytest -m slow -s tests/test_fidelity_agreement.py`` (about 4 minutes on two cores).
"""

from __future__ import annotations

import dataclasses
import json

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


@pytest.mark.slow
def test_the_quick_suite_at_transmission_agrees_with_the_linkage(tmp_path):
    suite = dataclasses.replace(load_suite("quick"), entries=ENTRIES)
    reports = {
        fidelity: load_report(run_suite(suite, tmp_path / fidelity, fidelity=fidelity, workers=2, progress=None))
        for fidelity in ("linkage", "transmission")
    }

    def key(t: dict) -> tuple[str, str, str, int]:
        return (t["task"], t["entry"], json.dumps(t["point"], sort_keys=True), t["repeat"])

    reference = {key(t): t for t in reports["linkage"]["trials"]}
    compared = within = 0
    outside: list[str] = []
    for trial in reports["transmission"]["trials"]:
        ref = reference[key(trial)]
        label = f"{trial['task']} {trial['entry']} {trial['point']}"
        if trial["outcome"] != ref["outcome"]:
            outside.append(f"{label}: {trial['outcome']} at transmission, {ref['outcome']} at linkage")
            continue
        ours, theirs = _forces(trial["figures"]), _forces(ref["figures"])
        for name in sorted(ours.keys() & theirs.keys()):
            a, b = ours[name], theirs[name]
            compared += 1
            off = abs(a - b) / abs(b) if b else (0.0 if a == 0.0 else float("inf"))
            print(f"{label} {name}: transmission {a:.2f}, linkage {b:.2f} ({100 * off:.1f} %)")
            if off <= TOLERANCE:
                within += 1
            else:
                outside.append(f"{label} {name}: {a:.2f} against {b:.2f} ({100 * off:.1f} %)")
    print(f"{within} of {compared} figures within {TOLERANCE:.0%}")
    assert compared > 0
    assert not outside, f"{len(outside)} outside {TOLERANCE:.0%} or with another outcome:\n" + "\n".join(outside)
