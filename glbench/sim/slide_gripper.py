"""A parallel-jaw gripper described by a URDF and a small TOML spec: two prismatic
finger joints driven together by one motor (a rack or a lead screw), pads on the finger
links. What a gripper designer writes to put their own jaw on the benches without
Python: the URDF's joint and link names, the pads' geometry, the drive and the
published figures.

The TOML (paths relative to it; SI units)::

    name = "box-jaw"
    description = "one line"
    source = "where the figures come from"
    urdf = "box_jaw.urdf"

    [fingers]
    joints = ["right_slide", "left_slide"]  # right finger first; both open as they grow
    pads = ["right_finger", "left_finger"]  # the links whose collision boxes are the pads
    closing_axis = [0.0, 1.0, 0.0]         # hand frame, from the right pad to the left
    pad_inner_offset_m = 0.0               # gap = 2 (q + offset) at joint value q [m]
    pad_centre_m = [0.0, 0.0, 0.055]        # midway between the pads, hand frame [m]

    [drive]
    effort_per_a = 50.0                    # finger force per amp [N/A]
    gear_ratio = 1000.0                    # motor radians per metre of finger travel
    max_current_a = 2.0

    [spec]
    stroke_m = 0.08
    grip_force_range_n = [0.0, 100.0]
    closing_speed_range_m_s = [0.0, 0.1]
    reference_gap_m = 0.04                 # where current-linear is calibrated
    ceiling_a = 2.0                        # force feedback's current ceiling [A]
    calibration_currents_a = [0.25, 0.5, 1.0, 1.5, 2.0]

Only slides: a gripper whose fingers turn (a four-bar) needs its own
:class:`~glbench.sim.baseline.BaselineGripper` subclass for the gap and the force ratio.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pybullet as pb

from glbench.driver.direct import DirectDriveParams
from glbench.errors import ParameterError
from glbench.sim.baseline import BaselineSpec, SlideJaw
from glbench.sim.gl_robot import Pose
from glbench.sim.world import World

__all__ = ["SlideGripper", "SlideGripperConfig", "load_slide_gripper_config", "slide_gripper_class"]


@dataclass(frozen=True)
class SlideGripperConfig:
    """A slide gripper's TOML spec, checked (see the module's docstring)."""

    spec: BaselineSpec
    urdf: Path
    finger_joints: tuple[str, str]
    pad_links: tuple[str, str]
    closing_axis_hand: tuple[float, float, float]
    pad_inner_offset_m: float
    pad_centre_m: tuple[float, float, float]
    drive: DirectDriveParams
    ceiling_a: float
    calibration_currents_a: tuple[float, ...]


def _get(table: dict[str, Any], key: str, where: str) -> Any:
    if key not in table:
        raise ParameterError(f"{where}.{key}".lstrip("."), "missing")
    return table[key]


def _number(table: dict[str, Any], key: str, where: str, lo: float, hi: float) -> float:
    v = _get(table, key, where)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and lo <= v <= hi):
        raise ParameterError(f"{where}.{key}".lstrip("."), f"must be a number in [{lo:g}, {hi:g}], got {v!r}")
    return float(v)


def _numbers(table: dict[str, Any], key: str, where: str, n: int | None, lo: float, hi: float) -> tuple[float, ...]:
    v = _get(table, key, where)
    name = f"{where}.{key}".lstrip(".")
    if not isinstance(v, list) or not v or (n is not None and len(v) != n):
        raise ParameterError(name, f"must be a list of {n or 'one or more'} numbers in [{lo:g}, {hi:g}], got {v!r}")
    for x in v:
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not (math.isfinite(x) and lo <= x <= hi):
            raise ParameterError(name, f"must be numbers in [{lo:g}, {hi:g}], got {v!r}")
    return tuple(float(x) for x in v)


def _names(table: dict[str, Any], key: str, where: str) -> tuple[str, str]:
    v = _get(table, key, where)
    if not (isinstance(v, list) and len(v) == 2 and all(isinstance(x, str) and x for x in v)):
        raise ParameterError(f"{where}.{key}", f"must be two names, right finger first, got {v!r}")
    return (v[0], v[1])


def load_slide_gripper_config(path: str | Path) -> SlideGripperConfig:
    """Read and check a slide gripper's TOML spec.

    Raises:
        ParameterError: naming the offending field and its allowed range.
        OSError: if the file (or the URDF it names) cannot be read.
    """
    path = Path(path)
    with open(path, "rb") as f:
        data = tomllib.load(f)
    name = _get(data, "name", "")
    if not isinstance(name, str) or not name or "/" in name:
        raise ParameterError("name", f"must be a gripper name without '/', got {name!r}")
    urdf = path.parent / str(_get(data, "urdf", ""))
    if not urdf.is_file():
        raise ParameterError("urdf", f"no such file: {urdf}")
    fingers, drive, spec = (_get(data, k, "") for k in ("fingers", "drive", "spec"))
    axis = np.array(_numbers(fingers, "closing_axis", "fingers", 3, -1.0, 1.0))
    if not math.isclose(float(np.linalg.norm(axis)), 1.0, abs_tol=1e-6):
        raise ParameterError("fingers.closing_axis", f"must be a unit vector, got {axis.tolist()!r}")
    stroke = _number(spec, "stroke_m", "spec", 1e-3, 0.5)
    max_current = _number(drive, "max_current_a", "drive", 1e-3, 100.0)
    centre = _numbers(fingers, "pad_centre_m", "fingers", 3, -1.0, 1.0)
    return SlideGripperConfig(
        spec=BaselineSpec(
            name=name,
            description=str(data.get("description", "")),
            source=str(data.get("source", str(path))),
            stroke_m=stroke,
            grip_force_range_n=_numbers(spec, "grip_force_range_n", "spec", 2, 0.0, 1e4),  # type: ignore[arg-type]
            closing_speed_range_m_s=_numbers(spec, "closing_speed_range_m_s", "spec", 2, 0.0, 10.0),  # type: ignore[arg-type]
            reference_gap_m=_number(spec, "reference_gap_m", "spec", 1e-3, stroke),
        ),
        urdf=urdf,
        finger_joints=_names(fingers, "joints", "fingers"),
        pad_links=_names(fingers, "pads", "fingers"),
        closing_axis_hand=(float(axis[0]), float(axis[1]), float(axis[2])),
        pad_inner_offset_m=_number(fingers, "pad_inner_offset_m", "fingers", -0.1, 0.1),
        pad_centre_m=(centre[0], centre[1], centre[2]),
        drive=DirectDriveParams(
            effort_per_a=_number(drive, "effort_per_a", "drive", 1e-3, 1e5),
            gear_ratio=_number(drive, "gear_ratio", "drive", 1e-3, 1e7),
            max_current_a=max_current,
        ),
        ceiling_a=_number(spec, "ceiling_a", "spec", 1e-3, max_current),
        calibration_currents_a=_numbers(spec, "calibration_currents_a", "spec", None, 1e-3, max_current),
    )


class SlideGripper(SlideJaw):
    """A slide gripper in a world; :func:`slide_gripper_class` makes one of a TOML spec.

    Args:
        world: the world.
        T_hand_to_world: where the URDF's base (the hand frame) is.
        gap_m: the initial pad gap [m].
        mounted: a free base, for an arm to carry (else fixed in the world).
    """

    config: SlideGripperConfig
    closing_sign = -1.0  # the joints grow as the fingers open

    def __init__(self, world: World, T_hand_to_world: Pose, gap_m: float, *, mounted: bool = False) -> None:
        super().__init__(world)
        c = world.client
        joints, links = self._load_hand(str(self.config.urdf), T_hand_to_world, mounted)
        for what, names, table in (
            ("fingers.joints", self.config.finger_joints, joints),
            ("fingers.pads", self.config.pad_links, links),
        ):
            missing = [n for n in names if n not in table]
            if missing:
                raise ParameterError(what, f"{self.config.urdf.name} has no {', '.join(missing)}")
        self.finger_joints = [joints[n] for n in self.config.finger_joints]
        for j in self.finger_joints:
            if pb.getJointInfo(self.body, j, physicsClientId=c)[2] != pb.JOINT_PRISMATIC:
                raise ParameterError("fingers.joints", "a slide gripper's finger joints must be prismatic")
        self.pad_links = [links[n] for n in self.config.pad_links]
        self._configure()
        self.set_gap(gap_m)


def slide_gripper_class(config: SlideGripperConfig) -> type[SlideGripper]:
    """The :class:`SlideGripper` of ``config`` (a class: the benches build one per world)."""
    return type(
        f"SlideGripper_{config.spec.name}",
        (SlideGripper,),
        {
            "config": config,
            "spec": config.spec,
            "drive": config.drive,
            "closing_axis_hand": config.closing_axis_hand,
            "pad_inner_offset_m": config.pad_inner_offset_m,
            "pad_centre_m": config.pad_centre_m,
        },
    )
