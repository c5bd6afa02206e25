"""Pulling a grasped object out of a gripper (Fig. 10-B, C; Tables VI–VII; Fig. 12): the
gripper grasps a test object with an entry's estimator and controller at a set force,
the object held by a fixture while the fingers close; the actuator stays powered ("we
enable the actuator to be active all the time while the gripper holds an object",
section IV-A-1); the fixture lets go, and a dynamometer on a screw slide pulls the
object radially (out of the hand, along the fingers) or axially (along the pads,
across the closing direction) until it slips. The largest reading before the slip is
the payload.

The test objects: a 3D-printed block pinched between the distal midpoints (k3 = L3/2)
at θ1 (GL-Robot's parallel grasp) or between a baseline's pads at a gap; a graded
cylinder of the mode-switch family, axis along the joint axes, wrapped by GL-Robot's
enveloping grasp after the fingers close from fully open.

Gravity is off on this bench: the objects weigh under 1 N against 50–250 N of grip and
pull, and with it off a floating object needs no holder before the fingers close.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from glbench.control import Controller
from glbench.driver.types import DriverReading
from glbench.mechanism.params import GraspMode
from glbench.sensing.base import Estimator, GraspSetup
from glbench.sim.baseline import BaselineGripper
from glbench.sim.fixtures import Holder
from glbench.sim.gl_robot import GLRobotBody
from glbench.sim.world import World, euler_quaternion, quaternion_product, rotation_matrix
from glbench.trials.loop import ControlLoop, DriveAtRest
from glbench.trials.squeeze import SENSOR_MOUNT, START_CLEARANCE_M, SqueezeBench

__all__ = [
    "BLOCK_FRICTION",
    "PULL_SOLVER_ITERATIONS",
    "TOUCH_CHECK_S",
    "GLPinch",
    "PullBench",
    "PullResult",
    "baseline_block_bench",
    "enveloping_bench",
    "gl_block_bench",
    "gl_cylinder_bench",
    "gl_pinch",
    "run_pull",
]

BLOCK_FRICTION = 0.31
"""The printed test blocks' friction against the pads, from the paper's parallel
pull-outs (Tables VI–VII): an axial pull runs along the joint axes, which loads no joint
of the linkage, so the block leaves when the two pads' friction 2·μ·N is spent; the
paper's axial payload is 0.621 of the set force, μ = 0.621 / 2 = 0.31. (The radial
pull runs along the fingers and loads the linkage: its ratio is a prediction, not an
input. The graded cylinders keep :data:`glbench.objects.family.FRICTION` = 0.5, the
friction the MS-LSTM was trained at.)"""
BLOCK_DENSITY_KG_M3 = 450.0
"""As the cylinder family: FDM-printed PLA at ~30 % infill."""
HOOK_KG = 0.25
"""The dynamometer's hook and threaded rod, fixed to the object ("the object is firmly
attached to the dynamometer", section IV-A-1-b): a push–pull gauge's hook assembly
(designed). Part of the pulled body: without it the 27 g printed block spins between the
closing pads (the solver resolves its contact onset badly) and jams diagonally."""
BLOCK_DEPTH_M = 0.060
"""The block along the pads' width (three times GL-Robot's 20 mm pad)."""
BLOCK_HEIGHT_M = 0.020
"""The block along the fingers: half the 40 mm distal phalanx, centred on its midpoint."""
START_BEFORE_SWITCH_DEG = 3.0
"""The enveloping pull starts 3° of θ1 before the cylinder's switch angle."""
RELEASE_S = 1.0
"""After the fixture lets go, the grasp alone holds the object this long before the pull
(an enveloped cylinder reseats within ~0.5 s: the proximal contact pushes it out until
the distal or intermediate phalanges catch it)."""
HELD_SPEED_M_S = 0.005
HELD_WINDOW_S = 0.2
"""An object still moving faster than 5 mm/s over the release's last 0.2 s is not held:
payload 0 (an ejected cylinder leaves at ~20 mm/s; a held block creeps under 1 mm/s,
a little more under a 600 N pinch at 200 solver iterations)."""
TOUCH_CHECK_S = 0.01
"""How often the grasp phase looks for a contact (ground truth, for the outcome only)."""
PULL_SOLVER_ITERATIONS = 200
"""Static friction under a slow pull needs ≥ 200 solver iterations: at 50 the held object
creeps and slips 16–76 % early (measured, ``tests/test_instruments.py``)."""


