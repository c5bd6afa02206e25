"""The shipped MS-LSTM in the simulator: on closings it was not trained on it estimates
the grip force better than ``ms`` and ``current-linear``, and force feedback on it lands
on the set force."""

from __future__ import annotations

import numpy as np
import pytest

from glbench.bench.calibration import load_calibration
from glbench.bench.entries import make_controller, make_estimator, parse_entry
from glbench.control.close import ForceFeedbackClose
from glbench.sensing import CurrentLinear
from glbench.sensing.ms import MSEstimator
from glbench.sensing.ms_lstm import DEFAULT_MODEL_PATH, MSLSTMEstimator, load_model
from glbench.trials.pull import enveloping_bench
from glbench.trials.squeeze import run_squeeze, squeeze_bench
from tests.conftest import ModesSaid

HELD_OUT = [("enveloping", 35, 65.0), ("enveloping", 47, 65.0), ("enveloping", 57, 65.0)]
"""Held-out cylinders (the odd switch angles) at a held-out speed (65 rpm)."""
POSES = [("parallel", 45, 60.0), ("parallel", 55, 60.0)]
"""The force sensor at poses between Table III's (the model was trained on no sensor)."""


def test_the_shipped_model_says_how_it_was_made():
    model = load_model(DEFAULT_MODEL_PATH)
    meta = model.meta
    assert len(meta["lstm_set_sha256"]) == 64 and len(meta["compensation_set_sha256"]) == 64
    assert meta["lstm_set_sequences"] >= 1600 and meta["compensation_set_sequences"] >= 1600
    assert meta["metrics"]["validation_switch"]["switches"] > 0


def _closing(kind: str, deg: int, rpm: float, set_force_n: float, seed: int) -> dict[str, float]:
    """One closing driven by force feedback on ms-lstm; every estimator sees the same
    readings. Mean estimate and truth over the last 0.5 s of 3 s."""
    if kind == "enveloping":
        bench = enveloping_bench(deg, rpm, "transmission", seed)
    else:
        bench = squeeze_bench("gl-robot", theta1_deg=deg, gap_m=None, speed=rpm, fidelity="transmission", seed=seed)
    estimators = {
        "ms-lstm": MSLSTMEstimator(bench.setup),
        "ms": MSEstimator(bench.setup),
        "current-linear": CurrentLinear(load_calibration("gl-robot")),
    }
    controller = ForceFeedbackClose(set_force_n, rpm, 6.5)
    rig = bench.rig
    reading = rig.read()
    sums = dict.fromkeys([*estimators, "truth"], 0.0)
    steps, last = 6000, 1000
    try:
        for k in range(steps):
            estimates = {name: e.update(reading) for name, e in estimators.items()}
            reading = rig.tick(controller.step(reading, estimates["ms-lstm"]))
            if k >= steps - last:
                sums["truth"] += bench.sensor_force_n()
                for name, e in estimates.items():
                    sums[name] += e.force_n
    finally:
        rig.world.close()
    return {k: v / last for k, v in sums.items()}


def test_ms_lstm_beats_ms_and_current_linear_on_held_out_closings():
    errors: dict[str, list[float]] = {"ms-lstm": [], "ms": [], "current-linear": []}
    for i, (kind, deg, rpm) in enumerate(HELD_OUT + POSES):
        r = _closing(kind, deg, rpm, 100.0, seed=100 + i)
        for name, found in errors.items():
            found.append(abs(r[name] - r["truth"]))
    mean = {name: float(np.mean(e)) for name, e in errors.items()}
    assert mean["ms-lstm"] < mean["ms"], mean
    assert mean["ms-lstm"] < mean["current-linear"], mean


FORCE_FEEDBACK_TOLERANCE = 0.05
"""Force feedback on ms-lstm lands within 5 % of the set force on the force sensor
(measured: within 2.1 % at θ1 = 45° and 55°, 50–200 N)."""


@pytest.mark.parametrize("theta1_deg", [45.0, 55.0])
@pytest.mark.parametrize("set_force_n", [50.0, 125.0, 200.0])
def test_force_feedback_on_ms_lstm_lands_on_the_set_force(theta1_deg, set_force_n):
    entry = parse_entry("gl-robot/ms-lstm/force-feedback")
    bench = squeeze_bench("gl-robot", theta1_deg=theta1_deg, gap_m=None, speed=60.0, fidelity="transmission", seed=3)
    estimator = ModesSaid(make_estimator(entry, bench.setup, bench.sensor_force_n))
    controller = make_controller(entry, estimator, set_force_n, 60.0)
    try:
        result = run_squeeze(bench, estimator, controller, settle_s=3.0, average_s=0.5)
    finally:
        bench.rig.world.close()
    assert result.measured_force_n == pytest.approx(set_force_n, rel=FORCE_FEEDBACK_TOLERANCE)
    assert estimator.modes == {"parallel"}  # a pinch: never read as a switch, however hard


WRAP_TOLERANCE = 0.05
"""Force feedback on ms-lstm wraps a cylinder to within 5 % of the set force at 150 N,
its estimate within 5 % of the dynamometer (the CHANGELOG gives the sets' figures)."""


