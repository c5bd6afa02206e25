"""``glbench demo``: the arm picks a cylinder from the table with GL-Robot.

The arm approaches from above (Pinocchio plans a straight descent), the gripper closes at
a set motor speed until the driver stalls at its current limit (the fingers have arrived
and squeeze: read from the driver alone) or the close's time limit passes, the arm lifts
150 mm and holds; the command then reports why the close stopped, the ground-truth
contact forces, the grasp mode, a summary of the driver's current trace and whether the
object stayed in the hand.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from glbench.driver import DriverCommand, DriverReading, MotorDriver, rpm_to_rad_s
from glbench.errors import ParameterError
from glbench.mechanism import DEFAULT_PARAMS
from glbench.mechanism.params import GraspMode

__all__ = ["CLOSE_LIMIT_S", "MAX_PHASE_S", "CloseStop", "DemoResult", "check_demo_options", "run_demo"]

CloseStop = Literal["stalled", "time_limit"]
"""Why the close ended: the driver stalled at its current limit, or the time limit passed."""
CLOSE_LIMIT_S = 60.0
"""The close's default time limit [s]: from the open hand to a 60 mm cylinder at 50 rpm,
the slowest of the paper's speeds, takes about 30 s (θ1 turns about 2°/s at 60 rpm)."""
STALL_SPEED_SHARE = 0.05
"""The motor counts as stalled below 5 % of the commanded speed ..."""
STALL_CURRENT_SHARE = 0.9
"""... with the current at 90 % of its limit or more ..."""
STALL_S = 0.1
"""... for 0.1 s (100 control periods): a squeeze, not a current spike."""
MAX_PHASE_S = 600.0
"""The longest close or hold the demo takes [s]: ten minutes of simulated time, ten
times the slowest close from the open hand (:data:`CLOSE_LIMIT_S`)."""
CYLINDER_FRICTION = 0.8
"""The demo cylinder's friction against the pads (designed: the top of rubber on hard
plastic's 0.4–0.8); its set-up states it to the estimator."""


@dataclass(frozen=True)
class DemoResult:
    """What the pick-and-lift demo measured (ground truth from the simulator), what the
    passive estimator said at the end (``estimated_force_n``, against ``true_grip_n``: the
    mean of the fingers' normal forces), and the film written (``video``, ``frames``).
    """

    lifted_m: float
    object_stayed: bool
    mode: GraspMode
    phalanx_normal_n: dict[str, dict[str, float]]
    total_normal_n: float
    current_free_mean_a: float
    current_free_std_a: float
    current_hold_mean_a: float
    current_hold_std_a: float
    simulated_s: float
    close_stop: CloseStop
    close_s: float
    estimated_force_n: float
    true_grip_n: float
    video: Path | None
    frames: int


def run_demo(
    *,
    arm: str = "ur5",
    speed_rpm: float = 1500.0,
    current_limit_a: float = 4.0,
    radius_m: float = 0.03,
    height_m: float = 0.12,
    mass_kg: float = 0.3,
    hold_s: float = 2.0,
    lift_m: float = 0.15,
    seed: int = 0,
    fidelity: str = "linkage",
    close_limit_s: float = CLOSE_LIMIT_S,
    video: str | Path | None = None,
    gui: bool = False,
) -> DemoResult:
    """Run the pick-and-lift demo at ``fidelity`` and return its figures. The close runs
    until the driver stalls at ``current_limit_a`` or for ``close_limit_s`` [s]. The
    headline estimator (MS-LSTM) watches the driver's readings throughout, passively: it
    does not drive the close. With ``video`` (``.gif`` or ``.mp4``) the pick is filmed
    offscreen (:mod:`glbench.trials.film`); with ``gui`` PyBullet's GUI shows it.
    """
    from contextlib import nullcontext

    from glbench.trials.film import VIDEO_SUFFIXES, filming

    check_demo_options(
        arm=arm, speed_rpm=speed_rpm, current_limit_a=current_limit_a, hold_s=hold_s, close_limit_s=close_limit_s,
        seed=seed, fidelity=fidelity, radius_m=radius_m, height_m=height_m, mass_kg=mass_kg, lift_m=lift_m,
    )  # fmt: skip
    if video is not None and Path(video).suffix.lower() not in VIDEO_SUFFIXES:
        raise ParameterError("--video", f"must end in {' or '.join(VIDEO_SUFFIXES)}, got {str(video)!r}")
    latest: list[float] = []
    with filming(estimate_n=lambda: latest[-1] if latest else None) if video is not None else nullcontext() as film:
        result = _pick(arm, speed_rpm, current_limit_a, radius_m, height_m, mass_kg, hold_s, lift_m, seed, fidelity,
                       close_limit_s, gui, latest)  # fmt: skip
    if film is None:
        return result
    path = film.write(Path(video))  # type: ignore[arg-type]
    return dataclasses.replace(result, video=path, frames=len(film.frames))


