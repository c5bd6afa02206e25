"""The ``pick-lift`` kind."""

from __future__ import annotations

from typing import Any

from glbench.bench.entries import Entry
from glbench.bench.kinds.base import TrialOutcome, err, integer, keys, number

__all__ = ["PickLift"]


class PickLift:
    """Pick every object of a category (or a list) from the table with the arm, lift it
    ``lift_m``, hold it ``hold_s``, then a short shake (DESIGN §9). One point per object
    and canonical grasp.

    Parameters: ``category`` (an object category) or ``objects`` (names); ``lift_m``
    (0.02–0.30 m, default 0.15); ``hold_s`` (0–10 s, default 3); ``shake_m`` (0–0.1 m,
    default 0.02: ± sideways; 0 for none) and ``shake_cycles`` (1–10, default 2); ``arm``
    (``ur5`` or ``panda``, default ``ur5``).
    """

    name = "pick-lift"

    def validate(self, task: str, params: dict[str, Any]) -> dict[str, Any]:
        """See :meth:`Kind.validate`."""
        from glbench.objects import object_set
        from glbench.objects.spec import CATEGORIES

        keys(task, params, {"category", "objects", "lift_m", "hold_s", "shake_m", "shake_cycles", "arm"})
        objs = object_set()
        if ("category" in params) == ("objects" in params):
            raise err(task, "objects", "give exactly one of 'category' and 'objects'")
        if "category" in params:
            if params["category"] not in CATEGORIES:
                raise err(task, "category", f"must be one of {', '.join(CATEGORIES)}, got {params['category']!r}")
            names = objs.names(params["category"])
        else:
            names = params["objects"]
            if not isinstance(names, list) or not names or not all(isinstance(n, str) for n in names):
                raise err(task, "objects", f"must be a non-empty list of object names, got {names!r}")
            for n in names:
                if n not in objs.names():
                    raise err(task, "objects", f"unknown object {n!r} (see `glbench list objects`)")
        from glbench.robots.arms import ARMS, DEFAULT_ARM

        arm = params.get("arm", DEFAULT_ARM)
        if arm not in ARMS:
            raise err(task, "arm", f"must be one of {', '.join(ARMS)}, got {arm!r}")
        out: dict[str, Any] = {
            "lift_m": number(task, "lift_m", params.get("lift_m", 0.15), 0.02, 0.30),
            "hold_s": number(task, "hold_s", params.get("hold_s", 3.0), 0.0, 10.0),
            "shake_m": number(task, "shake_m", params.get("shake_m", 0.02), 0.0, 0.1),
            "shake_cycles": integer(task, "shake_cycles", params.get("shake_cycles", 2), 1, 10),
            "arm": arm,
        }
        if "category" in params:
            out["category"] = params["category"]
        else:
            out["objects"] = list(names)
        return out

    CLOSES = (("model", "current-limit"), ("ms-lstm", "force-feedback"))
    """The (estimator, controller) pairs the pick closes with
    (:func:`glbench.trials.pick.run_pick`): the planner's current limit (the model's
    current for the plan's force at the planned width), or force feedback on ``ms-lstm``
    under that current; for a gripper that goes on the arm (:attr:`GripperSpec.on_arm`:
    baseline grippers are not mounted on the arm yet)."""

    def points(self, params: dict[str, Any], entry: Entry) -> list[dict[str, Any]]:
        """One point per object and canonical grasp (for the supported entry)."""
        from glbench.grippers import gripper_spec
        from glbench.objects import object_set

        if not gripper_spec(entry.gripper).on_arm or (entry.estimator, entry.controller) not in self.CLOSES:
            return []
        objs = object_set()
        names = objs.names(params["category"]) if "category" in params else params["objects"]
        return [{"object": n, "grasp": g.name} for n in names for g in objs.spec(n).grasps]

    def run(
        self, params: dict[str, Any], point: dict[str, Any], seed: int, fidelity: str, entry: Entry
    ) -> TrialOutcome:
        """One pick-and-lift (:func:`glbench.trials.pick.run_pick`)."""
        from glbench.objects import object_set
        from glbench.trials.pick import run_pick

        objs = object_set()
        spec = objs.spec(point["object"])
        expect = next(g.expect_lift for g in spec.grasps if g.name == point["grasp"])
        r = run_pick(
            point["object"],
            point["grasp"],
            objects=objs,
            arm=params["arm"],
            fidelity=fidelity,
            seed=seed,
            lift_m=params["lift_m"],
            hold_s=params["hold_s"],
            shake_m=params["shake_m"],
            shake_cycles=params["shake_cycles"],
            controller=entry.controller,
        )
        outcome = "success" if r.outcome == "lifted" else r.outcome
        figures: dict[str, float | str | None] = {
            "lifted_m": r.lifted_m,
            "peak_squeeze_n": r.peak_squeeze_n,
            "hold_squeeze_n": r.hold_squeeze_n,
            "mode": r.mode,
            "shake_excursion_m": r.shake_excursion_m,
            "rotation_rad": r.rotation_rad,
            "com_rise_m": r.com_rise_m,
            "tilt_rad": r.plan.tilt_rad,
            "distance_m": r.distance_m,
            "expected_to_lift": "yes" if expect else "no",
        }
        if r.detail:
            figures["detail"] = r.detail
        return TrialOutcome(outcome, figures)
