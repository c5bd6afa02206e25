"""Quasi-static closing of a GL-Robot finger on a fixed object: which phalanx touches
first, where the grasp switches from parallel to enveloping, and the final pose — the
three contact-order cases at the end of section II-C.

1. The distal phalanx touches first: the grasp stays parallel (θ3 and the intermediate's
   orientation held by their stops; θ2 = α_parallel − θ1 as the proximal moves).
2. The intermediate touches first: θ1 and θ2 stop; the distal turns (θ3 from θa) until
   it touches too.
3. The proximal touches first: θ1 stops; θ2 and θ3 move as the springs and the
   transmission balance (X_i τa = K_i Δθ_i on each joint off its stop, Eq. 32 with no
   contact beyond the proximal) until the intermediate or the distal touches; after an
   intermediate contact the distal closes as in case 2.

The object is rigid and fixed, centred between the fingers (so one finger is solved and
the other is its mirror image). Shapes are planar sections in the hand plane (x across,
z along the approach; see :mod:`glbench.mechanism.workspace`).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from glbench.errors import KinematicsError, ParameterError
from glbench.mechanism.kinematics import crank_angle, parallel_joints
from glbench.mechanism.params import PHALANX_NAMES, GLRobotParams, GraspMode
from glbench.mechanism.scalar import crank_and_transmission
from glbench.mechanism.statics import (
    STOP_GRADIENTS,
    ConstrainedStatics,
    Stop,
    constrained_contact_forces,
)
from glbench.mechanism.validation import parallel_theta1_range
from glbench.mechanism.workspace import PadFaces, finger_to_hand, hand_to_finger, pad_faces

__all__ = [
    "CONTACT_TOLERANCE_M",
    "Circle",
    "ClosingResult",
    "Contact",
    "Polygon",
    "Shape",
    "case3_joints",
    "case3_joints_from_actuator",
    "close_on",
    "engaged_stops",
    "first_contact",
    "grasp_statics",
]

Array = NDArray[np.float64]

CONTACT_TOLERANCE_M = 1e-7
"""Distance [m] below which a face counts as touching (bisection resolves events to
well under this)."""


class Shape(Protocol):
    """A planar object section in the hand plane."""

    def face_distance(self, start: Array, end: Array) -> tuple[float, Array]:
        """Distance [m] from the segment start→end (finger frame) to the shape (≤ 0 when
        they overlap) and the touching point on the segment.
        """
        ...

    def in_finger_frame(self, params: GLRobotParams) -> Shape:
        """The same shape with coordinates in the right finger's frame."""
        ...


def _closest_on_segment(point: Array, start: Array, end: Array) -> Array:
    d = end - start
    t = min(max(float(np.dot(point - start, d) / np.dot(d, d)), 0.0), 1.0)  # min/max: a scalar np.clip is 5 µs
    return np.asarray(start + t * d)


@dataclass(frozen=True)
class Circle:
    """A disc (a cylinder's section) of ``radius_m`` centred at (x, z) [m]."""

    center_x_m: float
    center_z_m: float
    radius_m: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.radius_m) and self.radius_m > 0.0):
            raise ParameterError("radius_m", f"must be a finite number > 0, got {self.radius_m!r}")

    def in_finger_frame(self, params: GLRobotParams) -> Circle:
        """The disc in the right finger's frame."""
        u, v = hand_to_finger(params, [self.center_x_m, self.center_z_m])
        return Circle(float(u), float(v), self.radius_m)

    def face_distance(self, start: Array, end: Array) -> tuple[float, Array]:
        """Distance from the face segment to the disc and the face's closest point."""
        c = np.array([self.center_x_m, self.center_z_m])
        q = _closest_on_segment(c, start, end)
        return float(np.linalg.norm(c - q) - self.radius_m), q


def _segments_intersect(p1: Array, p2: Array, q1: Array, q2: Array) -> bool:
    def orient(a: Array, b: Array, c: Array) -> float:
        return float((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))

    o1, o2 = orient(p1, p2, q1), orient(p1, p2, q2)
    o3, o4 = orient(q1, q2, p1), orient(q1, q2, p2)
    return (o1 * o2 < 0.0) and (o3 * o4 < 0.0)


