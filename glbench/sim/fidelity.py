"""Which GL-Robot class simulates a fidelity (:data:`glbench.sim.settings.FIDELITIES`)."""

from __future__ import annotations

from collections.abc import Callable

from glbench.sim.gl_robot import GLRobotBody, GLRobotLinkage
from glbench.sim.settings import settings_for
from glbench.sim.transmission import GLRobotTransmission

__all__ = ["robot_class"]


def robot_class(fidelity: str) -> Callable[..., GLRobotBody]:
    """The GL-Robot class of a fidelity.

    Raises:
        ParameterError: for an unknown fidelity.
    """
    settings_for(fidelity)  # validates the name
    return GLRobotLinkage if fidelity == "linkage" else GLRobotTransmission
