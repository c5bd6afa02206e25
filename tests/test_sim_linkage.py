"""GL-Robot at fidelity ``linkage``: the physics the paper describes, measured."""

import math

import numpy as np
import pybullet as pb
import pytest

from glbench.driver import DriverCommand, MotorDriver
from glbench.errors import InvalidSimulation
from glbench.mechanism import DEFAULT_PARAMS as P
from glbench.sim.agreement import ENVELOPING_CASES, SIDEWAYS, measure_grasp, measure_pinch, pinch_rig
from glbench.sim.gl_robot import PAD_FRICTION, PAD_TORSION_RADIUS_M, GLRobotLinkage
from glbench.sim.rig import GripperRig
from glbench.sim.settings import LINKAGE_SETTINGS
from glbench.sim.world import World
from tests.conftest import DEG

FAST = DriverCommand(speed_rpm=900.0, current_limit_a=10.0)


def _free_rig(theta1_deg=25.0, **kw):
    world = World(LINKAGE_SETTINGS, seed=3, table=False)
    t1 = theta1_deg * DEG
    robot = GLRobotLinkage(world, T_flange_to_world=SIDEWAYS, theta=(t1, P.alpha_parallel_rad - t1, 0.0))
    return GripperRig(world, robot, MotorDriver(P, seed=3, noise=False), **kw)


def test_free_closing_keeps_the_distal_orientation():
    rig = _free_rig()
    worst = 0.0
    while rig.truth().theta_rad["r"][0] < 85 * DEG:
        rig.tick(FAST)
        for f in ("r", "l"):
            worst = max(worst, abs(sum(rig.truth().theta_rad[f]) - P.alpha_parallel_rad))
        assert rig.world.t < 5.0
    assert worst < 1.0 * DEG
    rig.world.close()


def _blocked_proximal_rig():
    """A fixed post under each proximal phalanx at θ1 = 45° (frictionless)."""
    rig = _free_rig(35.0)
    from glbench.sim.fixtures import POST_RADIUS_M, post_points

    posts = []
    for p in post_points(P, (45 * DEG, 45 * DEG, 0.0), [0.6 * P.l1_m], [1]):
        pos, orn = SIDEWAYS
        rot = np.array(pb.getMatrixFromQuaternion(orn)).reshape(3, 3)
        posts.append(rig.world.add_cylinder(POST_RADIUS_M, 0.05, tuple(np.array(pos) + rot @ p), friction=0.0))
    rig.obj = posts[0]
    return rig


def test_a_proximal_contact_makes_the_finger_envelop_and_the_springs_return_it():
    rig = _blocked_proximal_rig()
    rig.run(DriverCommand(speed_rpm=900.0, current_limit_a=6.0), 2.5)
    truth = rig.truth()
    t1, t2, t3 = truth.theta_rad["r"]
    assert t1 == pytest.approx(45 * DEG, abs=1.5 * DEG)  # the post stops the proximal phalanx
    assert truth.contacts["r"]["proximal"].touching and truth.mode("r") == "enveloping"
    assert t3 > 15 * DEG  # the distal phalanx turned in: the grasp switched to enveloping
    # release: open again; the springs bring the distal back onto its stop
    rig.run(DriverCommand(speed_rpm=-900.0, current_limit_a=6.0), 3.0)
    t1, t2, t3 = rig.truth().theta_rad["r"]
    assert t1 < 44 * DEG
    assert abs(t3) < 0.5 * DEG and abs(t1 + t2 - P.alpha_parallel_rad) < 0.5 * DEG
    rig.world.close()


def test_unpowered_motor_holds_the_fingers_under_100_n():
    rig = _free_rig(50.0)
    rig.run(DriverCommand(speed_rpm=0.0, current_limit_a=0.0), 0.2)
    before = rig.read().encoder_rad
    theta_before = rig.truth().theta_rad["r"][0]
    c = rig.world.client
    for _ in range(1000):  # 1 s of 50 N on each fingertip, pushing the fingers open
        for f in ("r", "l"):
            origin, rot = rig.robot.pad_frame(f, "distal")
            tip = origin + rot @ np.array([P.l3_m, 0.0, P.pad_offset_m])
            pb.applyExternalForce(
                rig.robot.body,
                rig.robot.link[f"{f}_distal"],
                list(-50.0 * rot[:, 2]),
                list(tip),
                pb.WORLD_FRAME,
                physicsClientId=c,
            )
        rig.tick(DriverCommand(speed_rpm=0.0, current_limit_a=0.0))
    counts = (rig.read().encoder_rad - before) / (2 * math.pi / rig.driver.motor.encoder_counts_per_rev)
    assert abs(counts) < 1.0
    assert rig.robot.nut_force_n() > 50.0  # the screw holds the nut against the load
    assert abs(rig.truth().theta_rad["r"][0] - theta_before) < 0.1 * DEG
    rig.world.close()