@dataclass(frozen=True)
class Polygon:
    """A convex polygon, vertices [m] counter-clockwise in the hand plane."""

    vertices: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        v = np.asarray(self.vertices, dtype=float)
        if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3 or not np.all(np.isfinite(v)):
            raise ParameterError("vertices", "need at least three finite (x, z) points")
        e = np.roll(v, -1, axis=0) - v
        turn = e[:, 0] * np.roll(e, -1, axis=0)[:, 1] - e[:, 1] * np.roll(e, -1, axis=0)[:, 0]
        if np.any(turn <= 0.0):
            raise ParameterError("vertices", "polygon must be convex and counter-clockwise")

    @classmethod
    def rectangle(cls, width_m: float, height_m: float, center_x_m: float = 0.0, bottom_z_m: float = 0.0) -> Polygon:
        """An axis-aligned rectangle ``width_m`` across and ``height_m`` along the approach."""
        if not (width_m > 0.0 and height_m > 0.0):
            raise ParameterError("width_m", "rectangle sides must be > 0")
        x0, x1 = center_x_m - 0.5 * width_m, center_x_m + 0.5 * width_m
        z0, z1 = bottom_z_m, bottom_z_m + height_m
        return cls(((x0, z0), (x1, z0), (x1, z1), (x0, z1)))

    def in_finger_frame(self, params: GLRobotParams) -> Polygon:
        """The polygon in the right finger's frame."""
        v = hand_to_finger(params, np.asarray(self.vertices))
        return Polygon(tuple((float(a), float(b)) for a, b in v))

    def _contains(self, p: Array) -> bool:
        v = np.asarray(self.vertices)
        e = np.roll(v, -1, axis=0) - v
        rel = p - v
        return bool(np.all(e[:, 0] * rel[:, 1] - e[:, 1] * rel[:, 0] > 0.0))

    def face_distance(self, start: Array, end: Array) -> tuple[float, Array]:
        """Distance from the face segment to the polygon (−1 when they overlap) and the
        touching point on the face (the middle of the interval for a flush contact).
        """
        v = np.asarray(self.vertices)
        edges = list(zip(v, np.roll(v, -1, axis=0), strict=False))
        if self._contains(start) or self._contains(end) or any(_segments_intersect(start, end, a, b) for a, b in edges):
            return -1.0, 0.5 * (start + end)
        best = math.inf
        candidates: list[tuple[float, Array]] = []
        for vert in v:  # polygon vertex against the face
            q = _closest_on_segment(vert, start, end)
            candidates.append((float(np.linalg.norm(vert - q)), q))
        for a, b in edges:  # face endpoints against polygon edges
            for p in (start, end):
                q = _closest_on_segment(p, a, b)
                candidates.append((float(np.linalg.norm(p - q)), p.copy()))
        best = min(c[0] for c in candidates)
        # a flush (parallel) contact touches along an interval: take its middle
        near = [q for d, q in candidates if d <= best + 1e-9]
        return best, np.mean(near, axis=0)


@dataclass(frozen=True)
class Contact:
    """One phalanx touching the object.

    Attributes:
        phalanx: 1 proximal, 2 intermediate, 3 distal.
        arm_m: k_i, the distance from joint O_i along the phalanx to the contact.
        point_xz_m: the contact point on the pad, hand plane [m].
    """

    phalanx: int
    arm_m: float
    point_xz_m: tuple[float, float]

    @property
    def phalanx_name(self) -> str:
        """The phalanx's name: proximal, intermediate or distal."""
        return PHALANX_NAMES[self.phalanx - 1]


@dataclass(frozen=True)
class ClosingResult:
    """Outcome of :func:`close_on` for one finger.

    Attributes:
        case: contact-order case (1 distal first, 2 intermediate first, 3 proximal
            first), 0 if nothing was touched before the joints reached their stops.
        mode: "parallel", "enveloping" or "none".
        switch_theta1_rad: θ1 at the first contact — for cases 2 and 3 the critical
            angle where the grasp switches from parallel to enveloping.
        theta_rad: final (θ1, θ2, θ3).
        theta_a_rad: final crank angle.
        contacts: the phalanges touching at the end.
    """

    case: int
    mode: GraspMode
    switch_theta1_rad: float | None
    theta_rad: tuple[float, float, float]
    theta_a_rad: float
    contacts: tuple[Contact, ...]

    @property
    def phalanges_in_contact(self) -> tuple[bool, bool, bool]:
        """Whether (proximal, intermediate, distal) touch the object."""
        s = {c.phalanx for c in self.contacts}
        return (1 in s, 2 in s, 3 in s)


Path = Callable[[float], tuple[float, float, float]]


