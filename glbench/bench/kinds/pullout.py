"""The ``pullout`` kind, and the grasp-then-pull trial it shares with ``size-range`` and ``max-force``."""

from __future__ import annotations

from typing import Any

from glbench.bench.entries import Entry
from glbench.bench.kinds.base import TrialOutcome, err, force_out_of_range, keys, number, numbers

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
) -> tuple[str, dict[str, float | str | None]]:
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
    }
    if not r.touched:
        return "no_contact", figures
    if r.payload_n <= 0.0:
        return "not_held", figures
    figures.update(
        {"payload_n": r.payload_n, "payload_ratio": r.payload_n / set_force_n, "capped": "no" if r.slipped else "yes"}
    )
    return "success", figures


PULL_KEYS = {"speed_rpm", "enveloping_speed_rpm", "baseline_speed_m_s", "grasp_s", "rate_m_s"}


def pull_common(task: str, params: dict[str, Any]) -> dict[str, Any]:
    """The pull parameters the grasp-then-pull kinds share (:data:`PULL_KEYS`), checked."""
    return {
        "speed_rpm": number(task, "speed_rpm", params.get("speed_rpm", 60.0), 10.0, 600.0),
        "enveloping_speed_rpm": number(
            task, "enveloping_speed_rpm", params.get("enveloping_speed_rpm", 300.0), 10.0, 1500.0
        ),
        "baseline_speed_m_s": number(task, "baseline_speed_m_s", params.get("baseline_speed_m_s", 0.02), 0.005, 0.15),
        "grasp_s": number(task, "grasp_s", params.get("grasp_s", 3.0), 0.5, 10.0),
        "rate_m_s": number(task, "rate_m_s", params.get("rate_m_s", 0.01), 0.001, 0.05),
    }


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

    Parameters: ``grasp``, ``direction`` (list of radial/axial), ``theta1_deg`` (list),
    ``set_force_n`` (list, 5–300 N), ``baseline_gap_m`` (list, 0.01–0.08 m, default
    [0.05]), ``cap_n`` (10–1000 N, default 300: the paper stopped at 250 N to spare the
    gripper), ``speed_rpm`` (default 60), ``enveloping_speed_rpm`` (default 300),
    ``baseline_speed_m_s`` (default 0.02), ``grasp_s`` (0.5–10, default 3), ``rate_m_s``
    (0.001–0.05, default 0.01).
    """

    name = "pullout"

    def validate(self, task: str, params: dict[str, Any]) -> dict[str, Any]:
        """See :meth:`Kind.validate`."""
        keys(task, params, {"grasp", "direction", "theta1_deg", "set_force_n", "baseline_gap_m", "cap_n"} | PULL_KEYS)
        for key in ("grasp", "direction", "theta1_deg", "set_force_n"):
            if key not in params:
                raise err(task, key, "missing")
        if params["grasp"] not in ("parallel", "enveloping"):
            raise err(task, "grasp", f"must be 'parallel' or 'enveloping', got {params['grasp']!r}")
        directions = params["direction"]
        if not isinstance(directions, list) or not directions or not set(directions) <= {"radial", "axial"}:
            raise err(task, "direction", f"must be a non-empty list of 'radial' and 'axial', got {directions!r}")
        if params["grasp"] == "enveloping":
            angles = family_angles(task, "theta1_deg", params["theta1_deg"])
        else:
            angles = numbers(task, "theta1_deg", params["theta1_deg"], 30.0, 89.0)
        return {
            "grasp": params["grasp"],
            "direction": list(directions),
            "theta1_deg": angles,
            "set_force_n": numbers(task, "set_force_n", params["set_force_n"], 5.0, 300.0),
            "baseline_gap_m": numbers(task, "baseline_gap_m", params.get("baseline_gap_m", [0.05]), 0.01, 0.08),
            "cap_n": number(task, "cap_n", params.get("cap_n", 300.0), 10.0, 1000.0),
            **pull_common(task, params),
        }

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
