"""The simulated instruments: force sensor, dynamometer, the elastic ring's law."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pybullet as pb
import pytest

from glbench.description.gl_robot import FINGERS
from glbench.mechanism.params import PHALANX_NAMES
from glbench.objects import object_set
from glbench.sim.fixtures import slide_body
from glbench.sim.instruments import (
    CylinderDynamometer,
    Dynamometer,
    ForceSensor,
    contact_normal_sum_n,
    force_sensor_rig,
)
from glbench.sim.objects import calibrate_compliant, render_calibrations
from glbench.sim.settings import settings_for
from glbench.sim.world import World

OBJECTS = object_set()


@pytest.mark.parametrize("mass_kg", [1.0, 10.2])
def test_force_sensor_reads_a_known_load_within_its_resolution(mass_kg):
    world = World(settings_for("transmission"), table=False)
    try:
        plate = world.add_box((0.05, 0.05, 0.01), (0.0, 0.0, 0.0))
        world.add_box((0.02, 0.02, 0.02), (0.0, 0.0, 0.0305), mass_kg=mass_kg)
        sensor = ForceSensor(world, plate)
        for _ in range(1000):
            world.step()
        load = mass_kg * world.settings.gravity_m_s2
        assert abs(sensor.reading_n() - load) <= sensor.resolution_n
    finally:
        world.close()


@pytest.mark.parametrize("mass_kg", [1.0, 10.2])
def test_cylinder_dynamometer_reads_a_known_load_within_its_resolution(mass_kg):
    """A block resting on the fixed cylinder stands in for both fingers' proximal
    phalanges: each finger's sum is the block's weight, and so is their mean."""
    world = World(settings_for("transmission"), table=False)
    try:
        c = world.client
        shape = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=0.04, height=0.1, physicsClientId=c)
        turned = pb.getQuaternionFromEuler([np.pi / 2, 0.0, 0.0])
        cylinder = pb.createMultiBody(0.0, shape, -1, [0.0, 0.0, 0.0], turned, physicsClientId=c)
        block = world.add_box((0.01, 0.01, 0.01), (0.0, 0.0, 0.0505), mass_kg=mass_kg)
        links = {f"{f}_{p}": (-1 if p == PHALANX_NAMES[0] else 7) for f in FINGERS for p in PHALANX_NAMES}
        gauge = CylinderDynamometer(world, cylinder, block, links)
        for _ in range(1000):
            world.step()
        load = mass_kg * world.settings.gravity_m_s2
        assert gauge.phalanx_normal_n("r")[1:] == (0.0, 0.0)  # nothing on the other "phalanges"
        assert abs(gauge.reading_n() - load) <= gauge.resolution_n
    finally:
        world.close()


def test_cylinder_dynamometer_reads_the_wrap_as_the_ground_truth():
    """GL-Robot wrapping the 40° graded cylinder: the dynamometer's reading is the
    ground truth's phalanx forces, a finger summed and the fingers averaged."""
    from glbench.driver import DriverCommand
    from glbench.trials.pull import enveloping_bench

    bench = enveloping_bench(40.0, 60.0, "transmission", 0)
    try:
        bench.rig.run(DriverCommand(speed_rpm=60.0, current_limit_a=2.0), 2.5)
        truth = bench.rig.truth()
        expected = 0.5 * truth.total_normal_n()
        assert truth.mode("r") == "enveloping" and expected > 50.0
        assert abs(bench.sensor_force_n() - expected) <= 0.5 * CylinderDynamometer.RESOLUTION_N + 1e-9
    finally:
        bench.rig.world.close()


def test_force_sensor_mounts_at_the_distal_midpoints():
    rig, sensor = force_sensor_rig(50.0, fidelity="transmission")
    try:
        assert sensor.reading_n() == 0.0  # mounted 1.5° open of contact
    finally:
        rig.world.close()


def _squeeze_and_pull(mu: float, normal_n: float, iterations: int) -> tuple[float, float]:
    """An object held between a wall and a slide-mounted pusher pressing with normal_n,
    pulled along z by the dynamometer; returns (slip force, μ·ΣN from ground truth)."""
    world = World(settings_for("transmission").with_(gravity_m_s2=0.0, solver_iterations=iterations), table=False)
    try:
        c = world.client
        wall = world.add_box((0.005, 0.03, 0.03), (-0.025, 0.0, 0.0), friction=1.0)
        obj = world.add_box((0.02, 0.015, 0.015), (0.0, 0.0, 0.0), mass_kg=0.2, friction=mu)
        shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=[0.005, 0.03, 0.03], physicsClientId=c)
        pusher = slide_body(world, shape, [0.025, 0.0, 0.0], [1.0, 0.0, 0.0], 0.5)
        pb.changeDynamics(pusher, 0, lateralFriction=1.0, physicsClientId=c)

        def push() -> None:
            v = pb.getJointState(pusher, 0, physicsClientId=c)[1]
            pb.setJointMotorControl2(pusher, 0, pb.TORQUE_CONTROL, force=-normal_n - 5.0 * v, physicsClientId=c)

        for _ in range(400):
            push()
            world.step()
        gauge = Dynamometer(world, obj, (0.0, 0.0, 1.0), lambda: (-0.025, 0.0, 0.0))
        normals = []
        for _ in range(round(8.0 / world.settings.timestep_s)):
            push()
            gauge.before_step()
            world.step()
            if gauge.slipped:
                break
            normals.append(contact_normal_sum_n(world, obj, wall) + contact_normal_sum_n(world, obj, pusher))
        assert gauge.slip_force_n is not None
        return gauge.slip_force_n, mu * float(np.mean(normals[-100:]))
    finally:
        world.close()


@pytest.mark.parametrize(("mu", "normal_n"), [(0.3, 20.0), (0.3, 80.0), (0.6, 80.0)])
def test_dynamometer_slip_force_is_mu_times_the_normal_force(mu, normal_n):
    # at the reference solver setting (500 iterations); see the next test for 50
    slip, expected = _squeeze_and_pull(mu, normal_n, 500)
    assert slip == pytest.approx(expected, rel=0.05)


def test_fifty_solver_iterations_under_resolve_static_friction():
    """Documented limitation: at the transmission fidelity's 50 iterations the held
    object creeps and slips early under large normal forces (pull tests need ≥ 200)."""
    slip, expected = _squeeze_and_pull(0.6, 80.0, 50)
    assert slip < 0.9 * expected


def test_elastic_ring_follows_its_law_within_2_percent():
    law = OBJECTS.spec("elastic_ring").compliant
    assert law is not None
    forces, deflections, _ = calibrate_compliant(OBJECTS, "elastic_ring")
    assert forces == tuple(float(f) for f in range(0, 101, 5))
    for f, d in zip(forces[1:], deflections[1:], strict=True):
        assert d == pytest.approx(law.deflection_m(f), rel=0.02)
    assert law.deflection_m(100.0) == pytest.approx(0.012, abs=1e-4)  # the stated 12 mm at 100 N


def test_committed_calibration_equals_a_fresh_one():
    for path, data in render_calibrations(OBJECTS).items():
        assert Path(path).read_bytes() == data
