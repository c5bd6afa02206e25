"""The gripper abstraction (:mod:`glbench.grippers`): one registry, a spec and the
set-ups per gripper; a gripper registered from outside runs through every kind with no
kind, runner or calibration branching on its name.
"""

import dataclasses

import pytest

from glbench.bench.entries import parse_entry, reference_entry
from glbench.bench.kinds import KINDS
from glbench.errors import ParameterError
from glbench.grippers import GRIPPERS, GripperSpec, gripper, gripper_names, gripper_spec, register_gripper
from glbench.sim.franka_hand import FRANKA_HAND, FrankaHand
from glbench.sim.settings import FIDELITIES
from glbench.trials.grippers import BaselineOnBench

NAME = "throwaway-jaw"


class _ThrowawayJaw(FrankaHand):
    """A parallel jaw of its own name: the test's gripper, unknown to glbench."""

    spec = dataclasses.replace(FRANKA_HAND, name=NAME, description="a test's parallel jaw")


@pytest.fixture
def throwaway():
    register_gripper(BaselineOnBench(_ThrowawayJaw, 2.0, (0.25, 0.5, 1.0, 1.5, 2.0)))
    try:
        yield gripper(NAME)
    finally:
        GRIPPERS.unregister(NAME)


def test_the_registry_holds_the_built_in_grippers_with_their_specs():
    assert gripper_names()[:3] == ["gl-robot", "parallel-jaw", "robotiq-2f85-like"]
    for name in gripper_names():
        spec = gripper_spec(name)
        assert isinstance(spec, GripperSpec) and spec.name == name
        assert "parallel" in spec.grasps
    gl = gripper_spec("gl-robot")
    assert (gl.poses_by, gl.grasps, gl.on_arm) == ("theta1", ("parallel", "enveloping"), True)
    assert gl.speed({"speed_rpm": 60.0, "baseline_speed_m_s": 0.02}) == 60.0
    jaw = gripper_spec("parallel-jaw")
    assert (jaw.poses_by, jaw.grasps, jaw.on_arm) == ("gap", ("parallel",), True)
    assert jaw.speed({"speed_rpm": 60.0, "baseline_speed_m_s": 0.02}) == 0.02


def test_an_unknown_or_taken_gripper_name_is_a_clear_error(throwaway):
    with pytest.raises(ParameterError, match="unknown gripper 'nope'"):
        gripper("nope")
    with pytest.raises(ParameterError, match="registered already"):
        register_gripper(throwaway)
    with pytest.raises(ParameterError, match="unknown gripper 'nope' in 'nope/oracle/force-feedback'"):
        parse_entry("nope/oracle/force-feedback")


@pytest.mark.parametrize("fidelity", FIDELITIES)
def test_gl_robot_builds_each_set_up_at_the_fidelity_it_is_given(fidelity):
    from glbench.sim.fidelity import robot_class

    g = gripper("gl-robot")
    for bench in (
        g.squeeze_bench({"theta1_deg": 50.0}, 60.0, fidelity, 0),
        g.reference_bench(fidelity, 0),
        g.block_bench({"size_m": 0.06}, 60.0, fidelity, 0).squeeze,
        g.ring_bench(60.0, fidelity, 0).squeeze,
        g.cylinder_bench(40.0, 300.0, fidelity, 0).squeeze,
    ):
        try:
            assert type(bench.rig.robot) is robot_class(fidelity)
        finally:
            bench.rig.world.close()


def test_a_parallel_gripper_refuses_to_wrap_and_a_pose_it_does_not_take(throwaway):
    with pytest.raises(ParameterError, match="parallel grasps only"):
        throwaway.cylinder_bench(40.0, 300.0, "transmission", 0)
    with pytest.raises(ParameterError, match="gap_m"):
        throwaway.squeeze_bench({"theta1_deg": 50.0}, 0.02, "transmission", 0)


# every kind, with small parameters; None: the kind gives the gripper no trial
_TASKS = {
    "squeeze": ({"theta1_deg": [50.0], "set_force_n": [50.0], "baseline_gap_m": [0.05], "settle_s": 1.5}, "success"),
    "squeeze-enveloping": ({"grasp": "enveloping", "theta1_deg": [40.0], "set_force_n": [100.0]}, None),
    "pullout": (
        {"grasp": "parallel", "direction": ["axial"], "theta1_deg": [50.0], "set_force_n": [50.0],
         "baseline_gap_m": [0.05], "grasp_s": 1.5, "rate_m_s": 0.03, "cap_n": 100.0},
        "success",
    ),
    "pullout-enveloping": (
        {"grasp": "enveloping", "direction": ["radial"], "theta1_deg": [40.0], "set_force_n": [100.0]},
        None,
    ),
    "ring": ({"set_force_n": [30.0], "settle_s": 2.0}, "success"),
    "size-range": ({"sizes_m": [0.03], "cylinders_deg": [40.0], "set_force_n": 50.0, "grasp_s": 1.5}, "success"),
    "max-force": ({"direction": ["normal"], "theta1_deg": [50.0], "baseline_gap_m": [0.05], "grasp_s": 1.5}, "success"),
    "mode-switch": ({"theta1_deg": [40.0], "speed_rpm": [60.0]}, None),
    "pick-lift": ({"objects": ["rubiks_cube"], "lift_m": 0.05, "hold_s": 0.0, "shake_m": 0.0}, "success"),
}  # fmt: skip


def test_a_registered_gripper_runs_through_every_kind(throwaway):
    feedback = parse_entry(f"{NAME}/oracle/force-feedback")
    reference = parse_entry(reference_entry(NAME))
    ran = set()
    for task, (raw, expected) in _TASKS.items():
        kind = KINDS[task.removesuffix("-enveloping")]
        params = kind.validate(task, raw)
        entry = reference if kind.name in ("max-force", "mode-switch") else feedback
        points = kind.points(params, entry)
        if expected is None:
            assert points == [], task
            continue
        assert points, task
        outcome = kind.run(params, points[0], 0, "transmission", entry)
        assert outcome.outcome == expected, (task, outcome)
        ran.add(kind.name)
    assert ran == set(KINDS) - {"mode-switch"}
    # force feedback on the sensor lands on the set force: the gripper is really simulated
    squeeze = KINDS["squeeze"]
    params = squeeze.validate("squeeze", _TASKS["squeeze"][0])
    figures = squeeze.run(params, squeeze.points(params, feedback)[0], 0, "transmission", feedback).figures
    assert figures["measured_force_n"] == pytest.approx(50.0, abs=5.0)


def test_the_runner_schedules_by_the_gripper_spec(throwaway):
    from glbench.bench.runner import trial_cost

    class _Task:
        kind = "squeeze"

    def trial(entry):
        return type("T", (), {"task": _Task, "entry": entry})()

    assert trial_cost(trial(f"{NAME}/oracle/force-feedback")) == pytest.approx(
        0.5 * trial_cost(trial("gl-robot/oracle/force-feedback"))
    )
