"""A Robotiq-2F-85-like baseline: two phalanges per finger, a parallelogram four-bar that
keeps the fingertip parallel, 85 mm stroke, 20–235 N grip force set by the motor's
current limit (Robotiq 2F-85 & 2F-140 instruction manual, §6.1 "Technical
specifications": stroke 85 mm, grip force 20–235 N, closing speed 20–150 mm/s; §4: the
force setting fixes the motor's current limit).

Modelled: the parallel (pinch) mode — the proximal link swings about its knuckle, the
four-bar's second link is a gear constraint (ratio 1) that turns the fingertip back by
the knuckle angle, so the pad translates on an arc and stays parallel. Not modelled:
the 2F-85's encompassing mode (its fingertip wraps when the proximal phalanx touches
first), which needs the real linkage's spring; objects here are grasped by the pads.

Link lengths are designed (not Robotiq's drawings): the pads meet at a knuckle angle
of −0.30 rad and are 85 mm apart at +0.467 rad, so the drive's force ratio
F·L·cos q / τ varies by 11 % over the stroke — the knuckle angle changes how the
current turns into force, as on the real gripper.
"""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb

from glbench.driver.direct import DirectDriveParams
from glbench.sim.baseline import BaselineGripper, BaselineSpec
from glbench.sim.gl_robot import Pose
from glbench.sim.world import World

__all__ = ["ROBOTIQ_2F85_LIKE", "Robotiq2F85Like"]

ROBOTIQ_2F85_LIKE = BaselineSpec(
    name="robotiq-2f85-like",
    description="two phalanges per finger on a parallelogram four-bar, 85 mm stroke, 20-235 N by current limit",
    source="Robotiq 2F-85 & 2F-140 instruction manual, section 6.1 (stroke, grip force, speed); geometry designed",
    stroke_m=0.085,
    grip_force_range_n=(20.0, 235.0),
    closing_speed_range_m_s=(0.020, 0.150),
    reference_gap_m=0.0425,
)

_L_M = 0.057
"""Proximal link, knuckle to fingertip pivot (designed; the 2F-85's is of this size)."""
_PIVOT_X_M = 0.030
"""Knuckle pivots ±30 mm from the centreline (designed)."""
_Q_CLOSED_RAD = -0.30
"""Knuckle angle at which the pads meet (designed)."""
_PAD_INSET_M = _PIVOT_X_M + _L_M * math.sin(_Q_CLOSED_RAD)
"""How far the pad face lies inward of the fingertip pivot, c: gap(q) = 2(p − c + L·sin q)
is 0 at q_closed → c = p + L·sin q_closed = 30 − 16.85 = 13.16 mm."""
_PAD_HALF_M = (0.004, 0.011, 0.019)
"""Pad half extents: 8 mm thick, 22 mm wide, 38 mm long (the 2F-85 fingertip's size)."""
_PAD_BASE_M = 0.005
"""The pad starts 5 mm below the fingertip pivot (towards the palm)."""
_Q_REF = math.asin((0.5 * ROBOTIQ_2F85_LIKE.reference_gap_m - _PIVOT_X_M + _PAD_INSET_M) / _L_M)
_MAX_CURRENT_A = 1.2
"""The full force setting's current (designed)."""
_EFFORT_PER_A = ROBOTIQ_2F85_LIKE.grip_force_range_n[1] * _L_M * math.cos(_Q_REF) / _MAX_CURRENT_A
"""Knuckle torque per amp: 235 N at the full setting at the 42.5 mm reference gap,
τ = F·L·cos q_ref → 235 × 0.057 × 0.997 / 1.2 A = 11.1 N·m/A."""
_GEAR = 476.0
"""Motor radians per knuckle radian: a 6000 rpm (628 rad/s) motor gives the spec's
150 mm/s at the reference gap, q̇ = 0.150 / (2 × 0.057 × 0.997) = 1.32 rad/s → 628/1.32."""
_JOINT_DAMPING = 5.0
"""The gear train's viscous loss at the knuckle [N·m·s/rad] (designed): against the
elastic ring (13 kN/m at 10 mm, 0.057² m² × 13e3 × 2 fingers ≈ 84 N·m/rad on the
reflected 0.68 kg·m²) it gives ζ = 5 / (2·√(84 × 0.68)) ≈ 0.33, where the ring alone
(ζ ≈ 0.01) rang for seconds; its drag at the benchmark's 20 mm/s (0.18 rad/s) is
0.9 N·m, 7 % of the full setting's torque, and nothing at a stall."""
_PROXIMAL_KG = 0.040
_TIP_KG = 0.030
"""Link masses (designed; the whole 2F-85 is 0.9 kg, most of it in the palm)."""
_PALM_KG = 0.9 - 2.0 * (_PROXIMAL_KG + _TIP_KG)
"""The palm, carried on an arm: the 2F-85's 0.9 kg (the manual's section 6.1) less the
four links, 0.76 kg."""