@dataclass
class PullBench:
    """A gripper holding a test object, ready to pull.

    Attributes:
        squeeze: the rig and what the estimator is told (the object body is ``rig.obj``).
        obj: the test object.
        T_hand_to_world: the gripper's pose.
        radial_hand: the radial pull direction (out of the hand), hand frame.
        axial_hand: the axial pull direction, hand frame.
        normal_force_n: the grip's normal force now (ground truth, mean over the fingers).
        mode: the grasp mode now (ground truth: parallel or enveloping).
    """

    squeeze: SqueezeBench
    obj: int
    T_hand_to_world: tuple[tuple[float, float, float], tuple[float, float, float, float]]
    radial_hand: tuple[float, float, float]
    axial_hand: tuple[float, float, float]
    normal_force_n: Callable[[], float]
    mode: Callable[[], GraspMode]


def _settings(fidelity: str) -> object:
    from glbench.sim.settings import settings_for

    s = settings_for(fidelity)
    return s.with_(gravity_m_s2=0.0, solver_iterations=max(s.solver_iterations, PULL_SOLVER_ITERATIONS))


def _box(
    world: World, size_m: tuple[float, float, float], centre_world: np.ndarray, orn: tuple, friction_scale: float = 1.0
) -> int:
    """A printed test block with the dynamometer's hook, its friction scaled by ``friction_scale``."""
    half = (0.5 * size_m[0], 0.5 * size_m[1], 0.5 * size_m[2])
    mass = BLOCK_DENSITY_KG_M3 * size_m[0] * size_m[1] * size_m[2] + HOOK_KG
    centre = (float(centre_world[0]), float(centre_world[1]), float(centre_world[2]))
    return world.add_box(half, centre, orientation_xyzw=orn, mass_kg=mass, friction=BLOCK_FRICTION * friction_scale)


@dataclass(frozen=True)
class GLPinch:
    """GL-Robot mounted sideways (:data:`glbench.sim.agreement.SIDEWAYS`) 1.5° of θ1 open
    of a parallel pinch at θ1, and where that pinch's distal midpoints are.

    Attributes:
        robot: GL-Robot in the world.
        start_theta1_rad: θ1 it starts at.
        gap_m: the gap between the distal midpoints at the pinch.
        centre_world_m: the point midway between them, world frame.
        rotation: the mount's rotation matrix (hand → world).
    """

    robot: GLRobotBody
    start_theta1_rad: float
    gap_m: float
    centre_world_m: np.ndarray
    rotation: np.ndarray


def gl_pinch(world: World, fidelity: str, theta1_rad: float, open_deg: float = 1.5) -> GLPinch:
    """Put GL-Robot in ``world`` for a parallel pinch at ``theta1_rad``, starting
    ``open_deg`` of θ1 open (see :class:`GLPinch`).
    """
    from glbench.mechanism import DEFAULT_PARAMS as P
    from glbench.sim.agreement import SIDEWAYS, robot_class
    from glbench.sim.fixtures import pad_point_hand

    start = theta1_rad - math.radians(open_deg)
    robot = robot_class(fidelity)(
        world, P, T_flange_to_world=SIDEWAYS, theta=(start, P.alpha_parallel_rad - start, 0.0)
    )
    mid = pad_point_hand(P, (theta1_rad, P.alpha_parallel_rad - theta1_rad, 0.0), 3, 0.5 * P.l3_m)
    pos, orn = SIDEWAYS
    rot = rotation_matrix(orn)
    centre = np.array(pos) + rot @ np.array([0.0, 0.0, mid[2]])
    return GLPinch(robot, start, 2.0 * float(mid[0]), centre, rot)


