"""Ground truth from the simulator — for scoring only, never for the estimator.

Per finger and phalanx (a baseline gripper's finger has one: its ``pad``): the normal
and friction force the object feels, and the contact point; the passive joint angles;
the grasp mode (which phalanges touch); the object's pose.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import pybullet as pb

from glbench.description.gl_robot import FINGERS
from glbench.mechanism.params import PHALANX_NAMES, GraspMode
from glbench.sim.gl_robot import GLRobotBody, Pose
from glbench.sim.world import World

__all__ = [
    "NO_CONTACT",
    "PhalanxContact",
    "TruthSample",
    "contact_on",
    "contacts_on",
    "finger_normals_n",
    "object_pose",
    "sample_truth",
]


@dataclass(frozen=True)
class PhalanxContact:
    """Contact between one phalanx and the object, summed over contact points.

    Attributes:
        normal_n: total normal force [N] (≥ 0).
        friction_n: magnitude of the total friction force [N].
        force_on_object_n: the vector sum of normal and friction forces on the object,
            world frame [N].
        point_m: the normal-force-weighted contact point, world frame [m] (NaN if none).
    """

    normal_n: float
    friction_n: float
    force_on_object_n: tuple[float, float, float]
    point_m: tuple[float, float, float]

    @property
    def touching(self) -> bool:
        """True when the phalanx presses on the object."""
        return self.normal_n > 0.0


@dataclass(frozen=True)
class TruthSample:
    """Ground truth at one instant.

    Attributes:
        t: simulated time [s].
        theta_rad: finger → (θ1, θ2, θ3) (GL-Robot; empty for a baseline gripper).
        contacts: finger → phalanx (GL-Robot's ``proximal``, ``intermediate``,
            ``distal``; a baseline's ``pad``) → :class:`PhalanxContact`.
        object_pose: object pose (position, quaternion xyzw), or None.
        nut_position_m: the nut's joint value [m] (GL-Robot; 0 for a baseline).
    """

    t: float
    theta_rad: dict[str, tuple[float, float, float]]
    contacts: dict[str, dict[str, PhalanxContact]]
    object_pose: Pose | None
    nut_position_m: float

    def mode(self, finger: str) -> GraspMode:
        """The grasp mode of ``finger``: none, parallel (the distal phalanx or a pad only)
        or enveloping (a proximal or intermediate contact).
        """
        touch = {p: c.touching for p, c in self.contacts[finger].items()}
        if not any(touch.values()):
            return "none"
        return "enveloping" if any(touch.get(p, False) for p in PHALANX_NAMES[:2]) else "parallel"

    def switch_contact_n(self) -> float:
        """The largest normal force [N] a proximal or intermediate phalanx of either
        finger puts on the object: the contact that switches a grasp to enveloping
        (0 for a baseline, which has no such phalanges).
        """
        return max(
            (c.normal_n for f in self.contacts.values() for p, c in f.items() if p in PHALANX_NAMES[:2]), default=0.0
        )

    def total_normal_n(self, finger: str | None = None) -> float:
        """Sum of the normal forces of one finger, or of both [N]."""
        fingers = FINGERS if finger is None else (finger,)
        return float(sum(c.normal_n for f in fingers for c in self.contacts[f].values()))


NO_CONTACT = PhalanxContact(0.0, 0.0, (0.0, 0.0, 0.0), (float("nan"),) * 3)
"""A phalanx that touches nothing."""


def contact_on(client: int, body: int, link: int, obj: int) -> PhalanxContact:
    """Link ``link`` of ``body`` against body ``obj``, summed over its contact points."""
    return _summed(pb.getContactPoints(bodyA=body, bodyB=obj, linkIndexA=link, physicsClientId=client))


def contacts_on(client: int, body: int, links: Sequence[int], obj: int) -> list[PhalanxContact]:
    """Each of ``body``'s ``links`` against body ``obj``, from one contact query (the
    points of each link in the engine's order, as :func:`contact_on` sums them).
    """
    by_link: dict[int, list[tuple[Any, ...]]] = {link: [] for link in links}
    for cp in pb.getContactPoints(bodyA=body, bodyB=obj, physicsClientId=client):
        points = by_link.get(cp[3])
        if points is not None:
            points.append(cp)
    return [_summed(by_link[link]) for link in links]


def finger_normals_n(world: World, body: int, finger_links: Sequence[Sequence[int]], obj: int) -> list[float]:
    """Each finger's total normal force [N] on body ``obj`` (ground truth), a finger
    being ``body``'s links in ``finger_links``: the same sums as
    :meth:`TruthSample.total_normal_n` of a full sample (for a protocol that watches
    the grip force at every tick and needs nothing else), from the contact points the
    world's last step queried (:meth:`World.contact_points`) rather than a query of its
    own. Those are the filtered query's points in the same order, each pair as the
    engine stores it: ``body`` may be either side.
    """
    by_link = {link: 0.0 for links in finger_links for link in links}
    for cp in world.contact_points():
        if cp[1] == body and cp[2] == obj:
            link = cp[3]
        elif cp[1] == obj and cp[2] == body:
            link = cp[4]
        else:
            continue
        if link in by_link:
            by_link[link] += float(cp[9])
    return [float(sum(by_link[link] for link in links)) for links in finger_links]


def _summed(points: Sequence[tuple[Any, ...]]) -> PhalanxContact:
    # plain floats: this runs for every phalanx at every tick a protocol observes, and
    # numpy on three-vectors cost 40 µs a call; math.sqrt of the squares is bit for bit
    # numpy's norm of a three-vector (tests/test_truth.py)
    if not points:
        return NO_CONTACT
    normal = 0.0
    fx = fy = fz = 0.0  # on the object: normal and friction
    rx = ry = rz = 0.0  # friction alone
    wx = wy = wz = 0.0  # normal-weighted contact points
    for cp in points:
        fn = float(cp[9])
        nx, ny, nz = cp[7]  # from the object (B) towards the robot (A)
        f1, (ax, ay, az) = float(cp[10]), cp[11]
        f2, (bx, by, bz) = float(cp[12]), cp[13]
        px, py, pz = cp[6]
        normal += fn
        fx += -fn * nx + f1 * ax + f2 * bx
        fy += -fn * ny + f1 * ay + f2 * by
        fz += -fn * nz + f1 * az + f2 * bz
        rx += f1 * ax + f2 * bx
        ry += f1 * ay + f2 * by
        rz += f1 * az + f2 * bz
        wx += fn * px
        wy += fn * py
        wz += fn * pz
    point = (wx / normal, wy / normal, wz / normal) if normal > 0.0 else (float("nan"),) * 3
    friction = math.sqrt(rx * rx + ry * ry + rz * rz)
    return PhalanxContact(normal, friction, (fx, fy, fz), point)


def object_pose(client: int, obj: int | None) -> Pose | None:
    """Body ``obj``'s base pose (position, quaternion xyzw), or None without a body."""
    if obj is None:
        return None
    pos, orn = pb.getBasePositionAndOrientation(obj, physicsClientId=client)
    return (pos[0], pos[1], pos[2]), (orn[0], orn[1], orn[2], orn[3])


def sample_truth(robot: GLRobotBody, obj: int | None) -> TruthSample:
    """Read the ground truth of ``robot`` grasping body ``obj`` (or nothing)."""
    c = robot.world.client
    if obj is None:
        contacts = {f: dict.fromkeys(PHALANX_NAMES, NO_CONTACT) for f in FINGERS}
    else:
        links = [link for finger in robot.phalanx_links for link in finger]
        summed = iter(contacts_on(c, robot.body, links, obj))
        contacts = {f: {p: next(summed) for p in PHALANX_NAMES} for f in FINGERS}
    return TruthSample(robot.world.t, robot.finger_angles(), contacts, object_pose(c, obj), robot.nut_position_m())
