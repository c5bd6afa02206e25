"""Statics of one GL-Robot finger (paper, section II-C, Eqs. 13–35).

* :func:`jacobian` — J of Eq. 19 (contact-point velocities from joint rates).
* :func:`transmission_ic` — the first row of T (Eqs. 21–31) by instantaneous centres
  (Kennedy's theorem), in the paper's two cases L_a ≥ L_ic and L_a < L_ic.
* :func:`transmission_numeric` — the same row by differentiating the loop closure, an
  independent second computation.
* :func:`joint_torques` — Eq. 32; :func:`contact_forces` — Eq. 34, with the paper's
  row-and-column deletion for fewer-than-full contacts.
* :func:`constrained_contact_forces` — the same power balance (Eq. 13) restricted to the
  motions the engaged stops allow (the contact-order cases of section II-C), with the
  stop reactions; this is how the parallel mode (case 1) is computed.

Sign conventions: joint rates and torques are positive in the closing sense; a contact
force is positive when it pushes on the object along the phalanx's inner normal; the
contact arm k_i is measured from joint O_i along phalanx i.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from glbench.errors import SingularConfigurationError
from glbench.mechanism.geometry import cross2
from glbench.mechanism.kinematics import crank_angle, crank_pivot, phalanx_points
from glbench.mechanism.params import GLRobotParams

__all__ = [
    "STOP_GRADIENTS",
    "ConstrainedStatics",
    "Stop",
    "constrained_contact_forces",
    "contact_forces",
    "jacobian",
    "joint_torques",
    "spring_torques",
    "tangential_jacobian",
    "transmission_ic",
    "transmission_matrix",
    "transmission_numeric",
]

Array = NDArray[np.float64]


def _angles(theta1: ArrayLike, theta2: ArrayLike, theta3: ArrayLike) -> tuple[Array, Array, Array]:
    t1, t2, t3 = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (theta1, theta2, theta3)))
    return t1, t2, t3


def jacobian(params: GLRobotParams, theta2: ArrayLike, theta3: ArrayLike, k: ArrayLike) -> Array:
    """J of Eq. 19, shape ``(..., 3, 3)``: lower triangular with k_i on the diagonal,
    r12 = k2 + L1 cos θ2, r13 = k3 + L1 cos(θ2 + θ3) + L2 cos θ3, r23 = k3 + L2 cos θ3.

    Args:
        theta2, theta3: relative joint angles [rad].
        k: contact arms ``(..., 3)`` [m], k_i from O_i along phalanx i.
    """
    kk = np.asarray(k, dtype=float)
    t2, t3 = np.broadcast_arrays(np.asarray(theta2, dtype=float), np.asarray(theta3, dtype=float))
    shape = np.broadcast_shapes(t2.shape, kk.shape[:-1])
    t2 = np.broadcast_to(t2, shape)
    t3 = np.broadcast_to(t3, shape)
    kk = np.broadcast_to(kk, (*shape, 3))
    k1, k2, k3 = kk[..., 0], kk[..., 1], kk[..., 2]
    j = np.zeros((*shape, 3, 3))
    j[..., 0, 0] = k1
    j[..., 1, 0] = k2 + params.l1_m * np.cos(t2)
    j[..., 1, 1] = k2
    j[..., 2, 0] = k3 + params.l1_m * np.cos(t2 + t3) + params.l2_m * np.cos(t3)
    j[..., 2, 1] = k3 + params.l2_m * np.cos(t3)
    j[..., 2, 2] = k3
    return j


def tangential_jacobian(
    params: GLRobotParams, theta1: ArrayLike, theta2: ArrayLike, theta3: ArrayLike, k: ArrayLike
) -> Array:
    """J_t, shape ``(..., 3, 3)``: entry (j, i) is the moment about joint O_i (closing
    positive) of a unit force on the object along phalanx j's direction (O_j towards its
    tip), at its pad point — k_j along the phalanx and the pad offset out along its inner
    normal; equally that pad point's velocity along the phalanx per unit θ̇_i. Zero for
    i > j. The friction counterpart of J (Eq. 19), whose rows are the normal forces'.
    """
    t1, t2, t3 = _angles(theta1, theta2, theta3)
    kk = np.broadcast_to(np.asarray(k, dtype=float), (*t1.shape, 3))
    o2, o3, _, _ = phalanx_points(params, t1, t2, t3)
    joints = (np.zeros_like(o2), o2, o3)
    out = np.zeros((*t1.shape, 3, 3))
    for j, angle in enumerate((t1, t1 + t2, t1 + t2 + t3)):
        direction = np.stack([np.cos(angle), np.sin(angle)], axis=-1)
        normal = np.stack([-np.sin(angle), np.cos(angle)], axis=-1)  # inner normal
        point = joints[j] + kk[..., j, None] * direction + params.pad_offset_m * normal
        for i in range(j + 1):
            out[..., j, i] = cross2(point - joints[i], direction)
    return out


def transmission_ic(params: GLRobotParams, theta1: ArrayLike, theta2: ArrayLike, theta3: ArrayLike) -> Array:
    """X_i = θ̇a/θ̇i (Eq. 24) by instantaneous centres, shape ``(..., 3)``.

    For joint i, locking the others makes O_a–O_b–O_c–O_i a four-bar (crank O_aB,
    coupler BC, body i pivoting at O_i). Its relative instantaneous centre O_v is where
    the line O_bO_c meets the line O_aO_i (Kennedy), and Eq. 25 gives the ratio.
    With b = λ_i + θa, the crank's angle from O_a→O_i, and φ_i, the angle of O_i→O_c
    from the same direction, the lengths on that line are (Eqs. 28 and 31)

        L_va = L_a [L_ia sin b − L_ic sin(φ_i − b)] / (L_a sin b − L_ic sin φ_i)
        L_vi = L_ic [L_ia sin φ_i + L_a sin(b − φ_i)] / (L_ic sin φ_i − L_a sin b)

    and X_i = (L_va − L_ia)/L_va when L_a ≥ L_ic, X_i = L_vi/(L_vi − L_ia) otherwise.
    The lengths are signed (positive from O_a towards O_i, resp. from O_i towards O_a),
    so one formula covers the sub-cases φ_i ≥ π/2 and φ_i < π/2 of Fig. 4. As printed,
    Eqs. 27–28 and 30–31 carry the opposite sign on the L_ic sin(φ_i − b) and
    L_a sin(b − φ_i) terms; the signs here are the ones the area method gives with these
    angle definitions, and they agree with the loop closure (tests).
    """
    t1, t2, t3 = _angles(theta1, theta2, theta3)
    o2, o3, _, c = phalanx_points(params, t1, t2, t3)
    ta = crank_angle(params, t1, t2, t3)
    a = crank_pivot(params)
    la = params.crank_length_m
    out = np.empty((*t1.shape, 3))
    for i, o_i in enumerate((np.zeros_like(o2), o2, o3)):
        ground = o_i - a
        l_ia = np.hypot(ground[..., 0], ground[..., 1])
        ground_angle = np.arctan2(ground[..., 1], ground[..., 0])
        ic = c - o_i
        l_ic = np.hypot(ic[..., 0], ic[..., 1])
        b_ang = ta - ground_angle  # λ_i + θa
        phi = np.arctan2(ic[..., 1], ic[..., 0]) - ground_angle
        with np.errstate(divide="ignore", invalid="ignore"):
            l_va = la * (l_ia * np.sin(b_ang) - l_ic * np.sin(phi - b_ang)) / (la * np.sin(b_ang) - l_ic * np.sin(phi))
            l_vi = l_ic * (l_ia * np.sin(phi) + la * np.sin(b_ang - phi)) / (l_ic * np.sin(phi) - la * np.sin(b_ang))
            x_case1 = (l_va - l_ia) / l_va
            x_case2 = l_vi / (l_vi - l_ia)
        out[..., i] = np.where(la >= l_ic, x_case1, x_case2)
    return out


def transmission_numeric(
    params: GLRobotParams,
    theta1: ArrayLike,
    theta2: ArrayLike,
    theta3: ArrayLike,
    step_rad: float = 1e-4,
) -> Array:
    """X_i = ∂θa/∂θ_i by differentiating the loop closure :func:`crank_angle`
    (fourth-order central differences), shape ``(..., 3)``.
    """
    t = np.stack(_angles(theta1, theta2, theta3), axis=-1)
    out = np.empty_like(t)
    for i in range(3):
        e = np.zeros(3)
        e[i] = step_rad

        def f(shift: float, _e: Array = e) -> Array:
            q = t + shift * _e
            return crank_angle(params, q[..., 0], q[..., 1], q[..., 2])

        d1 = f(1.0) - f(-1.0)
        d2 = f(2.0) - f(-2.0)
        d1 = np.angle(np.exp(1j * d1))
        d2 = np.angle(np.exp(1j * d2))
        out[..., i] = (8.0 * d1 - d2) / (12.0 * step_rad)
    return out


def transmission_matrix(params: GLRobotParams, theta1: ArrayLike, theta2: ArrayLike, theta3: ArrayLike) -> Array:
    """T of Eq. 22, shape ``(..., 3, 3)``: [θ̇a, θ̇2, θ̇3]ᵀ = T [θ̇1, θ̇2, θ̇3]ᵀ."""
    x = transmission_ic(params, theta1, theta2, theta3)
    t = np.zeros((*x.shape[:-1], 3, 3))
    t[..., 0, :] = x
    t[..., 1, 1] = 1.0
    t[..., 2, 2] = 1.0
    return t


def spring_torques(params: GLRobotParams, theta2: ArrayLike, theta3: ArrayLike) -> tuple[Array, Array]:
    """τ2 = −K2 Δθ2 and τ3 = −K3 Δθ3 (Eq. 15), Δθ measured from the springs' neutral
    angles (so that the preload is included) [N·m].
    """
    k = params.spring_stiffness_nm_per_rad
    tau2 = -k * (np.asarray(theta2, dtype=float) - params.theta2_free_rad)
    tau3 = -k * (np.asarray(theta3, dtype=float) - params.theta3_free_rad)
    return tau2, tau3


def joint_torques(
    params: GLRobotParams, tau_a: ArrayLike, theta1: ArrayLike, theta2: ArrayLike, theta3: ArrayLike
) -> Array:
    """τ' = Tᵀ t (Eqs. 18, 32), shape ``(..., 3)`` [N·m]:
    τ'1 = X1 τa, τ'2 = X2 τa − K2 Δθ2, τ'3 = X3 τa − K3 Δθ3.
    """
    t1, t2, t3 = _angles(theta1, theta2, theta3)
    x = transmission_ic(params, t1, t2, t3)
    ta = np.asarray(tau_a, dtype=float)[..., None]
    tau2, tau3 = spring_torques(params, t2, t3)
    out = x * ta
    out[..., 1] = out[..., 1] + tau2
    out[..., 2] = out[..., 2] + tau3
    return out


def _check_arms(k: Array, in_contact: NDArray[np.bool_]) -> None:
    if np.any(np.isnan(k)):
        raise SingularConfigurationError("contact arm k is NaN")
    arms = np.where(in_contact, np.abs(k), np.inf)
    if np.any(arms < 1e-9):
        i = int(np.argwhere(arms < 1e-9)[0][-1]) + 1
        raise SingularConfigurationError(
            f"J is singular: contact arm k{i} = 0 on a phalanx in contact (Eq. 34 needs k1·k2·k3 ≠ 0); "
            f"mark phalanx {i} as not in contact or move the contact point"
        )


def contact_forces(
    params: GLRobotParams,
    tau_a: ArrayLike,
    theta1: ArrayLike,
    theta2: ArrayLike,
    theta3: ArrayLike,
    k: ArrayLike,
    in_contact: Sequence[bool] = (True, True, True),
) -> Array:
    """Contact forces F = J⁻ᵀ Tᵀ t (Eqs. 18, 33–34), shape ``(..., 3)`` [N].

    With all three phalanges in contact this is Eq. 34 in closed form. For fewer than
    full contacts the paper's method applies: the rows and columns of the phalanges out
    of contact are deleted from J (and their f_i, τ'_i from the vectors), and their
    forces are zero.

    Raises:
        SingularConfigurationError: when a phalanx marked in contact has k_i = 0, or no
            phalanx is in contact.
    """
    mask = np.asarray(in_contact, dtype=bool)
    if not mask.any():
        raise SingularConfigurationError("no phalanx in contact: the contact forces are undefined")
    t1, t2, t3 = _angles(theta1, theta2, theta3)
    kk = np.broadcast_to(np.asarray(k, dtype=float), (*t1.shape, 3))
    _check_arms(kk, mask)
    tau = joint_torques(params, tau_a, t1, t2, t3)
    jac = jacobian(params, t2, t3, kk)
    if mask.all():
        k1, k2, k3 = kk[..., 0], kk[..., 1], kk[..., 2]
        r12, r13, r23 = jac[..., 1, 0], jac[..., 2, 0], jac[..., 2, 1]
        f1 = tau[..., 0] / k1 - r12 / (k1 * k2) * tau[..., 1] + (r12 * r23 - k2 * r13) / (k1 * k2 * k3) * tau[..., 2]
        f2 = tau[..., 1] / k2 - r23 / (k2 * k3) * tau[..., 2]
        f3 = tau[..., 2] / k3
        return np.stack([f1, f2, f3], axis=-1)
    idx = np.flatnonzero(mask)
    jt = np.swapaxes(jac, -1, -2)[..., idx[:, None], idx[None, :]]
    sub = np.linalg.solve(jt, tau[..., idx][..., None])[..., 0]
    out = np.zeros((*t1.shape, 3))
    out[..., idx] = sub
    return out


STOP_GRADIENTS: dict[str, tuple[float, float, float]] = {
    # Each stop is a constraint g(θ) = const with gradient ∂g/∂(θ1, θ2, θ3); its reaction
    # λ ≥ 0 is a generalised force λ·∇g that pushes the joints away from the stop.
    "parallelogram": (1.0, 1.0, 0.0),  # rocker plate: θ1 + θ2 ≥ α_parallel
    "theta3_min": (0.0, 0.0, 1.0),  # distal rests straight: θ3 ≥ 0
    "theta2_min": (0.0, 1.0, 0.0),  # θ2 ≥ 0
    "theta2_max": (0.0, -1.0, 0.0),  # θ2 ≤ θ2max
    "theta3_max": (0.0, 0.0, -1.0),  # θ3 ≤ θ3max
    "theta1_fixed": (1.0, 0.0, 0.0),  # proximal held (e.g. blocked by an obstacle)
    "theta2_held": (0.0, 1.0, 0.0),  # intermediate joint in spring equilibrium, off its stops
    "theta3_held": (0.0, 0.0, 1.0),  # distal joint in spring equilibrium, off its stops
}
"""Stops by name, and the sign in which each one's reaction acts (+1: pushes the
coordinate up). ``theta1_fixed`` and the ``*_held`` constraints are bilateral: a held
joint is one whose spring balances the actuator with no contact on its phalanx (case 3,
section II-C); holding it leaves the contact forces of Eq. 34 with that phalanx's row and
column deleted, and its reaction is the imbalance at another τa."""


class Stop:
    """Names of the stops for :func:`constrained_contact_forces`."""

    PARALLELOGRAM = "parallelogram"
    THETA3_MIN = "theta3_min"
    THETA2_MIN = "theta2_min"
    THETA2_MAX = "theta2_max"
    THETA3_MAX = "theta3_max"
    THETA1_FIXED = "theta1_fixed"
    THETA2_HELD = "theta2_held"
    THETA3_HELD = "theta3_held"


@dataclass(frozen=True)
class ConstrainedStatics:
    """Result of :func:`constrained_contact_forces`.

    Attributes:
        forces_n: contact forces ``(..., 3)`` [N], zero where not in contact.
        stop_reactions_nm: reaction ``(..., n_stops)`` [N·m] of each engaged stop,
            in the order given; a negative value means that stop would open (the
            assumed mode does not hold).
    """

    forces_n: Array
    stop_reactions_nm: Array


def constrained_contact_forces(
    params: GLRobotParams,
    tau_a: ArrayLike,
    theta1: ArrayLike,
    theta2: ArrayLike,
    theta3: ArrayLike,
    k: ArrayLike,
    in_contact: Sequence[bool],
    stops: Sequence[str] = (),
    friction: ArrayLike | None = None,
) -> ConstrainedStatics:
    """Contact forces with some stops engaged: the power balance of Eq. 13 over the
    joint motions the stops allow, θ̇ = S q̇ with S spanning the null space of the
    engaged stops' gradients G, so (J S)ᵀ F = Sᵀ τ'. The stop reactions λ follow from
    τ' − Jᵀ F + Gᵀ λ = 0.

    ``friction`` (``(..., 3)``, one per phalanx; None: frictionless, as Eq. 34) adds
    Coulomb friction at the limit of its cone: phalanx j's pad pushes the object along
    its own direction with friction_j × its normal force, friction_j = μ·s_j where s_j =
    ±1 is the direction its pad slides along the phalanx. J's rows become
    J + diag(friction)·J_t (:func:`tangential_jacobian`), and F are still the normal forces.

    With no stops and all contacts this equals :func:`contact_forces`. In parallel mode
    (case 1: distal contact, parallelogram and θ3 stops engaged) S = (1, −1, 0)ᵀ and
    f3 = [(X1 − X2) τa + K2 Δθ2·(−1)·(−1)] / (r13 − r23) — the same power balance along
    the parallel path.

    Raises:
        SingularConfigurationError: if the number of free motions differs from the
            number of contacts, or (J S)ᵀ restricted to the contacts is singular.
    """
    mask = np.asarray(in_contact, dtype=bool)
    t1, t2, t3 = _angles(theta1, theta2, theta3)
    kk = np.broadcast_to(np.asarray(k, dtype=float), (*t1.shape, 3))
    _check_arms(kk, mask)
    g = np.array([STOP_GRADIENTS[s] for s in stops], dtype=float).reshape(len(stops), 3)
    if len(stops):
        _, sv, vt = np.linalg.svd(g)
        rank = int(np.sum(sv > 1e-12))
        s_mat = vt[rank:].T  # (3, m)
    else:
        rank = 0
        s_mat = np.eye(3)
    m = s_mat.shape[1]
    idx = np.flatnonzero(mask)
    if m != idx.size or rank != len(stops):
        raise SingularConfigurationError(
            f"{idx.size} contact(s) with {m} free joint motion(s): the statics is not determined"
        )
    tau = joint_torques(params, tau_a, t1, t2, t3)
    jac = jacobian(params, t2, t3, kk)
    if friction is not None:
        mu = np.broadcast_to(np.asarray(friction, dtype=float), (*t1.shape, 3))
        jac = jac + mu[..., :, None] * tangential_jacobian(params, t1, t2, t3, kk)
    js = (jac @ s_mat)[..., idx, :]  # (..., n_contacts, m)
    lhs = np.swapaxes(js, -1, -2)  # (JS)ᵀ restricted to the contacts: (..., m, n)
    rhs = (tau @ s_mat)[..., None]
    det = np.linalg.det(lhs) if m else np.ones(t1.shape)
    if np.any(np.abs(det) < 1e-15):
        raise SingularConfigurationError("(J S)ᵀ is singular at this configuration")
    sub = np.linalg.solve(lhs, rhs)[..., 0] if m else np.zeros((*t1.shape, 0))
    forces = np.zeros((*t1.shape, 3))
    forces[..., idx] = sub
    residual = np.einsum("...ji,...j->...i", jac, forces) - tau  # Jᵀ F − τ' = Gᵀ λ
    if len(stops):
        lam = np.linalg.lstsq(g.T, residual.reshape(-1, 3).T, rcond=None)[0].T.reshape(*t1.shape, len(stops))
    else:
        lam = np.zeros((*t1.shape, 0))
    return ConstrainedStatics(forces, lam)


def contact_moment_arms(
    params: GLRobotParams, theta1: ArrayLike, theta2: ArrayLike, theta3: ArrayLike, k: ArrayLike
) -> Array:
    """Moment arms of each phalanx's normal contact force about each joint, computed
    from the contact points' geometry (cross products), shape ``(..., 3 joints, 3
    phalanges)``: entry (i, j) is (c_j − O_i) × n_j for j ≥ i, else 0. Equal to Jᵀ
    (Eq. 19) — a geometric check of the Jacobian, independent of its closed form.
    """
    t1, t2, t3 = _angles(theta1, theta2, theta3)
    kk = np.broadcast_to(np.asarray(k, dtype=float), (*t1.shape, 3))
    o2, o3, _, _ = phalanx_points(params, t1, t2, t3)
    o1 = np.zeros_like(o2)
    joints = (o1, o2, o3)
    angles = (t1, t1 + t2, t1 + t2 + t3)
    out = np.zeros((*t1.shape, 3, 3))
    for j in range(3):
        direction = np.stack([np.cos(angles[j]), np.sin(angles[j])], axis=-1)
        normal = np.stack([-np.sin(angles[j]), np.cos(angles[j])], axis=-1)  # inner normal
        point = joints[j] + kk[..., j, None] * direction
        for i in range(j + 1):
            out[..., i, j] = cross2(point - joints[i], normal)
    return out
