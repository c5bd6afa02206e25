"""Validation fixtures: rigid bodies that give GL-Robot known contact points.

:class:`SlidingPosts` is one rigid body carrying thin cylindrical posts (axes along the
joint axes) at chosen points of the hand plane, on a frictionless slide across the hand
(the closing direction). Being free to slide, it takes equal and opposite forces from
the two fingers, as a force sensor held between them does; the posts' normal forces on
each phalanx are the ground truth that the model's contact forces are checked against.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pybullet as pb

from glbench.description.gl_robot import BODY
from glbench.errors import ParameterError
from glbench.mechanism.params import GLRobotParams
from glbench.mechanism.workspace import pad_faces
from glbench.sim.gl_robot import Pose
from glbench.sim.world import World

__all__ = [
    "POST_RADIUS_M",
    "CentredSlide",
    "Holder",
    "SensorBlock",
    "SlidingPosts",
    "pad_point_hand",
    "post_points",
    "slide_along",
    "slide_body",
]

POST_RADIUS_M = 0.004
"""Radius of a post's ball tip, the only part that touches: a point contact where the
paper's force sensor presses (k3 = L3/2, Fig. 10-A), small enough for a point, large
enough not to tunnel. Ball tips rather than rods across the pad: a rod lying on a pad is
a line contact whose manifold points Bullet drops and adds back as the pad slides along
it; each exchange jolted the grip, and under the drive's full current the self-locking
screw ratcheted on the jolts (a 10 A pinch at ``linkage`` read 1.7 times the model's
force with rods and within 2 % of it with balls; the CHANGELOG gives the figures)."""


def pad_point_hand(
    params: GLRobotParams, theta: tuple[float, float, float], phalanx: int, arm_m: float, offset_m: float = 0.0
) -> np.ndarray:
    """The right finger's pad point at contact arm ``arm_m`` of phalanx ``phalanx`` (1–3),
    ``offset_m`` out along the pad's normal, in the hand (``gl_flange``) frame [m].
    """
    faces = pad_faces(params, *theta)
    i = phalanx - 1
    p = faces.start[i] + arm_m * faces.direction[i] + offset_m * faces.normal[i]
    return np.array([params.palm_half_width_m + p[0], 0.0, BODY.palm_height_m + p[1]])


def post_points(
    params: GLRobotParams, theta: tuple[float, float, float], arms_m: Sequence[float], phalanges: Sequence[int]
) -> list[np.ndarray]:
    """Centres of posts (hand frame [m], both fingers) that touch phalanges ``phalanges``
    (1–3) at contact arms ``arms_m`` when the fingers are at ``theta``.
    """
    mirror = np.array([-1.0, 1.0, 1.0])
    right = [pad_point_hand(params, theta, i, k, POST_RADIUS_M) for i, k in zip(phalanges, arms_m, strict=True)]
    return right + [mirror * p for p in right]


def slide_body(
    world: World,
    collision: int,
    base_position_m: Sequence[float],
    axis_world: Sequence[float],
    mass_kg: float,
) -> int:
    """A fixed base carrying one link (``collision``, ``mass_kg``) on a prismatic joint
    along ``axis_world``, its default velocity motor off (a free slide); returns the body.
    """
    c = world.client
    body = pb.createMultiBody(
        0.0,
        -1,
        -1,
        basePosition=list(base_position_m),
        linkMasses=[mass_kg],
        linkCollisionShapeIndices=[collision],
        linkVisualShapeIndices=[-1],
        linkPositions=[[0, 0, 0]],
        linkOrientations=[[0, 0, 0, 1]],
        linkInertialFramePositions=[[0, 0, 0]],
        linkInertialFrameOrientations=[[0, 0, 0, 1]],
        linkParentIndices=[0],
        linkJointTypes=[pb.JOINT_PRISMATIC],
        linkJointAxis=[list(axis_world)],
        physicsClientId=c,
    )
    pb.setJointMotorControl2(body, 0, pb.VELOCITY_CONTROL, force=0.0, physicsClientId=c)
    return int(body)


class CentredSlide:
    """A body on a free slide, kept centred by a weak spring and an overdamped damper:
    free to slide, it takes equal and opposite forces from the two fingers, as a force
    sensor held between them does.
    """

    CENTRING_STIFFNESS_N_PER_M = 200.0
    """A weak spring that keeps the slide centred (0.2 N per mm, against 50–300 N of grip)."""
    CENTRING_DAMPING_N_S_PER_M = 60.0
    """Slide damping: ζ = 60 / (2·√(200·2)) = 1.5 for the 2 kg slide, overdamped, so the
    first finger to arrive does not launch it."""

    world: World
    body: int

    def before_step(self) -> None:
        """Apply the centring spring and damper of the slide."""
        c = self.world.client
        x, v = pb.getJointState(self.body, 0, physicsClientId=c)[:2]
        force = -self.CENTRING_STIFFNESS_N_PER_M * x - self.CENTRING_DAMPING_N_S_PER_M * v
        pb.setJointMotorControl2(self.body, 0, pb.TORQUE_CONTROL, force=force, physicsClientId=c)

    def _faces(self, friction: float) -> None:
        # frictionless by default: Eq. 34 assumes normal contact forces (paper, section
        # II-C); a real sensor's face has friction (the pads' own coefficient is 1, and
        # PyBullet multiplies the two bodies' coefficients, so ``friction`` is the pair's)
        if not (math.isfinite(friction) and friction >= 0.0):
            raise ParameterError("sensor_friction", f"must be a finite number >= 0, got {friction!r}")
        pb.changeDynamics(
            self.body, 0, lateralFriction=friction, spinningFriction=0.0, rollingFriction=0.0,
            physicsClientId=self.world.client,
        )  # fmt: skip


class SlidingPosts(CentredSlide):
    """Ball-tipped posts (:data:`POST_RADIUS_M`) on one rigid body that slides freely
    along the hand's x axis.

    Args:
        world: the world.
        T_flange_to_world: the gripper's mounting pose.
        points_hand_m: post centres in the hand (``gl_flange``) frame.
        mass_kg: the sliding body's mass.
        friction: the tips' Coulomb friction against the pads (0: frictionless).
    """

    def __init__(
        self,
        world: World,
        T_flange_to_world: Pose,
        points_hand_m: Sequence[np.ndarray],
        mass_kg: float = 2.0,
        friction: float = 0.0,
    ) -> None:
        c = world.client
        self.world = world
        pos, orn = T_flange_to_world
        rot = np.array(pb.getMatrixFromQuaternion(orn)).reshape(3, 3)
        centre_hand = np.mean(np.asarray(points_hand_m), axis=0)
        centre = np.array(pos) + rot @ centre_hand
        # the ball tips where the pads are met; the slide along the hand's x axis
        n = len(points_hand_m)
        shape = pb.createCollisionShapeArray(
            [pb.GEOM_SPHERE] * n,
            radii=[POST_RADIUS_M] * n,
            collisionFramePositions=[list(rot @ (p - centre_hand)) for p in points_hand_m],
            physicsClientId=c,
        )
        self.body = slide_body(world, shape, centre, rot @ np.array([1.0, 0.0, 0.0]), mass_kg)
        self._faces(friction)


class SensorBlock(CentredSlide):
    """A force sensor's block between two parallel pads: a box ``width_m`` thick along
    the closing axis, on a free slide along it (the sensor measures the normal force),
    its faces frictionless unless ``friction`` says.

    Args:
        world: the world.
        T_hand_to_world: the gripper's pose.
        centre_hand_m: the block's centre (hand frame [m]).
        closing_axis_hand: the closing axis (hand frame, unit).
        width_m: the block's thickness between the pads [m].
        mass_kg: the sliding body's mass.
        friction: the faces' Coulomb friction against the pads (0: frictionless).
    """

    DEPTH_M = 0.03
    """The block's size across the closing axis (both ways): wider than the pads (22 mm)."""

    def __init__(
        self,
        world: World,
        T_hand_to_world: Pose,
        centre_hand_m: np.ndarray,
        closing_axis_hand: Sequence[float],
        width_m: float,
        mass_kg: float = 2.0,
        friction: float = 0.0,
    ) -> None:
        c = world.client
        self.world = world
        pos, orn = T_hand_to_world
        rot = np.array(pb.getMatrixFromQuaternion(orn)).reshape(3, 3)
        axis = np.asarray(closing_axis_hand, dtype=float)
        half = np.full(3, 0.5 * self.DEPTH_M)
        half[int(np.argmax(np.abs(axis)))] = 0.5 * width_m
        shape = pb.createCollisionShape(
            pb.GEOM_BOX, halfExtents=list(half), collisionFrameOrientation=list(orn), physicsClientId=c
        )
        self.body = slide_body(world, shape, np.array(pos) + rot @ centre_hand_m, rot @ axis, mass_kg)
        self._faces(friction)


