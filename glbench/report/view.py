"""A run report seen by task kind: which tasks ran, and their trials, filtered by entry,
grasp and outcome — what the paper comparison and the plots read.

The report's trials are plain JSON (``glbench.bench.report``); a trial's grasp is in its
point where the kind varies it (pull-out, size range) and in its task's parameters where
the task fixes it (squeeze).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

__all__ = ["HEADLINE_ENTRY", "RunView", "TaskRun", "TrialRecord", "figure"]

HEADLINE_ENTRY = "gl-robot/ms-lstm/force-feedback"
"""GL-Robot as the paper runs it: the MS-LSTM estimator closing the force loop."""

TrialRecord = dict[str, Any]
"""One trial record of a report (``report.schema.json``: ``trials`` items)."""


def figure(trial: TrialRecord, name: str) -> float | None:
    """TrialRecord figure ``name`` as a float, or None where the trial has none (or a text)."""
    value = trial["figures"].get(name)
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else None


@dataclass(frozen=True)
class TaskRun:
    """One task of a run: its spec and its trials."""

    name: str
    kind: str
    version: int
    params: Mapping[str, Any]
    trials: tuple[TrialRecord, ...]

    def grasp(self, trial: TrialRecord) -> str | None:
        """The grasp a trial of this task was made in (``parallel``, ``enveloping``), if stated."""
        grasp = trial["point"].get("grasp", self.params.get("grasp"))
        return str(grasp) if grasp is not None else None


class RunView:
    """The tasks and trials of one run report, by kind."""

    def __init__(self, report: Mapping[str, Any]) -> None:
        self.report = report
        by_task: dict[str, list[TrialRecord]] = {}
        for t in report["trials"]:
            by_task.setdefault(t["task"], []).append(t)
        self.tasks = tuple(
            TaskRun(t["name"], t["kind"], int(t["version"]), t["params"], tuple(by_task.get(t["name"], ())))
            for t in report["tasks"]
        )

    @property
    def kinds(self) -> set[str]:
        """The task kinds in the run."""
        return {t.kind for t in self.tasks}

    def of_kind(self, kind: str) -> list[TaskRun]:
        """The run's tasks of ``kind``, in the report's order."""
        return [t for t in self.tasks if t.kind == kind]

    def trials(
        self,
        kind: str,
        *,
        entry: str | Callable[[str], bool] | None = None,
        grasp: str | None = None,
        outcomes: Sequence[str] | None = None,
        where: Callable[[TrialRecord], bool] | None = None,
    ) -> list[TrialRecord]:
        """Trials of the run's tasks of ``kind``: of ``entry`` (a name or a test on it), made
        in ``grasp``, ending in one of ``outcomes``, and passing ``where`` (each if given).
        """
        out = []
        for task in self.of_kind(kind):
            for t in task.trials:
                if isinstance(entry, str) and t["entry"] != entry:
                    continue
                if callable(entry) and not entry(t["entry"]):
                    continue
                if grasp is not None and task.grasp(t) != grasp:
                    continue
                if outcomes is not None and t["outcome"] not in outcomes:
                    continue
                if where is not None and not where(t):
                    continue
                out.append(t)
        return out
