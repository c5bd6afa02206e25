"""The graded cylinders of the mode-switch study, computed from the mechanism model.

The paper trains and tests its θ1 predictor on 16 objects whose grasps switch from
parallel to enveloping at θ1 = 30°, 32°, …, 60° (section III-C). glbench makes them
cylinders lying across the hand (axis along the joint axes, centred on the centreline)
and places each from GL-Robot's model so that the switch is the paper's common one,
case 2: "the middle phalange is the first to contact the object", θ1 and θ2 then stop and
the distal phalanx turns in until it touches too (section II-C; "the situation where the
proximal phalange makes contact first is relatively rare"). In the parallel pose the
intermediate pads stand upright on the distal pads' line, so a cylinder that first
touches them at θ1 is as wide as the parallel gap there, and its height sets where on the
intermediate it touches: :data:`INTERMEDIATE_ARM` (k2 / L2). Where no such cylinder fits
the open hand or the proximal phalanges would meet it first (θ1 ≤ 34° with the default
design), the cylinder is placed as before, at :data:`CASE3_CENTER_HEIGHT_M`, its radius
found by bisection so that the proximal phalanges touch first (case 3) at the target.
A held-out family at the odd angles 31°, 33°, …, 59° tests generalisation. The specs
are generated files: change GL-Robot's geometry and they follow.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from glbench.errors import KinematicsError
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.mechanism.closing import Circle, Polygon, first_contact
from glbench.mechanism.workspace import pad_faces, parallel_gap

__all__ = [
    "CASE3_CENTER_HEIGHT_M",
    "FAMILY_DEG",
    "HELD_OUT_DEG",
    "INTERMEDIATE_ARM",
    "FamilyMember",
    "Placement",
    "family",
    "family_names",
    "placement",
    "prism_section",
    "render_family_spec",
    "section_area_ratio",
]

FAMILY_DEG = tuple(range(30, 61, 2))
"""The paper's 16 critical angles: 30° to 60° in 2° steps."""
HELD_OUT_DEG = tuple(range(31, 60, 2))
"""The 15 odd angles in between, held out for testing."""
INTERMEDIATE_ARM = 0.85
"""Where a graded cylinder first touches the intermediate phalanx, as k2 / L2 (designed):
at 38 mm from O2 the wrap that follows rests on the intermediate and the distal (the
distal touching 6.8 mm from O3), the distal carrying 29–48 % of a finger's force at
τa = 10 N·m over 35°–60°, and the free cylinder's contact forces push it 3–8 % of their
sum into the hand (the model). Lower on the intermediate the distal's share falls (9 %
at 0.6); higher, the distal touches within 4 mm of its joint (0.90, 0.95 reach 31°–34°
that way, where the model's intermediate force turns negative at τa = 20 N·m). At
θ1 ≤ 34° this cylinder meets the proximal phalanges first, or does not fit the open
hand: there the cylinder is placed for case 3."""
CASE3_CENTER_HEIGHT_M = 0.070
"""Cylinder axis beyond the proximal joints where no case-2 placement exists (designed):
at 70 mm the proximal phalanges touch first (case 3) at θ1 = 30°–34° with the cylinder
clear of the open hand, and its radius is 8–9 mm short of the one that would span the
intermediate pads at the switch, so that the estimator cannot take one case for the
other (:data:`glbench.sensing.ms_lstm.CASE2_RADIUS_TOLERANCE_M`). Higher up the wrap
would press the distal too (15–18 % of a finger's force at τa = 10 N·m at 80 mm, the
model) but the radius comes within 0.3–0.7 mm of the spanning one."""
LENGTH_M = 0.060
"""Cylinder length: three times the 20 mm pad width."""
DENSITY_KG_M3 = 450.0
"""Effective density of an FDM-printed PLA part (1240 kg/m³ solid, ~30 % infill with
walls): the paper's test objects are 3D-printed (section IV-A)."""
FRICTION = 0.5
"""PLA against the rubber pads (designed; rubber on hard plastic is 0.4–0.8)."""
SWITCH_TOLERANCE_RAD = math.radians(0.01)
"""A placement must switch within 0.01° of its target in the model."""


