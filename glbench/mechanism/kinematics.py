"""Loop closure and kinematics of one GL-Robot finger (paper, section II-B, Eqs. 1–12).

The finger is the closed chain O1–O2–O3–C–B–O_a (Eq. 1: FE + ED + DC = FA + AB + BC)
with three phalanx joints θ1, θ2, θ3 and the crank angle θa; with θa given, two
passive freedoms remain, held by the torsion springs and the stops. A second loop, the
parallelogram O1–O2–H–O_p, carries the rocker plate whose stop keeps the intermediate
phalanx at ``alpha_parallel_rad`` in parallel mode; a third, the slider-crank
O_a–R–N, ties the crank to the lead-screw nut.

Everything is vectorised: angles may be numpy arrays of any (broadcastable) shape.
All points are in the finger frame (see :mod:`glbench.mechanism.params`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from glbench.errors import KinematicsError
from glbench.mechanism.geometry import circle_intersection, cross2, unit

if TYPE_CHECKING:
    from glbench.mechanism.params import GLRobotParams

__all__ = [
    "FingerPose",
    "IKSolution",
    "crank_angle",
    "crank_angle_eq12",
    "crank_pivot",
    "finger_pose",
    "fingertip",
    "inverse_kinematics",
    "nut_position",
    "nut_velocity_ratio",
    "parallel_joints",
    "parallel_nut_position",
    "parallel_theta1_from_actuator",
    "phalanx_points",
    "theta1_from_actuator",
    "theta3_from_actuator",
    "tip_height_eq5",
]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class FingerPose:
    """Every point [m] and link angle [rad] of one finger, in the finger frame.

    Attributes:
        theta_a: crank angle θa, of O_a→B from the u axis.
        theta1, theta2, theta3: phalanx joint angles (θ1 absolute, θ2, θ3 relative).
        o1, o2, o3, p: proximal, intermediate and distal joints, and the fingertip.
        a, b, c: crank pivot O_a, crank–coupler pin B, coupler–distal pin C.
        op, h: parallelogram bar pivot on the palm and bar–rocker pin.
        r, n: crank–rod pin and rod–nut pin.
        nut_v_m: the nut's position along the centreline (v coordinate of N).
    """

    theta_a: Array
    theta1: Array
    theta2: Array
    theta3: Array
    o1: Array
    o2: Array
    o3: Array
    p: Array
    a: Array
    b: Array
    c: Array
    op: Array
    h: Array
    r: Array
    n: Array
    nut_v_m: Array

    @property
    def coupler_angle(self) -> Array:
        """θb: angle of B→C from the u axis (Eq. 8)."""
        d = self.c - self.b
        return np.arctan2(d[..., 1], d[..., 0])

    @property
    def rod_angle(self) -> Array:
        """Angle of N→R from the u axis."""
        d = self.r - self.n
        return np.arctan2(d[..., 1], d[..., 0])


def crank_pivot(params: GLRobotParams) -> Array:
    """O_a in the finger frame: the paper's A = L1a·(cos ε, sin ε) from F = O1."""
    return np.array([params.crank_pivot_u_m, params.crank_pivot_v_m])


def phalanx_points(
    params: GLRobotParams, theta1: ArrayLike, theta2: ArrayLike, theta3: ArrayLike
) -> tuple[Array, Array, Array, Array]:
    """O2, O3, the fingertip P and the lever pin C for the given joint angles (Eqs. 2, 6)."""
    t1, t2, t3 = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (theta1, theta2, theta3)))
    phi2 = t1 + t2
    alpha = phi2 + t3
    o2 = params.l1_m * unit(t1)
    o3 = o2 + params.l2_m * unit(phi2)
    p = o3 + params.l3_m * unit(alpha)
    c = o3 + params.distal_lever_m * unit(alpha - params.distal_lever_angle_rad)
    return o2, o3, p, c


def crank_angle(
    params: GLRobotParams,
    theta1: ArrayLike,
    theta2: ArrayLike,
    theta3: ArrayLike,
    *,
    strict: bool = True,
) -> Array:
    """θa that closes the loop for the given phalanx joints (Eqs. 1, 7–9).

    Raises:
        KinematicsError: where the coupler cannot reach C (only with ``strict``;
            otherwise those entries are NaN).
    """
    _, _, _, c = phalanx_points(params, theta1, theta2, theta3)
    a = crank_pivot(params)
    b, ok = circle_intersection(a, params.crank_length_m, c, params.coupler_length_m, params.crank_branch)
    if strict and not np.all(ok):
        raise KinematicsError("actuation loop cannot close: coupler cannot reach the distal lever pin C")
    d = b - a
    return np.asarray(np.arctan2(d[..., 1], d[..., 0]))


