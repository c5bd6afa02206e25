"""GL-Robot in PyBullet at fidelity ``linkage``: the URDF's full linkage, its loops
closed by point-to-point constraints from ``gl_robot.loops.json``, one actuated joint —
the lead-screw nut, slaved to the motor — driving both fingers, the torsion springs (with
their preload) as joint torques, the stops as joint limits.

The nut is position-controlled at the motor's shaft angle × pitch/2π with the screw's
force capacity: the screw is rigid and, not being back-drivable, moves only when the
motor turns (:class:`glbench.driver.motor.MotorDriver` decides that from the nut force
this class measures).
"""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pybullet as pb

from glbench.description.gl_robot import ASSET_DIR, FINGERS, LOOPS_NAME, URDF_NAME, urdf_joint_positions
from glbench.errors import InvalidSimulation, ParameterError
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.mechanism.params import PHALANX_NAMES
from glbench.sim.world import World, name_maps

__all__ = ["PAD_FRICTION", "PAD_TORSION_RADIUS_M", "GLRobotBody", "GLRobotLinkage", "HeldStops", "Pose"]


Pose = tuple[tuple[float, float, float], tuple[float, float, float, float]]
"""(position [m], orientation quaternion xyzw) — PyBullet's order."""


PAD_FRICTION = 1.0
"""GL-Robot's phalanges carry rubber pads; their coefficient is the reference (1.0), so
the contact's μ is the object's (PyBullet combines friction as the product)."""
PAD_CONTACT_STIFFNESS_N_PER_M = 2.0e6
"""The pads' contact stiffness, per contact point: a 1 mm polyurethane pad (designed;
Shore A 90, E ≈ 20 MPa) under a flat face's 20 × 20 mm patch is
E·A/t = 2e7 · 4e-4 / 1e-3 = 8e6 N/m, which Bullet's manifold spreads over a face
contact's four points. A rigid pad meeting a face along an edge (a line contact) let the
solver put the whole load on one of the line's points and balance the moment that made
with friction, taken from what the grasp could hold; a compliant pad shares it. In series
with an object's own contact stiffness (a fragile shell's), as Bullet combines them."""
PAD_CONTACT_DAMPING_N_S_PER_M = 2000.0
"""The pads' contact damping: c = k·τ with the pad's relaxation τ = 1 ms (2e6 · 1e-3).
Bullet adds the two bodies' contact dampings (a series pair's would combine as its
stiffnesses do): on a fragile shell's soft contact the pad's damping dominates."""
PAD_TORSION_RADIUS_M = 0.005
"""The pads' torsional friction: a contact patch resists turning about its normal with a
torque of μ·N·r, r the pressure-weighted mean distance from the patch's centre. Bullet's
point contacts have none of it (a rigid pad's normal force sits on one manifold point),
so it is given as the pads' spinning friction: Bullet bounds the torsional impulse by
(spinning_pad·μ_object + spinning_object·μ_pad)·N, i.e. r·μ·N with the objects' spinning
friction 0. r = 5 mm is a strip across the 20 mm pad under uniform pressure (r = w/4) —
the patch a flat face or an edge makes across the pad; a wider face has more, a ball's
small patch less. Without it the hammer, the adjustable wrench and the 25 kg dumbbell
turned in the grip (31°, 77°, 38°); with it they turn 1.4°, 0.2°, 4.7°."""


