"""GL-Robot's URDF, meshes and loop-closure sidecar, generated from
:class:`~glbench.mechanism.params.GLRobotParams`.

Frames. ``gl_flange`` is the mounting face (it coincides with the arm's flange): z
along the approach, x across the fingers (the right finger at x > 0), y along the
finger joints. The proximal joints O1 sit at z = ``BODY.palm_height_m``. Each finger
link's frame has its x axis along the link in the finger plane and its z axis along the
inner normal (towards the object); the joint axis is −y, so that a positive joint angle
closes the finger as in the model (:mod:`glbench.mechanism.params`). The left finger is
the right one turned 180° about z (no mirrored geometry).

The URDF is a tree. The intermediate phalanx hangs on the rocker plate (palm →
parallelogram bar → rocker → intermediate → distal), so that the parallelogram stop —
the intermediate resting on the rocker, θ1 + θ2 ≥ α_parallel — is the lower limit of
``*_intermediate_joint``, whose value is the intermediate's absolute angle θ1 + θ2.
The three loops of each finger — the proximal phalanx's tip to O2 on the rocker, the
coupler to the distal lever, the rod to the crank — are closed by the simulator from
``gl_robot.loops.json``, which names the two links and the pivot point in each link's
frame (link frames, not centre-of-mass frames).
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from glbench.data import data_dir
from glbench.description.meshes import (
    MassProperties,
    bar,
    box,
    combine,
    combine_mass_properties,
    mass_properties,
    stl_bytes,
)
from glbench.io import write_atomic
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.mechanism.kinematics import finger_pose, nut_position
from glbench.mechanism.params import PHALANX_NAMES
from glbench.mechanism.workspace import crank_travel

__all__ = [
    "ASSET_DIR",
    "BODY",
    "FINGERS",
    "LOOPS_NAME",
    "SERIAL_URDF_NAME",
    "URDF_NAME",
    "GLRobotBody",
    "generate_assets",
    "loop_closures",
    "render_assets",
    "stale_assets",
    "urdf_joint_positions",
]

Array = NDArray[np.float64]

ASSET_DIR = data_dir("assets") / "gl_robot"
URDF_NAME = "gl_robot.urdf"
SERIAL_URDF_NAME = "gl_robot_serial.urdf"
LOOPS_NAME = "gl_robot.loops.json"
FINGERS = ("r", "l")


@dataclass(frozen=True)
class GLRobotBody:
    """The parts of the hardware the mechanism model does not need: the palm, section
    sizes of the links, layers along the joint axis, the motor. All designed.
    """

    palm_height_m: float = 0.100
    """Flange to the proximal joints O1: room for the motor, the 56 mm nut travel
    (nut pin 17–74 mm below O1) and the screw's bearings."""
    palm_half_extent_x_m: float = 0.050
    """Half-width of the palm across the fingers; it holds the nut yoke (pins at ±35 mm)."""
    palm_half_extent_y_m: float = 0.025
    """Half-depth of the palm along the joint axes (the link layers span ±22 mm)."""
    palm_top_gap_m: float = 0.012
    """Palm top below O1: clears the proximal's 9.5 mm half-thickness at θ1 = 20°."""
    palm_wall_m: float = 0.003
    """Wall of the hollow aluminium palm."""
    motor_mass_kg: float = 0.30
    """Brushless servo motor with encoder, a typical 40 mm-frame unit (designed)."""
    motor_extent_m: tuple[float, float, float] = (0.040, 0.040, 0.060)
    """Motor block, centred on the palm's axis."""
    crank_layer_y_m: float = 0.014
    """Crank, coupler and distal lever: the layer beside the phalanges (+y)."""
    parallelogram_layer_y_m: float = -0.014
    """Parallelogram bar and rocker plate: the layer on the other side (−y)."""
    rod_layer_y_m: float = 0.020
    """Connecting rods and nut yoke: outside the crank layer."""
    link_width_m: float = 0.008
    """In-plane width of the crank, coupler, bar, rocker, rod and lever."""
    link_thickness_m: float = 0.005
    """Thickness along y of those links."""
    nut_extent_m: tuple[float, float, float] = (0.080, 0.008, 0.012)
    """The nut yoke: spans both rods' pins across x."""


BODY = GLRobotBody()


