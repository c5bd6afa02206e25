"""The HTML report of a run: one static, self-contained page (styles inline, plots as
``data:`` PNGs, no script, nothing fetched when it is viewed).

Sections, in order: GL-Robot's figures beside the paper's (:mod:`glbench.report.paper`);
the leaderboard split per task, each metric defined with its unit, with a legend of the
cell states (:data:`glbench.bench.leaderboard.CELL_STATES`); the paper's experiments as
reproduced (:mod:`glbench.report.plots`, and Fig. 6's current traces closed again by
:mod:`glbench.report.traces`); the run's provenance. A task kind that was not in the run
leaves its section out and the page says so.
"""

from __future__ import annotations

import base64
import html
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from glbench.errors import GLBenchError

__all__ = ["KIND_TITLES", "REPORT_NAME", "ReportPageError", "render_report", "write_html_report"]

REPORT_NAME = "report.html"
KIND_TITLES: dict[str, str] = {
    "mode-switch": "Mode switch: the critical θ1 (Table II, Figs. 6 and 9)",
    "squeeze": "Force precision on the force sensor (Tables III–IV, Fig. 11)",
    "pullout": "Payload: radial and axial pull-outs (Tables VI–VII, Fig. 12)",
    "max-force": "Maximum force per pose (Table V, Fig. 15)",
    "ring": "Force feedback on an elastic ring (Table VIII, Fig. 16)",
    "size-range": "Object-size range (Fig. 17)",
    "pick-lift": "Pick and lift with an arm",
}
"""The report's experiment sections, by task kind, in the paper's order (a plugin kind
gets a section titled by its name)."""

