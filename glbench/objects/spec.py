"""Object specs: what ``objects/<name>/spec.toml`` says, read and checked.

A spec is data: the object's shape as a list of parts (boxes, cylinders, spheres,
capsules, shells of revolution, swept arcs, convex hulls, or a mesh file inside
``objects/``), its nominal mass and bounding box, its surface (friction against
GL-Robot's rubber pads, restitution), where its numbers come from, its category, its
resting poses and canonical grasps, and — for fragile and compliant objects — the break
criterion and the force–deflection law.

Frames. The object frame has z up in the first resting pose, its origin at the centre of
the bounding box's bottom face: an object placed at (x, y, 0) in that pose sits on the
table. Angles in spec files are in degrees (an I/O edge); in code they are radians.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from glbench.errors import GLBenchError

__all__ = [
    "CATEGORIES",
    "MIN_COLLISION_MARGIN_M",
    "PART_KINDS",
    "TAGS",
    "SPEC_NAME",
    "URDF_COLLISION_MARGIN_M",
    "CompliantSpec",
    "CompressionSpec",
    "FragileSpec",
    "GraspSpec",
    "ModeSwitchSpec",
    "ObjectSpec",
    "ObjectSpecError",
    "PartSpec",
    "RestPose",
    "load_spec",
    "parse_spec",
]

SPEC_NAME = "spec.toml"
"""The spec's file name inside each object's folder."""

TAGS = ("tool",)
"""What an object's ``tags`` may say: ``tool`` — a hand tool (the pick-and-lift's tools
group)."""
CATEGORIES = ("ycb", "paper", "fragile", "family", "held_out", "compliant")
"""ycb: YCB-style daily objects and tools; paper: the paper's test objects; fragile:
items with a break criterion; family / held_out: the graded cylinders of the mode-switch
study and their held-out set; compliant: the elastic ring."""

PART_KINDS: dict[str, tuple[str, ...]] = {
    # kind → the fields it needs (besides the optional center_m and rpy_deg)
    "box": ("size_m",),
    "cylinder": ("radius_m", "length_m"),
    "sphere": ("radius_m",),
    "capsule": ("radius_m", "length_m"),
    "shell": ("profile_m", "thickness_m"),
    "arc": ("radius_m", "bend_radius_m", "angle_deg"),
    "saddle": ("length_m", "width_m", "rise_m", "thickness_m"),
    "hull": ("points_m",),
    "mesh": ("file",),
}
"""Part kinds and their required fields. cylinder and capsule lie along the part's z;
shell: a surface of revolution about z through the outer profile [[r, z], ...] with a
wall ``thickness_m`` inside it, optionally cut to ``sweep_deg`` (default 360°); arc: a
tube of ``radius_m`` bent at ``bend_radius_m`` through ``angle_deg`` in the part's x–y
plane, starting on +x; saddle: a plate ``thickness_m`` thick over an elliptic plan
``length_m`` (x) by ``width_m`` (y), its x ends ``rise_m`` above its y ends (a crisp);
hull: the convex hull of ``points_m``; mesh: a watertight mesh file inside
``objects/``."""

GRASP_MODES = ("parallel", "enveloping")
MAX_TILT_DEG = 45.0
"""A grasp's tilt from the vertical approach is at most this [deg]: the approach stays
from above, the palm clear of the table."""


URDF_COLLISION_MARGIN_M = 0.001
"""The collision margin PyBullet's URDF importer gives every convex hull of a mesh
collision (``gUrdfDefaultCollisionMargin``). Bullet's contact surface of a hull is the hull
swept by its margin, so a hull written at the spec's faces collides a margin too large on
every side (a 125 mm cube as 127 mm); the object build writes each hull shrunk by its
object's margin (:attr:`ObjectSpec.collision_margin_m`, this by default)."""
MIN_COLLISION_MARGIN_M = 1.0e-5
"""The smallest margin a spec may set. Bullet resolves a contact deeper than the margin
by its penetration solver (EPA), whose normals are noisier than the margin's: a pad
contact sinks 0.05 mm at 200 N (two points of 2e6 N/m), five times 10 µm."""


