"""GL-Robot in PyBullet at fidelity ``transmission``: each finger a serial chain θ1 → θ2
→ θ3 with no linkage parts; the actuator reaches the joints through the mechanism
model's T(q) (Eqs. 22–32) — τ' = X·τa on top of the springs — and the stops act as in the
linkage (θ2 and θ3 stops as joint limits, the parallelogram stop θ1 + θ2 ≥ α_parallel as
a stiff penalty with generalised force (λ, λ, 0)).

The rigid, non-back-drivable screw is modelled as a stiff drive-train spring on the
crank angle: τa = K (θa,motor − θa(q)) + D (θ̇a,motor − θ̇a(q)), θa,motor from the nut's
position through the slider-crank, θa(q) by loop closure. The nut force the motor feels
is Σ τa / (ds/dθa) over both fingers.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pybullet as pb

from glbench.description.gl_robot import ASSET_DIR, FINGERS, SERIAL_URDF_NAME
from glbench.errors import InvalidSimulation
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.mechanism.kinematics import crank_angle, nut_position
from glbench.mechanism.params import PHALANX_NAMES
from glbench.mechanism.scalar import LinearTable, scalar_linkage
from glbench.mechanism.workspace import crank_travel
from glbench.sim.gl_robot import GLRobotBody, Pose
from glbench.sim.world import World

__all__ = ["GLRobotTransmission"]


class GLRobotTransmission(GLRobotBody):
    """GL-Robot at fidelity ``transmission`` (same interface as :class:`GLRobotLinkage`)."""

    fidelity = "transmission"

    def __init__(
        self,
        world: World,
        params: GLRobotParams = DEFAULT_PARAMS,
        T_flange_to_world: Pose = ((0.0, 0.0, 0.5), (0.0, 0.0, 0.0, 1.0)),
        theta: tuple[float, float, float] | None = None,
        asset_dir: Path = ASSET_DIR,
        body: int | None = None,
    ) -> None:
        super().__init__(world, params, asset_dir / SERIAL_URDF_NAME, T_flange_to_world, body)
        c = world.client
        theta = self.initial_theta(theta)
        for f in FINGERS:
            for name, value in zip(PHALANX_NAMES, theta, strict=True):
                pb.resetJointState(self.body, self.joint[f"{f}_{name}_joint"], value, physicsClientId=c)
        # the slider-crank inverted by table: nut position → crank angle (monotonic)
        ta_lo, ta_hi = crank_travel(params)
        ta_grid = np.linspace(ta_lo - 0.05, ta_hi + 0.05, 4001)
        s_grid = nut_position(params, ta_grid)
        if not np.all(np.diff(s_grid) > 0):
            raise ValueError("nut position is not monotonic in the crank angle")
        self._crank_of_nut = LinearTable(s_grid.tolist(), ta_grid.tolist())
        self._linkage = scalar_linkage(params)
        # the phalanx joints, finger by finger, for one joint-state query per step
        self._joint_names = [f"{f}_{n}_joint" for f in FINGERS for n in PHALANX_NAMES]
        self._joints = [self.joint[name] for name in self._joint_names]
        self._torque_joints = self._joint_names
        self._held_rows = [self._joints.index(j) for j in self.held_stops.joints] if self.held_stops else []
        self.nut_start_m = float(nut_position(params, crank_angle(params, *theta)))
        self._nut_target_m = self.nut_start_m
        self._nut_speed_m_s = 0.0
        self._nut_force_n = 0.0
        self._theta_a = {f: float(crank_angle(params, *theta)) for f in FINGERS}
        self._crank_cmd: tuple[float, float, float] | None = None  # (nut target, θa, ds/dθa) last looked up

    def command_nut(self, travel_m: float, speed_m_s: float) -> None:
        """Hold the (virtual) nut at ``travel_m`` from its start, moving at ``speed_m_s``."""
        self._nut_target_m = self.nut_start_m + travel_m
        self._nut_speed_m_s = speed_m_s

    def nut_position_m(self) -> float:
        """The nut's position [m] (the motor's: the screw is rigid)."""
        return self._nut_target_m

    def nut_force_n(self) -> float:
        """Axial force on the nut in the closing direction [N] (last step)."""
        return self._nut_force_n

    def before_step(self) -> None:
        """Apply the drive train, springs and stops for the next step."""
        c = self._c
        p = self.params
        s = self.world.settings
        states = pb.getJointStates(self.body, self._joints, physicsClientId=c)
        if self.held_stops is not None:  # the distals' θ3 stops, from the same query
            self.held_stops.apply([states[i] for i in self._held_rows])
        linkage = self._linkage
        cached = self._crank_cmd
        if cached is None or cached[0] != self._nut_target_m:  # the nut stands still in most steps
            ta = self._crank_of_nut(self._nut_target_m)
            cached = self._crank_cmd = (self._nut_target_m, ta, linkage.nut_ratio(ta))
        ta_cmd = cached[1]
        ta_dot_cmd = self._nut_speed_m_s / cached[2]
        k = p.spring_stiffness_nm_per_rad
        torques: list[float] = []
        force = 0.0
        for i, f in enumerate(FINGERS):
            (t1, w1), (t2, w2), (t3, w3) = (state[:2] for state in states[3 * i : 3 * i + 3])
            try:
                ta, x1, x2, x3 = linkage.crank_and_transmission(t1, t2, t3)  # θa(q) and T's first row
                ratio = linkage.nut_ratio(ta)
            except ValueError as e:  # the loop cannot close there (KinematicsError), or the slider-crank
                raise InvalidSimulation(
                    "unreachable_pose",
                    f"finger {f} stands at θ = ({math.degrees(t1):.1f}°, {math.degrees(t2):.1f}°, "
                    f"{math.degrees(t3):.1f}°) at t = {self.world.t:.3f} s, where its drive's linkage cannot "
                    f"close ({e}): the physics diverged",
                ) from e
            ta_dot = x1 * w1 + x2 * w2 + x3 * w3
            tau_a = s.drive_stiffness_nm_per_rad * (ta_cmd - ta) + s.drive_damping_nm_s_per_rad * (ta_dot_cmd - ta_dot)
            tau = [x1 * tau_a, x2 * tau_a - k * (t2 - p.theta2_free_rad), x3 * tau_a - k * (t3 - p.theta3_free_rad)]
            phi2 = t1 + t2
            if phi2 < p.alpha_parallel_rad:  # the parallelogram stop: (λ, λ, 0), λ ≥ 0
                lam = s.stop_stiffness_nm_per_rad * (p.alpha_parallel_rad - phi2) - s.stop_damping_nm_s_per_rad * (
                    w1 + w2
                )
                lam = max(lam, 0.0)
                tau[0] += lam
                tau[1] += lam
            torques += tau
            force += tau_a / ratio
            self._theta_a[f] = ta
        pb.setJointMotorControlArray(self.body, self._joints, pb.TORQUE_CONTROL, forces=torques, physicsClientId=c)
        self._torques = torques
        self._nut_force_n = force

    def phalanx_angles(self, finger: str) -> tuple[float, float, float]:
        """(θ1, θ2, θ3) of ``finger`` [rad]."""
        return self.finger_angles()[finger]

    def finger_angles(self) -> dict[str, tuple[float, float, float]]:
        """Finger → (θ1, θ2, θ3) [rad], from one joint-state query."""
        t = [state[0] for state in pb.getJointStates(self.body, self._joints, physicsClientId=self._c)]
        return {f: (t[3 * i], t[3 * i + 1], t[3 * i + 2]) for i, f in enumerate(FINGERS)}

    def loop_drift_m(self) -> float:
        """No loops at this fidelity."""
        return 0.0

    def crank_angle_rad(self, finger: str) -> float:
        """θa(q) of ``finger`` at the last step [rad]."""
        return self._theta_a[finger]