@pytest.mark.parametrize("theta1_deg", [39, 51])
def test_force_feedback_on_ms_lstm_wraps_a_held_out_cylinder_at_the_set_force(theta1_deg):
    # the set-up states the cylinder's friction on the pads, which the wrap's statics
    # takes in (frictionless, force feedback stopped far short of the set force here)
    entry = parse_entry("gl-robot/ms-lstm/force-feedback")
    bench = enveloping_bench(theta1_deg, 60.0, "transmission", seed=3)
    assert bench.setup.friction == 0.5
    estimator = make_estimator(entry, bench.setup, bench.sensor_force_n)
    controller = make_controller(entry, estimator, 150.0, bench.speed_rpm)
    try:
        result = run_squeeze(bench, estimator, controller, settle_s=5.0, average_s=0.5)
    finally:
        bench.rig.world.close()
    assert result.measured_force_n == pytest.approx(150.0, rel=WRAP_TOLERANCE)
    assert result.estimated_force_n == pytest.approx(result.measured_force_n, rel=WRAP_TOLERANCE)


EARLY_SWITCH_SEED = 0
"""A 50 N pinch at θ1 = 40° (60 rpm) whose LSTM confirms a switch 38 ms before the MS
statistics see the surge, as it does in 160 of the first 300 seeds (a ``squeeze-parallel``
trial with such a switch had run away to the current ceiling, 357 N, while the switch
waited for its turn-in)."""


def test_a_switch_waiting_for_its_turn_in_leaves_the_pinch_estimated():
    entry = parse_entry("gl-robot/ms-lstm/force-feedback")
    bench = squeeze_bench(
        "gl-robot", theta1_deg=40.0, gap_m=None, speed=60.0, fidelity="transmission", seed=EARLY_SWITCH_SEED
    )
    estimator = ModesSaid(make_estimator(entry, bench.setup, bench.sensor_force_n))
    controller = make_controller(entry, estimator, 50.0, 60.0)
    try:  # the close stops at about 0.9 s (the runaway reached the ceiling at 1.5 s)
        result = run_squeeze(bench, estimator, controller, settle_s=1.8, average_s=0.3)
    finally:
        bench.rig.world.close()
    inner = estimator.inner
    assert inner.detector.switch is not None and inner.contact_t is not None
    assert inner.detector.switch.t < inner.contact_t  # the LSTM's switch came first
    assert result.measured_force_n == pytest.approx(50.0, rel=FORCE_FEEDBACK_TOLERANCE)
    assert estimator.modes == {"parallel"}  # never believed: the distal did not turn in


def test_a_wrap_not_yet_believed_reads_its_first_contact_s_friction():
    """At 100 N on the 40° cylinder the intermediate alone carries most of the set force
    before the distal has turned in. Until the wrap is believed the estimate takes in
    the first contact's creeping friction, so the close goes on through the turn-in to
    the set force (read without it, the close stopped with the dynamometer at 62 N).
    5 s, as the family's squeeze runs."""
    entry = parse_entry("gl-robot/ms-lstm/force-feedback")
    bench = enveloping_bench(40, 60.0, "transmission", seed=3)
    estimator = ModesSaid(make_estimator(entry, bench.setup, bench.sensor_force_n))
    controller = make_controller(entry, estimator, 100.0, bench.speed_rpm)
    try:
        result = run_squeeze(bench, estimator, controller, settle_s=5.0, average_s=0.5)
    finally:
        bench.rig.world.close()
    assert estimator.inner.detector.switch is not None
    assert result.measured_force_n == pytest.approx(100.0, rel=WRAP_TOLERANCE)
    assert result.estimated_force_n == pytest.approx(result.measured_force_n, rel=WRAP_TOLERANCE)


FRICTION_TOLERANCE = 0.03
"""Issue 16's target for a pinch on a face with friction: within 3 % of the set force."""


@pytest.mark.parametrize("friction", [0.3, 0.9])
def test_a_pinch_on_a_face_with_friction_lands_on_the_set_force_and_holds_it(friction):
    """The sensor's faces have friction, which the set-up states. The pads slide along
    them as the grip builds, so the estimate takes the friction in at its cone's edge,
    and force feedback stops at the set force. With the nut standing the grip then holds:
    at ``transmission`` with Bullet's lapsing θ3 stop rows it had grown by up to 54 % in
    the hold."""
    from glbench.trials.loop import ControlLoop

    entry = parse_entry("gl-robot/ms-lstm/force-feedback")
    bench = squeeze_bench(
        "gl-robot", theta1_deg=45.0, gap_m=None, speed=60.0, fidelity="transmission", seed=3, sensor_friction=friction
    )
    assert bench.setup.friction == friction
    estimator = ModesSaid(make_estimator(entry, bench.setup, bench.sensor_force_n))
    controller = make_controller(entry, estimator, 150.0, 60.0)
    loop = ControlLoop(bench.rig, estimator, controller)
    try:
        loop.run(3.0, until=lambda _: controller.holding)
        at_stop = bench.sensor_force_n()
        loop.run(1.0)
        held = bench.sensor_force_n()
    finally:
        bench.rig.world.close()
    assert controller.holding
    assert at_stop == pytest.approx(150.0, rel=FRICTION_TOLERANCE)
    assert held == pytest.approx(at_stop, rel=0.01)
    assert estimator.modes == {"parallel"}
