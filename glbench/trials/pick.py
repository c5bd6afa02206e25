"""Pick-and-lift of an object of the set by a gripper on an arm, from a canonical grasp.

The protocol is the same for every gripper; what differs is said by the gripper's
:class:`PickHand` — how it plans a grasp, how it goes on the arm, how it closes.
GL-Robot (:class:`GLRobotHand`) is part of the arm's URDF; a baseline gripper
(:class:`JawOnArm`) is a body of its own, fixed to the flange, its pads' midpoint the
arm model's tcp. A parallel gripper pinches what GL-Robot wraps: an enveloping grasp's
section across its centre, if it fits the gripper's stroke (else ``too_wide``).
The grip runs the entry's estimator and controller (:class:`PickClose`).

GL-Robot's planner turns a grasp spec (a centre, a closing direction — turned by a yaw and
tilted, for pads flush with a sloping wall —, a mode) into a hand pose with no
per-object tuning: the material's extent on the closing line gives the width; the
mechanism model gives the θ1 at which parallel pads meet it, the pre-shape opening (the
width plus 12 mm a side) and the tcp that puts the distal pads' midpoints at the grasp
centre (keeping the fingertips above the table); an enveloping grasp puts the proximal
joints ``standoff_m`` beyond the centre, along the approach, with the hand fully open.
The grip force is set from the object's nominal mass and centre of mass
(:func:`grip_force_n`: 2.5 × what the pads' friction needs to carry the weight and its
moment about the grasp, 3–300 N); the model's current for that force is the ceiling of a
force-feedback close — for a fragile object also reading the closing current's fall
(light grips, which unload the springs-assisted screw before they load it). A baseline's
plan is a parallel pinch by the same rules (:meth:`JawOnArm.plan`). Before
anything moves, the arm's joint torques for the object's mass at the top of the lift are
checked against the arm's limits; an object it cannot carry is tried within its grasp's
free tilt and nearer the arm's base. Ground truth — contact forces, the object's pose —
is read for scoring only: the lift is measured where the hand holds the object, which
must be off the table, and its rotation in the grip is reported.
"""

from __future__ import annotations

import dataclasses
import math
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal, Protocol

import numpy as np
from numpy.typing import NDArray

from glbench.control import Controller, CurrentLimitClose, ForceFeedbackClose
from glbench.description.gl_robot import FINGERS
from glbench.driver import DriverCommand, DriverReading, MotorDriver
from glbench.errors import InvalidSimulation, KinematicsError, ParameterError
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.mechanism.kinematics import parallel_joints, parallel_nut_position
from glbench.mechanism.params import GraspMode
from glbench.mechanism.validation import parallel_theta1_range
from glbench.mechanism.workspace import parallel_gap
from glbench.objects.grasp import closing_interval, resting_com_m, resting_top_m
from glbench.objects.registry import ObjectSet, object_set
from glbench.objects.spec import GraspSpec
from glbench.robots.kinematics import ArmKinematics, FramePose, RigidTool
from glbench.sensing.base import Estimate, Estimator, GraspSetup
from glbench.sensing.dip import DipWatch
from glbench.sensing.model import GLRobotModel, theta1_for_gap
from glbench.sensing.ms_lstm import MSLSTMEstimator
from glbench.sim.agreement import current_for_force
from glbench.sim.arm import ArmSim
from glbench.sim.baseline import BaselineGripper, BaselineRig
from glbench.sim.gl_robot import PAD_TORSION_RADIUS_M, Pose
from glbench.sim.objects import load_object
from glbench.sim.rig import Actor, GripperRig
from glbench.sim.settings import settings_for
from glbench.sim.truth import TruthSample
from glbench.sim.world import World
from glbench.trials.loop import ControlLoop, Rig

__all__ = [
    "CONTROLLERS",
    "GLRobotHand",
    "GLRobotPreshape",
    "GraspPlan",
    "JawOnArm",
    "JawPreshape",
    "PickClose",
    "PickHand",
    "PickOutcome",
    "PickResult",
    "PickTick",
    "default_close",
    "grip_force_n",
    "plan_grasp",
    "run_pick",
    "squeeze_n",
]

CONTROLLERS = ("current-limit", "force-feedback")
"""GL-Robot's default closes (:func:`default_close`): the planner's current limit on the
``model`` estimator, or force feedback on its sensorless ``ms-lstm`` estimate."""
PickOutcome = Literal[
    "lifted",
    "no_contact",
    "slipped_in_lift",
    "dropped_in_hold",
    "dropped_in_shake",
    "crushed",
    "arm_overload",
    "too_wide",
    "invalid_simulation",
]
"""How a pick ends: ``lifted`` or a named failure (``too_wide``: the grasp's width is
beyond the gripper's stroke, so it was not tried)."""

