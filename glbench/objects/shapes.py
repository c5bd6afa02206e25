"""Object parts as convex pieces (trimesh), in the object frame.

Every part kind of :data:`glbench.objects.spec.PART_KINDS` becomes one or more convex
pieces: a box, a cylinder, a sphere and a capsule are one each; a shell of revolution
is cut into sectors × profile segments, a swept arc into its segments, a saddle into
sectors × rings of its elliptic plan, so that concave objects (a mug, a bowl, a ring, a
crisp) get a convex decomposition by construction. The pieces
are the collision shapes; their union is the visual mesh and carries the mass
properties.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import trimesh
from numpy.typing import NDArray
from scipy.spatial import ConvexHull

from glbench.objects.spec import ObjectSpec, ObjectSpecError, PartSpec

__all__ = ["part_pieces", "pieces"]

Array = NDArray[np.float64]

SEGMENTS = 32
"""Facets around a round part unless the part says ``segments``: the chord sags
r·(1 − cos(π/32)) = 0.5 % of the radius."""


def _transform(part: PartSpec) -> Array:
    m = trimesh.transformations.euler_matrix(*part.rpy_rad, axes="sxyz")
    m[:3, 3] = part.center_m
    return np.asarray(m)


def _hull(points: Array) -> trimesh.Trimesh:
    """The convex hull of ``points``, outward-facing triangles (Qhull without joggle, so
    the same points always give the same mesh)."""
    pts = np.asarray(points, dtype=float)
    hull = ConvexHull(pts)
    used = np.unique(hull.simplices)
    index = {int(v): i for i, v in enumerate(used)}
    vertices = pts[used]
    faces = np.array([[index[int(v)] for v in tri] for tri in hull.simplices])
    centre = vertices.mean(axis=0)
    for k, (a, b, c) in enumerate(faces):
        n = np.cross(vertices[b] - vertices[a], vertices[c] - vertices[a])
        if np.dot(n, vertices[a] - centre) < 0.0:
            faces[k] = (a, c, b)
    return trimesh.Trimesh(vertices, faces, process=True)


def _ring(radius: float, z: float, angles: Array) -> Array:
    return np.stack([radius * np.cos(angles), radius * np.sin(angles), np.full_like(angles, z)], axis=-1)


def _shell_pieces(part: PartSpec, name: str, index: int) -> list[trimesh.Trimesh]:
    """Sectors × profile segments of a wall of revolution about z."""
    v = part.values
    profile = np.asarray(v["profile_m"], dtype=float)
    t = float(v["thickness_m"])
    sweep = math.radians(float(v.get("sweep_deg", 360.0)))
    n = int(v.get("segments", SEGMENTS))
    sectors = max(3, round(n * sweep / (2 * math.pi)))
    # the inner profile: each outer point moved a wall thickness along the inward normal
    # of the profile polyline (in the r–z plane)
    d = np.gradient(profile, axis=0)
    normal = np.stack([d[:, 1], -d[:, 0]], axis=-1)
    normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
    inner = profile - t * normal
    inner[:, 0] = np.maximum(inner[:, 0], 0.0)  # a profile closing on the axis (a cap's apex)
    out = []
    for k in range(sectors):
        a = np.array([k, k + 1], dtype=float) * sweep / sectors
        for j in range(len(profile) - 1):
            corners = [_ring(float(p[0]), float(p[1]), a) for p in (profile[j], profile[j + 1], inner[j], inner[j + 1])]
            out.append(_hull(np.concatenate(corners)))
    return out


SADDLE_RINGS = 4
"""Rings of a saddle's plan (its sectors follow ``segments``): a 62 mm saddle rising 8 mm
is cut into pieces whose chords sag under 0.1 mm."""


def _saddle_pieces(part: PartSpec) -> list[trimesh.Trimesh]:
    """A plate ``thickness_m`` thick (vertically) over the saddle
    z = rise/2 · ((2x/L)² − (2y/W)²) on the ellipse of length L (x) and width W (y):
    its ends on x rise ``rise_m`` above its ends on y."""
    v = part.values
    half_l, half_w = 0.5 * float(v["length_m"]), 0.5 * float(v["width_m"])
    rise, t = float(v["rise_m"]), float(v["thickness_m"])
    n = int(v.get("segments", SEGMENTS))

    def corners(rho: float, phi: Array) -> Array:
        x, y = half_l * rho * np.cos(phi), half_w * rho * np.sin(phi)
        z = 0.5 * rise * ((x / half_l) ** 2 - (y / half_w) ** 2)
        return np.concatenate([np.stack([x, y, z], axis=-1), np.stack([x, y, z + t], axis=-1)])

    out = []
    rings = np.linspace(0.0, 1.0, SADDLE_RINGS + 1)
    for k in range(n):
        phi = np.array([k, k + 1], dtype=float) * 2.0 * math.pi / n
        for r0, r1 in zip(rings[:-1], rings[1:], strict=True):
            points = np.concatenate([corners(float(r0), phi[:1] if r0 == 0.0 else phi), corners(float(r1), phi)])
            out.append(_hull(points))
    return out


def _arc_pieces(part: PartSpec) -> list[trimesh.Trimesh]:
    """A tube of radius r swept along an arc of radius R in the x–y plane."""
    v = part.values
    r, big_r = float(v["radius_m"]), float(v["bend_radius_m"])
    angle = math.radians(float(v["angle_deg"]))
    n = int(v.get("segments", SEGMENTS))
    steps = max(2, round(n * angle / (2 * math.pi)) + 1)
    circle = np.linspace(0.0, 2 * math.pi, 16, endpoint=False)
    out = []
    for k in range(steps):
        rings = []
        for phi in (k * angle / steps, (k + 1) * angle / steps):
            centre = np.array([big_r * math.cos(phi), big_r * math.sin(phi), 0.0])
            radial = np.array([math.cos(phi), math.sin(phi), 0.0])
            rings.append(centre + r * (np.outer(np.cos(circle), radial) + np.outer(np.sin(circle), [0.0, 0.0, 1.0])))
        out.append(_hull(np.concatenate(rings)))
    return out


def _mesh_pieces(part: PartSpec, spec: ObjectSpec, index: int, objects_dir: Path) -> list[trimesh.Trimesh]:
    field = f"parts[{index}].file"
    if spec.folder is None:
        raise ObjectSpecError(spec.name, field, "a mesh part needs the spec's folder")
    path = (spec.folder / str(part.values["file"])).resolve()
    if not path.is_relative_to(objects_dir.resolve()):
        raise ObjectSpecError(spec.name, field, f"must lie inside {objects_dir}, got {path}")
    if not path.is_file():
        raise ObjectSpecError(spec.name, field, f"no such file: {path}")
    try:
        mesh = trimesh.load_mesh(path, process=True)
    except Exception as e:
        raise ObjectSpecError(spec.name, field, f"cannot be read as a mesh: {e}") from None
    if not isinstance(mesh, trimesh.Trimesh) or not mesh.is_watertight:
        raise ObjectSpecError(spec.name, field, "is not a watertight mesh (it must enclose a volume)")
    # one convex hull: a mesh part must be convex or be split into convex files by its author
    return [mesh.convex_hull]


def part_pieces(spec: ObjectSpec, index: int, objects_dir: Path) -> list[trimesh.Trimesh]:
    """The convex pieces of part ``index`` of ``spec``, in the object frame."""
    part = spec.parts[index]
    v = part.values
    n = int(v.get("segments", SEGMENTS))
    if part.kind == "box":
        out = [trimesh.creation.box(extents=v["size_m"])]
    elif part.kind == "cylinder":
        out = [trimesh.creation.cylinder(radius=v["radius_m"], height=v["length_m"], sections=n)]
    elif part.kind == "sphere":
        out = [trimesh.creation.icosphere(subdivisions=3, radius=v["radius_m"])]
    elif part.kind == "capsule":
        # length_m is end to end; trimesh's height is between the hemispheres' centres
        between = float(v["length_m"]) - 2.0 * float(v["radius_m"])
        if between <= 0.0:
            raise ObjectSpecError(spec.name, f"parts[{index}].length_m", "must exceed the capsule's diameter")
        out = [trimesh.creation.capsule(height=between, radius=v["radius_m"], count=[n, n])]
    elif part.kind == "shell":
        out = _shell_pieces(part, spec.name, index)
    elif part.kind == "arc":
        out = _arc_pieces(part)
    elif part.kind == "saddle":
        out = _saddle_pieces(part)
    elif part.kind == "hull":
        out = [_hull(np.asarray(v["points_m"]))]
    elif part.kind == "mesh":
        out = _mesh_pieces(part, spec, index, objects_dir)
    else:  # parse_spec admits only the kinds above
        raise ObjectSpecError(spec.name, f"parts[{index}].kind", f"unknown kind {part.kind!r}")
    m = _transform(part)
    for piece in out:
        piece.apply_transform(m)
        if not (piece.is_watertight and piece.volume > 0.0):
            raise ObjectSpecError(spec.name, f"parts[{index}]", "gives a degenerate piece (zero volume)")
    return out


def pieces(spec: ObjectSpec, objects_dir: Path) -> list[list[trimesh.Trimesh]]:
    """The convex pieces of every part of ``spec``."""
    return [part_pieces(spec, i, objects_dir) for i in range(len(spec.parts))]
