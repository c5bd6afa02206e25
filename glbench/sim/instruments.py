"""Simulated instruments of the paper's test bench (Fig. 10): ground truth only, each
with a stated resolution.

* :class:`ForceSensor` — a load cell: the normal force on its sensing body, from the
  contact points (Fig. 10-A: its centre touches the distal midpoint, k3 = L3/2;
  :func:`force_sensor_rig` mounts it so that θ1 is 40°, 50° or 60°).
* :class:`Dynamometer` — a spring scale on a screw slide that pulls a grasped object
  at a slow constant rate along a direction (radial y or axial z, Fig. 10-B, C) and
  records the force at which the object slips relative to the gripper.
* :class:`CylinderDynamometer` — the multi-point set-up (Fig. 10-D): a cylinder on its
  mount that reads the normal force each phalanx of each finger puts on it, and
  reports a finger's phalanges summed.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import pybullet as pb

from glbench.description.gl_robot import FINGERS
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.mechanism.params import PHALANX_NAMES
from glbench.sim.rig import GripperRig
from glbench.sim.world import World

__all__ = [
    "CylinderDynamometer",
    "Dynamometer",
    "ForceSensor",
    "contact_normal_sum_n",
    "force_sensor_rig",
    "quantise",
]


def quantise(value: float, resolution: float) -> float:
    """``value`` rounded to the instrument's resolution."""
    return round(value / resolution) * resolution


class ForceSensor:
    """A load cell: the total normal force [N] that other bodies put on ``body``.

    Args:
        world: the world.
        body: the sensing body.
        link: its sensing link (-1: the base).
        resolution_n: the reading's resolution.
    """

    RESOLUTION_N = 0.1
    """A 500 N load cell read by a 12-bit converter: 500 / 4096 = 0.12 N, quoted as 0.1 N."""

    def __init__(self, world: World, body: int, link: int = -1, resolution_n: float = RESOLUTION_N) -> None:
        self.world = world
        self.body = body
        self.link = link
        self.resolution_n = resolution_n

    def true_force_n(self) -> float:
        """The unquantised normal force [N]."""
        total = 0.0
        for cp in pb.getContactPoints(bodyA=self.body, linkIndexA=self.link, physicsClientId=self.world.client):
            if cp[2] != self.body:
                total += float(cp[9])
        return total

    def reading_n(self) -> float:
        """What the sensor displays [N]."""
        return quantise(self.true_force_n(), self.resolution_n)


class CylinderDynamometer:
    """The cylinder of the multi-point enveloping set-up (Fig. 10-D): load cells under
    its surface read the normal force [N] each phalanx of GL-Robot puts on it; the
    reading is a finger's phalanges summed, the mean of the two fingers (what the
    estimators estimate: one finger's grip), at the stated resolution.

    Args:
        world: the world.
        body: the cylinder.
        robot_body: GL-Robot's body.
        phalanx_links: ``"<finger>_<phalanx>"`` → link index of GL-Robot's phalanges.
        resolution_n: the reading's resolution.
    """

    RESOLUTION_N = 0.1
    """The force sensor's converter (500 N over 12 bits: 0.12 N, quoted as 0.1 N)."""

    def __init__(
        self,
        world: World,
        body: int,
        robot_body: int,
        phalanx_links: dict[str, int],
        resolution_n: float = RESOLUTION_N,
    ) -> None:
        self.world = world
        self.body = body
        self.robot_body = robot_body
        self.links = {f: tuple(phalanx_links[f"{f}_{p}"] for p in PHALANX_NAMES) for f in FINGERS}
        self.resolution_n = resolution_n

    def phalanx_normal_n(self, finger: str) -> tuple[float, ...]:
        """The unquantised normal force [N] of each phalanx of ``finger`` on the
        cylinder, in :data:`~glbench.mechanism.params.PHALANX_NAMES` order.
        """
        return tuple(contact_normal_sum_n(self.world, self.robot_body, self.body, link) for link in self.links[finger])

    def true_force_n(self) -> float:
        """A finger's phalanges summed, the mean of the two fingers [N] (unquantised)."""
        return sum(sum(self.phalanx_normal_n(f)) for f in FINGERS) / len(FINGERS)

    def reading_n(self) -> float:
        """What the dynamometer displays [N]."""
        return quantise(self.true_force_n(), self.resolution_n)


def force_sensor_rig(
    theta1_deg: float, *, fidelity: str = "linkage", seed: int = 1, params: GLRobotParams = DEFAULT_PARAMS
) -> tuple[GripperRig, ForceSensor]:
    """GL-Robot with the force sensor mounted for θ1 = ``theta1_deg`` (Fig. 10-A): a
    sliding fixture whose posts touch the distal midpoints; the sensor is the fixture.
    """
    from glbench.sim.agreement import pinch_rig

    rig = pinch_rig(theta1_deg, fidelity=fidelity, seed=seed, params=params)
    assert rig.obj is not None
    return rig, ForceSensor(rig.world, rig.obj, 0)