def _crank_point(params: GLRobotParams, theta_a: ArrayLike) -> Array:
    return crank_pivot(params) + params.crank_length_m * unit(theta_a)


@functools.lru_cache(maxsize=64)
def _branch_sides(params: GLRobotParams) -> tuple[float, float, float]:
    """The circle-intersection sides of the three inverse loop closures, read off the
    reference pose (parallel mode, θ1 midway through the parallel range).
    :func:`glbench.mechanism.validation.validate_params` checks they hold throughout
    the workspace.
    """
    t1 = 0.5 * (params.theta1_min_rad + params.alpha_parallel_rad)
    t2 = params.alpha_parallel_rad - t1
    o2, o3, _, c = phalanx_points(params, t1, t2, 0.0)
    b = _crank_point(params, crank_angle(params, t1, t2, 0.0))
    # θ1 from θa with θ2, θ3 given: C on circles (O1, |C|) and (B, Lb).
    side_theta1 = float(np.sign(cross2(b, c)))
    # parallel path: O2 on circles (O1, l1) and (B − c0, Lb), c0 = C − O2.
    side_parallel = float(np.sign(cross2(b - (c - o2), o2)))
    # θ3 from θa with θ1, θ2 given: C on circles (O3, L3C) and (B, Lb).
    side_theta3 = float(np.sign(cross2(b - o3, c - o3)))
    return side_theta1, side_parallel, side_theta3


def theta1_from_actuator(params: GLRobotParams, theta_a: ArrayLike, theta2: ArrayLike, theta3: ArrayLike) -> Array:
    """θ1 for a given crank angle and passive joint state (the loop closure solved for
    the proximal joint: C lies on the circle of radius |O1C| about O1 and on the circle
    of radius Lb about B).

    Raises:
        KinematicsError: where the loop cannot close.
    """
    ta, t2, t3 = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (theta_a, theta2, theta3)))
    _, _, _, c_local = phalanx_points(params, np.zeros_like(t2), t2, t3)
    radius = np.hypot(c_local[..., 0], c_local[..., 1])
    b = _crank_point(params, ta)
    side = _branch_sides(params)[0]
    c, ok = circle_intersection(np.zeros(2), radius, b, params.coupler_length_m, side)
    if not np.all(ok):
        raise KinematicsError("actuation loop cannot close for the given θa, θ2, θ3")
    return np.asarray(np.arctan2(c[..., 1], c[..., 0]) - np.arctan2(c_local[..., 1], c_local[..., 0]))


def parallel_joints(params: GLRobotParams, theta1: ArrayLike) -> tuple[Array, Array]:
    """(θ2, θ3) on the parallel-mode path: the parallelogram stop holds the intermediate
    at α_parallel and the distal rests straight (contact-order case 1).
    """
    t1 = np.asarray(theta1, dtype=float)
    return params.alpha_parallel_rad - t1, np.zeros_like(t1)


def parallel_nut_position(params: GLRobotParams, theta1: ArrayLike) -> Array:
    """Nut position s [m] on the parallel-mode path at θ1 (it grows as θ1 grows)."""
    t2, t3 = parallel_joints(params, theta1)
    return nut_position(params, crank_angle(params, np.asarray(theta1, dtype=float), t2, t3))


def parallel_theta1_from_actuator(params: GLRobotParams, theta_a: ArrayLike) -> Array:
    """θ1 on the parallel path for a crank angle: the intermediate and distal translate,
    so O2 lies on the circle (O1, l1) and on the circle (B − c0, Lb), c0 = C − O2.

    Raises:
        KinematicsError: where θa is outside the parallel path's range.
    """
    ta = np.asarray(theta_a, dtype=float)
    alpha = params.alpha_parallel_rad
    c0 = params.l2_m * unit(alpha) + params.distal_lever_m * unit(alpha - params.distal_lever_angle_rad)
    b = _crank_point(params, ta)
    side = _branch_sides(params)[1]
    o2, ok = circle_intersection(np.zeros(2), params.l1_m, b - c0, params.coupler_length_m, side)
    if not np.all(ok):
        raise KinematicsError("θa outside the parallel-mode path")
    return np.asarray(np.arctan2(o2[..., 1], o2[..., 0]))


