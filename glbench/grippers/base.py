"""The gripper abstraction: what a gripper is to the benchmark — its spec
(:class:`GripperSpec`) and the set-ups it takes part in (:class:`Gripper`: the force
sensor, a block to pull, the elastic ring, a cylinder to wrap) — and the registry every
kind, the entries and the calibration look grippers up in. Nothing outside a gripper's
own code branches on its name: a kind reads the spec (its poses, its grasp modes) and
asks the gripper for the set-up.

The built-in grippers (GL-Robot at both fidelities, the Robotiq-2F-85-like four-bar, the
parallel jaw) are registered by import path and loaded on first use, so that listing
them loads no physics; a plugin registers its own (:func:`register_gripper`, or the
``glbench.grippers`` entry-point group).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal, Protocol

if TYPE_CHECKING:
    from glbench.trials.pick import PickHand
    from glbench.trials.pull import PullBench
    from glbench.trials.ring import RingBench
    from glbench.trials.squeeze import SqueezeBench

__all__ = ["Grasp", "Gripper", "GripperSpec", "PoseBy"]

PoseBy = Literal["theta1", "gap"]
Grasp = Literal["parallel", "enveloping"]


@dataclass(frozen=True)
class GripperSpec:
    """What the kinds, the entries and the calibration need to know of a gripper.

    Attributes:
        name: registry name.
        description: one line.
        source: where its figures come from.
        stroke_m: the largest pad gap [m].
        grip_force_range_n: the grip force range it is specified for [N].
        reference_gap_m: the gap its ``current-linear`` line is calibrated at [m].
        ceiling_a: the current limit a force-feedback close runs under [A].
        calibration_currents_a: the currents of its calibration [A].
        full_current_a: the drive's full (rated continuous) current, at which its largest
            grasp force is measured [A].
        reference_estimator: the estimator of the gripper's reference entry
            (``<gripper>/<reference_estimator>/current-limit``), which runs the kinds that
            measure the gripper rather than its sensing (``max-force``, ``mode-switch``).
        poses_by: how a task states the pose of this gripper's parallel grasps:
            ``"theta1"`` — by the proximal angle θ1 [deg] (GL-Robot, the paper's poses),
            its closing speed in motor rpm (a task's ``speed_rpm``); ``"gap"`` — by the
            gap between the pads [m], its speed as the gap's rate [m/s] (a task's
            ``baseline_speed_m_s``).
        grasps: the grasp modes it makes: ``parallel``, and ``enveloping`` for a gripper
            that wraps an object (and switches mode as it does: ``mode-switch``).
        on_arm: whether the pick-and-lift mounts it on the arms (:meth:`Gripper.pick_hand`).
        cost_factor: its trials' wall time against GL-Robot's (the runner's scheduling
            only: the longest trials go first).
    """

    name: str
    description: str
    source: str
    stroke_m: float
    grip_force_range_n: tuple[float, float]
    reference_gap_m: float
    ceiling_a: float
    calibration_currents_a: tuple[float, ...]
    full_current_a: float
    reference_estimator: str = "current-linear"
    poses_by: PoseBy = "gap"
    grasps: tuple[Grasp, ...] = ("parallel",)
    on_arm: bool = False
    cost_factor: float = 0.5

    def speed(self, params: Mapping[str, Any]) -> float:
        """The closing speed a task's ``params`` give this gripper (rpm or m/s, as
        :attr:`poses_by` says).
        """
        return float(params["speed_rpm"] if self.poses_by == "theta1" else params["baseline_speed_m_s"])


class Gripper(Protocol):
    """A gripper in the benchmark's set-ups. Each method builds a fresh world with the
    gripper and the set-up's instrument or object, and returns the bench the protocol
    runs (:mod:`glbench.trials`); ``pose`` is a point's pose, ``{"theta1_deg": …}`` or
    ``{"gap_m": …}``/``{"size_m": …}`` as :attr:`GripperSpec.poses_by` says, ``speed``
    the closing speed in its unit. A gripper implements the rig protocol through the rig
    its benches hold (:class:`glbench.trials.loop.Rig`).
    """

    spec: GripperSpec

    def squeeze_bench(
        self, pose: Mapping[str, float], speed: float, fidelity: str, seed: int, *, sensor_friction: float = 0.0
    ) -> SqueezeBench:
        """The force sensor between the pads at ``pose`` (Fig. 10-A), its faces frictionless
        or with Coulomb friction ``sensor_friction`` against the pads.
        """
        ...

    def reference_bench(self, fidelity: str, seed: int) -> SqueezeBench:
        """The force sensor at the spec's reference gap, at the gripper's calibration
        speed (``current-linear``'s calibration).
        """
        ...

    def block_bench(self, pose: Mapping[str, float], speed: float, fidelity: str, seed: int) -> PullBench:
        """A printed block pinched at ``pose``, ready to pull (Fig. 10-B, C)."""
        ...

    def ring_bench(self, speed: float, fidelity: str, seed: int) -> RingBench:
        """The elastic ring between the pads (Figs. 14, 16)."""
        ...

    def cylinder_bench(
        self, theta1_deg: float, speed_rpm: float, fidelity: str, seed: int, *, sides: int = 0
    ) -> PullBench:
        """The graded cylinder that switches at ``theta1_deg``, or (``sides`` > 0) the
        regular prism inscribed in it (:func:`glbench.objects.family.prism_section`), to
        wrap (only for a gripper whose :attr:`GripperSpec.grasps` include ``enveloping``).
        """
        ...

    def pick_hand(self) -> PickHand:
        """The gripper on an arm, for the pick-and-lift (only for a gripper whose
        :attr:`GripperSpec.on_arm` is set).
        """
        ...
