"""The leaderboard: one row per entry, one column per task and headline metric (units in
the headers), merged from one or more run reports — as ``leaderboard.json`` and a
Markdown table.

Reports are merged only if every task they share has the same version and spec: a
task whose protocol changed is a different experiment. A metric is computed over the
merged trials of a task and entry. Every cell has a status (:data:`CELL_STATES`): a
value, or why there is none — the task does not apply to the entry, it was not run, its
trials were all invalid simulations, or they ran and left nothing to measure.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from glbench import __version__
from glbench.errors import GLBenchError

__all__ = [
    "BREAKDOWNS",
    "CELL_STATES",
    "HEADLINES",
    "Breakdown",
    "CellStatus",
    "LeaderboardError",
    "breakdowns",
    "build_leaderboard",
    "cell_text",
    "headlines",
    "render_markdown",
    "write_leaderboard",
]

SCHEMA_ID = "glbench.leaderboard/1"


class LeaderboardError(GLBenchError):
    """Reports that cannot be merged."""


CellStatus = Literal["value", "undefined", "invalid", "not_run", "not_applicable"]
CELL_STATES: dict[CellStatus, tuple[str, str]] = {
    "value": ("", "the metric over the entry's valid trials of the task"),
    "undefined": ("—", "trials ran and are valid, but none gives the figure (e.g. no object held)"),
    "invalid": ("invalid", "every trial of the task ended as an invalid simulation"),
    "not_run": ("not run", "the task applies to the entry, but the merged reports hold none of its trials"),
    "not_applicable": ("n/a", "the task gives the entry no trials (e.g. a baseline cannot envelop)"),
}
"""Each cell status: how the Markdown table shows it, and what it means. A value whose
trials include invalid simulations (left out of it) is marked †."""


@dataclass(frozen=True)
class Metric:
    """A headline metric of a task kind.

    Attributes:
        key: short name.
        label: the column header, with its unit.
        compute: trials (of one task and entry) → value, or None if undefined.
        definition: what the figure is, in a sentence.
    """

    key: str
    label: str
    compute: Callable[[list[dict[str, Any]]], float | None]
    definition: str


def _rate(trials: list[dict[str, Any]]) -> float | None:
    return sum(t["outcome"] == "success" for t in trials) / len(trials) if trials else None


def _figure(name: str, how: str) -> Callable[[list[dict[str, Any]]], float | None]:
    def compute(trials: list[dict[str, Any]]) -> float | None:
        scored = ("success", "out_of_band") if how == "mean_abs_all" else ("success",)
        vals = [
            float(t["figures"][name])
            for t in trials
            if t["outcome"] in scored and isinstance(t["figures"].get(name), (int, float))
        ]
        if not vals:
            return None
        if how == "mean":
            return sum(vals) / len(vals)
        if how in ("mean_abs", "mean_abs_all"):
            return sum(abs(v) for v in vals) / len(vals)
        return max(abs(v) for v in vals)

    return compute


def _lift_rate(trials: list[dict[str, Any]]) -> float | None:
    expected = [t for t in trials if t["figures"].get("expected_to_lift") == "yes"]
    return sum(t["outcome"] == "success" for t in expected) / len(expected) if expected else None


def _max_in(trials: list[dict[str, Any]], direction: str) -> float | None:
    vals = [
        float(t["figures"]["max_force_n"])
        for t in trials
        if t["outcome"] == "success" and t["point"].get("direction") == direction
    ]
    return max(vals) if vals else None


def _size(mode: str | None, how: str) -> Callable[[list[dict[str, Any]]], float | None]:
    def compute(trials: list[dict[str, Any]]) -> float | None:
        sizes = [
            1e3 * float(t["figures"]["size_m"])
            for t in trials
            if t["outcome"] == "success" and (mode is None or t["figures"].get("held_mode") == mode)
        ]
        if not sizes:
            return None
        return min(sizes) if how == "min" else max(sizes)

    return compute


HEADLINES: dict[str, tuple[Metric, ...]] = {
    "pick-lift": (
        Metric(
            "lift_rate",
            "lifted [fraction]",
            _lift_rate,
            "of the objects that should lift, the share lifted (held point up 90 % of the lift, off the table, "
            "after hold and shake)",
        ),
    ),
    "pullout": (
        Metric(
            "success_rate", "held [fraction]", _rate, "the share of grasps that held the object once the fixture let go"
        ),
        Metric(
            "mean_payload",
            "mean payload [N]",
            _figure("payload_n", "mean"),
            "the dynamometer's largest reading before the slip (or its cap), over the held grasps",
        ),
        Metric(
            "mean_ratio",
            "mean payload/F_set [-]",
            _figure("payload_ratio", "mean"),
            "payload over the set force (the paper's Tables VI-VII: 0.497 radial, 0.621 axial, parallel mode)",
        ),
    ),
    "mode-switch": (
        Metric(
            "mean_model_dev",
            "mean |θ1 sim−model| [deg]",
            _figure("model_deviation_deg", "mean_abs"),
            "the simulated critical θ1 against the mechanism model's (the physics, not the estimator)",
        ),
        Metric(
            "mean_pred_err",
            "mean |θ1 predicted−sim| [deg]",
            _figure("prediction_error_deg", "mean_abs"),
            "the estimator's critical θ1 against the simulated one (the paper's Table II: within 0.7° at 60 rpm)",
        ),
        Metric(
            "max_pred_err",
            "max |θ1 predicted−sim| [deg]",
            _figure("prediction_error_deg", "max"),
            "the largest such error (the paper: 1.3°)",
        ),
    ),
    "max-force": (
        Metric(
            "max_normal",
            "max normal [N]",
            lambda ts: _max_in(ts, "normal"),
            "the force sensor's reading at the drive's full current, the best pose (Fig. 15, Table V)",
        ),
        Metric(
            "max_radial",
            "max radial [N]",
            lambda ts: _max_in(ts, "radial"),
            "the radial pull-out payload at full current (capped by the task)",
        ),
        Metric(
            "max_axial",
            "max axial [N]",
            lambda ts: _max_in(ts, "axial"),
            "the axial pull-out payload at full current (capped by the task)",
        ),
    ),
    "ring": (
        Metric(
            "success_rate", "in band [fraction]", _rate, "the share of squeezes whose ring deflection fell in its band"
        ),
        Metric(
            "mean_ring_dev",
            "mean |F_ring−F_set| [N]",
            _figure("ring_force_deviation_n", "mean_abs_all"),
            "the force the ring's deflection implies, against the set force",
        ),
    ),
    "size-range": (
        Metric(
            "thinnest_parallel",
            "thinnest held, parallel [mm]",
            _size("parallel", "min"),
            "the thinnest plate held in parallel mode (the paper: a 1.85 mm coin)",
        ),
        Metric(
            "largest_parallel",
            "largest held, parallel [mm]",
            _size("parallel", "max"),
            "the widest object held in parallel mode",
        ),
        Metric(
            "largest_enveloping",
            "largest held, enveloping [mm]",
            _size("enveloping", "max"),
            "the largest cylinder held enveloped (the paper: a 125 mm cube)",
        ),
    ),
    "squeeze": (
        Metric("success_rate", "held [fraction]", _rate, "the share of squeezes that pressed the sensor"),
        Metric(
            "mean_abs_dev",
            "mean |F−F_set| [N]",
            _figure("abs_deviation_n", "mean"),
            "the force sensor's reading against the set force (the paper's Table III: under 1.71 N)",
        ),
        Metric(
            "max_abs_dev",
            "max |F−F_set| [N]",
            _figure("abs_deviation_n", "max"),
            "the largest such deviation (the paper: 6.5 N)",
        ),
        Metric(
            "mean_rate",
            "mean |F−F_set|/F_set [%]",
            lambda ts: _pct(_figure("deviation_rate", "mean")(ts)),
            "the deviation as a share of the set force (the paper: 1.6 %; multi-point 2.15 %)",
        ),
        Metric(
            "mean_abs_est",
            "mean |F̂−F| [N]",
            _figure("estimate_error_n", "mean_abs"),
            "the estimator's force against the sensor's (the sensing error, whatever the controller did)",
        ),
    ),
}
"""The headline metrics of each task kind."""


@dataclass(frozen=True)
class Breakdown:
    """A table beside the leaderboard: a task's trials split into rows (an object, a group
    of objects), one column per entry.

    Attributes:
        key: short name.
        label: the table's title.
        definition: what a row and a cell are, in a sentence.
        rows: a trial → the rows it counts in (none, one or several).
        cell: the trials of one row and entry → the cell's text.
    """

    key: str
    label: str
    definition: str
    rows: Callable[[dict[str, Any]], list[str]]
    cell: Callable[[list[dict[str, Any]]], str]


def _lifted_of(trials: list[dict[str, Any]]) -> str:
    return f"{sum(t['outcome'] == 'success' for t in trials)}/{len(trials)}"


def _outcome(trials: list[dict[str, Any]]) -> str:
    return ", ".join("lifted" if t["outcome"] == "success" else str(t["outcome"]) for t in trials)


BREAKDOWNS: dict[str, tuple[Breakdown, ...]] = {
    "pick-lift": (
        Breakdown(
            "groups",
            "lifted per group",
            "objects lifted of those tried, per group of the pick-and-lift comparison (an object may be in "
            "several: `glbench.bench.kinds.pick_lift.GROUPS`); a grasp wider than a gripper opens counts as tried",
            lambda t: [g for g in str(t["figures"].get("groups", "")).split(",") if g],
            _lifted_of,
        ),
        Breakdown(
            "objects",
            "outcome per object",
            "each object and canonical grasp's outcome (`lifted`, or how it failed), per entry",
            lambda t: [f"{t['point']['object']} ({t['point']['grasp']})"],
            _outcome,
        ),
    ),
}
"""The tables beside the leaderboard, by task kind."""


def breakdowns(kind: str) -> tuple[Breakdown, ...]:
    """The tables of task kind ``kind`` (a plugin kind's from its ``breakdowns``
    attribute, none if it has none).
    """
    if kind in BREAKDOWNS:
        return BREAKDOWNS[kind]
    from glbench.bench.kinds import KINDS

    return tuple(getattr(KINDS[kind], "breakdowns", ())) if kind in KINDS else ()


def headlines(kind: str) -> tuple[Metric, ...]:
    """The leaderboard columns of task kind ``kind``: a built-in's from :data:`HEADLINES`,
    a plugin kind's from its ``headlines`` attribute (none if it has none, or the kind is
    unknown here).
    """
    if kind in HEADLINES:
        return HEADLINES[kind]
    from glbench.bench.kinds import KINDS

    return tuple(getattr(KINDS[kind], "headlines", ())) if kind in KINDS else ()


def _pct(v: float | None) -> float | None:
    return None if v is None else 100.0 * v


def build_leaderboard(reports: Sequence[tuple[str, dict[str, Any]]]) -> dict[str, Any]:
    """Merge ``(source, report)`` pairs into a leaderboard.

    Raises:
        LeaderboardError: if a task's version or spec differs between reports, a trial's
            task version differs from its report's task, a trial is in two reports (the
            same report given twice), or no report is given.
    """
    if not reports:
        raise LeaderboardError("no report to merge")
    specs: dict[str, dict[str, Any]] = {}
    spec_source: dict[str, str] = {}
    trials: dict[tuple[str, str], list[dict[str, Any]]] = {}
    trial_source: dict[str, str] = {}  # trial id → the report it came from
    entries: set[str] = set()
    for source, report in reports:
        versions = {task["name"]: task["version"] for task in report["tasks"]}
        for t in report["trials"]:
            if versions.get(t["task"]) != t["task_version"]:
                raise LeaderboardError(
                    f"{source}: trial {t['trial_id']} is of task {t['task']!r} v{t['task_version']}, but the "
                    f"report's task is {'v' + str(versions[t['task']]) if t['task'] in versions else 'absent'}"
                )
            if t["trial_id"] in trial_source:
                raise LeaderboardError(
                    f"trial {t['trial_id']} is in {trial_source[t['trial_id']]} and in {source}: the same report "
                    "given twice, or two runs of the same seed and fidelity; a trial is counted once"
                )
            trial_source[t["trial_id"]] = source
        for task in report["tasks"]:
            name = task["name"]
            if name in specs and specs[name] != task:
                what = "version" if specs[name]["version"] != task["version"] else "spec"
                raise LeaderboardError(
                    f"task {name!r}: {what} differs between {spec_source[name]} (v{specs[name]['version']}) "
                    f"and {source} (v{task['version']}); reports of different task versions are not merged"
                )
            specs[name] = task
            spec_source.setdefault(name, source)
        entries.update(report["entries"])
        for t in report["trials"]:
            trials.setdefault((t["task"], t["entry"]), []).append(t)
    columns = [
        {"task": name, "metric": m.key, "label": f"{name}: {m.label}"}
        for name in sorted(specs)
        for m in headlines(specs[name]["kind"])
    ]
    rows = []
    applies: dict[tuple[str, str], bool] = {}  # whether a task gives an entry trials
    for entry in sorted(entries):
        values: dict[str, float | None] = {}
        status: dict[str, CellStatus] = {}
        invalid: dict[str, int] = {}
        for col in columns:
            key = f"{col['task']}.{col['metric']}"
            ts = trials.get((col["task"], entry), [])
            metric = next(m for m in headlines(specs[col["task"]]["kind"]) if m.key == col["metric"])
            value = metric.compute(ts) if ts else None
            values[key] = None if value is None or not math.isfinite(value) else value
            bad = sum(t["outcome"] == "invalid_simulation" for t in ts)
            invalid[key] = bad
            if values[key] is not None:
                status[key] = "value"
            elif not ts:
                if (col["task"], entry) not in applies:
                    applies[col["task"], entry] = _applies(specs[col["task"]], entry)
                status[key] = "not_run" if applies[col["task"], entry] else "not_applicable"
            else:
                status[key] = "invalid" if bad == len(ts) else "undefined"
        n = sum(len(trials.get((name, entry), [])) for name in specs)
        rows.append({"entry": entry, "trials": n, "values": values, "status": status, "invalid_trials": invalid})
    tables = []
    for name in sorted(specs):
        for b in breakdowns(specs[name]["kind"]):
            cells: dict[str, dict[str, list[dict[str, Any]]]] = {}
            for entry in sorted(entries):
                for t in trials.get((name, entry), []):
                    for row in b.rows(t):
                        cells.setdefault(row, {}).setdefault(entry, []).append(t)
            if not cells:
                continue
            columns_b = sorted({e for by_entry in cells.values() for e in by_entry})
            tables.append(
                {
                    "task": name,
                    "key": b.key,
                    "label": f"{name}: {b.label}",
                    "definition": b.definition,
                    "entries": columns_b,
                    "rows": {
                        row: {e: b.cell(ts) for e, ts in sorted(by_entry.items())}
                        for row, by_entry in sorted(cells.items())
                    },
                }
            )
    return {
        "schema": SCHEMA_ID,
        "glbench_version": __version__,
        "reports": [
            {
                "source": source,
                "suite": r["suite"],
                "seed": r["seed"],
                "fidelity": r["fidelity"],
                "git_commit": r["git_commit"],
                "glbench_version": r["glbench_version"],
            }
            for source, r in reports
        ],
        "tasks": {name: specs[name]["version"] for name in sorted(specs)},
        "kinds": {name: specs[name]["kind"] for name in sorted(specs)},
        "columns": columns,
        "rows": rows,
        "tables": tables,
    }


def _applies(task: dict[str, Any], entry: str) -> bool:
    """Whether ``task``'s kind gives ``entry`` any trial (an entry or kind this glbench
    does not know is taken to apply).
    """
    from glbench.bench.entries import parse_entry
    from glbench.bench.kinds import KINDS

    kind = KINDS.get(task["kind"]) if task["kind"] in KINDS else None
    try:
        parsed = parse_entry(entry)
    except GLBenchError:
        return True
    return kind is None or bool(kind.points(task["params"], parsed))


def cell_text(row: dict[str, Any], key: str, metric: str) -> str:
    """How a leaderboard row's cell ``key`` reads: its value, or its state's mark (:data:`CELL_STATES`)."""
    status: CellStatus = row["status"][key]
    value = row["values"][key]
    if status != "value" or value is None:
        return CELL_STATES[status][0]
    text = f"{value:.2f}" if metric in ("success_rate", "lift_rate", "mean_ratio") else f"{value:.1f}"
    return text + (" †" if row["invalid_trials"][key] else "")


def render_markdown(board: dict[str, Any]) -> str:
    """The leaderboard as a Markdown table (one row per entry)."""
    cols = board["columns"]
    head = ["entry", "trials", *(c["label"].replace("|", "\\|") for c in cols)]
    lines = [
        "| " + " | ".join(head) + " |",
        "|" + "|".join(["---"] * 2 + ["---:"] * len(cols)) + "|",
    ]
    for row in board["rows"]:
        cells = [cell_text(row, f"{c['task']}.{c['metric']}", c["metric"]) for c in cols]
        lines.append("| " + " | ".join([f"`{row['entry']}`", str(row["trials"]), *cells]) + " |")
    kinds = board.get("kinds", {})
    defined: dict[str, str] = {}
    for c in cols:
        metric = next((m for m in headlines(kinds.get(c["task"], "")) if m.key == c["metric"]), None)
        if metric is not None:
            defined.setdefault(metric.label, metric.definition)
    legend = [f"- `{mark}`: {meaning}" for mark, meaning in (v for k, v in CELL_STATES.items() if k != "value")]
    legend.append("- `†`: some of the task's trials ended as invalid simulations and are left out of the value.")
    extra: list[str] = []
    for table in board.get("tables", []):
        heads = [f"`{e}`" for e in table["entries"]]
        extra += [f"## {table['label']}", "", table["definition"] + ".", ""]
        extra += ["| | " + " | ".join(heads) + " |", "|---|" + "|".join(["---"] * len(heads)) + "|"]
        for row, by_entry in table["rows"].items():
            extra.append(f"| {row} | " + " | ".join(by_entry.get(e, "—") for e in table["entries"]) + " |")
        extra.append("")
    sources = ", ".join(f"{r['suite']} (seed {r['seed']}, {r['fidelity']})" for r in board["reports"])
    versions = ", ".join(f"{k} v{v}" for k, v in board["tasks"].items())
    return "\n".join(
        [
            "# glbench leaderboard",
            "",
            f"From: {sources}. Tasks: {versions}.",
            "",
            *lines,
            "",
            "`oracle` entries close on the force sensor's own reading: an upper bound, not a gripper's sensing.",
            "A set force outside a gripper's specified range counts as not held.",
            "",
            "Cells:",
            "",
            *legend,
            "",
            "Metrics:",
            "",
            *(f"- {label}: {text}." for label, text in defined.items()),
            "",
            *extra,
        ]
    )


def write_leaderboard(report_paths: Sequence[str | os.PathLike[str]], out_dir: str | os.PathLike[str]) -> list[Path]:
    """Merge the reports at ``report_paths`` and write ``leaderboard.json`` and
    ``leaderboard.md`` into ``out_dir`` (atomically; nothing if the merge fails).
    """
    from glbench.bench.report import load_report
    from glbench.io import dumps_json, write_atomic

    loaded = [(str(p), load_report(p)) for p in report_paths]
    board = build_leaderboard(loaded)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / "leaderboard.json", out / "leaderboard.md"]
    write_atomic(paths[0], dumps_json(board))
    write_atomic(paths[1], render_markdown(board))
    return paths
