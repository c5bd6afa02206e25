"""The baseline grippers on the arms: bolted to the flange where the arm's model puts its
tool, the pick run with the entry's own estimator and controller, the comparison groups,
and the leaderboard's per-group and per-object tables.
"""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest

from glbench.bench.entries import parse_entry
from glbench.bench.kinds import KINDS
from glbench.bench.kinds.pick_lift import GROUPS
from glbench.bench.leaderboard import build_leaderboard, render_markdown
from glbench.grippers import gripper
from glbench.objects import object_set
from glbench.sim.settings import settings_for
from glbench.sim.world import World
from glbench.trials.pick import JawPreshape, default_close, run_pick

OBJECTS = object_set()
JAWS = ("parallel-jaw", "robotiq-2f85-like")


@pytest.mark.parametrize("arm", ["ur5", "panda"])
@pytest.mark.parametrize("name", JAWS)
def test_a_baseline_hand_sits_where_the_arm_model_puts_its_tool(name, arm):
    """The hand is a body of its own, fixed to the flange: its pads' midpoint (PyBullet)
    is the Pinocchio model's tcp, and the model carries the hand's own mass (a slide's
    reflected rotor inertia is inertia, not weight)."""
    hand = gripper(name).pick_hand()
    kin = hand.kinematics(arm, "transmission")
    q = kin.ik(kin.pointing_down(np.array([0.05, 0.02, 0.12]), 0.3), np.array(kin.spec.home_rad))
    world = World(settings_for("transmission"))
    try:
        plan = hand.plan(OBJECTS, "rubiks_cube", OBJECTS.spec("rubiks_cube").grasps[0])
        plan = type(plan)(**{**plan.__dict__, "preshape": JawPreshape(hand.cls.spec.reference_gap_m)})
        sim, _ = hand.build(world, kin, q, plan, 0)
        body = [b for b in range(pb.getNumBodies(physicsClientId=world.client)) if b not in (sim.body, world.table_id)]
        (hand_body,) = body
        pos, orn = pb.getBasePositionAndOrientation(hand_body, physicsClientId=world.client)
        info = pb.getDynamicsInfo(hand_body, -1, physicsClientId=world.client)
        inv = pb.invertTransform(info[3], info[4])
        frame = pb.multiplyTransforms(pos, orn, *inv)  # the hand frame (its URDF base link's)
        pads = hand.cls.pad_centre_hand(hand.cls.spec.reference_gap_m)
        mid = np.array(pb.multiplyTransforms(*frame, pads.tolist(), (0.0, 0.0, 0.0, 1.0))[0])
        tcp = kin.fk(q)
        assert np.linalg.norm(mid - tcp.position_m) < 1e-4
        closing = np.array(pb.getMatrixFromQuaternion(frame[1])).reshape(3, 3) @ np.array(hand.cls.closing_axis_hand)
        assert abs(float(closing @ tcp.rotation[:, 0])) > 0.9999  # the pads close along the tcp's x
        mass = hand.geometry().mass_kg
        assert mass == pytest.approx({"parallel-jaw": 0.76, "robotiq-2f85-like": 0.90}[name], abs=0.02)
    finally:
        world.close()


def test_the_parallel_jaw_picks_on_the_ur5_with_its_entrys_estimator():
    kind = KINDS["pick-lift"]
    entry = parse_entry("parallel-jaw/current-linear/current-limit")
    params = kind.validate("t", {"objects": ["rubiks_cube"], "lift_m": 0.1, "hold_s": 0.5, "shake_m": 0.0})
    (point,) = kind.points(params, entry)
    r = kind.run(params, point, 0, "transmission", entry)
    assert r.outcome == "success", r
    f = r.figures
    assert f["width_m"] == pytest.approx(0.057, abs=1e-3) and f["lifted_m"] > 0.09
    # the current-linear close stalls at its line's current for the plan's force
    assert 0.5 * f["set_force_n"] < f["hold_squeeze_n"] < 2.0 * f["set_force_n"] + 5.0, f


