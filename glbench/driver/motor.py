"""GL-Robot's motor and its driver, as a real servo driver behaves (paper, section
III-A: current, velocity and position loops around a brushless motor with an encoder).

The *plant* — motor rotor, lead screw with its friction, the nut force from the
linkage — is stepped by the simulation, which passes in the nut force it measured. The
*driver* — cascaded position → velocity → current loops, current limit, the current
sensor with its noise, the encoder — is what an estimator or controller talks to, and
it reports only :class:`~glbench.driver.types.DriverReading`.

Lead screw. With lead angle λ, friction angle ρ' = atan(μ / cos β) and pitch radius
r = d2/2, moving the nut against an axial load F takes a screw torque
F·r·tan(λ + ρ') when the motor drives the load and F·r·tan(λ − ρ') when the load
drives (both as torques resisting the motion). The first is F·p/(2π) plus a friction
F·r·(tan(λ + ρ') − tan λ); GL-Robot's screw has ρ' > λ, so the friction torque always
exceeds the back-driving torque F·p/(2π): the load can never turn the motor (paper:
"non-back-drivability"), and an unpowered gripper holds its pose.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from glbench.driver.types import DriverCommand, DriverReading, rpm_to_rad_s
from glbench.errors import ParameterError
from glbench.mechanism.params import GLRobotParams
from glbench.seeds import GaussianDraws
from glbench.seeds import rng as random_stream

__all__ = ["DEFAULT_MOTOR", "CurrentNoise", "MotorDriver", "MotorParams"]


@dataclass(frozen=True)
class CurrentNoise:
    """Gaussian noise of the measured current: σ = sigma0 + sigma_per_a·|i| (paper,
    section III-B: "the current presents a Gaussian distribution … with the load
    increasing, the standard deviation σ … will result in an improvement").

    Designed values: 30 mA at no load, growing by 3 % of the current — the order of the
    ripple of a field-oriented brushless drive's phase-current measurement.
    """

    sigma0_a: float = 0.03
    sigma_per_a: float = 0.03
    resolution_a: float = 0.01
    """Current sensor quantisation (a 12-bit ADC over ±20 A: 9.8 mA, rounded)."""


@dataclass(frozen=True)
class MotorParams:
    """The brushless servo motor and its driver. The paper names the actuator (EYOU
    proServo) and its nominal torque, 1.2 N·m; the rest are designed values typical of
    that class of motor and stated with their arithmetic.
    """

    torque_constant_nm_per_a: float = 0.12
    """k_t: 1.2 N·m nominal at 10 A."""
    rotor_inertia_kg_m2: float = 5.0e-5
    """Rotor and screw inertia; a 60 mm-frame brushless rotor is 3–8e-5 kg·m²."""
    viscous_friction_nm_s: float = 1.0e-4
    """Bearing and seal viscous friction: 0.01 N·m at 100 rad/s."""
    coulomb_friction_nm: float = 0.01
    """Bearing and seal dry friction (under 1 % of the nominal torque)."""
    max_current_a: float = 30.0
    """Driver's absolute current limit: the 3.6 N·m peak torque (GLRobotParams)."""
    max_speed_rpm: float = 3000.0
    """The fastest speed set-point the driver takes. A brushless motor's back-EMF constant
    equals its torque constant in SI units (0.12 V·s/rad): on a 48 V supply it runs
    unloaded at 48 / 0.12 = 400 rad/s = 3,820 rpm, and the driver keeps its set-points a
    margin below that, at 3,000 rpm (designed; a 60 mm-frame servo's rated speed)."""
    current_time_constant_s: float = 2.0e-4
    """Current loop closed-loop time constant (≈ 800 Hz bandwidth)."""
    velocity_kp_a_per_rad_s: float = 0.083
    """Velocity loop gain: J·ω_c/k_t with ω_c = 200 rad/s."""
    velocity_ki_a_per_rad: float = 3.3
    """Velocity loop integral gain: Kp·ω_c/5."""
    position_kp_per_s: float = 40.0
    """Position loop gain, ω_c/5 of the velocity loop."""
    encoder_counts_per_rev: int = 16384
    """A 14-bit magnetic encoder on the motor shaft."""
    velocity_filter_s: float = 2.0e-3
    """Time constant of the driver's encoder-difference speed filter."""
    noise: CurrentNoise = CurrentNoise()

    def __post_init__(self) -> None:
        for name in (
            "torque_constant_nm_per_a",
            "rotor_inertia_kg_m2",
            "max_current_a",
            "max_speed_rpm",
            "current_time_constant_s",
            "velocity_filter_s",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ParameterError(name, f"must be a finite number > 0, got {value!r}")
        if self.encoder_counts_per_rev < 1:
            raise ParameterError("encoder_counts_per_rev", "must be >= 1")


DEFAULT_MOTOR = MotorParams()


class MotorDriver:
    """The motor (plant) and its cascaded driver.

    Args:
        gripper: the mechanism parameters (lead screw).
        motor: motor and driver parameters.
        seed: seed of the current-sensor noise.
        noise: False switches the current noise off (for tests).
    """

    def __init__(
        self,
        gripper: GLRobotParams,
        motor: MotorParams = DEFAULT_MOTOR,
        *,
        seed: int = 0,
        noise: bool = True,
    ) -> None:
        self.gripper = gripper
        self.motor = motor
        self._noise_draws = GaussianDraws(random_stream(seed, "driver-noise"))
        self._noise = noise
        self._dt = 0.0  # the period the filters' factors below are for
        self._current_factor = self._speed_factor = 0.0
        r, lead, rho = gripper.lead_screw_angles
        self._friction_per_n = r * (math.tan(lead + rho) - math.tan(lead))  # N·m per N of load
        self._t = 0.0
        self._angle = 0.0  # rotor angle [rad]
        self._speed = 0.0  # rotor speed [rad/s]
        self._current = 0.0  # true winding current [A]
        self._integral = 0.0
        self._speed_estimate = 0.0
        self._last_counts = 0
        self._command = DriverCommand(speed_rpm=0.0, current_limit_a=0.0)
        self._measured_current = 0.0

    # --- plant state, for the simulation only --------------------------------------------
    @property
    def shaft_angle_rad(self) -> float:
        """True rotor angle [rad] (the simulation slaves the nut to it)."""
        return self._angle

    @property
    def shaft_speed_rad_s(self) -> float:
        """True rotor speed [rad/s]."""
        return self._speed

    @property
    def motor_torque_nm(self) -> float:
        """Electromagnetic torque k_t·i [N·m] (logged: the simulator cannot read it back)."""
        return self.motor.torque_constant_nm_per_a * self._current

    def nut_travel_m(self) -> float:
        """Nut displacement since the start [m]: one pitch per revolution."""
        return self._angle * self.gripper.lead_screw_pitch_m / (2.0 * math.pi)

    def nut_speed_m_s(self) -> float:
        """Nut speed [m/s]."""
        return self._speed * self.gripper.lead_screw_pitch_m / (2.0 * math.pi)

    @property
    def current_limit_a(self) -> float:
        """The current limit in force [A] (the command's, at most the driver's own)."""
        return min(self._command.current_limit_a, self.motor.max_current_a)

    def push_capacity_n(self, current_a: float, released_nm: float = 0.0) -> float:
        """The largest axial force [N] the motor can push the nut with through the
        screw at winding current ``current_a``, plus ``released_nm`` of torque the rotor
        gives up as it slows (J·dω/dt): the driving balance
        k_t·i + released − T_c = F·(p/2π) + F·r·(tan(λ + ρ') − tan λ), solved for F.
        """
        m = self.motor
        per_n = self.gripper.lead_screw_pitch_m / (2.0 * math.pi) + self._friction_per_n
        return max(0.0, m.torque_constant_nm_per_a * current_a + released_nm - m.coulomb_friction_nm) / per_n

    # --- the driver's interface ----------------------------------------------------------
    def apply(self, command: DriverCommand) -> None:
        """Take a new set-point."""
        if command.current_limit_a > self.motor.max_current_a:
            raise ParameterError(
                "current_limit_a", f"{command.current_limit_a} A exceeds the driver's {self.motor.max_current_a} A"
            )
        if abs(command.speed_rpm) > self.motor.max_speed_rpm:
            raise ParameterError(
                "speed_rpm", f"{command.speed_rpm} rpm exceeds the driver's {self.motor.max_speed_rpm:g} rpm"
            )
        self._command = command

    def read(self) -> DriverReading:
        """The driver's telemetry at the current time."""
        counts = self._counts()
        return DriverReading(
            t=self._t,
            current_a=self._measured_current,
            encoder_rad=counts * 2.0 * math.pi / self.motor.encoder_counts_per_rev,
            velocity_rad_s=self._speed_estimate,
        )

    def _counts(self) -> int:
        return math.floor(self._angle / (2.0 * math.pi) * self.motor.encoder_counts_per_rev)

    # --- one control period --------------------------------------------------------------
    def step(self, dt: float, nut_force_n: float) -> None:
        """Advance the loops and the motor by ``dt`` [s] against the axial nut force
        ``nut_force_n`` [N] that resists closing (as the simulator measured it).
        """
        m = self.motor
        cmd = self._command
        if dt != self._dt:  # the first-order filters' factors for this period
            self._dt = dt
            self._current_factor = 1.0 - math.exp(-dt / m.current_time_constant_s)
            self._speed_factor = 1.0 - math.exp(-dt / m.velocity_filter_s)
        limit = min(cmd.current_limit_a, m.max_current_a)
        # position loop → velocity set-point → velocity PI → current set-point (clamped)
        if cmd.target_position_rad is None:
            speed_target = rpm_to_rad_s(cmd.speed_rpm)
        else:
            speed_max = abs(rpm_to_rad_s(cmd.speed_rpm))
            measured = self._counts() * 2.0 * math.pi / m.encoder_counts_per_rev
            speed_target = min(max(m.position_kp_per_s * (cmd.target_position_rad - measured), -speed_max), speed_max)
        error = speed_target - self._speed_estimate
        current_target = m.velocity_kp_a_per_rad_s * error + m.velocity_ki_a_per_rad * self._integral
        if abs(current_target) < limit or current_target * error < 0.0:
            self._integral += error * dt  # conditional integration: no wind-up at the limit
        current_target = min(max(current_target, -limit), limit)
        # current loop (first-order), then the rotor against motor friction and the screw
        self._current += (current_target - self._current) * self._current_factor
        if limit == 0.0:
            self._current = 0.0  # unpowered: the bridge is off
        tau_motor = m.torque_constant_nm_per_a * self._current
        tau_load = nut_force_n * self.gripper.lead_screw_pitch_m / (2.0 * math.pi)  # ideal screw, F·p/2π
        friction = m.coulomb_friction_nm + self._friction_per_n * abs(nut_force_n)
        drive = tau_motor - tau_load - m.viscous_friction_nm_s * self._speed
        if self._speed == 0.0:
            if abs(drive) <= friction:
                accel = 0.0  # stuck: dry friction holds (the screw is self-locking)
            else:
                accel = (drive - math.copysign(friction, drive)) / m.rotor_inertia_kg_m2
        else:
            accel = (drive - math.copysign(friction, self._speed)) / m.rotor_inertia_kg_m2
        new_speed = self._speed + accel * dt
        if self._speed != 0.0 and new_speed * self._speed < 0.0 and abs(drive) <= friction:
            new_speed = 0.0  # friction stops the rotor within the step
        self._angle += 0.5 * (self._speed + new_speed) * dt
        self._speed = new_speed
        self._t += dt
        # sensors: the encoder, the driver's speed estimate, the noisy current
        counts = self._counts()
        raw_speed = (counts - self._last_counts) * 2.0 * math.pi / m.encoder_counts_per_rev / dt
        self._last_counts = counts
        self._speed_estimate += (raw_speed - self._speed_estimate) * self._speed_factor
        measured = self._current
        if self._noise:
            measured += self._noise_draws.draw(m.noise.sigma0_a + m.noise.sigma_per_a * abs(self._current))
        self._measured_current = round(measured / m.noise.resolution_a) * m.noise.resolution_a
