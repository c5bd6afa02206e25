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

from glbench.driver.types import DriverReading
from glbench.sensing.filters import CurrentPipeline, FilteredReading

__all__ = ["SPEED_WINDOW", "FeatureStream", "Features", "batch_features"]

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
