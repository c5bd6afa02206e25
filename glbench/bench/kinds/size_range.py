"""The ``size-range`` kind."""

from __future__ import annotations

from typing import Any

from glbench.bench.entries import Entry
from glbench.bench.kinds.base import TrialOutcome, err, keys, number, numbers
from glbench.bench.kinds.pullout import PULL_KEYS, family_angles, pull_common, pull_trial

__all__ = ["SizeRange"]


class SizeRange:
    """The size range (section IV-B, Fig. 17): the thinnest object held in parallel mode
    and the largest enveloped. Each point grasps one object at ``set_force_n`` and pulls
    it axially to ``hold_n`` (a hold check: the object is held if it takes that load).
    Parallel: printed plates ``sizes_m`` thick (GL-Robot pinches them at the θ1 whose pad
    gap they fill; a baseline between its pads, up to its stroke). Enveloping (GL-Robot):
    the graded cylinders switching at ``cylinders_deg``.

    Parameters: ``sizes_m`` (list, 0.001–0.14 m), ``cylinders_deg`` (list of the family's
    angles, may be empty), ``set_force_n`` (5–300, default 200: GL-Robot's enveloping
    wrap needs it; a gripper rated lower grips at its ceiling), ``hold_n`` (1–100 N,
    default 20), and the pull's ``speed_rpm``, ``enveloping_speed_rpm``,
    ``baseline_speed_m_s``, ``grasp_s``, ``rate_m_s``.
    """

    name = "size-range"

    def validate(self, task: str, params: dict[str, Any]) -> dict[str, Any]:
        """See :meth:`Kind.validate`."""
        keys(task, params, {"sizes_m", "cylinders_deg", "set_force_n", "hold_n"} | PULL_KEYS)
        if "sizes_m" not in params:
            raise err(task, "sizes_m", "missing")
        cylinders = params.get("cylinders_deg", [])
        return {
            "sizes_m": numbers(task, "sizes_m", params["sizes_m"], 0.001, 0.14),
            "cylinders_deg": family_angles(task, "cylinders_deg", cylinders) if cylinders else [],
            "set_force_n": number(task, "set_force_n", params.get("set_force_n", 200.0), 5.0, 300.0),
            "hold_n": number(task, "hold_n", params.get("hold_n", 20.0), 1.0, 100.0),
            **pull_common(task, params),
        }

    def points(self, params: dict[str, Any], entry: Entry) -> list[dict[str, Any]]:
        """Every plate that fits the gripper's stroke; GL-Robot also every cylinder."""
        from glbench.grippers import gripper_spec

        spec = gripper_spec(entry.gripper)
        pts = [{"grasp": "parallel", "size_m": w, "direction": "axial"} for w in params["sizes_m"] if w < spec.stroke_m]
        if "enveloping" in spec.grasps:
            pts += [{"grasp": "enveloping", "theta1_deg": t, "direction": "axial"} for t in params["cylinders_deg"]]
        return pts

    def run(
        self, params: dict[str, Any], point: dict[str, Any], seed: int, fidelity: str, entry: Entry
    ) -> TrialOutcome:
        """One grasp and hold check."""
        from glbench.grippers import gripper_spec
        from glbench.objects import object_set

        force = min(params["set_force_n"], gripper_spec(entry.gripper).grip_force_range_n[1])
        if point["grasp"] == "enveloping":
            size = object_set().spec(f"cylinder_switch_{round(point['theta1_deg'])}deg").size_m[0]
        else:
            size = point["size_m"]
        outcome, figures = pull_trial(entry, point, params, fidelity, seed, force, params["hold_n"])
        figures["size_m"] = size
        if outcome == "success":
            figures["held_mode"] = figures["mode"]
        return TrialOutcome(outcome, figures)
