"""The arm's kinematics and dynamics through Pinocchio: forward kinematics of any frame,
frame Jacobians, damped-least-squares inverse kinematics, gravity torques, and straight
Cartesian moves for approach and lift.

The model is the composed arm + GL-Robot URDF with GL-Robot's joints locked at a chosen
hand pose (``pin.buildReducedModel``), so its configuration is the arm's joints only, in
the order of :attr:`ArmSpec.joints`. Another hand (a baseline gripper, which PyBullet
fixes to the flange as a body of its own) is a :class:`RigidTool` on the arm alone: its
mass at its centre of mass and a ``tcp`` frame, both fixed to the flange. Rotations are
3×3 matrices; where a quaternion is needed, Pinocchio's ``Quaternion(w, x, y, z)``
constructor order differs from PyBullet's xyzw, so glbench passes matrices across that
boundary.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from glbench.description.gl_robot import FINGERS, urdf_joint_positions
from glbench.errors import KinematicsError, ParameterError
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.mechanism.params import PHALANX_NAMES
from glbench.robots.arms import DEFAULT_ARM, arm_spec, compose_urdf

__all__ = ["ArmKinematics", "FramePose", "RigidTool"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class FramePose:
    """``T_frame_to_world``: rotation (3×3) and position [m] of a frame in the world."""

    rotation: Array
    position_m: Array


@dataclass(frozen=True)
class RigidTool:
    """A hand carried rigidly at the arm's flange, as the arm's model sees it.

    Attributes:
        mass_kg: its mass [kg].
        com_flange_m: its centre of mass in the flange frame [m].
        T_tcp_to_flange: the tcp frame (z along the approach, x along the closing
            direction) in the flange frame: rotation (3×3) and position [m].
    """

    mass_kg: float
    com_flange_m: tuple[float, float, float]
    T_tcp_to_flange: FramePose


class ArmKinematics:
    """Pinocchio model of ``arm`` carrying GL-Robot, hand joints locked, or carrying a
    rigid ``tool``.

    Args:
        arm: registry name (``ur5``, ``panda``).
        hand_theta: (θ1, θ2, θ3) GL-Robot is locked at (default: open, parallel).
        params: GL-Robot's parameters.
        fidelity: which GL-Robot description is composed (``linkage``, ``transmission``).
        tool: another hand, on the arm alone (then GL-Robot's arguments are unused).
    """

    def __init__(
        self,
        arm: str = DEFAULT_ARM,
        hand_theta: tuple[float, float, float] | None = None,
        params: GLRobotParams = DEFAULT_PARAMS,
        fidelity: str = "linkage",
        tool: RigidTool | None = None,
    ) -> None:
        self.spec = arm_spec(arm)
        self.fidelity = fidelity
        self.tool = tool
        self.urdf = compose_urdf(arm, fidelity=fidelity, with_gl_robot=tool is None)
        full = pin.buildModelFromUrdf(str(self.urdf))
        lo = params.theta1_min_rad
        theta = hand_theta or (lo, params.alpha_parallel_rad - lo, 0.0)
        if tool is not None:
            self.hand_joint_values: dict[str, float] = {}
        elif fidelity == "linkage":
            self.hand_joint_values = urdf_joint_positions(params, *theta)
        else:  # serial chains: the phalanx joints themselves
            self.hand_joint_values = {
                f"{f}_{n}_joint": float(v) for f in FINGERS for n, v in zip(PHALANX_NAMES, theta, strict=True)
            }
        q_ref = pin.neutral(full)
        for name, value in self.hand_joint_values.items():
            q_ref[full.joints[full.getJointId(name)].idx_q] = value
        lock = [full.getJointId(n) for n in full.names[1:] if n not in self.spec.joints]
        self.model = pin.buildReducedModel(full, lock, q_ref)
        if tool is not None:
            self._attach(tool)
        self.data = self.model.createData()
        if list(self.model.names[1:]) != list(self.spec.joints):
            raise KinematicsError(
                f"{arm}: reduced model joints {list(self.model.names[1:])} are not {self.spec.joints}"
            )
        base = np.array(self.spec.base_position_m)
        self.T_base_to_world = pin.SE3(np.eye(3), base)
        self.lower = np.array(self.model.lowerPositionLimit)
        self.upper = np.array(self.model.upperPositionLimit)

    def _attach(self, tool: RigidTool) -> None:
        """Append ``tool``'s mass to the flange's joint and add its ``tcp`` frame."""
        flange_id = self.model.getFrameId(self.spec.flange_link)
        flange = self.model.frames[flange_id]
        T_flange_in_joint = flange.placement
        inertia = pin.Inertia(tool.mass_kg, np.asarray(tool.com_flange_m, dtype=float), np.zeros((3, 3)))
        self.model.appendBodyToJoint(flange.parentJoint, inertia, T_flange_in_joint)
        tcp = pin.SE3(np.asarray(tool.T_tcp_to_flange.rotation), np.asarray(tool.T_tcp_to_flange.position_m))
        frame = pin.Frame("tcp", flange.parentJoint, flange_id, T_flange_in_joint * tcp, pin.FrameType.OP_FRAME)
        self.model.addFrame(frame)

    @property
    def nq(self) -> int:
        """Number of arm joints."""
        return int(self.model.nq)

    def _check(self, q: Array) -> Array:
        q = np.asarray(q, dtype=float)
        if q.shape != (self.nq,) or not np.all(np.isfinite(q)):
            raise ParameterError("q", f"need {self.nq} finite joint angles for {self.spec.name}, got {q!r}")
        return q

    def fk(self, q: Array, frame: str = "tcp") -> FramePose:
        """``T_frame_to_world`` at arm configuration ``q``."""
        q = self._check(q)
        pin.framesForwardKinematics(self.model, self.data, q)
        placement = self.T_base_to_world * self.data.oMf[self.model.getFrameId(frame)]
        return FramePose(np.array(placement.rotation), np.array(placement.translation))

    def jacobian(self, q: Array, frame: str = "tcp") -> Array:
        """6×n frame Jacobian (linear; angular), expressed in world-aligned axes at the frame."""
        q = self._check(q)
        pin.computeJointJacobians(self.model, self.data, q)
        pin.framesForwardKinematics(self.model, self.data, q)
        j = pin.getFrameJacobian(self.model, self.data, self.model.getFrameId(frame), pin.LOCAL_WORLD_ALIGNED)
        return np.array(j)

    def gravity(self, q: Array) -> Array:
        """Joint torques [N·m] that hold the arm and the hand still against gravity."""
        return np.array(pin.computeGeneralizedGravity(self.model, self.data, self._check(q)))

    def payload_torques(self, q: Array, mass_kg: float) -> Array:
        """Joint torques [N·m] that hold the arm, the hand and a payload of ``mass_kg``
        at the tcp still against gravity (the payload as a point mass at the tcp).
        """
        weight = np.array([0.0, 0.0, -9.81 * mass_kg])
        return self.gravity(q) - self.jacobian(q)[:3].T @ weight

    @property
    def effort_limits(self) -> Array:
        """The arm joints' torque limits [N·m] (the description's effort limits)."""
        return np.array(self.model.effortLimit)

    def ik(
        self,
        target: FramePose,
        q0: Array,
        frame: str = "tcp",
        *,
        position_only: bool = False,
        tol: float = 1e-7,
        max_iter: int = 500,
        damping: float = 1e-6,
    ) -> Array:
        """Damped least squares on the frame error (Pinocchio's log of the SE3 error),
        within the joint limits, from ``q0``; if that does not converge, from ``q0`` with
        the last joint turned by a quarter or a half turn (a hand whose closing axis is
        turned on the flange wants the wrist turned as far, and the clipped steps can
        stall on a joint limit on the way).

        Raises:
            KinematicsError: if the target is not reached within ``max_iter`` steps from
                any of those starts.
        """
        q0 = self._check(q0)
        error: KinematicsError | None = None
        for turn in (0.0, 0.5 * math.pi, -0.5 * math.pi, math.pi):
            start = q0.copy()
            start[-1] = float(np.clip(start[-1] + turn, self.lower[-1], self.upper[-1]))
            try:
                return self._ik_from(target, start, frame, position_only, tol, max_iter, damping)
            except KinematicsError as e:
                error = error or e
        assert error is not None
        raise error

    def _ik_from(
        self,
        target: FramePose,
        q0: Array,
        frame: str,
        position_only: bool,
        tol: float,
        max_iter: int,
        damping: float,
    ) -> Array:
        """:meth:`ik` from one start."""
        q = q0.copy()
        fid = self.model.getFrameId(frame)
        goal = self.T_base_to_world.inverse() * pin.SE3(np.asarray(target.rotation), np.asarray(target.position_m))
        err = np.inf
        for _ in range(max_iter):
            pin.framesForwardKinematics(self.model, self.data, q)
            current = self.data.oMf[fid]
            if position_only:
                e = np.concatenate([goal.translation - current.translation, np.zeros(3)])
                pin.computeJointJacobians(self.model, self.data, q)
                jac = pin.getFrameJacobian(self.model, self.data, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
                err_vec = e[:3]
            else:
                e_local = pin.log6(current.actInv(goal)).vector  # error in the frame's axes
                pin.computeJointJacobians(self.model, self.data, q)
                jac = pin.getFrameJacobian(self.model, self.data, fid, pin.LOCAL)
                err_vec = e_local
            err = float(np.linalg.norm(err_vec))
            if err < tol:
                return q
            dq = jac.T @ np.linalg.solve(jac @ jac.T + damping * np.eye(jac.shape[0]), err_vec)
            q = np.clip(pin.integrate(self.model, q, dq), self.lower, self.upper)
        raise KinematicsError(
            f"IK for {self.spec.name} did not reach the target (error {err:.3g} after {max_iter} steps)"
        )

    def straight_line(self, q0: Array, end_position_m: Array, frame: str = "tcp", step_m: float = 0.005) -> list[Array]:
        """Joint waypoints moving ``frame`` in a straight line, orientation kept, to
        ``end_position_m`` (every ``step_m``), each solved by IK from the previous.
        """
        start = self.fk(q0, frame)
        end = np.asarray(end_position_m, dtype=float)
        n = max(1, math.ceil(float(np.linalg.norm(end - start.position_m)) / step_m))
        out, q = [], self._check(q0)
        for i in range(1, n + 1):
            p = start.position_m + (end - start.position_m) * i / n
            q = self.ik(FramePose(start.rotation, p), q, frame, tol=1e-9)
            out.append(q)
        return out

    def pointing_down(
        self, position_m: Sequence[float] | Array, yaw_rad: float = 0.0, tilt_rad: float = 0.0
    ) -> FramePose:
        """A tcp pose at ``position_m`` with the approach axis (tcp z) pointing down and
        the fingers closing along world x rotated by ``yaw_rad``; ``tilt_rad`` turns the
        hand about its y axis, dipping the closing direction that far below the horizontal
        and leaning the approach back as far.
        """
        c, s = math.cos(yaw_rad), math.sin(yaw_rad)
        ct, st = math.cos(tilt_rad), math.sin(tilt_rad)
        x = np.array([ct * c, ct * s, -st])
        z = np.array([-st * c, -st * s, -ct])
        return FramePose(np.column_stack([x, np.cross(z, x), z]), np.asarray(position_m, dtype=float))