class ObjectSpecError(GLBenchError, ValueError):
    """An object spec is malformed.

    Args:
        name: the object (its folder name).
        field: the offending field, dotted (``parts[2].radius_m``).
        reason: what is wrong, with the allowed range.
    """

    def __init__(self, name: str, field: str, reason: str) -> None:
        self.name = name
        self.field = field
        self.reason = reason
        super().__init__(f"object {name!r}: {field}: {reason}")


@dataclass(frozen=True)
class PartSpec:
    """One part of an object's shape (see :data:`PART_KINDS`).

    Attributes:
        kind: the part kind.
        values: its fields, lengths in m and angles in deg as in the spec.
        center_m: position of the part's frame in the object frame [m].
        rpy_rad: roll, pitch, yaw of the part's frame (fixed axes x, y, z) [rad].
    """

    kind: str
    values: Mapping[str, Any]
    center_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy_rad: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class RestPose:
    """A stable pose on the table: the object frame's rotation (roll, pitch, yaw [rad])
    relative to the first resting pose, and the height of the object-frame origin above
    the table in it [m].
    """

    name: str
    rpy_rad: tuple[float, float, float]
    origin_height_m: float


@dataclass(frozen=True)
class GraspSpec:
    """A canonical grasp from above, given in the table frame of the object resting in
    ``rest_pose`` at the origin (z up from the table top; for a pose other than the
    first, the object frame turned by the pose and raised by its origin height), and
    independent of the gripper: a planner turns it into a hand pose.

    Attributes:
        name: the grasp's name.
        rest_pose: which resting pose it applies to.
        center_m: the grasp centre [m]: for a parallel grasp the point between the
            fingertip pads; for an enveloping grasp the centre of the enveloped section.
        yaw_rad: direction of closing about the vertical: 0 closes the fingers along the
            object's x axis [rad].
        mode: the grasp mode it should end in (parallel or enveloping).
        standoff_m: for an enveloping grasp, how far beyond the proximal joints (along
            the approach) the centre sits [m].
        expect_lift: False for the honest failure cases (a sheet on the table).
        tilt_rad: the hand turned this far about its axis across the closing direction
            [rad]: the closing direction dips this far below the horizontal (outwards
            along the yaw's direction) and the approach leans as far from the vertical:
            pads flush with a sloping wall.
        tilt_free_rad: how far the grasp may be tilted beyond ``tilt_rad`` either way and
            still hold the same section (a round bar's grasp turned about the bar) [rad]:
            a planner may use the freedom, e.g. so that the arm carries the load.
    """

    name: str
    rest_pose: str
    center_m: tuple[float, float, float]
    yaw_rad: float
    mode: str
    standoff_m: float | None = None
    expect_lift: bool = True
    tilt_rad: float = 0.0
    tilt_free_rad: float = 0.0

    @property
    def closing_direction(self) -> tuple[float, float, float]:
        """The unit vector the fingers close along (table frame)."""
        c, s = math.cos(self.tilt_rad), math.sin(self.tilt_rad)
        return (c * math.cos(self.yaw_rad), c * math.sin(self.yaw_rad), -s)

    @property
    def approach_direction(self) -> tuple[float, float, float]:
        """The unit vector the hand approaches along, from the palm towards the fingertips
        (straight down without a tilt; table frame)."""
        c, s = math.cos(self.tilt_rad), math.sin(self.tilt_rad)
        return (-s * math.cos(self.yaw_rad), -s * math.sin(self.yaw_rad), -c)


@dataclass(frozen=True)
class FragileSpec:
    """The break criterion: the object is crushed when the gripper's squeeze force —
    the larger of the two fingers' total normal forces on it, the load between a
    compression tester's plates — exceeds ``crush_force_n`` [N]; ``source`` says where
    the figure comes from. A shell's stiffness is its :class:`CompressionSpec`: without
    one it is as rigid as the solver makes it, and an impact at closing speed loads it
    far beyond what its shell would.
    """

    crush_force_n: float
    source: str


