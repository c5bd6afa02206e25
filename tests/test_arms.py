"""Arms from example-robot-data with GL-Robot at the flange: one URDF that PyBullet and
Pinocchio both load, whose forward kinematics agree; IK; gravity torques."""

import numpy as np
import pybullet as pb
import pytest

from glbench.errors import KinematicsError, ParameterError
from glbench.robots import ARMS, arm_spec, compose_urdf
from glbench.robots.kinematics import ArmKinematics, FramePose
from glbench.sim.arm import load_arm_with_hand


@pytest.fixture(scope="module", params=sorted(ARMS))
def arm(request):
    kin = ArmKinematics(request.param)
    cid = pb.connect(pb.DIRECT)
    body, joints, links = load_arm_with_hand(kin, cid)
    yield kin, cid, body, joints, links
    pb.disconnect(cid)


def test_registry_is_sorted_and_resolvable():
    assert list(ARMS) == sorted(ARMS)
    for name in ARMS:
        assert compose_urdf(name).is_file()
    with pytest.raises(ParameterError, match="unknown arm"):
        arm_spec("scara")


def test_pinocchio_fk_equals_pybullet_on_200_configurations(arm):
    kin, cid, body, joints, links = arm
    rng = np.random.default_rng(41)
    frames = [kin.spec.flange_link, "gl_flange", "palm", "tcp", "r_distal", "l_proximal"]
    worst_p, worst_r = 0.0, 0.0
    for _ in range(200):
        q = rng.uniform(np.maximum(kin.lower, -np.pi), np.minimum(kin.upper, np.pi))
        for name, value in zip(kin.spec.joints, q, strict=True):
            pb.resetJointState(body, joints[name], float(value), physicsClientId=cid)
        for frame in frames:
            state = pb.getLinkState(body, links[frame], computeForwardKinematics=True, physicsClientId=cid)
            rot_pb = np.array(pb.getMatrixFromQuaternion(state[5])).reshape(3, 3)  # PyBullet: xyzw
            pose = kin.fk(q, frame)
            worst_p = max(worst_p, float(np.abs(pose.position_m - np.array(state[4])).max()))
            worst_r = max(worst_r, float(np.abs(pose.rotation - rot_pb).max()))
    assert worst_p < 1e-6
    assert worst_r < 1e-6


def test_ik_reaches_a_reachable_target(arm):
    kin = arm[0]
    rng = np.random.default_rng(43)
    home = np.array(kin.spec.home_rad)
    for _ in range(10):
        q_true = np.clip(home + rng.normal(0.0, 0.3, kin.nq), kin.lower, kin.upper)
        target = kin.fk(q_true)
        q = kin.ik(target, home)
        reached = kin.fk(q)
        assert np.linalg.norm(reached.position_m - target.position_m) < 1e-4
        assert np.abs(reached.rotation - target.rotation).max() < 1e-4
    down = kin.pointing_down([0.0, 0.0, 0.30])
    q = kin.ik(down, home)
    assert kin.fk(q).rotation[:, 2] == pytest.approx([0.0, 0.0, -1.0], abs=1e-6)


def test_ik_on_an_unreachable_target_is_a_clear_error(arm):
    kin = arm[0]
    far = FramePose(np.eye(3), np.array([3.0, 0.0, 0.3]))
    with pytest.raises(KinematicsError, match="did not reach"):
        kin.ik(far, np.array(kin.spec.home_rad), max_iter=100)


def test_jacobian_is_the_derivative_of_fk(arm):
    kin = arm[0]
    q = np.array(kin.spec.home_rad)
    jac = kin.jacobian(q)
    h = 1e-7
    for i in range(kin.nq):
        dq = np.zeros(kin.nq)
        dq[i] = h
        dp = (kin.fk(q + dq).position_m - kin.fk(q - dq).position_m) / (2 * h)
        assert np.allclose(jac[:3, i], dp, atol=1e-6)


def test_gravity_torques_match_pybullet(arm):
    kin, cid, body, joints, _ = arm
    q = np.array(kin.spec.home_rad)
    for name, value in zip(kin.spec.joints, q, strict=True):
        pb.resetJointState(body, joints[name], float(value), physicsClientId=cid)
    movable = [
        j
        for j in range(pb.getNumJoints(body, physicsClientId=cid))
        if pb.getJointInfo(body, j, physicsClientId=cid)[2] != pb.JOINT_FIXED
    ]
    positions = [pb.getJointState(body, j, physicsClientId=cid)[0] for j in movable]
    pb.setGravity(0, 0, -9.81, physicsClientId=cid)
    tau = pb.calculateInverseDynamics(body, positions, [0.0] * len(movable), [0.0] * len(movable), physicsClientId=cid)
    by_name = {pb.getJointInfo(body, j, physicsClientId=cid)[1].decode(): t for j, t in zip(movable, tau, strict=True)}
    expected = np.array([by_name[n] for n in kin.spec.joints])
    assert np.allclose(kin.gravity(q), expected, rtol=1e-5, atol=1e-5)


def test_straight_line_keeps_orientation(arm):
    kin = arm[0]
    q0 = kin.ik(kin.pointing_down([0.0, 0.0, 0.25]), np.array(kin.spec.home_rad))
    path = kin.straight_line(q0, np.array([0.0, 0.0, 0.40]))
    for q in path:
        pose = kin.fk(q)
        assert pose.rotation[:, 2] == pytest.approx([0.0, 0.0, -1.0], abs=1e-6)
        assert pose.position_m[:2] == pytest.approx([0.0, 0.0], abs=1e-6)
    assert kin.fk(path[-1]).position_m[2] == pytest.approx(0.40, abs=1e-6)


def test_payload_torques_are_the_work_of_the_weight(arm):
    """A point mass at the tcp adds m·g·∂z_tcp/∂q_i to joint i (virtual work; the
    derivative by central differences of the forward kinematics)."""
    kin = arm[0]
    q = np.array(kin.spec.home_rad)
    added = kin.payload_torques(q, 2.0) - kin.gravity(q)
    h = 1e-6
    dz = [(kin.fk(q + h * e).position_m[2] - kin.fk(q - h * e).position_m[2]) / (2 * h) for e in np.eye(kin.nq)]
    assert np.allclose(added, 2.0 * 9.81 * np.array(dz), atol=1e-6)


def test_effort_limits_are_the_descriptions(arm):
    kin, cid, body, joints, _ = arm
    expected = [pb.getJointInfo(body, joints[n], physicsClientId=cid)[10] for n in kin.spec.joints]
    assert np.allclose(kin.effort_limits, expected)
