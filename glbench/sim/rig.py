"""A gripper on the bench: the world, GL-Robot's physics and its motor driver stepped
together at the control rate (DESIGN §3).

Each :meth:`GripperRig.tick`: the driver advances against the nut force the physics
measured, the nut follows the motor shaft, the springs act, the world steps; a nut that
carries more than the motor can push while it drives ends the trial
(:class:`DriveForceCheck`), and so does a self-locked screw loaded past what the
gripper's structure is built to carry. What a controller sees comes from
:meth:`GripperRig.read` only.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from typing import Protocol

from glbench.description.gl_robot import FINGERS
from glbench.driver import DriverCommand, DriverReading, MotorDriver
from glbench.errors import InvalidSimulation
from glbench.sim.gl_robot import GLRobotBody
from glbench.sim.truth import TruthSample, finger_normals_n, sample_truth
from glbench.sim.world import World

__all__ = [
    "DRIVE_FORCE_TOLERANCE",
    "DRIVE_FORCE_WINDOW_S",
    "Actor",
    "DriveForceCheck",
    "GripperRig",
]

DRIVE_FORCE_WINDOW_S = 0.020
"""The window over which the nut force is compared with what the drive can push: the
drive train's period, 2π·√(2000 kg / 2e8 N/m) = 20 ms (the rotor's reflected inertia
against a Tr8 nut's axial stiffness; see ``SimSettings.nut_force_filter_s``)."""
DRIVE_FORCE_TOLERANCE = 0.05
"""The nut force may exceed the drive's capacity by 5 % over such a window."""


class Actor(Protocol):
    """Anything in the world that applies forces before each step (a fixture, a puller)."""

    def before_step(self) -> None:
        """Set this step's forces or motor commands."""
        ...


class DriveForceCheck:
    """The physics may not push the nut harder than the motor can.

    While the motor drives the nut — its rotor turning forward through a whole
    :data:`DRIVE_FORCE_WINDOW_S` window — the mean of the physics' nut force over the
    window is at most (1 + :data:`DRIVE_FORCE_TOLERANCE`) × what the screw can transmit
    at the drive's current limit, the rotor's slowing over the window included
    (:meth:`MotorDriver.push_capacity_n`). A motor that drives on into a contact it has
    not felt, or a solver that drops a contact and lets it turn on, pushes the grip past
    what the drive could make: that trial is invalid.

    A self-locked screw (the rotor at rest) carries external load beyond what the motor
    pushes — an enveloped object pulled radially loads the structure, not the drive — up
    to :attr:`structural_limit_n`: the mean nut force over a whole window at rest may not
    exceed it.

    Args:
        driver: the motor driver (its plant's state is read, never its readings).
        timestep_s: the control period [s].
        lag_s: the drive train's lag between the nut's force and the rotor's
            (``SimSettings.nut_force_filter_s``): a force rising over the window leads
            what the rotor felt by lag × rise / window, and that is allowed.
    """

    def __init__(self, driver: MotorDriver, timestep_s: float, lag_s: float = 0.0) -> None:
        self.driver = driver
        self.dt = timestep_s
        self.lag_s = lag_s
        self.window = max(1, round(DRIVE_FORCE_WINDOW_S / timestep_s))
        self._forces: deque[float] = deque()
        self._sum_n = 0.0
        self._speed_at_start: deque[float] = deque()  # the rotor's speed before each step
        self._speed = 0.0
        self._locked: deque[float] = deque()  # the nut's forces while the rotor stands
        self._locked_sum_n = 0.0
        self.structural_limit_n = driver.push_capacity_n(driver.motor.max_current_a)
        """What the screw, the nut and the linkage carry locked [N]: the push of their own
        drive at the driver's absolute current limit (the motor's 3.6 N·m peak), which a
        stall onto a rigid object puts on them. A gripper is built to survive its own
        actuator; nothing states that GL-Robot carries more. The paper's heaviest loads,
        the 250–350 N radial pulls on an enveloping grasp (section IV-A-1-b), stay well
        inside it."""

    def update(self, nut_force_n: float) -> None:
        """Take the last step's nut force [N] (the physics'), with the rotor's motion in
        that step.

        Raises:
            InvalidSimulation: ``drive_force``, naming the forces and the window.
        """
        before, after = self._speed, self.driver.shaft_speed_rad_s
        self._speed = after
        if before <= 0.0 or after <= 0.0:  # the rotor stood or turned back: a new run starts
            self._forces.clear()
            self._speed_at_start.clear()
            self._sum_n = 0.0
            self._check_locked(nut_force_n)
            return
        self._locked.clear()
        self._locked_sum_n = 0.0
        self._forces.append(nut_force_n)
        self._speed_at_start.append(before)
        self._sum_n += nut_force_n
        if len(self._forces) > self.window:
            self._sum_n -= self._forces.popleft()
            self._speed_at_start.popleft()
        if len(self._forces) < self.window:
            return
        mean_force = self._sum_n / self.window
        limit = self.driver.current_limit_a
        if mean_force <= self.driver.push_capacity_n(limit):
            return  # the common case, decided without the rotor's slowing
        slowing = max(0.0, self._speed_at_start[0] - after) / (self.window * self.dt)
        capacity = self.driver.push_capacity_n(limit, self.driver.motor.rotor_inertia_kg_m2 * slowing)
        # the drive train passes a rising force on with its lag τ: over the window the
        # nut leads what the rotor felt by τ·(rise)/window
        lag = self.lag_s * max(0.0, self._forces[-1] - self._forces[0]) / (self.window * self.dt)
        if mean_force > (1.0 + DRIVE_FORCE_TOLERANCE) * capacity + lag:
            raise InvalidSimulation(
                "drive_force",
                f"the nut carried {mean_force:.0f} N while the motor drove it, over "
                f"{DRIVE_FORCE_WINDOW_S * 1e3:.0f} ms to t = {self.driver.read().t:.3f} s; "
                f"the screw can transmit {capacity:.0f} N at {limit:.2f} A "
                f"(tolerance {DRIVE_FORCE_TOLERANCE:.0%})",
            )

    def _check_locked(self, nut_force_n: float) -> None:
        self._locked.append(nut_force_n)
        self._locked_sum_n += nut_force_n
        if len(self._locked) > self.window:
            self._locked_sum_n -= self._locked.popleft()
        if len(self._locked) < self.window:
            return
        mean_force = self._locked_sum_n / self.window
        if mean_force > self.structural_limit_n:
            raise InvalidSimulation(
                "locked_load",
                f"the self-locked nut carried {mean_force:.0f} N over {DRIVE_FORCE_WINDOW_S * 1e3:.0f} ms to "
                f"t = {self.driver.read().t:.3f} s; the gripper's structure carries {self.structural_limit_n:.0f} N "
                f"(its drive's push at {self.driver.motor.max_current_a:.0f} A)",
            )


