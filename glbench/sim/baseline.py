"""Baseline grippers in PyBullet: what they share, and a rig that steps one with its
driver (the counterpart of :class:`glbench.sim.rig.GripperRig` for GL-Robot).

A baseline gripper has two fingers, each on one joint (a knuckle or a slide) driven
by a velocity servo whose effort is clamped at the commanded current limit — the
Robotiq and Franka hands set their grip force that way. Both finger joints take the
same set-point, so the pair acts as one motor with a differential: a free-sliding
object between the pads centres itself and takes the same force from each.

Frames: ``hand`` has its closing axis along :attr:`BaselineGripper.closing_axis_hand`,
the fingers pointing along +z; ``T_hand_to_world`` places it. A hand built ``mounted``
has a free base of its own mass, for an arm to carry (:meth:`glbench.sim.arm.ArmSim`
fixes it to the flange); otherwise its base is fixed in the world.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pybullet as pb

from glbench.description.gl_robot import FINGERS
from glbench.driver.direct import DirectDriveDriver, DirectDriveParams
from glbench.driver.types import DriverCommand, DriverReading, rad_s_to_rpm
from glbench.sim.gl_robot import (
    PAD_CONTACT_DAMPING_N_S_PER_M,
    PAD_CONTACT_STIFFNESS_N_PER_M,
    PAD_FRICTION,
    PAD_TORSION_RADIUS_M,
    Pose,
)
from glbench.sim.rig import Actor
from glbench.sim.truth import NO_CONTACT, TruthSample, contact_on, finger_normals_n, object_pose
from glbench.sim.world import World, name_maps

__all__ = ["BaselineGripper", "BaselineRig", "BaselineSpec", "SlideJaw"]


@dataclass(frozen=True)
class BaselineSpec:
    """A baseline gripper's published specification.

    Attributes:
        name: registry name.
        description: one line.
        source: where the figures come from.
        stroke_m: largest gap between the pads [m].
        grip_force_range_n: the grip force its force setting spans [N].
        closing_speed_range_m_s: the rate of change of the gap its speed setting spans [m/s].
        reference_gap_m: the gap at which the current → force map is stated (and at which
            the ``current-linear`` estimator is calibrated).
    """

    name: str
    description: str
    source: str
    stroke_m: float
    grip_force_range_n: tuple[float, float]
    closing_speed_range_m_s: tuple[float, float]
    reference_gap_m: float


SYNC_GEAR_RATIO = -1.0
"""The fingers' joint values both grow as they open; with PyBullet's gear convention a
ratio of −1 keeps them equal (measured: a torque on one finger alone turns both by the
same angle; +1 mirrors them, which holds both still)."""


class BaselineGripper:
    """What the baseline grippers share: two finger joints driven together, their pads,
    and the geometry that maps the joint value to the gap and the joint effort to the
    grip force (the gripper's own model, as its firmware has it).

    Subclasses set :attr:`spec`, :attr:`drive`, :attr:`closing_sign`,
    :attr:`closing_axis_hand`, build :attr:`body` with :attr:`finger_joints` and
    :attr:`pad_links` (right finger first), and give the geometry.
    """

    spec: BaselineSpec
    drive: DirectDriveParams
    closing_sign: float
    """+1 if closing increases the finger joints' value, −1 if it decreases it."""
    closing_axis_hand: tuple[float, float, float]
    PAD_FRICTION = PAD_FRICTION
    """Rubber pads, GL-Robot's reference coefficient (:data:`glbench.sim.gl_robot.PAD_FRICTION`):
    the contact's μ is the object's."""
    PAD_TORSION_RADIUS_M = PAD_TORSION_RADIUS_M
    """The pads' torsional friction radius [m], GL-Robot's
    (:data:`glbench.sim.gl_robot.PAD_TORSION_RADIUS_M`) unless a gripper says otherwise."""
    PAD_CONTACT_STIFFNESS_N_PER_M = PAD_CONTACT_STIFFNESS_N_PER_M
    PAD_CONTACT_DAMPING_N_S_PER_M = PAD_CONTACT_DAMPING_N_S_PER_M
    """The pads' contact compliance, GL-Robot's rubber pads'
    (:data:`glbench.sim.gl_robot.PAD_CONTACT_STIFFNESS_N_PER_M`): the grippers are
    compared on the same pads."""

    def __init__(self, world: World) -> None:
        self.world = world
        self.body = -1
        self.finger_joints: list[int] = []
        self.pad_links: list[int] = []
        self.mounted = False
        self._base_velocity: np.ndarray | None = None
        self._reflected_kg: dict[int, float] = {}
        """A slide's link → the rotor inertia added to its mass [kg]: inertia, not weight."""

    # --- geometry (the gripper's model) -------------------------------------------------
    @classmethod
    def joint_for_gap(cls, gap_m: float) -> float:
        """The finger joints' value at pad gap ``gap_m``."""
        raise NotImplementedError

    @classmethod
    def gap_for_joint(cls, q: float) -> float:
        """The pad gap [m] at joint value ``q``."""
        raise NotImplementedError

    @classmethod
    def force_per_effort(cls, q: float) -> float:
        """Grip force (normal force of one pad) per unit joint effort at ``q``, by
        virtual work: 2·F·d(gap/2) = 2·effort·dq.
        """
        raise NotImplementedError

    @classmethod
    def pad_centre_hand(cls, gap_m: float) -> np.ndarray:
        """The midpoint between the pads' centres at gap ``gap_m`` (hand frame [m])."""
        raise NotImplementedError

    @classmethod
    def motor_rpm_for_gap_rate(cls, gap_rate_m_s: float, gap_m: float) -> float:
        """The motor speed [rpm] that closes the gap at ``gap_rate_m_s`` at gap ``gap_m``:
        d(gap)/dt = 2·q̇·d(gap/2)/dq, and d(gap/2)/dq = 1/:meth:`force_per_effort`.
        """
        q_rate = 0.5 * gap_rate_m_s * cls.force_per_effort(cls.joint_for_gap(gap_m))
        return rad_s_to_rpm(cls.drive.gear_ratio * q_rate)

    @classmethod
    def force_for_current(cls, current_a: float, gap_m: float) -> float:
        """The stall grip force [N] the drive makes at ``current_a`` and ``gap_m``."""
        return current_a * cls.drive.effort_per_a * cls.force_per_effort(cls.joint_for_gap(gap_m))

    # --- the body -----------------------------------------------------------------------
    def _load_hand(
        self, urdf: str, T_hand_to_world: Pose, mounted: bool = False
    ) -> tuple[dict[str, int], dict[str, int]]:
        """Load ``urdf`` as :attr:`body` at ``T_hand_to_world`` with the file's inertias,
        its base fixed in the world unless ``mounted``; returns its (joint name → index,
        link name → index) maps.
        """
        c = self.world.client
        self.mounted = mounted
        pos, orn = T_hand_to_world
        self.body = pb.loadURDF(
            urdf,
            basePosition=list(pos),
            baseOrientation=list(orn),
            useFixedBase=not mounted,
            flags=pb.URDF_USE_INERTIA_FROM_FILE,
            physicsClientId=c,
        )
        return name_maps(self.body, c)

    def mass_properties(self) -> tuple[float, np.ndarray]:
        """The hand's mass [kg] and centre of mass (hand frame [m]) as built, from the
        simulator's links (a fixed base counts as massless there: it is not carried).
        """
        c = self.world.client
        # PyBullet gives the base's inertial frame; the hand frame is the URDF link's
        com_pos, com_orn = pb.getBasePositionAndOrientation(self.body, physicsClientId=c)
        info = pb.getDynamicsInfo(self.body, -1, physicsClientId=c)
        local_pos, local_orn = pb.invertTransform(info[3], info[4])
        hand_pos, hand_orn = pb.multiplyTransforms(com_pos, com_orn, local_pos, local_orn)
        inv_pos, inv_orn = pb.invertTransform(hand_pos, hand_orn)
        mass, moment = 0.0, np.zeros(3)
        for link in range(-1, pb.getNumJoints(self.body, physicsClientId=c)):
            m = float(pb.getDynamicsInfo(self.body, link, physicsClientId=c)[0])
            if link == -1:
                com = com_pos
            else:  # a link state's first entry is its centre of mass
                com = pb.getLinkState(self.body, link, computeForwardKinematics=True, physicsClientId=c)[0]
            m -= self._reflected_kg.get(link, 0.0)  # inertia, not mass
            local = pb.multiplyTransforms(inv_pos, inv_orn, com, (0.0, 0.0, 0.0, 1.0))[0]
            mass += m
            moment += m * np.asarray(local)
        return mass, (moment / mass if mass > 0.0 else moment)

    def set_gap(self, gap_m: float) -> None:
        """Put both fingers at ``gap_m`` (before stepping)."""
        q = self.joint_for_gap(gap_m)
        for j in self.finger_joints:
            pb.resetJointState(self.body, j, q, physicsClientId=self.world.client)

    def _configure(self) -> None:
        """Pad friction; each finger joint's motor off (torque driven) and the drive's
        rotor inertia, reflected through the gear, added to the joint's link; the two
        fingers geared together, as one motor moves both symmetrically (the 2F-85's
        linkage, the Franka Hand's rack): the jaws centre what they grasp.
        """
        c = self.world.client
        a, b = self.finger_joints
        sync = pb.createConstraint(
            self.body, a, self.body, b, pb.JOINT_GEAR, [0, 1, 0], [0, 0, 0], [0, 0, 0], physicsClientId=c
        )
        pb.changeConstraint(sync, gearRatio=SYNC_GEAR_RATIO, erp=0.2, maxForce=1.0e4, physicsClientId=c)
        for link in self.pad_links:
            pb.changeDynamics(
                self.body, link, lateralFriction=self.PAD_FRICTION, spinningFriction=self.PAD_TORSION_RADIUS_M,
                contactStiffness=self.PAD_CONTACT_STIFFNESS_N_PER_M, contactDamping=self.PAD_CONTACT_DAMPING_N_S_PER_M,
                physicsClientId=c,
            )  # fmt: skip
        for j in self.finger_joints:
            pb.changeDynamics(self.body, j, linearDamping=0.0, angularDamping=0.0, physicsClientId=c)
            pb.setJointMotorControl2(self.body, j, pb.VELOCITY_CONTROL, force=0.0, physicsClientId=c)
            info = pb.getDynamicsInfo(self.body, j, physicsClientId=c)
            if pb.getJointInfo(self.body, j, physicsClientId=c)[2] == pb.JOINT_PRISMATIC:
                pb.changeDynamics(self.body, j, mass=info[0] + self.drive.reflected_inertia, physicsClientId=c)
                self._reflected_kg[j] = self.drive.reflected_inertia
            else:  # the joint axes are the link frames' y axes
                ixx, iyy, izz = info[2]
                pb.changeDynamics(
                    self.body, j, localInertiaDiagonal=[ixx, iyy + self.drive.reflected_inertia, izz],
                    physicsClientId=c,
                )  # fmt: skip

    def apply(self, effort: float) -> None:
        """Put the motor's ``effort`` [N·m or N] on both finger joints for the coming step,
        less the gear train's viscous loss.
        """
        c = self.world.client
        states = pb.getJointStates(self.body, self.finger_joints, physicsClientId=c)
        b = self.drive.joint_damping
        if self.mounted and self._reflected_kg:
            self._carry_rotor_inertia()
        pb.setJointMotorControlArray(
            self.body,
            self.finger_joints,
            pb.TORQUE_CONTROL,
            forces=[effort - b * s[1] for s in states],
            physicsClientId=c,
        )

    def _carry_rotor_inertia(self) -> None:
        """On an arm: a slide's added mass is the rotor's inertia reflected through the
        gear, which resists the slide's motion relative to the hand only — not its
        weight, nor the hand's own acceleration (the rotor rides in the hand). Each step,
        each slide is pushed by that mass times the hand's acceleration (from its
        velocity over the last step) less gravity, so that it carries only its own
        mass with the hand.
        """
        c = self.world.client
        dt = self.world.settings.timestep_s
        v = np.asarray(pb.getBaseVelocity(self.body, physicsClientId=c)[0])
        a = (v - self._base_velocity) / dt if self._base_velocity is not None else np.zeros(3)
        self._base_velocity = v
        lift = a + np.array([0.0, 0.0, self.world.settings.gravity_m_s2])
        for link, kg in self._reflected_kg.items():
            com = pb.getLinkState(self.body, link, physicsClientId=c)[0]
            force = [float(kg * x) for x in lift]
            pb.applyExternalForce(self.body, link, force, com, pb.WORLD_FRAME, physicsClientId=c)

    def joint_position(self) -> float:
        """The finger joints' mean value (the motor turns both)."""
        states = pb.getJointStates(self.body, self.finger_joints, physicsClientId=self.world.client)
        return float(np.mean([s[0] for s in states]))

    def gap_m(self) -> float:
        """The simulated pad gap now [m] (ground truth)."""
        return self.gap_for_joint(self.joint_position())


class SlideJaw(BaselineGripper):
    """A baseline whose fingers slide (prismatic joints): the pads' inner faces lie
    :attr:`pad_inner_offset_m` beyond the joint value, so the gap is 2·(q + offset), a
    finger's force is its joint's effort, and the pads' midpoint stays at
    :attr:`pad_centre_m` (hand frame) whatever the gap.
    """

    pad_inner_offset_m: float
    pad_centre_m: tuple[float, float, float]

    @classmethod
    def joint_for_gap(cls, gap_m: float) -> float:
        """Finger travel [m] at pad gap ``gap_m``."""
        return 0.5 * gap_m - cls.pad_inner_offset_m

    @classmethod
    def gap_for_joint(cls, q: float) -> float:
        """Pad gap [m] at finger travel ``q``."""
        return 2.0 * (q + cls.pad_inner_offset_m)

    @classmethod
    def force_per_effort(cls, q: float) -> float:
        """A slide: the finger's force is the pad's."""
        return 1.0

    @classmethod
    def pad_centre_hand(cls, gap_m: float) -> np.ndarray:
        """Midway between the pads (hand frame [m])."""
        return np.array(cls.pad_centre_m)


class BaselineRig:
    """World + baseline gripper + driver, stepped as one at the control rate.

    Args:
        world: the world.
        gripper: the gripper in it.
        seed: the current noise's seed.
        noise: False switches the current noise off.
        obj: the body whose contacts the ground truth reports.
        actors: fixtures stepped before each physics step.
    """

    def __init__(
        self,
        world: World,
        gripper: BaselineGripper,
        *,
        seed: int = 0,
        noise: bool = True,
        obj: int | None = None,
        actors: Sequence[Actor] = (),
    ) -> None:
        self.world = world
        self.gripper = gripper
        self.driver = DirectDriveDriver(
            gripper.drive, gripper.closing_sign, gripper.joint_position(), seed=seed, noise=noise
        )
        self.obj = obj
        self.actors = list(actors)

    def read(self) -> DriverReading:
        """What the driver reports now."""
        return self.driver.read()

    def tick(self, command: DriverCommand | None = None) -> DriverReading:
        """One control period: apply ``command`` (if given), step the physics.

        Raises:
            InvalidSimulation: if the physics broke.
        """
        if command is not None:
            self.driver.apply(command)
        dt = self.world.settings.timestep_s
        self.gripper.apply(self.driver.control(dt))
        for actor in self.actors:
            actor.before_step()
        self.world.step()
        self.driver.sense(dt, self.gripper.joint_position())
        return self.driver.read()

    def truth(self) -> TruthSample:
        """Ground truth now: each finger's pad (``pad``) against the object, the object's pose."""
        c = self.world.client
        g = self.gripper
        contacts = {
            f: {"pad": contact_on(c, g.body, link, self.obj) if self.obj is not None else NO_CONTACT}
            for f, link in zip(FINGERS, g.pad_links, strict=True)
        }
        return TruthSample(self.world.t, {}, contacts, object_pose(c, self.obj), 0.0)

    def finger_normals_n(self) -> list[float]:
        """Each finger's pad's normal force on the object now [N] (ground truth, right
        first; 0 without an object): :meth:`truth`'s ``total_normal_n`` per finger.
        """
        if self.obj is None:
            return [0.0] * len(FINGERS)
        return finger_normals_n(self.world, self.gripper.body, [[link] for link in self.gripper.pad_links], self.obj)

    def pad_normal_n(self) -> list[float]:
        """Each pad's total normal force on the object [N] (ground truth, right first)."""
        return self.finger_normals_n()
