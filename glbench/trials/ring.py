"""The elastic ring on the bench (Figs. 14, 16; section IV-A-2): a gripper squeezes the
ring of the object set at a set force, and the ring's width change is compared with its
calibrated force–deflection curve — what the paper uses to show that force control
lands where it should, with a ruler instead of a force sensor.

The ring lies with its axis along the joint axes and its halves along the closing
direction, centred between the pads (GL-Robot's distal midpoints at the θ1 where the
pads are the ring's width apart; a baseline's pad centres), on a slide along the
closing direction (a flat support it can centre itself on but not tilt on: free, the
24 g ring spins at the pads' first touch — the same solver artefact as a light block's —
and jams between a four-bar's arcing pads); gravity is off.
"""

from __future__ import annotations

import numpy as np

from glbench.objects.registry import ObjectSet
from glbench.sensing.base import GraspSetup
from glbench.sim.baseline import BaselineGripper
from glbench.sim.fixtures import slide_along
from glbench.sim.objects import load_object
from glbench.sim.world import World
from glbench.trials.squeeze import SENSOR_MOUNT, START_CLEARANCE_M, SqueezeBench, open_baseline

__all__ = ["RING", "RingBench", "baseline_ring_bench", "gl_robot_ring_bench", "ring_bench"]

RING = "elastic_ring"


class RingBench:
    """A gripper about to squeeze the ring.

    Attributes:
        squeeze: the rig, what the estimator is told (the ring's unloaded width) and the
            pads' mean normal force on the ring (ground truth).
        ring: the ring in the world (its deflection is ground truth).
    """

    def __init__(self, squeeze: SqueezeBench, ring: object) -> None:
        self.squeeze = squeeze
        self.ring = ring

    def deflection_m(self) -> float:
        """The ring's deflection now [m]."""
        return float(self.ring.deflection_m())  # type: ignore[attr-defined]


def gl_robot_ring_bench(speed_rpm: float, fidelity: str, seed: int) -> RingBench:
    """The ring between GL-Robot's distal midpoints, closing at ``speed_rpm``."""
    from glbench.driver import MotorDriver
    from glbench.mechanism import DEFAULT_PARAMS as P
    from glbench.sensing.model import theta1_for_gap
    from glbench.sim.rig import GripperRig
    from glbench.trials.pull import gl_pinch

    world, width, height, objs = _ring_world(fidelity, seed)
    pinch = gl_pinch(world, fidelity, theta1_for_gap(P, width))
    robot, rot, centre = pinch.robot, pinch.rotation, pinch.centre_world_m
    # the ring's frame: x across its halves (the hand's x), z its axis (the hand's y: world z)
    ring = load_object(
        world, objs, RING, (float(centre[0]), float(centre[1])), height_m=float(centre[2]) - 0.5 * height
    )
    slide_along(world, ring.body, rot @ np.array([1.0, 0.0, 0.0]))
    rig = GripperRig(world, robot, MotorDriver(P, seed=seed, noise=True), obj=ring.body, actors=[ring])

    def force() -> float:
        truth = rig.truth()
        return 0.5 * (truth.contacts["r"]["distal"].normal_n + truth.contacts["l"]["distal"].normal_n)

    return RingBench(SqueezeBench(rig, GraspSetup(width, pinch.start_theta1_rad), force, speed_rpm), ring)


def baseline_ring_bench(cls: type[BaselineGripper], speed_m_s: float, fidelity: str, seed: int) -> RingBench:
    """The ring between baseline ``cls``'s pad centres, the gap closing at ``speed_m_s``."""
    from glbench.sim.baseline import BaselineRig

    world, width, height, objs = _ring_world(fidelity, seed)
    g = open_baseline(cls, world, width, "ring")
    pos, _ = SENSOR_MOUNT
    centre = np.array(pos) + g.pad_centre_hand(width)
    yaw = 0.0 if abs(g.closing_axis_hand[0]) > 0.5 else 0.5 * np.pi  # the ring's halves along the closing axis
    ring = load_object(
        world, objs, RING, (float(centre[0]), float(centre[1])), yaw_rad=yaw, height_m=float(centre[2]) - 0.5 * height
    )
    slide_along(world, ring.body, np.asarray(g.closing_axis_hand, dtype=float))  # the mount is unrotated
    rig_b = BaselineRig(world, g, seed=seed, obj=ring.body, actors=[ring])
    speed_rpm = g.motor_rpm_for_gap_rate(speed_m_s, width + 2.0 * START_CLEARANCE_M)

    def pads() -> float:
        f = rig_b.pad_normal_n()
        return sum(f) / len(f)

    return RingBench(SqueezeBench(rig_b, GraspSetup(width), pads, speed_rpm), ring)


def _ring_world(fidelity: str, seed: int) -> tuple[World, float, float, ObjectSet]:
    """A fresh world without gravity or table, and the ring's width and height."""
    from glbench.objects import object_set
    from glbench.sim.settings import settings_for

    objs = object_set()
    width = objs.spec(RING).size_m[0]
    height = objs.spec(RING).size_m[2]
    world = World(settings_for(fidelity).with_(gravity_m_s2=0.0), seed=seed, table=False)
    return world, width, height, objs


def ring_bench(gripper: str, speed: float, fidelity: str, seed: int) -> RingBench:
    """The ring between registered ``gripper``'s pads, closing at ``speed`` (rpm or m/s, as
    its spec poses it).
    """
    from glbench.grippers import gripper as find

    return find(gripper).ring_bench(speed, fidelity, seed)
