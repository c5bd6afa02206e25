"""From an object spec to the files in its folder: a watertight visual mesh (the
union of its pieces), a collision mesh (the convex pieces, one ``o`` group each, which
PyBullet loads as a compound of convex hulls, each shrunk by the margin Bullet sweeps it
with, the object's ``collision_margin_m``, so that it collides at the spec's faces), and
a URDF with the mass, the centre of mass and the inertia tensor computed from the mesh at
the density that gives the spec's mass. Compliant objects get two links (the halves on
either side of x = 0) on a prismatic joint along x.

The files are written by :func:`generate_objects` and checked by :func:`stale_objects`
(a test fails if the committed copy differs from a fresh generation).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh
from numpy.typing import NDArray
from scipy.spatial import HalfspaceIntersection

from glbench.description.meshes import MassProperties, mass_properties
from glbench.io import write_atomic
from glbench.objects.spec import URDF_COLLISION_MARGIN_M, ObjectSpec, ObjectSpecError
from glbench.objects.shapes import pieces

__all__ = [
    "COLLISION_NAME",
    "HULL_MARGIN_M",
    "MIN_CORE_M",
    "VISUAL_NAME",
    "BuiltObject",
    "build",
    "render_object",
    "urdf_name",
]

Array = NDArray[np.float64]

VISUAL_NAME = "visual.obj"
COLLISION_NAME = "collision.obj"
SIZE_TOLERANCE = 0.01
"""The built bounding box must match the spec's ``size_m`` to 1 % (the issue's bound)."""
HULL_MARGIN_M = URDF_COLLISION_MARGIN_M
"""The margin a hull is shrunk by unless its object sets another
(:data:`glbench.objects.spec.URDF_COLLISION_MARGIN_M`: PyBullet's URDF importer sweeps
every hull by it, and ``changeDynamics``'s ``collisionMargin`` sets another on the loaded
object's hulls). Every face plane moved in by the margin, the swept surface is the spec's
on every face, its edges rounded with the margin's radius."""
MIN_CORE_M = 2.0e-5
"""A hull shrunk by its object's margin keeps at least this much across every face: a
piece thinner than 2 × the margin plus this (the 1.85 mm coin, the 0.1 mm paper sheet, the
crisp's and the thin glass's 1.2 mm walls at PyBullet's 1 mm) is refused until its spec
sets a smaller ``collision_margin_m``; written unshrunk it would collide a margin too large
on every side (the coin 3.85 mm thick)."""


def urdf_name(spec: ObjectSpec) -> str:
    """The URDF's file name in the object's folder."""
    return f"{spec.name}.urdf"


@dataclass(frozen=True)
class Half:
    """One rigid body of an object: its convex pieces, their union and mass properties."""

    suffix: str
    pieces: tuple[trimesh.Trimesh, ...]
    visual: trimesh.Trimesh
    mass: MassProperties


@dataclass(frozen=True)
class BuiltObject:
    """An object's geometry and mass properties (one body, or two halves if compliant)."""

    spec: ObjectSpec
    bodies: tuple[Half, ...]
    density_kg_m3: float
    bounds_m: Array

    @property
    def volume_m3(self) -> float:
        """Volume of the union of the pieces [m³]."""
        return float(sum(b.visual.volume for b in self.bodies))


def _union(meshes: Sequence[trimesh.Trimesh]) -> trimesh.Trimesh:
    if len(meshes) == 1:
        return meshes[0].copy()
    out = trimesh.boolean.union(list(meshes), engine="manifold")
    assert isinstance(out, trimesh.Trimesh)
    return out


def build(spec: ObjectSpec, objects_dir: Path) -> BuiltObject:
    """Build ``spec``'s geometry and mass properties.

    Raises:
        ObjectSpecError: if a part is degenerate, the union is not watertight, or the
            bounding box differs from ``size_m`` by more than 1 %.
    """
    flat = [p for part in pieces(spec, objects_dir) for p in part]
    groups: list[tuple[str, list[trimesh.Trimesh]]]
    if spec.compliant is not None:
        neg = [p for p in flat if p.centroid[0] < 0.0]
        pos = [p for p in flat if p.centroid[0] >= 0.0]
        if not neg or not pos:
            raise ObjectSpecError(spec.name, "parts", "a compliant object needs pieces on both sides of x = 0")
        groups = [("neg", neg), ("pos", pos)]
    else:
        groups = [("", flat)]
    unions = [(s, g, _union(g)) for s, g in groups]
    for _, _, u in unions:
        if not u.is_watertight:
            raise ObjectSpecError(spec.name, "parts", "their union is not a watertight mesh")
    volume = sum(float(u.volume) for _, _, u in unions)
    density = spec.mass_kg / volume
    bodies = tuple(Half(s, tuple(g), u, mass_properties([u], density)) for s, g, u in unions)
    lo = np.min([u.bounds[0] for _, _, u in unions], axis=0)
    hi = np.max([u.bounds[1] for _, _, u in unions], axis=0)
    size = hi - lo
    want = np.asarray(spec.size_m)
    bad = np.abs(size - want) > SIZE_TOLERANCE * want
    if np.any(bad):
        raise ObjectSpecError(
            spec.name,
            "size_m",
            f"the parts span {np.round(size * 1e3, 2).tolist()} mm, not the stated {np.round(want * 1e3, 2).tolist()} mm"
            " (±1 %)",
        )
    centre = 0.5 * (lo + hi)
    if abs(lo[2]) > 1e-5 or np.any(np.abs(centre[:2]) > SIZE_TOLERANCE * want[:2]):
        raise ObjectSpecError(
            spec.name,
            "parts",
            "the object frame's origin must be at the centre of the bounding box's bottom face "
            f"(bottom at z = {lo[2] * 1e3:.2f} mm, centre at {np.round(centre[:2] * 1e3, 2).tolist()} mm)",
        )
    return BuiltObject(spec, bodies, float(density), np.stack([lo, hi]))


# --- files -----------------------------------------------------------------------


def _num(x: float) -> str:
    s = f"{x:.6f}"
    return "0.000000" if s == "-0.000000" else s


def _sci(x: float) -> str:
    s = f"{x:.6e}"
    return "0.000000e+00" if s.startswith("-0.000000") else s


def obj_text(groups: Sequence[trimesh.Trimesh], names: Sequence[str]) -> str:
    """Wavefront OBJ with one ``o`` group per mesh (deterministic text)."""
    lines = ["# generated by glbench from spec.toml; do not edit"]
    offset = 1
    for mesh, name in zip(groups, names, strict=True):
        lines.append(f"o {name}")
        lines.extend(f"v {_num(a)} {_num(b)} {_num(c)}" for a, b, c in np.asarray(mesh.vertices))
        lines.extend(f"f {a + offset} {b + offset} {c + offset}" for a, b, c in np.asarray(mesh.faces))
        offset += len(mesh.vertices)
    return "\n".join(lines) + "\n"


def _inertial(m: MassProperties) -> str:
    c = m.com_m
    i = m.inertia_kg_m2
    return (
        "    <inertial>\n"
        f'      <origin xyz="{_num(c[0])} {_num(c[1])} {_num(c[2])}" rpy="0 0 0"/>\n'
        f'      <mass value="{_sci(m.mass_kg)}"/>\n'
        f'      <inertia ixx="{_sci(i[0, 0])}" ixy="{_sci(i[0, 1])}" ixz="{_sci(i[0, 2])}" '
        f'iyy="{_sci(i[1, 1])}" iyz="{_sci(i[1, 2])}" izz="{_sci(i[2, 2])}"/>\n'
        "    </inertial>\n"
    )


def collision_origin_m(spec: ObjectSpec, body: Half) -> Array:
    """Where a body's collision mesh has its origin, in the link frame: the link's own
    origin, or its inertial frame's (the centre of mass, as the URDF writes it) for an
    object Bullet sweeps by another margin than PyBullet's. PyBullet nests a mesh's hulls
    one compound deeper when the collision frame is not the inertial frame, and
    ``changeDynamics``'s ``collisionMargin`` reaches one level only: the hulls kept the
    importer's 1 mm (measured: the coin collided 26 mm across with its hulls shrunk for
    0.5 mm)."""
    if spec.collision_margin_m == URDF_COLLISION_MARGIN_M:
        return np.zeros(3)
    return np.array([float(_num(x)) for x in body.mass.com_m])


def _link(spec: ObjectSpec, body: Half) -> str:
    suffix = f"_{body.suffix}" if body.suffix else ""
    o = collision_origin_m(spec, body)
    origin = f'      <origin xyz="{_num(o[0])} {_num(o[1])} {_num(o[2])}" rpy="0 0 0"/>\n' if o.any() else ""
    r, g, b, a = spec.color_rgba
    return (
        f'  <link name="{spec.name}{suffix}">\n'
        "    <contact>\n"
        f'      <lateral_friction value="{spec.friction:g}"/>\n'
        '      <rolling_friction value="0"/>\n'
        '      <spinning_friction value="0"/>\n'
        f'      <restitution value="{spec.restitution:g}"/>\n'
        "    </contact>\n"
        f"{_inertial(body.mass)}"
        "    <visual>\n"
        f'      <geometry><mesh filename="visual{suffix}.obj"/></geometry>\n'
        f'      <material name="{spec.name}{suffix}"><color rgba="{r:g} {g:g} {b:g} {a:g}"/></material>\n'
        "    </visual>\n"
        "    <collision>\n"
        f"{origin}"
        f'      <geometry><mesh filename="collision{suffix}.obj"/></geometry>\n'
        "    </collision>\n"
        "  </link>\n"
    )


# --- collision geometry ------------------------------------------------------------


def margin_room_m(piece: trimesh.Trimesh, planes: Array | None = None) -> float:
    """The largest margin the convex ``piece`` (its face ``planes``, if known) can be
    shrunk by and keep :data:`MIN_CORE_M` across every face (its centroid at least half
    that inside)."""
    planes = _face_planes(piece) if planes is None else planes
    widths = planes[:, 3] - (np.asarray(piece.vertices, dtype=float) @ planes[:, :3].T).min(axis=0)
    clearance = planes[:, 3] - planes[:, :3] @ np.asarray(piece.centroid, dtype=float)
    return float(min(0.5 * (widths.min() - MIN_CORE_M), clearance.min() - 0.5 * MIN_CORE_M))


def _face_planes(piece: trimesh.Trimesh) -> Array:
    """The piece's distinct face planes as rows [n, d] (n·x ≤ d inside)."""
    normals = np.asarray(piece.face_normals, dtype=float)
    offsets = np.einsum("ij,ij->i", normals, piece.triangles[:, 0, :])
    return np.unique(np.round(np.column_stack([normals, offsets]), 9), axis=0)


def shrunk_hull(piece: trimesh.Trimesh, margin_m: float = HULL_MARGIN_M) -> trimesh.Trimesh | None:
    """The convex ``piece`` with every face plane moved in by ``margin_m``, or ``None``
    where it is too thin for that margin (:func:`margin_room_m`)."""
    planes = _face_planes(piece)
    if margin_room_m(piece, planes) < margin_m:
        return None
    # n·x ≤ d − margin, as scipy's halfspaces [n, −(d − margin)] (A·x + b ≤ 0)
    halfspaces = np.column_stack([planes[:, :3], -(planes[:, 3] - margin_m)])
    corners = HalfspaceIntersection(halfspaces, np.asarray(piece.centroid, dtype=float)).intersections
    return trimesh.convex.convex_hull(np.round(corners, 9))


def render_urdf(built: BuiltObject) -> str:
    """The object's URDF (one link, or two on a prismatic joint if compliant)."""
    spec = built.spec
    head = (
        '<?xml version="1.0"?>\n'
        f"<!-- generated by glbench from objects/{spec.name}/spec.toml; do not edit.\n"
        f"     {spec.category}: {spec.source.strip()} -->\n"
        f'<robot name="{spec.name}">\n'
    )
    body = "".join(_link(spec, b) for b in built.bodies)
    if spec.compliant is not None:
        c = spec.compliant
        body += (
            f'  <joint name="{spec.name}_squeeze" type="prismatic">\n'
            f'    <parent link="{spec.name}_neg"/>\n'
            f'    <child link="{spec.name}_pos"/>\n'
            '    <origin xyz="0 0 0" rpy="0 0 0"/>\n'
            '    <axis xyz="1 0 0"/>\n'
            f'    <limit lower="{_num(-c.max_deflection_m)}" upper="0" effort="1000" velocity="1"/>\n'
            "  </joint>\n"
        )
    return head + body + "</robot>\n"


def render_object(built: BuiltObject) -> dict[str, bytes]:
    """Every generated file of one object (name in its folder → content)."""
    files: dict[str, bytes] = {urdf_name(built.spec): render_urdf(built).encode()}
    for b in built.bodies:
        suffix = f"_{b.suffix}" if b.suffix else ""
        files[f"visual{suffix}.obj"] = obj_text([b.visual], ["visual"]).encode()
        hulls = []
        for piece in b.pieces:
            hull = shrunk_hull(piece, built.spec.collision_margin_m)
            if hull is None:
                room = margin_room_m(piece)
                raise ObjectSpecError(
                    built.spec.name,
                    "collision_margin_m",
                    f"a piece is too thin to be shrunk by {built.spec.collision_margin_m:g} m "
                    + (f"(at most {room:.2g} m)" if room > 0 else "at any margin"),
                )
            hulls.append(hull.apply_translation(-collision_origin_m(built.spec, b)))
        files[f"collision{suffix}.obj"] = obj_text(hulls, [f"piece_{i:03d}" for i in range(len(hulls))]).encode()
    return files


def write_object(built_obj: BuiltObject, folder: Path) -> list[Path]:
    """Write one object's generated files into ``folder``."""
    out = []
    for name, data in render_object(built_obj).items():
        write_atomic(folder / name, data)
        out.append(folder / name)
    return out
