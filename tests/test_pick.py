"""Pick-and-lift of the object set by GL-Robot on the UR5 from canonical grasps."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from glbench.errors import ParameterError
from glbench.objects import object_set
from glbench.objects.registry import ObjectSet
from glbench.robots.kinematics import ArmKinematics
from glbench.trials.pick import grip_force_n, plan_grasp, run_pick

OBJECTS = object_set()


@pytest.mark.parametrize("name", ["coin", "banana", "cylinder_switch_30deg", "hammer", "adjustable_wrench", "bowl"])
def test_gl_robot_lifts_objects_from_their_canonical_grasp(name):
    r = run_pick(name)
    assert r.outcome == "lifted", r
    assert r.lifted_m > 0.09
    assert r.rotation_rad < 0.1  # these stay put in the grip (< 6°)


def test_the_grip_force_carries_the_weight_and_its_moment():
    """N = 2.5 · m·g/(2μ) · (1 + 2·|d∥|/w + |d⊥|/r), r the pads' 5 mm torsion radius."""
    weight_rule = 2.5 * 1.0 * 9.81 / (2.0 * 0.5)
    assert grip_force_n(1.0, 0.5, 0.02) == pytest.approx(weight_rule)
    assert grip_force_n(1.0, 0.5, 0.02, (0.01, 0.0)) == pytest.approx(2.0 * weight_rule)  # d∥ = w/2
    assert grip_force_n(1.0, 0.5, 0.02, (0.0, -0.005)) == pytest.approx(2.0 * weight_rule)  # |d⊥| = r
    assert grip_force_n(100.0, 0.5, 0.02) == 300.0 and grip_force_n(0.001, 0.5, 0.02) == 3.0
    # tilted 30°, the weight's 0.5·m·g along the closing line unloads the upper pad by half
    assert grip_force_n(1.0, 0.5, 0.02, tilt_rad=math.pi / 6) == pytest.approx(weight_rule + 2.5 * 0.25 * 9.81)
    # the planner takes the centre of mass from the mesh: the hammer is pinched at it, the
    # bowl's rim 77 mm from it across its 3 mm wall
    hammer, bowl = OBJECTS.spec("hammer"), OBJECTS.spec("bowl")
    plan = plan_grasp(OBJECTS, "hammer", hammer.grasps[0])
    assert plan.force_n == pytest.approx(grip_force_n(hammer.mass_kg, hammer.friction, plan.width_m), rel=0.15)
    plan = plan_grasp(OBJECTS, "bowl", bowl.grasps[0])
    assert plan.force_n > 20.0 * grip_force_n(bowl.mass_kg, bowl.friction, plan.width_m)


def test_a_held_object_swings_with_the_shake():
    r = run_pick("coin", shake_m=0.02, shake_cycles=1)
    assert r.outcome == "lifted", r
    assert 0.018 < r.shake_excursion_m < 0.03  # it went where the hand went, ±20 mm
    assert run_pick("coin").shake_excursion_m == 0.0  # no shake unless asked


def test_the_paper_sheet_is_an_honest_failure():
    r = run_pick("paper_sheet")
    assert r.outcome != "lifted"
    assert r.lifted_m < 0.01


def test_a_fragile_object_is_closed_on_by_force_feedback_and_survives():
    """The egg (crush 30 N): GL-Robot's sensorless force feedback stops the close on the
    ms-lstm estimate and squeezes it less than the planner's current limit does."""
    crush = OBJECTS.spec("egg").fragile.crush_force_n
    feedback = run_pick("egg")  # a fragile object's default
    assert feedback.outcome == "lifted", feedback
    assert feedback.peak_squeeze_n < 0.85 * crush
    limit = run_pick("egg", controller="current-limit")
    assert limit.peak_squeeze_n > feedback.peak_squeeze_n + 3.0


def test_the_crisp_is_held_on_the_fall_of_the_closing_current():
    """The crisp (crush 5 N) is pinched at θ1 = 66.8°, where the springs assist the nut: a
    grip under 11.9 N only lowers the current. Read from that fall, the close stops at the
    planner's 3 N; the current limit's floor (0.35 A) crushes it."""
    crush = OBJECTS.spec("crisp").fragile.crush_force_n
    feedback = run_pick("crisp")
    assert feedback.outcome == "lifted", feedback
    assert feedback.peak_squeeze_n < crush
    assert run_pick("crisp", controller="current-limit", hold_s=0.0).outcome == "crushed"


