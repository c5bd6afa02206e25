"""Set-ups the estimator was not trained on: the prisms inscribed in the graded cylinders
(enveloped) and a force sensor whose faces have friction (pinched)."""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb
import pytest

from glbench.bench.kinds.squeeze import SECTIONS, Squeeze
from glbench.errors import ParameterError, TaskSpecError
from glbench.mechanism import DEFAULT_PARAMS
from glbench.mechanism.closing import first_contact
from glbench.objects import object_set
from glbench.objects.family import FAMILY_DEG, HELD_OUT_DEG, placement, prism_section, section_area_ratio
from glbench.sim.settings import settings_for
from glbench.sim.world import PRISM_COLLISION_MARGIN_M, World
from glbench.trials.squeeze import squeeze_bench

CASE2_DEG = [d for d in sorted((*FAMILY_DEG, *HELD_OUT_DEG)) if d >= 35]


@pytest.mark.parametrize("sides", [4, 6])
def test_a_prism_inscribed_in_a_case_2_cylinder_switches_where_the_cylinder_does(sides):
    for deg in CASE2_DEG:
        spec = object_set().spec(f"cylinder_switch_{deg}deg")
        assert spec.mode_switch is not None
        p = placement(deg)
        assert p.case == 2
        section = prism_section(sides, 0.5 * spec.size_m[0], spec.mode_switch.center_height_m)
        case, theta1 = first_contact(DEFAULT_PARAMS, section, steps=240)  # type: ignore[misc]
        assert case == 2, deg
        assert math.degrees(theta1) == pytest.approx(deg, abs=0.01), deg


def test_a_prism_of_a_case_3_cylinder_is_refused_and_so_is_friction_or_a_prism_out_of_place():
    kind = Squeeze()
    base = {"grasp": "enveloping", "set_force_n": [100.0]}
    assert placement(31).case == 3
    with pytest.raises(TaskSpecError, match=r"params\.theta1_deg: 31°: .*case 3"):
        kind.validate("t", {**base, "section": "square", "theta1_deg": [41.0, 31.0]})
    with pytest.raises(TaskSpecError, match=r"params\.section: .*enveloping"):
        kind.validate("t", {"set_force_n": [100.0], "theta1_deg": [50.0], "section": "hexagon"})
    with pytest.raises(TaskSpecError, match=r"params\.sensor_friction: .*parallel grasp only"):
        kind.validate("t", {**base, "theta1_deg": [41.0], "sensor_friction": 0.3})
    with pytest.raises(TaskSpecError, match=r"params\.section: "):
        kind.validate("t", {**base, "theta1_deg": [41.0], "section": "octagon"})
    assert kind.validate("t", {**base, "theta1_deg": [41.0], "section": "square"})["section"] == "square"
    assert set(SECTIONS.values()) == {0, 4, 6}


def _reach_m(world: World, body: int, direction: np.ndarray) -> float:
    """How far [m] the body's collision shape reaches from the origin along unit
    ``direction``, read with a 1 mm probe sphere 20 mm beyond it."""
    c = world.client
    probe = pb.createMultiBody(0.0, pb.createCollisionShape(pb.GEOM_SPHERE, radius=0.001, physicsClientId=c), -1,
                               (0.2 * direction).tolist(), physicsClientId=c)  # fmt: skip
    gap = min(p[8] for p in pb.getClosestPoints(body, probe, 0.5, physicsClientId=c))
    pb.removeBody(probe, physicsClientId=c)
    return 0.2 - 0.001 - float(gap)


@pytest.mark.parametrize("sides", [4, 6])
def test_a_prism_collides_at_its_stated_size(sides):
    # a hull from createCollisionShape collides PyBullet's 1 mm margin beyond its faces
    radius, length = 0.05, 0.06
    world = World(settings_for("transmission"), table=False)
    try:
        body = world.add_prism(sides, radius, length, (0.0, 0.0, 0.0), mass_kg=0.2)
        corner = _reach_m(world, body, np.array([1.0, 0.0, 0.0]))
        face_dir = np.array([math.cos(math.pi / sides), math.sin(math.pi / sides), 0.0])
        face = _reach_m(world, body, face_dir)
        end = _reach_m(world, body, np.array([0.0, 0.0, 1.0]))
        rounding = PRISM_COLLISION_MARGIN_M * (1.0 / math.cos(math.pi / sides) - 1.0)
        assert corner == pytest.approx(radius - rounding, abs=2e-5)
        assert corner == pytest.approx(radius, abs=2e-4)
        assert face == pytest.approx(radius * math.cos(math.pi / sides), abs=2e-5)
        assert end == pytest.approx(0.5 * length, abs=2e-5)
        with pytest.raises(ParameterError, match="sides"):
            world.add_prism(2, radius, length, (0.0, 0.0, 0.0))
    finally:
        world.close()
    assert section_area_ratio(4) == pytest.approx(2.0 / math.pi)
    assert section_area_ratio(6) == pytest.approx(3.0 * math.sqrt(3.0) / (2.0 * math.pi))


@pytest.mark.parametrize(("gripper", "pose"), [("gl-robot", {"theta1_deg": 50.0}), ("parallel-jaw", {"gap_m": 0.04})])
def test_the_sensor_faces_get_the_friction_the_task_sets(gripper, pose):
    speed = 60.0 if gripper == "gl-robot" else 0.02
    for friction in (0.0, 0.6):
        bench = squeeze_bench(gripper, theta1_deg=pose.get("theta1_deg"), gap_m=pose.get("gap_m"), speed=speed,
                              fidelity="transmission", seed=0, sensor_friction=friction)  # fmt: skip
        try:
            world, body = bench.rig.world, bench.rig.obj
            assert body is not None
            assert pb.getDynamicsInfo(body, 0, physicsClientId=world.client)[1] == pytest.approx(friction)
        finally:
            bench.rig.world.close()
    with pytest.raises(ParameterError, match="sensor_friction"):
        squeeze_bench(gripper, theta1_deg=pose.get("theta1_deg"), gap_m=pose.get("gap_m"), speed=speed,
                      fidelity="transmission", seed=0, sensor_friction=-0.1)  # fmt: skip


def test_the_sensing_suite_holds_the_held_out_shapes_speeds_and_frictions():
    from glbench.bench.spec import load_suite

    tasks = {t.name: t for t in load_suite("sensing").tasks}
    params = [t.params for t in tasks.values() if t.kind == "squeeze"]
    sections = {p["section"] for p in params if p["grasp"] == "enveloping"}
    assert {"cylinder", "square", "hexagon"} <= sections
    pinches = [p for p in params if p["grasp"] == "parallel"]
    assert {52.0, 60.0, 78.0} <= {p["speed_rpm"] for p in pinches}
    assert {0.0, 0.3, 0.9} <= {p["sensor_friction"] for p in pinches}
    for p in params:  # the prisms' angles are all case 2, and they have time to wrap
        if p["section"] != "cylinder":
            assert min(p["theta1_deg"]) >= 35.0 and p["settle_s"] >= 8.0
