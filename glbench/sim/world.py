"""One simulated world per trial: a fresh PyBullet client in DIRECT mode, the engine
settings, gravity, a table, and the checks that end a broken simulation as invalid.

Frames: ``world`` has z up and its origin on the table top, at the table's centre.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from types import TracebackType
from typing import Any

import numpy as np
import pybullet as pb

from glbench.errors import InvalidSimulation, ParameterError
from glbench.sim.settings import SimSettings

__all__ = [
    "PRISM_COLLISION_MARGIN_M",
    "TABLE_FRICTION",
    "TABLE_SIZE_M",
    "World",
    "euler_quaternion",
    "name_maps",
    "quaternion_product",
    "rotation_matrix",
]

TABLE_SIZE_M = (1.2, 0.8, 0.05)
"""A lab table top (designed)."""
TABLE_FRICTION = 0.5
"""Coulomb friction of the table top: laminate against plastic or metal, 0.4–0.6."""
PRISM_COLLISION_MARGIN_M = 0.0003
"""The collision margin of a prism built by :meth:`World.add_prism` (measured: a hull
made with ``createCollisionShape`` collides PyBullet's 1 mm margin beyond its faces and
corners). Its faces are moved in by the margin, so they collide where stated; its corners
are swept round by it and stand m·(1/cos(π/n) − 1) short of the circle: 0.12 mm for a
square, 0.05 mm for a hexagon at 0.3 mm (at 1 mm, 0.41 mm for a square)."""


def name_maps(body: int, client: int) -> tuple[dict[str, int], dict[str, int]]:
    """(joint name → index, link name → index) of a PyBullet body; PyBullet reorders
    links, so glbench maps them by name.
    """
    joints: dict[str, int] = {}
    links: dict[str, int] = {}
    for j in range(pb.getNumJoints(body, physicsClientId=client)):
        info = pb.getJointInfo(body, j, physicsClientId=client)
        joints[info[1].decode()] = j
        links[info[12].decode()] = j
    return joints, links


def rotation_matrix(orientation_xyzw: tuple[float, ...]) -> np.ndarray:
    """The 3×3 rotation matrix of a quaternion (PyBullet's xyzw order)."""
    return np.array(pb.getMatrixFromQuaternion(list(orientation_xyzw))).reshape(3, 3)


def euler_quaternion(roll_pitch_yaw_rad: tuple[float, float, float]) -> tuple[float, float, float, float]:
    """The xyzw quaternion of fixed-axis x, y, z rotations (PyBullet's convention)."""
    q = pb.getQuaternionFromEuler(list(roll_pitch_yaw_rad))
    return (float(q[0]), float(q[1]), float(q[2]), float(q[3]))


def quaternion_product(a_xyzw: tuple[float, ...], b_xyzw: tuple[float, ...]) -> tuple[float, float, float, float]:
    """The rotation ``a`` then, in its frame, ``b`` (a·b; xyzw quaternions)."""
    q = pb.multiplyTransforms((0.0, 0.0, 0.0), list(a_xyzw), (0.0, 0.0, 0.0), list(b_xyzw))[1]
    return (float(q[0]), float(q[1]), float(q[2]), float(q[3]))


class World:
    """A PyBullet world, used for one trial and then closed.

    Args:
        settings: engine settings (see :mod:`glbench.sim.settings`).
        seed: the trial's seed (recorded with the world; each random consumer draws its own
            stream of it: :mod:`glbench.seeds`).
        table: whether to add the table.
        gui: open PyBullet's GUI to watch the world (a person's option; tests and
            benchmarks run ``DIRECT``).

    Raises:
        ParameterError: naming ``--gui`` where there is no display to open it on.
    """

    def __init__(self, settings: SimSettings, *, seed: int = 0, table: bool = True, gui: bool = False) -> None:
        self.settings = settings
        self.seed = int(seed)
        if gui and not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
            raise ParameterError(
                "--gui", "there is no display here ($DISPLAY is unset); --video FILE records the scene offscreen"
            )
        self.client = pb.connect(pb.GUI if gui else pb.DIRECT)
        self.t = 0.0
        self.steps = 0
        self._checks: list[Callable[[], None]] = []
        self._watched: list[int] = []
        self._contacts: tuple[tuple[Any, ...], ...] = ()  # the last step's, from its own query
        self._closed = False
        c = self.client
        pb.resetSimulation(physicsClientId=c)
        pb.setPhysicsEngineParameter(
            fixedTimeStep=settings.timestep_s,
            numSolverIterations=settings.solver_iterations,
            solverResidualThreshold=settings.solver_residual_threshold,
            erp=settings.erp,
            useSplitImpulse=int(settings.split_impulse),
            deterministicOverlappingPairs=1,  # contact order independent of memory layout
            physicsClientId=c,
        )
        pb.setGravity(0.0, 0.0, -settings.gravity_m_s2, physicsClientId=c)
        self.table_id: int | None = self._add_table() if table else None

    # --- bodies ------------------------------------------------------------------
    def _add_table(self) -> int:
        sx, sy, sz = TABLE_SIZE_M
        half = [0.5 * sx, 0.5 * sy, 0.5 * sz]
        col = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=self.client)
        vis = pb.createVisualShape(
            pb.GEOM_BOX, halfExtents=half, rgbaColor=[0.55, 0.45, 0.35, 1], physicsClientId=self.client
        )
        body = pb.createMultiBody(0.0, col, vis, basePosition=[0.0, 0.0, -0.5 * sz], physicsClientId=self.client)
        pb.changeDynamics(body, -1, lateralFriction=TABLE_FRICTION, physicsClientId=self.client)
        return int(body)

    def add_box(
        self,
        half_extents_m: tuple[float, float, float],
        position_m: tuple[float, float, float],
        *,
        orientation_xyzw: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0),
        mass_kg: float = 0.0,
        friction: float = 0.5,
    ) -> int:
        """A box (static when ``mass_kg`` is 0) with Coulomb ``friction``."""
        col = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=list(half_extents_m), physicsClientId=self.client)
        return self._add_body(col, mass_kg, position_m, orientation_xyzw, friction)

    def add_cylinder(
        self,
        radius_m: float,
        length_m: float,
        position_m: tuple[float, float, float],
        *,
        orientation_xyzw: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0),
        mass_kg: float = 0.0,
        friction: float = 0.5,
    ) -> int:
        """A cylinder along its local z (static when ``mass_kg`` is 0)."""
        if not (radius_m > 0.0 and length_m > 0.0):
            raise ParameterError("radius_m", "cylinder radius and length must be > 0")
        col = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=radius_m, height=length_m, physicsClientId=self.client)
        return self._add_body(col, mass_kg, position_m, orientation_xyzw, friction)

    def add_prism(
        self,
        sides: int,
        circumradius_m: float,
        length_m: float,
        position_m: tuple[float, float, float],
        *,
        orientation_xyzw: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0),
        mass_kg: float = 0.0,
        friction: float = 0.5,
    ) -> int:
        """A right prism whose section is the regular ``sides``-gon with its corners on a
        circle of ``circumradius_m``, one corner on the local +x axis, its axis along its
        local z (static when ``mass_kg`` is 0). It collides at its stated size: the hull is
        shrunk by :data:`PRISM_COLLISION_MARGIN_M`, the margin Bullet sweeps it by.
        """
        if not (isinstance(sides, int) and sides >= 3):
            raise ParameterError("sides", f"a prism needs an integer >= 3 sides, got {sides!r}")
        m = PRISM_COLLISION_MARGIN_M
        if not length_m > 2.0 * m:
            raise ParameterError("length_m", f"a prism must be longer than twice its {m * 1e3:g} mm collision margin")
        r = circumradius_m - m / math.cos(math.pi / sides)  # each face moved in by the margin
        if not r > 0.0:
            raise ParameterError("circumradius_m", f"a prism must be wider than its {m * 1e3:g} mm collision margin")
        half = 0.5 * length_m - m
        angles = [2.0 * math.pi * k / sides for k in range(sides)]
        vertices = [[r * math.cos(a), r * math.sin(a), z] for a in angles for z in (-half, half)]
        col = pb.createCollisionShape(pb.GEOM_MESH, vertices=vertices, physicsClientId=self.client)
        body = self._add_body(col, mass_kg, position_m, orientation_xyzw, friction)
        pb.changeDynamics(body, -1, collisionMargin=m, physicsClientId=self.client)
        return body

    def _add_body(
        self,
        collision: int,
        mass_kg: float,
        position_m: tuple[float, float, float],
        orientation_xyzw: tuple[float, float, float, float],
        friction: float,
    ) -> int:
        if not (math.isfinite(mass_kg) and mass_kg >= 0.0):
            raise ParameterError("mass_kg", f"must be a finite number >= 0, got {mass_kg!r}")
        if not (math.isfinite(friction) and friction >= 0.0):
            raise ParameterError("friction", f"must be a finite number >= 0, got {friction!r}")
        body = pb.createMultiBody(
            mass_kg,
            collision,
            -1,
            basePosition=list(position_m),
            baseOrientation=list(orientation_xyzw),
            physicsClientId=self.client,
        )
        pb.changeDynamics(
            body, -1, lateralFriction=friction, spinningFriction=0.0, rollingFriction=0.0, physicsClientId=self.client
        )
        if mass_kg > 0.0:
            self._watched.append(int(body))
        return int(body)

    def aabb(self, body: int, link: int = -1) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """The axis-aligned box around ``body``'s link ``link`` (−1: its base), world [m]:
        (lowest corner, highest corner), collision margins included.
        """
        lo, hi = pb.getAABB(body, link, physicsClientId=self.client)
        return (lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2])

    def base_pose(self, body: int) -> tuple[np.ndarray, tuple[float, float, float, float]]:
        """``body``'s base position (world) [m] and orientation (xyzw)."""
        pos, orn = pb.getBasePositionAndOrientation(body, physicsClientId=self.client)
        return np.array(pos), (float(orn[0]), float(orn[1]), float(orn[2]), float(orn[3]))

    def set_friction(self, body: int, friction: float, link: int = -1) -> None:
        """Set the Coulomb friction of ``body``'s ``link`` (its base by default)."""
        if not (math.isfinite(friction) and friction >= 0.0):
            raise ParameterError("friction", f"must be a finite number >= 0, got {friction!r}")
        pb.changeDynamics(body, link, lateralFriction=friction, physicsClientId=self.client)

    def watch(self, body: int) -> None:
        """Check ``body`` for NaN and for leaving the scene at every step."""
        self._watched.append(int(body))

    def add_check(self, check: Callable[[], None]) -> None:
        """Run ``check`` after every step; it raises :class:`InvalidSimulation`."""
        self._checks.append(check)

    def contact_points(self) -> tuple[tuple[Any, ...], ...]:
        """Every contact point of the last step, as PyBullet's ``getContactPoints()``
        gives them (empty before the first): the step's own query, which its health
        check makes anyway. Every step goes through :meth:`step`, so it is current.
        """
        return self._contacts

    # --- time --------------------------------------------------------------------
    def step(self) -> None:
        """Advance one timestep and run the health checks.

        Raises:
            InvalidSimulation: if the physics broke.
        """
        pb.stepSimulation(physicsClientId=self.client)
        self.steps += 1
        self.t = self.steps * self.settings.timestep_s
        self._check_bodies()
        for check in self._checks:
            check()

    def _check_bodies(self) -> None:
        r = self.settings.scene_radius_m
        for body in self._watched:
            pos, orn = pb.getBasePositionAndOrientation(body, physicsClientId=self.client)
            # a sum is finite if every term is (the exact test only where it is not: per step)
            if not math.isfinite(pos[0] + pos[1] + pos[2] + orn[0] + orn[1] + orn[2] + orn[3]) and not all(
                math.isfinite(x) for x in (*pos, *orn)
            ):
                raise InvalidSimulation("nan", f"body {body} has a non-finite pose at t = {self.t:.3f} s")
            if math.hypot(*pos) > r:
                raise InvalidSimulation(
                    "left_scene", f"body {body} is {math.hypot(*pos):.2f} m from the origin (> {r} m)"
                )
        tol = self.settings.penetration_tolerance_m
        self._contacts = pb.getContactPoints(physicsClientId=self.client)
        for contact in self._contacts:
            if contact[8] < -tol:
                raise InvalidSimulation(
                    "penetration",
                    f"bodies {contact[1]} and {contact[2]} interpenetrate by {-contact[8] * 1e3:.1f} mm "
                    f"(> {tol * 1e3:.1f} mm) at t = {self.t:.3f} s",
                )

    # --- lifetime ----------------------------------------------------------------
    def close(self) -> None:
        """Disconnect the client (idempotent)."""
        if not self._closed:
            pb.disconnect(physicsClientId=self.client)
            self._closed = True

    def __enter__(self) -> World:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()
