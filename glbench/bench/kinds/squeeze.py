"""The ``squeeze`` kind."""

from __future__ import annotations

from typing import Any

from glbench.bench.entries import Entry
from glbench.bench.kinds.base import (
    Param,
    TrialOutcome,
    check_params,
    err,
    force_out_of_range,
)

__all__ = ["SECTIONS", "Squeeze"]

SECTIONS: dict[str, int] = {"cylinder": 0, "square": 4, "hexagon": 6}
"""The enveloped object's section by name: the graded cylinder (0), or the regular prism
of that many sides inscribed in it (:func:`glbench.objects.family.prism_section`)."""


class Squeeze:
    """Grasp the force sensor at a set force (Fig. 10-A, Table III) with an entry's
    estimator and controller. GL-Robot: the sensor's centre touches the distal midpoints
    (k3 = L3/2) when θ1 reaches ``theta1_deg``, closing at ``speed_rpm``. A baseline: a
    sensor block ``baseline_gap_m`` thick between the pads, the gap closing at
    ``baseline_speed_m_s``. The sensor's faces are frictionless unless ``sensor_friction``
    says (a real sensor's face has friction; Eq. 34 assumes normal forces). The sensor's
    reading and the estimate are averaged over the last ``average_s`` of a ``settle_s``
    grasp. A set force outside the gripper's specified range is the named failure
    ``out_of_range``.

    ``grasp = "enveloping"`` is the multi-point version (Fig. 10-D, Table IV): GL-Robot
    wraps the graded cylinder that switches at ``theta1_deg``, mounted on its fixture,
    closing at ``enveloping_speed_rpm`` from 3° before the switch; the measured force is
    the ground-truth normal force of a finger's phalanges on the cylinder, summed (mean
    of the two fingers) — an ideal instrument: the paper's dynamometer on a cylinder is
    not modelled. ``section`` puts the square or hexagonal prism inscribed in the cylinder
    in its place (:data:`SECTIONS`; where the cylinder's switch is case 2). Baselines
    cannot envelop: no trials.

    Parameters: :attr:`PARAMS` (``glbench describe squeeze``).
    """

    name = "squeeze"
    line_figures = ("measured_force_n", "estimated_force_n", "deviation_n")
    """The figures a finished trial's terminal line shows."""

    PARAMS: tuple[Param, ...] = (
        Param("grasp", "choice", "", "parallel (the force sensor) or enveloping (the multi-point set-up)",
              default="parallel", choices=("parallel", "enveloping")),
        Param("theta1_deg", "numbers", "deg",
              "GL-Robot's poses (enveloping: the graded cylinders' switch angles, 30–60)", 30.0, 89.0),
        Param("set_force_n", "numbers", "N", "the set forces", 5.0, 300.0),
        Param("speed_rpm", "number", "rpm", "GL-Robot's closing speed", 10.0, 600.0, 60.0),
        Param("baseline_gap_m", "numbers", "m", "a baseline's sensor block widths", 0.01, 0.08, [0.04, 0.07]),
        Param("baseline_speed_m_s", "number", "m/s", "a baseline's closing speed (the gap's rate)", 0.005, 0.15, 0.02),
        Param("sensor_friction", "number", "", "the force sensor's face friction against the pads (0: frictionless, "
              "as Eq. 34 assumes; parallel grasp only; an object's friction range)", 0.0, 2.0, 0.0),
        Param("enveloping_speed_rpm", "number", "rpm", "GL-Robot's closing speed onto a graded cylinder",
              10.0, 1500.0, 60.0),
        Param("section", "choice", "", "the graded object's section (enveloping): the cylinder, or the square or "
              "hexagonal prism inscribed in it", default="cylinder", choices=tuple(SECTIONS)),
        Param("settle_s", "number", "s", "how long each squeeze runs", 0.5, 10.0, 3.0),
        Param("average_s", "number", "s", "the last stretch averaged (shorter than settle_s)", 0.05, 2.0, 0.5),
    )  # fmt: skip
    """The parameters, declared once."""

    def validate(self, task: str, params: dict[str, Any]) -> dict[str, Any]:
        """See :meth:`Kind.validate`."""
        out = check_params(task, params, self.PARAMS)
        if out["grasp"] == "enveloping":
            from glbench.bench.kinds.pullout import family_angles

            out["theta1_deg"] = family_angles(task, "theta1_deg", params["theta1_deg"])
        if out["section"] != "cylinder":
            from glbench.objects.family import placement

            if out["grasp"] != "enveloping":
                raise err(task, "section", 'a prism is wrapped: it needs grasp = "enveloping"')
            corner = [t for t in out["theta1_deg"] if placement(t).case != 2]
            if corner:
                raise err(
                    task,
                    "theta1_deg",
                    f"{corner[0]:g}°: its cylinder switches on the proximal phalanx "
                    "(case 3), off any prism's corner; a prism switches where its cylinder's is case 2",
                )
        if out["grasp"] == "enveloping" and out["sensor_friction"] != 0.0:
            raise err(task, "sensor_friction", "applies to the parallel grasp only (a cylinder's friction is its own)")
        if out["average_s"] >= out["settle_s"]:
            raise err(task, "average_s", f"must be shorter than settle_s ({out['settle_s']:g} s)")
        return out

    def points(self, params: dict[str, Any], entry: Entry) -> list[dict[str, Any]]:
        """GL-Robot: one point per θ1 and set force; a baseline: per gap and set force."""
        from glbench.grippers import gripper_spec

        spec = gripper_spec(entry.gripper)
        if params["grasp"] not in spec.grasps:
            return []
        if params["grasp"] == "enveloping" or spec.poses_by == "theta1":
            return [{"theta1_deg": t, "set_force_n": f} for t in params["theta1_deg"] for f in params["set_force_n"]]
        return [{"gap_m": g, "set_force_n": f} for g in params["baseline_gap_m"] for f in params["set_force_n"]]

    def run(
        self, params: dict[str, Any], point: dict[str, Any], seed: int, fidelity: str, entry: Entry
    ) -> TrialOutcome:
        """One squeeze of the force sensor."""
        from glbench.bench.entries import make_controller, make_estimator
        from glbench.errors import InvalidSimulation
        from glbench.grippers import gripper_spec
        from glbench.trials.pull import enveloping_bench
        from glbench.trials.squeeze import run_squeeze, squeeze_bench

        force = point["set_force_n"]
        refused = force_out_of_range(entry, force)
        if refused is not None:
            return refused
        if params["grasp"] == "enveloping":
            bench = enveloping_bench(
                point["theta1_deg"], params["enveloping_speed_rpm"], fidelity, seed, gripper=entry.gripper,
                sides=SECTIONS[params["section"]],
            )  # fmt: skip
        else:
            bench = squeeze_bench(
                entry.gripper,
                theta1_deg=point.get("theta1_deg"),
                gap_m=point.get("gap_m"),
                speed=gripper_spec(entry.gripper).speed(params),
                fidelity=fidelity,
                seed=seed,
                sensor_friction=params["sensor_friction"],
            )
        try:
            estimator = make_estimator(entry, bench.setup, bench.sensor_force_n)
            controller = make_controller(entry, estimator, force, bench.speed_rpm)
            r = run_squeeze(bench, estimator, controller, params["settle_s"], params["average_s"])
        except InvalidSimulation as exc:
            return TrialOutcome("invalid_simulation", {"set_force_n": force, "detail": str(exc)})
        finally:
            bench.rig.world.close()
        if r.measured_force_n <= 0.0:
            return TrialOutcome("no_contact", {"set_force_n": force, "measured_force_n": 0.0})
        return TrialOutcome(
            "success",
            {
                "set_force_n": force,
                "measured_force_n": r.measured_force_n,
                "estimated_force_n": r.estimated_force_n,
                "current_a": r.current_a,
                "deviation_n": r.measured_force_n - force,
                "abs_deviation_n": abs(r.measured_force_n - force),
                "deviation_rate": abs(r.measured_force_n - force) / force,
                "estimate_error_n": r.estimated_force_n - r.measured_force_n,
            },
        )
