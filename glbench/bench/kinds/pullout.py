"""The ``pullout`` kind, and the grasp-then-pull trial it shares with ``size-range`` and ``max-force``."""

from __future__ import annotations

from typing import Any

from glbench.bench.entries import Entry
from glbench.bench.kinds.base import (
    Outcome,
    Param,
    TrialOutcome,
    check_params,
    err,
    force_out_of_range,
    numbers,
)

__all__ = ["PULL_KEYS", "Pullout", "family_angles", "pull_bench", "pull_common", "pull_trial"]


def pull_bench(entry: Entry, point: dict[str, Any], params: dict[str, Any], fidelity: str, seed: int) -> Any:
    """The pull bench of a point, from the entry's gripper: its block at the point's pose
    (θ1, or the gap a block or plate fills), or the graded cylinder it wraps.
    """
    from glbench.grippers import gripper

    g = gripper(entry.gripper)
    if point["grasp"] == "enveloping":
        return g.cylinder_bench(point["theta1_deg"], params["enveloping_speed_rpm"], fidelity, seed)
    pose: dict[str, float] = {k: point[k] for k in ("theta1_deg", "size_m") if k in point}
    return g.block_bench(pose, g.spec.speed(params), fidelity, seed)


def pull_trial(
    entry: Entry,
    point: dict[str, Any],
    params: dict[str, Any],
    fidelity: str,
    seed: int,
    set_force_n: float,
    cap_n: float,
) -> tuple[Outcome, dict[str, float | str | None]]:
    """Grasp and pull at ``set_force_n`` with the entry's estimator and controller: the
    outcome (``success``, ``no_contact`` if the grasp never pressed on the object,
    ``not_held`` if it let go once the fixture did, ``invalid_simulation``) and the
    figures.
    """
    from glbench.bench.entries import make_controller, make_estimator
    from glbench.errors import InvalidSimulation
    from glbench.trials.pull import run_pull

    bench = pull_bench(entry, point, params, fidelity, seed)
    try:
        estimator = make_estimator(entry, bench.squeeze.setup, bench.normal_force_n)
        controller = make_controller(entry, estimator, set_force_n, bench.squeeze.speed_rpm)
        r = run_pull(
            bench,
            estimator,
            controller,
            point["direction"],
            grasp_s=params["grasp_s"],
            rate_m_s=params["rate_m_s"],
            cap_n=cap_n,
        )
    except InvalidSimulation as exc:
        return "invalid_simulation", {"set_force_n": set_force_n, "detail": str(exc)}
    finally:
        bench.squeeze.rig.world.close()
    figures: dict[str, float | str | None] = {
        "set_force_n": set_force_n,
        "normal_force_n": r.normal_force_n,
        "estimated_force_n": r.estimated_force_n,
        "mode": r.mode,
        "grasp_time_s": r.grasp_time_s,
    }
    if not r.touched:
        return "no_contact", figures
    if r.payload_n <= 0.0:
        return "not_held", figures
    figures.update(
        {"payload_n": r.payload_n, "payload_ratio": r.payload_n / set_force_n, "capped": "no" if r.slipped else "yes"}
    )
    return "success", figures


PULL_PARAMS: tuple[Param, ...] = (
    Param("speed_rpm", "number", "rpm", "GL-Robot's closing speed (a parallel grasp)", 10.0, 600.0, 60.0),
    Param(
        "enveloping_speed_rpm", "number", "rpm", "GL-Robot's closing speed onto a graded cylinder", 10.0, 1500.0, 60.0
    ),
    Param("baseline_speed_m_s", "number", "m/s", "a baseline's closing speed (the gap's rate)", 0.005, 0.15, 0.02),
    Param(
        "grasp_s",
        "number",
        "s",
        "the longest the grasp closes before the fixture lets go (it lets go earlier once the drive has come to rest)",
        0.5,
        10.0,
        3.0,
    ),
    Param("rate_m_s", "number", "m/s", "the dynamometer carriage's pull rate", 0.001, 0.05, 0.01),
)
"""The pull parameters the grasp-then-pull kinds share."""
PULL_KEYS = {p.name for p in PULL_PARAMS}


def pull_common(task: str, params: dict[str, Any]) -> dict[str, Any]:
    """The pull parameters (:data:`PULL_PARAMS`) of ``params``, checked, defaults filled."""
    return check_params(task, {k: v for k, v in params.items() if k in PULL_KEYS}, PULL_PARAMS)