@dataclass(frozen=True)
class CompressionSpec:
    """An object that gives under a squeeze (a shell, a foam): its stiffness between two
    flat plates, the slope of a compression test's force–deflection curve [N/m], and
    where the figure comes from. The simulation gives each of its contacts twice that
    stiffness, so that the two pads' contacts in series squeeze it as the plates do
    (:func:`glbench.sim.objects.load_object`). Without it an object is as rigid as the
    solver makes it: a rigid block that turns between locked fingers wedges them apart
    with whatever force the solver finds.
    """

    stiffness_n_per_m: float
    source: str


@dataclass(frozen=True)
class CompliantSpec:
    """A compliant object made of two rigid halves on a prismatic joint along the
    object's x axis, with a nonlinear spring F(δ) = k1·δ + k3·δ³ between them (δ the
    closing of the gap, the width's deflection Δd) and a viscous damper.
    """

    k1_n_per_m: float
    k3_n_per_m3: float
    damping_n_s_per_m: float
    max_deflection_m: float
    source: str

    def force_n(self, deflection_m: float) -> float:
        """The spring force [N] at a deflection δ [m] (δ ≥ 0 squeezes)."""
        d = max(0.0, deflection_m)
        return self.k1_n_per_m * d + self.k3_n_per_m3 * d**3

    def deflection_m(self, force_n: float) -> float:
        """The deflection [m] of the law at a squeezing force [N] (Newton on the cubic)."""
        if force_n <= 0.0:
            return 0.0
        d = force_n / self.k1_n_per_m
        for _ in range(60):
            g = self.k1_n_per_m * d + self.k3_n_per_m3 * d**3 - force_n
            d -= g / (self.k1_n_per_m + 3.0 * self.k3_n_per_m3 * d**2)
        return d


@dataclass(frozen=True)
class ModeSwitchSpec:
    """For the graded cylinders: the critical θ1 [rad] the model gives and where the
    fixture holds the cylinder (its axis beyond the proximal joints [m])."""

    theta1_rad: float
    center_height_m: float


@dataclass(frozen=True)
class ObjectSpec:
    """One object of the set, as its spec file states it.

    Attributes:
        name: the object's name (its folder's name).
        category: one of :data:`CATEGORIES`.
        source: where the dimensions and mass come from.
        mass_kg: nominal mass [kg].
        size_m: nominal bounding box (x, y, z) in the first resting pose [m].
        friction: Coulomb friction against GL-Robot's rubber pads.
        restitution: coefficient of restitution.
        rolling_friction: PyBullet's rolling-friction coefficient (resisting torque per
            newton of normal force [m]): the rocking loss of a shell on a table.
        parts: the shape.
        rest_poses: stable poses on the table (the first is the object frame's own).
        grasps: canonical grasps.
        color_rgba: display colour.
        fragile: the break criterion, if fragile.
        compression: the stiffness between two plates, if it gives under a squeeze.
        compliant: the force–deflection law, if compliant.
        folder: the folder the spec was read from.
        notes: free text (what the shape simplifies).
        tags: what it is beyond its category (:data:`TAGS`).
        collision_margin_m: the margin Bullet sweeps its collision hulls by [m]
            (:data:`URDF_COLLISION_MARGIN_M` unless a piece is too thin to be shrunk by
            it; the object is loaded with it and its hulls are written shrunk by it).
    """

    name: str
    category: str
    source: str
    mass_kg: float
    size_m: tuple[float, float, float]
    friction: float
    restitution: float
    parts: tuple[PartSpec, ...]
    rest_poses: tuple[RestPose, ...]
    grasps: tuple[GraspSpec, ...]
    color_rgba: tuple[float, float, float, float] = (0.7, 0.7, 0.7, 1.0)
    rolling_friction: float = 0.0
    fragile: FragileSpec | None = None
    compression: CompressionSpec | None = None
    compliant: CompliantSpec | None = None
    mode_switch: ModeSwitchSpec | None = None
    folder: Path | None = field(default=None, compare=False)
    notes: str = ""
    tags: tuple[str, ...] = ()
    collision_margin_m: float = URDF_COLLISION_MARGIN_M

    def rest_pose(self, name: str) -> RestPose:
        """The resting pose called ``name``."""
        for pose in self.rest_poses:
            if pose.name == name:
                return pose
        raise ObjectSpecError(self.name, "rest_pose", f"no resting pose {name!r}")


