"""``ms``: the mathematical-statistics estimator, the paper's statistical baseline
(section III-B): at constant motor speed the filtered current is Gaussian about its
mean; when a phalanx meets the object the load rises and the current surges out of
that distribution — the estimator declares the switch there, and reads θ1 from the
encoder (delayed as the filter delays the current, so the two refer to the same
instant) on GL-Robot's parallel path.

The statistics: the running mean and standard deviation (Welford) of the filtered
current from :data:`MSEstimator.WARMUP_S` after the start until the switch; the switch
is the first filtered sample above mean + max(K·σ, :data:`MSEstimator.MIN_RISE_A`).

What MS cannot do: tell a distal-first parallel contact from a proximal contact that
switches the grasp (both raise the current; telling them apart from the current's
fluctuation is what the LSTM is for), or compensate the filter's detection lag (the
paper's polynomial surface, Fig. 8). Its force is GL-Robot's parallel statics (Eq. 34)
at its θ1 — the enveloping contact forces from θ1, θ2, θ3 are the MS-LSTM estimator's.
"""

from __future__ import annotations

import math

import numpy as np

from glbench.driver.motor import DEFAULT_MOTOR, MotorParams
from glbench.driver.types import DriverReading
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.mechanism.kinematics import parallel_nut_position
from glbench.mechanism.scalar import LinearTable
from glbench.mechanism.validation import parallel_theta1_range
from glbench.sensing.base import Estimate, GraspSetup
from glbench.sensing.filters import CurrentPipeline
from glbench.sensing.model import ForceLine, model_current_for_force, theta1_for_gap

__all__ = ["CurrentStatistics", "MSEstimator", "ParallelPath"]


class ParallelPath:
    """θ1 from the motor's encoder on GL-Robot's parallel path, given the θ1 at which the
    encoder read zero: nut position = s(θ1 start) + encoder·pitch/2π, inverted on a table
    of the slider-crank (monotonic: the nut advances as θ1 grows).

    Args:
        params: GL-Robot's parameters.
        start_theta1_rad: θ1 at the encoder's zero [rad].
        samples: table points over the parallel range.
    """

    def __init__(self, params: GLRobotParams, start_theta1_rad: float, samples: int = 721) -> None:
        lo, hi = parallel_theta1_range(params)
        self.params = params
        self._theta1 = np.linspace(lo, hi, samples)
        self._nut = np.asarray(parallel_nut_position(params, self._theta1))
        self._s0 = float(np.interp(start_theta1_rad, self._theta1, self._nut))
        self._theta1_of_nut = LinearTable(self._nut.tolist(), self._theta1.tolist())  # numpy.interp's bits, per tick

    def nut_m(self, encoder_rad: float) -> float:
        """The nut's position [m] at a motor angle from the encoder's zero."""
        return self._s0 + encoder_rad * self.params.lead_screw_pitch_m / (2.0 * math.pi)

    def theta1(self, encoder_rad: float) -> float:
        """θ1 [rad] at a motor angle from the encoder's zero (closing positive)."""
        return self._theta1_of_nut(self.nut_m(encoder_rad))


class CurrentStatistics:
    """The filtered current's running mean and standard deviation (Welford) at constant
    speed, over :data:`WINDOW_S` from :data:`WARMUP_S` after the first sample (then
    frozen), and the surge: the first sample above mean + max(K·σ, :data:`MIN_RISE_A`).
    """

    WARMUP_S = 0.05
    """Statistics start 50 ms in: the filter windows (12.5 ms) are full and the motor has
    reached its speed (the velocity loop settles in ~10 ms)."""
    K_SIGMA = 6.0
    """A rise of six standard deviations: once in ~10⁹ samples for Gaussian noise."""
    MIN_RISE_A = 0.05
    """…and at least 50 mA (five current-sensor counts) above the mean, so that a very
    quiet stretch does not trip it."""
    MIN_SAMPLES = 40
    """Samples of statistics before a surge may be declared (20 ms at 0.5 ms)."""
    WINDOW_S = 0.3
    """The statistics describe the free closing's first 300 ms and then stay: a load that
    builds slowly (the elastic ring) would otherwise be absorbed into a running mean
    and never surge out of it. The benches start ≥ 1.5° of θ1 (≥ 0.8 s at 60 rpm)
    before the contact."""

    def __init__(self) -> None:
        self._n = 0
        self._mean = 0.0
        self._m2 = 0.0
        self._t0: float | None = None
        self.surged = False

    @property
    def mean_a(self) -> float:
        """The mean current of the statistics [A]."""
        return self._mean

    @property
    def sigma_a(self) -> float:
        """The standard deviation of the statistics [A]."""
        return math.sqrt(self._m2 / (self._n - 1)) if self._n > 1 else 0.0

    def update(self, t: float, current_a: float) -> bool:
        """One filtered sample; True from the surge on."""
        if self._t0 is None:
            self._t0 = t
        if self.surged or t - self._t0 < self.WARMUP_S:
            return self.surged
        threshold = self._mean + max(self.K_SIGMA * self.sigma_a, self.MIN_RISE_A)
        if self._n >= self.MIN_SAMPLES and current_a > threshold:
            self.surged = True
        elif t - self._t0 < self.WARMUP_S + self.WINDOW_S:
            self._n += 1
            delta = current_a - self._mean
            self._mean += delta / self._n
            self._m2 += delta * (current_a - self._mean)
        return self.surged


class MSEstimator:
    """The ``ms`` estimator for GL-Robot.

    Args:
        setup: the set-up (its start θ1 homes the encoder; without one, the θ1 of its gap).
        params: GL-Robot's parameters.
        motor: the motor's parameters (its torque constant and dry friction).
    """

    name = "ms"

    def __init__(
        self, setup: GraspSetup, params: GLRobotParams = DEFAULT_PARAMS, motor: MotorParams = DEFAULT_MOTOR
    ) -> None:
        self.params = params
        self.motor = motor
        self._setup_theta1 = theta1_for_gap(params, setup.gap_m)
        start = setup.start_theta1_rad if setup.start_theta1_rad is not None else self._setup_theta1
        self.path = ParallelPath(params, start)
        self.pipeline = CurrentPipeline()
        self.statistics = CurrentStatistics()
        self.switch_theta1_rad: float | None = None
        self._line: ForceLine | None = None

    def update(self, reading: DriverReading) -> Estimate:
        """Filter, test for the switch, estimate."""
        f = self.pipeline.update(reading)
        theta1 = self.path.theta1(f.encoder_rad)
        if self.switch_theta1_rad is None and self.statistics.update(f.t, f.current_a):
            self.switch_theta1_rad = theta1
        if self.switch_theta1_rad is None:
            return Estimate(reading.t, 0.0, mode="parallel", theta1_rad=theta1)  # no load yet
        if self._line is None:  # once, at the switch's θ1
            self._line = ForceLine(self.switch_theta1_rad, self.params, self.motor)
        return Estimate(
            reading.t, self._line.force_n(f.current_a), mode="enveloping", theta1_rad=self.switch_theta1_rad
        )

    def current_for_force(self, force_n: float) -> float:
        """The model's current for ``force_n`` at the set-up's θ1."""
        return max(0.0, model_current_for_force(self._setup_theta1, force_n, self.params, self.motor))
