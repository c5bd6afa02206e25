"""GL-Robot's design envelope, computed by the model: the figures the paper reports for
the real gripper (section IV-A-3 and Fig. 15) and that the design must meet.

* a 1.85 mm coin is pinched by both fingertips in parallel mode;
* a 125 mm cube fits inside the open hand and is enveloped;
* the proximal joint spans 20°–110° and θ2 0°–90°;
* set forces of 50–200 N at the distal midpoint (k3 = L3/2) are reachable at θ1 = 40°,
  50°, 60° within the actuator's rated output;
* more than 340 N of normal force is reachable in some pose;
* the distal phalanx keeps its orientation in free closing (parallel mode holds).

:func:`design_report` computes the figures; :func:`envelope_failures` lists the
requirements a parameter set misses (empty for the shipped design).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from glbench.errors import KinematicsError, SingularConfigurationError
from glbench.mechanism.closing import ClosingResult, Polygon, close_on, grasp_statics
from glbench.mechanism.drive import actuator_torque, max_output_torque
from glbench.mechanism.kinematics import crank_angle, nut_position, parallel_joints
from glbench.mechanism.params import GLRobotParams
from glbench.mechanism.statics import constrained_contact_forces, tangential_jacobian
from glbench.mechanism.validation import parallel_theta1_range, transmission_angles
from glbench.mechanism.workspace import crank_travel, pad_faces, parallel_gap, parallel_path, reachable_set

__all__ = [
    "COIN_THICKNESS_M",
    "CUBE_SIDE_M",
    "FORCE_POSES_DEG",
    "MIN_PEAK_NORMAL_FORCE_N",
    "PARALLEL_SLIDE",
    "SET_FORCES_N",
    "DesignReport",
    "PosePerformance",
    "cube_clearance_height",
    "design_report",
    "envelope_failures",
    "parallel_force",
]

COIN_THICKNESS_M = 1.85e-3
"""Paper, IV-A-3: "a coin with a thickness of 1.85 mm in the parallel grasping mode"."""
COIN_DIAMETER_M = 0.024
"""Section of the coin through its centre (a 24 mm coin, designed) pinched upright."""
CUBE_SIDE_M = 0.125
"""Paper, IV-A-3: "a cubic object with a length of 125 mm in the enveloping mode"."""
SET_FORCES_N = (50.0, 200.0)
"""Paper, IV-A-1-a: set forces from 50 N to 200 N."""
FORCE_POSES_DEG = (40.0, 50.0, 60.0)
"""Paper, IV-A-1-a: θ1 = 40°, 50°, 60° for the normal-force tests."""
MIN_PEAK_NORMAL_FORCE_N = 340.0
"""Paper, IV-A-1-a: "more than 340 N in some poses" (Fig. 15, Table V)."""
CLEARANCE_M = 1.0e-3
"""Gap left between an object and the open hand when it is placed for a closing test."""

_DEG = math.pi / 180.0


PARALLEL_SLIDE = (1.0, -1.0, 0.0)
"""The joint motion (θ̇1, θ̇2, θ̇3) of a parallel pinch closing on: θ1 turns, θ2 against it on
the parallelogram stop, θ3 on its stop. A pad on a face slides along it as it loads."""


def parallel_force(
    params: GLRobotParams, theta1_rad: float, tau_a_nm: float, arm_m: float | None = None, friction: float = 0.0
) -> float:
    """Normal force [N] of a parallel (case-1) pinch on the distal pad at ``arm_m``
    (default L3/2, the force-sensor protocol) for crank torque τa.

    ``friction`` (0: frictionless, Eq. 34) is the pad's Coulomb friction on the face it
    presses. Closing on, the pad slides along the face (:data:`PARALLEL_SLIDE`), so its
    friction stands at the edge of its cone against the slide: the drive's work goes into
    N·δn + μN·δt, with δt/δn = cot θ1 at the midpoint, and the force is the frictionless
    one over 1 + μ·cot θ1 (the same factor on the springs' share and the drive's).
    """
    t2, t3 = parallel_joints(params, theta1_rad)
    k = np.array([0.0, 0.0, 0.5 * params.l3_m if arm_m is None else arm_m])
    mu = None
    if friction != 0.0:
        slide = float(tangential_jacobian(params, theta1_rad, t2, t3, k)[2] @ np.asarray(PARALLEL_SLIDE))
        mu = np.array([0.0, 0.0, friction * math.copysign(1.0, slide)])
    r = constrained_contact_forces(
        params, tau_a_nm, theta1_rad, t2, t3, k, (False, False, True), ("parallelogram", "theta3_min"), mu
    )
    return float(r.forces_n[2])


def _parallel_stop_margin(params: GLRobotParams, theta1_rad: float, tau_a_nm: float, arm_m: float) -> float:
    t2, t3 = parallel_joints(params, theta1_rad)
    k = np.array([0.0, 0.0, arm_m])
    r = constrained_contact_forces(
        params, tau_a_nm, theta1_rad, t2, t3, k, (False, False, True), ("parallelogram", "theta3_min")
    )
    return float(np.min(r.stop_reactions_nm))


@dataclass(frozen=True)
class PosePerformance:
    """Parallel pinch at the distal midpoint in one θ1 pose.

    Attributes:
        theta1_deg: the pose.
        tau_a_available_nm: τa at the nominal motor torque in this pose.
        force_nominal_n: normal force at the nominal motor torque.
        force_peak_n: normal force at the motor's peak torque.
        tau_a_for_set_forces_nm: τa needed for each of :data:`SET_FORCES_N`.
        stop_margin_nm: the smaller stop reaction at the largest set force (> 0: the
            pinch stays parallel).
    """

    theta1_deg: float
    tau_a_available_nm: float
    force_nominal_n: float
    force_peak_n: float
    tau_a_for_set_forces_nm: tuple[float, ...]
    stop_margin_nm: float


def _pose_performance(params: GLRobotParams, theta1_deg: float) -> PosePerformance:
    t1 = theta1_deg * _DEG
    t2, t3 = parallel_joints(params, t1)
    ta = float(crank_angle(params, t1, t2, t3))
    tau_nom = float(actuator_torque(params, params.motor_nominal_torque_nm, ta))
    tau_peak = float(actuator_torque(params, params.motor_peak_torque_nm, ta))
    f_nom = parallel_force(params, t1, tau_nom)
    # the force is affine in τa: f = f(0) + τa·(f(1) − f(0))
    f0 = parallel_force(params, t1, 0.0)
    gain = parallel_force(params, t1, 1.0) - f0
    needed = tuple((f - f0) / gain for f in SET_FORCES_N)
    margin = _parallel_stop_margin(params, t1, needed[-1], 0.5 * params.l3_m)
    return PosePerformance(theta1_deg, tau_nom, f_nom, parallel_force(params, t1, tau_peak), needed, margin)


def cube_clearance_height(params: GLRobotParams, side_m: float) -> float:
    """The lowest z [m] of a centred cube's bottom face that leaves :data:`CLEARANCE_M`
    to the open hand (bisection on the overlap test).
    """
    lo, _ = parallel_theta1_range(params)
    t2, t3 = parallel_joints(params, lo)
    faces = pad_faces(params, lo, t2, t3)
    half = 0.5 * side_m - params.palm_half_width_m  # the cube's side in the finger frame

    def clear(z: float) -> bool:
        square = Polygon.rectangle(
            side_m + 2 * CLEARANCE_M, side_m + CLEARANCE_M, 0.0, z - CLEARANCE_M
        ).in_finger_frame(params)
        return all(square.face_distance(faces.start[i], faces.end[i])[0] > 0.0 for i in range(3))

    if half + params.palm_half_width_m + CLEARANCE_M >= 0.5 * float(parallel_gap(params, lo)):
        raise KinematicsError(f"a {side_m * 1e3:.1f} mm cube does not fit between the open fingers")
    a, b = -0.2, 0.3
    if not clear(b):
        raise KinematicsError(f"a {side_m * 1e3:.1f} mm cube does not fit inside the open hand")
    for _ in range(60):
        m = 0.5 * (a + b)
        if clear(m):
            b = m
        else:
            a = m
    return b


@dataclass(frozen=True)
class DesignReport:
    """The design figures of :func:`design_report`; lengths in m, angles in deg, forces
    in N, torques in N·m (each name carries its unit).
    """

    coin_thickness_m: float
    min_parallel_gap_m: float
    coin_theta1_deg: float
    coin_case: int
    coin_stop_margin_nm: float
    max_opening_m: float
    cube_side_m: float
    cube_bottom_z_m: float
    cube_case: int
    cube_mode: str  # a GraspMode, or "does-not-fit"
    cube_contacts: tuple[str, ...]
    cube_switch_theta1_deg: float
    cube_min_force_n: float
    cube_min_stop_reaction_nm: float
    largest_enveloped_cube_m: float
    theta1_range_deg: tuple[float, float]
    theta2_range_deg: tuple[float, float]
    parallel_theta1_range_deg: tuple[float, float]
    free_closing_min_stop_reaction_nm: float
    fingertip_path_start_m: tuple[float, float]
    fingertip_path_end_m: tuple[float, float]
    reachable_tip_bounds_m: tuple[float, float, float, float]
    crank_travel_deg: tuple[float, float]
    nut_travel_m: float
    lead_screw_efficiency: float
    lead_screw_back_drivable: bool
    max_output_torque_nm: float
    poses: tuple[PosePerformance, ...]
    max_normal_force_nominal_n: float
    max_normal_force_theta1_deg: float
    transmission_angle_min_deg: dict[str, float]
    transmission_angle_max_deg: dict[str, float]

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form."""
        return asdict(self)


