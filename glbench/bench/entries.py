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

from glbench.control import Controller, CurrentLimitClose, ForceFeedbackClose
from glbench.driver.types import DriverReading
from glbench.errors import ParameterError
from glbench.grippers import GRIPPERS, gripper_spec
from glbench.plugins import Registry
from glbench.sensing.base import Estimate, Estimator, GraspSetup, LowPass

__all__ = [
    "CONTROLLERS",
    "DEFAULT_ENTRIES",
    "ESTIMATORS",
    "GRIPPERS",
    "ORACLE_RESPONSE_S",
    "ControllerSpec",
    "Entry",
    "EstimatorContext",
    "EstimatorSpec",
    "Oracle",
    "make_controller",
    "make_estimator",
    "parse_entry",
    "reference_entry",
    "register_controller",
    "register_estimator",
]


@dataclass(frozen=True)
class EstimatorContext:
    """What an estimator is built from for one grasp.

    Attributes:
        gripper: the entry's gripper (its name in :data:`glbench.grippers.GRIPPERS`).
        setup: what the set-up tells the estimator (the gap, GL-Robot's start θ1).
        truth_force_n: the set-up's instrument reading now — ground truth, for the
            ``oracle`` only: an estimator of the driver's readings must not call it.
    """

    gripper: str
    setup: GraspSetup
    truth_force_n: Callable[[], float]


@dataclass(frozen=True)
class EstimatorSpec:
    """An estimator of the registry.

    Attributes:
        name: registry name.
        description: one line.
        build: makes the estimator for one grasp.
        gripper: the gripper whose model it is built on (it runs with that gripper
            only), or ``None`` for any gripper.
        reports_mode: whether its estimates carry the grasp mode and θ1 at the switch
            (it then runs the ``mode-switch`` kind).
        gives_current: whether it can say what current limit gives a force (the
            ``current-limit`` controller needs it; an estimator that only measures
            pairs with ``force-feedback``).
    """

    name: str
    description: str
    build: Callable[[EstimatorContext], Estimator]
    gripper: str | None = None
    reports_mode: bool = False
    gives_current: bool = True


@dataclass(frozen=True)
class ControllerSpec:
    """A controller of the registry.

    Attributes:
        name: registry name.
        description: one line.
        build: ``(estimator, set_force_n, speed_rpm, ceiling_a)`` → the controller for
            one grasp (``ceiling_a``: the gripper's current ceiling).
        needs_current: whether it asks the estimator for a current limit.
    """

    name: str
    description: str
    build: Callable[[Estimator, float, float, float], Controller]
    needs_current: bool = False


def _model(ctx: EstimatorContext) -> Estimator:
    from glbench.sensing import GLRobotModel

    return GLRobotModel(ctx.setup)


def _ms(ctx: EstimatorContext) -> Estimator:
    from glbench.sensing.ms import MSEstimator

    return MSEstimator(ctx.setup)


def _ms_lstm(ctx: EstimatorContext) -> Estimator:
    from glbench.sensing.ms_lstm import MSLSTMEstimator

    return MSLSTMEstimator(ctx.setup)


def _current_linear(ctx: EstimatorContext) -> Estimator:
    from glbench.bench.calibration import load_calibration
    from glbench.sensing import CurrentLinear

    return CurrentLinear(load_calibration(ctx.gripper))


def _oracle(ctx: EstimatorContext) -> Estimator:
    return Oracle(ctx.truth_force_n)


ESTIMATORS: Registry[EstimatorSpec] = Registry("estimators", "estimator")
"""The estimators by name (built-ins, then plugins: the ``glbench.estimators`` group)."""
for _spec in (
    EstimatorSpec(
        "current-linear", "grip force proportional to motor current, calibrated once per gripper at one gap",
        _current_linear,
    ),
    EstimatorSpec(
        "model", "GL-Robot's statics (Eq. 34, parallel mode) at the contact pose the set-up states; GL-Robot only",
        _model, gripper="gl-robot",
    ),
    EstimatorSpec(
        "ms", "GL-Robot's statistical mode-switch detector: a surge of the filtered current, theta1 from the encoder",
        _ms, gripper="gl-robot", reports_mode=True,
    ),
    EstimatorSpec(
        "ms-lstm",
        "the paper's estimator: MS statistics, an LSTM's mode labels, compensated theta1, Eq. 34; GL-Robot only",
        _ms_lstm, gripper="gl-robot", reports_mode=True,
    ),
    EstimatorSpec(
        "oracle", "the force sensor's own reading (ground truth): the upper bound; force-feedback only",
        _oracle, gives_current=False,
    ),
):  # fmt: skip
    ESTIMATORS.register(_spec.name, _spec)

CONTROLLERS: Registry[ControllerSpec] = Registry("controllers", "controller")
"""The controllers by name (built-ins, then plugins: the ``glbench.controllers`` group)."""
CONTROLLERS.register(
    "current-limit",
    ControllerSpec(
        "current-limit",
        "close at a speed under the current limit the estimator gives for the set force; the stall sets the force",
        CurrentLimitClose,
        needs_current=True,
    ),
)
CONTROLLERS.register(
    "force-feedback",
    ControllerSpec(
        "force-feedback",
        "close at a speed, slowing as the estimate nears the set force; hold when it reaches it",
        lambda estimator, force, speed, ceiling: ForceFeedbackClose(force, speed, ceiling),
    ),
)


def register_estimator(spec: EstimatorSpec, *, replace: bool = False) -> None:
    """Register estimator ``spec`` under its name (a plugin's estimator)."""
    ESTIMATORS.register(spec.name, spec, replace=replace)


def register_controller(spec: ControllerSpec, *, replace: bool = False) -> None:
    """Register controller ``spec`` under its name (a plugin's controller)."""
    CONTROLLERS.register(spec.name, spec, replace=replace)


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
    return f"{gripper}/{gripper_spec(gripper).reference_estimator}/current-limit"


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
    for part, registry in ((gripper, GRIPPERS), (estimator, ESTIMATORS), (controller, CONTROLLERS)):
        if part not in registry:
            known = ", ".join(registry.names())
            raise ParameterError(field, f"unknown {registry.what} {part!r} in {name!r} (known: {known})")
    e, c = ESTIMATORS.get(estimator), CONTROLLERS.get(controller)
    if e.gripper is not None and e.gripper != gripper:
        raise ParameterError(
            field, f"{name!r}: the {estimator!r} estimator is built on {e.gripper}'s model; {e.gripper} only"
        )
    if c.needs_current and not e.gives_current:
        others = ", ".join(n for n in CONTROLLERS.names() if not CONTROLLERS.get(n).needs_current)
        raise ParameterError(field, f"{name!r}: the {estimator} only measures; pair it with {others}")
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
    return ESTIMATORS.get(entry.estimator).build(EstimatorContext(entry.gripper, setup, truth_force_n))


def make_controller(
    entry: Entry, estimator: Estimator, set_force_n: float, speed_rpm: float, ceiling_a: float | None = None
) -> Controller:
    """The entry's controller for one grasp, under ``ceiling_a`` (default: its gripper's
    current ceiling).
    """
    ceiling = gripper_spec(entry.gripper).ceiling_a if ceiling_a is None else ceiling_a
    return CONTROLLERS.get(entry.controller).build(estimator, set_force_n, speed_rpm, ceiling)
