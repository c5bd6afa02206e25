"""Pick-and-lift of an object of the set by GL-Robot on an arm, from a canonical grasp.

The planner turns a grasp spec (a centre, a closing direction — turned by a yaw and
tilted, for pads flush with a sloping wall —, a mode) into a hand pose with no
per-object tuning: the material's extent on the closing line gives the width; the
mechanism model gives the θ1 at which parallel pads meet it, the pre-shape opening (the
width plus 12 mm a side) and the tcp that puts the distal pads' midpoints at the grasp
centre (keeping the fingertips above the table); an enveloping grasp puts the proximal
joints ``standoff_m`` beyond the centre, along the approach, with the hand fully open.
The grip force is set from the object's nominal mass and centre of mass
(:func:`grip_force_n`: 2.5 × what the pads' friction needs to carry the weight and its
moment about the grasp, 3–300 N) through the model's current for that force: the current
limit the motor stalls at, or — GL-Robot's way with a fragile object — the ceiling of a
force-feedback close on its sensorless ``ms-lstm`` estimate and the closing current's
fall (light grips, which unload the springs-assisted screw before they load it). Before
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
from typing import Literal

import numpy as np

from glbench.control import ForceFeedbackClose
from glbench.description.gl_robot import FINGERS
from glbench.driver import DriverCommand, DriverReading, MotorDriver
from glbench.errors import InvalidSimulation, KinematicsError, ParameterError
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.mechanism.kinematics import parallel_joints, parallel_nut_position
from glbench.mechanism.params import GraspMode
from glbench.mechanism.validation import parallel_theta1_range
from glbench.mechanism.workspace import parallel_gap
from glbench.objects.grasp import closing_interval, resting_com_m
from glbench.objects.registry import ObjectSet, object_set
from glbench.objects.spec import GraspSpec
from glbench.robots.kinematics import ArmKinematics, FramePose
from glbench.sensing.base import Estimate, Estimator, GraspSetup
from glbench.sensing.dip import DipWatch
from glbench.sensing.model import theta1_for_gap
from glbench.sensing.ms_lstm import MSLSTMEstimator
from glbench.sim.agreement import current_for_force
from glbench.sim.arm import ArmSim
from glbench.sim.gl_robot import PAD_TORSION_RADIUS_M
from glbench.sim.objects import load_object
from glbench.sim.rig import GripperRig
from glbench.sim.settings import settings_for
from glbench.sim.truth import TruthSample
from glbench.sim.world import World
from glbench.trials.loop import ControlLoop

__all__ = [
    "CONTROLLERS",
    "GraspPlan",
    "PickOutcome",
    "PickResult",
    "PickTick",
    "grip_force_n",
    "plan_grasp",
    "run_pick",
    "squeeze_n",
]

CONTROLLERS = ("current-limit", "force-feedback")
PickOutcome = Literal[
    "lifted",
    "no_contact",
    "slipped_in_lift",
    "dropped_in_hold",
    "dropped_in_shake",
    "crushed",
    "arm_overload",
    "invalid_simulation",
]
"""How a pick ends: ``lifted`` or a named failure."""
"""How :func:`run_pick` closes: the planner's current limit, or GL-Robot's force feedback."""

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
unshrunk; thin fragile walls still do, :data:`glbench.objects.build.MIN_CORE_M`) — a 1 mm
stop touched a 44 mm egg at speed and locked 25 N into the self-locking screw."""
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
) -> float:
    """The pads' normal force [N] a parallel pinch of ``width_m`` needs to hold an object
    of ``mass_kg`` by Coulomb friction ``mu``, its centre of mass ``com_offset_m`` (along
    the closing direction, across it [m]) from the pinch, the hand tilted ``tilt_rad``,
    times :data:`FORCE_SAFETY`, within :data:`FORCE_RANGE_N`.

    Each pad's friction carries half the weight; a centre of mass along the closing
    direction hangs a moment m·g·d∥ on the pads' opposed friction, w apart (a pad's share
    grows by m·g·d∥/w); one across it, a moment m·g·d⊥ about the closing axis on the two
    patches' torsional friction, 2·μ·N·r
    (:data:`~glbench.sim.gl_robot.PAD_TORSION_RADIUS_M`). The three shares of the
    friction limit are added (a sufficient bound). A tilted hand has the weight's
    component m·g·sin(tilt) along the closing direction, which unloads the upper pad by
    half of it: N = m·g/(2μ) · (1 + 2·|d∥|/w + |d⊥|/r) + m·g·|sin(tilt)|/2.
    """
    along, across = (abs(x) for x in com_offset_m)
    weight = mass_kg * 9.81
    need = weight / (2.0 * mu) * (1.0 + 2.0 * along / width_m + across / PAD_TORSION_RADIUS_M)
    need += 0.5 * weight * abs(math.sin(tilt_rad))
    return float(np.clip(FORCE_SAFETY * need, *FORCE_RANGE_N))


