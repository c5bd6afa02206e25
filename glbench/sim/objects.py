"""Objects of the set in a world: loaded from their generated URDFs, placed in a resting
pose on the table, their surfaces set from the spec, and — for the elastic ring — its
force–deflection law applied as the spring between its halves.

Poses. PyBullet reports a body's base *centre of mass*; the object frame (the spec's
frame: origin at the bottom centre of the bounding box) is recovered with the inertial
frame (position and principal-axes orientation, :meth:`SimObject.frame_pose`). Quaternions are xyzw.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pybullet as pb

from glbench.io import dumps_json
from glbench.objects.registry import ObjectSet
from glbench.objects.spec import URDF_COLLISION_MARGIN_M, CompliantSpec, ObjectSpec
from glbench.sim.fixtures import slide_body
from glbench.sim.gl_robot import Pose
from glbench.sim.settings import SimSettings, settings_for
from glbench.sim.world import World

__all__ = [
    "CALIBRATION_FORCES_N",
    "CALIBRATION_NAME",
    "SimObject",
    "calibrate_compliant",
    "load_object",
    "render_calibrations",
]

DROP_M = 0.002
"""Objects are released this far above their resting height (no initial penetration)."""


@dataclass
class SimObject:
    """An object of the set in a world.

    Attributes:
        world: the world.
        spec: its spec.
        body: the PyBullet body.
        links: its links (-1 for the base; the ring's moving half is 0).
    """

    world: World
    spec: ObjectSpec
    body: int
    links: tuple[int, ...]

    def frame_pose(self) -> Pose:
        """The object frame's pose in the world (position [m], quaternion xyzw)."""
        c = self.world.client
        com, orn = pb.getBasePositionAndOrientation(self.body, physicsClientId=c)
        info = pb.getDynamicsInfo(self.body, -1, physicsClientId=c)
        # the inertial frame: the COM, turned to the principal axes PyBullet diagonalised
        inv = pb.invertTransform(info[3], info[4])
        pos, q = pb.multiplyTransforms(com, orn, inv[0], inv[1])
        return (pos[0], pos[1], pos[2]), (q[0], q[1], q[2], q[3])

    def tracker(self, point_m: tuple[float, float, float]) -> Callable[[], tuple[float, float, float]]:
        """Where the material point now at ``point_m`` (world) is as the object moves
        (a function returning its world position [m]).
        """
        c = self.world.client
        pos, orn = pb.getBasePositionAndOrientation(self.body, physicsClientId=c)
        inv_pos, inv_orn = pb.invertTransform(pos, orn)
        local = pb.multiplyTransforms(inv_pos, inv_orn, point_m, (0.0, 0.0, 0.0, 1.0))[0]

        def where() -> tuple[float, float, float]:
            p, q = pb.getBasePositionAndOrientation(self.body, physicsClientId=c)
            x = pb.multiplyTransforms(p, q, local, (0.0, 0.0, 0.0, 1.0))[0]
            return (x[0], x[1], x[2])

        return where

    def on_table(self) -> bool:
        """Whether the object touches the table now."""
        table = self.world.table_id
        return table is not None and bool(
            pb.getContactPoints(bodyA=self.body, bodyB=table, physicsClientId=self.world.client)
        )

    def com_m(self) -> tuple[float, float, float]:
        """The base's centre of mass in the world [m] (the whole object's, but for the
        elastic ring's moving half).
        """
        pos = pb.getBasePositionAndOrientation(self.body, physicsClientId=self.world.client)[0]
        return (pos[0], pos[1], pos[2])

    def deflection_m(self) -> float:
        """The compliant object's deflection Δd [m] (0 for a rigid one)."""
        if self.spec.compliant is None:
            return 0.0
        return -float(pb.getJointState(self.body, 0, physicsClientId=self.world.client)[0])

    def before_step(self) -> None:
        """Apply the compliant object's spring and damper (a no-op for rigid objects)."""
        law = self.spec.compliant
        if law is None:
            return
        c = self.world.client
        q, v = pb.getJointState(self.body, 0, physicsClientId=c)[:2]
        # q < 0 squeezes: the spring pushes the halves apart (+x on the moving half)
        force = law.force_n(-q) - law.damping_n_s_per_m * v
        pb.setJointMotorControl2(self.body, 0, pb.TORQUE_CONTROL, force=force, physicsClientId=c)


def load_object(
    world: World,
    objects: ObjectSet,
    name: str,
    position_xy_m: tuple[float, float] = (0.0, 0.0),
    *,
    yaw_rad: float = 0.0,
    rest_pose: str = "upright",
    height_m: float | None = None,
    fixed: bool = False,
) -> SimObject:
    """Load object ``name`` resting in ``rest_pose`` at ``position_xy_m`` on the table,
    turned by ``yaw_rad`` about the vertical (or with its frame at ``height_m``).
    """
    spec = objects.spec(name)
    pose = spec.rest_pose(rest_pose)
    c = world.client
    q_rest = pb.getQuaternionFromEuler(pose.rpy_rad)
    q = pb.multiplyTransforms((0, 0, 0), pb.getQuaternionFromEuler((0.0, 0.0, yaw_rad)), (0, 0, 0), q_rest)[1]
    z = pose.origin_height_m + DROP_M if height_m is None else height_m
    body = pb.loadURDF(
        str(objects.urdf_path(name)),
        basePosition=[position_xy_m[0], position_xy_m[1], z],
        baseOrientation=list(q),
        useFixedBase=fixed,
        flags=pb.URDF_USE_INERTIA_FROM_FILE,
        physicsClientId=c,
    )
    links = (-1, *range(pb.getNumJoints(body, physicsClientId=c)))
    stiffness = spec.compression.stiffness_n_per_m if spec.compression is not None else None
    for link in links:
        pb.changeDynamics(
            body,
            link,
            lateralFriction=spec.friction,
            spinningFriction=0.0,
            rollingFriction=spec.rolling_friction,
            restitution=spec.restitution,
            physicsClientId=c,
        )
        pb.changeDynamics(body, link, linearDamping=0.0, angularDamping=0.0, physicsClientId=c)
        if spec.collision_margin_m != URDF_COLLISION_MARGIN_M:  # the hulls were written shrunk by it
            pb.changeDynamics(body, link, collisionMargin=spec.collision_margin_m, physicsClientId=c)
        if stiffness is not None:
            # two contacts in series (one per pad) make the plate-to-plate stiffness; each
            # critically damped for the object's mass on it: c = 2·sqrt(k·m)
            k = 2.0 * stiffness
            pb.changeDynamics(
                body, link, contactStiffness=k, contactDamping=2.0 * math.sqrt(k * spec.mass_kg), physicsClientId=c
            )
    if spec.compliant is not None:
        pb.changeDynamics(body, 0, maxJointVelocity=1e3, jointDamping=0.0, physicsClientId=c)
        pb.setJointMotorControl2(body, 0, pb.VELOCITY_CONTROL, force=0.0, physicsClientId=c)
    if not fixed:
        world.watch(body)
    return SimObject(world, spec, int(body), links)


# --- calibration of compliant objects (Fig. 14-A, Fig. 16-A) ---------------------

CALIBRATION_FORCES_N = tuple(float(f) for f in range(0, 101, 5))
"""The paper's calibration: 0 to 100 N in 5 N steps (section IV-A-2)."""
CALIBRATION_NAME = "calibration.json"
_SETTLE_S = 0.6
"""Hold per force step: the ring's halves settle in ~0.1 s (damping 20 N·s/m, 12 g half)."""


def calibrate_compliant(
    objects: ObjectSet, name: str, settings: SimSettings | None = None
) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
    """The dynamometer calibration of a compliant object, simulated: the object's fixed
    half is held (a rigid wall), no gravity; the dynamometer's plate, on a slide along
    x, presses the moving half through a contact with each force of
    :data:`CALIBRATION_FORCES_N`, and the deflection is read when it has settled.
    Returns (forces [N], deflections [m], the coefficients of the cubic least-squares
    fit Δd(F) = c1·F + c2·F² + c3·F³ [m/N^k]).
    """
    base = settings or settings_for("transmission")
    world = World(base.with_(gravity_m_s2=0.0), table=False)
    try:
        obj = load_object(world, objects, name, (0.0, 0.0), height_m=0.0, fixed=True)
        c = world.client
        half_x = 0.5 * objects.spec(name).size_m[0]
        mid_z = 0.5 * objects.spec(name).size_m[2]
        # the dynamometer's plate: a 5 mm plate on a slide along x, touching the moving half
        plate = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=[0.0025, 0.03, 0.03], physicsClientId=c)
        rig = slide_body(world, plate, [half_x + 0.0025, 0.0, mid_z], [1.0, 0.0, 0.0], 0.05)
        pb.changeDynamics(rig, 0, lateralFriction=0.0, physicsClientId=c)
        deflections = []
        for f in CALIBRATION_FORCES_N:
            for _ in range(round(_SETTLE_S / world.settings.timestep_s)):
                obj.before_step()
                # the plate pushes with f along -x; a little damping settles it
                v = pb.getJointState(rig, 0, physicsClientId=c)[1]
                pb.setJointMotorControl2(rig, 0, pb.TORQUE_CONTROL, force=-f - 2.0 * v, physicsClientId=c)
                world.step()
            deflections.append(obj.deflection_m())
        forces = np.asarray(CALIBRATION_FORCES_N)
        design = np.stack([forces, forces**2, forces**3], axis=1)
        coef = np.linalg.lstsq(design, np.asarray(deflections), rcond=None)[0]
        return CALIBRATION_FORCES_N, tuple(deflections), tuple(float(x) for x in coef)
    finally:
        world.close()


