"""The arm registry and the composition of an arm with GL-Robot at its flange.

Arm descriptions ship in the ``example-robot-data`` package (installed under
``site-packages/cmeel.prefix/share/example-robot-data``); their ``package://`` mesh
paths are resolved to files there, with no network. The composed URDF — the arm, a
fixed joint from the arm's flange to ``gl_flange``, and GL-Robot's tree — is written to
a cache folder, because it holds absolute mesh paths; PyBullet and Pinocchio load the
same file. Adding an arm is one :class:`ArmSpec` in :data:`ARMS`.
"""

from __future__ import annotations

import hashlib
import math
import sys
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from glbench.description.gl_robot import ASSET_DIR, SERIAL_URDF_NAME, URDF_NAME
from glbench.errors import AssetError, ParameterError
from glbench.io import write_atomic
from glbench.plugins import Registry

__all__ = [
    "ARMS",
    "ArmSpec",
    "arm_spec",
    "cached_urdf",
    "compose_urdf",
    "register_arm",
    "resolve_meshes",
    "robot_data_dir",
]


@dataclass(frozen=True)
class ArmSpec:
    """One arm of the registry.

    Attributes:
        name: registry key.
        urdf: path of its URDF inside ``example-robot-data/robots``.
        flange_link: the link whose frame is the tool flange (z out of the flange).
        joints: the arm's actuated joints, base to tip.
        remove_links: links of the description not mounted (e.g. a stock hand).
        home_rad: a configuration with the gripper pointing down over the table.
        base_position_m: where the arm's base stands in the world (table frame).
    """

    name: str
    urdf: str
    flange_link: str
    joints: tuple[str, ...]
    remove_links: tuple[str, ...]
    home_rad: tuple[float, ...]
    base_position_m: tuple[float, float, float]


_H = math.pi / 2
ARMS: Registry[ArmSpec] = Registry("arms", "arm")
"""The arms, sorted by name (built-ins, then plugins: :func:`register_arm` or the
``glbench.arms`` entry-point group). UR5 is the default."""
for _arm in (
    ArmSpec(
        name="panda",
        urdf="panda_description/urdf/panda.urdf",
        flange_link="panda_link8",
        joints=tuple(f"panda_joint{i}" for i in range(1, 8)),
        remove_links=("panda_hand", "panda_hand_tcp", "panda_leftfinger", "panda_rightfinger"),
        home_rad=(0.0, -0.3, 0.0, -2.2, 0.0, 1.9, math.pi / 4),
        base_position_m=(-0.45, 0.0, 0.0),
    ),
    ArmSpec(
        name="ur5",
        urdf="ur_description/urdf/ur5_robot.urdf",
        flange_link="tool0",
        joints=(
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint",
        ),
        remove_links=(),
        home_rad=(0.0, -1.9, 1.9, -1.57, -_H, 0.0),
        base_position_m=(-0.45, 0.0, 0.0),
    ),
):
    ARMS.register(_arm.name, _arm)

DEFAULT_ARM = "ur5"


def arm_spec(name: str) -> ArmSpec:
    """The registry entry ``name``.

    Raises:
        ParameterError: for an unknown arm.
    """
    return ARMS.get(name, "arm")


def register_arm(spec: ArmSpec, *, replace: bool = False) -> None:
    """Register arm ``spec`` under its name (a plugin's arm; its ``urdf`` may be an
    absolute path instead of one inside ``example-robot-data``).
    """
    ARMS.register(spec.name, spec, replace=replace)


def robot_data_dir() -> Path:
    """``example-robot-data``'s share folder (``…/share/example-robot-data``)."""
    for base in (Path(sys.prefix), *(Path(p) for p in sys.path if p)):
        for candidate in (
            base / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "site-packages",
            base,
        ):
            share = candidate / "cmeel.prefix" / "share" / "example-robot-data"
            if (share / "robots").is_dir():
                return share
    raise AssetError(
        "example-robot-data is not installed (no cmeel.prefix/share/example-robot-data): pip install example-robot-data"
    )


