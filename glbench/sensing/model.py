"""``model``: GL-Robot's mechanism statics (Eq. 34 in parallel mode, the screw's driving
efficiency and the motor's dry friction) at the contact pose the set-up states — the
force sensor's mount, or the planner's grasp width. It assumes the grasp stays parallel
(no mode detection: that is the MS-LSTM estimator's job).
"""

from __future__ import annotations

import math

from glbench.driver.motor import DEFAULT_MOTOR, MotorParams
from glbench.driver.stall import model_current_for_force
from glbench.driver.types import DriverReading
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.mechanism.envelope import parallel_force
from glbench.mechanism.validation import parallel_theta1_range
from glbench.mechanism.workspace import parallel_gap
from glbench.sensing.base import Estimate, GraspSetup, LowPass
from glbench.sensing.linear import CURRENT_FILTER_S

__all__ = ["LINE_STEP_RAD", "ForceLine", "GLRobotModel", "force_line_near", "model_current_for_force", "theta1_for_gap"]


class ForceLine:
    """The model's pinch force as a function of the current at one θ1: Eq. 34 in parallel
    mode is affine in τa, and τa in the current, so two points of
    :func:`model_current_for_force` define it.

    With ``friction`` (the set-up's, on the face the pads press), the pads slide on along
    the face as the grip builds, and their friction at the edge of its cone takes its
    share of the drive's work: every force is the frictionless one times
    :attr:`friction_factor` (:func:`glbench.mechanism.envelope.parallel_force`).
    """

    def __init__(
        self,
        theta1_rad: float,
        params: GLRobotParams = DEFAULT_PARAMS,
        motor: MotorParams = DEFAULT_MOTOR,
        friction: float = 0.0,
    ) -> None:
        self.theta1_rad = theta1_rad
        self.friction = friction
        self._i0 = model_current_for_force(theta1_rad, 0.0, params, motor)
        self._a_per_100n = model_current_for_force(theta1_rad, 100.0, params, motor) - self._i0
        self.friction_factor = 1.0
        """The force with the pads' friction over the frictionless one (1 without friction)."""
        if friction != 0.0:
            self.friction_factor = parallel_force(params, theta1_rad, 1.0, friction=friction) / parallel_force(
                params, theta1_rad, 1.0
            )

    @property
    def a_per_n(self) -> float:
        """The current the force takes per newton [A/N]."""
        return self._a_per_100n / (100.0 * self.friction_factor)

    def frictionless_n(self, current_a: float) -> float:
        """The force [N] the current makes with frictionless pads (Eq. 34), never below 0."""
        return max(0.0, 100.0 * (current_a - self._i0) / self._a_per_100n)

    def force_n(self, current_a: float) -> float:
        """The force [N] the current makes, never below 0."""
        return self.friction_factor * self.frictionless_n(current_a)


LINE_STEP_RAD = math.radians(0.1)
"""A force line is redrawn when θ1 has moved 0.1° (about 0.3 % of the force per amp at
40°–80°): the pads of a squeezed compliant object keep closing."""


def force_line_near(
    line: ForceLine | None,
    theta1_rad: float,
    params: GLRobotParams = DEFAULT_PARAMS,
    motor: MotorParams = DEFAULT_MOTOR,
    friction: float = 0.0,
) -> ForceLine:
    """``line`` if it was drawn within :data:`LINE_STEP_RAD` of ``theta1_rad`` with
    ``friction``, else a new one there.
    """
    if line is None or abs(theta1_rad - line.theta1_rad) > LINE_STEP_RAD or line.friction != friction:
        return ForceLine(theta1_rad, params, motor, friction)
    return line


def theta1_for_gap(params: GLRobotParams, gap_m: float) -> float:
    """θ1 [rad] at which the parallel pads are ``gap_m`` apart (bisection; the gap shrinks
    as θ1 grows); the range's end if the gap is outside it.
    """
    lo, hi = parallel_theta1_range(params)
    if gap_m >= float(parallel_gap(params, lo)):
        return lo
    a, b = lo, hi
    for _ in range(60):
        m = 0.5 * (a + b)
        if float(parallel_gap(params, m)) > gap_m:
            a = m
        else:
            b = m
    return 0.5 * (a + b)


class GLRobotModel:
    """The ``model`` estimator for GL-Robot.

    Args:
        setup: the gap the object is met at (gives θ1 at contact).
        params: GL-Robot's parameters.
    """

    name = "model"

    def __init__(self, setup: GraspSetup, params: GLRobotParams = DEFAULT_PARAMS) -> None:
        self.params = params
        self.theta1_rad = theta1_for_gap(params, setup.gap_m)
        self._line = ForceLine(self.theta1_rad, params)
        self._filter = LowPass(CURRENT_FILTER_S)

    def update(self, reading: DriverReading) -> Estimate:
        """The pinch force the filtered current makes at the set-up's θ1."""
        current = self._filter.update(reading.t, reading.current_a)
        return Estimate(reading.t, self._line.force_n(current), mode="parallel", theta1_rad=self.theta1_rad)

    def current_for_force(self, force_n: float) -> float:
        """The model's current for ``force_n`` at the set-up's θ1."""
        return max(0.0, model_current_for_force(self.theta1_rad, force_n, self.params))
