"""What every task kind shares: the :class:`Kind` interface, :class:`TrialOutcome`, and
the checks of a task's parameters (each names the task and the field, with the range).

Each kind validates its own ``params`` (unknown keys rejected, ranges stated), expands
them into parameter points for an entry (plain dicts, the trial's identity together with
the task, the entry and the repeat; none if the kind does not run that entry), and runs
one trial at a point with a seed, returning an outcome and its figures (from ground
truth). Outcomes: ``success`` or a named failure (``arm_overload``, ``no_contact``,
``slipped_in_lift``, ``dropped_in_hold``, ``dropped_in_shake``, ``crushed``,
``out_of_range``, ``not_held``, ``out_of_band``, ``invalid_simulation``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol

from glbench.bench.entries import Entry
from glbench.errors import TaskSpecError

__all__ = ["Kind", "TrialOutcome", "err", "force_out_of_range", "integer", "keys", "number", "numbers"]


@dataclass(frozen=True)
class TrialOutcome:
    """What one trial measured: its outcome and its figures (SI units, named with them)."""

    outcome: str
    figures: dict[str, float | str | None]


class Kind(Protocol):
    """A task kind."""

    name: str

    def validate(self, task: str, params: dict[str, Any]) -> dict[str, Any]:
        """``params`` checked, with defaults filled in; raises TaskSpecError."""
        ...

    def points(self, params: dict[str, Any], entry: Entry) -> list[dict[str, Any]]:
        """The parameter points the task expands into for ``entry`` (none: the kind
        does not run that entry).
        """
        ...

    def run(
        self, params: dict[str, Any], point: dict[str, Any], seed: int, fidelity: str, entry: Entry
    ) -> TrialOutcome:
        """One trial of ``entry`` at ``point``."""
        ...


def err(task: str, key: str, reason: str) -> Exception:
    """A :class:`~glbench.errors.TaskSpecError` naming ``params.<key>`` of ``task``."""
    return TaskSpecError(task, f"params.{key}", reason)


def number(task: str, key: str, value: Any, lo: float, hi: float) -> float:
    """``value`` as a float in [lo, hi]."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise err(task, key, f"must be a number in [{lo:g}, {hi:g}], got {value!r}")
    if not lo <= value <= hi:
        raise err(task, key, f"must be in [{lo:g}, {hi:g}], got {value!r}")
    return float(value)


def integer(task: str, key: str, value: Any, lo: int, hi: int) -> int:
    """``value`` as an integer in [lo, hi]."""
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise err(task, key, f"must be an integer in [{lo}, {hi}], got {value!r}")
    return value


def numbers(task: str, key: str, value: Any, lo: float, hi: float) -> list[float]:
    """``value`` as a non-empty list of floats in [lo, hi]."""
    if not isinstance(value, list) or not value:
        raise err(task, key, f"must be a non-empty list of numbers in [{lo:g}, {hi:g}], got {value!r}")
    return [number(task, key, v, lo, hi) for v in value]


def keys(task: str, params: dict[str, Any], allowed: set[str]) -> None:
    """Reject keys of ``params`` outside ``allowed``."""
    for key in sorted(set(params) - allowed):
        raise err(task, key, f"unknown parameter (allowed: {', '.join(sorted(allowed))})")


def force_out_of_range(entry: Entry, force_n: float) -> TrialOutcome | None:
    """The ``out_of_range`` outcome if ``force_n`` is outside the gripper's specified
    grip force range, else None.
    """
    from glbench.grippers import gripper_spec

    lo, hi = gripper_spec(entry.gripper).grip_force_range_n
    if lo <= force_n <= hi:
        return None
    return TrialOutcome("out_of_range", {"set_force_n": force_n, "detail": f"specified for {lo:g}-{hi:g} N"})