def test_the_robotiq_like_picks_on_the_panda():
    hand = gripper("robotiq-2f85-like").pick_hand()
    entry = parse_entry("robotiq-2f85-like/current-linear/current-limit")
    kind = KINDS["pick-lift"]
    params = kind.validate("t", {"objects": ["rubiks_cube"], "arm": "panda", "lift_m": 0.1, "hold_s": 0.5})
    r = kind.run(params, kind.points(params, entry)[0], 0, "transmission", entry)
    assert r.outcome == "success", r
    assert hand.fits(hand.plan(OBJECTS, "rubiks_cube", OBJECTS.spec("rubiks_cube").grasps[0]))


def test_a_grasp_wider_than_the_stroke_is_too_wide_and_not_tried():
    hand = gripper("parallel-jaw").pick_hand()
    r = run_pick("cube_125", hand=hand, close=default_close())
    assert r.outcome == "too_wide" and r.plan.width_m > hand.cls.spec.stroke_m
    assert not hand.fits(r.plan)


def test_every_entry_of_a_gripper_on_the_arm_gets_the_pick():
    kind = KINDS["pick-lift"]
    params = kind.validate("t", {"objects": ["coin", "egg"]})
    for name in ("gl-robot/oracle/force-feedback", "gl-robot/current-linear/current-limit", *(
        f"{j}/current-linear/current-limit" for j in JAWS
    )):  # fmt: skip
        assert [p["object"] for p in kind.points(params, parse_entry(name))] == ["coin", "egg"], name


def test_the_comparison_groups_are_what_their_definitions_say():
    def groups(name):
        return {g.name for g in GROUPS if g.holds(OBJECTS.spec(name))}

    assert groups("hammer") == {"tools", "heavy"}
    assert groups("power_drill") == {"tools", "heavy"}
    assert "tools" in groups("scissors") and "tools" not in groups("banana")
    assert groups("egg") == {"fragile"}
    assert "thin" in groups("coin") and "large" in groups("cube_125")
    assert groups("rubiks_cube") == set()


def _trial(entry, obj, outcome, groups):
    return {
        "trial_id": f"{entry}:{obj}",
        "task": "pick",
        "task_version": 1,
        "entry": entry,
        "point": {"object": obj, "grasp": "g"},
        "repeat": 0,
        "seed": 0,
        "outcome": outcome,
        "figures": {"expected_to_lift": "yes", "groups": groups},
        "error": None,
    }


def test_the_leaderboard_tabulates_the_pick_per_group_and_per_object():
    task = {"name": "pick", "version": 1, "kind": "pick-lift", "params": {"objects": ["hammer", "coin"]},
            "repeats": 1, "description": ""}  # fmt: skip
    gl, jaw = "gl-robot/model/current-limit", "parallel-jaw/current-linear/current-limit"
    trials = [
        _trial(gl, "hammer", "success", "tools,heavy"),
        _trial(gl, "coin", "success", "thin"),
        _trial(jaw, "hammer", "dropped_in_hold", "tools,heavy"),
        _trial(jaw, "coin", "no_contact", "thin"),
    ]
    report = {"suite": "s", "seed": 0, "fidelity": "transmission", "git_commit": None, "glbench_version": "0",
              "entries": [gl, jaw], "tasks": [task], "trials": trials}  # fmt: skip
    board = build_leaderboard([("r.json", report)])
    tables = {t["key"]: t for t in board["tables"]}
    assert tables["groups"]["rows"] == {
        "heavy": {gl: "1/1", jaw: "0/1"},
        "thin": {gl: "1/1", jaw: "0/1"},
        "tools": {gl: "1/1", jaw: "0/1"},
    }
    assert tables["objects"]["rows"]["hammer (g)"] == {gl: "lifted", jaw: "dropped_in_hold"}
    md = render_markdown(board)
    assert "## pick: lifted per group" in md and "| tools | 1/1 | 0/1 |" in md
    assert "| coin (g) | lifted | no_contact |" in md