def family_angles(task: str, key: str, value: Any) -> list[float]:
    """``value`` as angles of the graded cylinders: the family (30°–60°, even) or the
    held-out ones (the odd angles between).
    """
    from glbench.objects.family import FAMILY_DEG, HELD_OUT_DEG

    angles = numbers(task, key, value, 30.0, 60.0)
    for a in angles:
        if a not in FAMILY_DEG and a not in HELD_OUT_DEG:
            raise err(
                task,
                key,
                f"must be angles of the graded cylinders (30-60 deg, whole degrees), got {a:g}",
            )
    return angles


class Pullout:
    """Radial and axial pull-out (Fig. 10-B, C; Tables VI–VII; Fig. 12): the entry grasps
    a test object at a set force, the actuator stays powered, and a dynamometer pulls the
    object radially (out of the hand) or axially (along the pads) at ``rate_m_s`` until it
    slips or the reading reaches ``cap_n``; the payload is the largest reading before the
    slip, and its ratio to the set force is the paper's figure. ``grasp = "parallel"``:
    GL-Robot pinches a printed block between its distal midpoints at ``theta1_deg``, a
    baseline between its pads at ``baseline_gap_m``. ``grasp = "enveloping"``: GL-Robot
    wraps the graded cylinder that switches at ``theta1_deg`` (baselines cannot envelop:
    no trials). An object the grasp does not hold once the fixture lets go is
    ``not_held``.

    Parameters: :attr:`PARAMS` (``glbench describe KIND``).
    """

    name = "pullout"
    line_figures = ("normal_force_n", "estimated_force_n", "payload_n", "payload_ratio")
    """The figures a finished trial's terminal line shows."""

    PARAMS: tuple[Param, ...] = (
        Param("grasp", "choice", "", "the grasp mode pulled from", choices=("parallel", "enveloping")),
        Param("direction", "choices", "", "the pull directions", choices=("radial", "axial")),
        Param(
            "theta1_deg", "numbers", "deg",
            "GL-Robot's poses (enveloping: the graded cylinders' switch angles, 30–60)", 30.0, 89.0,
        ),
        Param("set_force_n", "numbers", "N", "the set forces", 5.0, 300.0),
        Param("baseline_gap_m", "numbers", "m", "a baseline's block widths", 0.01, 0.08, [0.05]),
        Param("cap_n", "number", "N", "where the pull stops (the paper stopped at 250 N to spare the gripper)",
              10.0, 1000.0, 300.0),
        *PULL_PARAMS,
    )  # fmt: skip
    """The parameters, declared once."""

    def validate(self, task: str, params: dict[str, Any]) -> dict[str, Any]:
        """See :meth:`Kind.validate`."""
        out = check_params(task, params, self.PARAMS)
        if out["grasp"] == "enveloping":
            out["theta1_deg"] = family_angles(task, "theta1_deg", params["theta1_deg"])
        return out

    def points(self, params: dict[str, Any], entry: Entry) -> list[dict[str, Any]]:
        """Per pose (θ1, or gap as the gripper's spec poses it), set force and direction;
        enveloping only for a gripper that wraps.
        """
        from glbench.grippers import gripper_spec

        g, forces, dirs = params["grasp"], params["set_force_n"], params["direction"]
        spec = gripper_spec(entry.gripper)
        if g not in spec.grasps:
            return []
        if g == "enveloping" or spec.poses_by == "theta1":
            return [
                {"grasp": g, "theta1_deg": t, "set_force_n": f, "direction": d}
                for t in params["theta1_deg"]
                for f in forces
                for d in dirs
            ]
        return [
            {"grasp": g, "size_m": w, "set_force_n": f, "direction": d}
            for w in params["baseline_gap_m"]
            for f in forces
            for d in dirs
        ]

    def run(
        self, params: dict[str, Any], point: dict[str, Any], seed: int, fidelity: str, entry: Entry
    ) -> TrialOutcome:
        """One grasp and pull."""
        force = point["set_force_n"]
        refused = force_out_of_range(entry, force)
        if refused is not None:
            return refused
        outcome, figures = pull_trial(entry, point, params, fidelity, seed, force, params["cap_n"])
        return TrialOutcome(outcome, figures)