def gl_block_bench(
    theta1_deg: float, speed_rpm: float, fidelity: str, seed: int, *, open_deg: float = 1.5, friction_scale: float = 1.0
) -> PullBench:
    """GL-Robot pinching a block between its distal midpoints at θ1 (parallel grasp),
    from ``open_deg`` of θ1 open; the block's friction scaled by ``friction_scale``.
    """
    from glbench.sim.agreement import SIDEWAYS
    from glbench.sim.rig import GripperRig

    world = World(_settings(fidelity), seed=seed, table=False)  # type: ignore[arg-type]
    pinch = gl_pinch(world, fidelity, math.radians(theta1_deg), open_deg)
    gap = pinch.gap_m
    obj = _box(world, (gap, BLOCK_DEPTH_M, BLOCK_HEIGHT_M), pinch.centre_world_m, SIDEWAYS[1], friction_scale)
    return _gl_bench(world, pinch.robot, obj, gap, pinch.start_theta1_rad, speed_rpm, seed, GripperRig)


def gl_cylinder_bench(
    cylinder: str,
    speed_rpm: float,
    fidelity: str,
    seed: int,
    *,
    start_before_deg: float = START_BEFORE_SWITCH_DEG,
    radial_offset_m: float = 0.0,
    friction_scale: float = 1.0,
    mass_scale: float = 1.0,
    sides: int = 0,
) -> PullBench:
    """GL-Robot closing on a graded cylinder of the object set (its
    radius, length, mass and friction; a primitive cylinder), axis along the joint axes
    at its placement's height (``spec.mode_switch.center_height_m``): an
    enveloping grasp. ``sides`` > 0 puts the regular prism of that many sides inscribed in
    it there instead (:func:`glbench.objects.family.prism_section`: a corner at each side
    across the closing direction, the mass scaled by the section's area).

    The keywords perturb the set-up (the sensing dataset's domain randomisation): the
    fingers start ``start_before_deg`` of θ1 before the model's switch angle; the
    cylinder sits ``radial_offset_m`` further out along the fingers; its friction and
    mass are scaled.
    """
    from glbench.description.gl_robot import BODY
    from glbench.errors import ParameterError
    from glbench.mechanism import DEFAULT_PARAMS as P
    from glbench.objects import object_set
    from glbench.objects.family import section_area_ratio
    from glbench.sim.agreement import SIDEWAYS, robot_class
    from glbench.sim.instruments import CylinderDynamometer
    from glbench.sim.rig import GripperRig

    spec = object_set().spec(cylinder)
    radius, length = 0.5 * spec.size_m[0], spec.size_m[2]
    world = World(_settings(fidelity), seed=seed, table=False)  # type: ignore[arg-type]
    if spec.mode_switch is None:
        raise ParameterError("cylinder", f"{cylinder!r} is not a graded cylinder of the mode-switch family")
    # parallel mode until 3° before the switch (closing from fully open at 60 rpm would
    # take 10 s of nut travel to reach a 40° switch)
    t0 = max(P.theta1_min_rad, spec.mode_switch.theta1_rad - math.radians(start_before_deg))
    robot = robot_class(fidelity)(world, P, T_flange_to_world=SIDEWAYS, theta=(t0, P.alpha_parallel_rad - t0, 0.0))
    pos, orn = SIDEWAYS
    rot = rotation_matrix(orn)
    centre = np.array(pos) + rot @ np.array(
        [0.0, 0.0, BODY.palm_height_m + spec.mode_switch.center_height_m + radial_offset_m]
    )
    # a primitive's axis is its local z: turned onto the hand's y (the joint axes)
    axis_orn = quaternion_product(orn, euler_quaternion((0.5 * math.pi, 0.0, 0.0)))
    where = (float(centre[0]), float(centre[1]), float(centre[2]))
    mass = spec.mass_kg * section_area_ratio(sides) * mass_scale + HOOK_KG
    friction = spec.friction * friction_scale
    if sides:  # the prism's local x is the hand's x after the turn: a corner on each side
        obj = world.add_prism(sides, radius, length, where, orientation_xyzw=axis_orn, mass_kg=mass, friction=friction)
    else:
        obj = world.add_cylinder(radius, length, where, orientation_xyzw=axis_orn, mass_kg=mass, friction=friction)
    dynamometer = CylinderDynamometer(world, int(obj), robot.body, robot.link)
    # the set-up states the object's width and its material's friction (the spec's, not
    # the randomised draw)
    return _gl_bench(
        world, robot, int(obj), 2.0 * radius, t0, speed_rpm, seed, GripperRig, dynamometer.reading_n, spec.friction
    )