PRESHAPE_MARGIN_M = 0.012
"""Opening beyond the object's width on each side before closing."""
TIP_CLEARANCE_M = 0.002
"""Fingertips stay this far above the table, or 30 % of a thin object's height, but
never closer than :data:`MIN_TIP_CLEARANCE_M`."""
MIN_TIP_CLEARANCE_M = 0.0003
"""The arm's positioning (tracking error ~0.1 mm): the fingertips cannot be placed
closer to the table than 0.3 mm — which is why a sheet of paper cannot be pinched."""
FORCE_SAFETY = 2.5
FORCE_RANGE_N = (3.0, 300.0)
FAST_RPM = 1500.0
"""Pre-closing speed (25 mm/s of nut travel) to :data:`FAST_STOP_M` a side short of
the object."""
FAST_STOP_M = 0.004
"""Where the fast move stops, a side short of the object's width by the model: the
position loop's overshoot at 1500 rpm (~0.5 mm of gap) plus the model-to-simulation
gap error (it was ~1 mm a side while the objects' hulls carried PyBullet's hull margin
unshrunk) — a 1 mm stop touched a 44 mm egg at speed and locked 25 N into the
self-locking screw."""
FAST_CURRENT_A = 1.0
"""Current limit of the fast move: 4.5× the free-closing current (0.22 A), and at most
43–90 N a finger by the model for θ1 75°–40° (``current_for_force``) should a contact
come early."""
SPEED_RPM = 60.0
"""The last millimetre at the paper's 60 rpm: the rotor's kinetic energy, which the
self-locking screw turns into grip force on impact, is (60/600)² = 1 % of that at
600 rpm (at 600 rpm a 0.35 A close still reached 300–500 N)."""
MIN_CURRENT_A = 0.35
"""Current floor: above the free-closing current (0.22 ± 0.036 A measured at 60 rpm)."""
FRAGILE_SPEED_RPM = 15.0
"""A fragile object's last millimetre, under force feedback: the current's fall is read
over a 40 ms window (:data:`glbench.sensing.dip.WINDOW_S`), half of it late, and the
squeeze builds meanwhile with the pads' speed — ~27 N/s on the 10 N/mm crisp at 15 rpm,
0.55 N in 20 ms. At 30 rpm (55 N/s) over a 20 ms window, whose noise is 0.7 N on the
falling slope, a close stopped before the pads touched."""
LIFT_M = 0.10
LIFT_STEP_M = 0.002
"""The lift's waypoints, 2 mm apart and 10 ms each, the set-points interpolated between
them at every tick (:func:`_follow`): 0.2 m/s. (A quarter of that speed turned the
hammer and the adjustable wrench in the grip as far, before the pads' torsional
friction: the turning was not the lift's start and stop.)"""
HOLD_S = 1.0
CARRY_DISTANCES_M = (0.40, 0.35, 0.30)
"""Where an object the arm cannot carry from the origin stands instead: this far from
the arm's base, nearest the origin first — as one sets a heavy object nearer the arm
(the payload's moment about the shoulder falls with the distance; 0.30 m keeps the
hand clear of the base)."""
TILT_STEP_DEG = 5.0
"""The step of the search over a grasp's free tilt."""
SHAKE_STEP_M = 0.002
"""The shake's waypoints, 2 mm apart and 10 ms each (interpolated as the lift's): the hand
moves at 0.2 m/s and turns back at once — a brisk shake."""


def grip_force_n(
    mass_kg: float,
    mu: float,
    width_m: float,
    com_offset_m: tuple[float, float] = (0.0, 0.0),
    tilt_rad: float = 0.0,
    *,
    torsion_radius_m: float = PAD_TORSION_RADIUS_M,
    force_range_n: tuple[float, float] = FORCE_RANGE_N,
) -> float:
    """The pads' normal force [N] a parallel pinch of ``width_m`` needs to hold an object
    of ``mass_kg`` by Coulomb friction ``mu``, its centre of mass ``com_offset_m`` (along
    the closing direction, across it [m]) from the pinch, the hand tilted ``tilt_rad``,
    times :data:`FORCE_SAFETY`, within ``force_range_n`` (GL-Robot's
    :data:`FORCE_RANGE_N` by default).

    Each pad's friction carries half the weight; a centre of mass along the closing
    direction hangs a moment m·g·d∥ on the pads' opposed friction, w apart (a pad's share
    grows by m·g·d∥/w); one across it, a moment m·g·d⊥ about the closing axis on the two
    patches' torsional friction, 2·μ·N·r (``torsion_radius_m``, GL-Robot's
    :data:`~glbench.sim.gl_robot.PAD_TORSION_RADIUS_M` by default; point contacts,
    r = 0, carry none of it: the range's top then). The three shares of the friction
    limit are added (a sufficient bound). A tilted hand has the weight's component
    m·g·sin(tilt) along the closing direction, which unloads the upper pad by half of it:
    N = m·g/(2μ) · (1 + 2·|d∥|/w + |d⊥|/r) + m·g·|sin(tilt)|/2.
    """
    along, across = (abs(x) for x in com_offset_m)
    weight = mass_kg * 9.81
    if across > 0.0 and torsion_radius_m <= 0.0:
        return float(force_range_n[1])
    twist = across / torsion_radius_m if across > 0.0 else 0.0
    need = weight / (2.0 * mu) * (1.0 + 2.0 * along / width_m + twist)
    need += 0.5 * weight * abs(math.sin(tilt_rad))
    return float(np.clip(FORCE_SAFETY * need, *force_range_n))


@dataclass(frozen=True)
class GLRobotPreshape:
    """GL-Robot's fingers for a grasp: open at ``theta1_open_rad``; a parallel grasp's pads
    meet the object at ``theta1_contact_rad`` (``None``: an enveloping grasp, from fully
    open).
    """

    theta1_open_rad: float
    theta1_contact_rad: float | None


@dataclass(frozen=True)
class JawPreshape:
    """A parallel gripper's pads for a grasp: ``open_gap_m`` apart before closing."""

    open_gap_m: float


@dataclass(frozen=True)
class GraspPlan:
    """A hand pose and closing set-points for one grasp (world frame, object at the origin);
    ``held_m`` is where the hand will hold the object: the pads' midpoint of a parallel
    grasp, the enveloped section's centre. The hand closes along world x turned by
    ``yaw_rad`` and tilted ``tilt_rad`` (:attr:`GraspSpec.tilt_rad
    <glbench.objects.spec.GraspSpec.tilt_rad>`). ``current_limit_a`` is the hand's own
    model's current for ``force_n`` (the approach's, and the ceiling of a force-feedback
    close); ``preshape`` is the hand's own.
    """

    tcp_m: tuple[float, float, float]
    yaw_rad: float
    preshape: GLRobotPreshape | JawPreshape
    width_m: float
    force_n: float
    current_limit_a: float
    held_m: tuple[float, float, float]
    tilt_rad: float = 0.0
    friction: float = 0.0
    """The object's friction against the pads (its spec's), which the plan tells the
    estimator with the width."""


@dataclass(frozen=True)
class _PinchLine:
    """Where a parallel pinch meets an object: its width [m] along the closing line, the
    pads' midpoint (world [m]) and the grip force the friction needs [N].
    """

    width_m: float
    centre_m: np.ndarray
    force_n: float