class Dynamometer:
    """A spring scale pulled by a screw slide at ``rate_m_s`` along ``direction``.

    The scale's hook holds ``body`` at ``point_local_m`` (in the body's COM frame). Each
    step the carriage advances; the scale's spring (``stiffness_n_per_m``) pulls on the
    hook with k·extension; the reading is that force at the stated resolution. The
    object slips when its speed along the pull relative to ``reference`` (a callable
    giving the gripper's position [m], world frame), averaged over
    :data:`SLIP_WINDOW_S`, reaches :data:`SLIP_SPEED_FRACTION` of the carriage's: it
    then follows the carriage and the reading stops growing; :attr:`slip_force_n` is
    the largest reading up to then — the paper's payload.

    Args:
        world: the world.
        body: the pulled body.
        direction: pull direction, world frame (normalised here).
        reference: the gripper's position (world) against which slip is measured.
        point_local_m: the hook's point on the body (COM frame).
        rate_m_s: carriage speed.
        stiffness_n_per_m: the scale's spring.
        resolution_n: the reading's resolution.
    """

    RESOLUTION_N = 0.1
    """A digital push–pull gauge of 500 N range reads to 0.1 N."""
    RATE_M_S = 0.002
    """The slide's rate: 2 mm/s ("slowly moved", section IV-A-1-b)."""
    STIFFNESS_N_PER_M = 2.0e4
    """The gauge's spring and hook: 20 N/mm, so 100 N is 5 mm of stretch."""
    SLIP_WINDOW_S = 0.05
    """Averaging window of the slip speed: 100 steps at 0.5 ms."""
    SLIP_SPEED_FRACTION = 0.9
    """The object slides when it moves at 90 % of the carriage's speed (static friction
    in the solver lets a held object creep slowly before that)."""

    def __init__(
        self,
        world: World,
        body: int,
        direction: Sequence[float],
        reference: Callable[[], Sequence[float]],
        *,
        point_local_m: Sequence[float] = (0.0, 0.0, 0.0),
        rate_m_s: float = RATE_M_S,
        stiffness_n_per_m: float = STIFFNESS_N_PER_M,
        resolution_n: float = RESOLUTION_N,
    ) -> None:
        self.world = world
        self.body = body
        d = np.asarray(direction, dtype=float)
        self.direction = d / np.linalg.norm(d)
        self.reference = reference
        self.point_local = np.asarray(point_local_m, dtype=float)
        self.rate_m_s = rate_m_s
        self.k = stiffness_n_per_m
        self.resolution_n = resolution_n
        self._start = self._offset()
        self._carriage = 0.0
        self.force_n = 0.0
        self.slip_force_n: float | None = None
        self.max_reading_n = 0.0
        self._history: list[float] = []

    def _hook(self) -> np.ndarray:
        pos, orn = pb.getBasePositionAndOrientation(self.body, physicsClientId=self.world.client)
        rot = np.array(pb.getMatrixFromQuaternion(orn)).reshape(3, 3)
        return np.asarray(pos) + rot @ self.point_local

    def _offset(self) -> float:
        """The hook's position along the pull relative to the gripper [m]."""
        return float(np.dot(self._hook() - np.asarray(self.reference(), dtype=float), self.direction))

    def displacement_m(self) -> float:
        """How far the object has moved along the pull relative to the gripper [m]."""
        return self._offset() - self._start

    def before_step(self) -> None:
        """Advance the carriage and pull with the spring's force."""
        self._carriage += self.rate_m_s * self.world.settings.timestep_s
        extension = self._carriage - self.displacement_m()
        self.force_n = max(0.0, self.k * extension)
        pb.applyExternalForce(
            self.body,
            -1,
            list(self.force_n * self.direction),
            list(self._hook()),
            pb.WORLD_FRAME,
            physicsClientId=self.world.client,
        )
        if self.slip_force_n is None:
            self.max_reading_n = max(self.max_reading_n, self.reading_n())
            dt = self.world.settings.timestep_s
            n = max(2, round(self.SLIP_WINDOW_S / dt))
            self._history.append(self.displacement_m())
            if len(self._history) > n:
                self._history.pop(0)
                speed = (self._history[-1] - self._history[0]) / ((n - 1) * dt)
                if speed >= self.SLIP_SPEED_FRACTION * self.rate_m_s:
                    self.slip_force_n = self.max_reading_n

    def reading_n(self) -> float:
        """What the gauge displays [N]."""
        return quantise(self.force_n, self.resolution_n)

    @property
    def slipped(self) -> bool:
        """Whether the object has slipped."""
        return self.slip_force_n is not None


def contact_normal_sum_n(world: World, body_a: int, body_b: int, link_a: int | None = None) -> float:
    """Total normal force [N] between two bodies, or between link ``link_a`` of
    ``body_a`` and ``body_b`` (ground truth).
    """
    link = {} if link_a is None else {"linkIndexA": link_a}
    points = pb.getContactPoints(bodyA=body_a, bodyB=body_b, physicsClientId=world.client, **link)
    return float(sum(cp[9] for cp in points))