def resolve_meshes(root: ET.Element, package_root: Path, local_root: Path) -> None:
    """Rewrite the mesh paths of a URDF tree to absolute files (``package://example-robot-data/…``
    under ``package_root``, relative paths under ``local_root``).

    Raises:
        AssetError: for an unresolvable or missing mesh.
    """
    for mesh in root.iter("mesh"):
        name = mesh.get("filename", "")
        if name.startswith("package://example-robot-data/"):
            path = package_root / name[len("package://example-robot-data/") :]
        elif name.startswith("package://"):
            raise AssetError(f"unresolvable mesh path {name!r}")
        else:
            path = local_root / name
        if not path.is_file():
            raise AssetError(f"mesh file {path} is missing")
        mesh.set("filename", str(path))


def cached_urdf(stem: str, root: ET.Element, sources: str, cache_dir: Path | None = None) -> Path:
    """Write (or reuse) the URDF tree ``root`` as ``<stem>_<hash>.urdf`` in ``cache_dir``
    (the temporary folder's ``glbench-urdf`` by default); the hash covers the text and
    ``sources`` (the files it was made from), so a changed description is rebuilt.
    """
    text = ET.tostring(root, encoding="unicode")
    digest = hashlib.sha256((text + sources).encode()).hexdigest()[:16]
    path = (cache_dir or Path(tempfile.gettempdir()) / "glbench-urdf") / f"{stem}_{digest}.urdf"
    if not path.is_file():
        write_atomic(path, '<?xml version="1.0"?>\n' + text + "\n")
    return path


def compose_urdf(
    arm: str = DEFAULT_ARM, cache_dir: Path | None = None, *, fidelity: str = "linkage", with_gl_robot: bool = True
) -> Path:
    """Write (or reuse) the URDF of ``arm`` with GL-Robot at its flange (or, without
    ``with_gl_robot``, of the arm alone, for a hand the simulator fixes to the flange);
    returns its path.

    ``fidelity`` picks GL-Robot's description: the full linkage or the serial chains of
    fidelity ``transmission``. The file name carries a hash of both inputs, so a changed
    description is rebuilt.
    """
    spec = arm_spec(arm)
    share = robot_data_dir()
    arm_path = share / "robots" / spec.urdf
    if fidelity not in ("linkage", "transmission"):
        raise ParameterError("fidelity", f"must be linkage or transmission, got {fidelity!r}")
    gripper_path = ASSET_DIR / (URDF_NAME if fidelity == "linkage" else SERIAL_URDF_NAME)
    arm_root = ET.parse(arm_path).getroot()
    grip_root = ET.parse(gripper_path).getroot()
    resolve_meshes(arm_root, share, arm_path.parent)
    resolve_meshes(grip_root, share, gripper_path.parent)
    removed = set(spec.remove_links)
    for element in list(arm_root):
        if element.tag == "link" and element.get("name") in removed:
            arm_root.remove(element)
        elif element.tag == "joint":
            child = element.find("child")
            if child is not None and child.get("link") in removed:
                arm_root.remove(element)
        elif element.tag in ("transmission", "gazebo"):
            arm_root.remove(element)
    links = {e.get("name") for e in arm_root if e.tag == "link"}
    if spec.flange_link not in links:
        raise AssetError(f"{arm}: flange link {spec.flange_link!r} is not in {spec.urdf}")
    if not with_gl_robot:
        arm_root.set("name", f"{arm}_alone")
        return cached_urdf(f"{arm}_alone", arm_root, str(arm_path), cache_dir)
    names = links | {e.get("name") for e in arm_root if e.tag == "joint"}
    for element in grip_root:
        if element.get("name") in names:
            raise AssetError(f"{arm}: name {element.get('name')!r} exists in both descriptions")
        arm_root.append(element)
    mount = ET.SubElement(arm_root, "joint", {"name": "flange_to_gl_flange", "type": "fixed"})
    ET.SubElement(mount, "parent", {"link": spec.flange_link})
    ET.SubElement(mount, "child", {"link": "gl_flange"})
    ET.SubElement(mount, "origin", {"xyz": "0 0 0", "rpy": "0 0 0"})
    arm_root.set("name", f"{arm}_gl_robot")
    return cached_urdf(f"{arm}_gl_robot_{fidelity}", arm_root, str(arm_path) + str(gripper_path), cache_dir)
