"""The built-in grippers (:class:`glbench.grippers.Gripper`): GL-Robot, at either
fidelity, and the baselines — each its spec and the protocols' set-ups it builds.
Registered by import path in :data:`glbench.grippers.GRIPPERS`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

from glbench.errors import ParameterError
from glbench.grippers.base import GripperSpec
from glbench.mechanism import DEFAULT_PARAMS
from glbench.mechanism.workspace import parallel_gap
from glbench.sim.baseline import BaselineGripper
from glbench.sim.franka_hand import FrankaHand
from glbench.sim.robotiq_like import Robotiq2F85Like
from glbench.trials.pull import PullBench, baseline_block_bench, gl_block_bench, gl_cylinder_bench
from glbench.trials.ring import RingBench, baseline_ring_bench, gl_robot_ring_bench
from glbench.trials.squeeze import SqueezeBench, baseline_squeeze_bench, gl_robot_squeeze_bench

if TYPE_CHECKING:
    from glbench.trials.pick import PickHand

__all__ = ["GL_ROBOT", "PARALLEL_JAW", "ROBOTIQ_2F85_LIKE", "BaselineOnBench", "GLRobotOnBench", "slide_gripper"]


def _pose(pose: Mapping[str, float], key: str, gripper: str) -> float:
    if key not in pose:
        raise ParameterError(key, f"{gripper} is posed by {key}, got {dict(pose)!r}")
    return float(pose[key])


class GLRobotOnBench:
    """GL-Robot: posed by θ1 (the paper's poses; a block or plate pose by its size is
    turned into the θ1 whose distal midpoints are that far apart), closing in motor rpm,
    parallel and enveloping.
    """

    CALIBRATION_SPEED_RPM = 60.0
    """The paper's closing speed (section IV-A-1-a)."""

    def __init__(self) -> None:
        p = DEFAULT_PARAMS
        self.spec = GripperSpec(
            name="gl-robot",
            description="GL-Robot: two under-actuated three-phalanx fingers on one lead screw, parallel/enveloping",
            source="the paper; design values in glbench.mechanism.params",
            stroke_m=float(parallel_gap(p, p.theta1_min_rad)),
            grip_force_range_n=(50.0, 200.0),  # the paper's set forces (Table III)
            # θ1 = 50°, the middle of Table III's poses: 97.4 mm
            reference_gap_m=float(parallel_gap(p, 50.0 * 3.141592653589793 / 180.0)),
            # 300 N at θ1 = 60° by the model takes 6.2 A
            ceiling_a=6.5,
            # 0–250 N at θ1 = 50° (the model: −0.27 A at 0 N, 3.3 A at 200 N)
            calibration_currents_a=(0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5),
            # the motor's nominal 1.2 N·m (the paper) at k_t = 0.12 N·m/A
            full_current_a=10.0,
            reference_estimator="model",
            poses_by="theta1",
            grasps=("parallel", "enveloping"),
            on_arm=True,
            cost_factor=1.0,
        )

    def _theta1_deg(self, pose: Mapping[str, float]) -> float:
        from glbench.sensing.model import theta1_for_gap

        if "theta1_deg" in pose:
            return float(pose["theta1_deg"])
        return math.degrees(theta1_for_gap(DEFAULT_PARAMS, _pose(pose, "size_m", self.spec.name)))

    def squeeze_bench(
        self, pose: Mapping[str, float], speed: float, fidelity: str, seed: int, *, sensor_friction: float = 0.0
    ) -> SqueezeBench:
        """See :meth:`glbench.grippers.Gripper.squeeze_bench`."""
        theta1 = _pose(pose, "theta1_deg", self.spec.name)
        return gl_robot_squeeze_bench(theta1, speed, fidelity, seed, face_friction=sensor_friction)

    def reference_bench(self, fidelity: str, seed: int) -> SqueezeBench:
        """See :meth:`glbench.grippers.Gripper.reference_bench`."""
        theta1 = self._theta1_deg({"size_m": self.spec.reference_gap_m})
        return gl_robot_squeeze_bench(theta1, self.CALIBRATION_SPEED_RPM, fidelity, seed)

    def block_bench(self, pose: Mapping[str, float], speed: float, fidelity: str, seed: int) -> PullBench:
        """See :meth:`glbench.grippers.Gripper.block_bench`."""
        return gl_block_bench(self._theta1_deg(pose), speed, fidelity, seed)

    def ring_bench(self, speed: float, fidelity: str, seed: int) -> RingBench:
        """See :meth:`glbench.grippers.Gripper.ring_bench`."""
        return gl_robot_ring_bench(speed, fidelity, seed)

    def cylinder_bench(
        self, theta1_deg: float, speed_rpm: float, fidelity: str, seed: int, *, sides: int = 0
    ) -> PullBench:
        """See :meth:`glbench.grippers.Gripper.cylinder_bench`."""
        return gl_cylinder_bench(f"cylinder_switch_{round(theta1_deg)}deg", speed_rpm, fidelity, seed, sides=sides)

    def pick_hand(self) -> PickHand:
        """See :meth:`glbench.grippers.Gripper.pick_hand`: GL-Robot in the arm's URDF."""
        from glbench.trials.pick import GLRobotHand

        return GLRobotHand(DEFAULT_PARAMS, self.spec.full_current_a)