def _fmt(x: float) -> str:
    v = float(x)
    if abs(v) < 5e-16:
        v = 0.0
    return repr(v)  # shortest text that reads back as the same double


def _vec(v: object) -> str:
    return " ".join(_fmt(x) for x in np.asarray(v, dtype=float).ravel())


def _xz(u: float, v: float) -> Array:
    return np.array([u, 0.0, v])


@dataclass(frozen=True)
class _Link:
    name: str
    parts: tuple[object, ...]  # trimesh parts, in the link frame
    mesh: str
    collision_boxes: tuple[tuple[tuple[float, float, float], tuple[float, float, float]], ...] = ()
    inertial: MassProperties | None = None


def _phalanx(length: float, p: GLRobotParams, lever: tuple[float, float] | None = None) -> tuple[list[object], tuple]:
    w = p.pad_offset_m
    half = 0.5 * p.phalanx_width_m
    lo, hi = (0.0, -half, -w), (length, half, w)
    parts: list[object] = [box(lo, hi)]
    if lever is not None:
        parts.append(bar((0.0, 0.0), lever, BODY.crank_layer_y_m, BODY.link_width_m, BODY.link_thickness_m))
    return parts, ((lo, hi),)


def _links(p: GLRobotParams) -> list[_Link]:
    """Every link of one finger (shared by both fingers) plus the palm and the nut."""
    b = BODY
    lw, lt = b.link_width_m, b.link_thickness_m
    links: list[_Link] = []
    # palm: a hollow aluminium box and the motor inside it
    top = b.palm_height_m - b.palm_top_gap_m
    outer = box(
        (-b.palm_half_extent_x_m, -b.palm_half_extent_y_m, 0.0), (b.palm_half_extent_x_m, b.palm_half_extent_y_m, top)
    )
    wall = b.palm_wall_m
    inner = box(
        (-b.palm_half_extent_x_m + wall, -b.palm_half_extent_y_m + wall, wall),
        (b.palm_half_extent_x_m - wall, b.palm_half_extent_y_m - wall, top - wall),
    )
    mo, mi = mass_properties([outer], p.density_kg_m3), mass_properties([inner], p.density_kg_m3)
    mx, my, mz = b.motor_extent_m
    motor_com = np.array([0.0, 0.0, wall + 0.5 * mz])
    motor_inertia = b.motor_mass_kg / 12.0 * np.diag([my**2 + mz**2, mx**2 + mz**2, mx**2 + my**2])
    shell_inertia = mo.inertia_kg_m2 - mi.inertia_kg_m2  # same centre: the inner box is concentric in x, y
    shell_com = (mo.mass_kg * mo.com_m - mi.mass_kg * mi.com_m) / (mo.mass_kg - mi.mass_kg)

    # shift each box's inertia to the shell COM before subtracting (parallel axis)
    def about(mp: MassProperties, c: Array) -> Array:
        r = mp.com_m - c
        return mp.inertia_kg_m2 + mp.mass_kg * (np.dot(r, r) * np.eye(3) - np.outer(r, r))

    shell_inertia = about(mo, shell_com) - about(mi, shell_com)
    palm_mp = combine_mass_properties(
        [mo.mass_kg - mi.mass_kg, b.motor_mass_kg], [shell_com, motor_com], [shell_inertia, motor_inertia]
    )
    links.append(_Link("palm", (outer,), "palm.stl", ((tuple(outer.bounds[0]), tuple(outer.bounds[1])),), palm_mp))
    nx, ny, nz = b.nut_extent_m
    nut = box((-0.5 * nx, b.rod_layer_y_m - 0.5 * ny, -0.5 * nz), (0.5 * nx, b.rod_layer_y_m + 0.5 * ny, 0.5 * nz))
    links.append(_Link("nut", (nut,), "nut.stl"))
    c_lever = p.distal_lever_m * np.array([math.cos(-p.distal_lever_angle_rad), math.sin(-p.distal_lever_angle_rad)])
    r_arm = p.crank_rod_arm_m * np.array([math.cos(p.crank_rod_arm_angle_rad), math.sin(p.crank_rod_arm_angle_rad)])
    e = (p.parallelogram_offset_u_m, p.parallelogram_offset_v_m)
    for name, length, lever in (
        ("proximal", p.l1_m, None),
        ("intermediate", p.l2_m, None),
        ("distal", p.l3_m, (float(c_lever[0]), float(c_lever[1]))),
    ):
        parts, coll = _phalanx(length, p, lever)
        links.append(_Link(name, tuple(parts), f"{name}.stl", coll))
    links.append(
        _Link(
            "crank",
            (
                bar((0.0, 0.0), (p.crank_length_m, 0.0), b.crank_layer_y_m, lw, lt),
                bar((0.0, 0.0), (float(r_arm[0]), float(r_arm[1])), b.rod_layer_y_m - 0.5 * (lt + 0.001), lw, lt),
            ),
            "crank.stl",
        )
    )
    links.append(
        _Link("coupler", (bar((0.0, 0.0), (p.coupler_length_m, 0.0), b.crank_layer_y_m + lt, lw, lt),), "coupler.stl")
    )
    links.append(
        _Link(
            "parallelogram_bar",
            (bar((0.0, 0.0), (p.l1_m, 0.0), b.parallelogram_layer_y_m, lw, lt),),
            "parallelogram_bar.stl",
        )
    )
    links.append(
        _Link("rocker", (bar((0.0, 0.0), (-e[0], -e[1]), b.parallelogram_layer_y_m - lt, lw, lt),), "rocker.stl")
    )
    links.append(_Link("rod", (bar((0.0, 0.0), (p.rod_length_m, 0.0), b.rod_layer_y_m + lt, lw, lt),), "rod.stl"))
    out = []
    for link in links:
        mp = link.inertial or mass_properties(link.parts, p.density_kg_m3)  # type: ignore[arg-type]
        out.append(_Link(link.name, link.parts, link.mesh, link.collision_boxes, mp))
    return out