def _cube_closing(params: GLRobotParams, side_m: float) -> tuple[float, ClosingResult]:
    z = cube_clearance_height(params, side_m)
    result = close_on(params, Polygon.rectangle(side_m, side_m, 0.0, z))
    return z, result


def _largest_enveloped_cube(params: GLRobotParams) -> float:
    def enveloped(side: float) -> bool:
        try:
            _, r = _cube_closing(params, side)
        except KinematicsError:
            return False
        return r.mode == "enveloping" and sum(r.phalanges_in_contact) >= 2

    lo, hi = 0.01, float(parallel_gap(params, parallel_theta1_range(params)[0]))
    if not enveloped(CUBE_SIDE_M):
        return float("nan")
    lo = CUBE_SIDE_M
    for _ in range(14):  # resolves the side to (hi − lo)/2^14 < 0.01 mm
        m = 0.5 * (lo + hi)
        if enveloped(m):
            lo = m
        else:
            hi = m
    return lo


def design_report(params: GLRobotParams) -> DesignReport:
    """Compute every envelope figure of the module docstring from the model."""
    lo, hi = parallel_theta1_range(params)
    min_gap = float(parallel_gap(params, hi))
    # coin: the θ1 where the pads are COIN_THICKNESS_M apart, and the pinch there
    t = np.linspace(lo, hi, 20001)
    gaps = parallel_gap(params, t)
    coin_theta1 = float(np.interp(-COIN_THICKNESS_M, -gaps, t)) if min_gap <= COIN_THICKNESS_M else float("nan")
    t2c, t3c = parallel_joints(params, hi)
    tip_z = float(pad_faces(params, hi, t2c, t3c).end[2, 1])
    coin = Polygon.rectangle(COIN_THICKNESS_M, COIN_DIAMETER_M, 0.0, tip_z - COIN_DIAMETER_M - 0.002)
    coin_result = close_on(params, coin) if min_gap <= COIN_THICKNESS_M else None
    coin_case = coin_result.case if coin_result else 0
    coin_margin = float("nan")
    if coin_result is not None and coin_result.case == 1:
        arm = min(c.arm_m for c in coin_result.contacts if c.phalanx == 3)
        coin_margin = _parallel_stop_margin(params, coin_result.theta_rad[0], 20.0, arm)
    # cube
    cube_mode = ""
    try:
        z, cube = _cube_closing(params, CUBE_SIDE_M)
    except KinematicsError:
        z, cube = float("nan"), ClosingResult(0, "none", None, (lo, 0.0, 0.0), float("nan"), ())
        cube_mode = "does-not-fit"
    forces: list[float] = []
    stop_min = float("nan")
    if cube.contacts:
        try:
            statics = grasp_statics(params, cube, 20.0)
            forces = [float(statics.forces_n[c.phalanx - 1]) for c in cube.contacts]
            stop_min = float(np.min(statics.stop_reactions_nm)) if statics.stop_reactions_nm.size else float("inf")
        except SingularConfigurationError:
            pass  # not statically determinate: reported as NaN forces
    # free closing: with τa ≈ 0 only the spring preloads press the stops
    t_path = np.linspace(lo, hi, 71)
    free_margin = min(_parallel_stop_margin(params, float(x), 0.0, 0.5 * params.l3_m) for x in t_path)
    _tips_t1, tips = parallel_path(params)
    _, reach = reachable_set(params, n=21)
    ta_lo, ta_hi = crank_travel(params)
    nut = nut_position(params, np.array([ta_lo, ta_hi]))
    poses = tuple(_pose_performance(params, d) for d in FORCE_POSES_DEG)
    scan = [_pose_performance(params, float(d)) for d in np.arange(math.degrees(lo), math.degrees(hi) + 1e-9, 1.0)]
    best = max(scan, key=lambda p: p.force_nominal_n)
    ta = transmission_angles(params)
    tmin = {k: math.degrees(float(np.min(v))) for k, v in asdict(ta).items()}
    tmax = {k: math.degrees(float(np.max(v))) for k, v in asdict(ta).items()}
    return DesignReport(
        coin_thickness_m=COIN_THICKNESS_M,
        min_parallel_gap_m=min_gap,
        coin_theta1_deg=math.degrees(coin_theta1),
        coin_case=coin_case,
        coin_stop_margin_nm=coin_margin,
        max_opening_m=float(parallel_gap(params, lo)),
        cube_side_m=CUBE_SIDE_M,
        cube_bottom_z_m=z,
        cube_case=cube.case,
        cube_mode=cube_mode or cube.mode,
        cube_contacts=tuple(c.phalanx_name for c in cube.contacts),
        cube_switch_theta1_deg=math.degrees(cube.switch_theta1_rad or float("nan")),
        cube_min_force_n=min(forces) if forces else float("nan"),
        cube_min_stop_reaction_nm=stop_min,
        largest_enveloped_cube_m=_largest_enveloped_cube(params),
        theta1_range_deg=(math.degrees(params.theta1_min_rad), math.degrees(params.theta1_max_rad)),
        theta2_range_deg=(math.degrees(params.theta2_min_rad), math.degrees(params.theta2_max_rad)),
        parallel_theta1_range_deg=(math.degrees(lo), math.degrees(hi)),
        free_closing_min_stop_reaction_nm=free_margin,
        fingertip_path_start_m=(float(tips[0, 0]), float(tips[0, 1])),
        fingertip_path_end_m=(float(tips[-1, 0]), float(tips[-1, 1])),
        reachable_tip_bounds_m=(
            float(reach[:, 0].min()),
            float(reach[:, 0].max()),
            float(reach[:, 1].min()),
            float(reach[:, 1].max()),
        ),
        crank_travel_deg=(math.degrees(ta_lo), math.degrees(ta_hi)),
        nut_travel_m=float(abs(nut[1] - nut[0])),
        lead_screw_efficiency=params.lead_screw_efficiency,
        lead_screw_back_drivable=params.lead_screw_back_drivable,
        max_output_torque_nm=max_output_torque(params)[0],
        poses=poses,
        max_normal_force_nominal_n=best.force_nominal_n,
        max_normal_force_theta1_deg=best.theta1_deg,
        transmission_angle_min_deg=tmin,
        transmission_angle_max_deg=tmax,
    )


