"""One trial of a suite: what it is (task, entry, point, repeat, its id and seed), how it
runs (in whichever process a backend puts it) and its rough cost, by which the runner
orders trials longest first.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

from glbench.bench.entries import parse_entry
from glbench.bench.kinds import KINDS
from glbench.bench.spec import TaskSpec

__all__ = [
    "COST",
    "MAX_FORCE_N",
    "TRACE_KEY",
    "VIDEO_KEY",
    "Trial",
    "finite_or_invalid",
    "non_finite",
    "run_trial",
    "trial_cost",
    "unphysical",
]

TRACE_KEY = "_trace"
"""The record key under which a traced trial's trace travels to the runner (Parquet
bytes; the runner writes it to ``traces/<trial_id>.parquet`` and logs the record without
it)."""
VIDEO_KEY = "_video"
"""The record key under which a filmed trial's GIF travels to the runner."""


@dataclass(frozen=True)
class Trial:
    """One trial: its identity, id and seed."""

    task: TaskSpec
    entry: str
    point: dict[str, Any]
    repeat: int
    trial_id: str
    seed: int

    def identity(self) -> dict[str, Any]:
        """What its log record says it is: id, task, task version, entry, point, repeat,
        seed (the record's other fields are what it measured).
        """
        return {
            "trial_id": self.trial_id, "task": self.task.name, "task_version": self.task.version,
            "entry": self.entry, "point": self.point, "repeat": self.repeat, "seed": self.seed,
        }  # fmt: skip


def run_trial(
    trial: Trial, fidelity: str = "transmission", *, traces: bool = False, video: bool = False
) -> dict[str, Any]:
    """Run one trial at ``fidelity``: its log record (what ``trials.jsonl`` holds). Any
    exception becomes the trial's recorded error. With ``traces``, the trial's control
    loops record its trace (:mod:`glbench.trials.trace`), and the record carries it as
    Parquet bytes under :data:`TRACE_KEY`; with ``video``, they film it
    (:mod:`glbench.trials.film`), and the record carries the GIF under :data:`VIDEO_KEY`.
    """
    from contextlib import nullcontext

    from glbench.trials.film import filming
    from glbench.trials.trace import recording

    start = time.perf_counter()
    outcome: str  # a kind's Outcome, or "error"
    with recording() if traces else nullcontext() as recorder, filming() if video else nullcontext() as film:
        try:
            entry = parse_entry(trial.entry)
            result = KINDS[trial.task.kind].run(trial.task.params, trial.point, trial.seed, fidelity, entry)
            outcome, figures, error = result.outcome, result.figures, None
        except Exception as exc:  # a trial that raises is recorded, and the run goes on
            outcome, figures, error = "error", {}, f"{type(exc).__name__}: {exc}"
    outcome, figures = finite_or_invalid(outcome, figures)
    record = {
        **trial.identity(),
        "outcome": outcome,
        "figures": figures,
        "error": error,
        "wall_s": time.perf_counter() - start,
    }
    if recorder is not None:
        facts = {**trial.identity(), "fidelity": fidelity, "kind": trial.task.kind, "outcome": outcome}
        record[TRACE_KEY] = recorder.parquet_bytes(facts)
    if film is not None and film.frames:
        record[VIDEO_KEY] = film.encode(".gif")
    return record


COST = {
    "pick-lift": 8.0,
    "pullout": 4.0,
    "size-range": 4.0,
    "max-force": 3.0,
    "ring": 3.0,
    "squeeze": 2.0,
    "mode-switch": 1.5,
}
"""Rough wall time of a GL-Robot trial of each kind [s] (a gripper's spec scales it:
:attr:`glbench.grippers.GripperSpec.cost_factor`): the pool takes the longest first, so
that no worker idles on the last long trial."""


def trial_cost(trial: Trial) -> float:
    """A trial's rough wall time [s] (:data:`COST` × its gripper's cost factor): the
    runner's order, longest first.
    """
    from glbench.grippers import gripper_spec

    kind = trial.task.kind
    base = COST[kind] if kind in COST else float(getattr(KINDS[kind], "cost_s", 1.0))
    return base * gripper_spec(trial.entry.split("/", 1)[0]).cost_factor


MAX_FORCE_N = 5.0e4
"""No force figure of a trial (a name ending ``_n``) exceeds 50 kN: that is five tonnes
on a hand's pads, 7.7 times the 6.53 kN that GL-Robot's self-locked structure carries at
its nut (:attr:`glbench.sim.rig.DriveForceCheck.structural_limit_n`) and 17 times the
3 kN at which the longest pull stops (``max-force``'s ``cap_n``). A figure beyond it is
no measurement: a broken simulation, or a forged log line."""


def finite_or_invalid(outcome: str, figures: dict[str, Any]) -> tuple[str, dict[str, Any]]:
    """A trial whose figures are all finite, and its forces within :data:`MAX_FORCE_N`,
    as it is; any other is ``invalid_simulation`` (a finite physics gives finite
    figures), without those figures and with a ``detail`` naming them.
    """
    bad = unphysical(figures)
    if not bad:
        return outcome, figures
    kept = {k: v for k, v in figures.items() if k not in bad}
    kept["detail"] = f"not finite or past {MAX_FORCE_N:g} N: {', '.join(f'{k} = {figures[k]}' for k in bad)} " + (
        f"(the trial was {outcome})"
    )
    return "invalid_simulation", kept


def non_finite(figures: dict[str, Any]) -> list[str]:
    """The names of ``figures`` that are NaN or infinite, sorted."""
    return sorted(k for k, v in figures.items() if isinstance(v, float) and not math.isfinite(v))


def unphysical(figures: dict[str, Any]) -> list[str]:
    """The names of ``figures`` that are not finite, or forces past :data:`MAX_FORCE_N`,
    sorted.
    """
    forces = [
        k
        for k, v in figures.items()
        if k.endswith("_n") and isinstance(v, int | float) and not isinstance(v, bool) and abs(v) > MAX_FORCE_N
    ]
    return sorted(set(non_finite(figures)) | set(forces))