def urdf_joint_positions(
    params: GLRobotParams, theta1: float, theta2: float, theta3: float, finger: str | None = None
) -> dict[str, float]:
    """URDF joint values [rad, m] that put the tree in the model's pose (θ1, θ2, θ3) on
    both fingers (or on ``finger`` only), with every loop closed.

    The nut's position follows from the right finger's crank; both fingers share it,
    so a state with different fingers is not representable with one nut.
    """
    pose = finger_pose(params, theta1, theta2, theta3)
    theta_a = float(pose.theta_a)
    coupler_rel = float(np.angle(np.exp(1j * (pose.coupler_angle - theta_a))))
    values: dict[str, float] = {"nut_joint": float(pose.nut_v_m)}
    for f in FINGERS if finger is None else (finger,):
        values.update(
            {
                f"{f}_proximal_joint": float(theta1),
                f"{f}_intermediate_joint": float(theta1) + float(theta2),
                f"{f}_distal_joint": float(theta3),
                f"{f}_rocker_joint": -float(theta1),
                f"{f}_parallelogram_bar_joint": float(theta1),
                f"{f}_crank_joint": theta_a,
                f"{f}_coupler_joint": coupler_rel,
                f"{f}_rod_joint": float(pose.rod_angle),
            }
        )
    return values


def loop_closures(params: GLRobotParams) -> list[dict[str, object]]:
    """The loop constraints: for each, two links and the pivot in each link's frame [m]."""
    c_lever = params.distal_lever_m * np.array(
        [math.cos(-params.distal_lever_angle_rad), 0.0, math.sin(-params.distal_lever_angle_rad)]
    )
    r_arm = params.crank_rod_arm_m * np.array(
        [math.cos(params.crank_rod_arm_angle_rad), 0.0, math.sin(params.crank_rod_arm_angle_rad)]
    )
    out: list[dict[str, object]] = []
    for f in FINGERS:
        out += [
            {
                "name": f"{f}_proximal_to_rocker",
                "type": "point2point",
                "link_a": f"{f}_proximal",
                "point_a_m": [params.l1_m, 0.0, 0.0],
                "link_b": f"{f}_rocker",
                "point_b_m": [-params.parallelogram_offset_u_m, 0.0, -params.parallelogram_offset_v_m],
            },
            {
                "name": f"{f}_coupler_to_distal",
                "type": "point2point",
                "link_a": f"{f}_coupler",
                "point_a_m": [params.coupler_length_m, 0.0, 0.0],
                "link_b": f"{f}_distal",
                "point_b_m": [float(x) for x in c_lever],
            },
            {
                "name": f"{f}_rod_to_crank",
                "type": "point2point",
                "link_a": f"{f}_rod",
                "point_a_m": [params.rod_length_m, 0.0, 0.0],
                "link_b": f"{f}_crank",
                "point_b_m": [float(x) for x in r_arm],
            },
        ]
    return out