@dataclass(frozen=True)
class Placement:
    """Where a graded cylinder sits and what the model says of its first contact.

    Attributes:
        radius_m: its radius.
        center_height_m: its axis beyond the proximal joints, along the approach.
        case: the contact-order case of its switch (2 intermediate first, 3 proximal).
        switch_theta1_rad: θ1 at the first contact, from the model.
    """

    radius_m: float
    center_height_m: float
    case: int
    switch_theta1_rad: float


@dataclass(frozen=True)
class FamilyMember:
    """One graded cylinder: its target switch angle and where the model places it."""

    name: str
    category: str
    theta1_deg: int
    radius_m: float
    center_height_m: float
    case: int
    switch_theta1_rad: float


def _switch(params: GLRobotParams, height_m: float, radius_m: float) -> tuple[int, float] | None:
    try:
        # 240 path samples: the bisection inside first_contact resolves θ1 to ~1e-12 rad
        return first_contact(params, Circle(0.0, height_m, radius_m), steps=240)
    except KinematicsError:
        return None  # overlaps the open hand: too big


def _intermediate_first(params: GLRobotParams, theta1_rad: float, arm_fraction: float) -> Placement | None:
    """The cylinder that touches the intermediate pads at k2 = ``arm_fraction``·L2 in the
    parallel pose at ``theta1_rad``, if its closing is case 2 there: the intermediate pads
    stand on the distal pads' line in parallel mode, so its diameter is the parallel gap.
    """
    radius = 0.5 * float(parallel_gap(params, theta1_rad))
    faces = pad_faces(params, theta1_rad, params.alpha_parallel_rad - theta1_rad, 0.0)
    start, d, n = (np.asarray(v[1], dtype=float) for v in (faces.start, faces.direction, faces.normal))
    height = float((start + arm_fraction * params.l2_m * d + radius * n)[1])
    hit = _switch(params, height, radius)
    if hit is None or hit[0] != 2 or abs(hit[1] - theta1_rad) > SWITCH_TOLERANCE_RAD:
        return None
    return Placement(radius, height, 2, hit[1])


def _proximal_first(params: GLRobotParams, theta1_rad: float) -> Placement | None:
    """The cylinder at :data:`CASE3_CENTER_HEIGHT_M` whose proximal contact comes at
    ``theta1_rad`` (bisection to 0.1 µm; θ1 falls as the radius grows)."""
    lo, hi = 0.02, 0.07  # radius bracket [m]: 30°–60° lies within it for the default design
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        hit = _switch(params, CASE3_CENTER_HEIGHT_M, mid)
        if hit is None or hit[1] < theta1_rad:
            hi = mid
        else:
            lo = mid
        if hi - lo < 1e-7:
            break
    r = 0.5 * (lo + hi)
    hit = _switch(params, CASE3_CENTER_HEIGHT_M, r)
    if hit is None or hit[0] != 3 or abs(hit[1] - theta1_rad) > SWITCH_TOLERANCE_RAD:
        return None
    return Placement(r, CASE3_CENTER_HEIGHT_M, 3, hit[1])


def prism_section(sides: int, radius_m: float, center_height_m: float) -> Polygon:
    """The section in the hand plane (x across the hand, z along the approach) of the
    prism of ``sides`` inscribed in a cylinder of ``radius_m`` whose axis is
    ``center_height_m`` beyond the proximal joints: a corner at each side (±x).

    A graded cylinder's prism keeps its width across the closing direction, its
    placement, length and material. Lying inside the cylinder and touching the upright
    intermediate pad at that corner, the cylinder's own first contact, it switches where
    the cylinder does wherever that is case 2; a case-3 cylinder meets the proximal pad
    off any corner, so no prism stands in for it. The distal then meets a face or an
    edge where it would meet the cylinder's arc: a shape the estimator was not trained
    on (cylinders only).
    """
    angles = [2.0 * math.pi * k / sides for k in range(sides)]
    return Polygon(tuple((radius_m * math.cos(a), center_height_m + radius_m * math.sin(a)) for a in angles))