def _pinch_line(
    objects: ObjectSet,
    name: str,
    grasp: GraspSpec,
    pad_half_m: float,
    max_gap_m: float,
    torsion_radius_m: float,
    force_range_n: tuple[float, float],
    palm_reach_m: float | None = None,
) -> _PinchLine:
    """A parallel pinch of ``grasp`` by pads ``2·pad_half_m`` long (along the approach)
    that open to ``max_gap_m``: the pads' lower ends clear the table, they meet the
    widest section over their length, and the grip force carries the weight and its
    moments (:func:`grip_force_n`). Given ``palm_reach_m`` (how far the pads' centre lies
    beyond the palm), an upright grasp's pads are raised until the palm clears the
    object's top by :data:`PALM_CLEARANCE_M`, while the pads still reach a pad's length
    down its side.
    """
    built = objects.built(name)
    spec = built.spec
    d = np.array(grasp.closing_direction)
    approach = np.array(grasp.approach_direction)
    cos_tilt, sin_tilt = math.cos(grasp.tilt_rad), abs(math.sin(grasp.tilt_rad))
    height = spec.size_m[2]
    clearance = max(MIN_TIP_CLEARANCE_M, min(TIP_CLEARANCE_M, 0.3 * height))
    # the pads' lower ends stay ``clearance`` above the table: half a pad along the
    # approach, and with a tilt the lower pad's side of the (nominal) width lower still
    width0 = 0.0
    if sin_tilt > 0.0:
        a0, b0 = closing_interval(built, grasp, 0.5 * max_gap_m)
        width0 = b0 - a0
    pad_level = max(float(grasp.center_m[2]), clearance + pad_half_m * cos_tilt + 0.5 * width0 * sin_tilt)
    if palm_reach_m is not None and sin_tilt == 0.0:
        top = resting_top_m(built, grasp.rest_pose)
        pad_level = max(pad_level, min(top + PALM_CLEARANCE_M - palm_reach_m, top - 2.0 * pad_half_m))
    # the pad meets the widest section over its length
    span = np.linspace(pad_level - pad_half_m * cos_tilt, pad_level + pad_half_m * cos_tilt, 9) - grasp.center_m[2]
    heights = (0.0, *(float(h) for h in span / cos_tilt))  # and the centre's own line
    a, b = closing_interval(built, grasp, 0.5 * max_gap_m, heights)
    width = b - a
    centre = np.asarray(grasp.center_m, dtype=float) + 0.5 * (a + b) * d
    # raised along the approach until the pads clear the table
    centre = centre - (pad_level - grasp.center_m[2]) / cos_tilt * approach
    centre[2] = pad_level + 0.5 * (a + b) * d[2]
    offset = resting_com_m(built, grasp.rest_pose) - centre
    across = np.cross(-approach, d)
    force = grip_force_n(
        spec.mass_kg, spec.friction, width, (float(offset @ d), float(offset @ across)), grasp.tilt_rad,
        torsion_radius_m=torsion_radius_m, force_range_n=force_range_n,
    )  # fmt: skip
    return _PinchLine(width, centre, force)


def plan_grasp(objects: ObjectSet, name: str, grasp: GraspSpec, params: GLRobotParams = DEFAULT_PARAMS) -> GraspPlan:
    """GL-Robot's plan of ``grasp`` of object ``name`` resting at the world origin."""
    built = objects.built(name)
    spec = built.spec
    lo_t1, _ = parallel_theta1_range(params)
    max_gap = float(parallel_gap(params, lo_t1))
    approach = np.array(grasp.approach_direction)
    reach = params.l1_m + params.l2_m + 0.5 * params.l3_m  # O1 → tcp along the approach
    if grasp.mode == "enveloping":
        assert grasp.standoff_m is not None
        a, b = closing_interval(built, grasp, 0.5 * max_gap, (0.0,))
        width = b - a
        centre = np.asarray(grasp.center_m, dtype=float) + 0.5 * (a + b) * np.array(grasp.closing_direction)
        tcp = centre + (reach - grasp.standoff_m) * approach
        preshape = GLRobotPreshape(lo_t1, None)
        # the phalanges wrap the section: the weight is what the friction carries
        force = grip_force_n(spec.mass_kg, spec.friction, width, tilt_rad=grasp.tilt_rad)
        current = current_for_force(50.0, force, params)
    else:
        line = _pinch_line(objects, name, grasp, 0.5 * params.l3_m, max_gap, PAD_TORSION_RADIUS_M, FORCE_RANGE_N)
        width, centre, force = line.width_m, line.centre_m, line.force_n
        t_contact = theta1_for_gap(params, width)
        preshape = GLRobotPreshape(theta1_for_gap(params, width + 2.0 * PRESHAPE_MARGIN_M), t_contact)
        tcp = centre + params.l1_m * (1.0 - math.sin(t_contact)) * approach
        current = current_for_force(math.degrees(t_contact), force, params)
    # the fingers must still close: the free-closing current is 0.22 ± 0.04 A at 60 rpm
    current = max(current, MIN_CURRENT_A)
    return GraspPlan(
        (float(tcp[0]), float(tcp[1]), float(tcp[2])), grasp.yaw_rad, preshape, width, force, current,
        (float(centre[0]), float(centre[1]), float(centre[2])), grasp.tilt_rad, spec.friction,
    )  # fmt: skip


@dataclass(frozen=True)
class PickTick:
    """One control tick of a pick, for an observer (:func:`run_pick`'s ``observe``).

    Attributes:
        reading: the driver's reading (time, current, encoder, velocity).
        estimate: the entry's estimator's latest estimate (``None`` while nothing
            estimates: the approach).
        truth: ground truth (per-phalanx contact forces, joint angles, object pose).
    """

    reading: DriverReading
    estimate: Estimate | None
    truth: TruthSample


@dataclass(frozen=True)
class PickResult:
    """What a pick-and-lift measured (ground truth).

    Attributes:
        name: the object.
        grasp: the grasp's name.
        outcome: ``lifted`` or a named failure (``arm_overload``, ``no_contact``,
            ``slipped_in_lift``, ``dropped_in_hold``, ``dropped_in_shake``, ``crushed``,
            ``invalid_simulation``).
        lifted_m: how far the object rose where the hand holds it (the material point at
            the plan's ``held_m`` when the close ended): an object that turns in the grip
            about where it is held is still lifted — :attr:`rotation_rad` says how far it
            turned, :attr:`com_rise_m` how far its centre of mass rose. A lift counts
            when this point rose 90 % of the lift and the object is off the table.
        peak_squeeze_n: the largest squeeze force over the whole trial (averaged over
            :data:`SQUEEZE_WINDOW_S`) — the larger of the two fingers' total normal
            forces, the load between a compression tester's plates, which the fragile
            objects' crush forces refer to.
        hold_squeeze_n: the squeeze force at the end of the hold.
        mode: the grasp mode at the end (right finger).
        plan: the plan that was executed.
        detail: what broke, for an invalid simulation; the joints over their limits, for
            an arm overload.
        shake_excursion_m: how far the object swung sideways in the shake (0 without one).
        rotation_rad: how far the object turned from the end of the close to the end of
            the trial (the hand does not turn: this is its rotation in the grip) [rad].
        com_rise_m: how far the object's centre of mass rose from rest.
        distance_m: how far from the arm's base the object stood (horizontal, to its
            frame's origin) [m]: the arm's standard place unless the arm could carry the
            object only nearer.
    """

    name: str
    grasp: str
    outcome: PickOutcome
    lifted_m: float
    peak_squeeze_n: float
    hold_squeeze_n: float
    mode: GraspMode
    plan: GraspPlan
    detail: str = ""
    shake_excursion_m: float = 0.0
    rotation_rad: float = 0.0
    com_rise_m: float = 0.0
    distance_m: float = 0.0