# Frame-only links carry a negligible inertial: a URDF link without one is given 1 kg by
# some importers (PyBullet among them).
_FRAME_INERTIAL = (
    '    <inertial>\n      <origin xyz="0 0 0" rpy="0 0 0"/>\n      <mass value="1e-06"/>\n'
    '      <inertia ixx="1e-12" ixy="0" ixz="0" iyy="1e-12" iyz="0" izz="1e-12"/>\n    </inertial>\n'
)


def _inertial_xml(mp: MassProperties) -> str:
    i = mp.inertia_kg_m2
    return (
        f'    <inertial>\n      <origin xyz="{_vec(mp.com_m)}" rpy="0 0 0"/>\n'
        f'      <mass value="{_fmt(mp.mass_kg)}"/>\n'
        f'      <inertia ixx="{_fmt(i[0, 0])}" ixy="{_fmt(i[0, 1])}" ixz="{_fmt(i[0, 2])}" '
        f'iyy="{_fmt(i[1, 1])}" iyz="{_fmt(i[1, 2])}" izz="{_fmt(i[2, 2])}"/>\n    </inertial>\n'
    )


def _link_xml(name: str, link: _Link) -> str:
    assert link.inertial is not None
    xml = f'  <link name="{name}">\n' + _inertial_xml(link.inertial)
    xml += (
        f'    <visual>\n      <origin xyz="0 0 0" rpy="0 0 0"/>\n      <geometry><mesh filename="meshes/{link.mesh}"/>'
        f'</geometry>\n      <material name="aluminium"/>\n    </visual>\n'
    )
    for lo, hi in link.collision_boxes:
        lo_a, hi_a = np.asarray(lo), np.asarray(hi)
        xml += (
            f'    <collision>\n      <origin xyz="{_vec(0.5 * (lo_a + hi_a))}" rpy="0 0 0"/>\n'
            f'      <geometry><box size="{_vec(hi_a - lo_a)}"/></geometry>\n    </collision>\n'
        )
    return xml + "  </link>\n"


def _joint_xml(
    name: str,
    kind: str,
    parent: str,
    child: str,
    xyz: Array,
    yaw: float,
    axis: str,
    lower: float,
    upper: float,
    effort: float,
    velocity: float,
) -> str:
    return (
        f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
        f'    <origin xyz="{_vec(xyz)}" rpy="0 0 {_fmt(yaw)}"/>\n    <axis xyz="{axis}"/>\n'
        f'    <limit lower="{_fmt(lower)}" upper="{_fmt(upper)}" effort="{_fmt(effort)}" '
        f'velocity="{_fmt(velocity)}"/>\n'
        "  </joint>\n"
    )


_JointRow = tuple[str, str, Array, float, float, float]


def _revolute_joints(finger: str, rows: list[_JointRow], effort: float, velocity: float) -> str:
    """Revolute joints about the finger links' −y axis: (name, parent, origin, yaw, lower,
    upper) each, the child link named like the joint.
    """
    return "".join(
        _joint_xml(
            f"{finger}_{name}_joint",
            "revolute",
            parent,
            f"{finger}_{name}",
            xyz,
            yaw,
            "0 -1 0",
            lo,
            hi,
            effort,
            velocity,
        )
        for name, parent, xyz, yaw, lo, hi in rows
    )