class GripperRig:
    """World + GL-Robot + driver, stepped as one.

    Args:
        world: the world.
        robot: GL-Robot in that world.
        driver: its motor driver.
        obj: the body whose contacts the ground truth reports, if any.
    """

    def __init__(
        self,
        world: World,
        robot: GLRobotBody,
        driver: MotorDriver,
        obj: int | None = None,
        actors: Sequence[Actor] = (),
    ) -> None:
        self.world = world
        self.actors = list(actors)
        self.robot = robot
        self.driver = driver
        self.obj = obj
        self._nut_force_n = 0.0
        # The screw–nut thread and the bearings are a spring in series with the rigid
        # solver's impulses; their ~3 ms time constant is what the rotor feels.
        s = world.settings
        self._nut_filter = 1.0 - math.exp(-s.timestep_s / s.nut_force_filter_s)
        self.drive_check = DriveForceCheck(driver, s.timestep_s, s.nut_force_filter_s)

    def read(self) -> DriverReading:
        """What the driver reports now."""
        return self.driver.read()

    def tick(self, command: DriverCommand | None = None) -> DriverReading:
        """One control period: apply ``command`` (if given), step driver and physics.

        Raises:
            InvalidSimulation: if the physics broke.
        """
        if command is not None:
            self.driver.apply(command)
        nut_force = self.robot.nut_force_n()
        self.drive_check.update(nut_force)
        self._nut_force_n += (nut_force - self._nut_force_n) * self._nut_filter
        self.driver.step(self.world.settings.timestep_s, self._nut_force_n)
        self.robot.command_nut(self.driver.nut_travel_m(), self.driver.nut_speed_m_s())
        self.robot.before_step()
        for actor in self.actors:
            actor.before_step()
        self.world.step()
        return self.driver.read()

    def truth(self) -> TruthSample:
        """Ground truth now (scoring only)."""
        return sample_truth(self.robot, self.obj)

    def finger_normals_n(self) -> list[float]:
        """Each finger's total normal force on the object now [N] (ground truth, scoring
        only; 0 without an object): :meth:`truth`'s ``total_normal_n`` per finger, at a
        fraction of its cost.
        """
        if self.obj is None:
            return [0.0] * len(FINGERS)
        return finger_normals_n(self.world, self.robot.body, self.robot.phalanx_links, self.obj)

    def phalanx_normals_n(self) -> list[list[float]]:
        """Each phalanx's normal force on the object now [N], per finger (``FINGERS``,
        then ``PHALANX_NAMES`` order; ground truth, scoring only; 0 without an object):
        the ``normal_n`` of :meth:`truth`'s contacts, at a fraction of its cost.
        """
        fingers = self.robot.phalanx_links
        if self.obj is None:
            return [[0.0] * len(links) for links in fingers]
        each = iter(finger_normals_n(self.world, self.robot.body, [[link] for ls in fingers for link in ls], self.obj))
        return [[next(each) for _ in links] for links in fingers]

    def switch_contact_n(self) -> float:
        """:meth:`truth`'s ``switch_contact_n`` (the largest normal force a proximal or
        intermediate phalanx puts on the object [N]; ground truth, scoring only), at a
        fraction of its cost.
        """
        return max(n for finger in self.phalanx_normals_n() for n in finger[:2])

    def run(self, command: DriverCommand, duration_s: float) -> DriverReading:
        """Hold ``command`` for ``duration_s``; returns the last reading."""
        reading = self.read()
        for _ in range(round(duration_s / self.world.settings.timestep_s)):
            reading = self.tick(command)
        return reading