def _angle_between(q0: tuple[float, ...], q1: tuple[float, ...]) -> float:
    """The rotation angle [rad] between two orientations (quaternions, xyzw)."""
    dot = abs(float(np.dot(q0, q1)))
    return 2.0 * math.acos(min(1.0, dot))


def squeeze_n(truth: TruthSample) -> float:
    """The squeeze force [N]: the larger of the two fingers' total normal forces."""
    return max(truth.total_normal_n(f) for f in FINGERS)


SQUEEZE_WINDOW_S = 0.005
"""The squeeze force is averaged over 5 ms before its peak is taken: at the transmission
fidelity's 50 solver iterations the contact impulse alternates from step to step
(measured on the egg's hold: 16–52 N around a 28 N mean within 3 ms) — solver noise,
not load; 5 ms is 10 steps and still resolves an impact (a pad stops in ~20 ms)."""


class _SqueezePeak:
    """The peak of the windowed squeeze force (:data:`SQUEEZE_WINDOW_S`), observed after
    every tick (ground truth, for scoring).
    """

    def __init__(self, rig: PickRig) -> None:
        self.rig = rig
        self.peak_n = 0.0
        self._window: deque[float] = deque(maxlen=max(1, round(SQUEEZE_WINDOW_S / rig.world.settings.timestep_s)))

    def observe(self, reading: DriverReading) -> None:
        self._window.append(max(self.rig.finger_normals_n()))
        self.peak_n = max(self.peak_n, sum(self._window) / self._window.maxlen)  # type: ignore[operator]


@dataclass(frozen=True)
class PickClose:
    """How a grip closes: ``make(setup, set_force_n, speed_rpm, ceiling_a,
    truth_force_n)`` gives the entry's estimator and controller for the grasp
    (``truth_force_n``: the grip's normal force, ground truth, for an oracle);
    ``feedback`` says whether the controller stops on the estimate (force feedback: it
    closes under the plan's current, should the estimate come late) or stalls at the
    estimator's current (under the drive's full current).
    """

    make: Callable[[GraspSetup, float, float, float, Callable[[], float]], tuple[Estimator, Controller]]
    feedback: bool


def default_close(controller: str = "current-limit") -> PickClose:
    """GL-Robot's own closes (:data:`CONTROLLERS`): ``current-limit`` on the ``model``
    estimator, or ``force-feedback`` on ``ms-lstm``.

    Raises:
        ParameterError: for another controller.
    """
    if controller not in CONTROLLERS:
        raise ParameterError("controller", f"must be one of {', '.join(CONTROLLERS)}, got {controller!r}")

    def make(
        setup: GraspSetup, force_n: float, speed_rpm: float, ceiling_a: float, _: Callable[[], float]
    ) -> tuple[Estimator, Controller]:
        if controller == "current-limit":
            model = GLRobotModel(setup)
            return model, CurrentLimitClose(model, force_n, speed_rpm, ceiling_a)
        return MSLSTMEstimator(setup), ForceFeedbackClose(force_n, speed_rpm, ceiling_a)

    return PickClose(make, feedback=controller == "force-feedback")


class _Adjusted:
    """``inner``'s commands, each passed through ``adjust`` (a protocol's rule on top of
    the entry's controller).
    """

    def __init__(self, inner: Controller, adjust: Callable[[DriverCommand], DriverCommand]) -> None:
        self.inner = inner
        self.name = inner.name
        self.adjust = adjust

    def step(self, reading: DriverReading, estimate: Estimate) -> DriverCommand:
        return self.adjust(self.inner.step(reading, estimate))


def _at_least(floor_a: float) -> Callable[[DriverCommand], DriverCommand]:
    """The current limit raised to ``floor_a``: the fingers must still close."""

    def adjust(command: DriverCommand) -> DriverCommand:
        if command.current_limit_a >= floor_a:
            return command
        return DriverCommand(  # per tick: built directly, not by dataclasses.replace
            speed_rpm=command.speed_rpm, current_limit_a=floor_a, target_position_rad=command.target_position_rad
        )

    return adjust


def _stall_when_holding(stall: DriverCommand) -> Callable[[DriverCommand], DriverCommand]:
    """``stall`` where the command holds still (speed 0)."""

    def adjust(command: DriverCommand) -> DriverCommand:
        return stall if command.speed_rpm == 0.0 else command

    return adjust


class PickRig(Rig, Protocol):
    """A rig whose ground truth the pick scores (per finger and phalanx or pad)."""

    def truth(self) -> TruthSample:
        """Ground truth now."""
        ...

    def finger_normals_n(self) -> list[float]:
        """Each finger's total normal force on the object now [N] (ground truth)."""
        ...


class PickHand(Protocol):
    """A gripper on the arm: what :func:`run_pick` asks of it.

    Attributes:
        ceiling_a: its drive's full current [A] (a current-limit close's ceiling).
    """

    ceiling_a: float

    def plan(self, objects: ObjectSet, name: str, grasp: GraspSpec) -> GraspPlan:
        """Its plan of ``grasp`` of ``name`` resting at the world origin."""
        ...

    def fits(self, plan: GraspPlan) -> bool:
        """Whether it can open around the plan's width."""
        ...

    def kinematics(self, arm: str, fidelity: str) -> ArmKinematics:
        """The arm's model carrying it (its tcp: the plan's ``tcp_m``)."""
        ...

    def build(
        self, world: World, kin: ArmKinematics, q0: NDArray[np.float64], plan: GraspPlan, seed: int
    ) -> tuple[ArmSim, Callable[[int | None, list[Actor]], PickRig]]:
        """The arm at ``q0`` carrying it, pre-shaped for ``plan``, and the rig maker
        ``(object body, actors) → rig``.
        """
        ...

    def pre_close(self, loop: ControlLoop, plan: GraspPlan) -> None:
        """Close quickly to just short of the object, if it does (runs the loop)."""
        ...

    def grip(
        self, loop: ControlLoop, plan: GraspPlan, close: PickClose, gentle: bool, truth: Callable[[], float]
    ) -> None:
        """Start the grip on ``loop`` with ``close`` (``gentle``: a fragile object)."""
        ...