@dataclass(frozen=True)
class GraspPlan:
    """A hand pose and closing set-points for one grasp (world frame, object at the origin);
    ``held_m`` is where the hand will hold the object: the distal pads' midpoint of a
    parallel grasp, the enveloped section's centre. The hand closes along world x turned
    by ``yaw_rad`` and tilted ``tilt_rad`` (:attr:`GraspSpec.tilt_rad
    <glbench.objects.spec.GraspSpec.tilt_rad>`).
    """

    tcp_m: tuple[float, float, float]
    yaw_rad: float
    theta1_open_rad: float
    theta1_contact_rad: float | None
    width_m: float
    force_n: float
    current_limit_a: float
    held_m: tuple[float, float, float]
    tilt_rad: float = 0.0


def plan_grasp(objects: ObjectSet, name: str, grasp: GraspSpec, params: GLRobotParams = DEFAULT_PARAMS) -> GraspPlan:
    """Plan ``grasp`` of object ``name`` resting at the world origin."""
    built = objects.built(name)
    spec = built.spec
    lo_t1, _ = parallel_theta1_range(params)
    max_gap = float(parallel_gap(params, lo_t1))
    d = np.array(grasp.closing_direction)
    approach = np.array(grasp.approach_direction)
    cos_tilt, sin_tilt = math.cos(grasp.tilt_rad), abs(math.sin(grasp.tilt_rad))
    reach = params.l1_m + params.l2_m + 0.5 * params.l3_m  # O1 → tcp along the approach
    pad_level = float(grasp.center_m[2])  # the pads' midpoint's height
    if grasp.mode == "parallel":
        height = spec.size_m[2]
        clearance = max(MIN_TIP_CLEARANCE_M, min(TIP_CLEARANCE_M, 0.3 * height))
        half = 0.5 * params.l3_m
        # the pads' lower ends stay ``clearance`` above the table: half a pad along the
        # approach, and with a tilt the lower pad's side of the (nominal) width lower still
        width0 = 0.0
        if sin_tilt > 0.0:
            a0, b0 = closing_interval(built, grasp, 0.5 * max_gap)
            width0 = b0 - a0
        pad_level = max(pad_level, clearance + half * cos_tilt + 0.5 * width0 * sin_tilt)
        # the pad covers the distal phalanx: it meets the widest section over its length
        span = (np.linspace(pad_level - half * cos_tilt, pad_level + half * cos_tilt, 9) - grasp.center_m[2]) / cos_tilt
        heights = (0.0, *(float(h) for h in span))  # and the centre's own line
    else:
        heights = (0.0,)
    a, b = closing_interval(built, grasp, 0.5 * max_gap, heights)
    width = b - a
    centre = np.asarray(grasp.center_m, dtype=float) + 0.5 * (a + b) * d
    if grasp.mode == "enveloping":
        assert grasp.standoff_m is not None
        tcp = centre + (reach - grasp.standoff_m) * approach
        t_open, t_contact = lo_t1, None
        # the phalanges wrap the section: the weight is what the friction carries
        force = grip_force_n(spec.mass_kg, spec.friction, width, tilt_rad=grasp.tilt_rad)
        current = current_for_force(50.0, force, params)
    else:
        # raised along the approach until the pads clear the table
        centre = centre - (pad_level - grasp.center_m[2]) / cos_tilt * approach
        centre[2] = pad_level + 0.5 * (a + b) * d[2]
        offset = resting_com_m(built, grasp.rest_pose) - centre
        across = np.cross(-approach, d)
        force = grip_force_n(
            spec.mass_kg, spec.friction, width, (float(offset @ d), float(offset @ across)), grasp.tilt_rad
        )
        t_contact = theta1_for_gap(params, width)
        t_open = theta1_for_gap(params, width + 2.0 * PRESHAPE_MARGIN_M)
        tcp = centre + params.l1_m * (1.0 - math.sin(t_contact)) * approach
        current = current_for_force(math.degrees(t_contact), force, params)
    # the fingers must still close: the free-closing current is 0.22 ± 0.04 A at 60 rpm
    current = max(current, MIN_CURRENT_A)
    return GraspPlan(
        (float(tcp[0]), float(tcp[1]), float(tcp[2])), grasp.yaw_rad, t_open, t_contact, width, force, current,
        (float(centre[0]), float(centre[1]), float(centre[2])), grasp.tilt_rad,
    )  # fmt: skip


