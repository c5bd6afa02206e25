"""Tasks and suites as data (``tasks/*.toml``, ``tasks/suites/*.toml``).

A task spec names its kind (implemented in :mod:`glbench.bench.kinds`), its version,
its parameters and how many times each parameter point is repeated::

    name = "squeeze-parallel"
    version = 1
    kind = "squeeze"
    description = "..."
    repeats = 3

    [params]
    theta1_deg = [40.0, 50.0, 60.0]
    set_force_n = [50.0, 100.0]

Unknown keys are rejected at every level (the kind validates its own ``params``). A
suite lists tasks by name, with an optional repeat count that overrides the task's and
an optional list of the run's entries that alone run it, and optionally the entries that
run them (default :data:`glbench.bench.entries.DEFAULT_ENTRIES`; each task runs for the
entries its kind supports)::

    name = "quick"
    tasks = [
      { task = "squeeze-parallel", repeats = 1 },
      { task = "pick-lift-ycb", entries = ["gl-robot/model/current-limit"] },
    ]
    entries = ["gl-robot/model/current-limit", "parallel-jaw/current-linear/current-limit"]
"""

from __future__ import annotations

import dataclasses
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from glbench.data import data_dir
from glbench.errors import ParameterError, TaskSpecError

__all__ = [
    "TASKS_DIR",
    "SuiteSpec",
    "TaskSpec",
    "TaskSpecError",
    "load_suite",
    "load_task",
    "resolve",
    "suite_names",
    "task_names",
]

TASKS_DIR = data_dir("tasks")
"""The repository's task specs; suites live in its ``suites/`` folder."""

MAX_REPEATS = 1000


@dataclass(frozen=True)
class TaskSpec:
    """One task: a kind, its version and parameters, and the repeats per point.

    Attributes:
        name: the task's name (its file's stem).
        version: bumped whenever the protocol changes; reports of different versions
            are not merged.
        kind: the task kind (``pick-lift``, ``squeeze``, ...).
        params: the kind's parameters, validated and with defaults filled in.
        repeats: trials per parameter point.
        description: what the task reproduces.
        entries: the only entries of the run that run it (a suite's choice; empty: all).
    """

    name: str
    version: int
    kind: str
    params: dict[str, Any]
    repeats: int = 1
    description: str = ""
    entries: tuple[str, ...] = ()

    def runs_for(self, entries: tuple[str, ...]) -> tuple[str, ...]:
        """Which of the run's ``entries`` run this task."""
        return tuple(e for e in entries if not self.entries or e in self.entries)

    def to_dict(self) -> dict[str, Any]:
        """The spec as plain data (for the report)."""
        return {
            "name": self.name,
            "version": self.version,
            "kind": self.kind,
            "params": self.params,
            "repeats": self.repeats,
            "description": self.description,
            **({"entries": list(self.entries)} if self.entries else {}),
        }


@dataclass(frozen=True)
class SuiteSpec:
    """A named list of tasks with optional repeat overrides, and the entries that run
    them (each task runs for every entry its kind supports).
    """

    name: str
    tasks: tuple[TaskSpec, ...] = field(default_factory=tuple)
    description: str = ""
    entries: tuple[str, ...] = ()
    """``gripper/estimator/controller`` names; empty: the default entries."""

    @property
    def entry_names(self) -> tuple[str, ...]:
        """The entries, defaults filled in."""
        from glbench.bench.entries import DEFAULT_ENTRIES

        return self.entries or DEFAULT_ENTRIES


def parse_entries(label: str, value: Any, field_name: str = "entries") -> tuple[str, ...]:
    """A list of entry names, each checked."""
    from glbench.bench.entries import parse_entry

    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
        raise TaskSpecError(
            label, field_name, f"must be a non-empty list of 'gripper/estimator/controller', got {value!r}"
        )
    for i, name in enumerate(value):
        try:
            parse_entry(name)
        except ParameterError as exc:
            raise TaskSpecError(label, f"{field_name}[{i}]", exc.reason) from None
    if len(set(value)) != len(value):
        raise TaskSpecError(label, field_name, f"an entry is listed twice: {value}")
    return tuple(value)


def _read_toml(path: Path, label: str) -> dict[str, Any]:
    try:
        return tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise TaskSpecError(label, "file", f"not found: {path}") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise TaskSpecError(label, "file", f"not valid TOML ({exc})") from None


def _check_keys(label: str, data: dict[str, Any], allowed: set[str], required: set[str], prefix: str = "") -> None:
    for key in sorted(set(data) - allowed):
        raise TaskSpecError(label, prefix + key, f"unknown key (allowed: {', '.join(sorted(allowed))})")
    for key in sorted(required - set(data)):
        raise TaskSpecError(label, prefix + key, "missing")