@functools.lru_cache(maxsize=4096)
def _faces(params: GLRobotParams, q: tuple[float, float, float]) -> PadFaces:
    # the pad faces of a pose, kept: a march along a finger's path meets the same poses
    # for every object (the graded cylinders' radius search evaluates each 20 times)
    faces = pad_faces(params, *q)
    for array in (faces.start, faces.end, faces.joint, faces.direction, faces.normal, faces.length):
        array.flags.writeable = False
    return faces


@functools.lru_cache(maxsize=4096)
def _parallel_pose(params: GLRobotParams, theta1: float) -> tuple[float, float, float]:
    t2, t3 = parallel_joints(params, theta1)
    return theta1, float(t2), float(t3)


def _distances(
    params: GLRobotParams, shape: Shape, q: tuple[float, float, float], phalanges: tuple[int, ...]
) -> tuple[dict[int, tuple[float, Array]], PadFaces]:
    faces = _faces(params, q)
    out: dict[int, tuple[float, Array]] = {}
    for i in phalanges:
        out[i] = shape.face_distance(faces.start[i - 1], faces.end[i - 1])
    return out, faces


def _first_contact(
    params: GLRobotParams,
    shape: Shape,
    path: Path,
    s0: float,
    s1: float,
    phalanges: tuple[int, ...],
    n_steps: int,
) -> tuple[float, tuple[int, ...]] | None:
    """The first path parameter in [s0, s1] where one of ``phalanges`` touches, and
    which ones touch there (within 20 µm of the first).
    """
    grid = np.linspace(s0, s1, n_steps + 1)
    prev = s0
    for s in grid[1:]:
        d, _ = _distances(params, shape, path(float(s)), phalanges)
        if min(v[0] for v in d.values()) <= 0.0:
            lo, hi = prev, float(s)
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                dm, _ = _distances(params, shape, path(mid), phalanges)
                if min(v[0] for v in dm.values()) <= 0.0:
                    hi = mid
                else:
                    lo = mid
            d_lo, _ = _distances(params, shape, path(lo), phalanges)
            first = min(v[0] for v in d_lo.values())
            touching = tuple(i for i in phalanges if d_lo[i][0] <= first + 2e-5)
            return lo, touching
        prev = float(s)
    return None


def _bounded_root(g: Callable[[float], float], lo: float, hi: float, tol: float = 1e-14) -> float:
    """The root of a decreasing ``g`` on [lo, hi], or the bound where ``g`` keeps its sign
    (a joint pressed onto its stop). Illinois false position.
    """
    g_lo, g_hi = g(lo), g(hi)
    if g_lo <= 0.0:
        return lo
    if g_hi >= 0.0:
        return hi
    a, b, ga, gb, side = lo, hi, g_lo, g_hi, 0
    for _ in range(100):
        c = (a * gb - b * ga) / (gb - ga)
        gc = g(c)
        if abs(gc) < 1e-15 or b - a < tol:
            return c
        if gc > 0.0:
            a, ga = c, gc
            if side == 1:
                gb *= 0.5
            side = 1
        else:
            b, gb = c, gc
            if side == -1:
                ga *= 0.5
            side = -1
    return 0.5 * (a + b)


def case3_joints(params: GLRobotParams, theta1: float, tau_a: float) -> tuple[float, float, float]:
    """(θ1, θ2, θ3) on the case-3 path: θ1 held by a proximal contact, joints 2 and 3 in
    spring equilibrium under crank torque τa (Eq. 32 with no contact beyond the
    proximal: X_i τa = K (θ_i − θ_i,free) on each joint off its stop).

    Each joint's equation is solved in turn within its stops (the rocker plate and θ2max
    for joint 2, θ3min and θ3max for joint 3) until neither moves.
    """
    k = params.spring_stiffness_nm_per_rad
    t2_stop = params.alpha_parallel_rad - theta1
    t2, t3 = t2_stop, params.theta3_min_rad
    for _ in range(50):

        def g3(x: float, _t2: float = t2) -> float:
            return crank_and_transmission(params, theta1, _t2, x)[3] * tau_a - k * (x - params.theta3_free_rad)

        n3 = _bounded_root(g3, params.theta3_min_rad, params.theta3_max_rad)

        def g2(x: float, _t3: float = n3) -> float:
            return crank_and_transmission(params, theta1, x, _t3)[2] * tau_a - k * (x - params.theta2_free_rad)

        n2 = _bounded_root(g2, t2_stop, params.theta2_max_rad)
        done = abs(n2 - t2) < 1e-13 and abs(n3 - t3) < 1e-13
        t2, t3 = n2, n3
        if done:
            break
    return theta1, t2, t3