class HeldStops:
    """Lower joint stops whose limit rows keep acting while a joint rests on them.

    Built where ``SimSettings.stop_rows`` is ``"held"``. Before each step, each joint's
    lower limit is:

    * where the joint is, if it rests on its stop or within :attr:`MARGIN_RAD` above it
      (turning away slower than :attr:`LEAVING_RAD_S`): the row acts with no error to
      correct, so it holds the joint without pushing it clear;
    * part of the way back to the stop (:attr:`RETURN`), if the joint is through it by
      less than :attr:`DEEP_RAD`: pushed back, the limit still above the joint;
    * the stop itself otherwise: a joint clear of it or leaving it, or one driven deep
      through it (Bullet's own correction then).

    Args:
        body: the body whose joints these are.
        joints: the joints' indices (each lower limit is its stop; the upper ones stay).
        client: the physics client.
    """

    DEEP_RAD = 0.01
    """0.57°: over three times the deepest a loaded stop was driven through by a lapsing row
    (0.17°, the distal on the parallel pull-out's block); deeper is a crash into the stop."""
    RETURN = 0.5
    """The share of a joint's depth through its stop that the limit moves back per step:
    any share below 1 keeps the limit above the joint, so the row never lapses."""
    MARGIN_RAD = 5.0e-4
    """How far above its stop a resting joint is held where it is (0.03°)."""
    LEAVING_RAD_S = 1.0e-3
    """A joint turning away from its stop faster than this leaves it: 1 mrad/s. Measured
    at ``transmission``: a held distal's speed is below 1e-15 rad/s in the hold, and the
    distal wrapping the 40° graded cylinder at 60 rpm turns in at up to 0.61 rad/s."""

    def __init__(self, body: int, joints: list[int], client: int) -> None:
        self.body = body
        self.joints = list(joints)
        self._c = client
        info = [pb.getJointInfo(body, j, physicsClientId=client) for j in self.joints]
        self.stops = [float(i[8]) for i in info]
        self._upper = [float(i[9]) for i in info]
        self._lower = list(self.stops)  # the limits set now

    def apply(self, states: Sequence[Sequence[Any]] | None = None) -> None:
        """Set each joint's lower limit for the next step, from the joints' states now
        (PyBullet's ``getJointStates`` of :attr:`joints`, in their order; queried here
        when not given).
        """
        if states is None:
            states = pb.getJointStates(self.body, self.joints, physicsClientId=self._c)
        for i, (stop, state) in enumerate(zip(self.stops, states, strict=True)):
            q, v = state[0], state[1]
            if stop - self.DEEP_RAD <= q < stop:
                lower = q + self.RETURN * (stop - q)
            elif stop <= q <= stop + self.MARGIN_RAD and v <= self.LEAVING_RAD_S:
                lower = q
            else:
                lower = stop
            if lower != self._lower[i]:
                pb.changeDynamics(
                    self.body,
                    self.joints[i],
                    jointLowerLimit=lower,
                    jointUpperLimit=self._upper[i],
                    physicsClientId=self._c,
                )
                self._lower[i] = lower


_SPRING_JOINTS = ("intermediate", "rocker", "parallelogram_bar", "proximal", "distal")
"""The joints a finger's springs act on at fidelity ``linkage``, in the order
:meth:`GLRobotLinkage.before_step` computes their torques."""


@dataclass(frozen=True)
class _Loop:
    name: str
    constraint: int
    link_a: int
    point_a: tuple[float, float, float]
    link_b: int
    point_b: tuple[float, float, float]