def check_demo_options(name: Callable[[str], str] = lambda field: field, **values: object) -> None:
    """Refuse a demo option out of its range before anything is built, naming it as
    ``name`` spells it (the CLI's ``--speed-rpm`` for ``speed_rpm``).

    Raises:
        ParameterError: naming the option and its range.
    """
    from glbench.driver.motor import DEFAULT_MOTOR
    from glbench.robots.arms import ARMS
    from glbench.sim.settings import FIDELITIES

    # (largest value, its unit and why): the driver's limits, and for the API's cylinder
    # and lift what the scene holds — the UR5's 5 kg payload, a table-top object
    ranges = {
        "speed_rpm": (DEFAULT_MOTOR.max_speed_rpm, "rpm, the driver's fastest"),
        "current_limit_a": (DEFAULT_MOTOR.max_current_a, "A, the driver's absolute limit"),
        "hold_s": (MAX_PHASE_S, "s"),
        "close_limit_s": (MAX_PHASE_S, "s"),
        "radius_m": (0.2, "m"),
        "height_m": (0.5, "m"),
        "mass_kg": (5.0, "kg, the UR5's payload"),
        "lift_m": (0.5, "m"),
    }
    for field, value in values.items():
        if field in ranges:
            hi, unit = ranges[field]
            if isinstance(value, bool) or not isinstance(value, int | float) or not 0.0 < value <= hi:
                raise ParameterError(name(field), f"must lie in (0, {hi:g}] {unit}, got {value!r}")
    seed = values.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ParameterError(name("seed"), f"must be an integer >= 0, got {seed!r}")
    ARMS.get(str(values.get("arm", "ur5")), name("arm"))  # refuses an unknown arm, listing the known
    fidelity = values.get("fidelity", "linkage")
    if fidelity not in FIDELITIES:
        raise ParameterError(name("fidelity"), f"must be one of {', '.join(FIDELITIES)}, got {fidelity!r}")


