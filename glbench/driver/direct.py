"""The servo driver of a back-drivable baseline gripper: one motor geared to the finger
joints, a velocity PI loop whose output current is clamped at the commanded limit (the
limit is the grip force, as on a Robotiq 2F-85: "the force setting … will fix the
maximum current sent to the motor", Robotiq 2F-85/2F-140 instruction manual, §4), a
current sensor with noise and an encoder.

Each control period the driver turns its encoder's speed estimate into a current, the
simulation applies the joint effort that current makes (the rotor's inertia, reflected
through the gear, is part of the finger joint's inertia there) and hands back the
joint's new value. The driver never imports the simulator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from glbench.driver.motor import CurrentNoise
from glbench.driver.types import DriverCommand, DriverReading, rpm_to_rad_s
from glbench.errors import ParameterError
from glbench.seeds import GaussianDraws
from glbench.seeds import rng as random_stream

__all__ = ["DirectDriveDriver", "DirectDriveParams"]


@dataclass(frozen=True)
class DirectDriveParams:
    """A baseline gripper's drive, stated at the finger joint.

    Attributes:
        effort_per_a: joint effort per amp of motor current (torque constant × gear
            ratio × efficiency) [N·m/A for a revolute joint, N/A for a prismatic one].
        gear_ratio: motor angle per unit of joint travel [rad/rad or rad/m].
        max_current_a: the driver's absolute current limit [A].
        rotor_inertia_kg_m2: the motor's rotor inertia [kg·m²]; the joint sees it times
            the gear ratio squared.
        joint_damping: the gear train's viscous loss at the joint.
        encoder_counts_per_rev: encoder resolution on the motor shaft.
        velocity_filter_s: time constant of the driver's speed estimate [s].
        velocity_bandwidth_rad_s: the velocity loop's crossover, ω_c [rad/s].
        noise: the current sensor's noise.
    """

    effort_per_a: float
    gear_ratio: float
    max_current_a: float
    rotor_inertia_kg_m2: float = 3.0e-6
    """A 30 mm-frame brushless rotor with its pinion: 2–5e-6 kg·m² (designed)."""
    joint_damping: float = 0.0
    """The gear train's viscous loss at the joint [N·m·s/rad or N·s/m]: once the current
    limit saturates the velocity loop, it is what damps the reflected rotor inertia
    against a compliant object."""
    encoder_counts_per_rev: int = 4096
    velocity_filter_s: float = 2.0e-3
    velocity_bandwidth_rad_s: float = 200.0
    """As GL-Robot's driver (:class:`glbench.driver.motor.MotorParams`)."""
    noise: CurrentNoise = field(default_factory=CurrentNoise)

    @property
    def reflected_inertia(self) -> float:
        """The rotor's inertia at the joint, J·N² [kg·m² or kg]."""
        return self.rotor_inertia_kg_m2 * self.gear_ratio**2

    @property
    def velocity_kp_a_per_rad_s(self) -> float:
        """Kp = J·ω_c / k_t, with k_t = effort per amp / N the motor's torque per amp."""
        return self.rotor_inertia_kg_m2 * self.velocity_bandwidth_rad_s * self.gear_ratio / self.effort_per_a

    @property
    def velocity_ki_a_per_rad(self) -> float:
        """Ki = Kp·ω_c / 5."""
        return self.velocity_kp_a_per_rad_s * self.velocity_bandwidth_rad_s / 5.0

    def __post_init__(self) -> None:
        for name in (
            "effort_per_a",
            "gear_ratio",
            "max_current_a",
            "rotor_inertia_kg_m2",
            "velocity_filter_s",
            "velocity_bandwidth_rad_s",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ParameterError(name, f"must be a finite number > 0, got {value!r}")
        if self.encoder_counts_per_rev < 1:
            raise ParameterError("encoder_counts_per_rev", "must be >= 1")
        if not (math.isfinite(self.joint_damping) and self.joint_damping >= 0.0):
            raise ParameterError("joint_damping", f"must be a finite number >= 0, got {self.joint_damping!r}")


class DirectDriveDriver:
    """The driver of a back-drivable gripper.

    Args:
        params: the drive.
        closing_sign: +1 if closing increases the joint value, −1 if it decreases it.
        joint_position: the joint's value at the start (the encoder's zero).
        seed: seed of the current-sensor noise.
        noise: False switches the current noise off (for tests).
    """

    def __init__(
        self,
        params: DirectDriveParams,
        closing_sign: float,
        joint_position: float,
        *,
        seed: int = 0,
        noise: bool = True,
    ) -> None:
        if closing_sign not in (1.0, -1.0):
            raise ParameterError("closing_sign", f"must be +1 or -1, got {closing_sign!r}")
        self.params = params
        self._sign = closing_sign
        self._q0 = joint_position
        self._noise_draws = GaussianDraws(random_stream(seed, "driver-noise"))
        self._dt = 0.0  # the period the speed filter's factor is for
        self._speed_factor = 0.0
        self._noise = noise
        self._command = DriverCommand(speed_rpm=0.0, current_limit_a=0.0)
        self._t = 0.0
        self._angle = 0.0  # motor angle since the start, closing positive [rad]
        self._last_counts = 0
        self._speed_estimate = 0.0
        self._integral = 0.0
        self._current = 0.0  # the winding current, closing positive [A]
        self._measured_current = 0.0

    def apply(self, command: DriverCommand) -> None:
        """Take a new set-point (speed mode; positive speed closes)."""
        if command.current_limit_a > self.params.max_current_a:
            raise ParameterError(
                "current_limit_a", f"{command.current_limit_a} A exceeds the driver's {self.params.max_current_a} A"
            )
        if command.target_position_rad is not None:
            raise ParameterError("target_position_rad", "this driver runs in speed mode only (None)")
        self._command = command

    def control(self, dt: float) -> float:
        """The velocity loop for the coming period of ``dt`` [s]: returns the joint effort
        the motor makes [N·m or N], signed as the joint's axis.
        """
        p = self.params
        limit = min(self._command.current_limit_a, p.max_current_a)
        error = rpm_to_rad_s(self._command.speed_rpm) - self._speed_estimate
        current = p.velocity_kp_a_per_rad_s * error + p.velocity_ki_a_per_rad * self._integral
        if abs(current) < limit or current * error < 0.0:
            self._integral += error * dt  # conditional integration: no wind-up at the limit
        self._current = min(max(current, -limit), limit)
        return self._sign * p.effort_per_a * self._current

    def sense(self, dt: float, joint_position: float) -> None:
        """Update the encoder, the speed estimate and the current sensor after a step of
        ``dt`` [s] that left the joint at ``joint_position``.
        """
        p = self.params
        self._t += dt
        self._angle = self._sign * (joint_position - self._q0) * p.gear_ratio
        counts = self._counts()
        raw = (counts - self._last_counts) * 2.0 * math.pi / p.encoder_counts_per_rev / dt
        self._last_counts = counts
        if dt != self._dt:
            self._dt, self._speed_factor = dt, 1.0 - math.exp(-dt / p.velocity_filter_s)
        self._speed_estimate += (raw - self._speed_estimate) * self._speed_factor
        measured = self._current
        if self._noise:
            measured += self._noise_draws.draw(p.noise.sigma0_a + p.noise.sigma_per_a * abs(self._current))
        self._measured_current = round(measured / p.noise.resolution_a) * p.noise.resolution_a

    def _counts(self) -> int:
        return math.floor(self._angle / (2.0 * math.pi) * self.params.encoder_counts_per_rev)

    def read(self) -> DriverReading:
        """The driver's telemetry now (current closing positive)."""
        return DriverReading(
            t=self._t,
            current_a=self._measured_current,
            encoder_rad=self._counts() * 2.0 * math.pi / self.params.encoder_counts_per_rev,
            velocity_rad_s=self._speed_estimate,
        )
