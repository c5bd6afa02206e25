"""The ``size-range`` kind."""

from __future__ import annotations

from typing import Any

from glbench.bench.entries import Entry
from glbench.bench.kinds.base import Param, TrialOutcome, check_params
from glbench.bench.kinds.pullout import PULL_PARAMS, family_angles, pull_trial

__all__ = ["SizeRange"]


class SizeRange:
    """The size range (section IV-B, Fig. 17): the thinnest object held in parallel mode
    and the largest enveloped. Each point grasps one object at ``set_force_n`` and pulls
    it axially to ``hold_n`` (a hold check: the object is held if it takes that load).
    Parallel: printed plates ``sizes_m`` thick (GL-Robot pinches them at the θ1 whose pad
    gap they fill; a baseline between its pads, up to its stroke). Enveloping (GL-Robot):
    the graded cylinders switching at ``cylinders_deg``.

    Parameters: :attr:`PARAMS` (``glbench describe size-range``).
    """

    name = "size-range"
    line_figures = ("size_m", "held_mode", "payload_n")
    """The figures a finished trial's terminal line shows."""

    PARAMS: tuple[Param, ...] = (
        Param("sizes_m", "numbers", "m", "the printed plates' thicknesses (parallel)", 0.001, 0.14),
        Param("cylinders_deg", "numbers", "deg", "the graded cylinders enveloped, by switch angle (may be empty)",
              30.0, 60.0, [], empty_ok=True),
        Param("set_force_n", "number", "N", "the grip force (GL-Robot's wrap needs 200 N; a gripper rated lower "
              "grips at its ceiling)", 5.0, 300.0, 200.0),
        Param("hold_n", "number", "N", "the axial load an object must take to count as held", 1.0, 100.0, 20.0),
        *PULL_PARAMS,
    )  # fmt: skip
    """The parameters, declared once."""

    def validate(self, task: str, params: dict[str, Any]) -> dict[str, Any]:
        """See :meth:`Kind.validate`."""
        out = check_params(task, params, self.PARAMS)
        if out["cylinders_deg"]:
            out["cylinders_deg"] = family_angles(task, "cylinders_deg", params["cylinders_deg"])
        return out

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
