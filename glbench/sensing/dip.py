"""A contact seen as a *fall* of the closing current: where GL-Robot's springs assist the nut.

In parallel mode the torsion springs push the nut towards closing: with nothing touched
the model's nut force is −58 N to −88 N over θ1 = 73°–40°. The self-locking screw's
friction, k·|F_nut|, outweighs the assist's back-driving share F_nut·p/(2π), so a free
close still draws i_free = (|F_nut,0|·(k − p/2π) + c)/kt, 0.20–0.25 A at these angles. A
contact force F adds g·F to the nut force (g = ∂F_nut/∂F from the statics): it first
*unloads* the screw, the current falling by g·(k − p/2π)/kt per newton, to the dry
friction's floor c/kt where the nut force passes zero (at F0 = 10–28 N), and only then
rises, at g·(k + p/2π)/kt per newton — the slope of the model's force line,
:class:`~glbench.sensing.model.ForceLine` — back through i_free (at 14–39 N). A contact
detector that waits for the current to rise (``ms-lstm``'s MS surge) sees nothing of a
grip below that: a fragile object's crush force (the crisp's 5 N) lies wholly on the
falling branch.

:class:`DipWatch` reads the falling branch beside another estimator. The free-closing
level is learned while the motor closes steadily and nothing has been read, from the
samples :data:`LEARN_DELAY_S` old that came in that spell (a fall that begins after a
sample came is read, and ends the spell, before the sample is that old).
The force is the drop of the current's mean over :data:`WINDOW_S` below that level,
corrected for the rotor's acceleration (J·dω/dt: a slowing rotor needs less current),
over the falling slope — the force line's slope times (k − p/2π)/(k + p/2π) = 1 − 2η, η
the screw's efficiency — and at most F0. While the motor does not close the force is held where it was:
the screw self-locks, and the current then says nothing of the load. The larger of the
two estimates is the force.
"""

from __future__ import annotations

import dataclasses
import math
from collections import deque

from glbench.driver.motor import DEFAULT_MOTOR, MotorParams
from glbench.driver.types import DriverReading
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.sensing.base import Estimate, Estimator
from glbench.sensing.model import ForceLine, force_line_near

__all__ = ["DipWatch"]

WINDOW_S = 0.04
"""The current's mean is taken over 40 ms, 80 samples at the 2 kHz control rate. Measured
on the crisp's free close at 30 rpm, the mean's σ was 7.3 mA over 40 samples and 4.7 mA
over 80 — 0.44 N on the falling slope at θ1 = 69° (10.6 mA/N); the velocity loop
correlates the samples' 30 mA (:class:`~glbench.driver.motor.CurrentNoise`), which would
average to 3.4 mA. A pad closing at 15 rpm loads the 10 N/mm crisp ~27 N/s: 0.55 N in
half a window."""
BASELINE_TAU_S = 0.2
"""The free-closing level's time constant once learned: it follows the springs' assist as
θ1 creeps (0.202 A at 69° to 0.195 A at 73°, by the model)."""
LEARN_DELAY_S = 0.2
"""The level learns from samples 0.2 s old: a contact loading the pads 10 N/s or faster
(the crisp's 27 N/s at 15 rpm) is read above :data:`LEARN_BELOW_N` (0.15 s, and half a
window) before its first sample is that old."""
LEARN_BELOW_N = 1.5
"""The level is learned only while the fall reads under 1.5 N: three times the window's
0.44 N of noise. A gate at the noise (0.5 N was tried) learns from the high side of the
noise only, the level drifts up, and the noise then reads 3 N before a contact."""
LEARN_S = 0.2
"""The fall is read once the level has been learned over 0.2 s of steady closing (400
samples: about 2 mA of noise in the mean, 4.7 mA × √(80/400), 0.2 N)."""
CLOSING_RAD_S = 0.05
"""The motor closes when its speed exceeds 0.05 rad/s (0.5 rpm): below the slowest
crawl of a force-feedback close near its set force (a tenth of 15 rpm, 0.16 rad/s)."""
STEADY_S = 0.1
"""The level is learned once the motor has closed this long: its speed settles from a
standstill in ~0.1 s (measured at 30 rpm), and an accelerating rotor draws more."""


