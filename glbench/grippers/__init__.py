"""The gripper abstraction and its registry (:mod:`glbench.grippers.base`).

``GRIPPERS`` holds GL-Robot and the baselines by import path; a plugin adds its own with
:func:`register_gripper` or the ``glbench.grippers`` entry-point group.
"""

from __future__ import annotations

from glbench.grippers.base import Grasp, Gripper, GripperSpec, PoseBy
from glbench.plugins import Registry

__all__ = [
    "GRIPPERS",
    "Grasp",
    "Gripper",
    "GripperSpec",
    "PoseBy",
    "gripper",
    "gripper_names",
    "gripper_spec",
    "register_gripper",
]

GRIPPERS: Registry[Gripper] = Registry("grippers", "gripper")
"""Every gripper by name (built-ins first, then plugins)."""
GRIPPERS.register("gl-robot", "glbench.trials.grippers:GL_ROBOT")
GRIPPERS.register("parallel-jaw", "glbench.trials.grippers:PARALLEL_JAW")
GRIPPERS.register("robotiq-2f85-like", "glbench.trials.grippers:ROBOTIQ_2F85_LIKE")


def register_gripper(gripper: Gripper | str, name: str | None = None, *, replace: bool = False) -> None:
    """Register ``gripper`` (an object with a :class:`GripperSpec` ``spec``, or its
    ``"module:attr"`` path, then with ``name``) under its spec's name.

    Raises:
        ParameterError: if the name is taken (unless ``replace``) or missing for a path.
    """
    if isinstance(gripper, str):
        if name is None:
            from glbench.errors import ParameterError

            raise ParameterError("gripper", "a gripper given by its import path needs a name")
        GRIPPERS.register(name, gripper, replace=replace)
        return
    GRIPPERS.register(name or gripper.spec.name, gripper, replace=replace)


def gripper(name: str, field: str = "gripper") -> Gripper:
    """The gripper ``name``.

    Raises:
        ParameterError: naming ``field`` for an unknown gripper.
    """
    return GRIPPERS.get(name, field)


def gripper_spec(name: str) -> GripperSpec:
    """The spec of gripper ``name``."""
    return gripper(name).spec


def gripper_names() -> list[str]:
    """Every gripper's name."""
    return GRIPPERS.names()