class Holder:
    """The fixture holding an object where it was put while the fingers close (the
    paper's objects sit on the dynamometer's rod or a fixture): a fixed constraint to the
    world, released when the pull starts. An under-actuated finger's proximal contact
    pushes a free object out of the hand before the finger can wrap it; held, the
    proximal phalanx stops and the grasp switches to enveloping, as on the bench.
    """

    def __init__(self, world: World, body: int) -> None:
        self.world, self.body = world, body
        c = world.client
        pos, orn = pb.getBasePositionAndOrientation(body, physicsClientId=c)
        self.constraint = pb.createConstraint(
            body, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0], list(pos),
            childFrameOrientation=list(orn), physicsClientId=c,
        )  # fmt: skip

    def release(self) -> None:
        """Let the object go."""
        pb.removeConstraint(self.constraint, physicsClientId=self.world.client)


def slide_along(world: World, body: int, axis_world: np.ndarray) -> None:
    """Keep ``body``'s base on a line along ``axis_world`` through where it is, unturned
    (the constraint's axis is stated in the base's frame, its world frame in the base's
    present orientation).
    """
    c = world.client
    pos, orn = pb.getBasePositionAndOrientation(body, physicsClientId=c)
    rot = np.array(pb.getMatrixFromQuaternion(orn)).reshape(3, 3)
    pb.createConstraint(
        body, -1, -1, -1, pb.JOINT_PRISMATIC, list(rot.T @ axis_world), [0, 0, 0], list(pos),
        childFrameOrientation=list(orn), physicsClientId=c,
    )  # fmt: skip
