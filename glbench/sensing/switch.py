"""Reading the critical θ1 off the LSTM's labels, and compensating it (section III-C,
Fig. 8).

:class:`SwitchDetector` runs the streaming LSTM on the features of each tick; the switch
is the first tick, :data:`SwitchDetector.WARMUP_S` or more after the start, of a run of
enveloping labels that lasts :data:`SwitchDetector.CONFIRM_S`. There it reads θ1 off the
delayed encoder on the parallel path (the *raw* critical angle), the closing speed from
the encoder over the stretch before the switch, and the object's size as the encoder
tells it: the distal pads' gap at the raw θ1. The raw angle lags the true one — the
filter's delay and the LSTM's need to see the current rise — by an amount that grows
with speed and depends on the object;
:class:`Compensation` is the paper's polynomial surface for that deviation, quadratic
in speed and quartic in size, fitted on the compensation set and subtracted at run time.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from glbench.driver.types import rad_s_to_rpm
from glbench.errors import ParameterError
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.mechanism.validation import parallel_theta1_range
from glbench.mechanism.workspace import parallel_gap
from glbench.sensing.lstm import LSTMStreamer
from glbench.sensing.ms import ParallelPath

__all__ = ["Compensation", "SwitchDetector", "SwitchReading"]

SPEED_DEGREE = 2
SIZE_DEGREE = 4


@dataclass(frozen=True)
class Compensation:
    """Δθ1 = Σ c_ij v^i s^j over i ≤ 2, j ≤ 4 (Fig. 8), v and s the speed and size
    standardised by the fit's references and scales.

    A quartic extrapolates wildly, so speed and size are clamped to the ranges the fit
    saw before the surface is evaluated.

    Attributes:
        speed_ref_rpm, speed_scale_rpm: v = (speed − ref) / scale.
        size_ref_m, size_scale_m: s = (size − ref) / scale.
        coefficients: c_ij, row-major over (i, j) — 15 numbers [rad].
        speed_range_rpm, size_range_m: the fit's ranges.
    """

    speed_ref_rpm: float
    speed_scale_rpm: float
    size_ref_m: float
    size_scale_m: float
    coefficients: tuple[float, ...]
    speed_range_rpm: tuple[float, float] = (0.0, math.inf)
    size_range_m: tuple[float, float] = (0.0, math.inf)

    def __post_init__(self) -> None:
        n = (SPEED_DEGREE + 1) * (SIZE_DEGREE + 1)
        if len(self.coefficients) != n:
            raise ParameterError("compensation.coefficients", f"must hold {n} numbers, got {len(self.coefficients)}")
        values = (self.speed_ref_rpm, self.speed_scale_rpm, self.size_ref_m, self.size_scale_m, *self.coefficients)
        if not all(math.isfinite(v) for v in values) or self.speed_scale_rpm <= 0.0 or self.size_scale_m <= 0.0:
            raise ParameterError("compensation", "references, scales and coefficients must be finite, scales > 0")
        for name, (lo, hi) in (("speed_range_rpm", self.speed_range_rpm), ("size_range_m", self.size_range_m)):
            if not (lo <= hi) or math.isnan(lo) or math.isnan(hi):
                raise ParameterError(f"compensation.{name}", f"must be (low, high) with low <= high, got {(lo, hi)!r}")

    SPEED_MARGIN = 0.1
    """A switch is believed at speeds up to 10 % beyond the fit's range…"""
    SIZE_MARGIN_M = 0.004
    """…and at sizes up to 4 mm beyond it (about 2° of θ1 at the family's angles)."""

    def covers(self, speed_rpm: float, size_m: float) -> bool:
        """Whether a switch seen at this speed and size lies in the domain the LSTM and
        the fit were trained on (with the margins).
        """
        v_lo, v_hi = self.speed_range_rpm
        s_lo, s_hi = self.size_range_m
        speed_ok = v_lo * (1.0 - self.SPEED_MARGIN) <= speed_rpm <= v_hi * (1.0 + self.SPEED_MARGIN)
        return speed_ok and s_lo - self.SIZE_MARGIN_M <= size_m <= s_hi + self.SIZE_MARGIN_M

    @staticmethod
    def _terms(v: NDArray[np.float64], s: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.stack([v**i * s**j for i in range(SPEED_DEGREE + 1) for j in range(SIZE_DEGREE + 1)], axis=-1)

    def deviation_rad(self, speed_rpm: float, size_m: float) -> float:
        """The raw angle's expected deviation from the true one [rad]."""
        speed = min(max(speed_rpm, self.speed_range_rpm[0]), self.speed_range_rpm[1])
        size = min(max(size_m, self.size_range_m[0]), self.size_range_m[1])
        v = np.array([(speed - self.speed_ref_rpm) / self.speed_scale_rpm])
        s = np.array([(size - self.size_ref_m) / self.size_scale_m])
        return float(self._terms(v, s)[0] @ np.asarray(self.coefficients))

    @classmethod
    def none(cls) -> Compensation:
        """No compensation (all coefficients 0)."""
        return cls(60.0, 10.0, 0.1, 0.01, (0.0,) * ((SPEED_DEGREE + 1) * (SIZE_DEGREE + 1)))

    @classmethod
    def fit(
        cls, speed_rpm: NDArray[np.float64], size_m: NDArray[np.float64], deviation_rad: NDArray[np.float64]
    ) -> Compensation:
        """Least squares over the samples (with fewer samples than the 15 coefficients,
        the least-norm solution: a tiny set's fit, not a surface to trust — the training
        metrics say how many switches it saw).

        Raises:
            ParameterError: with no samples.
        """
        speed = np.asarray(speed_rpm, dtype=float)
        size = np.asarray(size_m, dtype=float)
        if speed.size == 0:
            raise ParameterError("compensation set", "holds no detected switch to fit the compensation on")
        v_ref, v_scale = float(speed.mean()), max(float(speed.std()), 1.0)
        s_ref, s_scale = float(size.mean()), max(float(size.std()), 1e-4)
        a = cls._terms((speed - v_ref) / v_scale, (size - s_ref) / s_scale)
        coef = np.linalg.lstsq(a, np.asarray(deviation_rad, dtype=float), rcond=None)[0]
        return cls(
            v_ref, v_scale, s_ref, s_scale, tuple(float(c) for c in coef),
            (float(speed.min()), float(speed.max())), (float(size.min()), float(size.max())),
        )  # fmt: skip

    def to_dict(self) -> dict[str, float | list[float]]:
        """Plain data (for the model file)."""
        return {
            "speed_ref_rpm": self.speed_ref_rpm,
            "speed_scale_rpm": self.speed_scale_rpm,
            "size_ref_m": self.size_ref_m,
            "size_scale_m": self.size_scale_m,
            "coefficients": list(self.coefficients),
            "speed_range_rpm": list(self.speed_range_rpm),
            "size_range_m": list(self.size_range_m),
        }

    @classmethod
    def from_dict(cls, d: dict[str, object]) -> Compensation:
        """Back from :meth:`to_dict`.

        Raises:
            ParameterError: for a missing or malformed field.
        """
        try:
            coefficients = tuple(float(c) for c in d["coefficients"])  # type: ignore[attr-defined]
            v_lo, v_hi = (float(x) for x in d["speed_range_rpm"])  # type: ignore[attr-defined]
            s_lo, s_hi = (float(x) for x in d["size_range_m"])  # type: ignore[attr-defined]
            return cls(
                float(d["speed_ref_rpm"]),  # type: ignore[arg-type]
                float(d["speed_scale_rpm"]),  # type: ignore[arg-type]
                float(d["size_ref_m"]),  # type: ignore[arg-type]
                float(d["size_scale_m"]),  # type: ignore[arg-type]
                coefficients,
                (v_lo, v_hi),
                (s_lo, s_hi),
            )
        except (KeyError, TypeError, ValueError) as exc:
            raise ParameterError("compensation", f"malformed ({exc!r})") from exc


@dataclass(frozen=True)
class SwitchReading:
    """The switch as the detector saw it.

    Attributes:
        t: the (delayed) time of the switch: the first tick of the confirmed run [s].
        raw_theta1_rad: θ1 from the encoder at the switch [rad].
        speed_rpm: the closing speed before it [rpm].
        size_m: the distal pads' gap at the raw θ1 [m].
        theta1_rad: the compensated critical θ1 [rad].
        approach_speed_rpm: the closing speed before the first contact, if the estimator
            saw the contact before the switch's run began (else ``speed_rpm``) [rpm]: the
            speed the domain check reads.
    """

    t: float
    raw_theta1_rad: float
    speed_rpm: float
    size_m: float
    theta1_rad: float
    approach_speed_rpm: float


class SwitchDetector:
    """The streaming LSTM and the switch read off its labels.

    Args:
        streamer: the LSTM's streaming cell.
        path: θ1 from the encoder on the parallel path.
        compensation: the deviation surface (default none).
        params: GL-Robot's parameters.
    """

    WARMUP_S = 0.05
    """No switch in the first 50 ms: the filters' windows fill and the LSTM's state
    leaves its zero start (as the MS statistics' warm-up)."""
    CONFIRM_S = 0.04
    """The label must stay enveloping for 40 ms before the switch is declared; the
    switch is then dated to the first tick of that run. In the simulator a parallel
    pinch and a switch look alike for the first tens of ms after the contact and the
    LSTM's first labels there are a guess: on the validation part of the LSTM set (200
    closings, the 3-input model) a 0 ms run calls 35 of 40 pinches enveloping, 20 ms 1,
    40 ms none, at the cost of 7 of 160 switches missed (low-force closings whose
    motor stops right at the contact) against 0."""
    SPEED_WINDOW_S = (0.10, 0.02)
    """The closing speed is the encoder's mean rate from 100 ms to 20 ms before the
    switch (what the compensation was fitted on), and the approach speed the same
    window before the first contact, where the estimator saw one earlier (the MS
    surge). The domain check reads the approach speed: a force-feedback close slows as
    soon as its parallel estimate rises, so a switch the LSTM confirms some time after
    the contact was read at the slowed speed, outside the domain, and rejected."""

    def __init__(
        self,
        streamer: LSTMStreamer,
        path: ParallelPath,
        compensation: Compensation | None = None,
        params: GLRobotParams = DEFAULT_PARAMS,
    ) -> None:
        self.streamer = streamer
        self.streamer.reset()
        self.path = path
        self.compensation = compensation or Compensation.none()
        self.params = params
        self._history: deque[tuple[float, float]] = deque()
        self._t0: float | None = None
        self._run_start: tuple[float, float] | None = None  # (t, encoder) of the run's first tick
        self._contact: tuple[float, float] | None = None  # (t, approach speed [rpm]) of the first contact
        self.switch: SwitchReading | None = None
        self.rejected: SwitchReading | None = None
        """A confirmed run outside the compensation's domain: the grasp is taken to stay
        parallel, and no further switch is looked for."""
        self.label = 0

    def update(self, t: float, features: tuple[float, ...], encoder_rad: float, contact_t: float | None = None) -> int:
        """One tick: the (delayed) time, the LSTM's features in its order, the delayed
        encoder, and the (delayed) time of the first contact if the estimator has seen
        one; the tick's label.
        """
        logit = self.streamer.step(*features)
        self.label = int(logit > 0.0)
        if self._t0 is None:
            self._t0 = t
        if self.switch is not None or self.rejected is not None:
            return self.label
        self._history.append((t, encoder_rad))
        keep = self.SPEED_WINDOW_S[0] + self.CONFIRM_S
        while self._history and self._history[0][0] < t - keep - 1e-9:
            self._history.popleft()
        if contact_t is not None and self._contact is None:
            self._contact = (contact_t, self._speed_rpm(contact_t))
        if not (self.label and t - self._t0 >= self.WARMUP_S):
            self._run_start = None
            return self.label
        if self._run_start is None:
            self._run_start = (t, encoder_rad)
        t_run, encoder_run = self._run_start
        if t - t_run >= self.CONFIRM_S - 1e-9:
            raw = self.path.theta1(encoder_run)
            size = float(parallel_gap(self.params, raw))
            speed = self._speed_rpm(t_run)
            contact = self._contact
            approach = contact[1] if contact is not None and contact[0] < t_run else speed
            lo, hi = parallel_theta1_range(self.params)
            theta1 = min(max(raw - self.compensation.deviation_rad(speed, size), lo), hi)
            reading = SwitchReading(t_run, raw, speed, size, theta1, approach)
            if self.compensation.covers(approach, size):
                self.switch = reading
            else:  # outside what it learned (a compliant object, 300 rpm): no switch believed
                self.rejected = reading
        return self.label

    def _speed_rpm(self, t: float) -> float:
        lo, hi = t - self.SPEED_WINDOW_S[0] - 1e-9, t - self.SPEED_WINDOW_S[1] + 1e-9
        window = [(ti, e) for ti, e in self._history if lo <= ti <= hi]
        if len(window) < 2:
            window = list(self._history)
        (ta, ea), (tb, eb) = window[0], window[-1]
        return rad_s_to_rpm((eb - ea) / (tb - ta)) if tb > ta else 0.0