@pytest.mark.parametrize(("theta1_deg", "force_n"), [(40.0, 50.0), (50.0, 125.0), (60.0, 200.0)])
def test_eq34_against_the_simulated_pinch(theta1_deg, force_n):
    """Frictionless posts at the distal midpoints, on a fixture free to slide: the model's
    force (fed the measured joint angles and the nut's force) against the simulation."""
    r = measure_pinch(theta1_deg, force_n)
    assert abs(r.total_error) <= 0.05
    assert r.worst_finger_error <= 0.10
    for f in ("r", "l"):
        assert r.contact_arm_m[f] == pytest.approx(0.5 * P.l3_m, abs=1.5e-3)
        assert r.sim_friction_n[f] == pytest.approx(0.0, abs=1e-6)
    # an open-loop current-limit close lands near the force its stall torque predicts (the
    # screw's friction and the approach add 2–20 %); the accurate set force is the job of
    # force feedback
    assert r.sim_force_n["r"] == pytest.approx(force_n, rel=0.25)


def test_loop_drift_at_300_n_is_under_a_tenth_of_a_millimetre():
    r = measure_pinch(50.0, 150.0)
    assert sum(r.sim_force_n.values()) == pytest.approx(300.0, rel=0.15)
    assert r.max_loop_drift_m < 1.0e-4


def _trace(seed, noise=True, steps=300):
    rig = pinch_rig(50.0, seed=seed, noise=noise)
    out = []
    for _ in range(steps):
        r = rig.tick(DriverCommand(speed_rpm=600.0, current_limit_a=3.0))
        t = rig.truth()
        out.append((r.current_a, r.encoder_rad, r.velocity_rad_s, t.theta_rad["r"], t.total_normal_n()))
    rig.world.close()
    return out


def test_same_seed_same_trace_different_seed_different_noise():
    a, b, c = _trace(5), _trace(5), _trace(6)
    assert a == b
    assert [x[0] for x in a] != [x[0] for x in c]


def test_a_torn_loop_ends_the_trial_as_invalid():
    world = World(LINKAGE_SETTINGS.with_(loop_drift_tolerance_m=1e-9), seed=1, table=False)
    robot = GLRobotLinkage(world, T_flange_to_world=SIDEWAYS)
    rig = GripperRig(world, robot, MotorDriver(P, noise=False))
    with pytest.raises(InvalidSimulation) as info:
        rig.run(FAST, 0.1)
    assert info.value.reason == "loop_drift"
    world.close()


def test_a_transmission_finger_thrown_where_its_drive_cannot_reach_ends_the_trial_as_invalid():
    """A diverging simulation (an unstable drive spring threw the fingers around in the
    demo) ends as invalid, not in the slider-crank's math domain error."""
    from glbench.sim.settings import TRANSMISSION_SETTINGS
    from glbench.sim.transmission import GLRobotTransmission

    world = World(TRANSMISSION_SETTINGS, seed=3, table=False)
    robot = GLRobotTransmission(world, T_flange_to_world=SIDEWAYS)
    rig = GripperRig(world, robot, MotorDriver(P, seed=3, noise=False))
    for name, deg in (("proximal", -180.0), ("intermediate", -180.0), ("distal", 60.0)):
        pb.resetJointState(robot.body, robot.joint[f"r_{name}_joint"], deg * DEG, physicsClientId=world.client)
    with pytest.raises(InvalidSimulation) as info:
        rig.tick(DriverCommand(speed_rpm=0.0, current_limit_a=1.0))
    assert info.value.reason == "unreachable_pose"
    assert "finger r" in info.value.detail
    world.close()


def _distal_hold(stop_rows: str, friction: float) -> tuple[float, float]:
    """The right distal's contact force on the sliding posts at θ1 = 50°, 100 N set, at
    ``transmission``: its mean and its step-to-step spread over 0.1 s of the hold [N]."""
    from glbench.sim.settings import TRANSMISSION_SETTINGS

    settings = TRANSMISSION_SETTINGS.with_(stop_rows=stop_rows)
    pinch = measure_pinch(50.0, 100.0, settings=settings, fidelity="transmission", friction=friction, average_s=0.1)
    return pinch.sim_force_n["r"], pinch.sim_force_swing_n["r"]


