"""An arm carrying a gripper in PyBullet: it loads the composed URDF (the same file
Pinocchio plans with), holds or follows joint set-points with PyBullet's position
servos, and hands GL-Robot's part of the body to its simulator class — or, for an arm
loaded alone (:attr:`ArmKinematics.tool <glbench.robots.kinematics.ArmKinematics.tool>`),
fixes another hand, a body of its own, to the flange (:meth:`ArmSim.mount`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TypeVar

import numpy as np
import pybullet as pb
from numpy.typing import NDArray

from glbench.errors import ParameterError
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.robots.kinematics import ArmKinematics
from glbench.sim.gl_robot import GLRobotBody, Pose
from glbench.sim.world import World, name_maps

__all__ = ["MOUNT_MAX_FORCE_N", "ArmSim", "load_arm_with_hand"]

H = TypeVar("H")

ARM_SERVO_GAIN = 0.3
"""PyBullet position-servo gain of the arm joints: the arm tracks its planned waypoints
within a few steps without exciting the gripper's linkage."""
MOUNT_MAX_FORCE_N = 1.0e5
"""The fixed constraint that bolts a separate hand to the flange may push this hard:
far above any load here (a 1 kg hand with a 1 kg object shaken at 20 m/s² is 40 N), so
the mount never yields (PyBullet's default, 500 N, would let a stall's reaction bend it)."""


def load_arm_with_hand(kinematics: ArmKinematics, client: int) -> tuple[int, dict[str, int], dict[str, int]]:
    """Load the composed URDF of ``kinematics`` at its base, GL-Robot's joints at the
    values the Pinocchio model locks them at; returns (body, joints, links).
    """
    body = pb.loadURDF(
        str(kinematics.urdf),
        basePosition=list(kinematics.spec.base_position_m),
        useFixedBase=True,
        flags=pb.URDF_USE_INERTIA_FROM_FILE,
        physicsClientId=client,
    )
    joints, links = name_maps(body, client)
    for name, value in kinematics.hand_joint_values.items():
        pb.resetJointState(body, joints[name], value, physicsClientId=client)
    return body, joints, links