class DipWatch:
    """``inner``'s estimate, or — where larger — the force read from the closing current's
    fall below its free-closing level (module docstring), in parallel mode at the θ1 that
    ``inner`` reports.
    """

    def __init__(
        self, inner: Estimator, params: GLRobotParams = DEFAULT_PARAMS, motor: MotorParams = DEFAULT_MOTOR
    ) -> None:
        self.inner = inner
        self.name = f"{inner.name}+dip"
        self.params = params
        self.motor = motor
        self._share = 1.0 - 2.0 * params.lead_screw_efficiency  # falling over rising slope
        self._floor_a = motor.coulomb_friction_nm / motor.torque_constant_nm_per_a
        self._window: deque[tuple[float, float, float]] = deque()
        self._history: deque[tuple[float, float, float]] = deque()
        self._level_a: float | None = None
        self._learned = 0  # samples in the level
        self._learned_s = 0.0  # and how long they took
        self._last_left_t: float | None = None  # the last sample to leave the history
        self._closing_since: float | None = None
        self._quiet_since: float | None = None  # closing, and nothing read, since
        self._force_n = 0.0
        self._line: ForceLine | None = None

    def current_for_force(self, force_n: float) -> float | None:
        """``inner``'s current for ``force_n``."""
        return self.inner.current_for_force(force_n)

    def _corrected_mean(self) -> float:
        """The window's mean current less the rotor's acceleration current [A]."""
        samples = list(self._window)
        n = len(samples)
        mean = sum(i for _, i, _ in samples) / n
        half = n // 2
        if half == 0:
            return mean
        first, second = samples[:half], samples[half:]
        dt = sum(t for t, _, _ in second) / len(second) - sum(t for t, _, _ in first) / half
        if dt <= 0.0:
            return mean
        accel = (sum(w for _, _, w in second) / len(second) - sum(w for _, _, w in first) / half) / dt
        return mean - self.motor.rotor_inertia_kg_m2 * accel / self.motor.torque_constant_nm_per_a

    def update(self, reading: DriverReading) -> Estimate:
        """Take one reading; the larger of the two estimates."""
        estimate = self.inner.update(reading)
        sample = (reading.t, reading.current_a, reading.velocity_rad_s)
        self._window.append(sample)
        self._history.append(sample)
        while reading.t - self._window[0][0] > WINDOW_S:
            self._window.popleft()
        leaving = []
        while reading.t - self._history[0][0] > LEARN_DELAY_S:
            leaving.append(self._history.popleft())
        if estimate.mode != "parallel" or estimate.theta1_rad is None:
            return estimate
        closing = reading.velocity_rad_s > CLOSING_RAD_S
        if not closing:
            self._closing_since = None
        elif self._closing_since is None:
            self._closing_since = reading.t
        if closing and self._level_a is not None and self._learned_s >= LEARN_S:
            self._line = force_line_near(self._line, estimate.theta1_rad, self.params, self.motor)
            fall = max(0.0, self._level_a - self._corrected_mean()) / (self._share * self._line.a_per_n)
            self._force_n = min(fall, self._line.force_n(self._floor_a))
        if not closing or self._force_n >= LEARN_BELOW_N:
            self._quiet_since = None
        elif self._quiet_since is None:
            self._quiet_since = reading.t
        for t, current, _ in leaving:
            # the level learns from samples LEARN_DELAY_S old that came in the present
            # quiet spell (closing steadily, nothing read): a fall that began since a
            # sample came is read before the sample is that old, and ends the spell
            dt = t - self._last_left_t if self._last_left_t is not None else 0.0
            self._last_left_t = t
            quiet = self._quiet_since is not None and t >= self._quiet_since
            if not quiet or self._closing_since is None or t - self._closing_since < STEADY_S:
                continue
            self._learned += 1
            gain = max(1.0 / self._learned, 1.0 - math.exp(-dt / BASELINE_TAU_S))
            level = self._level_a if self._level_a is not None else current
            self._level_a = level + (current - level) * gain
            self._learned_s += dt
        if self._force_n <= estimate.force_n:
            return estimate
        return dataclasses.replace(estimate, force_n=self._force_n)