def test_held_stop_rows_steady_the_pinch_and_friction_takes_its_cone_edge_share():
    """With Bullet's lapsing limit rows the distal, loaded onto its θ3 stop, is driven
    through it and back: its contact force swings. Held, it is steady, the frictionless
    force the same; with μ = 0.5 on the posts the pad slid in along its arc as the grip
    built, so friction took its cone's edge: the drive's work N·δn + μN·δt with
    δt/δn = cot θ1 leaves N = N0 / (1 + μ cot θ1), 0.70 of N0 at 50°."""
    lapsing_mean, lapsing_swing = _distal_hold("bullet", 0.0)
    held_mean, held_swing = _distal_hold("held", 0.0)
    held_friction_mean, held_friction_swing = _distal_hold("held", 0.5)
    assert lapsing_swing > 0.05 * lapsing_mean  # what it removes
    assert held_swing < 0.01 * held_mean and held_friction_swing < 0.01 * held_friction_mean
    assert held_mean == pytest.approx(lapsing_mean, rel=0.01)
    assert held_friction_mean == pytest.approx(held_mean / (1.0 + 0.5 / math.tan(50.0 * DEG)), rel=0.02)


def test_stop_rows_must_be_known():
    from glbench.errors import ParameterError

    with pytest.raises(ParameterError, match="stop_rows"):
        LINKAGE_SETTINGS.with_(stop_rows="soft")


def test_linkage_and_transmission_agree_on_the_same_grasp():
    results = {fid: measure_pinch(50.0, 125.0, fidelity=fid) for fid in ("linkage", "transmission")}
    link, trans = results["linkage"], results["transmission"]
    assert sum(trans.sim_force_n.values()) == pytest.approx(sum(link.sim_force_n.values()), rel=0.05)
    for f in ("r", "l"):
        for a, b in zip(link.theta_rad[f], trans.theta_rad[f], strict=True):
            assert abs(a - b) < 1.0 * DEG
    assert abs(trans.total_error) <= 0.05  # and the transmission agrees with Eq. 34 too


def test_free_closing_at_transmission_keeps_the_distal_orientation():
    from glbench.sim.settings import TRANSMISSION_SETTINGS
    from glbench.sim.transmission import GLRobotTransmission

    world = World(TRANSMISSION_SETTINGS, seed=3, table=False)
    t1 = 25 * DEG
    robot = GLRobotTransmission(world, T_flange_to_world=SIDEWAYS, theta=(t1, P.alpha_parallel_rad - t1, 0.0))
    rig = GripperRig(world, robot, MotorDriver(P, seed=3, noise=False))
    worst = 0.0
    while rig.truth().theta_rad["r"][0] < 85 * DEG:
        rig.tick(FAST)
        worst = max(worst, abs(sum(rig.truth().theta_rad["r"]) - P.alpha_parallel_rad))
        assert world.t < 5.0
    assert worst < 1.0 * DEG
    world.close()


def test_a_body_thrown_out_of_the_scene_ends_the_trial_as_invalid():
    world = World(LINKAGE_SETTINGS.with_(scene_radius_m=0.5), seed=1)
    body = world.add_box((0.02, 0.02, 0.02), (0.0, 0.0, 0.1), mass_kg=0.1)
    pb.resetBaseVelocity(body, [50.0, 0.0, 0.0], physicsClientId=world.client)
    with pytest.raises(InvalidSimulation) as info:
        for _ in range(200):
            world.step()
    assert info.value.reason == "left_scene"
    world.close()


def test_deep_penetration_ends_the_trial_as_invalid():
    world = World(LINKAGE_SETTINGS, seed=1)
    world.add_box((0.05, 0.05, 0.05), (0.0, 0.0, 0.02), mass_kg=1.0)  # 30 mm into the table
    with pytest.raises(InvalidSimulation) as info:
        world.step()
    assert info.value.reason == "penetration"
    world.close()


def _grasp_current(radius_m: float, start_deg: float, duration_s: float):
    """Close at 60 rpm on a fixed disc (centre 85 mm up: the intermediate phalanges meet
    it first) from θ1 = ``start_deg``; the driver's current trace and the enveloping flags."""
    from glbench.description.gl_robot import BODY
    from glbench.sim.agreement import robot_class
    from glbench.sim.settings import TRANSMISSION_SETTINGS

    world = World(TRANSMISSION_SETTINGS, seed=2, table=False)
    start = start_deg * DEG
    robot = robot_class("transmission")(
        world, P, T_flange_to_world=SIDEWAYS, theta=(start, P.alpha_parallel_rad - start, 0.0)
    )
    pos, orn = SIDEWAYS
    rot = np.array(pb.getMatrixFromQuaternion(orn)).reshape(3, 3)
    centre = np.array(pos) + rot @ np.array([0.0, 0.0, BODY.palm_height_m + 0.085])
    rig = GripperRig(world, robot, MotorDriver(P, seed=2), obj=world.add_cylinder(radius_m, 0.05, tuple(centre)))
    command = DriverCommand(speed_rpm=60.0, current_limit_a=8.0)
    current, enveloping = [], []
    for _ in range(round(duration_s / world.settings.timestep_s)):
        current.append(rig.tick(command).current_a)
        enveloping.append(rig.truth().mode("r") == "enveloping")
    theta1 = rig.truth().theta_rad["r"][0]
    world.close()
    return np.array(current), np.array(enveloping), theta1


