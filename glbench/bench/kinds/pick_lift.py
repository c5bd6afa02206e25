"""The ``pick-lift`` kind."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from glbench.bench.entries import Entry
from glbench.bench.kinds.base import OPTIONAL, Outcome, Param, TrialOutcome, check_params, err

if TYPE_CHECKING:
    from glbench.objects.spec import ObjectSpec

__all__ = ["GROUPS", "Group", "PickLift"]


@dataclass(frozen=True)
class Group:
    """A group of objects the grippers are compared on (an object may be in several).

    Attributes:
        name: the group's name.
        description: what puts an object in it.
        holds: whether an object's spec is in it.
    """

    name: str
    description: str
    holds: Callable[[ObjectSpec], bool]


HEAVY_KG = 0.5
"""A heavy object weighs this or more: the mustard bottle (603 g), the hammer (665 g), the
power drill (895 g) and the paper's dumbbells."""
THIN_M = 0.010
"""A thin object's smallest extent is this or less: the coin (1.85 mm), the paper sheet,
the crisp."""
LARGE_M = 0.080
"""A large object is this wide or more every way: no baseline's stroke (80–85 mm) spans it
whichever way it is turned."""
GROUPS: tuple[Group, ...] = (
    Group("tools", "hand tools (tagged 'tool' in their specs)", lambda s: "tool" in s.tags),
    Group("fragile", "items with a break criterion", lambda s: s.fragile is not None),
    Group("heavy", f"{HEAVY_KG} kg or more", lambda s: s.mass_kg >= HEAVY_KG),
    Group("thin", f"smallest extent {1e3 * THIN_M:.0f} mm or less", lambda s: min(s.size_m) <= THIN_M),
    Group("large", f"{1e3 * LARGE_M:.0f} mm or more every way", lambda s: min(s.size_m) >= LARGE_M),
)
"""The groups of the pick-and-lift comparison (the leaderboard's per-group table)."""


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
    line_figures = ("lifted_m", "hold_squeeze_n", "mode")
    """The figures a finished trial's terminal line shows."""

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

    def points(self, params: dict[str, Any], entry: Entry) -> list[dict[str, Any]]:
        """One point per object and canonical grasp, for an entry whose gripper goes on
        the arm (:attr:`GripperSpec.on_arm`).
        """
        from glbench.grippers import gripper_spec
        from glbench.objects import object_set

        if not gripper_spec(entry.gripper).on_arm:
            return []
        objs = object_set()
        names = objs.names(params["category"]) if "category" in params else params["objects"]
        return [{"object": n, "grasp": g.name} for n in names for g in objs.spec(n).grasps]

    def run(
        self, params: dict[str, Any], point: dict[str, Any], seed: int, fidelity: str, entry: Entry
    ) -> TrialOutcome:
        """One pick-and-lift (:func:`glbench.trials.pick.run_pick`)."""
        from glbench.bench.entries import CONTROLLERS, make_controller, make_estimator
        from glbench.grippers import gripper
        from glbench.objects import object_set
        from glbench.trials.pick import PickClose, run_pick

        objs = object_set()
        spec = objs.spec(point["object"])
        expect = next(g.expect_lift for g in spec.grasps if g.name == point["grasp"])

        def make(setup, force_n, speed_rpm, ceiling_a, truth):  # type: ignore[no-untyped-def]
            estimator = make_estimator(entry, setup, truth)
            return estimator, make_controller(entry, estimator, force_n, speed_rpm, ceiling_a)

        close = PickClose(make, feedback=not CONTROLLERS.get(entry.controller).needs_current)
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
            hand=gripper(entry.gripper).pick_hand(),
            close=close,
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
            "width_m": r.plan.width_m,
            "set_force_n": r.plan.force_n,
            "expected_to_lift": "yes" if expect else "no",
            "groups": ",".join(g.name for g in GROUPS if g.holds(spec)),
        }
        if r.detail:
            figures["detail"] = r.detail
        return TrialOutcome(outcome, figures)