class Robotiq2F85Like(BaselineGripper):
    """The Robotiq-2F-85-like gripper in a world.

    Args:
        world: the world.
        T_hand_to_world: where the hand is.
        gap_m: the initial pad gap [m].
        mounted: a free base of the palm's mass, for an arm to carry (else fixed in
            the world).
    """

    spec = ROBOTIQ_2F85_LIKE
    drive = DirectDriveParams(
        effort_per_a=_EFFORT_PER_A, gear_ratio=_GEAR, max_current_a=_MAX_CURRENT_A, joint_damping=_JOINT_DAMPING
    )
    closing_sign = -1.0
    closing_axis_hand = (1.0, 0.0, 0.0)
    PAD_TORSION_RADIUS_M = 0.0
    """Point contacts, without the pads' torsional friction: given it (even 1 mm), this
    body's pinch of a 50 mm block at 100 N let go at 13.5 N radially and 35.6 N axially
    (97.5 N and 82.1 N without; 2μN = 100 N), where the parallel jaw's rose to 100.7 N
    both ways — Bullet's torsional rows on these pad links, not understood yet; measured
    with ``tests/test_pull.py``'s pull-out."""

    def __init__(self, world: World, T_hand_to_world: Pose, gap_m: float, *, mounted: bool = False) -> None:
        super().__init__(world)
        self.mounted = mounted
        c = world.client
        palm = pb.createCollisionShape(
            pb.GEOM_BOX, halfExtents=[0.0425, 0.02, 0.03], collisionFramePosition=[0, 0, -0.03], physicsClientId=c
        )
        link = pb.createCollisionShape(
            pb.GEOM_BOX, halfExtents=[0.005, 0.011, 0.5 * _L_M], collisionFramePosition=[0, 0, 0.5 * _L_M],
            physicsClientId=c,
        )  # fmt: skip
        masses: list[float] = []
        shapes: list[int] = []
        parents: list[int] = []
        positions: list[list[float]] = []
        axes: list[list[float]] = []
        inertial: list[list[float]] = []
        for sign in (1.0, -1.0):  # right finger (+x), then left
            pad = pb.createCollisionShape(
                pb.GEOM_BOX,
                halfExtents=list(_PAD_HALF_M),
                collisionFramePosition=[-sign * (_PAD_INSET_M - _PAD_HALF_M[0]), 0, _PAD_HALF_M[2] - _PAD_BASE_M],
                physicsClientId=c,
            )
            base = len(masses)
            masses += [_PROXIMAL_KG, _TIP_KG]
            shapes += [link, pad]
            positions += [[sign * _PIVOT_X_M, 0, 0], [0, 0, _L_M]]
            parents += [0, base + 1]
            axes += [[0, sign, 0], [0, sign, 0]]
            inertial += [[0, 0, 0.5 * _L_M], [-sign * _PAD_INSET_M, 0, _PAD_HALF_M[2] - _PAD_BASE_M]]
        pos, orn = T_hand_to_world
        self.body = pb.createMultiBody(
            _PALM_KG if mounted else 0.0,
            palm,
            -1,
            basePosition=list(pos),
            baseOrientation=list(orn),
            linkMasses=masses,
            linkCollisionShapeIndices=shapes,
            linkVisualShapeIndices=[-1] * 4,
            linkPositions=positions,
            linkOrientations=[[0, 0, 0, 1]] * 4,
            linkInertialFramePositions=inertial,
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * 4,
            linkParentIndices=parents,
            linkJointTypes=[pb.JOINT_REVOLUTE] * 4,
            linkJointAxis=axes,
            physicsClientId=c,
        )
        self.finger_joints = [0, 2]
        self.pad_links = [1, 3]
        for knuckle, tip in ((0, 1), (2, 3)):
            # the four-bar's second link: the fingertip turns back by the knuckle angle
            gear = pb.createConstraint(
                self.body, knuckle, self.body, tip, pb.JOINT_GEAR, [0, 1, 0], [0, 0, 0], [0, 0, 0], physicsClientId=c
            )
            pb.changeConstraint(gear, gearRatio=1.0, erp=0.2, maxForce=1.0e4, physicsClientId=c)
            pb.setJointMotorControl2(self.body, tip, pb.VELOCITY_CONTROL, force=0.0, physicsClientId=c)
        self._configure()
        self.set_gap(gap_m)
        for tip in (1, 3):
            pb.resetJointState(self.body, tip, -self.joint_for_gap(gap_m), physicsClientId=c)

    @classmethod
    def joint_for_gap(cls, gap_m: float) -> float:
        """Knuckle angle [rad] at pad gap ``gap_m``."""
        return math.asin((0.5 * gap_m - _PIVOT_X_M + _PAD_INSET_M) / _L_M)

    @classmethod
    def gap_for_joint(cls, q: float) -> float:
        """Pad gap [m] at knuckle angle ``q``."""
        return 2.0 * (_PIVOT_X_M - _PAD_INSET_M + _L_M * math.sin(q))

    @classmethod
    def force_per_effort(cls, q: float) -> float:
        """F = τ / (L·cos q): the pad translates by L·cos q per radian of the knuckle."""
        return 1.0 / (_L_M * math.cos(q))

    @classmethod
    def pad_centre_hand(cls, gap_m: float) -> np.ndarray:
        """Midpoint between the pads' centres (hand frame [m])."""
        q = cls.joint_for_gap(gap_m)
        return np.array([0.0, 0.0, _L_M * math.cos(q) + _PAD_HALF_M[2] - _PAD_BASE_M])
