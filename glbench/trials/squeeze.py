"""Squeezing the force sensor, for any gripper of the registry: the set-up (Fig. 10-A for
GL-Robot — the sensor's centre at the distal midpoints when θ1 reaches the mount's
angle; a sensor block between the pads at a stated gap for the baselines) and the
control loop that runs an entry's estimator and controller on it.

The squeeze runs on :class:`~glbench.trials.loop.ControlLoop`; the force sensor's
reading (ground truth) is recorded for scoring only.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from glbench.control import Controller
from glbench.sensing.base import Estimator, GraspSetup
from glbench.sim.baseline import BaselineGripper
from glbench.sim.world import World
from glbench.trials.loop import ControlLoop, DriveAtRest, Rig

__all__ = [
    "SENSOR_MOUNT",
    "SqueezeBench",
    "SqueezeResult",
    "baseline_squeeze_bench",
    "gl_robot_squeeze_bench",
    "open_baseline",
    "run_squeeze",
    "squeeze_bench",
]

SENSOR_MOUNT = ((0.0, 0.0, 0.3), (0.0, 0.0, 0.0, 1.0))
"""A baseline's pose on the sensor bench: fingers up, closing axis horizontal, so gravity
loads neither the slide nor the finger joints along the closing direction."""
START_CLEARANCE_M = 0.002
"""A baseline starts 2 mm a side open of the sensor (GL-Robot starts 1.5° of θ1 open)."""


@dataclass
class SqueezeBench:
    """One squeeze's set-up.

    Attributes:
        rig: the gripper, its driver and the sensor, stepped together.
        setup: what the set-up tells the estimator (the gap the sensor is met at).
        sensor_force_n: the force sensor's reading now — ground truth, for scoring and
            the oracle only.
        speed_rpm: the motor speed of the task's closing speed.
    """

    rig: Rig
    setup: GraspSetup
    sensor_force_n: Callable[[], float]
    speed_rpm: float


def squeeze_bench(
    gripper: str,
    *,
    theta1_deg: float | None,
    gap_m: float | None,
    speed: float,
    fidelity: str,
    seed: int,
    sensor_friction: float = 0.0,
) -> SqueezeBench:
    """The force-sensor set-up for registered ``gripper`` (:func:`glbench.grippers.gripper`):
    at θ1 = ``theta1_deg`` or at ``gap_m``, as its spec poses it, closing at ``speed``
    (rpm or m/s); the sensor's faces frictionless or with friction ``sensor_friction``.
    """
    from glbench.grippers import gripper as find

    g = find(gripper)
    pose = {"theta1_deg": theta1_deg} if g.spec.poses_by == "theta1" else {"gap_m": gap_m}
    if None in pose.values():
        from glbench.errors import ParameterError

        raise ParameterError(next(iter(pose)), f"{gripper!r} states its squeeze pose by {next(iter(pose))}")
    return g.squeeze_bench(pose, speed, fidelity, seed, sensor_friction=sensor_friction)  # type: ignore[arg-type]


def gl_robot_squeeze_bench(
    theta1_deg: float,
    speed_rpm: float,
    fidelity: str,
    seed: int,
    *,
    open_deg: float = 1.5,
    face_friction: float = 0.0,
) -> SqueezeBench:
    """GL-Robot on the force sensor whose centre meets the distal midpoints at θ1 (Fig. 10-A),
    the fingers starting ``open_deg`` of θ1 open of it; the sensor's faces frictionless
    (the bench's) or with friction ``face_friction`` (the sensing dataset's pinches, the
    friction benches), which the set-up states.
    """
    from glbench.mechanism.workspace import parallel_gap
    from glbench.sim.agreement import pinch_rig
    from glbench.sim.instruments import ForceSensor, quantise

    rig = pinch_rig(
        theta1_deg, fidelity=fidelity, seed=seed, noise=True, friction=face_friction, start_offset_deg=open_deg
    )
    assert rig.obj is not None
    gap = float(parallel_gap(rig.robot.params, math.radians(theta1_deg)))

    def force() -> float:
        # the sensor squeezed between the fingers reads the force each puts on it
        truth = rig.truth()
        mean = 0.5 * sum(truth.contacts[f]["distal"].normal_n for f in ("r", "l"))
        return quantise(mean, ForceSensor.RESOLUTION_N)

    start = max(rig.robot.params.theta1_min_rad, math.radians(theta1_deg - open_deg))  # pinch_rig's start
    # the set-up states the face's friction, as a researcher who measured it would
    return SqueezeBench(rig, GraspSetup(gap, start, face_friction), force, speed_rpm)


def open_baseline(cls: type[BaselineGripper], world: World, object_gap_m: float, what: str) -> BaselineGripper:
    """Baseline ``cls`` at :data:`SENSOR_MOUNT` in ``world``, its pads
    :data:`START_CLEARANCE_M` a side open of an object ``object_gap_m`` wide.

    Raises:
        ParameterError: if the object does not fit the gripper's stroke (``what`` names it).
    """
    from glbench.errors import ParameterError

    name = cls.spec.name
    start_gap = object_gap_m + 2.0 * START_CLEARANCE_M
    if not 0.0 < start_gap <= cls.spec.stroke_m:
        stroke_mm = cls.spec.stroke_m * 1e3
        raise ParameterError(
            "gap_m", f"{name}: a {object_gap_m * 1e3:g} mm {what} does not fit its {stroke_mm:g} mm stroke"
        )
    return cls(world, SENSOR_MOUNT, start_gap)  # type: ignore[call-arg]


def baseline_squeeze_bench(
    cls: type[BaselineGripper], gap_m: float, speed_m_s: float, fidelity: str, seed: int, *, face_friction: float = 0.0
) -> SqueezeBench:
    """Baseline ``cls`` on a sensor block ``gap_m`` thick between its pads, its faces
    frictionless or with friction ``face_friction``.
    """
    from glbench.sim.baseline import BaselineRig
    from glbench.sim.fixtures import SensorBlock
    from glbench.sim.instruments import ForceSensor, quantise
    from glbench.sim.settings import settings_for

    world = World(settings_for(fidelity), seed=seed, table=False)
    gripper = open_baseline(cls, world, gap_m, "sensor")
    block = SensorBlock(
        world, SENSOR_MOUNT, gripper.pad_centre_hand(gap_m), gripper.closing_axis_hand, gap_m, friction=face_friction
    )
    rig = BaselineRig(world, gripper, seed=seed, obj=block.body, actors=[block])
    speed_rpm = gripper.motor_rpm_for_gap_rate(speed_m_s, gap_m + 2.0 * START_CLEARANCE_M)

    def force() -> float:
        pads = rig.pad_normal_n()
        return quantise(sum(pads) / len(pads), ForceSensor.RESOLUTION_N)

    return SqueezeBench(rig, GraspSetup(gap_m, friction=face_friction), force, speed_rpm)


@dataclass(frozen=True)
class SqueezeResult:
    """What one squeeze measured, averaged over its last ``average_s``.

    Attributes:
        measured_force_n: the force sensor's reading [N] (ground truth).
        estimated_force_n: the estimator's force [N].
        current_a: the driver's current reading [A].
    """

    measured_force_n: float
    estimated_force_n: float
    current_a: float


def run_squeeze(
    bench: SqueezeBench,
    estimator: Estimator,
    controller: Controller,
    settle_s: float,
    average_s: float,
    *,
    until_rest: bool = False,
) -> SqueezeResult:
    """Run the control loop for ``settle_s`` [s]; average the last ``average_s``.

    With ``until_rest`` the squeeze ends ``average_s`` after the drive has come to rest
    (:class:`~glbench.trials.loop.DriveAtRest`: the grasp has closed and the motor holds
    or stalls), averaged over that stretch, and runs ``settle_s`` at most.
    """
    loop = ControlLoop(bench.rig, estimator, controller)
    n_total = max(1, loop.steps(settle_s))
    n_average = min(n_total, max(1, loop.steps(average_s)))
    loop.run((n_total - n_average) * loop.dt_s, DriveAtRest(loop) if until_rest else None)
    sums = [0.0, 0.0, 0.0]
    for _ in range(n_average):
        reading = loop.tick()
        assert loop.estimate is not None
        sums[0] += bench.sensor_force_n()
        sums[1] += loop.estimate.force_n
        sums[2] += reading.current_a
    return SqueezeResult(*(s / n_average for s in sums))