def _repeats(label: str, value: Any, field_name: str = "repeats") -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= MAX_REPEATS:
        raise TaskSpecError(label, field_name, f"must be an integer in [1, {MAX_REPEATS}], got {value!r}")
    return value


def parse_task(data: dict[str, Any], label: str) -> TaskSpec:
    """Validate a task spec's data (read from ``label``)."""
    from glbench.bench.kinds import KINDS

    _check_keys(
        label, data, {"name", "version", "kind", "description", "repeats", "params"}, {"name", "version", "kind"}
    )
    name = data["name"]
    if not isinstance(name, str) or not name:
        raise TaskSpecError(label, "name", f"must be a non-empty string, got {name!r}")
    version = data["version"]
    if isinstance(version, bool) or not isinstance(version, int) or version < 1:
        raise TaskSpecError(name, "version", f"must be an integer >= 1, got {version!r}")
    kind = data["kind"]
    if kind not in KINDS:
        raise TaskSpecError(name, "kind", f"unknown kind {kind!r} (known: {', '.join(sorted(KINDS))})")
    params = data.get("params", {})
    if not isinstance(params, dict):
        raise TaskSpecError(name, "params", "must be a table")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise TaskSpecError(name, "description", "must be a string")
    checked = KINDS[kind].validate(name, params)
    return TaskSpec(name, version, kind, checked, _repeats(name, data.get("repeats", 1)), description)


def load_task(name_or_path: str, tasks_dir: Path = TASKS_DIR) -> TaskSpec:
    """The task called ``name_or_path`` in ``tasks_dir``, or read from a ``.toml`` path."""
    path = Path(name_or_path) if name_or_path.endswith(".toml") else tasks_dir / f"{name_or_path}.toml"
    if not path.is_file():
        known = ", ".join(task_names(tasks_dir))
        raise TaskSpecError(
            name_or_path, "task", f"no such task or suite (tasks: {known}; suites: {', '.join(suite_names(tasks_dir))})"
        )
    spec = parse_task(_read_toml(path, str(path)), str(path))
    if not name_or_path.endswith(".toml") and spec.name != path.stem:
        raise TaskSpecError(str(path), "name", f"must equal the file's name {path.stem!r}, got {spec.name!r}")
    return spec


def load_suite(name: str, tasks_dir: Path = TASKS_DIR) -> SuiteSpec:
    """The suite ``name`` from ``tasks_dir/suites``, its tasks loaded."""
    path = tasks_dir / "suites" / f"{name}.toml"
    data = _read_toml(path, name)
    _check_keys(name, data, {"name", "description", "tasks", "entries"}, {"name", "tasks"})
    if data["name"] != name:
        raise TaskSpecError(name, "name", f"must equal the file's name {name!r}, got {data['name']!r}")
    entries = data["tasks"]
    if not isinstance(entries, list) or not entries:
        raise TaskSpecError(name, "tasks", "must be a non-empty list of {task = NAME, repeats = N}")
    tasks = []
    for i, entry in enumerate(entries):
        if not isinstance(entry, dict):
            raise TaskSpecError(name, f"tasks[{i}]", "must be a table {task = NAME, repeats = N}")
        _check_keys(name, entry, {"task", "repeats", "entries"}, {"task"}, prefix=f"tasks[{i}].")
        task = load_task(str(entry["task"]), tasks_dir)
        if "repeats" in entry:
            task = dataclasses.replace(task, repeats=_repeats(name, entry["repeats"], f"tasks[{i}].repeats"))
        if "entries" in entry:
            task = dataclasses.replace(task, entries=parse_entries(name, entry["entries"], f"tasks[{i}].entries"))
        tasks.append(task)
    names = [t.name for t in tasks]
    if len(set(names)) != len(names):
        raise TaskSpecError(name, "tasks", f"a task is listed twice: {names}")
    chosen = parse_entries(name, data["entries"]) if "entries" in data else ()
    return SuiteSpec(name, tuple(tasks), str(data.get("description", "")), chosen)


def task_names(tasks_dir: Path = TASKS_DIR) -> list[str]:
    """The tasks in ``tasks_dir``."""
    return sorted(p.stem for p in tasks_dir.glob("*.toml"))


def suite_names(tasks_dir: Path = TASKS_DIR) -> list[str]:
    """The suites in ``tasks_dir/suites``."""
    return sorted(p.stem for p in (tasks_dir / "suites").glob("*.toml"))


def resolve(name: str, tasks_dir: Path = TASKS_DIR) -> SuiteSpec:
    """A suite by name, or a single task (by name or path) as a one-task suite."""
    if name in suite_names(tasks_dir):
        return load_suite(name, tasks_dir)
    task = load_task(name, tasks_dir)
    return SuiteSpec(task.name, (task,))
