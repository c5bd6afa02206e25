"""The control loop, written once (DESIGN §3): read the driver, update the estimator,
step the controller, apply the command and step the physics, then let the protocol
observe.

Every protocol (squeeze, pull-out, ring, pick-and-lift, mode switch, the sensing
dataset's closings, the demo) runs its phases on one :class:`ControlLoop`: a phase says
what drives the gripper (the entry's controller, or a fixed command while the arm moves
or a fixture settles), how long it lasts and when it ends early; it never ticks the rig
itself.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

from glbench.control import Controller
from glbench.driver.types import DriverCommand, DriverReading
from glbench.sensing.base import Estimate, Estimator
from glbench.sim.world import World
from glbench.trials.film import active_film
from glbench.trials.trace import active_recorder

__all__ = ["REST_S", "REST_SPEED_RAD_S", "ControlLoop", "DriveAtRest", "Rig"]


class Rig(Protocol):
    """What the loop drives: a gripper, its driver and the world, stepped together
    (:class:`glbench.sim.rig.GripperRig`, :class:`glbench.sim.baseline.BaselineRig`).
    """

    world: World
    """The world the rig steps (its settings give the control period)."""

    def read(self) -> DriverReading:
        """The driver's reading now."""
        ...

    def tick(self, command: DriverCommand | None = None) -> DriverReading:
        """Apply ``command``, step the physics one control period, read the driver."""
        ...


REST_SPEED_RAD_S = 0.2
"""The motor is at rest below this shaft speed [rad/s] (2 rpm): a thirtieth of the 60 rpm
close and a third of force feedback's slowest approach (a tenth of 60 rpm, 0.63 rad/s). A
stalled or self-locked motor reads 0 (its encoder stands)."""
REST_S = 0.25
"""How long the motor must stay at rest for a grasp to count as settled [s]: twelve
periods of the drive train (20 ms, ``glbench.sim.rig.DRIVE_FORCE_WINDOW_S``), five times
the longest pause a closing drive made before its stall in the quick suite's pull-outs
(49 ms, the parallel jaw's; GL-Robot's at most 3 ms; measured from their traces)."""


class DriveAtRest:
    """An ``until`` for :meth:`ControlLoop.run`: true once the motor, having turned, has
    stood still (encoder speed within :data:`REST_SPEED_RAD_S`) for :data:`REST_S` — the
    grasp has closed and the drive stalled or holds. It reads the driver only, as an
    operator watching the motor would.
    """

    def __init__(self, loop: ControlLoop) -> None:
        self.loop = loop
        self.moved = False
        self.still_ticks = 0
        self.needed = loop.steps(REST_S)

    def __call__(self, _: int) -> bool:
        """Whether the drive has come to rest, after the latest tick."""
        if abs(self.loop.reading.velocity_rad_s) > REST_SPEED_RAD_S:
            self.moved, self.still_ticks = True, 0
            return False
        if self.moved:  # standing before the first turn is not rest
            self.still_ticks += 1
        return self.still_ticks >= self.needed


class ControlLoop:
    """One trial's loop: ``rig`` driven by ``controller`` on ``estimator``'s estimates, or
    by a fixed command.

    Args:
        rig: the gripper and its world.
        estimator: the entry's estimator (``None`` when nothing estimates).
        controller: the entry's controller; it needs ``estimator``.
        command: the command while no controller drives (:meth:`hold`).

    Attributes:
        reading: the driver's latest reading.
        estimate: the estimator's latest estimate (``None`` before the first).
        command: the command applied at the latest tick.
        before_step: hooks called after the command is decided and before the physics
            steps (an instrument that moves, such as a pull-out's carriage).
        observers: hooks called with each new reading after the step (what the protocol
            records; ground truth is read there, never by the estimator or controller).
    """

    def __init__(
        self,
        rig: Rig,
        estimator: Estimator | None = None,
        controller: Controller | None = None,
        *,
        command: DriverCommand | None = None,
    ) -> None:
        if controller is not None and estimator is None:
            raise ValueError("a controller needs an estimator")
        self.rig = rig
        self.estimator = estimator
        self.controller = controller
        self.command = command
        self.reading = rig.read()
        self.estimate: Estimate | None = None
        self._first: DriverCommand | None = None
        self.before_step: list[Callable[[], None]] = []
        self.observers: list[Callable[[DriverReading], None]] = []
        self.dt_s = rig.world.settings.timestep_s
        self._trace = active_recorder()  # a trial recorded with its trace (``glbench run --traces``)
        self._film = active_film()  # a trial filmed (``glbench run --video``, ``glbench demo --video``)

    def steps(self, duration_s: float) -> int:
        """The control ticks in ``duration_s`` [s]."""
        return round(duration_s / self.dt_s)

    def tick(self) -> DriverReading:
        """One control period: estimate and control (if a controller drives), step, observe."""
        if self._first is not None:
            self.command, self._first = self._first, None
        elif self.controller is not None:
            assert self.estimator is not None
            self.estimate = self.estimator.update(self.reading)
            self.command = self.controller.step(self.reading, self.estimate)
        for hook in self.before_step:
            hook()
        self.reading = self.rig.tick(self.command)
        for observe in self.observers:
            observe(self.reading)
        if self._trace is not None:
            self._trace.record(self)
        if self._film is not None:
            self._film.record(self)
        return self.reading

    def run(self, duration_s: float, until: Callable[[int], bool] | None = None) -> int:
        """Tick for ``duration_s`` [s], or until ``until(i)`` holds after tick ``i``; the
        ticks run.
        """
        n = self.steps(duration_s)
        for i in range(n):
            self.tick()
            if until is not None and until(i):
                return i + 1
        return n

    def drive(self, estimator: Estimator, controller: Controller, *, first: DriverCommand | None = None) -> None:
        """From the next tick, ``controller`` drives on ``estimator``'s estimates; with
        ``first``, that tick applies ``first`` and the controller commands from the
        reading it gives on (a phase that starts from a stated command, not from the
        previous phase's last reading).
        """
        self.estimator, self.controller, self._first = estimator, controller, first

    def hold(self, command: DriverCommand) -> None:
        """From the next tick, the fixed ``command`` drives (no estimator runs)."""
        self.estimator, self.controller, self.command, self._first = None, None, command, None
