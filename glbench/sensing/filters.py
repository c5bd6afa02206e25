"""The current's two-stage filter and the delay array that re-aligns the encoder with it
(paper, section III-B, Fig. 5): a median filter sifts out the extreme values, a mean
filter rounds the curve, and since the mean filter delays the current, the encoder's
readings pass through a delay array of the same group delay.

Each stage has ``update(x)`` for one sample (the 1 kHz control loop) and ``batch(xs)``
for a whole sequence (training data); the two give identical floats: both take the
median of the same sorted window, and both sum a window with :func:`math.fsum`, whose
result is correctly rounded whatever the order. While a window fills, a stage works on
the samples it has.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from glbench.driver.types import DriverReading
from glbench.errors import ParameterError

__all__ = ["CurrentPipeline", "DelayArray", "FilteredReading", "MeanFilter", "MedianFilter"]


def _window(name: str, n: int) -> int:
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ParameterError(name, f"must be an integer >= 1, got {n!r}")
    return n


def _median(values: Sequence[float]) -> float:
    s = sorted(values)
    m = len(s) // 2
    return s[m] if len(s) % 2 else 0.5 * (s[m - 1] + s[m])


class MedianFilter:
    """The running median of the last ``window`` samples."""

    def __init__(self, window: int) -> None:
        self.window = _window("window", window)
        self._buf: deque[float] = deque(maxlen=self.window)

    def update(self, x: float) -> float:
        """Take one sample; the median of the window."""
        self._buf.append(float(x))
        return _median(self._buf)

    def batch(self, xs: Sequence[float] | NDArray[np.float64]) -> NDArray[np.float64]:
        """The filter over a whole sequence (a fresh filter's outputs)."""
        x = [float(v) for v in xs]
        n = self.window
        return np.array([_median(x[max(0, i + 1 - n) : i + 1]) for i in range(len(x))])


class MeanFilter:
    """The running mean of the last ``window`` samples; a group delay of (window − 1)/2
    samples once full.
    """

    def __init__(self, window: int) -> None:
        self.window = _window("window", window)
        self._buf: deque[float] = deque(maxlen=self.window)

    def update(self, x: float) -> float:
        """Take one sample; the mean of the window."""
        self._buf.append(float(x))
        return math.fsum(self._buf) / len(self._buf)

    def batch(self, xs: Sequence[float] | NDArray[np.float64]) -> NDArray[np.float64]:
        """The filter over a whole sequence (a fresh filter's outputs)."""
        x = [float(v) for v in xs]
        n = self.window
        out = []
        for i in range(len(x)):
            w = x[max(0, i + 1 - n) : i + 1]
            out.append(math.fsum(w) / len(w))
        return np.array(out)


class DelayArray:
    """The sample from ``delay`` steps ago (the oldest there is while it fills)."""

    def __init__(self, delay: int) -> None:
        if isinstance(delay, bool) or not isinstance(delay, int) or delay < 0:
            raise ParameterError("delay", f"must be an integer >= 0, got {delay!r}")
        self.delay = delay
        self._buf: deque[float] = deque(maxlen=delay + 1)

    def update(self, x: float) -> float:
        """Take one sample; the one ``delay`` steps before it."""
        self._buf.append(float(x))
        return self._buf[0]

    def batch(self, xs: Sequence[float] | NDArray[np.float64]) -> NDArray[np.float64]:
        """The delay over a whole sequence (a fresh array's outputs)."""
        x = np.asarray(xs, dtype=float)
        if len(x) == 0:
            return x.copy()
        idx = np.maximum(np.arange(len(x)) - self.delay, 0)
        return x[idx]


@dataclass(frozen=True)
class FilteredReading:
    """A driver reading after the pipeline: the filtered current and the encoder's
    readings from as long ago as the filter delays the current.

    Attributes:
        t: the time the delayed samples were taken [s].
        current_a: the median- then mean-filtered current [A].
        encoder_rad: the encoder, delayed to match [rad].
        velocity_rad_s: the driver's speed estimate, delayed to match [rad/s].
    """

    t: float
    current_a: float
    encoder_rad: float
    velocity_rad_s: float


class CurrentPipeline:
    """Median filter → mean filter on the current, and delay arrays of the filter's
    group delay on time, encoder and velocity (Fig. 5).

    Args:
        median_window: samples of the median stage.
        mean_window: samples of the mean stage.
    """

    MEDIAN_WINDOW = 5
    """5 samples (2.5 ms at the 0.5 ms control tick): removes isolated spikes of up to
    two samples."""
    MEAN_WINDOW = 20
    """20 samples (10 ms): the current noise's σ falls by √20 ≈ 4.5 while a grasp's
    current rise (tens of ms) still shows."""

    def __init__(self, median_window: int = MEDIAN_WINDOW, mean_window: int = MEAN_WINDOW) -> None:
        self.median = MedianFilter(median_window)
        self.mean = MeanFilter(mean_window)
        self.delay = round((median_window - 1) / 2 + (mean_window - 1) / 2)
        """The pipeline's group delay [samples]: each window's (n − 1)/2, rounded."""
        self._t = DelayArray(self.delay)
        self._encoder = DelayArray(self.delay)
        self._velocity = DelayArray(self.delay)

    def update(self, reading: DriverReading) -> FilteredReading:
        """Take one reading."""
        return FilteredReading(
            t=self._t.update(reading.t),
            current_a=self.mean.update(self.median.update(reading.current_a)),
            encoder_rad=self._encoder.update(reading.encoder_rad),
            velocity_rad_s=self._velocity.update(reading.velocity_rad_s),
        )

    def batch(self, readings: Sequence[DriverReading]) -> dict[str, NDArray[np.float64]]:
        """A whole sequence of readings (a fresh pipeline's outputs), as arrays by field."""
        return self.batch_arrays(
            [r.t for r in readings],
            [r.current_a for r in readings],
            [r.encoder_rad for r in readings],
            [r.velocity_rad_s for r in readings],
        )

    def batch_arrays(
        self,
        t: Sequence[float] | NDArray[np.float64],
        current_a: Sequence[float] | NDArray[np.float64],
        encoder_rad: Sequence[float] | NDArray[np.float64],
        velocity_rad_s: Sequence[float] | NDArray[np.float64] | None = None,
    ) -> dict[str, NDArray[np.float64]]:
        """:meth:`batch` on the readings' fields as arrays (no velocity: zeros)."""
        fresh = CurrentPipeline(self.median.window, self.mean.window)
        velocity = np.zeros(len(t)) if velocity_rad_s is None else velocity_rad_s
        return {
            "t": fresh._t.batch(t),
            "current_a": fresh.mean.batch(fresh.median.batch(current_a)),
            "encoder_rad": fresh._encoder.batch(encoder_rad),
            "velocity_rad_s": fresh._velocity.batch(velocity),
        }