def theta3_from_actuator(params: GLRobotParams, theta_a: ArrayLike, theta1: ArrayLike, theta2: ArrayLike) -> Array:
    """θ3 for a crank angle with θ1 and θ2 locked (contact-order case 2: the
    intermediate phalanx is stopped by the object and only the distal moves).

    Raises:
        KinematicsError: where the loop cannot close.
    """
    ta, t1, t2 = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (theta_a, theta1, theta2)))
    _, o3, _, _ = phalanx_points(params, t1, t2, np.zeros_like(t1))
    b = _crank_point(params, ta)
    side = _branch_sides(params)[2]
    c, ok = circle_intersection(o3, params.distal_lever_m, b, params.coupler_length_m, side)
    if not np.all(ok):
        raise KinematicsError("actuation loop cannot close with θ1, θ2 locked")
    d = c - o3
    lever_angle = np.arctan2(d[..., 1], d[..., 0])
    alpha = lever_angle + params.distal_lever_angle_rad
    return np.asarray(np.angle(np.exp(1j * (alpha - t1 - t2))))


def nut_position(params: GLRobotParams, theta_a: ArrayLike) -> Array:
    """Nut position s [m] (v coordinate of the rod's nut pin N) for a crank angle: the
    slider-crank |R − N| = L_rod with N = (nut_pin_u, s).
    """
    ta = np.asarray(theta_a, dtype=float)
    r = crank_pivot(params) + params.crank_rod_arm_m * unit(ta + params.crank_rod_arm_angle_rad)
    du = r[..., 0] - params.nut_pin_u_m
    disc = params.rod_length_m**2 - du**2
    if np.any(disc < 0.0):
        raise KinematicsError("rod cannot reach the nut for this crank angle")
    return np.asarray(r[..., 1] + params.nut_branch * np.sqrt(disc))


def nut_velocity_ratio(params: GLRobotParams, theta_a: ArrayLike) -> Array:
    """ds/dθa [m/rad] of the slider-crank, analytically: with R = O_a + r_c·dir(θa + δ),
    s = R_v + σ·sqrt(L² − (R_u − n_u)²), so ds/dθa = R_v' − σ (R_u − n_u) R_u' / sqrt(...).
    """
    ta = np.asarray(theta_a, dtype=float)
    ang = ta + params.crank_rod_arm_angle_rad
    r = crank_pivot(params) + params.crank_rod_arm_m * unit(ang)
    dr = params.crank_rod_arm_m * np.stack([-np.sin(ang), np.cos(ang)], axis=-1)
    du = r[..., 0] - params.nut_pin_u_m
    root = np.sqrt(params.rod_length_m**2 - du**2)
    return np.asarray(dr[..., 1] - params.nut_branch * du * dr[..., 0] / root)


def finger_pose(params: GLRobotParams, theta1: ArrayLike, theta2: ArrayLike, theta3: ArrayLike) -> FingerPose:
    """The pose of every link for the given phalanx joints (θa follows by loop closure).

    Use :func:`theta1_from_actuator` first when the actuator input is what is known.
    """
    t1, t2, t3 = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (theta1, theta2, theta3)))
    o2, o3, p, c = phalanx_points(params, t1, t2, t3)
    ta = crank_angle(params, t1, t2, t3)
    a = np.broadcast_to(crank_pivot(params), o2.shape)
    b = _crank_point(params, ta)
    offset = np.array([params.parallelogram_offset_u_m, params.parallelogram_offset_v_m])
    op = np.broadcast_to(offset, o2.shape)
    h = o2 + offset
    r = a + params.crank_rod_arm_m * unit(ta + params.crank_rod_arm_angle_rad)
    s = nut_position(params, ta)
    n = np.stack([np.full_like(s, params.nut_pin_u_m), s], axis=-1)
    return FingerPose(ta, t1, t2, t3, np.zeros_like(o2), o2, o3, p, a, b, c, op, h, r, n, s)


def fingertip(params: GLRobotParams, theta1: ArrayLike, theta2: ArrayLike, theta3: ArrayLike) -> Array:
    """Fingertip P (Eq. 2 with β = θ1 + θ2 and α = β + θ3, the absolute angles)."""
    return phalanx_points(params, theta1, theta2, theta3)[2]


# --- the paper's inverse kinematics, Eqs. 3–12 ---------------------------------------


def tip_height_eq5(params: GLRobotParams, p_u: ArrayLike, alpha: ArrayLike, beta: ArrayLike) -> Array:
    """p_y of the fingertip from p_x (here p_u) with the distal at absolute angle α and
    the intermediate at β (Eqs. 3–5, the positive root, as the paper chooses).

    Raises:
        KinematicsError: where the discriminant of Eq. 5 is negative (no pose of the
            proximal phalanx puts the fingertip at that p_u).
    """
    px = np.asarray(p_u, dtype=float)
    al = np.asarray(alpha, dtype=float)
    be = np.asarray(beta, dtype=float)
    l1, l2, l3 = params.l1_m, params.l2_m, params.l3_m
    k1 = 2.0 * (l2 * np.cos(be) + l3 * np.cos(al))
    k2 = 2.0 * (l2 * np.sin(be) + l3 * np.sin(al))
    k3 = l2**2 + l3**2 - l1**2 + 2.0 * l2 * l3 * np.cos(al - be)
    disc = k2**2 - 4.0 * (px**2 - k1 * px + k3)
    if np.any(disc < 0.0):
        raise KinematicsError("Eq. 5 has no real solution: p_u is out of the proximal phalanx's reach")
    return np.asarray(0.5 * (k2 + np.sqrt(disc)))