def case3_joints_from_actuator(
    params: GLRobotParams, theta1: float, theta_a: float, tau_a_max_nm: float = 200.0
) -> tuple[float, float, float]:
    """The inverse map of case 3: (θ1, θ2, θ3) for a crank angle θa with θ1 held
    (bisection on τa, along which θa grows monotonically).

    Raises:
        KinematicsError: if θa lies outside the case-3 path from θ1.
    """

    def ta(tau: float) -> float:
        return float(crank_angle(params, *case3_joints(params, theta1, tau)))

    lo, hi = 0.0, tau_a_max_nm
    if not ta(lo) - 1e-12 <= theta_a <= ta(hi) + 1e-12:
        raise KinematicsError(f"θa = {theta_a:.6g} rad is outside the case-3 path from θ1 = {theta1:.6g} rad")
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if ta(mid) < theta_a:
            lo = mid
        else:
            hi = mid
    return case3_joints(params, theta1, 0.5 * (lo + hi))


def _contacts(
    params: GLRobotParams, shape: Shape, q: tuple[float, float, float], phalanges: tuple[int, ...]
) -> tuple[Contact, ...]:
    d, faces = _distances(params, shape, q, phalanges)
    out = []
    for i in phalanges:
        point = d[i][1]
        arm = float(np.dot(point - faces.start[i - 1], faces.direction[i - 1]))
        xz = finger_to_hand(params, point)
        out.append(Contact(i, arm, (float(xz[0]), float(xz[1]))))
    return tuple(out)


def _parallel_phase(
    params: GLRobotParams, shape: Shape, theta1_start_rad: float | None, steps: int
) -> tuple[Shape, Path, float, tuple[float, tuple[int, ...]] | None]:
    """The shape in the finger frame, the parallel path, its end θ1 and the first contact
    on it (or None) for a finger closing from ``theta1_start_rad`` (default: fully open).
    """
    sh = shape.in_finger_frame(params)
    lo, hi = parallel_theta1_range(params)
    start = lo if theta1_start_rad is None else float(theta1_start_rad)
    if not lo <= start <= hi:
        raise ParameterError("theta1_start_rad", f"must lie in the parallel range [{lo:.6g}, {hi:.6g}] rad")

    def parallel(s: float) -> tuple[float, float, float]:
        return _parallel_pose(params, s)

    d0, _ = _distances(params, sh, parallel(start), (1, 2, 3))
    if min(v[0] for v in d0.values()) <= 0.0:
        raise KinematicsError("the object overlaps the finger at the start pose: place it inside the open hand")
    return sh, parallel, hi, _first_contact(params, sh, parallel, start, hi, (1, 2, 3), steps)


def first_contact(
    params: GLRobotParams, shape: Shape, *, theta1_start_rad: float | None = None, steps: int = 720
) -> tuple[int, float] | None:
    """Where a finger closing in parallel mode from ``theta1_start_rad`` (default: fully
    open) first touches ``shape``: (the contact-order case, θ1 [rad]) — for cases 2 and 3
    θ1 is the critical angle of the mode switch — or None if nothing is touched. This is
    the first phase of :func:`close_on`, without following the grasp after the contact.

    Raises:
        KinematicsError: if the object overlaps the hand at the start pose.
    """
    _, _, _, hit = _parallel_phase(params, shape, theta1_start_rad, steps)
    if hit is None:
        return None
    s, touching = hit
    return (1 if 3 in touching else 2 if 2 in touching else 3), s