# --- parsing ---------------------------------------------------------------------


class _Reader:
    """Typed access to a spec table that names the object and the field on error."""

    def __init__(self, name: str, data: Mapping[str, Any], prefix: str = "") -> None:
        self.name = name
        self.data = data
        self.prefix = prefix

    def fail(self, key: str, reason: str) -> ObjectSpecError:
        return ObjectSpecError(self.name, f"{self.prefix}{key}", reason)

    def has(self, key: str) -> bool:
        return key in self.data

    def raw(self, key: str) -> Any:
        if key not in self.data:
            raise self.fail(key, "missing (required)")
        return self.data[key]

    def text(self, key: str, default: str | None = None) -> str:
        if key not in self.data and default is not None:
            return default
        v = self.raw(key)
        if not isinstance(v, str) or not v.strip():
            raise self.fail(key, "must be a non-empty string")
        return v

    def number(
        self, key: str, *, lo: float = -math.inf, hi: float = math.inf, open_lo: bool = False, default: float | None = None
    ) -> float:
        if key not in self.data and default is not None:
            return default
        v = self.raw(key)
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            raise self.fail(key, f"must be a finite number, got {v!r}")
        x = float(v)
        if (x <= lo if open_lo else x < lo) or x > hi:
            left = "(" if open_lo else "["
            raise self.fail(key, f"must lie in {left}{lo:g}, {hi:g}], got {x:g}")
        return x

    def vector(
        self, key: str, n: int | None = None, *, positive: bool = False, default: Sequence[float] | None = None
    ) -> tuple[float, ...]:
        if key not in self.data and default is not None:
            return tuple(float(x) for x in default)
        v = self.raw(key)
        if not isinstance(v, list) or (n is not None and len(v) != n) or not v:
            raise self.fail(key, f"must be a list of {n if n is not None else 'some'} numbers")
        out = []
        for x in v:
            if isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x):
                raise self.fail(key, f"must hold finite numbers, got {x!r}")
            if positive and x <= 0.0:
                raise self.fail(key, f"must hold numbers > 0, got {x!r}")
            out.append(float(x))
        return tuple(out)

    def table(self, key: str) -> Mapping[str, Any]:
        v = self.raw(key)
        if not isinstance(v, dict):
            raise self.fail(key, "must be a table")
        return v

    def tables(self, key: str, *, required: bool = True) -> list[Mapping[str, Any]]:
        if key not in self.data and not required:
            return []
        v = self.raw(key)
        if not isinstance(v, list) or not v or not all(isinstance(t, dict) for t in v):
            raise self.fail(key, "must be a non-empty array of tables")
        return v


_DEG = math.pi / 180.0
_MAX_SIZE_M = 1.0
"""Largest object dimension glbench accepts: the table is 1.2 m × 0.8 m."""
_MAX_MASS_KG = 50.0
"""Heaviest object: the 30 kg dumbbell with room to spare."""


