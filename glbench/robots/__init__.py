"""Arms GL-Robot is mounted on: their descriptions (from ``example-robot-data``), the
composed arm + gripper URDF, and the arm's kinematics through Pinocchio.
"""

from glbench.robots.arms import ARMS, ArmSpec, arm_spec, compose_urdf, register_arm

__all__ = ["ARMS", "ArmSpec", "arm_spec", "compose_urdf", "register_arm"]