def _pick(
    arm: str,
    speed_rpm: float,
    current_limit_a: float,
    radius_m: float,
    height_m: float,
    mass_kg: float,
    hold_s: float,
    lift_m: float,
    seed: int,
    fidelity: str,
    close_limit_s: float,
    gui: bool,
    latest: list[float],
) -> DemoResult:
    """The demo's pick; ``latest`` gets the passive estimate each tick."""
    import numpy as np

    from glbench.robots.kinematics import ArmKinematics
    from glbench.sensing.base import GraspSetup
    from glbench.sensing.ms_lstm import MSLSTMEstimator
    from glbench.sim.arm import ArmSim
    from glbench.sim.rig import GripperRig
    from glbench.sim.settings import settings_for
    from glbench.sim.world import World
    from glbench.trials.loop import ControlLoop

    world = World(settings_for(fidelity), seed=seed, gui=gui)
    try:
        kin = ArmKinematics(arm, fidelity=fidelity)
        grasp_z = 0.5 * height_m  # the tcp at the cylinder's mid-height
        above = kin.ik(kin.pointing_down([0.0, 0.0, grasp_z + lift_m]), np.array(kin.spec.home_rad))
        sim = ArmSim(world, kin, above)
        obj = world.add_cylinder(
            radius_m, height_m, (0.0, 0.0, 0.5 * height_m), mass_kg=mass_kg, friction=CYLINDER_FRICTION
        )
        rig = GripperRig(world, sim.gripper, MotorDriver(DEFAULT_PARAMS, seed=seed), obj=obj, actors=[sim])
        # the passive estimator: told the grasp's width, the pose the hand starts in, where
        # its encoder reads zero (a real driver homes there), and the cylinder's friction
        start = rig.truth().theta_rad["r"][0]
        estimator = MSLSTMEstimator(GraspSetup(2.0 * radius_m, start, CYLINDER_FRICTION))

        def estimate(reading: DriverReading) -> None:
            latest.append(estimator.update(reading).force_n)

        loop = ControlLoop(rig, command=DriverCommand(speed_rpm=0.0, current_limit_a=current_limit_a))
        loop.observers.append(estimate)
        loop.run(0.3)  # settle
        for q in kin.straight_line(above, np.array([0.0, 0.0, grasp_z])):
            sim.command(q)
            loop.run(0.01)
        loop.run(0.3)
        loop.hold(DriverCommand(speed_rpm=speed_rpm, current_limit_a=current_limit_a))
        free: list[float] = []
        held: list[float] = []
        loop.observers.append(
            lambda reading: (held if rig.truth().total_normal_n() > 0.0 else free).append(reading.current_a)
        )
        stall = _Stall(speed_rpm, current_limit_a, round(STALL_S / loop.dt_s))
        loop.observers.append(stall.observe)
        ticks = loop.run(close_limit_s, until=lambda _: stall.stalled)
        loop.observers[:] = [estimate]
        start_z = rig.truth().object_pose[0][2]  # type: ignore[index]
        for q in kin.straight_line(sim.joint_positions(), np.array([0.0, 0.0, grasp_z + lift_m])):
            sim.command(q)
            loop.run(0.01)
        loop.run(hold_s)
        truth = rig.truth()
        lifted = truth.object_pose[0][2] - start_z  # type: ignore[index]
        forces = {f: {p: c.normal_n for p, c in truth.contacts[f].items()} for f in truth.contacts}
        return DemoResult(
            lifted_m=float(lifted),
            object_stayed=bool(lifted > 0.9 * lift_m),
            mode=truth.mode("r"),
            phalanx_normal_n=forces,
            total_normal_n=truth.total_normal_n(),
            current_free_mean_a=float(np.mean(free)) if free else math.nan,
            current_free_std_a=float(np.std(free)) if free else math.nan,
            current_hold_mean_a=float(np.mean(held)) if held else math.nan,
            current_hold_std_a=float(np.std(held)) if held else math.nan,
            simulated_s=world.t,
            close_stop="stalled" if stall.stalled else "time_limit",
            close_s=ticks * loop.dt_s,
            estimated_force_n=latest[-1],
            true_grip_n=0.5 * truth.total_normal_n(),
            video=None,
            frames=0,
        )
    finally:
        world.close()


class _Stall:
    """Whether the driver has stalled at its current limit: its speed under
    :data:`STALL_SPEED_SHARE` of the commanded one, its current at
    :data:`STALL_CURRENT_SHARE` of the limit, for ``ticks`` readings in a row.
    """

    def __init__(self, speed_rpm: float, current_limit_a: float, ticks: int) -> None:
        self.slow_rad_s = STALL_SPEED_SHARE * rpm_to_rad_s(speed_rpm)
        self.high_a = STALL_CURRENT_SHARE * current_limit_a
        self.ticks = ticks
        self.run = 0
        self.stalled = False

    def observe(self, reading: DriverReading) -> None:
        ok = abs(reading.velocity_rad_s) < self.slow_rad_s and reading.current_a >= self.high_a
        self.run = self.run + 1 if ok else 0
        self.stalled = self.stalled or self.run >= self.ticks