class GLRobotBody:
    """What both fidelities share: loading a GL-Robot description (or taking GL-Robot's
    links in a composed arm body), mapping its joints and links by name, the dynamics
    settings of its links, and the pads' frames.
    """

    fidelity: str = ""
    """The fidelity of the subclass (the settings of its world must name it)."""

    def __init__(
        self,
        world: World,
        params: GLRobotParams,
        urdf: Path,
        T_flange_to_world: Pose,
        body: int | None,
    ) -> None:
        if world.settings.fidelity != self.fidelity:
            raise ParameterError(
                "fidelity",
                f"a {self.fidelity!r} GL-Robot in a world of {world.settings.fidelity!r} settings: "
                "build the world with settings_for(fidelity)",
            )
        self.world = world
        self.params = params
        c = world.client
        self._c = c
        tree = ET.parse(urdf).getroot()
        self._own_links = {e.get("name") for e in tree if e.tag == "link"}
        if body is None:
            body = pb.loadURDF(
                str(urdf),
                basePosition=list(T_flange_to_world[0]),
                baseOrientation=list(T_flange_to_world[1]),
                useFixedBase=True,
                # without it PyBullet recomputes inertia from collision shapes, and links
                # with none get ~1e-9 kg·m²
                flags=pb.URDF_USE_INERTIA_FROM_FILE,
                physicsClientId=c,
            )
            self.link: dict[str, int] = {"gl_flange": -1}
        else:
            self.link = {}  # GL-Robot composed with an arm: its links are among the arm's
        self.body = body
        self.joint, links = name_maps(self.body, c)
        self.link.update(links)
        self._configure_dynamics()
        self.phalanx_links: list[list[int]] = [[self.link[f"{f}_{p}"] for p in PHALANX_NAMES] for f in FINGERS]
        """Per finger (``FINGERS`` order), its phalanges' link indices (``PHALANX_NAMES``
        order): what ground truth reads contacts on."""
        self.held_stops: HeldStops | None = None
        """The loaded stops' rows kept acting (``stop_rows = "held"``), or None."""
        if world.settings.stop_rows == "held":
            self.held_stops = HeldStops(self.body, [self.joint[n] for n in self.loaded_stop_joints()], c)
        self._torque_joints: list[str] = []  # the joints before_step commands, in its order
        self._torques: list[float] = []  # their torques [N·m] in the last before_step

    @property
    def commanded_torques_nm(self) -> dict[str, float]:
        """Joint → the torque [N·m] the last :meth:`before_step` commanded (PyBullet reads
        TORQUE_CONTROL back as 0, so they are kept here).
        """
        if not self._torques:  # before the first step
            return {}
        return dict(zip(self._torque_joints, self._torques, strict=True))

    def initial_theta(self, theta: tuple[float, float, float] | None) -> tuple[float, float, float]:
        """``theta``, or by default fully open in parallel mode."""
        lo = self.params.theta1_min_rad
        return theta or (lo, self.params.alpha_parallel_rad - lo, 0.0)

    def contact_arm_m(self, finger: str, phalanx: str, point_m: tuple[float, float, float]) -> float:
        """k_i: the distance [m] from the phalanx's joint along the phalanx to a world
        point (Eq. 19's contact arm).
        """
        origin, rot = self.pad_frame(finger, phalanx)
        return float((rot.T @ (np.array(point_m) - origin))[0])

    # --- the interface both fidelities implement ----------------------------------
    def command_nut(self, travel_m: float, speed_m_s: float) -> None:
        """Hold the nut at ``travel_m`` from its start, moving at ``speed_m_s``."""
        raise NotImplementedError

    def nut_position_m(self) -> float:
        """Nut position [m] along the palm's axis."""
        raise NotImplementedError

    def nut_force_n(self) -> float:
        """Axial force the screw puts on the nut in the closing direction [N]."""
        raise NotImplementedError

    def before_step(self) -> None:
        """Apply the actuator, springs and stops for the next step."""
        raise NotImplementedError

    def loaded_stop_joints(self) -> list[str]:
        """The joints whose lower limit is a stop that a grasp loads: the distals' θ3 stop."""
        return [f"{f}_distal_joint" for f in FINGERS]

    def phalanx_angles(self, finger: str) -> tuple[float, float, float]:
        """(θ1, θ2, θ3) of ``finger`` [rad], in the model's coordinates."""
        raise NotImplementedError

    def finger_angles(self) -> dict[str, tuple[float, float, float]]:
        """Finger → (θ1, θ2, θ3) [rad], in the model's coordinates."""
        raise NotImplementedError

    def loop_drift_m(self) -> float:
        """The largest open loop constraint [m] (0 where there are none)."""
        raise NotImplementedError

    def _configure_dynamics(self) -> None:
        s = self.world.settings
        c = self._c
        own = {j for name, j in self.link.items() if name in self._own_links}
        pads = {self.link[f"{f}_{p}"] for f in FINGERS for p in PHALANX_NAMES} & own
        for j in sorted(own):
            mass, _, inertia = pb.getDynamicsInfo(self.body, j, physicsClientId=c)[:3]
            # Separate calls: passed together with maxJointVelocity or damping,
            # localInertiaDiagonal is silently ignored (PyBullet 3.2.7).
            pb.changeDynamics(self.body, j, maxJointVelocity=s.max_joint_velocity_rad_s, physicsClientId=c)
            pb.changeDynamics(self.body, j, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0, physicsClientId=c)
            if j >= 0 and mass > 0.0:
                scale = max(1.0, s.link_mass_floor_kg / mass) if mass > 1e-5 else 1.0
                pb.changeDynamics(
                    self.body,
                    j,
                    mass=mass * scale,
                    localInertiaDiagonal=[s.inertia_inflation * scale * x for x in inertia],
                    physicsClientId=c,
                )
            # rubber pads: an object's spec states its friction against them, and PyBullet
            # multiplies the two bodies' coefficients; the patch's torsional friction
            pb.changeDynamics(
                self.body, j, lateralFriction=PAD_FRICTION, spinningFriction=PAD_TORSION_RADIUS_M, physicsClientId=c
            )
            if j in pads:
                pb.changeDynamics(
                    self.body,
                    j,
                    contactStiffness=PAD_CONTACT_STIFFNESS_N_PER_M,
                    contactDamping=PAD_CONTACT_DAMPING_N_S_PER_M,
                    physicsClientId=c,
                )
            if j >= 0:
                # the default velocity motors would act as joint friction on the passive joints
                pb.setJointMotorControl2(self.body, j, pb.VELOCITY_CONTROL, force=0.0, physicsClientId=c)

    def pad_frame(self, finger: str, phalanx: str) -> tuple[np.ndarray, np.ndarray]:
        """World position of the link frame and rotation matrix of ``finger``'s phalanx."""
        st = pb.getLinkState(
            self.body, self.link[f"{finger}_{phalanx}"], computeForwardKinematics=True, physicsClientId=self._c
        )
        return np.array(st[4]), np.array(pb.getMatrixFromQuaternion(st[5])).reshape(3, 3)


