"""The parallel-jaw baseline: the Franka Hand as ``example-robot-data`` describes it (its
``panda.urdf``: the hand, two prismatic fingers of 0–40 mm each, rubber-tip collision
boxes), cut from the arm and driven as a parallel jaw whose grip force is set by the
motor's current limit. Specification (Franka Emika, Franka Hand datasheet): 80 mm
stroke, grasping force 70 N continuous and 140 N peak; the width changes at up to
0.1 m/s (``frankx`` and ``libfranka``'s gripper speed limit).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from glbench.driver.direct import DirectDriveParams
from glbench.errors import AssetError
from glbench.robots.arms import cached_urdf, resolve_meshes, robot_data_dir
from glbench.sim.baseline import BaselineSpec, SlideJaw
from glbench.sim.gl_robot import Pose
from glbench.sim.world import World

__all__ = ["FRANKA_HAND", "FrankaHand", "franka_hand_urdf"]

FRANKA_HAND = BaselineSpec(
    name="parallel-jaw",
    description="the Franka Hand of example-robot-data: two prismatic fingers, 80 mm stroke, 70 N (140 N peak)",
    source="example-robot-data panda_description (geometry, masses); Franka Hand datasheet (force, stroke)",
    stroke_m=0.080,
    grip_force_range_n=(0.0, 140.0),
    closing_speed_range_m_s=(0.0, 0.100),
    reference_gap_m=0.040,
)

_LINKS = ("panda_hand", "panda_leftfinger", "panda_rightfinger")
_JOINTS = ("panda_finger_joint1", "panda_finger_joint2")
_FINGER_ORIGIN_Z_M = 0.0584
"""The finger joints' origin above the hand frame (panda.urdf)."""
_TIP_CENTRE_Z_M = 0.04525
"""The rubber tip's collision box centre above the finger frame (panda.urdf)."""
_TIP_INNER_Y_M = 7.58e-3 - 0.5 * 15.2e-3
"""The rubber tip's inner face from the finger frame (panda.urdf: box centre 7.58 mm,
15.2 mm thick): −0.02 mm, so the gap is twice the finger joint's value."""
_MAX_CURRENT_A = 2.0
_EFFORT_PER_A = 70.0
"""Finger force per amp (designed: the datasheet's 140 N peak at a 2 A current limit)."""
_GEAR = 1000.0
"""Motor radians per metre of finger travel (designed: 1 mm per motor revolution,
2π/0.00628 ≈ 1000); 0.05 m/s a finger (0.1 m/s of width) is 477 rpm."""


def franka_hand_urdf(cache_dir: Path | None = None) -> Path:
    """Write (or reuse) a URDF of the Franka Hand alone, cut from example-robot-data's
    ``panda.urdf`` with its mesh paths resolved; returns its path.
    """
    share = robot_data_dir()
    src = share / "robots" / "panda_description" / "urdf" / "panda.urdf"
    root = ET.parse(src).getroot()
    resolve_meshes(root, share, src.parent)
    keep = ET.Element("robot", {"name": "franka_hand"})
    for element in root:
        if element.tag == "link" and element.get("name") in _LINKS:
            keep.append(element)
        elif element.tag == "joint" and element.get("name") in _JOINTS:
            for mimic in element.findall("mimic"):
                element.remove(mimic)  # both fingers take the same set-point instead
            keep.append(element)
    found = {e.get("name") for e in keep}
    missing = [n for n in (*_LINKS, *_JOINTS) if n not in found]
    if missing:
        raise AssetError(f"{src}: the Franka Hand's {', '.join(missing)} not found")
    return cached_urdf("franka_hand", keep, str(src), cache_dir)


class FrankaHand(SlideJaw):
    """The Franka Hand in a world.

    Args:
        world: the world.
        T_hand_to_world: where the hand (``panda_hand`` frame) is.
        gap_m: the initial pad gap [m].
        mounted: a free base, for an arm to carry (else fixed in the world).
    """

    spec = FRANKA_HAND
    drive = DirectDriveParams(effort_per_a=_EFFORT_PER_A, gear_ratio=_GEAR, max_current_a=_MAX_CURRENT_A)
    closing_sign = -1.0
    closing_axis_hand = (0.0, 1.0, 0.0)
    pad_inner_offset_m = _TIP_INNER_Y_M
    pad_centre_m = (0.0, 0.0, _FINGER_ORIGIN_Z_M + _TIP_CENTRE_Z_M)
    """Midpoint between the rubber tips' centres."""

    def __init__(self, world: World, T_hand_to_world: Pose, gap_m: float, *, mounted: bool = False) -> None:
        super().__init__(world)
        joints, links = self._load_hand(str(franka_hand_urdf()), T_hand_to_world, mounted)
        self.finger_joints = [joints["panda_finger_joint2"], joints["panda_finger_joint1"]]  # right (−y) first
        self.pad_links = [links["panda_rightfinger"], links["panda_leftfinger"]]
        self._configure()
        self.set_gap(gap_m)
