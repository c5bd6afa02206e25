"""The estimator interface: one :meth:`Estimator.update` per control tick, fed a
:class:`~glbench.driver.types.DriverReading`, returning an :class:`Estimate`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

from glbench.driver.types import DriverReading
from glbench.errors import ParameterError
from glbench.mechanism.params import GraspMode

__all__ = ["Estimate", "Estimator", "GraspSetup", "LowPass"]


@dataclass(frozen=True)
class GraspSetup:
    """What the set-up tells an estimator before the grasp (not measured during it).

    Attributes:
        gap_m: the pad gap at which the object will be met [m] — the width of the force
            sensor's mount, or the planner's grasp width.
        start_theta1_rad: GL-Robot's θ1 where its encoder reads zero [rad] (a real driver
            homes against a stop at power-up; the benches start the fingers at a known
            pose), or None if unknown.
        friction: the Coulomb friction between the pads and the object, from what the
            object is made of (its spec's nominal figure, as a researcher would measure it
            with a tilt test; never the simulator's draw), or 0 where the set-up does not
            state it (frictionless, as the paper's Eq. 34).
    """

    gap_m: float
    start_theta1_rad: float | None = None
    friction: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.friction) and self.friction >= 0.0):
            raise ParameterError("setup.friction", f"must be a finite number >= 0, got {self.friction!r}")


@dataclass(frozen=True)
class Estimate:
    """An estimator's output at one tick.

    Attributes:
        t: the reading's time [s].
        force_n: the grip force — the normal force one finger's pad puts on the object
            (for GL-Robot, the distal phalanx at k3 = L3/2) [N].
        mode: the grasp mode the estimator believes (``parallel`` or ``enveloping``), or
            None if it does not say.
        theta1_rad: GL-Robot's proximal angle θ1 the estimator believes [rad], or None.
    """

    t: float
    force_n: float
    mode: GraspMode | None = None
    theta1_rad: float | None = None


class Estimator(Protocol):
    """A grip-force estimator."""

    name: str

    def update(self, reading: DriverReading) -> Estimate:
        """Take one reading; the estimate after it."""
        ...

    def current_for_force(self, force_n: float) -> float | None:
        """The current limit [A] this estimator expects to give ``force_n`` at the
        set-up's gap, or None if it cannot say (it only measures).
        """
        ...


class LowPass:
    """A first-order filter of a sampled signal (time constant ``tau_s``)."""

    def __init__(self, tau_s: float) -> None:
        self.tau_s = tau_s
        self._y: float | None = None
        self._t = 0.0

    def update(self, t: float, x: float) -> float:
        """Filter sample ``x`` taken at time ``t`` [s]."""
        if self._y is None:
            self._y = x
        else:
            a = 1.0 - math.exp(-max(t - self._t, 0.0) / self.tau_s)
            self._y += (x - self._y) * a
        self._t = t
        return self._y