def test_current_signature_of_grasps_at_60_rpm():
    """Paper, Figs. 5–6, fidelity transmission (for speed): the current fluctuates little
    while the fingers close freely, surges once the grasp switches to enveloping, and —
    grasping from the same start for the same time, as the paper's repeated grasps do —
    surges higher for the larger object, which the fingers meet earlier."""
    from glbench.mechanism.closing import Circle, close_on

    surge = {}
    for radius in (0.042, 0.048):
        model = close_on(P, Circle(0.0, 0.085, radius))
        assert model.case == 2
        current, enveloping, theta1 = _grasp_current(radius, 50.0, 5.0)
        switch = int(np.argmax(enveloping))
        assert 0 < switch < len(current) - 2000
        assert theta1 == pytest.approx(model.switch_theta1_rad, abs=0.5 * DEG)  # where the model switches
        free = current[switch // 2 : switch]
        assert free.std() < 0.1 and free.mean() < 0.5  # small fluctuation while closing freely
        surge[radius] = current[-1000:].mean() - free.mean()
        assert surge[radius] > 4 * free.mean()  # the surge at the switch to enveloping
    assert surge[0.048] > 2 * surge[0.042]  # larger object, larger surge


@pytest.mark.parametrize("case", [ENVELOPING_CASES[0], ENVELOPING_CASES[2]], ids=["case2", "case3"])
def test_eq34_with_its_stops_against_simulated_enveloping_grasps(case):
    """Two and three phalanges in contact with posts at known points: the model's forces
    per phalanx (the engaged parallelogram stop included) against the simulation."""
    g = measure_grasp(*case)
    assert g.stops == ("parallelogram",)
    for f in ("r", "l"):
        for i in g.phalanges:
            assert g.sim_force_n[f][i - 1] > 10.0  # every post carries load
    assert abs(g.total_error) <= 0.05
    assert g.worst_phalanx_error <= 0.10
    assert g.theta_rad == pytest.approx(tuple(x * DEG for x in g.theta_target_deg), abs=1.0 * DEG)


@pytest.mark.parametrize("load", [0.7, 1.4])
def test_a_pad_contact_resists_turning_with_mu_n_r(load):
    """A ball (one contact point, so no torsion from spread points) resting on a plate
    with the pads' contact settings, turned about the normal by ``load`` × μ·N·r: it
    holds below the bound and spins above it."""
    world = World(LINKAGE_SETTINGS, seed=0, table=False)
    c = world.client
    box = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=[0.05, 0.05, 0.01], physicsClientId=c)
    plate = pb.createMultiBody(0.0, box, basePosition=[0, 0, -0.01], physicsClientId=c)
    pb.changeDynamics(plate, -1, lateralFriction=PAD_FRICTION, spinningFriction=PAD_TORSION_RADIUS_M, physicsClientId=c)
    mass, radius, mu = 1.0, 0.02, 0.5
    sphere = pb.createCollisionShape(pb.GEOM_SPHERE, radius=radius, physicsClientId=c)
    ball = pb.createMultiBody(mass, sphere, basePosition=[0, 0, radius], physicsClientId=c)
    pb.changeDynamics(ball, -1, lateralFriction=mu, spinningFriction=0.0, rollingFriction=0.0, physicsClientId=c)
    bound = mu * mass * 9.81 * PAD_TORSION_RADIUS_M
    turned = 0.0
    for _ in range(round(0.5 / world.settings.timestep_s)):
        pb.applyExternalTorque(ball, -1, [0.0, 0.0, load * bound], pb.WORLD_FRAME, physicsClientId=c)
        world.step()
        turned += pb.getBaseVelocity(ball, physicsClientId=c)[1][2] * world.settings.timestep_s
    world.close()
    if load < 1.0:
        assert abs(turned) < 1.0 * DEG
    else:
        assert turned > 20.0 * DEG


def test_gl_robots_pads_carry_the_torsional_friction():
    world = World(LINKAGE_SETTINGS, seed=0, table=False)
    robot = GLRobotLinkage(world, T_flange_to_world=SIDEWAYS, theta=(25 * DEG, P.alpha_parallel_rad - 25 * DEG, 0.0))
    for finger in ("r", "l"):
        for phalanx in ("proximal", "intermediate", "distal"):
            info = pb.getDynamicsInfo(robot.body, robot.link[f"{finger}_{phalanx}"], physicsClientId=world.client)
            assert info[7] == pytest.approx(PAD_TORSION_RADIUS_M)  # spinning friction
    world.close()
