"""A third-party glbench plugin: a gripper described by a URDF and a TOML spec, and an
estimator. ``pyproject.toml`` names both in glbench's entry-point groups, so that an
installed copy adds ``box-jaw`` to ``glbench list grippers`` and ``proportional`` to
``glbench list estimators`` without any ``--plugin``.
"""

from __future__ import annotations

from pathlib import Path

from glbench.bench.entries import EstimatorContext, EstimatorSpec
from glbench.driver.types import DriverReading
from glbench.sensing.base import Estimate
from glbench.trials.grippers import slide_gripper

__all__ = ["BOX_JAW", "PROPORTIONAL", "Proportional"]

BOX_JAW = slide_gripper(Path(__file__).with_name("box_jaw.toml"))
"""The box jaw (``glbench.grippers`` entry point ``box-jaw``)."""


class Proportional:
    """Grip force proportional to the motor current, at the drive's stated gain: what a
    datasheet gives, without calibration. For any gripper whose drive states
    ``effort_per_a`` for a slide (force per amp) — the box jaw's 50 N/A.

    Args:
        gain_n_per_a: force per amp [N/A].
    """

    name = "proportional"

    def __init__(self, gain_n_per_a: float) -> None:
        self.gain_n_per_a = gain_n_per_a

    def update(self, reading: DriverReading) -> Estimate:
        """The force the current says [N] (the driver's reading only)."""
        return Estimate(reading.t, self.gain_n_per_a * max(reading.current_a, 0.0))

    def current_for_force(self, force_n: float) -> float:
        """The current limit [A] whose stall gives ``force_n``."""
        return force_n / self.gain_n_per_a


def _build(ctx: EstimatorContext) -> Proportional:
    return Proportional(50.0)


PROPORTIONAL = EstimatorSpec(
    "proportional", "force = 50 N/A x current, the box jaw's datasheet gain (the example plugin)", _build
)
"""The estimator (``glbench.estimators`` entry point ``proportional``)."""