def _urdf_head(p: GLRobotParams, by: dict[str, _Link], note: str, name: str = "gl_robot") -> str:
    """The parts both descriptions share: frames, palm, tcp."""
    h = BODY.palm_height_m
    xml = (
        '<?xml version="1.0"?>\n'
        "<!-- Generated by `glbench assets` from glbench.mechanism.GLRobotParams; do not edit. -->\n"
        f"<!-- {note} -->\n"
        f'<robot name="{name}">\n'
        '  <material name="aluminium"><color rgba="0.75 0.76 0.78 1"/></material>\n'
        f'  <link name="gl_flange">\n{_FRAME_INERTIAL}  </link>\n'
        f'  <link name="tcp">\n{_FRAME_INERTIAL}  </link>\n'
    )
    xml += _link_xml("palm", by["palm"])
    xml += '  <joint name="flange_to_palm" type="fixed">\n    <parent link="gl_flange"/>\n    <child link="palm"/>\n'
    xml += '    <origin xyz="0 0 0" rpy="0 0 0"/>\n  </joint>\n'
    # tcp: between the distal pads' midpoints in the closed parallel pose (θ1 = 90°)
    tcp_z = h + p.l1_m * math.sin(p.alpha_parallel_rad) + p.l2_m + 0.5 * p.l3_m
    xml += '  <joint name="palm_to_tcp" type="fixed">\n    <parent link="palm"/>\n    <child link="tcp"/>\n'
    xml += f'    <origin xyz="0 0 {_fmt(tcp_z)}" rpy="0 0 0"/>\n  </joint>\n'
    return xml


def _render_serial_urdf(p: GLRobotParams, links: list[_Link]) -> str:
    """Fidelity ``transmission``: each finger a serial chain θ1 → θ2 → θ3 (θ2 relative
    to the proximal, as Eq. 19 uses it); no linkage parts: the simulator applies the
    actuator through T(q).
    """
    by = {link.name: link for link in links}
    xml = _urdf_head(
        p, by, "Serial chains for fidelity transmission; the linkage acts through T(q).", "gl_robot_serial"
    )
    d, h = p.palm_half_width_m, BODY.palm_height_m
    effort, velocity = 100.0, 20.0
    for f in FINGERS:
        sign = 1.0 if f == "r" else -1.0
        yaw = 0.0 if f == "r" else math.pi
        for name in PHALANX_NAMES:
            xml += _link_xml(f"{f}_{name}", by[name])
        chain = [
            ("proximal", "palm", np.array([sign * d, 0.0, h]), yaw, p.theta1_min_rad, p.theta1_max_rad),
            ("intermediate", f"{f}_proximal", _xz(p.l1_m, 0.0), 0.0, p.theta2_min_rad, p.theta2_max_rad),
            ("distal", f"{f}_intermediate", _xz(p.l2_m, 0.0), 0.0, p.theta3_min_rad, p.theta3_max_rad),
        ]
        xml += _revolute_joints(f, chain, effort, velocity)
    return xml + "</robot>\n"


def _render_urdf(p: GLRobotParams, links: list[_Link]) -> str:
    from glbench.mechanism.drive import nut_force

    by = {link.name: link for link in links}
    h = BODY.palm_height_m
    d = p.palm_half_width_m
    lo_a, hi_a = crank_travel(p)
    s = nut_position(p, np.array([lo_a, hi_a]))
    s_lo, s_hi = float(min(s)), float(max(s))
    # Limits: the nut's effort is the screw's force at the motor's peak torque; its
    # velocity the nut speed at 3000 rpm (50 mm/s), a brushless servo's rated speed.
    nut_effort = float(nut_force(p, p.motor_peak_torque_nm))
    nut_velocity = 3000.0 / 60.0 * p.lead_screw_pitch_m
    passive_effort, passive_velocity = 100.0, 20.0
    xml = _urdf_head(p, by, "Loop closures (a URDF is a tree): see gl_robot.loops.json beside this file.")
    xml += _link_xml("nut", by["nut"])
    xml += _joint_xml(
        "nut_joint",
        "prismatic",
        "palm",
        "nut",
        np.array([0.0, 0.0, h]),
        0.0,
        "0 0 1",
        s_lo,
        s_hi,
        nut_effort,
        nut_velocity,
    )
    for f in FINGERS:
        sign = 1.0 if f == "r" else -1.0
        yaw = 0.0 if f == "r" else math.pi

        def at(u: float, v: float, _sign: float = sign) -> Array:
            return np.array([_sign * (d + u), 0.0, h + v])

        for name in ("proximal", "intermediate", "distal", "crank", "coupler", "parallelogram_bar", "rocker", "rod"):
            xml += _link_xml(f"{f}_{name}", by[name])
        two_pi = 2.0 * math.pi
        joints = [
            ("proximal", "palm", at(0.0, 0.0), yaw, p.theta1_min_rad, p.theta1_max_rad),
            (
                "parallelogram_bar",
                "palm",
                at(p.parallelogram_offset_u_m, p.parallelogram_offset_v_m),
                yaw,
                p.theta1_min_rad,
                p.theta1_max_rad,
            ),
            ("rocker", f"{f}_parallelogram_bar", _xz(p.l1_m, 0.0), 0.0, -p.theta1_max_rad, -p.theta1_min_rad),
            # the intermediate's absolute angle θ1 + θ2; its lower limit is the parallelogram stop
            (
                "intermediate",
                f"{f}_rocker",
                _xz(-p.parallelogram_offset_u_m, -p.parallelogram_offset_v_m),
                0.0,
                p.alpha_parallel_rad,
                min(math.pi, p.alpha_parallel_rad + p.theta2_max_rad),
            ),
            ("distal", f"{f}_intermediate", _xz(p.l2_m, 0.0), 0.0, p.theta3_min_rad, p.theta3_max_rad),
            ("crank", "palm", at(p.crank_pivot_u_m, p.crank_pivot_v_m), yaw, lo_a, hi_a),
            ("coupler", f"{f}_crank", _xz(p.crank_length_m, 0.0), 0.0, -two_pi, two_pi),
        ]
        xml += _revolute_joints(f, joints, passive_effort, passive_velocity)
        rod_xyz = np.array([sign * (d + p.nut_pin_u_m), 0.0, 0.0])
        xml += _joint_xml(
            f"{f}_rod_joint",
            "revolute",
            "nut",
            f"{f}_rod",
            rod_xyz,
            yaw,
            "0 -1 0",
            -two_pi,
            two_pi,
            passive_effort,
            passive_velocity,
        )
    return xml + "</robot>\n"