class GLRobotHand:
    """GL-Robot on the arm, part of the arm's URDF, its drive's full current ``ceiling_a``
    [A] (:attr:`glbench.grippers.GripperSpec.full_current_a`).

    Its grip: the close from the plan's pre-shape at :data:`SPEED_RPM` (a force-feedback
    close of a fragile object at :data:`FRAGILE_SPEED_RPM`, also reading the closing
    current's fall below its free-closing level, :class:`~glbench.sensing.dip.DipWatch`:
    the springs assist the nut, so a light grip first unloads the screw; at 60 rpm that
    reading took the noise for a contact on 9 of 61 grasps, so a close at speed does
    without it), the current limit never under :data:`MIN_CURRENT_A`.
    """

    def __init__(self, params: GLRobotParams, ceiling_a: float) -> None:
        self.params = params
        self.ceiling_a = ceiling_a

    def plan(self, objects: ObjectSet, name: str, grasp: GraspSpec) -> GraspPlan:
        """:func:`plan_grasp`."""
        return plan_grasp(objects, name, grasp, self.params)

    def fits(self, plan: GraspPlan) -> bool:
        """GL-Robot wraps what its pads cannot span."""
        return True

    def kinematics(self, arm: str, fidelity: str) -> ArmKinematics:
        """The composed arm + GL-Robot model, the hand locked open."""
        return ArmKinematics(arm, params=self.params, fidelity=fidelity)

    def _preshape(self, plan: GraspPlan) -> GLRobotPreshape:
        assert isinstance(plan.preshape, GLRobotPreshape)
        return plan.preshape

    def build(
        self, world: World, kin: ArmKinematics, q0: NDArray[np.float64], plan: GraspPlan, seed: int
    ) -> tuple[ArmSim, Callable[[int | None, list[Actor]], PickRig]]:
        """See :meth:`PickHand.build`."""
        t1 = self._preshape(plan).theta1_open_rad
        t2, t3 = parallel_joints(self.params, t1)
        sim = ArmSim(world, kin, q0, self.params, hand_theta=(t1, float(t2), float(t3)))

        def rig(obj: int | None, actors: list[Actor]) -> PickRig:
            return GripperRig(world, sim.gripper, MotorDriver(self.params, seed=seed), obj=obj, actors=actors)

        return sim, rig

    def pre_close(self, loop: ControlLoop, plan: GraspPlan) -> None:
        """Fast to :data:`FAST_STOP_M` a side short of a parallel grasp's object (the
        model's nut travel); an enveloping grasp closes from fully open.
        """
        shape = self._preshape(plan)
        if shape.theta1_contact_rad is None:
            return
        near = theta1_for_gap(self.params, plan.width_m + 2.0 * FAST_STOP_M)
        nut = parallel_nut_position(self.params, np.array([near, shape.theta1_open_rad]))
        travel = float(abs(nut[0] - nut[1]))
        target = 2.0 * math.pi * travel / self.params.lead_screw_pitch_m
        loop.hold(DriverCommand(speed_rpm=FAST_RPM, current_limit_a=FAST_CURRENT_A, target_position_rad=target))
        loop.run(1.0)

    def grip(
        self, loop: ControlLoop, plan: GraspPlan, close: PickClose, gentle: bool, truth: Callable[[], float]
    ) -> None:
        """See :class:`GLRobotHand`."""
        setup = GraspSetup(plan.width_m, self._preshape(plan).theta1_open_rad, plan.friction)
        slow = close.feedback and gentle
        speed = FRAGILE_SPEED_RPM if slow else SPEED_RPM
        ceiling = plan.current_limit_a if close.feedback else self.ceiling_a
        estimator, controller = close.make(setup, plan.force_n, speed, ceiling, truth)
        if slow:
            estimator = DipWatch(estimator, self.params)
        controller = _Adjusted(controller, _at_least(MIN_CURRENT_A))
        if close.feedback:
            # the fingers stand still for the grip's first tick; the controller commands
            # from the first reading of the grip on
            loop.drive(estimator, controller, first=DriverCommand(speed_rpm=0.0, current_limit_a=plan.current_limit_a))
        else:
            loop.drive(estimator, controller)


@dataclass(frozen=True)
class _JawGeometry:
    """A parallel gripper as built (hand frame): its mass and centre of mass, the face it
    is bolted on by (the base's rear, the lowest z of its collision shape) and its pads'
    half length along the fingers.
    """

    mass_kg: float
    com_hand_m: tuple[float, float, float]
    mount_z_m: float
    pad_half_m: float
    palm_reach_m: float


JAW_SPEED_M_S = 0.020
"""A parallel gripper's pads close on the object at 20 mm/s of gap: the slowest setting
of the 2F-85 (its manual's section 6.1), as the baselines' calibration."""