def _law_text(law: CompliantSpec) -> str:
    return f"F = {law.k1_n_per_m:g}*d + {law.k3_n_per_m3:g}*d^3 [N, d in m]"


def render_calibrations(objects: ObjectSet) -> dict[str, bytes]:
    """The calibration file of every compliant object (path → content): the measured
    points and the fitted curve — the paper's Table VIII for glbench's ring.
    """
    out = {}
    for name in objects.names("compliant"):
        spec = objects.spec(name)
        assert spec.compliant is not None
        forces, defl, coef = calibrate_compliant(objects, name)
        data = {
            "schema": "glbench.calibration/1",
            "object": name,
            "procedure": "simulated dynamometer plate pressing the moving half, 0-100 N in 5 N steps, settled 0.6 s "
            "per step, no gravity, fixed half held (glbench.sim.objects.calibrate_compliant)",
            "law": _law_text(spec.compliant),
            "points": [
                {
                    "force_n": f,
                    "deflection_m": round(d, 9),
                    "law_deflection_m": round(spec.compliant.deflection_m(f), 9),
                }
                for f, d in zip(forces, defl, strict=True)
            ],
            "fit": {
                "form": "deflection_m = c1*F + c2*F^2 + c3*F^3",
                "c1_m_per_n": float(f"{coef[0]:.6e}"),
                "c2_m_per_n2": float(f"{coef[1]:.6e}"),
                "c3_m_per_n3": float(f"{coef[2]:.6e}"),
            },
        }
        out[str(objects.objects_dir / name / CALIBRATION_NAME)] = dumps_json(data).encode()
    return out