class BaselineOnBench:
    """A baseline gripper (:class:`glbench.sim.baseline.BaselineGripper` subclass
    ``cls``): posed by the gap between its pads, the gap closing at a rate in m/s;
    parallel grasps only.

    Args:
        cls: the simulated gripper.
        ceiling_a: its drive's full current setting [A] (force feedback's ceiling and
            the maximum-force current).
        calibration_currents_a: the current limits of its ``current-linear`` calibration [A].
    """

    CALIBRATION_SPEED_M_S = 0.020
    """The slowest closing speed of the baselines (the 2F-85's 20 mm/s)."""

    def __init__(self, cls: type[BaselineGripper], ceiling_a: float, calibration_currents_a: tuple[float, ...]) -> None:
        self.cls = cls
        b = cls.spec
        self.spec = GripperSpec(
            b.name,
            b.description,
            b.source,
            b.stroke_m,
            b.grip_force_range_n,
            b.reference_gap_m,
            ceiling_a,
            calibration_currents_a,
            ceiling_a,
            on_arm=True,
        )
        self._hand: PickHand | None = None

    def squeeze_bench(
        self, pose: Mapping[str, float], speed: float, fidelity: str, seed: int, *, sensor_friction: float = 0.0
    ) -> SqueezeBench:
        """See :meth:`glbench.grippers.Gripper.squeeze_bench`."""
        gap = _pose(pose, "gap_m", self.spec.name)
        return baseline_squeeze_bench(self.cls, gap, speed, fidelity, seed, face_friction=sensor_friction)

    def reference_bench(self, fidelity: str, seed: int) -> SqueezeBench:
        """See :meth:`glbench.grippers.Gripper.reference_bench`."""
        return baseline_squeeze_bench(self.cls, self.spec.reference_gap_m, self.CALIBRATION_SPEED_M_S, fidelity, seed)

    def block_bench(self, pose: Mapping[str, float], speed: float, fidelity: str, seed: int) -> PullBench:
        """See :meth:`glbench.grippers.Gripper.block_bench`."""
        return baseline_block_bench(self.cls, _pose(pose, "size_m", self.spec.name), speed, fidelity, seed)

    def ring_bench(self, speed: float, fidelity: str, seed: int) -> RingBench:
        """See :meth:`glbench.grippers.Gripper.ring_bench`."""
        return baseline_ring_bench(self.cls, speed, fidelity, seed)

    def cylinder_bench(
        self, theta1_deg: float, speed_rpm: float, fidelity: str, seed: int, *, sides: int = 0
    ) -> PullBench:
        """A parallel gripper does not wrap.

        Raises:
            ParameterError: always.
        """
        raise ParameterError("grasp", f"{self.spec.name} makes parallel grasps only")

    def pick_hand(self) -> PickHand:
        """See :meth:`glbench.grippers.Gripper.pick_hand`: the hand bolted to the flange
        (:class:`glbench.trials.pick.JawOnArm`).
        """
        if self._hand is None:
            from glbench.trials.pick import JawOnArm

            self._hand = JawOnArm(self.cls, self.spec.full_current_a)
        return self._hand


def slide_gripper(path: str | Path) -> BaselineOnBench:
    """A parallel jaw from a URDF and a TOML spec (:mod:`glbench.sim.slide_gripper`),
    ready to register (:func:`glbench.grippers.register_gripper`).

    Raises:
        ParameterError: naming the spec's offending field.
    """
    from glbench.sim.slide_gripper import load_slide_gripper_config, slide_gripper_class

    config = load_slide_gripper_config(path)
    return BaselineOnBench(slide_gripper_class(config), config.ceiling_a, config.calibration_currents_a)


GL_ROBOT = GLRobotOnBench()
"""GL-Robot (both fidelities: the set-ups build the fidelity they are given)."""
# ceilings: the drives' full settings (1.2 A → 235 N; 2 A → 140 N)
ROBOTIQ_2F85_LIKE = BaselineOnBench(Robotiq2F85Like, 1.2, (0.2, 0.4, 0.6, 0.8, 1.0, 1.2))
"""The Robotiq-2F-85-like four-bar gripper."""
PARALLEL_JAW = BaselineOnBench(FrankaHand, 2.0, (0.25, 0.5, 1.0, 1.5, 2.0))
"""The Franka Hand as a parallel jaw."""
