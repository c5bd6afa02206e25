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
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Literal, Protocol

from glbench.bench.entries import Entry
from glbench.errors import TaskSpecError

__all__ = [
    "OPTIONAL",
    "OUTCOMES",
    "REQUIRED",
    "Kind",
    "Outcome",
    "Param",
    "ParamType",
    "TrialOutcome",
    "check_params",
    "describe_params",
    "err",
    "force_out_of_range",
    "integer",
    "keys",
    "number",
    "numbers",
]

Outcome = Literal[
    "success",
    "no_contact",
    "not_held",
    "out_of_range",
    "out_of_band",
    "crushed",
    "slipped_in_lift",
    "dropped_in_hold",
    "dropped_in_shake",
    "arm_overload",
    "too_wide",
    "invalid_simulation",
]
"""A trial's outcome: ``success`` or a named failure (the runner adds ``error`` for a
trial that raised)."""
OUTCOMES: tuple[Outcome, ...] = Outcome.__args__  # type: ignore[attr-defined]
"""Every outcome, in the order above."""


@dataclass(frozen=True)
class TrialOutcome:
    """What one trial measured: its outcome and its figures (SI units, named with them)."""

    outcome: Outcome
    figures: dict[str, float | str | None]


class Kind(Protocol):
    """A task kind. A kind states its parameters once, in ``PARAMS`` (a tuple of
    :class:`Param`; :func:`check_params` validates a task's params against them and
    ``glbench describe`` prints them).
    """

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


ParamType = Literal["number", "numbers", "integer", "choice", "choices", "names"]


class _Marker:
    def __init__(self, name: str) -> None:
        self.name = name

    def __repr__(self) -> str:
        return self.name


REQUIRED: Any = _Marker("required")
"""A parameter's default: the task must give it."""
OPTIONAL: Any = _Marker("optional")
"""A parameter's default: absent unless given (the kind decides what its absence means)."""


@dataclass(frozen=True)
class Param:
    """One parameter of a kind.

    Attributes:
        name: its key in a task's ``[params]``.
        type: ``number``, ``numbers`` (a non-empty list, or any list with ``empty_ok``),
            ``integer``, ``choice`` (one of ``choices``), ``choices`` (a non-empty list of
            them), ``names`` (a non-empty list of strings, checked by the kind).
        unit: its unit (``N``, ``m``, ``s``, ``rpm``, ``m/s``, ``deg``, ``-``; ``""`` for a
            name).
        description: what it sets, in a phrase.
        lo, hi: its range (numbers and integers).
        default: its value when absent, or :data:`REQUIRED` / :data:`OPTIONAL`.
        choices: the allowed values, or a callable giving them (a registry's names).
        empty_ok: a ``numbers`` list may be empty.
    """

    name: str
    type: ParamType
    unit: str
    description: str
    lo: float | None = None
    hi: float | None = None
    default: Any = REQUIRED
    choices: tuple[str, ...] | Callable[[], Sequence[str]] = ()
    empty_ok: bool = False

    def allowed(self) -> tuple[str, ...]:
        """The allowed values of a ``choice`` or ``choices`` parameter."""
        return tuple(self.choices() if callable(self.choices) else self.choices)

    def check(self, task: str, value: Any) -> Any:
        """``value`` checked and converted (floats, lists).

        Raises:
            TaskSpecError: naming ``params.<name>`` of ``task`` and the allowed range.
        """
        lo, hi = self.lo if self.lo is not None else -math.inf, self.hi if self.hi is not None else math.inf
        if self.type == "number":
            return number(task, self.name, value, lo, hi)
        if self.type == "integer":
            return integer(task, self.name, value, int(lo), int(hi))
        if self.type == "numbers":
            if self.empty_ok and value == []:
                return []
            return numbers(task, self.name, value, lo, hi)
        allowed = self.allowed()
        quoted = ", ".join(repr(a) for a in allowed)
        if self.type == "choice":
            if value not in allowed:
                raise err(task, self.name, f"must be one of {quoted}, got {value!r}")
            return value
        if self.type == "choices":
            if not isinstance(value, list) or not value or not all(isinstance(v, str) and v in allowed for v in value):
                raise err(task, self.name, f"must be a non-empty list of {quoted}, got {value!r}")
            return list(value)
        if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
            raise err(task, self.name, f"must be a non-empty list of names, got {value!r}")
        return list(value)

    def range_text(self) -> str:
        """The allowed values, as ``glbench describe`` prints them."""
        if self.type in ("choice", "choices"):
            text = " | ".join(self.allowed())
            return f"list of {text}" if self.type == "choices" else text
        if self.type == "names":
            return "list of names"
        span = f"{self.lo:g}–{self.hi:g}" if self.lo is not None and self.hi is not None else "any"
        return f"list in {span}" if self.type == "numbers" else span


def check_params(task: str, params: dict[str, Any], declared: Sequence[Param]) -> dict[str, Any]:
    """``params`` checked against ``declared``: unknown keys rejected, required ones
    present, each value in its range, defaults filled in (optional ones left out when
    absent).

    Raises:
        TaskSpecError: naming the first offending ``params.<key>`` of ``task``.
    """
    keys(task, params, {p.name for p in declared})
    for p in declared:
        if p.default is REQUIRED and p.name not in params:
            raise err(task, p.name, "missing")
    out: dict[str, Any] = {}
    for p in declared:
        if p.name in params:
            out[p.name] = p.check(task, params[p.name])
        elif p.default is not OPTIONAL:
            out[p.name] = p.check(task, p.default)
    return out


def describe_params(declared: Sequence[Param], values: dict[str, Any] | None = None) -> list[str]:
    """The parameters as a table's lines (name, unit, allowed values, default, what it
    sets); with ``values``, a task's value of each too.
    """
    header = ["parameter", "unit", "allowed", "default"] + (["task"] if values is not None else []) + ["what"]
    rows = [header]
    for p in declared:
        default = "required" if p.default is REQUIRED else "—" if p.default is OPTIONAL else _text(p.default)
        row = [p.name, p.unit or "—", p.range_text(), default]
        if values is not None:
            row.append(_text(values[p.name]) if p.name in values else "—")
        rows.append([*row, p.description])
    widths = [max(len(r[i]) for r in rows) for i in range(len(header) - 1)]
    return ["  ".join(c.ljust(w) for c, w in zip(r[:-1], widths, strict=True)) + "  " + r[-1] for r in rows]


def _text(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, list):
        return "[" + ", ".join(_text(v) for v in value) + "]"
    return str(value)