def test_the_foam_brick_gives_between_locked_fingers_instead_of_wedging_them():
    """A rigid 28 g brick that pitched 3° between the self-locked pads grew 2.5 mm wider
    across them, and the solver pushed the grip to 2 kN at 0.35 A until the brick left
    the scene. The foam gives (11 N/mm between the pads): the grip stays what the close
    made, the current floor's ~80 N."""
    assert OBJECTS.spec("foam_brick").compression is not None
    r = run_pick("foam_brick", controller="current-limit")
    assert r.outcome == "lifted", r
    assert r.peak_squeeze_n < 120.0


def test_an_object_the_arm_cannot_carry_is_refused_before_it_moves():
    """30 kg at the tcp pointing down: the UR5's elbow (150 N·m) and wrist 1 (28 N·m)
    are over their limits wherever it stands, if the grasp may not be tilted."""
    objs = ObjectSet(OBJECTS.objects_dir)
    spec = objs.spec("dumbbell_30kg")
    rigid = tuple(dataclasses.replace(g, tilt_free_rad=0.0) for g in spec.grasps)
    objs.specs["dumbbell_30kg"] = dataclasses.replace(spec, grasps=rigid)
    r = run_pick("dumbbell_30kg", "grip_pinch", objects=objs)
    assert r.outcome == "arm_overload"
    assert "elbow_joint" in r.detail and "wrist_1_joint" in r.detail and r.lifted_m == 0.0
    assert r.distance_m == pytest.approx(0.45)


def test_a_heavy_bar_is_tilted_and_set_nearer_until_the_arm_carries_it():
    """The 30 kg dumbbell overloads the UR5 pointing down at 0.45 m; its grip may turn 30°
    about the bar. Turned 20° and set 0.40 m from the arm's base, the weight hangs
    nearer wrist 1's axis and the elbow's, every joint within its limit, and it lifts.
    The 25 kg dumbbell, which the arm carries as it is, is neither turned nor moved."""
    kin = ArmKinematics("ur5", fidelity="transmission")
    r = run_pick("dumbbell_30kg", "grip_pinch")
    assert r.outcome == "lifted", r
    assert math.degrees(r.plan.tilt_rad) == pytest.approx(20.0) and r.distance_m == pytest.approx(0.40)
    place = np.array([r.distance_m - 0.45, 0.0, 0.10])
    pose = kin.pointing_down(np.array(r.plan.tcp_m) + place, r.plan.yaw_rad, r.plan.tilt_rad)
    grasp = OBJECTS.spec("dumbbell_30kg").grasps[1]
    tilted = dataclasses.replace(grasp, tilt_rad=r.plan.tilt_rad)
    assert pose.rotation[:, 0] == pytest.approx(tilted.closing_direction)
    assert pose.rotation[:, 2] == pytest.approx(tilted.approach_direction)
    q = kin.ik(pose, np.array(kin.spec.home_rad))
    assert np.all(np.abs(kin.payload_torques(q, 30.0)) < kin.effort_limits)
    light = run_pick("dumbbell_25kg", "grip_pinch", hold_s=0.0)
    assert light.plan.tilt_rad == 0.0 and light.distance_m == pytest.approx(0.45)


def test_bad_grasp_or_controller_is_named():
    with pytest.raises(ParameterError, match="grasp"):
        run_pick("coin", "handle_pinch")
    with pytest.raises(ParameterError, match="controller"):
        run_pick("coin", controller="gentle")


@pytest.mark.slow
@pytest.mark.parametrize("name", OBJECTS.names())
def test_every_object_lifts_in_a_canonical_grasp(name):
    spec = OBJECTS.spec(name)
    results = [run_pick(name, g.name) for g in spec.grasps]
    for r in results:
        print(
            f"{name}/{r.grasp}: {r.outcome} lifted {r.lifted_m * 1e3:.1f} mm peak {r.peak_squeeze_n:.1f} N "
            f"hold {r.hold_squeeze_n:.1f} N mode {r.mode} rotation {r.rotation_rad:.2f} rad {r.detail}"
        )
    if any(not g.expect_lift for g in spec.grasps):
        assert all(r.outcome != "lifted" for r in results)
    else:
        assert any(r.outcome == "lifted" for r in results)