def _gl_bench(world, robot, obj, gap, start, speed_rpm, seed, rig_class, reading=None, friction=0.0) -> PullBench:  # type: ignore[no-untyped-def]
    """The squeeze and pull set-up; ``reading`` is the instrument's normal force (by
    default a finger's phalanges summed from the ground truth, the mean of the two);
    ``friction`` the object's friction against the pads as the set-up states it.
    """
    from glbench.driver import MotorDriver
    from glbench.sim.agreement import SIDEWAYS

    rig = rig_class(world, robot, MotorDriver(robot.params, seed=seed, noise=True), obj=obj)

    def normal() -> float:
        if reading is not None:
            return float(reading())
        truth = rig.truth()
        return 0.5 * truth.total_normal_n()

    def mode() -> GraspMode:
        return rig.truth().mode("r")

    bench = SqueezeBench(rig, GraspSetup(gap, start, friction), normal, speed_rpm)
    return PullBench(bench, obj, SIDEWAYS, (0.0, 0.0, 1.0), (0.0, 1.0, 0.0), normal, mode)


def enveloping_bench(
    theta1_deg: float,
    speed_rpm: float,
    fidelity: str,
    seed: int,
    *,
    gripper: str = "gl-robot",
    sides: int = 0,
) -> SqueezeBench:
    """``gripper`` (GL-Robot by default) about to wrap the graded cylinder that switches
    at ``theta1_deg``, or (``sides`` > 0) the regular prism inscribed in it, fixed on
    its mount (the multi-point set-up, Fig. 10-D); the sensor is the object's dynamometer
    (:class:`glbench.sim.instruments.CylinderDynamometer`: a finger's phalanges summed,
    the mean of the two fingers, at 0.1 N).
    """
    from glbench.grippers import gripper as find

    pull = find(gripper).cylinder_bench(theta1_deg, speed_rpm, fidelity, seed, sides=sides)
    Holder(pull.squeeze.rig.world, pull.obj)
    return pull.squeeze


def baseline_block_bench(
    cls: type[BaselineGripper], gap_m: float, speed_m_s: float, fidelity: str, seed: int
) -> PullBench:
    """Baseline ``cls`` pinching a block ``gap_m`` thick between its pads."""
    from glbench.sim.baseline import BaselineRig
    from glbench.trials.squeeze import open_baseline

    world = World(_settings(fidelity), seed=seed, table=False)  # type: ignore[arg-type]
    g = open_baseline(cls, world, gap_m, "block")
    closing = np.asarray(g.closing_axis_hand)
    axial = np.cross(closing, [0.0, 0.0, 1.0])
    size = [BLOCK_DEPTH_M, BLOCK_DEPTH_M, BLOCK_HEIGHT_M]
    size[int(np.argmax(np.abs(closing)))] = gap_m
    pos, orn = SENSOR_MOUNT
    obj = _box(world, (size[0], size[1], size[2]), np.array(pos) + g.pad_centre_hand(gap_m), orn)
    rig = BaselineRig(world, g, seed=seed, obj=obj)
    speed_rpm = g.motor_rpm_for_gap_rate(speed_m_s, gap_m + 2.0 * START_CLEARANCE_M)

    def normal() -> float:
        pads = rig.pad_normal_n()
        return sum(pads) / len(pads)

    bench = SqueezeBench(rig, GraspSetup(gap_m), normal, speed_rpm)
    radial = (0.0, 0.0, 1.0)
    return PullBench(bench, obj, SENSOR_MOUNT, radial, tuple(float(a) for a in axial), normal, lambda: "parallel")  # type: ignore[arg-type]


