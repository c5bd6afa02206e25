"""The physics cannot make forces the drive cannot: every bench builds the GL-Robot of
the fidelity it names, the nut never carries more than the motor can push through the
screw while it drives, a trial where it does is invalid, and the largest normal force
is the model's at both fidelities."""

from __future__ import annotations

import pytest

from glbench.bench.kinds.max_force import MaxForce
from glbench.driver import MotorDriver
from glbench.driver.types import DriverCommand
from glbench.errors import InvalidSimulation, ParameterError
from glbench.mechanism import DEFAULT_PARAMS as P
from glbench.sim.agreement import SIDEWAYS, robot_class
from glbench.sim.rig import DRIVE_FORCE_TOLERANCE, DriveForceCheck
from glbench.sim.settings import FIDELITIES, settings_for
from glbench.sim.world import World


def _benches(fidelity: str):
    """Every bench that builds GL-Robot, each as (name, rig), at ``fidelity``."""
    from glbench.trials.pull import enveloping_bench, gl_block_bench, gl_cylinder_bench
    from glbench.trials.ring import ring_bench
    from glbench.trials.squeeze import squeeze_bench

    yield "squeeze", squeeze_bench("gl-robot", theta1_deg=50.0, gap_m=None, speed=60.0, fidelity=fidelity, seed=0).rig
    yield "enveloping squeeze", enveloping_bench(40.0, 300.0, fidelity, 0).rig
    yield "pull block", gl_block_bench(50.0, 60.0, fidelity, 0).squeeze.rig
    yield "pull cylinder", gl_cylinder_bench("cylinder_switch_40deg", 300.0, fidelity, 0).squeeze.rig
    yield "ring", ring_bench("gl-robot", 60.0, fidelity, 0).squeeze.rig


@pytest.mark.parametrize("fidelity", FIDELITIES)
def test_every_bench_builds_the_fidelity_it_names(fidelity):
    base = settings_for(fidelity)
    for name, rig in _benches(fidelity):
        try:
            assert type(rig.robot) is robot_class(fidelity), name
            s = rig.world.settings
            assert s.fidelity == fidelity, name
            # a bench may turn gravity off or raise the iterations, never the step or the model
            assert (s.timestep_s, s.inertia_inflation, s.stop_stiffness_nm_per_rad) == (
                base.timestep_s,
                base.inertia_inflation,
                base.stop_stiffness_nm_per_rad,
            ), name
            assert s.solver_iterations >= base.solver_iterations, name
        finally:
            rig.world.close()


@pytest.mark.parametrize("fidelity", FIDELITIES)
def test_calibration_squeezes_at_the_fidelity_it_names(fidelity, monkeypatch):
    from glbench.bench.calibration import calibrate
    from glbench.trials import squeeze

    seen = []

    def spy(bench, estimator, controller, *args):  # the wiring is the point, not the squeeze
        seen.append((type(bench.rig.robot), bench.rig.world.settings))
        current = controller.command.current_limit_a
        return squeeze.SqueezeResult(100.0 * current, 0.0, current)

    monkeypatch.setattr(squeeze, "run_squeeze", spy)
    calibrate("gl-robot", fidelity)
    assert seen and all(cls is robot_class(fidelity) and s == settings_for(fidelity) for cls, s in seen)


def test_a_gl_robot_refuses_a_world_of_the_other_fidelity():
    for fidelity, other in zip(FIDELITIES, reversed(FIDELITIES), strict=True):
        world = World(settings_for(other), table=False)
        try:
            with pytest.raises(ParameterError, match="fidelity"):
                robot_class(fidelity)(world, P, T_flange_to_world=SIDEWAYS)
        finally:
            world.close()


class _Turning(MotorDriver):
    """A driver whose rotor turns at a set speed (the check reads the plant)."""

    speed = 0.0

    @property
    def shaft_speed_rad_s(self) -> float:
        return self.speed


def _check(limit_a: float = 2.0) -> tuple[_Turning, DriveForceCheck]:
    driver = _Turning(P, noise=False)
    driver.apply(DriverCommand(speed_rpm=60.0, current_limit_a=limit_a))
    return driver, DriveForceCheck(driver, 5e-4)


def test_the_drive_check_passes_what_the_screw_can_push():
    driver, check = _check()
    driver.speed = 3.0
    for _ in range(200):
        check.update((1.0 + 0.9 * DRIVE_FORCE_TOLERANCE) * driver.push_capacity_n(2.0))


def test_the_drive_check_ends_a_trial_whose_nut_carries_more_while_the_motor_drives():
    driver, check = _check()
    driver.speed = 3.0
    with pytest.raises(InvalidSimulation, match="drive_force"):
        for _ in range(200):
            check.update((1.0 + 1.5 * DRIVE_FORCE_TOLERANCE) * driver.push_capacity_n(2.0))


