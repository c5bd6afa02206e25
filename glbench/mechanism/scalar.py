"""Scalar fast paths of the loop closure and the transmission for per-step use (a
simulator or estimator calling them at 1–4 kHz), in plain ``math``: numpy's per-call
overhead dominates for one configuration. Tests hold them equal to the vectorised
:func:`glbench.mechanism.kinematics.crank_angle` and
:func:`glbench.mechanism.statics.transmission_ic`.

X_i here is computed as d_i / d_a, the signed distances of O_i and O_a from the coupler
line BC: the instantaneous-centre ratio of Eq. 25 written without the intersection point.
"""

from __future__ import annotations

import bisect
import functools
import itertools
import math
from collections.abc import Sequence

from glbench.errors import KinematicsError
from glbench.mechanism.params import GLRobotParams

__all__ = ["LinearTable", "ScalarLinkage", "crank_and_transmission", "nut_ratio", "scalar_linkage"]


class ScalarLinkage:
    """One design's loop closure and transmission, one configuration at a time, with
    the design's constants read once (a simulator calls it twice per step).

    Args:
        params: the design.
    """

    __slots__ = (
        "_ax", "_ay", "_branch", "_l1", "_l2", "_la", "_la2", "_lb2", "_lever", "_lever_angle",
        "_nut_branch", "_nut_u", "_rod2", "_rod_arm", "_rod_arm_angle",
    )  # fmt: skip

    def __init__(self, params: GLRobotParams) -> None:
        p = params
        self._l1, self._l2 = p.l1_m, p.l2_m
        self._lever, self._lever_angle = p.distal_lever_m, p.distal_lever_angle_rad
        self._ax, self._ay = p.crank_pivot_u_m, p.crank_pivot_v_m
        self._la = p.crank_length_m
        self._la2, self._lb2 = p.crank_length_m * p.crank_length_m, p.coupler_length_m * p.coupler_length_m
        self._branch = 1.0 if p.crank_branch > 0 else -1.0
        self._rod_arm, self._rod_arm_angle = p.crank_rod_arm_m, p.crank_rod_arm_angle_rad
        self._nut_u, self._nut_branch = p.nut_pin_u_m, p.nut_branch
        self._rod2 = p.rod_length_m**2

    def crank_and_transmission(self, theta1: float, theta2: float, theta3: float) -> tuple[float, float, float, float]:
        """(θa, X1, X2, X3) for one configuration.

        Raises:
            KinematicsError: if the actuation loop cannot close.
        """
        phi2 = theta1 + theta2
        alpha = phi2 + theta3
        o2x, o2y = self._l1 * math.cos(theta1), self._l1 * math.sin(theta1)
        o3x, o3y = o2x + self._l2 * math.cos(phi2), o2y + self._l2 * math.sin(phi2)
        lever = alpha - self._lever_angle
        cx, cy = o3x + self._lever * math.cos(lever), o3y + self._lever * math.sin(lever)
        ax, ay = self._ax, self._ay
        # B: circle (O_a, La) ∩ circle (C, Lb) on the design's side
        dx, dy = cx - ax, cy - ay
        d = math.hypot(dx, dy)
        along = (d * d + self._la2 - self._lb2) / (2.0 * d)
        h2 = self._la2 - along * along
        if h2 < 0.0 or d == 0.0:
            raise KinematicsError("actuation loop cannot close: coupler cannot reach the distal lever pin C")
        h = math.sqrt(h2) * self._branch
        ex, ey = dx / d, dy / d
        bx, by = ax + along * ex - h * ey, ay + along * ey + h * ex
        theta_a = math.atan2(by - ay, bx - ax)
        # signed distances from the coupler line B→C
        ux, uy = cx - bx, cy - by
        norm = math.hypot(ux, uy)
        ux, uy = ux / norm, uy / norm
        da = (ax - bx) * uy - (ay - by) * ux
        return (
            theta_a,
            ((0.0 - bx) * uy - (0.0 - by) * ux) / da,
            ((o2x - bx) * uy - (o2y - by) * ux) / da,
            ((o3x - bx) * uy - (o3y - by) * ux) / da,
        )

    def nut_ratio(self, theta_a: float) -> float:
        """ds/dθa [m/rad] of the slider-crank for one crank angle."""
        ang = theta_a + self._rod_arm_angle
        rx = self._ax + self._rod_arm * math.cos(ang)
        drx, dry = -self._rod_arm * math.sin(ang), self._rod_arm * math.cos(ang)
        du = rx - self._nut_u
        return dry - self._nut_branch * du * drx / math.sqrt(self._rod2 - du * du)


@functools.lru_cache(maxsize=16)
def scalar_linkage(params: GLRobotParams) -> ScalarLinkage:
    """The :class:`ScalarLinkage` of ``params`` (one per design)."""
    return ScalarLinkage(params)


def crank_and_transmission(
    params: GLRobotParams, theta1: float, theta2: float, theta3: float
) -> tuple[float, float, float, float]:
    """(θa, X1, X2, X3) for one configuration (:meth:`ScalarLinkage.crank_and_transmission`).

    Raises:
        KinematicsError: if the actuation loop cannot close.
    """
    return scalar_linkage(params).crank_and_transmission(theta1, theta2, theta3)


def nut_ratio(params: GLRobotParams, theta_a: float) -> float:
    """ds/dθa [m/rad] of the slider-crank for one crank angle (:meth:`ScalarLinkage.nut_ratio`)."""
    return scalar_linkage(params).nut_ratio(theta_a)


class LinearTable:
    """Piecewise-linear interpolation in a table, for one value at a time: the same
    operations in the same order as ``numpy.interp`` (so the same bits), without its
    per-call overhead of about 5 µs.

    Args:
        xs: the abscissae, strictly increasing.
        ys: the values at them.
    """

    def __init__(self, xs: Sequence[float], ys: Sequence[float]) -> None:
        if len(xs) != len(ys) or len(xs) < 2:
            raise ValueError("a table needs two or more (x, y) pairs of equal count")
        if any(b <= a for a, b in itertools.pairwise(xs)):
            raise ValueError("a table's abscissae must increase strictly")
        self._xs = [float(x) for x in xs]
        self._ys = [float(y) for y in ys]

    def __call__(self, x: float) -> float:
        """The table's value at ``x``: its end values outside the table."""
        xs, ys = self._xs, self._ys
        if math.isnan(x):  # NaN passes through, as numpy.interp's
            return x
        j = bisect.bisect_right(xs, x) - 1
        if j < 0:
            return ys[0]
        if j >= len(xs) - 1:
            return ys[-1]
        if xs[j] == x:
            return ys[j]
        slope = (ys[j + 1] - ys[j]) / (xs[j + 1] - xs[j])
        return slope * (x - xs[j]) + ys[j]