def _parse_part(name: str, i: int, data: Mapping[str, Any]) -> PartSpec:
    r = _Reader(name, data, f"parts[{i}].")
    kind = r.text("kind")
    if kind not in PART_KINDS:
        raise r.fail("kind", f"must be one of {', '.join(PART_KINDS)}, got {kind!r}")
    values: dict[str, Any] = {}
    for key in PART_KINDS[kind]:
        r.raw(key)  # required
    for key, v in data.items():
        if key in ("kind", "center_m", "rpy_deg"):
            continue
        if key.endswith("_m") and key not in ("profile_m", "points_m"):
            if key == "size_m":
                values[key] = r.vector(key, 3, positive=True)
            else:
                values[key] = r.number(key, lo=0.0, open_lo=True, hi=_MAX_SIZE_M)
        elif key in ("profile_m", "points_m"):
            rows = r.raw(key)
            width = 2 if key == "profile_m" else 3
            if not isinstance(rows, list) or len(rows) < 2:
                raise r.fail(key, f"must be a list of at least 2 [{'r, z' if width == 2 else 'x, y, z'}] rows")
            values[key] = tuple(_Reader(name, {key: row}, r.prefix).vector(key, width) for row in rows)
        elif key.endswith("_deg"):
            values[key] = r.number(key, lo=0.0, open_lo=True, hi=360.0)
        elif key == "segments":
            values[key] = int(r.number(key, lo=6, hi=256))
        elif key == "file":
            values[key] = r.text(key)
        else:
            raise r.fail(key, f"is not a field of a {kind} part")
    if kind == "shell":
        if any(row[0] < 0.0 for row in values["profile_m"]):
            raise r.fail("profile_m", "radii must be >= 0")
    center = r.vector("center_m", 3, default=(0.0, 0.0, 0.0))
    rpy = r.vector("rpy_deg", 3, default=(0.0, 0.0, 0.0))
    return PartSpec(kind, values, center, (rpy[0] * _DEG, rpy[1] * _DEG, rpy[2] * _DEG))  # type: ignore[arg-type]