def test_a_self_locked_screw_holds_loads_past_the_drive_up_to_the_structures_limit():
    driver, check = _check()
    driver.speed = 0.0
    # the structure carries what its drive pushes at the driver's 30 A: 3.6 N·m through
    # the screw, p/2π + r·(tan(λ + ρ') − tan λ) per newton
    assert check.structural_limit_n == pytest.approx(driver.push_capacity_n(30.0))
    assert check.structural_limit_n > 10.0 * driver.push_capacity_n(2.0)
    for _ in range(200):
        check.update(5.0 * driver.push_capacity_n(2.0))
        check.update(0.99 * check.structural_limit_n)
    with pytest.raises(InvalidSimulation, match="locked_load"):
        for _ in range(200):
            check.update(1.02 * check.structural_limit_n)


def test_the_locked_window_starts_again_when_the_motor_drives():
    driver, check = _check()
    for _ in range(5):  # at rest, then driving, each for less than a window at a time
        driver.speed = 0.0
        for _ in range(check.window - 2):
            check.update(1.5 * check.structural_limit_n)
        driver.speed = 3.0
        check.update(0.0)  # the step the rotor starts in is the rest's last
        check.update(0.0)


def _current_limit_squeeze(fidelity: str):
    """A 100 N current-limit squeeze of the sensor at θ1 = 50°, as a task runs it."""
    from glbench.bench.entries import parse_entry
    from glbench.bench.kinds import KINDS

    kind = KINDS["squeeze"]
    params = kind.validate("t", {"theta1_deg": [50.0], "set_force_n": [100.0], "settle_s": 2.0, "average_s": 0.3})
    entry = parse_entry("gl-robot/model/current-limit")
    (point,) = kind.points(params, entry)
    return kind.run(params, point, 0, fidelity, entry)


def test_a_trial_whose_drive_cannot_feel_its_load_is_invalid(monkeypatch):
    """A motor stepped on half the nut's force drives on at full speed into the sensor
    while the physics loads the nut past what the screw can transmit: the squeeze trial
    ends as ``invalid_simulation`` naming the drive force."""
    real_step = MotorDriver.step
    monkeypatch.setattr(MotorDriver, "step", lambda self, dt, force: real_step(self, dt, 0.5 * force))
    outcome = _current_limit_squeeze("linkage")
    assert outcome.outcome == "invalid_simulation"
    assert "drive_force" in str(outcome.figures["detail"])


def test_a_trial_whose_locked_screw_carries_more_than_the_structure_is_invalid(monkeypatch):
    """The same squeeze with the structure's limit put at 50 N: once the close stalls on
    the sensor, the self-locked nut carries its grip's several hundred newtons past it,
    and the trial ends as ``invalid_simulation`` naming the locked load."""
    real_init = DriveForceCheck.__init__

    def weak(self, *args, **kwargs):
        real_init(self, *args, **kwargs)
        self.structural_limit_n = 50.0

    monkeypatch.setattr(DriveForceCheck, "__init__", weak)
    outcome = _current_limit_squeeze("transmission")
    assert outcome.outcome == "invalid_simulation"
    assert "locked_load" in str(outcome.figures["detail"])


def _max_normal(fidelity: str, theta1_deg: float) -> float:
    from glbench.bench.entries import parse_entry

    kind = MaxForce()
    params = kind.validate("t", {"direction": ["normal"], "theta1_deg": [theta1_deg]})
    entry = parse_entry("gl-robot/model/current-limit")
    (point,) = kind.points(params, entry)
    outcome = kind.run(params, point, 0, fidelity, entry)
    assert outcome.outcome == "success", outcome
    return float(outcome.figures["max_force_n"])  # type: ignore[arg-type]


def _nominal(theta1_deg: float) -> float:
    """The model's distal-midpoint force at the motor's nominal torque (``glbench
    mechanism``'s ``force_nominal_n``)."""
    from glbench.mechanism.envelope import _pose_performance

    return _pose_performance(P, theta1_deg).force_nominal_n


@pytest.mark.parametrize("fidelity", FIDELITIES)
def test_the_quick_max_force_is_the_models(fidelity):
    """``max-force-quick``'s pose, θ1 = 50°: within 5 % of the model's ``force_nominal_n``."""
    assert _max_normal(fidelity, 50.0) == pytest.approx(_nominal(50.0), rel=0.05)


@pytest.mark.slow
@pytest.mark.parametrize("theta1_deg", [40.0, 50.0, 60.0])
@pytest.mark.parametrize("fidelity", FIDELITIES)
def test_the_max_force_is_the_models_at_every_pose(fidelity, theta1_deg):
    """Fig. 15's poses, both fidelities: within 5 % of ``force_nominal_n``."""
    measured = _max_normal(fidelity, theta1_deg)
    nominal = _nominal(theta1_deg)
    print(f"max-force {fidelity} θ1 = {theta1_deg:g}°: {measured:.1f} N, model {nominal:.1f} N")
    assert measured == pytest.approx(nominal, rel=0.05)
