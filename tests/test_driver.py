"""The motor driver on its own (no simulator): loops, limits, sensors, the screw."""

import math

import numpy as np
import pytest

from glbench.driver import DriverCommand, MotorDriver, MotorParams, rpm_to_rad_s
from glbench.errors import ParameterError
from glbench.mechanism import DEFAULT_PARAMS as P

DT = 1e-3


def _run(driver, command, load_n, seconds):
    driver.apply(command)
    readings = []
    for _ in range(round(seconds / DT)):
        driver.step(DT, load_n)
        readings.append(driver.read())
    return readings


def test_speed_loop_tracks_60_rpm_under_load():
    d = MotorDriver(P, noise=False)
    r = _run(d, DriverCommand(speed_rpm=60.0, current_limit_a=10.0), 200.0, 0.5)
    assert r[-1].velocity_rad_s == pytest.approx(rpm_to_rad_s(60.0), rel=0.02)
    # the current carries the screw's driving torque, F·p/(2π η), plus the motor's friction
    expected = (
        200.0 * P.lead_screw_pitch_m / (2 * math.pi * P.lead_screw_efficiency) + 0.01 + 1e-4 * 2 * math.pi
    ) / 0.12
    assert r[-1].current_a == pytest.approx(expected, rel=0.05)


def test_current_limit_stalls_the_motor():
    d = MotorDriver(P, noise=False)
    r = _run(d, DriverCommand(speed_rpm=60.0, current_limit_a=2.0), 3000.0, 0.5)
    assert r[-1].current_a == pytest.approx(2.0, abs=0.01)
    assert d.shaft_speed_rad_s == 0.0


def test_the_screw_is_not_back_drivable():
    d = MotorDriver(P, noise=False)
    _run(d, DriverCommand(speed_rpm=0.0, current_limit_a=0.0), 0.0, 0.1)
    angle = d.shaft_angle_rad
    for load in (-5000.0, 5000.0):  # pulling either way on the nut, motor unpowered
        _run(d, DriverCommand(speed_rpm=0.0, current_limit_a=0.0), load, 0.5)
        assert d.shaft_angle_rad == angle


def test_current_noise_is_gaussian_and_grows_with_load():
    def spread(load_n):
        d = MotorDriver(P, seed=7)
        r = _run(d, DriverCommand(speed_rpm=60.0, current_limit_a=20.0), load_n, 3.0)[1000:]
        i = np.array([x.current_a for x in r])
        return float(np.mean(i)), float(np.std(i))

    (m0, s0), (m1, s1) = spread(0.0), spread(3000.0)
    assert m1 > m0
    noise = MotorParams().noise
    assert s0 == pytest.approx(noise.sigma0_a + noise.sigma_per_a * abs(m0), rel=0.15)
    assert s1 == pytest.approx(noise.sigma0_a + noise.sigma_per_a * abs(m1), rel=0.15)
    assert s1 > 2 * s0


def test_sensors_are_quantised():
    d = MotorDriver(P, seed=3)
    r = _run(d, DriverCommand(speed_rpm=80.0, current_limit_a=10.0), 100.0, 0.2)
    step = 2 * math.pi / d.motor.encoder_counts_per_rev
    for x in r[-20:]:
        assert x.encoder_rad / step == pytest.approx(round(x.encoder_rad / step), abs=1e-9)
        assert x.current_a / 0.01 == pytest.approx(round(x.current_a / 0.01), abs=1e-6)


def test_position_mode_reaches_the_target():
    d = MotorDriver(P, noise=False)
    r = _run(d, DriverCommand(speed_rpm=300.0, current_limit_a=10.0, target_position_rad=20.0), 100.0, 2.0)
    assert abs(r[-1].encoder_rad - 20.0) <= 2 * 2 * math.pi / d.motor.encoder_counts_per_rev


def test_same_seed_same_readings():
    a = _run(MotorDriver(P, seed=11), DriverCommand(60.0, 5.0), 100.0, 0.3)
    b = _run(MotorDriver(P, seed=11), DriverCommand(60.0, 5.0), 100.0, 0.3)
    c = _run(MotorDriver(P, seed=12), DriverCommand(60.0, 5.0), 100.0, 0.3)
    assert a == b and a != c


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"speed_rpm": math.nan, "current_limit_a": 1.0}, "speed_rpm"),
        ({"speed_rpm": 60.0, "current_limit_a": -1.0}, "current_limit_a"),
        ({"speed_rpm": 60.0, "current_limit_a": 1.0, "target_position_rad": math.inf}, "target_position_rad"),
    ],
)
def test_bad_commands_name_the_field(kwargs, field):
    with pytest.raises(ParameterError) as info:
        DriverCommand(**kwargs)
    assert info.value.field == field


def test_current_above_the_drivers_limit_is_refused():
    with pytest.raises(ParameterError, match="current_limit_a"):
        MotorDriver(P).apply(DriverCommand(60.0, 50.0))


def test_a_speed_above_the_drivers_limit_is_refused_either_way():
    driver = MotorDriver(P)
    driver.apply(DriverCommand(3000.0, 4.0))  # the fastest it takes
    for speed in (3000.5, -3001.0):
        with pytest.raises(ParameterError, match="speed_rpm"):
            driver.apply(DriverCommand(speed, 4.0))
