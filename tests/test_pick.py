"""Pick-and-lift of the object set by GL-Robot on the UR5 from canonical grasps."""

from __future__ import annotations

import pytest

from glbench.errors import ParameterError
from glbench.objects import object_set
from glbench.sim.pick import grip_force_n, plan_grasp, run_pick

OBJECTS = object_set()


@pytest.mark.parametrize("name", ["coin", "banana", "cylinder_switch_30deg", "hammer", "adjustable_wrench"])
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
    # the planner takes the centre of mass from the mesh: the hammer is pinched at it, the
    # bowl's rim 75 mm from it across a 5.6 mm wall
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


def test_an_object_the_arm_cannot_carry_is_refused_before_it_moves():
    """30 kg at the tcp pointing down: the UR5's elbow (150 N·m) and wrist 1 (28 N·m)
    are over their limits wherever it stands; the 25 kg dumbbell is within them."""
    r = run_pick("dumbbell_30kg", "grip_pinch")
    assert r.outcome == "arm_overload"
    assert "elbow_joint" in r.detail and "wrist_1_joint" in r.detail and r.lifted_m == 0.0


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
