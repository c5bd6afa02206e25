"""Task kinds: what a task's parameters mean, the points they expand into for an entry,
and how one trial is run and scored (:mod:`glbench.bench.kinds.base`; one module per
kind). :data:`KINDS` is the registry (a plugin adds a kind with :func:`register_kind` or
the ``glbench.kinds`` entry-point group).
"""

from glbench.bench.kinds.base import Kind, TrialOutcome
from glbench.bench.kinds.max_force import MaxForce
from glbench.bench.kinds.mode_switch import ModeSwitch
from glbench.bench.kinds.pick_lift import PickLift
from glbench.bench.kinds.pullout import Pullout
from glbench.bench.kinds.ring import Ring
from glbench.bench.kinds.size_range import SizeRange
from glbench.bench.kinds.squeeze import Squeeze
from glbench.plugins import Registry

__all__ = [
    "KINDS",
    "Kind",
    "MaxForce",
    "ModeSwitch",
    "PickLift",
    "Pullout",
    "Ring",
    "SizeRange",
    "Squeeze",
    "TrialOutcome",
    "register_kind",
]

KINDS: Registry[Kind] = Registry("kinds", "kind")
"""The task kinds by name (built-ins, then plugins)."""
for _kind in (MaxForce(), ModeSwitch(), PickLift(), Pullout(), Ring(), SizeRange(), Squeeze()):
    KINDS.register(_kind.name, _kind)


def register_kind(kind: Kind, *, replace: bool = False) -> None:
    r"""Register ``kind`` under its name (a plugin's kind). A plugin kind may carry
    ``headlines`` (:class:`glbench.bench.leaderboard.Metric`\ s, its leaderboard columns),
    ``cost_s`` (a trial's rough wall time, for the runner's scheduling) and
    ``line_figures`` (the figure names a finished trial's terminal line shows).
    """
    KINDS.register(kind.name, kind, replace=replace)