CSS = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 72em; padding: 0 1em; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: .2em; margin-top: 2em; }
table { border-collapse: collapse; margin: .6em 0 1em; font-size: .9em; }
th, td { border: 1px solid #ddd; padding: .25em .6em; text-align: left; vertical-align: top; }
th { background: #f3f3f3; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
.value { background: #fff; } .undefined { background: #f6f6f6; color: #555; }
.invalid { background: #fde7e7; color: #8b0000; } .not_run { background: #fff8e1; color: #7a5a00; }
.not_applicable { background: #eceff1; color: #607d8b; }
.legend { list-style: none; padding: 0; } .legend li { margin: .2em 0; }
.legend span { display: inline-block; min-width: 4em; padding: .1em .5em; margin-right: .6em; border: 1px solid #ddd; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: .85em; color: #444; } .note { color: #555; font-size: .9em; }
dl { font-size: .85em; } dt { font-weight: 600; } dd { margin: 0 0 .4em 1.2em; }
"""


class ReportPageError(GLBenchError):
    """A results folder that holds no report to draw."""


def _e(text: object) -> str:
    return html.escape(str(text), quote=True)


def _img(key: str, title: str, caption: str, data: bytes) -> str:
    src = "data:image/png;base64," + base64.b64encode(data).decode("ascii")
    return (
        f'<figure id="{_e(key)}"><img src="{src}" alt="{_e(title)}">'
        f"<figcaption><b>{_e(title)}.</b>{' ' + _e(caption) + '.' if caption else ''}</figcaption></figure>"
    )


Cell = str | tuple[str, str]
"""A table cell's HTML, or ``(class, html)``."""


def _table(head: Sequence[str], rows: Iterable[Sequence[Cell]], cls: str = "") -> str:
    """A table of already-escaped cells (a cell may carry its class: ``(class, html)``)."""
    out = [f'<table class="{cls}"><tr>' + "".join(f"<th>{h}</th>" for h in head) + "</tr>"]
    for row in rows:
        cells = []
        for cell in row:
            if isinstance(cell, tuple):
                cells.append(f'<td class="{cell[0]}">{cell[1]}</td>')
            else:
                cells.append(f"<td>{cell}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    return "\n".join(out) + "</table>"


def _number(value: float) -> str:
    return f"{value:.3g}" if abs(value) < 10 else f"{value:.1f}"


def _legend() -> str:
    from glbench.bench.leaderboard import CELL_STATES

    items = "".join(
        f'<li><span class="{state}">{_e(mark or "1.23")}</span>{_e(meaning)}</li>'
        for state, (mark, meaning) in CELL_STATES.items()
    )
    return (
        f'<p>Cells:</p><ul class="legend">{items}<li><span class="value">1.23 †</span>some of the task\'s trials '
        "ended as invalid simulations and are left out of the value</li></ul>"
    )


def _paper_section(view: Any) -> str:
    from glbench.report.paper import compare

    rows: list[list[Cell]] = []
    for row, ours in compare(view):
        unit = _e(row.unit) if row.unit else "–"
        if ours is None:
            cell: Cell = ("not_run", "not run")
            over = _e(f"no {row.needs} in this run")
        elif ours.value is None:
            cell, over = ("undefined", "—"), _e(ours.note)
        else:
            cell, over = ("value num", _number(ours.value)), _e(ours.note)
        rows.append([_e(row.label), unit, _e(row.paper), _e(row.source), cell, over])
    return (
        '<h2 id="paper">GL-Robot against the paper</h2>'
        "<p class=\"note\">The paper's figure as it states it, and glbench's from this run's trials (GL-Robot's "
        "sensing figures from its headline entry, its mechanical ones from its reference entry). "
        '"not run": this run holds no trial that gives the figure; "—": the trials ran and give none.</p>'
        + _table(["figure", "unit", "the paper", "where", "glbench", "over"], rows)
    )


def _leaderboard_section(report: Mapping[str, Any], source: str) -> str:
    from glbench.bench.leaderboard import build_leaderboard, cell_text, headlines

    board = build_leaderboard([(source, dict(report))])
    parts = ['<h2 id="leaderboard">Leaderboard, per task</h2>', _legend()]
    counts: dict[tuple[str, str], int] = {}
    for t in report["trials"]:
        counts[t["task"], t["entry"]] = counts.get((t["task"], t["entry"]), 0) + 1
    for task in sorted(board["tasks"]):
        kind = board["kinds"][task]
        cols = [c for c in board["columns"] if c["task"] == task]
        metrics = {m.key: m for m in headlines(kind)}
        head = [
            "entry",
            "trials",
            *(_e(metrics[c["metric"]].label) if c["metric"] in metrics else _e(c["label"]) for c in cols),
        ]
        rows: list[list[Cell]] = []
        for row in board["rows"]:
            cells: list[Any] = [f"<code>{_e(row['entry'])}</code>", str(counts.get((task, row["entry"]), 0))]
            for c in cols:
                key = f"{c['task']}.{c['metric']}"
                cells.append((row["status"][key], _e(cell_text(row, key, c["metric"]))))
            rows.append(cells)
        spec = next(t for t in report["tasks"] if t["name"] == task)
        parts.append(f'<h3 id="task-{_e(task)}">{_e(task)} <small>v{spec["version"]}, {_e(kind)}</small></h3>')
        if spec.get("description"):
            parts.append(f'<p class="note">{_e(spec["description"])}</p>')
        parts.append(_table(head, rows))
        parts.append(
            '<p class="note">trials: the task\'s trials of the entry in this run (its parameter points × repeats; '
            "a task gives an entry only the points its gripper can make).</p>"
        )
        if metrics:
            parts.append(
                "<dl>"
                + "".join(f"<dt>{_e(m.label)}</dt><dd>{_e(m.definition)}</dd>" for m in metrics.values())
                + "</dl>"
            )
    for table in board["tables"]:
        entries = table["entries"]
        rows = [[_e(r), *(_e(by.get(e, "—")) for e in entries)] for r, by in table["rows"].items()]
        parts.append(f'<h3>{_e(table["label"])}</h3><p class="note">{_e(table["definition"])}.</p>')
        parts.append(_table(["", *(f"<code>{_e(e)}</code>" for e in entries)], rows))
    return "\n".join(parts)


def _size_table(view: Any) -> str:
    from glbench.report.view import figure

    rows: list[list[Cell]] = []
    for t in sorted(view.trials("size-range"), key=lambda t: (t["entry"], figure(t, "size_m") or 0.0)):
        size = figure(t, "size_m")
        rows.append(
            [
                f"<code>{_e(t['entry'])}</code>",
                _e(t["point"].get("grasp", "")),
                ("num", "—" if size is None else f"{1e3 * size:.2f}"),
                _e(t["figures"].get("mode", "—")),
                _e(t["outcome"]),
            ]
        )
    return _table(["entry", "grasp", "size [mm]", "mode reached", "outcome"], rows)


def _experiments(view: Any, traces: Sequence[Any] | None, clips: Mapping[str, tuple[str, list[bytes]]]) -> str:
    from glbench.report.plots import PLOTS, draw_switch_traces, png

    parts = ['<h2 id="experiments">The paper\'s experiments, as this run reproduced them</h2>']
    absent = []
    kinds = list(KIND_TITLES) + sorted(k for k in view.kinds if k not in KIND_TITLES)
    for kind in kinds:
        if kind not in view.kinds:
            absent.append(kind)
            continue
        tasks = ", ".join(t.name for t in view.of_kind(kind))
        parts.append(f'<h3 id="kind-{_e(kind)}">{_e(KIND_TITLES.get(kind, kind))}</h3>')
        parts.append(f'<p class="note">Tasks: {_e(tasks)}.</p>')
        if kind == "mode-switch" and traces:
            parts.append(
                _img(
                    "fig6",
                    "Current while closing, parallel and enveloping (the paper's Fig. 6)",
                    "the driver's current while GL-Robot's headline entry closes in parallel mode and onto a "
                    "graded cylinder (the run's own traces where it stored them with --traces, a mode-switch "
                    "closing's ending once its switch was read; otherwise two closings simulated for this page "
                    "at the run's seed and fidelity, as each panel's title says); "
                    "shaded: the estimator's enveloping ticks",
                    png(draw_switch_traces(traces)),
                )
            )
        for spec in (p for p in PLOTS if p.kind == kind):
            fig = spec.draw(view)
            if fig is None:
                parts.append(f'<p class="note">{_e(spec.title)}: no trial of this run gives it.</p>')
            else:
                parts.append(_img(spec.key, spec.title, spec.caption, png(fig)))
        if kind == "size-range":
            parts.append(_size_table(view))
    if clips:
        parts.append('<h3 id="videos">The trials on film</h3>')
        parts.append(
            '<p class="note">Key frames of the first filmed trial of each gripper (the run\'s <code>--video</code> '
            "GIFs): the scene offscreen beside the driver's current and the estimated against the true grip "
            "force.</p>"
        )
        for gripper, (trial_id, frames) in clips.items():
            for i, frame in enumerate(frames):
                parts.append(_img(f"film-{gripper}-{i}", f"{gripper}, trial {trial_id}, frame {i + 1}", "", frame))
    if absent:
        parts.append(
            '<p class="note" id="absent">Not in this run, so left out: '
            + "; ".join(_e(KIND_TITLES[k]) for k in absent)
            + ".</p>"
        )
    return "\n".join(parts)


def _provenance(report: Mapping[str, Any]) -> str:
    machine = report.get("machine", {})
    tasks = ", ".join(f"{t['name']} v{t['version']}" for t in report["tasks"])
    rows = [
        ("suite", report["suite"]),
        ("seed", report["seed"]),
        ("fidelity", report["fidelity"]),
        ("glbench version", report["glbench_version"]),
        ("git commit", report.get("git_commit") or "not a checkout"),
        ("report schema", report["schema"]),
        ("tasks", tasks),
        ("entries", ", ".join(report["entries"])),
        ("MS-LSTM model (SHA-256)", report.get("model_sha256") or "—"),
        (
            "machine",
            f"{machine.get('platform', '?')}, Python {machine.get('python', '?')}, "
            f"{machine.get('cpu_count', '?')} CPUs",
        ),
        ("workers", report.get("workers", "?")),
        ("wall time", f"{float(report['wall_s']):.1f} s"),
        ("created (UTC)", report.get("created_utc", "?")),
    ]
    return '<h2 id="provenance">Provenance</h2>' + _table(["", ""], [[_e(k), _e(v)] for k, v in rows])


def render_report(
    report: Mapping[str, Any],
    *,
    source: str = "report.json",
    traces: Sequence[Any] | None = None,
    clips: Mapping[str, tuple[str, list[bytes]]] | None = None,
) -> str:
    """The page for ``report`` (a validated run report); ``traces`` are Fig. 6's closings
    (:mod:`glbench.report.traces`), drawn in the mode-switch section; ``clips`` are key
    frames (PNG) of a filmed trial per gripper (:func:`key_frames`).
    """
    from glbench.report.view import RunView

    view = RunView(report)
    n_trials = len(report["trials"])
    outcomes: dict[str, int] = {}
    for t in report["trials"]:
        outcomes[t["outcome"]] = outcomes.get(t["outcome"], 0) + 1
    summary = ", ".join(f"{k} {v}" for k, v in sorted(outcomes.items()))
    title = f"glbench report: {report['suite']}"
    body = [
        f"<h1>{_e(title)}</h1>",
        f"<p>{n_trials} trials of {len(report['tasks'])} task(s) × {len(report['entries'])} entries, seed "
        f"{_e(report['seed'])}, {_e(report['fidelity'])} fidelity, glbench {_e(report['glbench_version'])}: "
        f"{_e(summary)}.</p>",
        '<p class="note">Sections: <a href="#paper">GL-Robot against the paper</a> · '
        '<a href="#leaderboard">leaderboard per task</a> · <a href="#experiments">the experiments</a> · '
        '<a href="#provenance">provenance</a>.</p>',
        _paper_section(view),
        _leaderboard_section(report, source),
        _experiments(view, traces, clips or {}),
        _provenance(report),
    ]
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{_e(title)}</title><style>{CSS}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n"
    )


def report_path(results: str | os.PathLike[str]) -> Path:
    """The run report in ``results`` (a folder holding ``report.json``, or the file).

    Raises:
        ReportPageError: if there is none.
    """
    path = Path(results)
    if path.is_dir():
        path = path / "report.json"
    if not path.is_file():
        raise ReportPageError(f"{results}: holds no report.json (run `glbench run` or `glbench bench` first)")
    return path


KEY_FRAMES = 4
"""Key frames of a filmed trial in the report: its first, last and two between."""


def key_frames(videos: Path, report: Mapping[str, Any]) -> dict[str, tuple[str, list[bytes]]]:
    """Per gripper, the first trial of the report (in its order) filmed in ``videos``
    (``<trial_id>.gif``), with :data:`KEY_FRAMES` of its frames as PNG bytes.
    """
    if not videos.is_dir():
        return {}
    import imageio.v3 as iio

    out: dict[str, tuple[str, list[bytes]]] = {}
    for t in report["trials"]:
        gripper = t["entry"].split("/", 1)[0]
        path = videos / f"{t['trial_id']}.gif"
        if gripper in out or not path.is_file():
            continue
        frames = iio.imread(path, index=None)
        picks = sorted({round(i * (len(frames) - 1) / (KEY_FRAMES - 1)) for i in range(KEY_FRAMES)})
        out[gripper] = (t["trial_id"], [bytes(iio.imwrite("<bytes>", frames[i], extension=".png")) for i in picks])
    return out


def write_html_report(
    results: str | os.PathLike[str], out_dir: str | os.PathLike[str] | None = None, *, traces: bool = True
) -> Path:
    """Read the run report in ``results`` (a folder holding ``report.json``, or the file)
    and write :data:`REPORT_NAME` into ``out_dir`` (default: beside the report),
    atomically; with ``traces``, Fig. 6 draws the run's stored traces, or two closings
    simulated for it (:mod:`glbench.report.traces`).

    Raises:
        ReportPageError: if ``results`` holds no report.
        ReportError: if the report does not follow its schema.
    """
    from glbench.bench.report import load_report
    from glbench.io import write_atomic

    path = report_path(results)
    report = load_report(path)
    closings = None
    if traces:
        from glbench.report.traces import switch_traces, traces_from_run

        switch = next((t for t in report["tasks"] if t["kind"] == "mode-switch"), None)
        closings = traces_from_run(path.parent, report)
        if closings is None and switch is not None:
            closings = switch_traces(switch["params"], int(report["seed"]), str(report["fidelity"]))
    from glbench.bench.runner import VIDEOS_DIR

    clips = key_frames(path.parent / VIDEOS_DIR, report)
    page = render_report(report, source=str(path), traces=closings, clips=clips)
    out = Path(out_dir) if out_dir is not None else path.parent
    out.mkdir(parents=True, exist_ok=True)
    target = out / REPORT_NAME
    write_atomic(target, page)
    return target
