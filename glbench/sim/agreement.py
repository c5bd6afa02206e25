"""The model against the physics (``glbench validate``): GL-Robot's contact forces by the
mechanism model (Eq. 34, with the engaged stops) against the simulated contact forces on
fixtures with known contact points; the loop-closure drift; Pinocchio against PyBullet
on the arm's frames; and a convergence study over the engine settings.

The model is fed what the simulation measured — joint angles, contact arms and the
nut's force (τa = F/2 · ds/dθa) — so that what is compared is the statics, not the
controller's accuracy in setting a force.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
import pybullet as pb

from glbench.driver import DriverCommand, MotorDriver
from glbench.driver.stall import model_current_for_force
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.mechanism.drive import crank_torque
from glbench.mechanism.envelope import parallel_force
from glbench.mechanism.kinematics import crank_angle
from glbench.sim.fidelity import robot_class
from glbench.sim.fixtures import SlidingPosts, post_points
from glbench.sim.gl_robot import Pose
from glbench.sim.rig import GripperRig
from glbench.sim.settings import LINKAGE_SETTINGS, SimSettings, settings_for
from glbench.sim.world import World

__all__ = [
    "ENVELOPING_CASES",
    "SIDEWAYS",
    "GraspResult",
    "PinchResult",
    "current_for_force",
    "measure_grasp",
    "measure_pinch",
    "pinch_rig",
    "robot_class",
    "validation_report",
]

SIDEWAYS: Pose = ((0.0, 0.0, 0.3), (math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5)))
"""The gripper mounted with its joint axes vertical (hand y along world z): gravity puts
no torque on the finger joints, as Eq. 34 neglects it."""

_DEG = math.pi / 180.0


def pinch_rig(
    theta1_deg: float,
    *,
    settings: SimSettings | None = None,
    fidelity: str = "linkage",
    seed: int = 1,
    noise: bool = False,
    friction: float = 0.0,
    start_offset_deg: float = 1.5,
    params: GLRobotParams = DEFAULT_PARAMS,
) -> GripperRig:
    """GL-Robot with a sliding fixture whose posts touch both distal midpoints (k3 = L3/2,
    the paper's force-sensor protocol, Fig. 10-A) when the fingers reach θ1 in parallel
    mode; the fingers start ``start_offset_deg`` open of it. ``settings`` (by default
    ``fidelity``'s) must be settings of ``fidelity``.
    """
    world = World(settings or settings_for(fidelity), seed=seed, table=False)
    t1 = theta1_deg * _DEG
    start = max(params.theta1_min_rad, t1 - start_offset_deg * _DEG)
    robot = robot_class(fidelity)(
        world, params, T_flange_to_world=SIDEWAYS, theta=(start, params.alpha_parallel_rad - start, 0.0)
    )
    points = post_points(params, (t1, params.alpha_parallel_rad - t1, 0.0), [0.5 * params.l3_m], [3])
    fixture = SlidingPosts(world, SIDEWAYS, points, friction=friction)
    return GripperRig(world, robot, MotorDriver(params, seed=seed, noise=noise), obj=fixture.body, actors=[fixture])


def current_for_force(theta1_deg: float, force_n: float, params: GLRobotParams = DEFAULT_PARAMS) -> float:
    """The current limit [A] whose stall torque makes ``force_n`` at the distal midpoint
    in parallel mode, by the model (:func:`glbench.driver.stall.model_current_for_force`).
    """
    return model_current_for_force(theta1_deg * _DEG, force_n, params)


@dataclass(frozen=True)
class PinchResult:
    """One validation pinch, averaged over the hold.

    Attributes:
        theta1_deg, set_force_n: the case.
        sim_force_n: per finger, the simulated normal force on the distal pad [N].
        sim_force_swing_n: per finger, that force's standard deviation from step to step
            over the hold [N]: how far one step's contact force is from the mean the
            figures average (a contact that chatters, rather than one that holds).
        sim_friction_n: per finger, the simulated friction force on it [N].
        model_force_n: the model's force from the measured state [N].
        contact_arm_m: per finger, the measured k3 [m].
        max_loop_drift_m: the largest loop gap during the hold [m].
        theta_rad: per finger, (θ1, θ2, θ3) at the end of the hold.
        fidelity: the fidelity that ran it.
    """

    theta1_deg: float
    set_force_n: float
    sim_force_n: dict[str, float]
    sim_force_swing_n: dict[str, float]
    sim_friction_n: dict[str, float]
    model_force_n: float
    contact_arm_m: dict[str, float]
    max_loop_drift_m: float
    theta_rad: dict[str, tuple[float, float, float]]
    fidelity: str

    @property
    def total_error(self) -> float:
        """(Σ sim − 2·model) / (2·model)."""
        return (sum(self.sim_force_n.values()) - 2.0 * self.model_force_n) / (2.0 * self.model_force_n)

    @property
    def worst_finger_error(self) -> float:
        """The larger |sim − model| / model of the two fingers."""
        return max(abs(f - self.model_force_n) / self.model_force_n for f in self.sim_force_n.values())


def measure_pinch(
    theta1_deg: float,
    set_force_n: float,
    *,
    settings: SimSettings | None = None,
    fidelity: str = "linkage",
    friction: float = 0.0,
    settle_s: float = 2.0,
    average_s: float = 0.5,
) -> PinchResult:
    """Close at 60 rpm to the current limit for ``set_force_n`` and average the hold."""
    rig = pinch_rig(theta1_deg, settings=settings, fidelity=fidelity, friction=friction)
    settings = rig.world.settings
    p = rig.robot.params
    try:
        command = DriverCommand(speed_rpm=60.0, current_limit_a=current_for_force(theta1_deg, set_force_n, p))
        rig.run(command, settle_s)
        n = round(average_s / settings.timestep_s)
        sim = {"r": 0.0, "l": 0.0}
        square = {"r": 0.0, "l": 0.0}
        fric = {"r": 0.0, "l": 0.0}
        arm = {"r": 0.0, "l": 0.0}
        model = 0.0
        drift = 0.0
        for _ in range(n):
            rig.tick(command)
            truth = rig.truth()
            for f in sim:
                contact = truth.contacts[f]["distal"]
                sim[f] += contact.normal_n / n
                square[f] += contact.normal_n**2 / n
                fric[f] += contact.friction_n / n
                arm[f] += rig.robot.contact_arm_m(f, "distal", contact.point_m) / n
            t1, t2, t3 = truth.theta_rad["r"]
            ta = float(crank_angle(p, t1, t2, t3))
            tau_a = float(crank_torque(p, rig.robot.nut_force_n(), ta))
            model += parallel_force(p, t1, tau_a, 0.5 * p.l3_m) / n
            drift = max(drift, rig.robot.loop_drift_m())
        theta = {f: rig.robot.phalanx_angles(f) for f in ("r", "l")}
        swing = {f: math.sqrt(max(0.0, square[f] - sim[f] ** 2)) for f in sim}
        return PinchResult(theta1_deg, set_force_n, sim, swing, fric, model, arm, drift, theta, fidelity)
    finally:
        rig.world.close()


@dataclass(frozen=True)
class GraspResult:
    """A multi-phalanx validation grasp, averaged over the hold.

    Attributes:
        theta_target_deg: the pose the posts are placed for.
        phalanges: the phalanges with a post (1–3).
        sim_force_n: per finger, the simulated normal force on each phalanx [N].
        model_force_n: the model's forces (engaged stops included) from the measured state.
        paper_deletion_n: the paper's row-and-column deletion (stops ignored), for comparison.
        stops: the stops engaged in the measured state.
        theta_rad: the right finger's measured (θ1, θ2, θ3).
        max_loop_drift_m: the largest loop gap during the hold.
    """

    theta_target_deg: tuple[float, float, float]
    phalanges: tuple[int, ...]
    sim_force_n: dict[str, tuple[float, float, float]]
    model_force_n: tuple[float, float, float]
    paper_deletion_n: tuple[float, float, float]
    stops: tuple[str, ...]
    theta_rad: tuple[float, float, float]
    max_loop_drift_m: float

    @property
    def total_error(self) -> float:
        """(Σ sim − 2·Σ model) / (2·Σ model) over both fingers."""
        total = sum(sum(f) for f in self.sim_force_n.values())
        return total / (2.0 * sum(self.model_force_n)) - 1.0

    @property
    def worst_phalanx_error(self) -> float:
        """The largest |sim − model| / model over the phalanges with posts, both fingers."""
        return max(
            abs(f[i - 1] - self.model_force_n[i - 1]) / self.model_force_n[i - 1]
            for f in self.sim_force_n.values()
            for i in self.phalanges
        )


def measure_grasp(
    theta1_deg: float,
    theta3_deg: float,
    phalanges: tuple[int, ...],
    current_limit_a: float,
    *,
    fidelity: str = "linkage",
    settle_s: float = 5.0,
    average_s: float = 0.5,
    params: GLRobotParams = DEFAULT_PARAMS,
) -> GraspResult:
    """An enveloping validation grasp (the paper's multi-point test, Fig. 10-D, with
    known contact points): posts at the phalanx midpoints of ``phalanges`` for the pose
    (θ1, α_parallel − θ1, θ3). Posts on (2, 3) give contact-order case 2 (the intermediate
    stops the finger, the distal turns in), posts on (1, 3) case 3. The fingers start 2°
    open of θ1 and close at 60 rpm to ``current_limit_a``.
    """
    from glbench.mechanism.closing import engaged_stops
    from glbench.mechanism.statics import constrained_contact_forces, contact_forces

    p = params
    t1 = theta1_deg * _DEG
    target = (t1, p.alpha_parallel_rad - t1, theta3_deg * _DEG)
    world = World(settings_for(fidelity), seed=1, table=False)
    try:
        start = t1 - 2.0 * _DEG
        robot = robot_class(fidelity)(
            world, p, T_flange_to_world=SIDEWAYS, theta=(start, p.alpha_parallel_rad - start, 0.0)
        )
        lengths = (p.l1_m, p.l2_m, p.l3_m)
        fixture = SlidingPosts(
            world, SIDEWAYS, post_points(p, target, [0.5 * lengths[i - 1] for i in phalanges], phalanges)
        )
        rig = GripperRig(world, robot, MotorDriver(p, noise=False), obj=fixture.body, actors=[fixture])
        command = DriverCommand(speed_rpm=60.0, current_limit_a=current_limit_a)
        rig.run(command, settle_s)
        n = round(average_s / world.settings.timestep_s)
        names = ("proximal", "intermediate", "distal")
        sim = {"r": np.zeros(3), "l": np.zeros(3)}
        model = np.zeros(3)
        paper = np.zeros(3)
        drift = 0.0
        stops: tuple[str, ...] = ()
        theta = target
        for _ in range(n):
            rig.tick(command)
            truth = rig.truth()
            theta = truth.theta_rad["r"]
            for f in sim:
                sim[f] += np.array([truth.contacts[f][name].normal_n for name in names]) / n
            k = np.zeros(3)
            for i, name in enumerate(names):
                contact = truth.contacts["r"][name]
                if contact.touching:
                    k[i] = robot.contact_arm_m("r", name, contact.point_m)
            mask = tuple(bool(x > 0.0) for x in k)
            ta = float(crank_angle(p, *theta))
            tau_a = float(crank_torque(p, robot.nut_force_n(), ta))
            stops = engaged_stops(p, theta, tol_rad=0.3 * _DEG)
            model += constrained_contact_forces(p, tau_a, *theta, k, mask, stops).forces_n / n
            paper += contact_forces(p, tau_a, *theta, k, mask) / n
            drift = max(drift, robot.loop_drift_m())

        def tup(a: np.ndarray) -> tuple[float, float, float]:
            return (float(a[0]), float(a[1]), float(a[2]))

        return GraspResult(
            (theta1_deg, math.degrees(target[1]), theta3_deg),
            phalanges,
            {f: tup(v) for f, v in sim.items()},
            tup(model),
            tup(paper),
            stops,
            theta,
            drift,
        )
    finally:
        world.close()


ENVELOPING_CASES: tuple[tuple[float, float, tuple[int, ...], float], ...] = (
    (40.0, 30.0, (2, 3), 3.0),
    (45.0, 30.0, (2, 3), 3.0),
    (45.0, 20.0, (1, 3), 2.0),
)
"""(θ1 [deg], θ3 [deg], phalanges with posts, current limit [A]) of the enveloping
validation grasps: case 2 twice, case 3 once."""


def _fk_agreement(arm: str, n: int = 200, seed: int = 41) -> float:
    from glbench.robots.kinematics import ArmKinematics
    from glbench.sim.arm import load_arm_with_hand

    kin = ArmKinematics(arm)
    cid = pb.connect(pb.DIRECT)
    try:
        body, joints, links = load_arm_with_hand(kin, cid)
        rng = np.random.default_rng(seed)
        worst = 0.0
        for _ in range(n):
            q = rng.uniform(np.maximum(kin.lower, -np.pi), np.minimum(kin.upper, np.pi))
            for name, value in zip(kin.spec.joints, q, strict=True):
                pb.resetJointState(body, joints[name], float(value), physicsClientId=cid)
            for frame in (kin.spec.flange_link, "tcp", "r_distal"):
                state = pb.getLinkState(body, links[frame], computeForwardKinematics=True, physicsClientId=cid)
                worst = max(worst, float(np.abs(kin.fk(q, frame).position_m - np.array(state[4])).max()))
        return worst
    finally:
        pb.disconnect(cid)


def validation_report(
    *,
    poses_deg: tuple[float, ...] = (40.0, 50.0, 60.0),
    forces_n: tuple[float, ...] = (50.0, 125.0, 200.0),
    enveloping_cases: tuple[tuple[float, float, tuple[int, ...], float], ...] = ENVELOPING_CASES,
    convergence: bool = True,
) -> dict[str, object]:
    """Every figure of ``glbench validate`` as plain data."""
    pinches = [measure_pinch(t, f) for t in poses_deg for f in forces_n]
    with_friction = [measure_pinch(t, 125.0, friction=0.5) for t in poses_deg]

    def row(r: PinchResult) -> dict[str, object]:
        d = asdict(r)
        d["total_error"] = r.total_error
        d["worst_finger_error"] = r.worst_finger_error
        return d

    grasps = [measure_grasp(*case) for case in enveloping_cases]

    def grasp_row(g: GraspResult) -> dict[str, object]:
        d = asdict(g)
        d["total_error"] = g.total_error
        d["worst_phalanx_error"] = g.worst_phalanx_error
        return d

    report: dict[str, object] = {
        "fidelity": "linkage",
        "enveloping": [grasp_row(g) for g in grasps],
        "enveloping_max_total_error": max(abs(g.total_error) for g in grasps),
        "enveloping_max_phalanx_error": max(g.worst_phalanx_error for g in grasps),
        "settings": asdict(LINKAGE_SETTINGS),
        "frictionless_pinch": [row(r) for r in pinches],
        "frictionless_max_total_error": max(abs(r.total_error) for r in pinches),
        "frictionless_max_finger_error": max(r.worst_finger_error for r in pinches),
        "with_friction_0_5": [row(r) for r in with_friction],
        "with_friction_max_total_error": max(abs(r.total_error) for r in with_friction),
        "with_friction_max_swing_n": max(max(r.sim_force_swing_n.values()) for r in with_friction),
        "max_loop_drift_m": max(*(r.max_loop_drift_m for r in pinches), *(g.max_loop_drift_m for g in grasps)),
        "fk_pinocchio_vs_pybullet_max_m": {arm: _fk_agreement(arm) for arm in ("ur5", "panda")},
    }
    comparison = []
    for r in pinches:
        t = measure_pinch(r.theta1_deg, r.set_force_n, fidelity="transmission")
        comparison.append(
            {
                "theta1_deg": r.theta1_deg,
                "set_force_n": r.set_force_n,
                "linkage_total_n": sum(r.sim_force_n.values()),
                "transmission_total_n": sum(t.sim_force_n.values()),
                "linkage_swing_n": max(r.sim_force_swing_n.values()),
                "transmission_swing_n": max(t.sim_force_swing_n.values()),
                "total_difference": sum(t.sim_force_n.values()) / sum(r.sim_force_n.values()) - 1.0,
                "max_joint_difference_deg": max(
                    abs(a - b) / _DEG for f in ("r", "l") for a, b in zip(r.theta_rad[f], t.theta_rad[f], strict=True)
                ),
                "transmission_against_model": t.total_error,
            }
        )
    report["linkage_vs_transmission"] = comparison
    if convergence:
        base = LINKAGE_SETTINGS
        variants = {
            "default": base,
            "timestep_0.5ms": base.with_(timestep_s=5e-4),
            "iterations_300": base.with_(solver_iterations=300),
            "iterations_1000": base.with_(solver_iterations=1000),
            "inflation_10": base.with_(inertia_inflation=10.0),
            "inflation_100": base.with_(inertia_inflation=100.0),
            "mass_floor_0.02": base.with_(link_mass_floor_kg=0.02),
            "mass_floor_0.1": base.with_(link_mass_floor_kg=0.1),
        }
        study = {}
        for name, s in variants.items():
            r = measure_pinch(50.0, 125.0, settings=s)
            study[name] = {
                "sim_force_n": sum(r.sim_force_n.values()) / 2.0,
                "model_force_n": r.model_force_n,
                "total_error": r.total_error,
                "max_loop_drift_m": r.max_loop_drift_m,
            }
        report["convergence_50deg_125N"] = study
    return report