def parse_spec(name: str, data: Mapping[str, Any], folder: Path | None = None) -> ObjectSpec:
    """Check a spec's table and build its :class:`ObjectSpec`.

    Raises:
        ObjectSpecError: naming the object and the field.
    """
    r = _Reader(name, data)
    declared = r.text("name")
    if declared != name:
        raise r.fail("name", f"must equal the folder's name {name!r}, got {declared!r}")
    category = r.text("category")
    if category not in CATEGORIES:
        raise r.fail("category", f"must be one of {', '.join(CATEGORIES)}, got {category!r}")
    size = r.vector("size_m", 3, positive=True)
    if max(size) > _MAX_SIZE_M:
        raise r.fail("size_m", f"each dimension must be <= {_MAX_SIZE_M} m")
    parts = tuple(_parse_part(name, i, t) for i, t in enumerate(r.tables("parts")))
    rest = [RestPose("upright", (0.0, 0.0, 0.0), 0.0)]
    for i, t in enumerate(r.tables("rest_poses", required=False)):
        rr = _Reader(name, t, f"rest_poses[{i}].")
        rpy = rr.vector("rpy_deg", 3)
        rest.append(
            RestPose(rr.text("name"), (rpy[0] * _DEG, rpy[1] * _DEG, rpy[2] * _DEG), rr.number("origin_height_m"))
        )
    rest_names = [p.name for p in rest]
    if len(set(rest_names)) != len(rest_names):
        raise r.fail("rest_poses", f"names must be unique, got {rest_names}")
    grasps = []
    for i, t in enumerate(r.tables("grasps")):
        g = _Reader(name, t, f"grasps[{i}].")
        pose = g.text("rest_pose", "upright")
        if pose not in rest_names:
            raise g.fail("rest_pose", f"must name a resting pose ({', '.join(rest_names)}), got {pose!r}")
        mode = g.text("mode")
        if mode not in GRASP_MODES:
            raise g.fail("mode", f"must be one of {', '.join(GRASP_MODES)}, got {mode!r}")
        expect = t.get("expect_lift", True)
        if not isinstance(expect, bool):
            raise g.fail("expect_lift", "must be true or false")
        standoff = g.number("standoff_m", lo=0.0, open_lo=True, hi=0.3) if g.has("standoff_m") else None
        if mode == "enveloping" and standoff is None:
            raise g.fail("standoff_m", "missing (required for an enveloping grasp)")
        tilt = g.number("tilt_deg", lo=-MAX_TILT_DEG, hi=MAX_TILT_DEG, default=0.0)
        free = g.number("tilt_free_deg", lo=0.0, hi=MAX_TILT_DEG - abs(tilt), default=0.0)
        grasps.append(
            GraspSpec(
                g.text("name"),
                pose,
                g.vector("center_m", 3),  # type: ignore[arg-type]
                g.number("yaw_deg", lo=-180, hi=180) * _DEG,
                mode,
                standoff,
                expect,
                tilt * _DEG,
                free * _DEG,
            )
        )
    fragile = None
    if r.has("fragile"):
        f = _Reader(name, r.table("fragile"), "fragile.")
        if f.has("stiffness_n_per_m"):  # a shell's stiffness is its compression's, as any object's
            raise f.fail("stiffness_n_per_m", "is stated in the [compression] table (stiffness_n_per_m, source)")
        fragile = FragileSpec(f.number("crush_force_n", lo=0.0, open_lo=True, hi=1e4), f.text("source"))
    compression = None
    if r.has("compression"):
        k = _Reader(name, r.table("compression"), "compression.")
        compression = CompressionSpec(k.number("stiffness_n_per_m", lo=0.0, open_lo=True, hi=1e9), k.text("source"))
    compliant = None
    if r.has("compliant"):
        c = _Reader(name, r.table("compliant"), "compliant.")
        compliant = CompliantSpec(
            c.number("k1_n_per_m", lo=0.0, open_lo=True),
            c.number("k3_n_per_m3", lo=0.0),
            c.number("damping_n_s_per_m", lo=0.0),
            c.number("max_deflection_m", lo=0.0, open_lo=True, hi=_MAX_SIZE_M),
            c.text("source"),
        )
    if category == "fragile" and fragile is None:
        raise r.fail("fragile", "missing (required for a fragile object): crush_force_n and source")
    if category == "compliant" and compliant is None:
        raise r.fail("compliant", "missing (required for a compliant object): the force–deflection law")
    mode_switch = None
    if r.has("mode_switch"):
        m = _Reader(name, r.table("mode_switch"), "mode_switch.")
        mode_switch = ModeSwitchSpec(
            m.number("theta1_deg", lo=20.0, hi=110.0) * _DEG, m.number("center_height_m", lo=0.0, open_lo=True, hi=0.3)
        )
    color = r.vector("color_rgba", 4, default=(0.7, 0.7, 0.7, 1.0))
    tags = data.get("tags", [])
    if not isinstance(tags, list) or any(t not in TAGS for t in tags) or len(set(tags)) != len(tags):
        raise r.fail("tags", f"must be a list of distinct tags from {', '.join(TAGS)}, got {tags!r}")
    return ObjectSpec(
        name=name,
        category=category,
        source=r.text("source"),
        mass_kg=r.number("mass_kg", lo=0.0, open_lo=True, hi=_MAX_MASS_KG),
        size_m=size,  # type: ignore[arg-type]
        friction=r.number("friction", lo=0.0, hi=2.0),
        restitution=r.number("restitution", lo=0.0, hi=1.0, default=0.0),
        parts=parts,
        rest_poses=tuple(rest),
        grasps=tuple(grasps),
        color_rgba=color,  # type: ignore[arg-type]
        rolling_friction=r.number("rolling_friction", lo=0.0, hi=0.01, default=0.0),
        fragile=fragile,
        compression=compression,
        compliant=compliant,
        mode_switch=mode_switch,
        folder=folder,
        notes=str(data.get("notes", "")),
        tags=tuple(tags),
        collision_margin_m=r.number(
            "collision_margin_m", lo=MIN_COLLISION_MARGIN_M, hi=URDF_COLLISION_MARGIN_M, default=URDF_COLLISION_MARGIN_M
        ),
    )


def load_spec(folder: Path) -> ObjectSpec:
    """Read ``folder/spec.toml``.

    Raises:
        ObjectSpecError: if the file is missing, is not TOML, or a field is wrong.
    """
    path = folder / SPEC_NAME
    name = folder.name
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ObjectSpecError(name, SPEC_NAME, f"missing: {path}") from None
    except tomllib.TOMLDecodeError as e:
        raise ObjectSpecError(name, SPEC_NAME, f"not valid TOML: {e}") from None
    return parse_spec(name, data, folder)