class GLRobotLinkage(GLRobotBody):
    """GL-Robot at fidelity ``linkage`` in ``world``.

    Args:
        world: the world to load into.
        params: mechanism parameters (must match the committed URDF).
        T_flange_to_world: pose of ``gl_flange`` in the world.
        theta: initial (θ1, θ2, θ3) of both fingers [rad] (default: fully open,
            parallel mode).
    """

    fidelity = "linkage"

    def __init__(
        self,
        world: World,
        params: GLRobotParams = DEFAULT_PARAMS,
        T_flange_to_world: Pose = ((0.0, 0.0, 0.5), (0.0, 0.0, 0.0, 1.0)),
        theta: tuple[float, float, float] | None = None,
        asset_dir: Path = ASSET_DIR,
        body: int | None = None,
    ) -> None:
        super().__init__(world, params, asset_dir / URDF_NAME, T_flange_to_world, body)
        c = world.client
        sidecar = json.loads((asset_dir / LOOPS_NAME).read_text())
        theta = self.initial_theta(theta)
        for name, value in urdf_joint_positions(params, *theta).items():
            pb.resetJointState(self.body, self.joint[name], value, physicsClientId=c)
        self.nut_start_m = pb.getJointState(self.body, self.joint["nut_joint"], physicsClientId=c)[0]
        self.loops = [self._close_loop(loop) for loop in sidecar["loops"]]
        self._nut_target_m = self.nut_start_m
        self._nut_speed_m_s = 0.0
        self._phalanx_joints = [self.joint[f"{f}_{n}_joint"] for f in FINGERS for n in PHALANX_NAMES]
        self._spring_joint_names = [f"{f}_{n}_joint" for f in FINGERS for n in _SPRING_JOINTS]
        self._spring_joints = [self.joint[name] for name in self._spring_joint_names]
        self._torque_joints = self._spring_joint_names
        world.add_check(self._check_loops)
        self._check_every = max(1, round(0.01 / world.settings.timestep_s))  # loop check at 100 Hz

    def _com_point(self, link: int, point_link: tuple[float, float, float]) -> tuple[float, float, float]:
        # constraint pivots are given in the link's centre-of-mass frame
        pos, orn = pb.getDynamicsInfo(self.body, link, physicsClientId=self._c)[3:5]
        inv_pos, inv_orn = pb.invertTransform(pos, orn)
        p = pb.multiplyTransforms(inv_pos, inv_orn, point_link, (0, 0, 0, 1))[0]
        return (p[0], p[1], p[2])

    def _close_loop(self, loop: dict[str, object]) -> _Loop:
        la, lb = self.link[str(loop["link_a"])], self.link[str(loop["link_b"])]
        xa, ya, za = (float(x) for x in loop["point_a_m"])  # type: ignore[attr-defined]
        xb, yb, zb = (float(x) for x in loop["point_b_m"])  # type: ignore[attr-defined]
        pa, pbb = (xa, ya, za), (xb, yb, zb)
        cid = pb.createConstraint(
            self.body,
            la,
            self.body,
            lb,
            pb.JOINT_POINT2POINT,
            [0, 0, 0],
            self._com_point(la, pa),
            self._com_point(lb, pbb),
            physicsClientId=self._c,
        )
        # never cap it: the pins carry ~56 N per N·m of crank torque
        pb.changeConstraint(cid, maxForce=1e9, physicsClientId=self._c)
        return _Loop(str(loop["name"]), cid, la, pa, lb, pbb)

    # --- the actuator ------------------------------------------------------------
    def command_nut(self, travel_m: float, speed_m_s: float) -> None:
        """Hold the nut at ``travel_m`` from its start, moving at ``speed_m_s``."""
        self._nut_target_m = self.nut_start_m + travel_m
        self._nut_speed_m_s = speed_m_s

    def nut_position_m(self) -> float:
        """Nut position [m] along the palm's axis (URDF joint value)."""
        return float(pb.getJointState(self.body, self.joint["nut_joint"], physicsClientId=self._c)[0])

    def nut_force_n(self) -> float:
        """Axial force the screw puts on the nut in the closing direction [N] (last step)."""
        return float(pb.getJointState(self.body, self.joint["nut_joint"], physicsClientId=self._c)[3])

    # --- per step ----------------------------------------------------------------
    def loaded_stop_joints(self) -> list[str]:
        """The distals' θ3 stops and the intermediates' parallelogram stops (their lower limits)."""
        return [*super().loaded_stop_joints(), *(f"{f}_intermediate_joint" for f in FINGERS)]

    def before_step(self) -> None:
        """Apply the nut set-point, the springs and the θ2 stop for the next step."""
        c = self._c
        s = self.world.settings
        if self.held_stops is not None:
            self.held_stops.apply()
        pb.setJointMotorControl2(
            self.body,
            self.joint["nut_joint"],
            pb.POSITION_CONTROL,
            targetPosition=self._nut_target_m,
            targetVelocity=self._nut_speed_m_s,
            positionGain=s.nut_position_gain,
            velocityGain=1.0,
            force=s.nut_max_force_n,
            physicsClientId=c,
        )
        p = self.params
        k = p.spring_stiffness_nm_per_rad
        states = pb.getJointStates(self.body, self._phalanx_joints, physicsClientId=c)
        torques: list[float] = []
        for i in range(len(FINGERS)):
            (t1, w1), (phi2, w2), (t3, _) = (state[:2] for state in states[3 * i : 3 * i + 3])
            t2, w_rel = phi2 - t1, w2 - w1
            tau2 = -k * (t2 - p.theta2_free_rad)  # Eq. 32's −K2 Δθ2, preload included
            # θ2 ∈ [θ2min, θ2max] is not a tree joint: a stiff, damped penalty stop
            if t2 < p.theta2_min_rad:
                tau2 += s.stop_stiffness_nm_per_rad * (p.theta2_min_rad - t2) - s.stop_damping_nm_s_per_rad * min(
                    w_rel, 0.0
                )
            elif t2 > p.theta2_max_rad:
                tau2 -= s.stop_stiffness_nm_per_rad * (t2 - p.theta2_max_rad) + s.stop_damping_nm_s_per_rad * max(
                    w_rel, 0.0
                )
            tau3 = -k * (t3 - p.theta3_free_rad)
            # τ2 acts between proximal and intermediate; in the tree (palm → bar → rocker →
            # intermediate, palm → proximal) that is +τ2 on the intermediate, rocker and
            # bar joints and −τ2 on the proximal joint (the rocker and bar net nothing):
            # the order of _SPRING_JOINTS
            torques += (tau2, tau2, tau2, -tau2, tau3)
        pb.setJointMotorControlArray(
            self.body, self._spring_joints, pb.TORQUE_CONTROL, forces=torques, physicsClientId=c
        )
        self._torques = torques

    # --- state (ground truth: for scoring only) ------------------------------------
    def phalanx_angles(self, finger: str) -> tuple[float, float, float]:
        """(θ1, θ2, θ3) of ``finger`` ("r" or "l") [rad], in the model's coordinates."""
        return self.finger_angles()[finger]

    def finger_angles(self) -> dict[str, tuple[float, float, float]]:
        """Finger → (θ1, θ2, θ3) [rad], from one joint-state query."""
        q = [state[0] for state in pb.getJointStates(self.body, self._phalanx_joints, physicsClientId=self._c)]
        return {f: (q[3 * i], q[3 * i + 1] - q[3 * i], q[3 * i + 2]) for i, f in enumerate(FINGERS)}

    def loop_drift_m(self) -> float:
        """The largest gap [m] between the two pivots of any loop constraint."""
        worst = 0.0
        for loop in self.loops:
            sa = pb.getLinkState(self.body, loop.link_a, computeForwardKinematics=True, physicsClientId=self._c)
            sb = pb.getLinkState(self.body, loop.link_b, computeForwardKinematics=True, physicsClientId=self._c)
            pa = pb.multiplyTransforms(sa[4], sa[5], loop.point_a, (0, 0, 0, 1))[0]
            pbb = pb.multiplyTransforms(sb[4], sb[5], loop.point_b, (0, 0, 0, 1))[0]
            worst = max(worst, math.dist(pa, pbb))
        return worst

    def _check_loops(self) -> None:
        if self.world.steps % self._check_every:
            return
        drift = self.loop_drift_m()
        tol = self.world.settings.loop_drift_tolerance_m
        if not math.isfinite(drift):
            raise InvalidSimulation("nan", f"GL-Robot's state is not finite at t = {self.world.t:.3f} s")
        if drift > tol:
            raise InvalidSimulation(
                "loop_drift",
                f"a loop constraint is {drift * 1e3:.2f} mm open (> {tol * 1e3:.2f} mm) at t = {self.world.t:.3f} s",
            )