def render_assets(params: GLRobotParams = DEFAULT_PARAMS) -> dict[str, bytes]:
    """Every generated file of ``assets/gl_robot`` (path relative to it → content)."""
    links = _links(params)
    files: dict[str, bytes] = {
        URDF_NAME: _render_urdf(params, links).encode(),
        SERIAL_URDF_NAME: _render_serial_urdf(params, links).encode(),
    }
    for link in links:
        files[f"meshes/{link.mesh}"] = stl_bytes(combine(link.parts))  # type: ignore[arg-type]
    sidecar = {
        "schema": "glbench.loops/1",
        "robot": "gl_robot",
        "urdf": URDF_NAME,
        "points_in": "link frames (the URDF's link origins), not centre-of-mass frames",
        "actuated_joint": "nut_joint",
        "springs": [
            {
                "name": f"{f}_O2",
                "between": [f"{f}_proximal", f"{f}_intermediate"],
                "angle": f"theta2 = {f}_intermediate_joint - {f}_proximal_joint",
                "torque": "tau2 = -K (theta2 - theta2_free) on the intermediate, its opposite on the proximal",
            }
            for f in FINGERS
        ]
        + [
            {
                "name": f"{f}_O3",
                "between": [f"{f}_intermediate", f"{f}_distal"],
                "angle": f"theta3 = {f}_distal_joint",
                "torque": "tau3 = -K (theta3 - theta3_free)",
            }
            for f in FINGERS
        ],
        "stops": {
            "parallelogram": "lower limit of *_intermediate_joint (theta1 + theta2 >= alpha_parallel_rad)",
            "theta2_range": "theta2 = intermediate - proximal in [theta2_min_rad, theta2_max_rad]: not a tree joint, "
            "the simulator enforces it",
        },
        "loops": loop_closures(params),
        "params": params.to_dict(),
        "body": asdict(BODY),
    }
    files[LOOPS_NAME] = (json.dumps(sidecar, indent=2, sort_keys=True) + "\n").encode()
    return files


def generate_assets(directory: Path = ASSET_DIR, params: GLRobotParams = DEFAULT_PARAMS) -> list[Path]:
    """Write the generated files into ``directory``; returns their paths."""
    written = []
    for rel, data in render_assets(params).items():
        path = directory / rel
        write_atomic(path, data)
        written.append(path)
    return written


def stale_assets(directory: Path = ASSET_DIR, params: GLRobotParams = DEFAULT_PARAMS) -> list[Path]:
    """Generated files whose committed copy is missing or differs from a fresh generation."""
    out = []
    for rel, data in render_assets(params).items():
        path = directory / rel
        if not path.is_file() or path.read_bytes() != data:
            out.append(path)
    return out