class JawOnArm:
    """A baseline parallel gripper on the arm (:class:`~glbench.sim.baseline.BaselineGripper`
    subclass ``cls``): a body of its own, bolted to the flange by its base's rear face
    (:meth:`ArmSim.mount`), its fingers along the flange's z; the arm model's tcp is the
    pads' midpoint at the reference gap. It opens to the width plus
    :data:`PRESHAPE_MARGIN_M` a side (at most its stroke), closes at
    :data:`JAW_SPEED_M_S` and pinches an enveloping grasp's section across its centre.

    Args:
        cls: the simulated gripper.
        ceiling_a: its drive's full current setting [A].
    """

    def __init__(self, cls: type[BaselineGripper], ceiling_a: float) -> None:
        self.cls = cls
        self.ceiling_a = ceiling_a
        self._geometry: _JawGeometry | None = None

    def geometry(self) -> _JawGeometry:
        """The hand as built in a scratch world (measured once)."""
        if self._geometry is None:
            world = World(settings_for("transmission"), table=False)
            try:
                g = self._make(world, ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)), self.cls.spec.reference_gap_m)
                mass, com = g.mass_properties()
                base = world.aabb(g.body, -1)
                rear, front = base[0][2], base[1][2]
                # the pad reaches from its centre to the finger's tip (the fingers point
                # along the hand's z; the hand stands at the world's origin here)
                tip = max(world.aabb(g.body, link)[1][2] for link in g.pad_links)
                centre = float(self.cls.pad_centre_hand(self.cls.spec.reference_gap_m)[2])
                self._geometry = _JawGeometry(
                    mass, (float(com[0]), float(com[1]), float(com[2])), rear, tip - centre, centre - front
                )
            finally:
                world.close()
        return self._geometry

    def _make(self, world: World, T_hand_to_world: Pose, gap_m: float) -> BaselineGripper:
        """The hand, mounted (a free base), at ``T_hand_to_world`` with its pads ``gap_m`` apart."""
        build: Callable[..., BaselineGripper] = self.cls  # the subclasses' constructor
        return build(world, T_hand_to_world, gap_m, mounted=True)

    def _R_tcp_to_hand(self) -> NDArray[np.float64]:
        """Tcp x along the closing axis, z along the fingers (the hand's z)."""
        x = np.asarray(self.cls.closing_axis_hand, dtype=float)
        z = np.array([0.0, 0.0, 1.0])
        return np.column_stack([x, np.cross(z, x), z])

    def _T_hand_to_flange(self) -> Pose:
        return (0.0, 0.0, -self.geometry().mount_z_m), (0.0, 0.0, 0.0, 1.0)

    def _pad_centre_z(self, gap_m: float) -> float:
        """The pads' midpoint along the fingers at ``gap_m`` (hand frame [m])."""
        return float(self.cls.pad_centre_hand(gap_m)[2])

    def plan(self, objects: ObjectSet, name: str, grasp: GraspSpec) -> GraspPlan:
        """A parallel pinch of ``grasp`` (of an enveloping grasp's section too), the pads'
        midpoint on the pinch line; its force as GL-Robot's planner sets it (within the
        gripper's force range); its current the gripper's own model's.
        """
        spec = self.cls.spec
        lo, hi = spec.grip_force_range_n
        force_range = (max(FORCE_RANGE_N[0], lo), min(FORCE_RANGE_N[1], hi))
        # the planner's rule is GL-Robot's, its pads' torsional friction included: the
        # grippers are compared on the same grip forces for the same object
        # (the width is searched beyond the stroke: a grasp too wide is then seen to be)
        reach = max(spec.stroke_m, 2.0 * max(objects.spec(name).size_m))
        g = self.geometry()
        line = _pinch_line(objects, name, grasp, g.pad_half_m, reach, PAD_TORSION_RADIUS_M, force_range, g.palm_reach_m)
        approach = np.array(grasp.approach_direction)
        gap = min(spec.stroke_m, line.width_m + 2.0 * PRESHAPE_MARGIN_M)
        # the tcp is the pads' midpoint at the reference gap; at the object's width it lies
        # further along the fingers (a four-bar's pads swing)
        at = min(max(line.width_m, 1e-4), spec.stroke_m)  # where its geometry is defined
        shift = self._pad_centre_z(at) - self._pad_centre_z(spec.reference_gap_m)
        tcp = line.centre_m - shift * approach
        current = line.force_n / self.cls.force_for_current(1.0, at)
        return GraspPlan(
            (float(tcp[0]), float(tcp[1]), float(tcp[2])), grasp.yaw_rad, JawPreshape(gap), line.width_m, line.force_n,
            min(current, self.ceiling_a), (float(line.centre_m[0]), float(line.centre_m[1]), float(line.centre_m[2])),
            grasp.tilt_rad,
        )  # fmt: skip

    def fits(self, plan: GraspPlan) -> bool:
        """The pads must open :data:`MIN_OPEN_MARGIN_M` a side beyond the width."""
        return plan.width_m + 2.0 * MIN_OPEN_MARGIN_M <= self.cls.spec.stroke_m

    def kinematics(self, arm: str, fidelity: str) -> ArmKinematics:
        """The arm alone, carrying the hand as a rigid tool."""
        g = self.geometry()
        R = self._R_tcp_to_hand()
        mount = np.array(self._T_hand_to_flange()[0])
        tcp = mount + self.cls.pad_centre_hand(self.cls.spec.reference_gap_m)
        com = mount + np.asarray(g.com_hand_m)
        tool = RigidTool(g.mass_kg, (float(com[0]), float(com[1]), float(com[2])), FramePose(R, tcp))
        return ArmKinematics(arm, fidelity=fidelity, tool=tool)

    def build(
        self, world: World, kin: ArmKinematics, q0: NDArray[np.float64], plan: GraspPlan, seed: int
    ) -> tuple[ArmSim, Callable[[int | None, list[Actor]], PickRig]]:
        """See :meth:`PickHand.build`."""
        assert isinstance(plan.preshape, JawPreshape)
        gap = plan.preshape.open_gap_m
        sim = ArmSim(world, kin, q0)
        hand = sim.mount(lambda w, pose: self._make(w, pose, gap), lambda h: h.body, self._T_hand_to_flange())

        def rig(obj: int | None, actors: list[Actor]) -> PickRig:
            return BaselineRig(world, hand, seed=seed, obj=obj, actors=actors)

        return sim, rig

    def pre_close(self, loop: ControlLoop, plan: GraspPlan) -> None:
        """Nothing: the pads close from the pre-shape at the grip's speed."""

    def grip(
        self, loop: ControlLoop, plan: GraspPlan, close: PickClose, gentle: bool, truth: Callable[[], float]
    ) -> None:
        """The entry's close at :data:`JAW_SPEED_M_S`. A back-drivable jaw cannot hold a
        force by standing still (a self-locking screw can): where the controller holds
        (speed 0), the jaw closes on at a tenth of that speed under the plan's current,
        and stalls at the set force by its own model.
        """
        speed = self.cls.motor_rpm_for_gap_rate(JAW_SPEED_M_S, plan.width_m)
        ceiling = plan.current_limit_a if close.feedback else self.ceiling_a
        estimator, controller = close.make(GraspSetup(plan.width_m), plan.force_n, speed, ceiling, truth)
        stall = DriverCommand(speed_rpm=0.1 * speed, current_limit_a=plan.current_limit_a)
        loop.drive(estimator, _Adjusted(controller, _stall_when_holding(stall)))