def section_area_ratio(sides: int) -> float:
    """The section's area over its circle's: 1 for the cylinder (``sides`` 0), and
    (n / 2π)·sin(2π / n) for the inscribed regular n-gon (2/π for a square)."""
    return 1.0 if sides == 0 else sides / (2.0 * math.pi) * math.sin(2.0 * math.pi / sides)


def placement(theta1_deg: float, params: GLRobotParams = DEFAULT_PARAMS) -> Placement:
    """Where the graded cylinder that switches at ``theta1_deg`` sits (see the module's
    docs): case 2 where :data:`INTERMEDIATE_ARM` gives it, case 3 otherwise.

    Raises:
        KinematicsError: if neither placement switches at the target.
    """
    target = math.radians(theta1_deg)
    found = _intermediate_first(params, target, INTERMEDIATE_ARM) or _proximal_first(params, target)
    if found is None:
        raise KinematicsError(f"no graded cylinder switches at θ1 = {theta1_deg}° (case 2 or 3)")
    return found


def _name(theta1_deg: int) -> str:
    return f"cylinder_switch_{theta1_deg}deg"


def family_names() -> tuple[str, ...]:
    """The graded cylinders' object names, training family first (no model work)."""
    return tuple(_name(deg) for deg in (*FAMILY_DEG, *HELD_OUT_DEG))


def family(params: GLRobotParams = DEFAULT_PARAMS) -> tuple[FamilyMember, ...]:
    """The 16 training cylinders and the 15 held-out ones."""
    out = []
    for category, angles in (("family", FAMILY_DEG), ("held_out", HELD_OUT_DEG)):
        for deg in angles:
            p = placement(deg, params)
            out.append(
                FamilyMember(_name(deg), category, deg, round(p.radius_m, 6), round(p.center_height_m, 6), p.case,
                             p.switch_theta1_rad)
            )  # fmt: skip
    return tuple(out)


def render_family_spec(m: FamilyMember) -> str:
    """The spec.toml text of one graded cylinder (a generated file)."""
    d = 2.0 * m.radius_m
    mass = DENSITY_KG_M3 * math.pi * m.radius_m**2 * LENGTH_M
    return f"""# generated by glbench from the mechanism model (glbench.objects.family); do not edit
name = "{m.name}"
category = "{m.category}"
source = "computed: GL-Robot's model switches to enveloping at theta1 = {m.theta1_deg} deg (model: {math.degrees(m.switch_theta1_rad):.4f} deg) for this diameter, axis {m.center_height_m * 1e3:.1f} mm beyond the proximal joints, the {"intermediate" if m.case == 2 else "proximal"} phalanges touching first (case {m.case}); 3D-printed PLA"
mass_kg = {mass:.6f}
size_m = [{d:.6f}, {d:.6f}, {LENGTH_M:.6f}]
friction = {FRICTION}
restitution = 0.1
color_rgba = [0.2, 0.5, 0.8, 1.0]
notes = "diameter {d * 1e3:.3f} mm; the mode-switch fixture holds it at the stated height, axis along the joint axes"

[mode_switch]
theta1_deg = {m.theta1_deg}
center_height_m = {m.center_height_m:.6f}

[[parts]]
kind = "cylinder"
radius_m = {m.radius_m:.6f}
length_m = {LENGTH_M:.6f}
center_m = [0.0, 0.0, {0.5 * LENGTH_M:.6f}]
segments = 48

[[grasps]]
name = "side_pinch"
center_m = [0.0, 0.0, {0.5 * LENGTH_M:.6f}]
yaw_deg = 0.0
mode = "parallel"
"""
