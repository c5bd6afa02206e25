"""The closing current's fall where GL-Robot's springs assist the nut, and its reader."""

from __future__ import annotations

import math

import numpy as np
import pytest

from glbench.driver import DriverCommand, DriverReading, MotorDriver
from glbench.driver.motor import DEFAULT_MOTOR
from glbench.mechanism import DEFAULT_PARAMS
from glbench.sensing.base import Estimate
from glbench.sensing.dip import LEARN_S, STEADY_S, WINDOW_S, DipWatch
from glbench.sensing.model import ForceLine

THETA1 = math.radians(69.0)
DT = 0.0005
KT = DEFAULT_MOTOR.torque_constant_nm_per_a
FLOOR_A = DEFAULT_MOTOR.coulomb_friction_nm / KT


def _screw() -> tuple[float, float]:
    """(k, p/2π): the screw's friction torque per newton of nut load, and its ideal share."""
    r, lead, rho = DEFAULT_PARAMS.lead_screw_angles
    return r * (math.tan(lead + rho) - math.tan(lead)), DEFAULT_PARAMS.lead_screw_pitch_m / (2.0 * math.pi)


def test_the_plant_draws_less_current_as_an_assisting_nut_load_falls():
    """At a steady 30 rpm the driver's current is (F·p/2π + k·|F| + c + b·ω)/kt: against an
    assisting nut load (F < 0) it falls by (k − p/2π)/kt per newton as the load goes to 0,
    then rises by (k + p/2π)/kt — the V the dip reader relies on."""
    k, ideal = _screw()

    def mean_current(nut_force_n: float) -> float:
        driver = MotorDriver(DEFAULT_PARAMS, noise=False)
        driver.apply(DriverCommand(speed_rpm=30.0, current_limit_a=2.0))
        samples = []
        for i in range(4000):
            driver.step(DT, nut_force_n)
            if i >= 2000:
                samples.append(driver.read().current_a)
        return float(np.mean(samples))

    assist, half, zero, load = (mean_current(f) for f in (-60.0, -30.0, 0.0, 30.0))
    assert assist - half == pytest.approx(30.0 * (k - ideal) / KT, abs=0.011)  # the 10 mA quantum
    assert half - zero == pytest.approx(30.0 * (k - ideal) / KT, abs=0.011)
    assert load - zero == pytest.approx(30.0 * (k + ideal) / KT, abs=0.011)
    assert zero == pytest.approx(FLOOR_A, abs=0.011)


class _Parallel:
    """An estimator that sees nothing, in parallel mode at THETA1."""

    name = "blind"

    def update(self, reading: DriverReading) -> Estimate:
        return Estimate(reading.t, 0.0, mode="parallel", theta1_rad=THETA1)

    def current_for_force(self, force_n: float) -> float | None:
        return None


def _falling_a_per_n() -> float:
    k, ideal = _screw()
    return ForceLine(THETA1).a_per_n * (k - ideal) / (k + ideal)


def _run(watch: DipWatch, current, speed, until_s: float) -> list[tuple[float, float]]:
    out = []
    for i in range(round(until_s / DT)):
        t = i * DT
        out.append((t, watch.update(DriverReading(t, current(t), 0.0, speed(t))).force_n))
    return out


def test_a_fall_below_the_free_closing_level_reads_as_force_on_the_falling_slope():
    """Free closing at 0.2 A, then a contact loading 10 N/s from t0: the reading follows
    the force half a window late; nothing is read before the level is learned."""
    t0 = 0.6
    slope = _falling_a_per_n()
    assert slope == pytest.approx(0.0106, rel=0.02)  # 10.6 mA/N at 69°

    def force(t: float) -> float:
        return max(0.0, 10.0 * (t - t0))

    watch = DipWatch(_Parallel())
    out = _run(watch, lambda t: 0.2 - slope * force(t), lambda t: 3.1, 1.0)
    for t, f in out:
        if t < t0:
            assert f == pytest.approx(0.0, abs=1e-9)
        elif t > t0 + WINDOW_S:
            assert f == pytest.approx(force(t - 0.5 * WINDOW_S), abs=0.02)
    # a dip before the level is learned is not read
    early = DipWatch(_Parallel())
    out = _run(early, lambda t: 0.1 if t > 0.5 * (STEADY_S + LEARN_S) else 0.2, lambda t: 3.1, STEADY_S + LEARN_S)
    assert all(f == 0.0 for _, f in out)


def test_the_reading_holds_while_the_motor_stands_and_stops_at_the_nut_loads_zero():
    """Stopped, the self-locking screw holds the grip and the current says nothing of it:
    the reading keeps its last value. It never exceeds the force F0 at which the nut
    load passes zero (the current's floor c/kt): beyond it the current rises again."""
    slope = _falling_a_per_n()
    watch = DipWatch(_Parallel())
    # 4 N of fall, then the motor stops and the current drops to zero
    out = _run(
        watch,
        lambda t: 0.2 - (slope * 4.0 if t > 0.6 else 0.0) if t < 0.8 else 0.0,
        lambda t: 3.1 if t < 0.8 else 0.0,
        1.0,
    )
    assert out[-1][1] == pytest.approx(4.0, abs=0.02)
    watch = DipWatch(_Parallel())
    out = _run(watch, lambda t: 0.2 if t < 0.6 else FLOOR_A - 0.05, lambda t: 3.1, 0.8)
    f0 = ForceLine(THETA1).force_n(FLOOR_A)
    assert out[-1][1] == pytest.approx(f0)
    assert 10.0 < f0 < 12.0  # 11.1 N at 69°


def test_a_slowing_rotor_is_not_read_as_a_contact():
    """A rotor slowing from 3.1 rad/s to 1 rad/s in 20 ms needs J·α/kt less current; the
    reader takes it off and reads nothing."""
    j = DEFAULT_MOTOR.rotor_inertia_kg_m2
    accel = -2.1 / 0.02

    def speed(t: float) -> float:
        return 3.1 if t < 0.6 else max(1.0, 3.1 + accel * (t - 0.6))

    def current(t: float) -> float:
        slowing = 0.6 <= t < 0.62
        return 0.2 + (j * accel / KT if slowing else 0.0)

    out = _run(DipWatch(_Parallel()), current, speed, 0.7)
    assert max(f for _, f in out) < 0.6  # a 44 mA dip would read 4 N uncorrected


def test_a_fall_that_passes_is_not_learned_as_the_free_closing_level():
    """A 2 N fall for 50 ms, then the free close again, then another: the first fall's
    samples are not taken into the level, and the second reads 2 N (learning them would
    have lowered the level 5.3 mA and under-read it by 0.3 N)."""
    slope = _falling_a_per_n()

    def current(t: float) -> float:
        return 0.2 - slope * 2.0 if 0.6 <= t < 0.65 or t >= 0.85 else 0.2

    out = _run(DipWatch(_Parallel()), current, lambda t: 3.1, 0.95)
    assert max(f for t, f in out if 0.6 + 0.01 < t < 0.65) == pytest.approx(2.0, abs=0.02)
    assert max(f for t, f in out if 0.65 + WINDOW_S < t < 0.85) < 1e-9
    assert out[-1][1] == pytest.approx(2.0, abs=0.02)