PALM_CLEARANCE_M = 0.005
"""A parallel gripper's palm stays 5 mm above an upright object's top where its pads can
reach that far (the Franka Hand's fingers are 54 mm long: at GL-Robot's grasp heights
its palm met the mustard bottle's cap and tipped the bottle over)."""
MIN_OPEN_MARGIN_M = 0.002
"""A parallel gripper must open 2 mm a side beyond a grasp's width to go around it."""


def _follow(sim: ArmSim, path: list[np.ndarray], tick: Callable[[], object], step_s: float, dt_s: float) -> None:
    """Move the arm along ``path`` (joint waypoints ``step_s`` apart in time), its
    set-points interpolated at every control tick (``tick`` steps the loop once): a
    real arm's trajectory is continuous. Set-points that jump from waypoint to waypoint
    load a grasped object with each jump (the egg's vertical acceleration in the lift,
    averaged over 20 ms, peaked at 23 m/s² with 10 ms jumps of 2 mm).
    """
    n = max(1, round(step_s / dt_s))
    q0 = sim.target
    for q in path:
        for k in range(1, n + 1):
            sim.command(q0 + (q - q0) * (k / n))
            tick()
        q0 = q


def _arm_load(kin: ArmKinematics, tcp_m: np.ndarray, plan: GraspPlan, mass_kg: float) -> tuple[float, str]:
    """The arm holding ``mass_kg`` at ``tcp_m`` in the plan's hand orientation: its
    largest joint torque as a fraction of the joint's limit, and what overloads it ('' if
    nothing).

    Raises:
        KinematicsError: if the arm cannot reach the pose.
    """
    q = kin.ik(kin.pointing_down(tcp_m, plan.yaw_rad, plan.tilt_rad), np.array(kin.spec.home_rad))
    torques = np.abs(kin.payload_torques(q, mass_kg))
    over = [
        f"{joint} needs {tau:.1f} N·m (limit {limit:.1f})"
        for joint, tau, limit in zip(kin.spec.joints, torques, kin.effort_limits, strict=True)
        if tau > limit
    ]
    return float(np.max(torques / kin.effort_limits)), "; ".join(over)


def _carried_plan(
    kin: ArmKinematics, hand: PickHand, objs: ObjectSet, name: str, grasp: GraspSpec, lift_m: float
) -> tuple[GraspPlan, np.ndarray, str]:
    """The plan, and where the object stands (world, its frame's shift from the origin
    [m]), that the arm can carry at the top of the lift: the canonical grasp at the
    origin; if the arm is overloaded there, the tilt within the grasp's free tilt
    (:attr:`GraspSpec.tilt_free_rad`, in :data:`TILT_STEP_DEG` steps) that loads it
    least, at the origin and then nearer the arm's base (:data:`CARRY_DISTANCES_M`).
    If none can be carried: the canonical plan, the origin and what overloads the arm.
    """
    mass = objs.spec(name).mass_kg
    lift = np.array([0.0, 0.0, lift_m])
    plan = hand.plan(objs, name, grasp)
    ratio, overload = _arm_load(kin, np.asarray(plan.tcp_m) + lift, plan, mass)
    if ratio <= 1.0:
        return plan, np.zeros(3), ""
    base = np.array(kin.spec.base_position_m)
    reach = float(np.linalg.norm(base[:2]))
    towards = -base[:2] / reach  # from the arm's base to the origin
    places = [np.zeros(3)] + [
        np.array([*(base[:2] + d * towards), 0.0]) for d in CARRY_DISTANCES_M if d < reach
    ]  # fmt: skip
    n = math.floor(math.degrees(grasp.tilt_free_rad) / TILT_STEP_DEG + 1e-9)
    tilts = [grasp.tilt_rad + math.radians(k * TILT_STEP_DEG) for k in range(-n, n + 1)]
    plans = [hand.plan(objs, name, dataclasses.replace(grasp, tilt_rad=t)) for t in tilts]

    def load(p: GraspPlan, place: np.ndarray) -> float:
        try:
            return _arm_load(kin, np.asarray(p.tcp_m) + place + lift, p, mass)[0]
        except KinematicsError:  # out of the arm's reach: not a candidate
            return math.inf

    for place in places:
        loads = [load(p, place) for p in plans]
        best = int(np.argmin(loads))
        if loads[best] <= 1.0:
            return plans[best], place, ""
    return plan, np.zeros(3), overload


