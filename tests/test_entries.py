"""Entries: the baseline grippers against their specifications, the drivers, the
estimators and controllers, and every default entry squeezing the force sensor."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from glbench.bench.calibration import CALIBRATION_PATH, calibrate_all, load_calibration
from glbench.bench.entries import DEFAULT_ENTRIES, GRIPPERS, Oracle, parse_entry
from glbench.bench.kinds import KINDS
from glbench.control import CurrentLimitClose, ForceFeedbackClose
from glbench.driver import DriverCommand, DriverReading
from glbench.driver.direct import DirectDriveDriver
from glbench.errors import AssetError, ParameterError
from glbench.io import dumps_json
from glbench.sensing import CurrentLinear, CurrentLinearCalibration, Estimate, GLRobotModel, GraspSetup
from glbench.sim.agreement import current_for_force
from glbench.sim.baseline import BaselineRig
from glbench.sim.fixtures import SensorBlock
from glbench.sim.franka_hand import FRANKA_HAND, FrankaHand
from glbench.sim.robotiq_like import ROBOTIQ_2F85_LIKE, Robotiq2F85Like
from glbench.sim.settings import settings_for
from glbench.sim.world import World

MOUNT = ((0.0, 0.0, 0.3), (0.0, 0.0, 0.0, 1.0))


def _stall_force(cls, gap_m: float, current_a: float, fidelity: str = "transmission") -> float:
    """Close ``cls`` on a sensor block ``gap_m`` thick at a current limit; the mean pad force."""
    world = World(settings_for(fidelity), seed=1, table=False)
    try:
        g = cls(world, MOUNT, gap_m + 0.004)
        block = SensorBlock(world, MOUNT, g.pad_centre_hand(gap_m), g.closing_axis_hand, gap_m)
        rig = BaselineRig(world, g, obj=block.body, actors=[block], noise=False)
        command = DriverCommand(speed_rpm=500.0, current_limit_a=current_a)
        forces = []
        for i in range(1600):
            rig.tick(command)
            if i >= 1200:
                forces.append(np.mean(rig.pad_normal_n()))
        assert abs(g.gap_m() - gap_m) < 1e-3
        return float(np.mean(forces))
    finally:
        world.close()


# --- the baselines against their specifications --------------------------------------


def test_robotiq_like_geometry_spans_its_85_mm_stroke():
    world = World(settings_for("transmission"), seed=0, table=False)
    try:
        g = Robotiq2F85Like(world, MOUNT, 0.05)
        assert g.gap_for_joint(g.joint_for_gap(0.0)) == pytest.approx(0.0, abs=1e-12)
        assert g.gap_for_joint(g.joint_for_gap(0.085)) == pytest.approx(0.085, abs=1e-12)
        assert g.gap_m() == pytest.approx(0.05, abs=1e-9)
        assert ROBOTIQ_2F85_LIKE.stroke_m == 0.085
    finally:
        world.close()


@pytest.mark.parametrize(("current_a", "force_n"), [(1.2, 235.0), (20.0 / 235.0 * 1.2, 20.0)])
def test_robotiq_like_grips_its_specified_20_to_235_n(current_a, force_n):
    # the spec's ends at the reference gap (the current limit sets the force)
    assert _stall_force(Robotiq2F85Like, ROBOTIQ_2F85_LIKE.reference_gap_m, current_a) == pytest.approx(
        force_n, rel=0.01
    )


def test_robotiq_like_force_per_amp_follows_its_four_bar():
    # F = τ / (L cos q): the same current grips harder where the knuckle is more inclined
    world = World(settings_for("transmission"), seed=0, table=False)
    g = Robotiq2F85Like(world, MOUNT, 0.05)
    world.close()
    for gap in (0.02, 0.08):
        simulated = _stall_force(Robotiq2F85Like, gap, 0.6)
        assert simulated == pytest.approx(g.force_for_current(0.6, gap), rel=0.01)
    spread = g.force_for_current(0.6, 0.08) / g.force_for_current(0.6, 0.02)
    assert spread > 1.05


def test_parallel_jaw_grips_its_specified_140_n_peak():
    assert _stall_force(FrankaHand, 0.04, 2.0) == pytest.approx(140.0, rel=0.01)
    assert FRANKA_HAND.stroke_m == 0.080


def test_the_parallel_jaw_is_the_franka_hand_of_example_robot_data():
    world = World(settings_for("transmission"), seed=0, table=False)
    try:
        g = FrankaHand(world, MOUNT, 0.03)
        import pybullet as pb

        names = {pb.getJointInfo(g.body, j, physicsClientId=world.client)[1].decode() for j in g.finger_joints}
        assert names == {"panda_finger_joint1", "panda_finger_joint2"}
        upper = [pb.getJointInfo(g.body, j, physicsClientId=world.client)[9] for j in g.finger_joints]
        assert upper == [0.04, 0.04]  # 2 × 40 mm = the 80 mm stroke
    finally:
        world.close()


# --- the driver -------------------------------------------------------------------------


def test_direct_drive_rejects_what_it_cannot_do():
    drive = Robotiq2F85Like.drive
    d = DirectDriveDriver(drive, -1.0, 0.2)
    with pytest.raises(ParameterError, match="current_limit_a"):
        d.apply(DriverCommand(speed_rpm=10.0, current_limit_a=drive.max_current_a + 0.1))
    with pytest.raises(ParameterError, match="target_position_rad"):
        d.apply(DriverCommand(speed_rpm=10.0, current_limit_a=0.5, target_position_rad=1.0))
    with pytest.raises(ParameterError, match="closing_sign"):
        DirectDriveDriver(drive, 0.5, 0.2)
    # the encoder counts from the start, closing positive
    d.sense(0.001, 0.2 - 0.01)
    assert d.read().encoder_rad == pytest.approx(0.01 * drive.gear_ratio, abs=2 * math.pi / 4096)


# --- estimators and controllers -----------------------------------------------------------


def _reading(t: float, current: float) -> DriverReading:
    return DriverReading(t=t, current_a=current, encoder_rad=0.0, velocity_rad_s=0.0)


def test_current_linear_is_its_line_and_inverts():
    est = CurrentLinear(CurrentLinearCalibration(50.0, 10.0, 0.05))
    for i in range(200):
        e = est.update(_reading(i * 5e-4, 2.0))
    assert e.force_n == pytest.approx(110.0)
    assert est.current_for_force(110.0) == pytest.approx(2.0)
    with pytest.raises(ParameterError, match="gain_n_per_a"):
        CurrentLinearCalibration(0.0, 0.0, 0.05)


def test_the_model_estimator_inverts_the_models_current():
    setup = GraspSetup(gap_m=0.0974181414529809)  # θ1 = 50°
    est = GLRobotModel(setup)
    assert math.degrees(est.theta1_rad) == pytest.approx(50.0, abs=1e-6)
    current = current_for_force(50.0, 120.0)
    assert est.current_for_force(120.0) == pytest.approx(current, rel=1e-9)
    for i in range(200):
        e = est.update(_reading(i * 5e-4, current))
    assert e.force_n == pytest.approx(120.0, rel=1e-6)


def test_the_oracle_only_measures():
    oracle = Oracle(lambda: 42.0)
    assert oracle.update(_reading(0.0, 1.0)).force_n == 42.0
    with pytest.raises(ParameterError, match="use force-feedback"):
        CurrentLimitClose(oracle, 50.0, 60.0, 3.0)


def test_force_feedback_slows_then_holds():
    c = ForceFeedbackClose(100.0, 60.0, 3.0)
    r = _reading(0.0, 0.0)
    assert c.step(r, Estimate(0.0, 10.0)).speed_rpm == 60.0
    assert c.step(r, Estimate(0.0, 75.0)).speed_rpm == pytest.approx(30.0)
    assert c.step(r, Estimate(0.0, 99.9)).speed_rpm == pytest.approx(6.0)
    assert c.step(r, Estimate(0.0, 100.0)).speed_rpm == 0.0
    assert c.step(r, Estimate(0.0, 50.0)).speed_rpm == 0.0  # holds once there
    assert c.step(r, Estimate(0.0, 50.0)).current_limit_a == 3.0


@pytest.mark.long
def test_the_shipped_calibration_is_a_fresh_one():
    shipped = json.loads(CALIBRATION_PATH.read_text())
    assert shipped == json.loads(dumps_json(calibrate_all()))
    for name in GRIPPERS:
        line = shipped["grippers"][name]
        assert line["rms_residual_n"] < 0.5  # each drive is linear in current at one gap


def test_a_missing_calibration_is_a_clear_error(tmp_path):
    with pytest.raises(AssetError, match="run `glbench calibrate`"):
        load_calibration("gl-robot", tmp_path / "none.json")
    bad = tmp_path / "bad.json"
    bad.write_text('{"grippers": {"gl-robot": {"gain_n_per_a": -1}}}')
    with pytest.raises(AssetError, match="no valid current-linear line for 'gl-robot'"):
        load_calibration("gl-robot", bad)


# --- every default entry on the force sensor ------------------------------------------------


def _squeeze(entry: str, set_force: float, theta1: float = 50.0, gap: float = 0.05) -> dict:
    kind = KINDS["squeeze"]
    params = kind.validate("t", {"theta1_deg": [theta1], "set_force_n": [set_force], "baseline_gap_m": [gap]})
    e = parse_entry(entry)
    (point,) = kind.points(params, e)
    r = kind.run(params, point, 3, "transmission", e)
    assert r.outcome == "success", r
    return r.figures


@pytest.mark.parametrize("entry", DEFAULT_ENTRIES)
def test_every_default_entry_squeezes_near_its_set_force(entry):
    f = _squeeze(entry, 100.0)
    # every entry lands within 15 % of 100 N; the oracle (the upper bound) within 3 %
    assert abs(f["deviation_rate"]) < (0.03 if "oracle" in entry else 0.15), f
    if entry.endswith("current-linear/current-limit"):
        assert abs(f["deviation_rate"]) < 0.02, f  # at its calibration pose it is exact


def test_a_set_force_beyond_the_grippers_range_is_out_of_range():
    kind = KINDS["squeeze"]
    params = kind.validate("t", {"theta1_deg": [50.0], "set_force_n": [200.0], "baseline_gap_m": [0.05]})
    e = parse_entry("parallel-jaw/current-linear/current-limit")
    (point,) = kind.points(params, e)
    assert kind.run(params, point, 1, "transmission", e).outcome == "out_of_range"


def test_current_linear_errs_off_its_calibration_pose_and_the_model_does_not():
    # GL-Robot's force per amp changes with θ1 (Eq. 34): a line calibrated at 50° sets too
    # much force at 40° and too little at 60°; the model, knowing θ1, stays within 10 %
    linear_40 = _squeeze("gl-robot/current-linear/current-limit", 100.0, theta1=40.0)
    linear_60 = _squeeze("gl-robot/current-linear/current-limit", 100.0, theta1=60.0)
    assert linear_40["deviation_rate"] > 0.15 and linear_40["deviation_n"] > 0
    assert linear_60["deviation_rate"] > 0.10 and linear_60["deviation_n"] < 0
    for theta1 in (40.0, 60.0):
        assert _squeeze("gl-robot/model/current-limit", 100.0, theta1=theta1)["deviation_rate"] < 0.10


def test_the_multi_point_squeeze_exposes_the_parallel_assumption():
    # wrapped around a cylinder (the intermediate and the distal pressing, the distal
    # sliding on it as it turns in), GL-Robot's grip is not the parallel statics the model
    # estimator assumes; closing on the true force, the oracle lands near it
    kind = KINDS["squeeze"]
    params = kind.validate("t", {"grasp": "enveloping", "theta1_deg": [40.0], "set_force_n": [150.0]})
    assert kind.points(params, parse_entry("parallel-jaw/current-linear/current-limit")) == []
    model = parse_entry("gl-robot/model/current-limit")
    (point,) = kind.points(params, model)
    r = kind.run(params, point, 1, "transmission", model)
    assert r.outcome == "success" and r.figures["deviation_rate"] > 0.15, r
    oracle = parse_entry("gl-robot/oracle/force-feedback")
    r = kind.run(params, point, 1, "transmission", oracle)
    assert r.outcome == "success" and abs(r.figures["deviation_rate"]) < 0.1, r
