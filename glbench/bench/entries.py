"""Entries: a gripper × estimator × controller triple, named ``gripper/estimator/controller``
(e.g. ``gl-robot/model/current-limit``), from three registries.

Grippers: GL-Robot; a Robotiq-2F-85-like four-bar gripper; the Franka Hand as a
parallel jaw. Estimators: ``ms-lstm`` (the paper's sensorless estimator, GL-Robot's
headline entry), ``ms`` (its statistics alone), ``model`` (GL-Robot's statics at the set-up's pose),
``current-linear`` (force ∝ current, calibrated once per gripper) and ``oracle`` (the
force sensor's own reading — the upper bound, joined only here in ``bench``, never in
``sensing``). Controllers: ``current-limit`` and ``force-feedback``
(:mod:`glbench.control`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from glbench.control import CONTROLLER_NAMES, Controller, CurrentLimitClose, ForceFeedbackClose
from glbench.driver.types import DriverReading
from glbench.errors import ParameterError
from glbench.sensing.base import Estimate, Estimator, GraspSetup, LowPass

__all__ = [
    "DEFAULT_ENTRIES",
    "ESTIMATORS",
    "GRIPPERS",
    "MODE_ESTIMATORS",
    "ORACLE_RESPONSE_S",
    "Entry",
    "GripperInfo",
    "Oracle",
    "make_controller",
    "make_estimator",
    "parse_entry",
    "reference_entry",
]


@dataclass(frozen=True)
class GripperInfo:
    """A gripper of the registry.

    Attributes:
        name: registry name.
        description: one line.
        source: where its figures come from.
        stroke_m: the largest pad gap [m].
        grip_force_range_n: the grip force range it is specified for [N].
        reference_gap_m: the gap its ``current-linear`` line is calibrated at [m].
        ceiling_a: the current limit a force-feedback close runs under [A].
        calibration_currents_a: the currents of its calibration [A].
        full_current_a: the drive's full (rated continuous) current, at which its largest
            grasp force is measured [A].
        reference_estimator: the estimator of the gripper's reference entry
            (``<gripper>/<reference_estimator>/current-limit``), which runs the kinds that
            measure the gripper rather than its sensing (``max-force``, ``mode-switch``).
    """

    name: str
    description: str
    source: str
    stroke_m: float
    grip_force_range_n: tuple[float, float]
    reference_gap_m: float
    ceiling_a: float
    calibration_currents_a: tuple[float, ...]
    full_current_a: float
    reference_estimator: str = "current-linear"


def _grippers() -> dict[str, GripperInfo]:
    from glbench.mechanism import DEFAULT_PARAMS
    from glbench.mechanism.workspace import parallel_gap
    from glbench.sim.franka_hand import FRANKA_HAND
    from glbench.sim.robotiq_like import ROBOTIQ_2F85_LIKE

    gl = GripperInfo(
        name="gl-robot",
        description="GL-Robot: two under-actuated three-phalanx fingers on one lead screw, parallel/enveloping",
        source="the paper; design values in glbench.mechanism.params",
        stroke_m=float(parallel_gap(DEFAULT_PARAMS, DEFAULT_PARAMS.theta1_min_rad)),
        grip_force_range_n=(50.0, 200.0),  # the paper's set forces (Table III)
        # θ1 = 50°, the middle of Table III's poses: 97.4 mm
        reference_gap_m=float(parallel_gap(DEFAULT_PARAMS, 50.0 * 3.141592653589793 / 180.0)),
        # 300 N at θ1 = 60° by the model takes 6.2 A
        ceiling_a=6.5,
        # 0–250 N at θ1 = 50° (the model: −0.27 A at 0 N, 3.3 A at 200 N)
        calibration_currents_a=(0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5),
        # the motor's nominal 1.2 N·m (the paper) at k_t = 0.12 N·m/A
        full_current_a=10.0,
        reference_estimator="model",
    )

    def baseline(spec: object, ceiling: float, currents: tuple[float, ...]) -> GripperInfo:
        from glbench.sim.baseline import BaselineSpec

        assert isinstance(spec, BaselineSpec)
        return GripperInfo(
            spec.name,
            spec.description,
            spec.source,
            spec.stroke_m,
            spec.grip_force_range_n,
            spec.reference_gap_m,
            ceiling,
            currents,
            ceiling,
        )

    # ceilings: the drives' full settings (1.2 A → 235 N; 2 A → 140 N)
    robotiq = baseline(ROBOTIQ_2F85_LIKE, 1.2, (0.2, 0.4, 0.6, 0.8, 1.0, 1.2))
    franka = baseline(FRANKA_HAND, 2.0, (0.25, 0.5, 1.0, 1.5, 2.0))
    return {g.name: g for g in sorted((gl, robotiq, franka), key=lambda g: g.name)}


GRIPPERS: dict[str, GripperInfo] = _grippers()
"""The grippers, sorted by name."""

ESTIMATORS: dict[str, str] = {
    "current-linear": "grip force proportional to motor current, calibrated once per gripper at one gap",
    "model": "GL-Robot's statics (Eq. 34, parallel mode) at the contact pose the set-up states; GL-Robot only",
    "ms": "GL-Robot's statistical mode-switch detector: a surge of the filtered current, theta1 from the encoder",
    "ms-lstm": "the paper's estimator: MS statistics, an LSTM's mode labels, compensated theta1, Eq. 34; GL-Robot only",
    "oracle": "the force sensor's own reading (ground truth): the upper bound; force-feedback only",
}
"""The estimators, sorted by name."""

MODE_ESTIMATORS: frozenset[str] = frozenset({"ms", "ms-lstm"})
"""Estimators that report the grasp mode and θ1 at its switch; they run the
``mode-switch`` kind."""

DEFAULT_ENTRIES = (
    "gl-robot/ms-lstm/force-feedback",
    "gl-robot/model/current-limit",
    "gl-robot/current-linear/current-limit",
    "gl-robot/current-linear/force-feedback",
    "gl-robot/oracle/force-feedback",
    "parallel-jaw/current-linear/current-limit",
    "robotiq-2f85-like/current-linear/current-limit",
)
"""The entries a suite runs unless it names its own."""


@dataclass(frozen=True)
class Entry:
    """A gripper × estimator × controller triple."""

    gripper: str
    estimator: str
    controller: str

    @property
    def name(self) -> str:
        """``gripper/estimator/controller``."""
        return f"{self.gripper}/{self.estimator}/{self.controller}"


def reference_entry(gripper: str) -> str:
    """The reference entry of ``gripper``: how it is run when its sensing is not the
    question (its own estimator, closed to a current limit).
    """
    return f"{gripper}/{GRIPPERS[gripper].reference_estimator}/current-limit"


def parse_entry(name: str, field: str = "entry") -> Entry:
    """The entry ``gripper/estimator/controller``.

    Raises:
        ParameterError: naming ``field``, for an unknown part or a combination that
            cannot run (``model`` off GL-Robot, ``oracle`` without force feedback).
    """
    parts = name.split("/") if isinstance(name, str) else []
    if len(parts) != 3:
        raise ParameterError(field, f"must be 'gripper/estimator/controller', got {name!r}")
    gripper, estimator, controller = parts
    for part, known, what in (
        (gripper, GRIPPERS, "gripper"),
        (estimator, ESTIMATORS, "estimator"),
        (controller, CONTROLLER_NAMES, "controller"),
    ):
        if part not in known:
            raise ParameterError(field, f"unknown {what} {part!r} in {name!r} (known: {', '.join(known)})")
    if estimator in ("model", "ms", "ms-lstm") and gripper != "gl-robot":
        raise ParameterError(field, f"{name!r}: the {estimator!r} estimator is GL-Robot's statics; gl-robot only")
    if estimator == "oracle" and controller != "force-feedback":
        raise ParameterError(field, f"{name!r}: the oracle only measures; pair it with force-feedback")
    return Entry(gripper, estimator, controller)


ORACLE_RESPONSE_S = 5.0e-3
"""The force sensor's output response, a first-order 5 ms (32 Hz) low-pass, as a
strain-gauge amplifier's output filter. The oracle reads the instrument, not the solver:
a contact force that jumps for a step or two (a stop or a pad settling) is not what a
sensor reports, and a force-feedback close that stopped on one such jump held a 100 N
squeeze at 77 N (measured at ``transmission``)."""


class Oracle:
    """The ground-truth force, as an estimator: the upper bound of every entry.

    Args:
        truth_force_n: returns the force sensor's reading now (ground truth).
    """

    name = "oracle"

    def __init__(self, truth_force_n: Callable[[], float]) -> None:
        self._truth = truth_force_n
        self._response = LowPass(ORACLE_RESPONSE_S)

    def update(self, reading: DriverReading) -> Estimate:
        """The sensor's force now, through its response (the reading gives the time)."""
        return Estimate(reading.t, self._response.update(reading.t, self._truth()))

    def current_for_force(self, force_n: float) -> None:
        """The oracle cannot say what current gives a force."""
        return None


def make_estimator(entry: Entry, setup: GraspSetup, truth_force_n: Callable[[], float]) -> Estimator:
    """The entry's estimator for one grasp."""
    from glbench.bench.calibration import load_calibration
    from glbench.sensing import CurrentLinear, GLRobotModel
    from glbench.sensing.ms import MSEstimator
    from glbench.sensing.ms_lstm import MSLSTMEstimator

    if entry.estimator == "model":
        return GLRobotModel(setup)
    if entry.estimator == "ms":
        return MSEstimator(setup)
    if entry.estimator == "ms-lstm":
        return MSLSTMEstimator(setup)
    if entry.estimator == "current-linear":
        return CurrentLinear(load_calibration(entry.gripper))
    return Oracle(truth_force_n)


def make_controller(entry: Entry, estimator: Estimator, set_force_n: float, speed_rpm: float) -> Controller:
    """The entry's controller for one grasp."""
    ceiling = GRIPPERS[entry.gripper].ceiling_a
    if entry.controller == "current-limit":
        return CurrentLimitClose(estimator, set_force_n, speed_rpm, ceiling)
    return ForceFeedbackClose(set_force_n, speed_rpm, ceiling)