@dataclass(frozen=True)
class PickTick:
    """One control tick of a pick, for an observer (:func:`run_pick`'s ``observe``).

    Attributes:
        reading: the driver's reading (time, current, encoder, velocity).
        estimate: the force-feedback estimator's latest estimate (``None`` while nothing
            estimates: the approach, a current-limit close).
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

    def __init__(self, rig: GripperRig) -> None:
        self.rig = rig
        self.peak_n = 0.0
        self._window: deque[float] = deque(maxlen=max(1, round(SQUEEZE_WINDOW_S / rig.world.settings.timestep_s)))

    def observe(self, reading: DriverReading) -> None:
        self._window.append(squeeze_n(self.rig.truth()))
        self.peak_n = max(self.peak_n, sum(self._window) / self._window.maxlen)  # type: ignore[operator]


def _grip(loop: ControlLoop, plan: GraspPlan, feedback_rpm: float | None, gentle: bool = False) -> None:
    """Start the close and the grip after it on ``loop``: the plan's constant
    current-limit command at :data:`SPEED_RPM`, or — given ``feedback_rpm`` — GL-Robot's
    sensorless force feedback: the ``ms-lstm`` estimate of every reading stops a close at
    ``feedback_rpm`` at the plan's force, under the plan's current should it come late. A
    ``gentle`` close (a fragile object's) also reads the closing current's fall below its
    free-closing level (:class:`~glbench.sensing.dip.DipWatch`: the springs assist the
    nut, so a light grip first unloads the screw) and stops on the larger estimate. At
    60 rpm that reading took the noise for a contact on 9 of 61 grasps (the cube's side
    pinch and 8 graded cylinders stopped untouched), so a close at speed does without it.
    """
    if feedback_rpm is None:
        loop.hold(DriverCommand(speed_rpm=SPEED_RPM, current_limit_a=plan.current_limit_a))
        return
    setup = GraspSetup(plan.width_m, start_theta1_rad=plan.theta1_open_rad)
    close = ForceFeedbackClose(plan.force_n, feedback_rpm, plan.current_limit_a)
    estimator: Estimator = MSLSTMEstimator(setup)
    # the fingers stand still for the grip's first tick; the controller commands from
    # the first reading of the grip on
    still = DriverCommand(speed_rpm=0.0, current_limit_a=plan.current_limit_a)
    loop.drive(DipWatch(estimator) if gentle else estimator, close, first=still)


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
    kin: ArmKinematics, objs: ObjectSet, name: str, grasp: GraspSpec, params: GLRobotParams, lift_m: float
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
    plan = plan_grasp(objs, name, grasp, params)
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
    plans = [plan_grasp(objs, name, dataclasses.replace(grasp, tilt_rad=t), params) for t in tilts]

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

    Before anything moves, the arm's joint torques holding the object's nominal mass at
    the top of the lift are checked against the arm's limits. Where the arm cannot carry
    it from the origin, the grasp's free tilt and places nearer the arm's base are tried
    (the least loading tilt, the nearest place to the origin;
    :attr:`PickResult.distance_m` says where it stood); an object the arm can carry from
    none is ``arm_overload``, with the joints named in ``detail``.

    ``observe``, if given, is called after every control tick with a :class:`PickTick`.

    Raises:
        ParameterError: for an unknown grasp name or controller.
    """
    objs = objects or object_set()
    spec = objs.spec(name)
    grasps = {g.name: g for g in spec.grasps}
    if grasp_name is not None and grasp_name not in grasps:
        raise ParameterError("grasp", f"{name!r} has no grasp {grasp_name!r} (its grasps: {', '.join(grasps)})")
    grasp = spec.grasps[0] if grasp_name is None else grasps[grasp_name]
    if controller is None:
        controller = "current-limit" if spec.fragile is None else "force-feedback"
    if controller not in CONTROLLERS:
        raise ParameterError("controller", f"must be one of {', '.join(CONTROLLERS)}, got {controller!r}")
    feedback_rpm = None
    if controller == "force-feedback":
        feedback_rpm = FRAGILE_SPEED_RPM if spec.fragile is not None else SPEED_RPM
    kin = ArmKinematics(arm, fidelity=fidelity)
    plan, place, overload = _carried_plan(kin, objs, name, grasp, params, lift_m)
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
        t2, t3 = parallel_joints(params, plan.theta1_open_rad)
        sim = ArmSim(world, kin, above, params, hand_theta=(plan.theta1_open_rad, float(t2), float(t3)))
        obj = load_object(world, objs, name, (float(place[0]), float(place[1])), rest_pose=grasp.rest_pose)
        rig = GripperRig(world, sim.gripper, MotorDriver(params, seed=seed), obj=obj.body, actors=[sim, obj])
        loop = ControlLoop(rig, command=DriverCommand(speed_rpm=0.0, current_limit_a=plan.current_limit_a))
        peak = _SqueezePeak(rig)
        loop.observers.append(peak.observe)
        if observe is not None:
            loop.observers.append(lambda reading: observe(PickTick(reading, loop.estimate, rig.truth())))
        loop.run(0.3)
        start_z = obj.com_m()[2]
        _follow(sim, kin.straight_line(above, tcp, step_m=0.005), loop.tick, 0.01, dt)
        loop.run(0.2)
        if plan.theta1_contact_rad is not None:
            # fast to FAST_STOP_M a side short of the object (the model's nut travel), then slow
            near = theta1_for_gap(params, plan.width_m + 2.0 * FAST_STOP_M)
            nut = parallel_nut_position(params, np.array([near, plan.theta1_open_rad]))
            travel = float(abs(nut[0] - nut[1]))
            target = 2.0 * math.pi * travel / params.lead_screw_pitch_m
            loop.hold(DriverCommand(speed_rpm=FAST_RPM, current_limit_a=FAST_CURRENT_A, target_position_rad=target))
            loop.run(1.0)
        _grip(loop, plan, feedback_rpm, gentle=spec.fragile is not None)
        quiet = 0

        def settled(_: int) -> bool:  # touching and still for 0.3 s
            nonlocal quiet
            touching = rig.truth().total_normal_n() > 0.0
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
