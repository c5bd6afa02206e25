"""The ``pick-lift`` kind."""

from __future__ import annotations

from typing import Any

from glbench.bench.entries import Entry
from glbench.bench.kinds.base import OPTIONAL, Outcome, Param, TrialOutcome, check_params, err

__all__ = ["PickLift"]


def _arm_names() -> list[str]:
    from glbench.robots.arms import ARMS

    return ARMS.names()


def _categories() -> tuple[str, ...]:
    from glbench.objects.spec import CATEGORIES

    return tuple(CATEGORIES)


class PickLift:
    """Pick every object of a category (or a list) from the table with the arm, lift it
    ``lift_m``, hold it ``hold_s``, then a short shake (DESIGN §9). One point per object
    and canonical grasp.

    Parameters: :attr:`PARAMS` (``glbench describe pick-lift``).
    """

    name = "pick-lift"

    PARAMS: tuple[Param, ...] = (
        Param("lift_m", "number", "m", "how high the arm lifts the object", 0.02, 0.30, 0.15),
        Param("hold_s", "number", "s", "how long it holds it up", 0.0, 10.0, 3.0),
        Param("shake_m", "number", "m", "the sideways shake's amplitude (0: none)", 0.0, 0.1, 0.02),
        Param("shake_cycles", "integer", "-", "the shake's cycles", 1, 10, 2),
        Param("arm", "choice", "", "the arm (`glbench list arms`)", default="ur5", choices=_arm_names),
        Param("category", "choice", "", "the object category picked (or give objects)", default=OPTIONAL,
              choices=_categories),
        Param("objects", "names", "", "the objects picked, by name (or give category)", default=OPTIONAL),
    )  # fmt: skip
    """The parameters, declared once."""

    def validate(self, task: str, params: dict[str, Any]) -> dict[str, Any]:
        """See :meth:`Kind.validate`."""
        from glbench.objects import object_set

        if ("category" in params) == ("objects" in params):
            raise err(task, "objects", "give exactly one of 'category' and 'objects'")
        out = check_params(task, params, self.PARAMS)
        known = object_set().names()
        for n in out.get("objects", []):
            if n not in known:
                raise err(task, "objects", f"unknown object {n!r} (see `glbench list objects`)")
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
        outcome: Outcome = "success" if r.outcome == "lifted" else r.outcome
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
