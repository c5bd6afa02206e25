"""The paper's figures beside a run's, row by row (:data:`PAPER_ROWS`).

Each row states the paper's figure as the paper gives it (a bound, a mean, a range) with
its table or figure, and computes glbench's from a run's trials: GL-Robot's sensing
figures from the headline entry (:data:`~glbench.report.view.HEADLINE_ENTRY`), its
mechanical figures (maximum force, size range) from its reference entry, and the ratios
against the Robotiq 2F-85-like baseline from both grippers' reference entries. A row whose
task is not in the run says so; a row whose trials ran but give no figure says why.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from glbench.bench.entries import reference_entry
from glbench.report.view import HEADLINE_ENTRY, RunView, figure

__all__ = ["GLROBOT", "PAPER_ROWS", "ROBOTIQ_LIKE", "Ours", "PaperRow", "compare"]

GLROBOT = "gl-robot"
ROBOTIQ_LIKE = "robotiq-2f85-like"
"""The baseline the paper compares GL-Robot with (its Table IX: the Robotiq 2F-85)."""


@dataclass(frozen=True)
class Ours:
    """glbench's figure for a row: the value (None where the trials give none), how many
    trials it is over, and what it is over or why there is none.
    """

    value: float | None
    n: int
    note: str


@dataclass(frozen=True)
class PaperRow:
    """One figure of the paper against the run's.

    Attributes:
        key: short name.
        label: what the figure is.
        unit: its unit (``""`` for a ratio).
        paper: the paper's figure, as it gives it.
        source: where the paper gives it.
        kind: the task kind whose trials give glbench's figure.
        needs: the trials that give it, in words (what a run without them lacks).
        ours: the run → glbench's figure, or None if the run holds no trial for it.
    """

    key: str
    label: str
    unit: str
    paper: str
    source: str
    kind: str
    needs: str
    ours: Callable[[RunView], Ours | None]


def _summary(values: list[float], n: int, what: str, how: str, none: str) -> Ours:
    if not values:
        return Ours(None, n, none.format(n=n))
    if how == "mean_abs":
        value = sum(abs(v) for v in values) / len(values)
    elif how == "max_abs":
        value = max(abs(v) for v in values)
    elif how == "mean":
        value = sum(values) / len(values)
    else:
        value = max(values)
    return Ours(value, len(values), f"{len(values)} of {n} trial(s): {what}")


def _switch(speeds: Callable[[float], bool], how: str, what: str) -> Callable[[RunView], Ours | None]:
    def ours(view: RunView) -> Ours | None:
        trials = view.trials(
            "mode-switch", entry=HEADLINE_ENTRY, where=lambda t: speeds(float(t["point"]["speed_rpm"]))
        )
        if not trials:
            return None
        values = [v for t in trials if (v := figure(t, "prediction_error_deg")) is not None]
        return _summary(
            values, len(trials), f"{what}; a closing whose switch went undetected gives none", how,
            "the estimator detected the switch in none of {n} closing(s)",
        )  # fmt: skip

    return ours


def _squeeze(grasp: str, name: str, how: str, scale: float = 1.0) -> Callable[[RunView], Ours | None]:
    def ours(view: RunView) -> Ours | None:
        trials = view.trials("squeeze", entry=HEADLINE_ENTRY, grasp=grasp)
        if not trials:
            return None
        values = [scale * v for t in trials if t["outcome"] == "success" and (v := figure(t, name)) is not None]
        return _summary(
            values, len(trials), f"the squeezes that pressed the sensor ({grasp})", how,
            "none of {n} squeeze(s) pressed the sensor",
        )  # fmt: skip

    return ours


def _pull(grasp: str, direction: str, name: str, how: str) -> Callable[[RunView], Ours | None]:
    def ours(view: RunView) -> Ours | None:
        trials = view.trials(
            "pullout", entry=HEADLINE_ENTRY, grasp=grasp, where=lambda t: t["point"].get("direction") == direction
        )
        if not trials:
            return None
        values = [v for t in trials if t["outcome"] == "success" and (v := figure(t, name)) is not None]
        return _summary(
            values, len(trials), f"the held {grasp} {direction} pull-outs", how, "none of {n} pull-out(s) held"
        )

    return ours


def _largest(view: RunView, gripper: str, direction: str) -> tuple[float | None, int] | None:
    trials = view.trials(
        "max-force", entry=reference_entry(gripper), where=lambda t: t["point"].get("direction") == direction
    )
    if not trials:
        return None
    values = [v for t in trials if t["outcome"] == "success" and (v := figure(t, "max_force_n")) is not None]
    return (max(values) if values else None), len(trials)


def _max(direction: str) -> Callable[[RunView], Ours | None]:
    def ours(view: RunView) -> Ours | None:
        got = _largest(view, GLROBOT, direction)
        if got is None:
            return None
        value, n = got
        return Ours(value, n, f"the largest of {n} pose(s), {reference_entry(GLROBOT)} at full current")

    return ours


def _against_robotiq(direction: str) -> Callable[[RunView], Ours | None]:
    def ours(view: RunView) -> Ours | None:
        ours_, theirs = _largest(view, GLROBOT, direction), _largest(view, ROBOTIQ_LIKE, direction)
        if ours_ is None or theirs is None:
            return None
        if ours_[0] is None or not theirs[0]:
            return Ours(None, ours_[1] + theirs[1], "a gripper's trials gave no maximum")
        return Ours(
            ours_[0] / theirs[0],
            ours_[1] + theirs[1],
            f"{ours_[0]:.0f} N / {theirs[0]:.0f} N, both grippers' reference entries",
        )

    return ours


def _size(mode: str, how: str) -> Callable[[RunView], Ours | None]:
    def ours(view: RunView) -> Ours | None:
        trials = view.trials("size-range", entry=reference_entry(GLROBOT))
        if not trials:
            return None
        sizes = [
            1e3 * v
            for t in trials
            if t["outcome"] == "success"
            and t["figures"].get("held_mode") == mode
            and (v := figure(t, "size_m")) is not None
        ]
        if not sizes:
            return Ours(None, len(trials), f"nothing of {len(trials)} object(s) held in {mode} mode")
        value = min(sizes) if how == "min" else max(sizes)
        return Ours(
            value, len(sizes), f"{len(sizes)} of {len(trials)} object(s) held {mode}, {reference_entry(GLROBOT)}"
        )

    return ours


def _robotiq_estimate(view: RunView) -> Ours | None:
    trials = view.trials("squeeze", entry=reference_entry(ROBOTIQ_LIKE))
    if not trials:
        return None
    values = [
        100.0 * abs(e) / m
        for t in trials
        if t["outcome"] == "success"
        and (e := figure(t, "estimate_error_n")) is not None
        and (m := figure(t, "measured_force_n"))
    ]
    return _summary(
        values,
        len(trials),
        "|F̂−F|/F of its estimate on the sensor",
        "mean",
        "none of {n} squeeze(s) pressed the sensor",
    )


_H = "by the headline entry"
_BOTH = "trials of both GL-Robot and the Robotiq-like baseline"
_AT_60 = _switch(lambda v: v == 60.0, "mean_abs", "closings at 60 rpm")
_MAX_AT_60 = _switch(lambda v: v == 60.0, "max_abs", "closings at 60 rpm")
_OVER = _switch(lambda v: 50.0 <= v <= 80.0, "mean_abs", "closings at 50–80 rpm")
_MAX_OVER = _switch(lambda v: 50.0 <= v <= 80.0, "max_abs", "closings at 50–80 rpm")

PAPER_ROWS: tuple[PaperRow, ...] = (
    PaperRow("switch_60_mean", "switch θ1 error at 60 rpm, mean |θ̂1−θ1|", "deg", "≤ 0.7", "Table II, Fig. 9",
             "mode-switch", f"mode-switch closing at 60 rpm {_H}", _AT_60),
    PaperRow("switch_60_max", "switch θ1 error at 60 rpm, max", "deg", "≤ 1.3", "Table II, Fig. 9",
             "mode-switch", f"mode-switch closing at 60 rpm {_H}", _MAX_AT_60),
    PaperRow("switch_speeds_mean", "switch θ1 error over 50–80 rpm, mean", "deg", "≤ 0.8", "Section IV-C",
             "mode-switch", f"mode-switch closing at 50–80 rpm {_H}", _OVER),
    PaperRow("switch_speeds_max", "switch θ1 error over 50–80 rpm, max", "deg", "≤ 1.1", "Section IV-C",
             "mode-switch", f"mode-switch closing at 50–80 rpm {_H}", _MAX_OVER),
    PaperRow("force_mean", "normal-force error, mean |F−F_set|", "N", "< 1.71", "Table III, Fig. 11",
             "squeeze", f"parallel squeeze {_H}", _squeeze("parallel", "abs_deviation_n", "mean")),
    PaperRow("force_max", "normal-force error, max |F−F_set|", "N", "< 6.5", "Table III, Fig. 11",
             "squeeze", f"parallel squeeze {_H}", _squeeze("parallel", "abs_deviation_n", "max")),
    PaperRow("force_rate", "normal-force error, mean |F−F_set|/F_set", "%", "1.6", "Table III",
             "squeeze", f"parallel squeeze {_H}", _squeeze("parallel", "deviation_rate", "mean", 100.0)),
    PaperRow("multi_mean", "multi-point error, mean |F−F_set|", "N", "< 2.9", "Table IV",
             "squeeze", f"enveloping squeeze {_H}", _squeeze("enveloping", "abs_deviation_n", "mean")),
    PaperRow("multi_rate", "multi-point error, mean |F−F_set|/F_set", "%", "< 2.15", "Table IV",
             "squeeze", f"enveloping squeeze {_H}", _squeeze("enveloping", "deviation_rate", "mean", 100.0)),
    PaperRow("radial_ratio", "parallel radial payload / F_set", "", "0.497", "Table VI, Fig. 12",
             "pullout", f"parallel radial pull-out {_H}", _pull("parallel", "radial", "payload_ratio", "mean")),
    PaperRow("axial_ratio", "parallel axial payload / F_set", "", "0.621", "Table VII, Fig. 12",
             "pullout", f"parallel axial pull-out {_H}", _pull("parallel", "axial", "payload_ratio", "mean")),
    PaperRow("env_axial_ratio", "enveloping axial payload / F_set", "", "0.966–1.222", "Section IV-D",
             "pullout", f"enveloping axial pull-out {_H}", _pull("enveloping", "axial", "payload_ratio", "mean")),
    PaperRow("env_radial", "enveloping radial payload, largest held", "N", "250 (the paper's cap)",
             "Section IV-D, Fig. 15", "pullout", f"enveloping radial pull-out {_H}",
             _pull("enveloping", "radial", "payload_n", "max")),
    PaperRow("max_normal", "maximum normal force, best pose", "N", "> 340", "Table V, Fig. 15",
             "max-force", "normal max-force trial of GL-Robot", _max("normal")),
    PaperRow("max_radial", "parallel radial payload, maximum", "N", "150", "Section IV-D",
             "max-force", "radial max-force trial of GL-Robot", _max("radial")),
    PaperRow("max_axial", "parallel axial payload, maximum", "N", "180", "Section IV-D",
             "max-force", "axial max-force trial of GL-Robot", _max("axial")),
    PaperRow("thinnest", "thinnest object held (parallel)", "mm", "1.85 (a coin)", "Section IV, Fig. 17",
             "size-range", "size-range trial of GL-Robot's reference entry", _size("parallel", "min")),
    PaperRow("largest", "largest object held (enveloping)", "mm", "125 (a cube)", "Section IV, Fig. 17",
             "size-range", "size-range trial of GL-Robot's reference entry", _size("enveloping", "max")),
    PaperRow("vs_robotiq_normal", "maximum normal force / Robotiq-like's", "", "> 1", "Table IX",
             "max-force", f"normal max-force {_BOTH}", _against_robotiq("normal")),
    PaperRow("vs_robotiq_radial", "maximum radial payload / Robotiq-like's", "", "7", "Table IX",
             "max-force", f"radial max-force {_BOTH}", _against_robotiq("radial")),
    PaperRow("vs_robotiq_axial", "maximum axial payload / Robotiq-like's", "", "5", "Table IX",
             "max-force", f"axial max-force {_BOTH}", _against_robotiq("axial")),
    PaperRow("robotiq_estimate", "Robotiq-like force estimate error, mean", "%", "≈ 10", "Section V",
             "squeeze", "squeeze by the Robotiq-like baseline's reference entry", _robotiq_estimate),
)  # fmt: skip
"""The paper's headline figures, in the order of its experiments."""


def compare(view: RunView) -> list[tuple[PaperRow, Ours | None]]:
    """Each row of :data:`PAPER_ROWS` with glbench's figure from ``view`` (None: not run)."""
    out = []
    for row in PAPER_ROWS:
        ours = row.ours(view)
        if ours is not None and ours.value is not None and not math.isfinite(ours.value):
            ours = Ours(None, ours.n, "the figure is not finite")
        out.append((row, ours))
    return out
