"""Where a canonical grasp closes: the extent of an object's material along the closing
line through the grasp centre, from its convex pieces (exact for convex pieces: each
line is clipped by every face plane of every piece).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import trimesh
from numpy.typing import NDArray

from glbench.objects.build import BuiltObject
from glbench.objects.spec import GraspSpec

__all__ = ["closing_interval", "resting_com_m"]

Array = NDArray[np.float64]

PAD_LINES_M = (-0.008, 0.0, 0.008)
"""Offsets across the 20 mm pad (along the joint axes) of the lines that are probed."""


def _resting(built: BuiltObject, rest_pose: str) -> tuple[Array, Array]:
    """The rotation and the shift that put the object frame in ``rest_pose`` at the world
    origin: the pose's roll-pitch-yaw, and its origin this high above the table."""
    rest = built.spec.rest_pose(rest_pose)
    rot = np.asarray(trimesh.transformations.euler_matrix(*rest.rpy_rad, axes="sxyz")[:3, :3])
    return rot, np.array([0.0, 0.0, rest.origin_height_m])


def _clip(
    piece: trimesh.Trimesh, origin: Array, direction: Array, rot: Array, shift: Array
) -> tuple[float, float] | None:
    normals = piece.face_normals @ rot.T
    points = piece.triangles[:, 0, :] @ rot.T + shift
    offsets = np.einsum("ij,ij->i", normals, points)
    lo, hi = -math.inf, math.inf
    a = normals @ direction
    b = offsets - normals @ origin
    for ai, bi in zip(a, b, strict=True):
        if abs(ai) < 1e-12:
            if bi < -1e-12:
                return None
            continue
        t = bi / ai
        if ai > 0:
            hi = min(hi, t)
        else:
            lo = max(lo, t)
    return (lo, hi) if lo < hi else None


def resting_com_m(built: BuiltObject, rest_pose: str) -> Array:
    """The object's centre of mass [m] resting in ``rest_pose`` at the world origin (the
    frame the grasp specs use)."""
    rot, shift = _resting(built, rest_pose)
    mass = sum(b.mass.mass_kg for b in built.bodies)
    com = sum(b.mass.mass_kg * np.asarray(b.mass.com_m, dtype=float) for b in built.bodies) / mass
    return np.asarray(rot @ com + shift)


def resting_top_m(built: BuiltObject, rest_pose: str) -> float:
    """The height [m] of the object's highest point resting in ``rest_pose`` on the table."""
    rot, shift = _resting(built, rest_pose)
    tops = [(np.asarray(piece.vertices) @ rot.T + shift)[:, 2].max() for body in built.bodies for piece in body.pieces]
    return float(max(tops))


def closing_interval(
    built: BuiltObject, grasp: GraspSpec, reach_m: float, heights_m: tuple[float, ...] = (0.0,)
) -> tuple[float, float]:
    """The material's extent [m] along the closing direction, relative to the grasp
    centre, within ``reach_m`` of it (e.g. half the hand's opening): the pads meet the
    object at its ends. Lines are probed across the pad (:data:`PAD_LINES_M`) and at
    each of ``heights_m`` (offsets from the centre against the approach, upwards
    without a tilt [m]: the pad's span, since a pad taller than the grasp height meets
    the widest section it covers).

    Raises:
        ValueError: if no material lies on the closing line within reach.
    """
    rot, shift = _resting(built, grasp.rest_pose)
    direction = np.array(grasp.closing_direction)
    up = -np.array(grasp.approach_direction)
    across = np.cross(up, direction)
    centre = np.asarray(grasp.center_m, dtype=float)
    lo, hi = math.inf, -math.inf
    for body in built.bodies:
        for piece in body.pieces:
            for off, dz in itertools.product(PAD_LINES_M, heights_m):
                span = _clip(piece, centre + off * across + dz * up, direction, rot, shift)
                if span is None:
                    continue
                a, b = max(span[0], -reach_m), min(span[1], reach_m)
                if a < b:
                    lo, hi = min(lo, a), max(hi, b)
    if not lo < hi:
        raise ValueError(f"{built.spec.name}: no material on the closing line of grasp {grasp.name!r}")
    return lo, hi
