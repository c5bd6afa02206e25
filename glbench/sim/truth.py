"""Ground truth from the simulator — for scoring only, never for the estimator.

Per finger and phalanx (a baseline gripper's finger has one: its ``pad``): the normal
and friction force the object feels, and the contact point; the passive joint angles;
the grasp mode (which phalanges touch); the object's pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as pb

from glbench.description.gl_robot import FINGERS
from glbench.mechanism.params import PHALANX_NAMES, GraspMode
from glbench.sim.gl_robot import GLRobotBody, Pose

__all__ = ["NO_CONTACT", "PhalanxContact", "TruthSample", "contact_on", "object_pose", "sample_truth"]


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

    def total_normal_n(self, finger: str | None = None) -> float:
        """Sum of the normal forces of one finger, or of both [N]."""
        fingers = FINGERS if finger is None else (finger,)
        return float(sum(c.normal_n for f in fingers for c in self.contacts[f].values()))


NO_CONTACT = PhalanxContact(0.0, 0.0, (0.0, 0.0, 0.0), (float("nan"),) * 3)
"""A phalanx that touches nothing."""


def contact_on(client: int, body: int, link: int, obj: int) -> PhalanxContact:
    """Link ``link`` of ``body`` against body ``obj``, summed over its contact points
    (plain floats: this runs for every phalanx at every tick a protocol observes, and
    numpy on three-vectors cost 40 µs a call; the sums are the same operations in the
    same order).
    """
    points = pb.getContactPoints(bodyA=body, bodyB=obj, linkIndexA=link, physicsClientId=client)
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
    friction = float(np.linalg.norm(np.array([rx, ry, rz])))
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
    theta = {f: robot.phalanx_angles(f) for f in FINGERS}
    contacts = {
        f: {
            p: (contact_on(c, robot.body, robot.link[f"{f}_{p}"], obj) if obj is not None else NO_CONTACT)
            for p in PHALANX_NAMES
        }
        for f in FINGERS
    }
    return TruthSample(robot.world.t, theta, contacts, object_pose(c, obj), robot.nut_position_m())
