"""The exception hierarchy of glbench: every error the library raises derives from
:class:`GLBenchError`, so that callers (and the CLI) can catch one root.
"""

from __future__ import annotations

__all__ = [
    "AssetError",
    "GLBenchError",
    "KinematicsError",
    "ParameterError",
    "SingularConfigurationError",
    "TaskSpecError",
]


class GLBenchError(Exception):
    """Root of every error raised by glbench."""


class ParameterError(GLBenchError, ValueError):
    """A parameter is out of its allowed range, or a set of parameters is inconsistent.

    Args:
        field: name of the offending parameter (as spelt in the dataclass or spec).
        reason: why the value is rejected, including the allowed range.
    """

    def __init__(self, field: str, reason: str) -> None:
        self.field = field
        self.reason = reason
        super().__init__(f"{field}: {reason}")


class TaskSpecError(ParameterError):
    """A task or suite spec is malformed: names the spec and the field.

    Args:
        spec: the task's (or suite's) name, or its file.
        field: the offending key, dotted (``params.set_force_n``).
        reason: what is wrong, with the allowed range.
    """

    def __init__(self, spec: str, field: str, reason: str) -> None:
        self.spec = spec
        super().__init__(f"{spec}: {field}", reason)


class KinematicsError(GLBenchError, ValueError):
    """A pose has no solution: a loop cannot close, or an inverse-kinematics equation
    has a negative discriminant (e.g. Eq. 12 with rho2^2 < rho3^2 - rho1^2).
    """


class SingularConfigurationError(GLBenchError, ValueError):
    """A matrix that must be inverted is singular: the Jacobian J with a zero contact
    arm k_i on a phalanx in contact, or a transmission coefficient at a toggle.
    """


class AssetError(GLBenchError):
    """A generated asset (URDF, mesh, sidecar) is missing, stale or malformed."""


class InvalidSimulation(GLBenchError):
    """The physics broke (NaN, a loop constraint torn open, deep penetration, a body
    thrown out of the scene): the trial ends as *invalid* instead of returning numbers.

    Args:
        reason: a short machine-readable name (``nan``, ``loop_drift``, ``penetration``,
            ``left_scene``, ``drive_force``, ``locked_load``, ``unreachable_pose``).
        detail: what was seen, with the figure and the tolerance.
    """

    def __init__(self, reason: str, detail: str) -> None:
        self.reason = reason
        self.detail = detail
        super().__init__(f"invalid simulation ({reason}): {detail}")