def close_on(
    params: GLRobotParams,
    shape: Shape,
    *,
    theta1_start_rad: float | None = None,
    tau_a_max_nm: float = 41.76,
    steps: int = 720,
) -> ClosingResult:
    """Close one finger from ``theta1_start_rad`` (default: fully open) on ``shape``.

    Args:
        shape: the object's section in the hand plane, centred on the centreline.
        tau_a_max_nm: the crank torque up to which case 3 is followed [N·m] (default:
            the paper's maximum output torque).
        steps: path samples between events before bisection.

    Raises:
        KinematicsError: if the object overlaps the hand at the start pose.
    """
    sh, parallel, hi, hit = _parallel_phase(params, shape, theta1_start_rad, steps)
    if hit is None:
        q = parallel(hi)
        return ClosingResult(0, "none", None, q, float(crank_angle(params, *q)), ())
    s, touching = hit
    q = parallel(s)
    if 3 in touching:
        return ClosingResult(1, "parallel", s, q, float(crank_angle(params, *q)), _contacts(params, sh, q, touching))
    case = 2 if 2 in touching else 3
    theta1 = s
    touched = set(touching)
    if case == 3:

        def along_case3(tau: float) -> tuple[float, float, float]:
            return case3_joints(params, theta1, tau)

        hit3 = _first_contact(params, sh, along_case3, 0.0, tau_a_max_nm, (2, 3), steps)
        if hit3 is None:
            q = along_case3(tau_a_max_nm)
            return ClosingResult(3, "enveloping", s, q, float(crank_angle(params, *q)), _contacts(params, sh, q, (1,)))
        tau, more = hit3
        q = along_case3(tau)
        touched.update(more)
        if 3 in more:
            return ClosingResult(
                3, "enveloping", s, q, float(crank_angle(params, *q)), _contacts(params, sh, q, tuple(sorted(touched)))
            )
    # the intermediate is blocked: θ1, θ2 held, the distal turns until it touches
    t1, t2, t3_start = q

    def distal_turns(t3: float) -> tuple[float, float, float]:
        return t1, t2, t3

    hit_d = _first_contact(params, sh, distal_turns, t3_start, params.theta3_max_rad, (3,), steps)
    if hit_d is None:
        q = distal_turns(params.theta3_max_rad)
    else:
        q = distal_turns(hit_d[0])
        touched.add(3)
    return ClosingResult(
        case, "enveloping", s, q, float(crank_angle(params, *q)), _contacts(params, sh, q, tuple(sorted(touched)))
    )


def engaged_stops(params: GLRobotParams, theta: tuple[float, float, float], tol_rad: float = 1e-9) -> tuple[str, ...]:
    """The stops of :data:`glbench.mechanism.statics.STOP_GRADIENTS` that ``theta`` rests
    on: the rocker plate or one of θ2's stops, and one of θ3's.
    """
    t1, t2, t3 = theta
    out = []
    if abs(t1 + t2 - params.alpha_parallel_rad) <= tol_rad:
        out.append(Stop.PARALLELOGRAM)
    elif abs(t2 - params.theta2_min_rad) <= tol_rad:
        out.append(Stop.THETA2_MIN)
    elif abs(t2 - params.theta2_max_rad) <= tol_rad:
        out.append(Stop.THETA2_MAX)
    if abs(t3 - params.theta3_min_rad) <= tol_rad:
        out.append(Stop.THETA3_MIN)
    elif abs(t3 - params.theta3_max_rad) <= tol_rad:
        out.append(Stop.THETA3_MAX)
    return tuple(out)


def grasp_statics(params: GLRobotParams, result: ClosingResult, tau_a_nm: float) -> ConstrainedStatics:
    """Contact forces and stop reactions of a closed grasp at crank torque τa: the power
    balance over the motions its engaged stops allow
    (:func:`glbench.mechanism.statics.constrained_contact_forces`). A contact pushes its
    phalanx's joint open, so an upper stop under a touching phalanx carries nothing. A
    joint off its stops whose phalanx does not touch (case 3: its spring balances the
    actuator) is held, so that its phalanx's row and column drop out as in the paper's
    deletion (Eq. 34).

    Raises:
        SingularConfigurationError: if the grasp is not statically determinate (as many
            contacts as free motions).
    """
    k = np.zeros(3)
    for c in result.contacts:
        k[c.phalanx - 1] = c.arm_m
    mask = result.phalanges_in_contact
    stops = list(engaged_stops(params, result.theta_rad))
    # a contact on a phalanx pushes its joint open, off an upper stop it reached
    for phalanx, upper in ((2, Stop.THETA2_MAX), (3, Stop.THETA3_MAX)):
        if mask[phalanx - 1] and upper in stops:
            stops.remove(upper)
    free = 3 - len(stops)
    for joint, held in ((3, Stop.THETA3_HELD), (2, Stop.THETA2_HELD)):
        on_stop = any(STOP_GRADIENTS[s][joint - 1] for s in stops)
        if free > sum(mask) and not mask[joint - 1] and not on_stop:
            stops.append(held)
            free -= 1
    return constrained_contact_forces(params, tau_a_nm, *result.theta_rad, k, mask, tuple(stops))