@dataclass(frozen=True)
class PullResult:
    """One pull-out.

    Attributes:
        normal_force_n: the grip's normal force just before the pull (ground truth), the
            mean over the release's last :data:`HELD_WINDOW_S` [N]: the solver's contact
            force on a held block swings from step to step (the CHANGELOG gives how far),
            so one step is no reading.
        estimated_force_n: the estimator's force over the same window [N].
        mode: the grasp mode then (ground truth).
        payload_n: the dynamometer's largest reading before the slip [N] (the cap if it
            did not slip).
        slipped: whether the object slipped before the cap.
        touched: whether the grasp ever pressed on the object before the fixture let go
            (ground truth, read every :data:`TOUCH_CHECK_S`).
        grasp_time_s: how long the grasp closed before the fixture let go [s] (simulated).
    """

    normal_force_n: float
    estimated_force_n: float
    mode: GraspMode
    payload_n: float
    slipped: bool
    touched: bool
    grasp_time_s: float


def run_pull(
    bench: PullBench,
    estimator: Estimator,
    controller: Controller,
    direction: str,
    *,
    grasp_s: float,
    rate_m_s: float,
    cap_n: float,
) -> PullResult:
    """Grasp until the drive has come to rest (:class:`DriveAtRest`), for at most
    ``grasp_s`` [s], then pull along ``direction`` (``radial`` or ``axial``)
    at ``rate_m_s`` until the object slips or the reading reaches ``cap_n``; the
    controller keeps running throughout.
    """
    from glbench.sim.instruments import Dynamometer

    rig = bench.squeeze.rig
    world = rig.world
    loop = ControlLoop(rig, estimator, controller)
    holder = Holder(world, bench.obj)
    check_every = max(1, round(TOUCH_CHECK_S / loop.dt_s))
    touched, ticks = False, 0

    def touch(_: DriverReading) -> None:  # ground truth, for the outcome only
        nonlocal touched, ticks
        ticks += 1
        if not touched and ticks % check_every == 0:
            touched = bench.normal_force_n() > 0.0

    loop.observers.append(touch)
    grasp_time_s = loop.run(grasp_s, until=DriveAtRest(loop)) * loop.dt_s  # closed once the drive rests
    loop.observers.remove(touch)
    # the fixture lets go; the grasp alone must hold the object (it may reseat) for
    # RELEASE_S, and be at rest, before the pull
    holder.release()
    n_release = loop.steps(RELEASE_S)
    n_check = loop.steps(HELD_WINDOW_S)
    before = np.zeros(3)
    normal = estimate = 0.0  # their means over the release's last HELD_WINDOW_S
    for i in range(n_release):
        if i == n_release - n_check:
            before = world.base_pose(bench.obj)[0]
        loop.tick()
        if i >= n_release - n_check:
            normal += bench.normal_force_n() / n_check
            estimate += (loop.estimate.force_n if loop.estimate is not None else 0.0) / n_check
    mode = bench.mode()
    after = world.base_pose(bench.obj)[0]
    if float(np.linalg.norm(after - before)) > HELD_SPEED_M_S * HELD_WINDOW_S or normal <= 0.0:
        return PullResult(normal, estimate, mode, 0.0, True, touched, grasp_time_s)
    pos, orn = bench.T_hand_to_world
    d_hand = bench.radial_hand if direction == "radial" else bench.axial_hand
    gauge = Dynamometer(world, bench.obj, rotation_matrix(orn) @ np.asarray(d_hand), lambda: pos, rate_m_s=rate_m_s)
    loop.before_step.append(gauge.before_step)
    # the stretch the cap needs, at the carriage's rate, and as long again for the slip
    for _ in range(round(2.0 * cap_n / gauge.k / rate_m_s / loop.dt_s) + 1):
        loop.tick()
        if gauge.slipped or gauge.max_reading_n >= cap_n:
            break
    slipped = gauge.slip_force_n is not None and gauge.slip_force_n < cap_n
    payload = gauge.slip_force_n if slipped and gauge.slip_force_n is not None else min(gauge.max_reading_n, cap_n)
    return PullResult(normal, estimate, mode, payload, slipped, True, grasp_time_s)
