"""The paper's experiments as a run reproduced them, drawn with matplotlib
(:data:`PLOTS`): each plot reads a run's trials of one task kind and returns a PNG, or
None where the run holds none of the trials it draws.

Figures are drawn on :class:`matplotlib.figure.Figure` (no pyplot state, no display) and
saved without a timestamp, so the same report draws the same bytes.
"""

from __future__ import annotations

import io
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from glbench.bench.entries import reference_entry
from glbench.report.paper import GLROBOT
from glbench.report.view import HEADLINE_ENTRY, RunView, figure

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from glbench.report.traces import SwitchTrace

__all__ = ["OUTCOME_COLOURS", "PLOTS", "Plot", "PlotSpec", "draw_switch_traces", "png"]

DPI = 100
WIDTH_IN = 6.4
HEIGHT_IN = 3.6

OUTCOME_COLOURS: dict[str, str] = {
    "success": "#2e7d32",
    "no_contact": "#9e9e9e",
    "too_wide": "#bdbdbd",
    "not_held": "#f9a825",
    "slipped_in_lift": "#ef6c00",
    "dropped_in_hold": "#d84315",
    "dropped_in_shake": "#bf360c",
    "crushed": "#6a1b9a",
    "arm_overload": "#1565c0",
    "out_of_range": "#90a4ae",
    "out_of_band": "#f9a825",
    "invalid_simulation": "#000000",
    "error": "#c62828",
}
"""A colour per outcome in the pick-lift grid (an unknown outcome is drawn in red)."""


@dataclass(frozen=True)
class Plot:
    """A drawn plot: its key, title, caption and PNG bytes."""

    key: str
    title: str
    caption: str
    png: bytes


@dataclass(frozen=True)
class PlotSpec:
    """A plot of the report.

    Attributes:
        key: short name (the image's id in the page).
        title: its title, with the paper's figure it reproduces.
        kind: the task kind whose trials it draws (its section of the report).
        caption: what is drawn, in a sentence.
        draw: the run → a figure, or None if the run holds nothing to draw.
    """

    key: str
    title: str
    kind: str
    caption: str
    draw: Callable[[RunView], Figure | None]


def _figure(height_in: float = HEIGHT_IN, width_in: float = WIDTH_IN) -> Figure:
    from matplotlib.figure import Figure

    return Figure(figsize=(width_in, height_in), dpi=DPI, layout="constrained")


