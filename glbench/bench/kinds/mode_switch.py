"""The ``mode-switch`` kind."""

from __future__ import annotations

import math
from typing import Any

from glbench.bench.entries import Entry
from glbench.bench.kinds.base import OPTIONAL, Param, TrialOutcome, check_params, err

__all__ = ["ModeSwitch"]


class ModeSwitch:
    """The critical θ1 at the parallel-to-enveloping switch (Table II, Fig. 9): GL-Robot
    closes at ``speed_rpm`` on a graded cylinder held by its fixture, from 3° of θ1
    before the angle the model gives for it; the switch is the first proximal or
    intermediate contact (ground truth, > ``CONTACT_N``), and θ1 there is the true
    critical angle. Figures: the model's angle, the simulated one and their difference
    (the model against the physics), and — for an estimator that reports the grasp
    mode — its predicted angle (θ1 when it first says ``enveloping``) and its error.
    The closing ends once those are in (the switch, and the prediction where the
    estimator makes one), or after ``run_s``.
    GL-Robot only, on its reference entry and on every entry whose estimator reports a
    mode switch.

    Parameters: :attr:`PARAMS` (``glbench describe mode-switch``).
    """

    name = "mode-switch"
    line_figures = ("true_switch_theta1_deg", "prediction_error_deg")
    """The figures a finished trial's terminal line shows."""
    CONTACT_N = 0.5
    """A proximal or intermediate contact counts from 0.5 N (above the solver's contact noise at first touch)."""

    PARAMS: tuple[Param, ...] = (
        Param("family", "choice", "", "the graded cylinders: 30°–60° in 2° steps, or the odd angles held out",
              default="family", choices=("family", "held_out")),
        Param("theta1_deg", "numbers", "deg", "the cylinders by switch angle (default: all of the family)",
              30.0, 60.0, OPTIONAL),
        Param("speed_rpm", "numbers", "rpm", "the closing speeds", 10.0, 600.0, [60.0]),
        # 200 N: below about 130 N the intermediate holds a case-2 cylinder alone, the
        # distal stays on its stop, and ms-lstm waits for it to turn in (TURN_IN_RAD)
        Param("set_force_n", "number", "N", "the controller's set force once the switch is past", 5.0, 300.0, 200.0),
        Param("run_s", "number", "s", "how long each closing runs at most (it ends once decided)", 0.5, 10.0, 3.0),
    )  # fmt: skip
    """The parameters, declared once."""

    def validate(self, task: str, params: dict[str, Any]) -> dict[str, Any]:
        """See :meth:`Kind.validate`."""
        from glbench.objects.family import FAMILY_DEG, HELD_OUT_DEG

        checked = check_params(task, params, self.PARAMS)
        family = checked["family"]
        allowed = FAMILY_DEG if family == "family" else HELD_OUT_DEG
        angles = checked.get("theta1_deg", [float(a) for a in allowed])
        for a in angles:
            if a not in allowed:
                raise err(
                    task,
                    "theta1_deg",
                    f"must be angles of the {family} cylinders ({allowed[0]}-{allowed[-1]} deg, step 2), got {a:g}",
                )
        return {
            "family": family,
            "theta1_deg": angles,
            **{k: v for k, v in checked.items() if k not in ("family", "theta1_deg")},
        }

    def points(self, params: dict[str, Any], entry: Entry) -> list[dict[str, Any]]:
        """Per cylinder and speed, for GL-Robot's reference entry and mode-reporting estimators."""
        from glbench.bench.entries import ESTIMATORS, reference_entry
        from glbench.grippers import gripper_spec

        if "enveloping" not in gripper_spec(entry.gripper).grasps or not (
            entry.name == reference_entry(entry.gripper) or ESTIMATORS.get(entry.estimator).reports_mode
        ):
            return []
        return [{"theta1_deg": t, "speed_rpm": v} for t in params["theta1_deg"] for v in params["speed_rpm"]]

    def run(
        self, params: dict[str, Any], point: dict[str, Any], seed: int, fidelity: str, entry: Entry
    ) -> TrialOutcome:
        """One close onto a held cylinder."""
        from glbench.bench.entries import ESTIMATORS, make_controller, make_estimator
        from glbench.errors import InvalidSimulation
        from glbench.grippers import gripper
        from glbench.objects import object_set
        from glbench.sim.fixtures import Holder
        from glbench.trials.loop import ControlLoop

        name = f"cylinder_switch_{round(point['theta1_deg'])}deg"
        switch = object_set().spec(name).mode_switch
        assert switch is not None
        bench = gripper(entry.gripper).cylinder_bench(point["theta1_deg"], point["speed_rpm"], fidelity, seed)
        true_deg: float | None = None
        predicted_deg: float | None = None
        try:
            rig = bench.squeeze.rig
            estimator = make_estimator(entry, bench.squeeze.setup, bench.normal_force_n)
            controller = make_controller(entry, estimator, params["set_force_n"], point["speed_rpm"])
            Holder(rig.world, bench.obj)
            loop = ControlLoop(rig, estimator, controller)

            def observe(_: object) -> None:
                nonlocal predicted_deg, true_deg
                estimate = loop.estimate
                assert estimate is not None
                if predicted_deg is None and estimate.mode == "enveloping" and estimate.theta1_rad is not None:
                    predicted_deg = math.degrees(estimate.theta1_rad)
                if true_deg is None and rig.switch_contact_n() > self.CONTACT_N:  # type: ignore[attr-defined]
                    true_deg = math.degrees(rig.truth().theta_rad["r"][0])  # type: ignore[attr-defined]

            loop.observers.append(observe)
            reports_mode = ESTIMATORS.get(entry.estimator).reports_mode

            def decided(_: int) -> bool:  # the switch is in, and the prediction where one is made
                return true_deg is not None and (predicted_deg is not None or not reports_mode)

            loop.run(params["run_s"], until=decided)
        except InvalidSimulation as exc:
            return TrialOutcome("invalid_simulation", {"detail": str(exc)})
        finally:
            bench.squeeze.rig.world.close()
        model_deg = math.degrees(switch.theta1_rad)
        figures: dict[str, float | str | None] = {"model_switch_theta1_deg": model_deg, "speed_rpm": point["speed_rpm"]}
        if true_deg is None:
            return TrialOutcome("no_contact", figures)
        figures.update({"true_switch_theta1_deg": true_deg, "model_deviation_deg": true_deg - model_deg})
        if predicted_deg is not None:
            figures.update(
                {"predicted_switch_theta1_deg": predicted_deg, "prediction_error_deg": predicted_deg - true_deg}
            )
        return TrialOutcome("success", figures)
