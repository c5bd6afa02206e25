"""An arm carrying GL-Robot in PyBullet: it loads the composed URDF (the same file
Pinocchio plans with), holds or follows joint set-points with PyBullet's position
servos, and hands the gripper's part of the body to :class:`GLRobotLinkage`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pybullet as pb
from numpy.typing import NDArray

from glbench.errors import ParameterError
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.robots.kinematics import ArmKinematics
from glbench.sim.world import World, name_maps

__all__ = ["ArmSim", "load_arm_with_hand"]

ARM_SERVO_GAIN = 0.3
"""PyBullet position-servo gain of the arm joints: the arm tracks its planned waypoints
within a few steps without exciting the gripper's linkage."""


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
    """The arm and GL-Robot as one PyBullet body.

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
        self.body, self.joint, _ = load_arm_with_hand(kinematics, c)
        self.arm_joints = [self.joint[n] for n in kinematics.spec.joints]
        if world.table_id is not None:
            # the arm stands on the table: its base (and the link on it) rest on the top
            for link in (-1, *range(self.arm_joints[0] + 1)):
                pb.setCollisionFilterPair(world.table_id, self.body, -1, link, 0, physicsClientId=c)
        self.max_force = [pb.getJointInfo(self.body, j, physicsClientId=c)[10] for j in self.arm_joints]
        self._target = self._check(q0)
        for j, value in zip(self.arm_joints, self._target, strict=True):
            pb.resetJointState(self.body, j, float(value), physicsClientId=c)
            # the arm's joints do not yield: set velocities past PyBullet's 100 rad/s clamp
            pb.changeDynamics(self.body, j, maxJointVelocity=1e5, physicsClientId=c)
        from glbench.sim.fidelity import robot_class

        self.gripper = robot_class(kinematics.fidelity)(world, params, theta=hand_theta, body=self.body)

    def _check(self, q: Sequence[float] | NDArray[np.float64]) -> NDArray[np.float64]:
        q = np.asarray(q, dtype=float)
        if q.shape != (len(self.arm_joints),) or not np.all(np.isfinite(q)):
            raise ParameterError("q", f"need {len(self.arm_joints)} finite joint angles")
        return q

    def command(self, q: Sequence[float] | NDArray[np.float64]) -> None:
        """Set the arm's joint set-points [rad] (held until changed)."""
        self._target = self._check(q)

    @property
    def target(self) -> NDArray[np.float64]:
        """The arm's joint set-points [rad]."""
        return self._target.copy()

    def before_step(self) -> None:
        """Drive the arm's joints towards their set-points."""
        pb.setJointMotorControlArray(
            self.body,
            self.arm_joints,
            pb.POSITION_CONTROL,
            targetPositions=[float(x) for x in self._target],
            positionGains=[ARM_SERVO_GAIN] * len(self.arm_joints),
            forces=self.max_force,
            physicsClientId=self.world.client,
        )

    def joint_positions(self) -> NDArray[np.float64]:
        """The arm's measured joint angles [rad]."""
        return np.array([pb.getJointState(self.body, j, physicsClientId=self.world.client)[0] for j in self.arm_joints])
