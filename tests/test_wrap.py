"""The enveloping grasp under force feedback (slow studies): the wrap holds its cylinder
wherever the current limit's does, it rests on more than one phalanx, and the MS-LSTM's
multi-point estimate against the cylinder's dynamometer (the paper's Table IV)."""

from __future__ import annotations

from dataclasses import replace

import pytest

from glbench.bench.report import load_report
from glbench.bench.runner import run_suite
from glbench.bench.spec import SuiteSpec, load_task, parse_task
from glbench.columnar import read_parquet

pytestmark = pytest.mark.slow

FORCE_FEEDBACK = ("gl-robot/ms-lstm/force-feedback", "gl-robot/ms/force-feedback", "gl-robot/oracle/force-feedback")
CURRENT_LIMIT = "gl-robot/model/current-limit"
PULL_ANGLES_DEG = (30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 59.0)
"""Family and held-out cylinders over 30°–59°."""


def _pullouts(tmp_path):
    task = parse_task(
        {
            "name": "wrap-pullouts",
            "version": 1,
            "kind": "pullout",
            "params": {
                "grasp": "enveloping",
                "direction": ["radial"],
                "theta1_deg": list(PULL_ANGLES_DEG),
                "set_force_n": [150.0, 200.0],
                "cap_n": 300.0,
                "grasp_s": 4.5,
            },
        },
        "wrap-pullouts",
    )
    suite = SuiteSpec("wrap", (task,), entries=(*FORCE_FEEDBACK, CURRENT_LIMIT))
    return load_report(run_suite(suite, tmp_path, workers=2, progress=None))["trials"]


def test_force_feedback_wraps_hold_wherever_the_current_limit_does(tmp_path):
    trials = _pullouts(tmp_path)
    by = {(t["entry"], t["point"]["theta1_deg"], t["point"]["set_force_n"]): t for t in trials}
    held_by_limit = [(a, f) for (e, a, f), t in by.items() if e == CURRENT_LIMIT and t["outcome"] == "success"]
    for a, f in sorted(held_by_limit):
        row = {
            e.split("/")[1]: (by[(e, a, f)]["outcome"], by[(e, a, f)]["figures"].get("normal_force_n"))
            for e in FORCE_FEEDBACK
        }
        print(f"{a:.0f}° {f:.0f} N: {row}")
    assert len(held_by_limit) == 2 * len(PULL_ANGLES_DEG)
    for a, f in held_by_limit:
        for e in FORCE_FEEDBACK:
            assert by[(e, a, f)]["outcome"] == "success", (e, a, f, by[(e, a, f)])


@pytest.fixture(scope="module")
def squeezes(tmp_path_factory):
    """The multi-point squeezes, family and held out, one repeat each as the sensing suite
    runs them, with their traces: (the trials, the run's folder)."""
    out = tmp_path_factory.mktemp("multi-point")
    tasks = tuple(
        replace(load_task(n), repeats=1) for n in ("squeeze-enveloping-family", "squeeze-enveloping-held-out")
    )
    suite = SuiteSpec("multi-point", tasks, entries=("gl-robot/ms-lstm/force-feedback",))
    report = run_suite(suite, out, workers=2, progress=None, traces=True)
    return load_report(report)["trials"], out


def test_the_wrap_rests_on_two_phalanges_of_each_finger(squeezes):
    """Enveloping grasps at ≥ 100 N on the cylinders of 30°–50°: at least two phalanges
    of each finger carry ≥ 5 % of that finger's force in ≥ 80 % of them (the paper's
    Figs. 2-B and 10-D), read from the traces' ground truth over each squeeze's last
    0.5 s."""
    trials, out = squeezes
    counted = two = 0
    for t in trials:
        angle, force = t["point"]["theta1_deg"], t["point"]["set_force_n"]
        if not (30.0 <= angle <= 50.0 and force >= 100.0) or t["outcome"] != "success":
            continue
        columns, _ = read_parquet(out / "traces" / f"{t['trial_id']}.parquet")
        last = columns["t"] >= columns["t"].max() - 0.5
        ok = True
        for finger in ("r", "l"):
            loads = [
                float(columns[f"{finger}_{p}_normal_n"][last].mean()) for p in ("proximal", "intermediate", "distal")
            ]
            ok = ok and sum(load >= 0.05 * sum(loads) for load in loads) >= 2
        counted += 1
        two += ok
        print(f"{angle:.0f}° {force:.0f} N: two phalanges {'yes' if ok else 'no'}")
    print(f"two phalanges of each finger over 5 %: {two} of {counted}")
    assert counted and two >= 0.8 * counted


@pytest.mark.parametrize("task", ["squeeze-enveloping-family", "squeeze-enveloping-held-out"])
def test_the_multi_point_estimate_against_the_papers(squeezes, task):
    """The paper's Table IV: the multi-point estimate within 2.9 N, 2.15 % of the
    cylinder's dynamometer, on the training family and held out."""
    trials, _ = squeezes
    rows = [t for t in trials if t["task"] == task and t["outcome"] == "success"]
    errors = [abs(t["figures"]["estimate_error_n"]) for t in rows]
    rates = [abs(t["figures"]["estimate_error_n"]) / t["figures"]["measured_force_n"] for t in rows]
    mean, rate = sum(errors) / len(errors), sum(rates) / len(rates)
    print(f"{task}: {len(rows)} squeezes, estimate error {mean:.2f} N, {100 * rate:.2f} % (paper < 2.9 N, 2.15 %)")
    assert mean < 2.9 and rate < 0.0215
