"""The drive model's current for a pinch force: GL-Robot's statics in parallel mode
(Eq. 34), the screw's driving efficiency and the motor's dry friction — what a current
limit must be set to for the motor to stall at that force.
"""

from __future__ import annotations

from glbench.driver.motor import DEFAULT_MOTOR, MotorParams
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.mechanism.drive import motor_torque_for
from glbench.mechanism.envelope import parallel_force
from glbench.mechanism.kinematics import crank_angle

__all__ = ["model_current_for_force"]


def model_current_for_force(
    theta1_rad: float, force_n: float, params: GLRobotParams = DEFAULT_PARAMS, motor: MotorParams = DEFAULT_MOTOR
) -> float:
    """The current [A] whose stall torque makes ``force_n`` at the distal midpoint in
    parallel mode at θ1 (the screw's driving efficiency and the motor's dry friction in).
    """
    f0 = parallel_force(params, theta1_rad, 0.0)
    tau_a = (force_n - f0) / (parallel_force(params, theta1_rad, 1.0) - f0)
    ta = float(crank_angle(params, theta1_rad, params.alpha_parallel_rad - theta1_rad, 0.0))
    torque = float(motor_torque_for(params, tau_a, ta)) + motor.coulomb_friction_nm
    return torque / motor.torque_constant_nm_per_a
