"""The MS-LSTM's inputs per tick, in the streaming and the batch form: the pipeline's
filtered current (:class:`~glbench.sensing.filters.CurrentPipeline`), its first
derivative — the difference to the previous filtered sample over the time between the
two readings (0 at the first) — and the motor speed from the delayed encoder, its
change over the last :data:`SPEED_WINDOW` samples over their time (0 at the first).
The encoder comes out delayed to match.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from glbench.driver.motor import MotorParams
from glbench.driver.types import DriverReading
from glbench.sensing.filters import CurrentPipeline, FilteredReading

__all__ = ["SPEED_WINDOW", "AccelerationCurrent", "FeatureStream", "Features", "batch_features"]

SPEED_WINDOW = 10
"""5 ms at the 0.5 ms tick: 31 encoder counts (4096 a turn) at 60 rpm."""


@dataclass(frozen=True)
class Features:
    """One tick's features.

    Attributes:
        filtered: the pipeline's output (delayed time, filtered current, delayed encoder).
        derivative_a_s: the filtered current's first derivative [A/s].
        speed_rad_s: the motor speed from the delayed encoder [rad/s].
    """

    filtered: FilteredReading
    derivative_a_s: float
    speed_rad_s: float

    @property
    def values(self) -> tuple[float, float, float]:
        """The features in :data:`glbench.sensing.lstm.FEATURES` order; a model reads a
        prefix of it.
        """
        return (self.filtered.current_a, self.derivative_a_s, self.speed_rad_s)


class FeatureStream:
    """The features one reading at a time."""

    def __init__(self) -> None:
        self.pipeline = CurrentPipeline()
        self._last: tuple[float, float] | None = None  # (raw t, filtered current)
        self._encoder: deque[tuple[float, float]] = deque(maxlen=SPEED_WINDOW + 1)  # (raw t, delayed encoder)

    def update(self, reading: DriverReading) -> Features:
        """Take one reading."""
        f = self.pipeline.update(reading)
        d = 0.0
        if self._last is not None and reading.t > self._last[0]:
            d = (f.current_a - self._last[1]) / (reading.t - self._last[0])
        self._last = (reading.t, f.current_a)
        self._encoder.append((reading.t, f.encoder_rad))
        (ta, ea), (tb, eb) = self._encoder[0], self._encoder[-1]
        speed = (eb - ea) / (tb - ta) if tb > ta else 0.0
        return Features(f, d, speed)


class AccelerationCurrent:
    """The current the rotor's own acceleration draws, J·ω̇ / k_t [A], over the current
    pipeline's mean window: the encoder's mean speed over the newest :data:`SPAN`
    samples less its mean speed as many samples before the window's start, over the
    time between the two. A decelerating rotor hands its momentum to the screw, so the
    load takes more torque than the current makes; an accelerating one takes some of the
    current. The filtered current less this is the current that drives the load.

    Speeds from the encoder rather than the driver's filtered speed reading: a count
    over :data:`SPAN` samples is 0.13 rad/s at the 0.5 ms tick, 13 rad/s² over the 10 ms
    window (5 mA); the reading's count over one sample, smoothed over 2 ms, swings
    several times that.

    Args:
        motor: the motor's nominal parameters (rotor inertia, torque constant).
        window: samples the speed's change spans (the mean stage's).
    """

    SPAN = 6
    """Samples of each mean speed (3 ms at the 0.5 ms tick)."""

    def __init__(self, motor: MotorParams, window: int = CurrentPipeline.MEAN_WINDOW) -> None:
        self._amps_per_rad_s2 = motor.rotor_inertia_kg_m2 / motor.torque_constant_nm_per_a
        self._size = window + self.SPAN + 1  # the window's samples and a speed's span before it
        self._encoder: deque[tuple[float, float]] = deque(maxlen=self._size)  # (t, encoder)

    def update(self, reading: DriverReading) -> float:
        """Take one reading; the acceleration current over the window now [A] (0 until
        the window and a speed's span before it have filled).
        """
        e = self._encoder
        e.append((reading.t, reading.encoder_rad))
        if len(e) < self._size:
            return 0.0
        (t0, e0), (t1, e1) = e[0], e[self.SPAN]
        (t2, e2), (t3, e3) = e[-1 - self.SPAN], e[-1]
        if not (t1 > t0 and t3 > t2 and t3 + t2 > t1 + t0):
            return 0.0
        accel = ((e3 - e2) / (t3 - t2) - (e1 - e0) / (t1 - t0)) / (0.5 * (t3 + t2 - t1 - t0))
        return self._amps_per_rad_s2 * accel


def batch_features(
    t: NDArray[np.float64], current_a: NDArray[np.float64], encoder_rad: NDArray[np.float64]
) -> dict[str, NDArray[np.float64]]:
    """The features of a whole sequence of readings (what a fresh :class:`FeatureStream`
    gives, float for float): ``current_a``, ``derivative_a_s``, ``speed_rad_s``,
    ``encoder_rad`` (delayed), ``t`` (delayed).
    """
    if not len(t) == len(current_a) == len(encoder_rad):
        raise ValueError("t, current_a and encoder_rad must have the same length")
    out = CurrentPipeline().batch_arrays(t, current_a, encoder_rad)
    c = out["current_a"]
    d = np.zeros_like(c)
    if len(c) > 1:
        dt = np.diff(np.asarray(t, dtype=float))
        step = np.diff(c)
        d[1:] = np.where(dt > 0.0, step / np.where(dt > 0.0, dt, 1.0), 0.0)
    raw_t = np.asarray(t, dtype=float)
    enc = out["encoder_rad"]
    back = np.maximum(np.arange(len(c)) - SPEED_WINDOW, 0)
    span = raw_t - raw_t[back] if len(c) else raw_t
    speed = np.where(span > 0.0, (enc - enc[back]) / np.where(span > 0.0, span, 1.0), 0.0)
    return {"t": out["t"], "current_a": c, "derivative_a_s": d, "speed_rad_s": speed, "encoder_rad": enc}