def run_pick(
    name: str,
    grasp_name: str | None = None,
    *,
    arm: str = "ur5",
    fidelity: str = "transmission",
    seed: int = 0,
    objects: ObjectSet | None = None,
    params: GLRobotParams = DEFAULT_PARAMS,
    lift_m: float = LIFT_M,
    hold_s: float = HOLD_S,
    shake_m: float = 0.0,
    shake_cycles: int = 2,
    controller: str | None = None,
    observe: Callable[[PickTick], None] | None = None,
    hand: PickHand | None = None,
    close: PickClose | None = None,
) -> PickResult:
    """Pick object ``name`` from the table with grasp ``grasp_name`` (default: its
    first), lift it ``lift_m``, hold it ``hold_s``, then (if ``shake_m`` > 0) shake it
    ``shake_cycles`` times ±``shake_m`` sideways (across the closing direction).

    ``controller`` closes the last millimetres and grips through the lift:
    ``current-limit`` — the planner's current limit (the model's current for the plan's
    force) at :data:`SPEED_RPM`, the motor stalling there; ``force-feedback`` —
    GL-Robot's sensorless force feedback (the ``ms-lstm`` estimate stops the close at the
    plan's force, at :data:`SPEED_RPM`; for a fragile object at :data:`FRAGILE_SPEED_RPM`,
    on the larger of it and the closing current's fall), under the same current limit.
    Without one, a fragile object gets force feedback and any other the current limit.
    ``close`` (an entry's estimator and controller) replaces ``controller``; ``hand``
    puts another gripper than GL-Robot (with ``params``) on the arm. An object wider
    than the hand opens is ``too_wide``, not tried.

    Before anything moves, the arm's joint torques holding the object's nominal mass at
    the top of the lift are checked against the arm's limits. Where the arm cannot carry
    it from the origin, the grasp's free tilt and places nearer the arm's base are tried
    (the least loading tilt, the nearest place to the origin;
    :attr:`PickResult.distance_m` says where it stood); an object the arm can carry from
    none is ``arm_overload``, with the joints named in ``detail``.

    ``observe``, if given, is called after every control tick with a :class:`PickTick`.

    Raises:
        ParameterError: for an unknown grasp name or controller, or both a controller
            and a close.
    """
    objs = objects or object_set()
    spec = objs.spec(name)
    grasps = {g.name: g for g in spec.grasps}
    if grasp_name is not None and grasp_name not in grasps:
        raise ParameterError("grasp", f"{name!r} has no grasp {grasp_name!r} (its grasps: {', '.join(grasps)})")
    grasp = spec.grasps[0] if grasp_name is None else grasps[grasp_name]
    if close is None:
        if controller is None:
            controller = "current-limit" if spec.fragile is None else "force-feedback"
        close = default_close(controller)
    elif controller is not None:
        raise ParameterError("controller", "give a controller or a close, not both")
    if hand is None:
        from glbench.grippers import gripper_spec

        hand = GLRobotHand(params, gripper_spec("gl-robot").full_current_a)
    canonical = hand.plan(objs, name, grasp)
    if not hand.fits(canonical):
        return PickResult(name, grasp.name, "too_wide", 0.0, 0.0, 0.0, "none", canonical)
    kin = hand.kinematics(arm, fidelity)
    plan, place, overload = _carried_plan(kin, hand, objs, name, grasp, lift_m)
    distance = float(np.linalg.norm(place[:2] - np.asarray(kin.spec.base_position_m)[:2]))
    if overload:
        return PickResult(name, grasp.name, "arm_overload", 0.0, 0.0, 0.0, "none", plan, overload, distance_m=distance)
    tcp = np.asarray(plan.tcp_m) + place
    world = World(settings_for(fidelity), seed=seed)
    dt = world.settings.timestep_s
    lifted = 0.0
    peak: _SqueezePeak | None = None
    try:
        # 120 mm back along the approach (straight above without a tilt)
        approach = kin.pointing_down(tcp, plan.yaw_rad, plan.tilt_rad)
        above = kin.ik(FramePose(approach.rotation, tcp - 0.12 * approach.rotation[:, 2]), np.array(kin.spec.home_rad))
        sim, make_rig = hand.build(world, kin, above, plan, seed)
        obj = load_object(world, objs, name, (float(place[0]), float(place[1])), rest_pose=grasp.rest_pose)
        rig = make_rig(obj.body, [sim, obj])
        loop = ControlLoop(rig, command=DriverCommand(speed_rpm=0.0, current_limit_a=plan.current_limit_a))
        peak = _SqueezePeak(rig)
        loop.observers.append(peak.observe)
        if observe is not None:
            loop.observers.append(lambda reading: observe(PickTick(reading, loop.estimate, rig.truth())))
        loop.run(0.3)
        start_z = obj.com_m()[2]
        _follow(sim, kin.straight_line(above, tcp, step_m=0.005), loop.tick, 0.01, dt)
        loop.run(0.2)
        hand.pre_close(loop, plan)
        hand.grip(loop, plan, close, spec.fragile is not None, lambda: 0.5 * rig.truth().total_normal_n())
        quiet = 0

        def settled(_: int) -> bool:  # touching and still for 0.3 s
            nonlocal quiet
            touching = any(n > 0.0 for n in rig.finger_normals_n())
            quiet = quiet + 1 if (touching and abs(loop.reading.velocity_rad_s) < 1.0) else 0
            return quiet * dt > 0.3

        loop.run(6.0, until=settled)
        if rig.truth().total_normal_n() <= 0.0:
            return PickResult(
                name, grasp.name, "no_contact", 0.0, peak.peak_n, 0.0, "none", plan, distance_m=distance
            )  # fmt: skip
        grasped_q = obj.frame_pose()[1]
        held_m = np.asarray(plan.held_m) + place
        held = obj.tracker((float(held_m[0]), float(held_m[1]), float(held_m[2])))
        held_z0 = held()[2]

        def still_held() -> bool:  # it rose where the hand holds it, and left the table
            return held()[2] - held_z0 >= 0.9 * lift_m and not obj.on_table()

        lift = kin.straight_line(sim.target, tcp + np.array([0.0, 0.0, lift_m]), step_m=LIFT_STEP_M)
        _follow(sim, lift, loop.tick, 0.01, dt)
        held_after_lift = still_held()
        loop.run(hold_s)
        held_after_hold = still_held()
        excursion = 0.0
        if shake_m > 0.0:
            top = tcp + np.array([0.0, 0.0, lift_m])
            # across the closing direction: the hand's y axis after the yaw
            side = np.array([-math.sin(plan.yaw_rad), math.cos(plan.yaw_rad), 0.0])
            centre = np.asarray(held())

            def shaken() -> None:
                nonlocal excursion
                loop.tick()
                excursion = max(excursion, abs(float(np.dot(np.asarray(held()) - centre, side))))

            for target in [top + sign * shake_m * side for _ in range(shake_cycles) for sign in (1.0, -1.0)] + [top]:
                _follow(sim, kin.straight_line(sim.target, target, step_m=SHAKE_STEP_M), shaken, 0.01, dt)
            loop.run(0.3)
        truth = rig.truth()
        lifted = held()[2] - held_z0
        com_rise = obj.com_m()[2] - start_z
        rotation = _angle_between(grasped_q, obj.frame_pose()[1])
        if spec.fragile is not None and peak.peak_n > spec.fragile.crush_force_n:
            outcome: PickOutcome = "crushed"
        elif not held_after_lift:
            outcome = "slipped_in_lift"
        elif not held_after_hold:
            outcome = "dropped_in_hold"
        elif not still_held():
            outcome = "dropped_in_shake"
        else:
            outcome = "lifted"
        return PickResult(
            name, grasp.name, outcome, float(lifted), peak.peak_n, squeeze_n(truth), truth.mode("r"), plan,
            shake_excursion_m=excursion, rotation_rad=rotation, com_rise_m=com_rise, distance_m=distance,
        )  # fmt: skip
    except InvalidSimulation as e:
        peak_n = peak.peak_n if peak is not None else 0.0
        # a fragile object that broke first is crushed: what the simulation of an intact
        # shell did after that is moot
        crushed = spec.fragile is not None and peak_n > spec.fragile.crush_force_n
        return PickResult(
            name, grasp.name, "crushed" if crushed else "invalid_simulation", float(lifted), peak_n, 0.0, "none", plan,
            str(e), distance_m=distance,
        )  # fmt: skip
    finally:
        world.close()