def png(fig: Figure) -> bytes:
    """``fig`` as PNG bytes (no timestamp or software tag: the same figure, the same bytes)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue()


def _markers() -> Sequence[str]:
    return ("o", "s", "^", "D", "v", "P", "X", "*")


def _gl_force_feedback(entry: str) -> bool:
    return entry.startswith(f"{GLROBOT}/") and entry.endswith("/force-feedback")


def _reports_mode(entry: str) -> bool:
    from glbench.bench.entries import ESTIMATORS, parse_entry

    return bool(ESTIMATORS.get(parse_entry(entry).estimator).reports_mode)


def _switch_error(view: RunView) -> Figure | None:
    trials = view.trials(
        "mode-switch", entry=_reports_mode, where=lambda t: figure(t, "true_switch_theta1_deg") is not None
    )
    if not trials:
        return None
    fig = _figure()
    ax = fig.add_subplot()
    entries = sorted({t["entry"] for t in trials})
    speeds = sorted({float(t["point"]["speed_rpm"]) for t in trials})
    for i, entry in enumerate(entries):
        for j, speed in enumerate(speeds):
            pts = [
                (float(t["point"]["theta1_deg"]), figure(t, "prediction_error_deg"))
                for t in trials
                if t["entry"] == entry and float(t["point"]["speed_rpm"]) == speed
            ]
            hit = [(x, y) for x, y in pts if y is not None]
            if hit:
                ax.scatter(*zip(*hit, strict=True), marker=_markers()[j % 8], color=f"C{i}",
                           label=f"{entry}, {speed:g} rpm")  # fmt: skip
            missed = [x for x, y in pts if y is None]
            if missed:
                ax.scatter(missed, [0.0] * len(missed), marker="x", color=f"C{i}", s=60,
                           label=f"{entry}, {speed:g} rpm: switch not detected")  # fmt: skip
    for y in (0.7, -0.7):
        ax.axhline(y, color="0.4", ls="--", lw=0.8)
    ax.text(0.01, 0.93, "the paper: mean within ±0.7°", transform=ax.transAxes, fontsize=8, color="0.3")
    ax.set_xlabel("cylinder's switch angle θ1 [deg]")
    ax.set_ylabel("θ1 predicted − simulated [deg]")
    ax.legend(fontsize=7, loc="lower right")
    return fig


def _force_deviation(view: RunView) -> Figure | None:
    trials = view.trials("squeeze", grasp="parallel", entry=_gl_force_feedback, outcomes=("success",))
    if not trials:
        return None
    fig = _figure()
    ax = fig.add_subplot()
    entries = sorted({t["entry"] for t in trials})
    poses = sorted({float(t["point"]["theta1_deg"]) for t in trials if "theta1_deg" in t["point"]})
    for i, entry in enumerate(entries):
        for j, pose in enumerate(poses):
            pts = [
                (float(t["point"]["set_force_n"]), figure(t, "deviation_n"))
                for t in trials
                if t["entry"] == entry and float(t["point"].get("theta1_deg", -1.0)) == pose
            ]
            pts = [(x, y) for x, y in pts if y is not None]
            if pts:
                ax.scatter(*zip(*pts, strict=True), marker=_markers()[j % 8], color=f"C{i}",
                           label=f"{entry}, θ1 = {pose:g}°")  # fmt: skip
    for y in (1.71, -1.71):
        ax.axhline(y, color="0.4", ls="--", lw=0.8)
    ax.text(0.01, 0.93, "the paper: mean |F−F_set| < 1.71 N", transform=ax.transAxes, fontsize=8, color="0.3")
    ax.axhline(0.0, color="0.7", lw=0.6)
    ax.set_xlabel("set force F_set [N]")
    ax.set_ylabel("sensor F − F_set [N]")
    ax.legend(fontsize=7)
    return fig


def _payload(view: RunView) -> Figure | None:
    trials = view.trials("pullout", grasp="parallel", entry=HEADLINE_ENTRY, outcomes=("success",))
    if not trials:
        return None
    fig = _figure()
    ax = fig.add_subplot()
    paper = {"radial": 0.497, "axial": 0.621}
    top = max(float(t["point"]["set_force_n"]) for t in trials)
    for i, direction in enumerate(("radial", "axial")):
        pts = [
            (float(t["point"]["set_force_n"]), p)
            for t in trials
            if t["point"].get("direction") == direction and (p := figure(t, "payload_n")) is not None
        ]
        if not pts:
            continue
        xs, ys = zip(*pts, strict=True)
        ratio = sum(x * y for x, y in pts) / sum(x * x for x in xs)  # least squares through the origin
        ax.scatter(xs, ys, color=f"C{i}", label=f"{direction}: fit {ratio:.3f} × F_set")
        ax.plot([0.0, top], [0.0, ratio * top], color=f"C{i}", lw=1.0)
        ax.plot([0.0, top], [0.0, paper[direction] * top], color=f"C{i}", lw=1.0, ls="--",
                label=f"{direction}, the paper: {paper[direction]} × F_set")  # fmt: skip
    ax.set_xlabel("set force F_set [N]")
    ax.set_ylabel("payload [N]")
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    ax.legend(fontsize=7)
    return fig


def _max_force(view: RunView) -> Figure | None:
    trials = view.trials("max-force", outcomes=("success",))
    if not trials:
        return None
    fig = _figure()
    directions = [d for d in ("normal", "radial", "axial") if any(t["point"]["direction"] == d for t in trials)]
    axes = fig.subplots(1, len(directions), squeeze=False)[0]
    for ax, direction in zip(axes, directions, strict=True):
        bars: list[tuple[str, float]] = []
        for t in sorted(trials, key=lambda t: (t["entry"], sorted(t["point"].items()))):
            if t["point"]["direction"] != direction or (v := figure(t, "max_force_n")) is None:
                continue
            pose = (
                f"θ1 {t['point']['theta1_deg']:g}°"
                if "theta1_deg" in t["point"]
                else f"{1e3 * float(t['point']['size_m']):g} mm"
            )
            bars.append((f"{t['entry'].split('/')[0]}\n{pose}", v))
        ax.bar(range(len(bars)), [v for _, v in bars], color=[f"C{i % 10}" for i in range(len(bars))])
        many = len(bars) * len(directions) > 6
        ax.set_xticks(range(len(bars)), [b for b, _ in bars], fontsize=6 if many else 8, rotation=60 if many else 0)
        ax.set_title(direction, fontsize=9)
        ax.set_ylabel("force [N]")
    return fig


def _ring(view: RunView) -> Figure | None:
    trials = view.trials("ring", where=lambda t: figure(t, "deflection_m") is not None)
    if not trials:
        return None
    fig = _figure()
    ax = fig.add_subplot()
    entries = sorted({t["entry"] for t in trials})
    forces = sorted({float(t["point"]["set_force_n"]) for t in trials})
    width = 0.8 / len(entries)
    for i, entry in enumerate(entries):
        xs, ys = [], []
        for t in (t for t in trials if t["entry"] == entry):
            x = forces.index(float(t["point"]["set_force_n"])) + (i - (len(entries) - 1) / 2) * width
            lo, hi = figure(t, "band_low_m"), figure(t, "band_high_m")
            if lo is not None and hi is not None:
                ax.add_patch(_band(x, width, 1e3 * lo, 1e3 * hi))
            xs.append(x)
            ys.append(1e3 * (figure(t, "deflection_m") or 0.0))
        ax.scatter(xs, ys, color=f"C{i}", zorder=3, label=entry)
    ax.set_xticks(range(len(forces)), [f"{f:g} N" for f in forces])
    ax.set_xlim(-0.5, len(forces) - 0.5)
    ax.autoscale(axis="y")
    ax.set_xlabel("set force F_set (the entries side by side)")
    ax.set_ylabel("ring deflection [mm]")
    ax.legend(fontsize=7, title="grey: the band of the set force", title_fontsize=7)
    return fig


def _band(x: float, width: float, low_mm: float, high_mm: float) -> Any:
    from matplotlib.patches import Rectangle

    return Rectangle((x - 0.4 * width, low_mm), 0.8 * width, high_mm - low_mm, facecolor="0.85", edgecolor="0.6")


def _pick_grid(view: RunView) -> Figure | None:
    trials = view.trials("pick-lift")
    if not trials:
        return None
    objects = sorted({f"{t['point']['object']} ({t['point']['grasp']})" for t in trials})
    entries = sorted({t["entry"] for t in trials})
    cells: dict[tuple[str, str], list[str]] = {}
    for t in trials:
        cells.setdefault((f"{t['point']['object']} ({t['point']['grasp']})", t["entry"]), []).append(t["outcome"])
    fig = _figure(height_in=max(2.0, 0.35 * len(objects) + 1.6), width_in=max(WIDTH_IN, 1.6 * len(entries) + 2.6))
    ax = fig.add_subplot()
    for row, obj in enumerate(objects):
        for col, entry in enumerate(entries):
            outcomes = cells.get((obj, entry))
            if outcomes is None:
                ax.add_patch(_rect(col, row, "#ffffff"))
                ax.text(col, row, "not run", ha="center", va="center", fontsize=6, color="0.5")
                continue
            worst = next((o for o in outcomes if o != "success"), "success")
            ax.add_patch(_rect(col, row, OUTCOME_COLOURS.get(worst, "#c62828")))
            text = "lifted" if worst == "success" else worst.replace("_", " ")
            if len(outcomes) > 1:
                text = f"{outcomes.count('success')}/{len(outcomes)} lifted"
            ax.text(col, row, text, ha="center", va="center", fontsize=7,
                    color="white" if worst not in ("not_held", "out_of_band", "too_wide") else "black")  # fmt: skip
    ax.set_xlim(-0.5, len(entries) - 0.5)
    ax.set_ylim(len(objects) - 0.5, -0.5)
    ax.set_xticks(range(len(entries)), [e.replace("/", "/\n", 1) for e in entries], fontsize=6)
    ax.set_yticks(range(len(objects)), objects, fontsize=7)
    ax.tick_params(length=0)
    for side in ax.spines.values():
        side.set_visible(False)
    return fig


def _rect(col: int, row: int, colour: str) -> Any:
    from matplotlib.patches import Rectangle

    return Rectangle((col - 0.48, row - 0.46), 0.96, 0.92, facecolor=colour, edgecolor="0.8")


def draw_switch_traces(traces: Sequence[SwitchTrace]) -> Figure:
    """Fig. 6: the current of each closing, the estimator's enveloping ticks shaded, its
    detected switch and the true one marked.
    """
    fig = _figure(height_in=2.2 * len(traces) + 0.6)
    axes: list[Axes] = list(fig.subplots(len(traces), 1, squeeze=False, sharex=True)[:, 0])
    for ax, tr in zip(axes, traces, strict=True):
        ax.plot(tr.t_s, tr.current_a, lw=0.6, color="C0", label="driver current")
        top = max(tr.current_a) if tr.current_a else 1.0
        ax.fill_between(tr.t_s, 0.0, top, where=list(tr.enveloping), color="C1", alpha=0.15, step="post",
                        label="estimator: enveloping")  # fmt: skip
        if tr.true_switch_s is not None:
            ax.axvline(
                tr.true_switch_s,
                color="k",
                ls=":",
                lw=1.0,
                label="true switch (first proximal or intermediate contact)",
            )
        if tr.detected_s is not None:
            ax.axvline(tr.detected_s, color="C3", lw=1.0, label="detected switch")
        elif tr.true_switch_s is not None:
            ax.text(0.99, 0.05, "switch not detected", transform=ax.transAxes, ha="right", fontsize=8, color="C3")
        ax.set_title(tr.label, fontsize=8)
        ax.set_ylabel("current [A]")
        ax.legend(fontsize=7, loc="upper left")
    axes[-1].set_xlabel("time [s]")
    return fig


PLOTS: tuple[PlotSpec, ...] = (
    PlotSpec("fig9", "Switch-angle error per object and speed (the paper's Fig. 9)", "mode-switch",
             "each closing's predicted critical θ1 against the simulated one, per cylinder and speed; "
             "a cross at 0 is a switch the estimator did not detect", _switch_error),
    PlotSpec("fig11", "Force deviation per set force and θ1 (Fig. 11)", "squeeze",
             "the force sensor's reading against the set force, GL-Robot's force-feedback entries, parallel "
             "squeezes", _force_deviation),
    PlotSpec("fig12", "Payload against set force, with the fitted ratio (Fig. 12)", "pullout",
             f"parallel pull-outs held by {HEADLINE_ENTRY}; solid: least squares through the origin, dashed: "
             "the paper's ratio", _payload),
    PlotSpec("fig15", "Maximum force per pose (Fig. 15)", "max-force",
             f"each gripper's reference entry ({reference_entry(GLROBOT)} for GL-Robot) at full current, per pose "
             "and direction", _max_force),
    PlotSpec("fig16", "Ring deflection against its band (Fig. 16)", "ring",
             "each squeeze's ring deflection; grey: the band its set force allows", _ring),
    PlotSpec("pick", "Pick-and-lift outcomes per object and entry", "pick-lift",
             "each object and canonical grasp's outcome per entry, worst first where a cell holds several trials",
             _pick_grid),
)  # fmt: skip
"""The report's plots, in the order of the paper's experiments (Fig. 6 is drawn from
:func:`glbench.report.traces.switch_traces` with :func:`draw_switch_traces`)."""
