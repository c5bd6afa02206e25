"""``glbench demo``: the arm picks a cylinder from the table with GL-Robot.

The arm approaches from above (Pinocchio plans a straight descent), the gripper closes at
a set motor speed until the driver's current limit, the arm lifts 150 mm and holds; the
command then reports the ground-truth contact forces, the grasp mode, a summary of the
driver's current trace and whether the object stayed in the hand.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from glbench.driver import DriverCommand, MotorDriver
from glbench.mechanism import DEFAULT_PARAMS
from glbench.mechanism.params import GraspMode
from glbench.robots.kinematics import ArmKinematics
from glbench.sim.arm import ArmSim
from glbench.sim.rig import GripperRig
from glbench.sim.settings import settings_for
from glbench.sim.world import World
from glbench.trials.loop import ControlLoop

__all__ = ["DemoResult", "run_demo"]


@dataclass(frozen=True)
class DemoResult:
    """What the pick-and-lift demo measured (ground truth from the simulator)."""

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
) -> DemoResult:
    """Run the pick-and-lift demo at ``fidelity`` and return its figures."""
    world = World(settings_for(fidelity), seed=seed)
    try:
        kin = ArmKinematics(arm, fidelity=fidelity)
        grasp_z = 0.5 * height_m  # the tcp at the cylinder's mid-height
        above = kin.ik(kin.pointing_down([0.0, 0.0, grasp_z + lift_m]), np.array(kin.spec.home_rad))
        sim = ArmSim(world, kin, above)
        obj = world.add_cylinder(radius_m, height_m, (0.0, 0.0, 0.5 * height_m), mass_kg=mass_kg, friction=0.8)
        rig = GripperRig(world, sim.gripper, MotorDriver(DEFAULT_PARAMS, seed=seed), obj=obj, actors=[sim])
        loop = ControlLoop(rig, command=DriverCommand(speed_rpm=0.0, current_limit_a=current_limit_a))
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
        loop.run(3.0)
        loop.observers.clear()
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
        )
    finally:
        world.close()