def crank_angle_eq12(params: GLRobotParams, c: ArrayLike) -> Array:
    """θa from the lever pin C (Eqs. 9–12), choosing the root of Eq. 12 whose B lies on
    the side of the design's branch.

    Eq. 10 as printed reads ρ1 = 2·L1a·(L1a cos ε − c_x); expanding Eq. 9 gives
    ρ1 = 2·La·(L1a cos ε − c_x) (and the third coefficient is ρ3, printed as ρ2).

    Raises:
        KinematicsError: where ρ2² < ρ3² − ρ1² (Eq. 12 has no solution).
    """
    cc = np.asarray(c, dtype=float)
    la, lb = params.crank_length_m, params.coupler_length_m
    au, av = params.crank_pivot_u_m, params.crank_pivot_v_m  # L1a cos ε, L1a sin ε
    rho1 = 2.0 * la * (au - cc[..., 0])
    rho2 = 2.0 * la * (av - cc[..., 1])
    rho3 = (cc[..., 0] - au) ** 2 + (cc[..., 1] - av) ** 2 + la**2 - lb**2
    disc = rho2**2 - (rho3 - rho1) * (rho3 + rho1)
    if np.any(disc < 0.0):
        raise KinematicsError("Eq. 12 has no solution: rho2^2 < rho3^2 - rho1^2 (C out of the crank's reach)")
    root = np.sqrt(disc)
    candidates = []
    for sign in (1.0, -1.0):
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (-rho2 + sign * root) / (rho3 - rho1)
        # rho3 == rho1: Eq. 11 is linear, t = -(rho1 + rho3) / (2 rho2); the other root is at t = ∞ (θa = π).
        t = np.where(np.isclose(rho3, rho1), -(rho1 + rho3) / (2.0 * rho2) if sign > 0 else np.inf, t)
        candidates.append(2.0 * np.arctan(t))
    th_plus, th_minus = candidates
    a = crank_pivot(params)
    b_plus = a + la * unit(th_plus)
    side_plus = np.sign(cross2(cc - a, b_plus - a))
    return np.asarray(np.where(side_plus == np.sign(params.crank_branch), th_plus, th_minus))


@dataclass(frozen=True)
class IKSolution:
    """Result of :func:`inverse_kinematics`: the fingertip height and every joint [rad]."""

    p_v: Array
    theta1: Array
    theta2: Array
    theta3: Array
    theta_a: Array


def inverse_kinematics(
    params: GLRobotParams,
    p_u: ArrayLike,
    alpha: ArrayLike | None = None,
    beta: ArrayLike | None = None,
) -> IKSolution:
    """The paper's inverse kinematics (Eqs. 2–12): from the fingertip's p_u and the
    absolute angles of the distal (α) and intermediate (β) phalanges, the fingertip
    height, the phalanx joints and the actuation angle θa.

    With α and β omitted this is the parallel mode (α = β = α_parallel), where the
    fingertip moves on a one-parameter path and p_u alone fixes the pose.

    Raises:
        KinematicsError: where Eq. 5 or Eq. 12 has no solution.
    """
    al = np.asarray(params.alpha_parallel_rad if alpha is None else alpha, dtype=float)
    be = np.asarray(params.alpha_parallel_rad if beta is None else beta, dtype=float)
    pu = np.asarray(p_u, dtype=float)
    pv = tip_height_eq5(params, pu, al, be)
    p = np.stack(np.broadcast_arrays(pu, pv), axis=-1)
    o3 = p - params.l3_m * unit(al)
    o2 = o3 - params.l2_m * unit(be)
    theta1 = np.arctan2(o2[..., 1], o2[..., 0])
    # Eq. 6: C = P − L3·dir(α) + L3C·dir(α − γ)
    c = o3 + params.distal_lever_m * unit(al - params.distal_lever_angle_rad)
    theta_a = crank_angle_eq12(params, c)
    return IKSolution(pv, theta1, be - theta1, np.broadcast_to(al - be, theta1.shape), theta_a)