def envelope_failures(report: DesignReport) -> list[str]:
    """The envelope requirements ``report`` misses, one line each (empty: all met)."""
    out: list[str] = []
    if not report.min_parallel_gap_m <= COIN_THICKNESS_M:
        out.append(
            f"coin: the pads close to {report.min_parallel_gap_m * 1e3:.2f} mm, not below {COIN_THICKNESS_M * 1e3} mm"
        )
    elif report.coin_case != 1 or not report.coin_stop_margin_nm > 0.0:
        out.append("coin: the fingertip pinch of the 1.85 mm coin does not stay parallel")
    if not report.max_opening_m > CUBE_SIDE_M:
        out.append(
            f"cube: the hand opens {report.max_opening_m * 1e3:.1f} mm, not more than {CUBE_SIDE_M * 1e3:.0f} mm"
        )
    elif report.cube_mode == "does-not-fit":
        out.append(f"cube: a {CUBE_SIDE_M * 1e3:.0f} mm cube does not fit inside the open hand")
    elif report.cube_mode != "enveloping" or len(report.cube_contacts) < 2:
        out.append(f"cube: the 125 mm cube is not enveloped (mode {report.cube_mode}, contacts {report.cube_contacts})")
    elif not (report.cube_min_force_n > 0.0 and report.cube_min_stop_reaction_nm >= 0.0):
        out.append("cube: the enveloping grasp of the 125 mm cube is not in static equilibrium")
    if report.theta1_range_deg != (20.0, 110.0) or report.theta2_range_deg != (0.0, 90.0):
        out.append(
            f"joint ranges {report.theta1_range_deg}, {report.theta2_range_deg} differ from the paper's "
            "20°–110°, 0°–90°"
        )
    if not report.free_closing_min_stop_reaction_nm > 0.0:
        out.append("free closing: the stops do not hold, the distal phalanx would not keep its orientation")
    for pose in report.poses:
        if not pose.tau_a_for_set_forces_nm[-1] <= pose.tau_a_available_nm:
            out.append(
                f"θ1 = {pose.theta1_deg:.0f}°: {SET_FORCES_N[-1]:.0f} N needs "
                f"τa = {pose.tau_a_for_set_forces_nm[-1]:.1f} N·m, "
                f"only {pose.tau_a_available_nm:.1f} N·m available"
            )
        if not pose.stop_margin_nm > 0.0:
            out.append(f"θ1 = {pose.theta1_deg:.0f}°: the pinch at {SET_FORCES_N[-1]:.0f} N does not stay parallel")
        if not pose.tau_a_for_set_forces_nm[0] > 0.0:
            out.append(f"θ1 = {pose.theta1_deg:.0f}°: {SET_FORCES_N[0]:.0f} N is below the springs' own force")
    if not report.max_normal_force_nominal_n > MIN_PEAK_NORMAL_FORCE_N:
        out.append(
            f"peak normal force {report.max_normal_force_nominal_n:.0f} N is not above {MIN_PEAK_NORMAL_FORCE_N:.0f} N"
        )
    if report.lead_screw_back_drivable:
        out.append("the lead screw is back-drivable")
    return out