class ArmSim:
    """The arm and GL-Robot as one PyBullet body, or the arm alone, ready to
    :meth:`mount` another hand.

    Args:
        world: the world.
        kinematics: the arm's Pinocchio model (its composed URDF is loaded).
        q0: initial arm configuration [rad].
        params: GL-Robot's parameters.
        hand_theta: GL-Robot's initial (θ1, θ2, θ3).
    """

    def __init__(
        self,
        world: World,
        kinematics: ArmKinematics,
        q0: NDArray[np.float64],
        params: GLRobotParams = DEFAULT_PARAMS,
        hand_theta: tuple[float, float, float] | None = None,
    ) -> None:
        c = world.client
        self.world = world
        self.kinematics = kinematics
        self.body, self.joint, self.link = load_arm_with_hand(kinematics, c)
        self.arm_joints = [self.joint[n] for n in kinematics.spec.joints]
        if world.table_id is not None:
            # the arm stands on the table: its base (and the link on it) rest on the top
            for link in (-1, *range(self.arm_joints[0] + 1)):
                pb.setCollisionFilterPair(world.table_id, self.body, -1, link, 0, physicsClientId=c)
        self.max_force = [pb.getJointInfo(self.body, j, physicsClientId=c)[10] for j in self.arm_joints]
        self._target = self._check(q0)
        self._target_sent = False
        for j, value in zip(self.arm_joints, self._target, strict=True):
            pb.resetJointState(self.body, j, float(value), physicsClientId=c)
            # the arm's joints do not yield: set velocities past PyBullet's 100 rad/s clamp
            pb.changeDynamics(self.body, j, maxJointVelocity=1e5, physicsClientId=c)
        self._gl_robot: GLRobotBody | None = None
        if kinematics.tool is None:
            from glbench.sim.fidelity import robot_class

            self._gl_robot = robot_class(kinematics.fidelity)(world, params, theta=hand_theta, body=self.body)

    @property
    def gripper(self) -> GLRobotBody:
        """GL-Robot, part of the arm's body.

        Raises:
            ParameterError: if the arm was loaded alone, for another hand.
        """
        if self._gl_robot is None:
            raise ParameterError("hand", f"{self.kinematics.spec.name} carries another hand than GL-Robot")
        return self._gl_robot

    def mount(self, build: Callable[[World, Pose], H], body_of: Callable[[H], int], T_hand_to_flange: Pose) -> H:
        """Build a hand (``build(world, T_hand_to_world)``, a free body) at
        ``T_hand_to_flange`` and fix its base to the flange with a rigid constraint (at
        most :data:`MOUNT_MAX_FORCE_N`); the wrist's last link, the flange and the hand's
        base do not collide. ``body_of`` gives the built hand's body.
        """
        c = self.world.client
        flange = self.joint_by_link(self.kinematics.spec.flange_link)
        state = pb.getLinkState(self.body, flange, computeForwardKinematics=True, physicsClientId=c)
        pos, orn = pb.multiplyTransforms(state[4], state[5], T_hand_to_flange[0], T_hand_to_flange[1])
        hand = build(self.world, ((pos[0], pos[1], pos[2]), (orn[0], orn[1], orn[2], orn[3])))
        body = body_of(hand)
        # a constraint's frames are relative to the bodies' centres of mass: the flange
        # link's (world, state 0–1) and the hand base's (its local inertial frame)
        inv_pos, inv_orn = pb.invertTransform(state[0], state[1])
        parent_pos, parent_orn = pb.multiplyTransforms(inv_pos, inv_orn, pos, orn)
        info = pb.getDynamicsInfo(body, -1, physicsClientId=c)
        child_pos, child_orn = pb.invertTransform(info[3], info[4])
        cid = pb.createConstraint(
            self.body, flange, body, -1, pb.JOINT_FIXED, [0.0, 0.0, 0.0],
            parentFramePosition=list(parent_pos), childFramePosition=list(child_pos),
            parentFrameOrientation=list(parent_orn), childFrameOrientation=list(child_orn),
            physicsClientId=c,
        )  # fmt: skip
        pb.changeConstraint(cid, maxForce=MOUNT_MAX_FORCE_N, physicsClientId=c)
        # the hand's base sits on the wrist: it does not collide with the last arm link
        # nor the links fixed to it (the flange)
        for link in range(self.arm_joints[-1], pb.getNumJoints(self.body, physicsClientId=c)):
            pb.setCollisionFilterPair(self.body, body, link, -1, 0, physicsClientId=c)
        return hand

    def joint_by_link(self, link_name: str) -> int:
        """The index of the arm body's link ``link_name`` (its joint's index)."""
        if link_name not in self.link:
            raise ParameterError("link", f"{self.kinematics.spec.name} has no link {link_name!r}")
        return self.link[link_name]

    def _check(self, q: Sequence[float] | NDArray[np.float64]) -> NDArray[np.float64]:
        q = np.asarray(q, dtype=float)
        if q.shape != (len(self.arm_joints),) or not np.all(np.isfinite(q)):
            raise ParameterError("q", f"need {len(self.arm_joints)} finite joint angles")
        return q

    def command(self, q: Sequence[float] | NDArray[np.float64]) -> None:
        """Set the arm's joint set-points [rad] (held until changed)."""
        self._target = self._check(q)
        self._target_sent = False

    @property
    def target(self) -> NDArray[np.float64]:
        """The arm's joint set-points [rad]."""
        return self._target.copy()

    def before_step(self) -> None:
        """Drive the arm's joints towards their set-points: PyBullet's position motors
        keep a set-point until it is changed, so it is sent when it changes.
        """
        if not self._target_sent:
            pb.setJointMotorControlArray(
                self.body,
                self.arm_joints,
                pb.POSITION_CONTROL,
                targetPositions=[float(x) for x in self._target],
                positionGains=[ARM_SERVO_GAIN] * len(self.arm_joints),
                forces=self.max_force,
                physicsClientId=self.world.client,
            )
            self._target_sent = True

    def joint_positions(self) -> NDArray[np.float64]:
        """The arm's measured joint angles [rad]."""
        return np.array([pb.getJointState(self.body, j, physicsClientId=self.world.client)[0] for j in self.arm_joints])
