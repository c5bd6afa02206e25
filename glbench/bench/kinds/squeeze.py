"""The ``squeeze`` kind."""

from __future__ import annotations

from typing import Any

from glbench.bench.entries import Entry
from glbench.bench.kinds.base import TrialOutcome, err, force_out_of_range, keys, number, numbers

__all__ = ["Squeeze"]


class Squeeze:
    """Grasp the force sensor at a set force (Fig. 10-A, Table III) with an entry's
    estimator and controller. GL-Robot: the sensor's centre touches the distal midpoints
    (k3 = L3/2) when θ1 reaches ``theta1_deg``, closing at ``speed_rpm``. A baseline: a
    sensor block ``baseline_gap_m`` thick between the pads, the gap closing at
    ``baseline_speed_m_s``. The sensor's reading and the estimate are averaged over the
    last ``average_s`` of a ``settle_s`` grasp. A set force outside the gripper's
    specified range is the named failure ``out_of_range``.

    ``grasp = "enveloping"`` is the multi-point version (Fig. 10-D, Table IV): GL-Robot
    wraps the graded cylinder that switches at ``theta1_deg``, mounted on its fixture,
    closing at ``enveloping_speed_rpm`` from 3° before the switch; the measured force is
    the ground-truth normal force of a finger's phalanges on the cylinder, summed (mean
    of the two fingers) — an ideal instrument: the paper's dynamometer on a cylinder is
    not modelled. Baselines cannot envelop: no trials.

    Parameters: ``grasp`` (``parallel``, default, or ``enveloping``), ``theta1_deg``
    (list, 30–89°; enveloping: the graded cylinders' angles), ``set_force_n`` (list, 5–300 N),
    ``speed_rpm`` (10–600, default 60), ``baseline_gap_m`` (list, 0.01–0.08 m, default
    [0.04, 0.07]), ``baseline_speed_m_s`` (0.005–0.15, default 0.02),
    ``enveloping_speed_rpm`` (10–1500, default 300), ``settle_s`` (0.5–10 s, default 3),
    ``average_s`` (0.05–2 s, default 0.5).
    """

    name = "squeeze"

    def validate(self, task: str, params: dict[str, Any]) -> dict[str, Any]:
        """See :meth:`Kind.validate`."""
        keys(
            task,
            params,
            {
                "grasp",
                "theta1_deg",
                "set_force_n",
                "speed_rpm",
                "baseline_gap_m",
                "baseline_speed_m_s",
                "enveloping_speed_rpm",
                "settle_s",
                "average_s",
            },
        )
        for key in ("theta1_deg", "set_force_n"):
            if key not in params:
                raise err(task, key, "missing")
        grasp = params.get("grasp", "parallel")
        if grasp not in ("parallel", "enveloping"):
            raise err(task, "grasp", f"must be 'parallel' or 'enveloping', got {grasp!r}")
        if grasp == "enveloping":
            from glbench.bench.kinds.pullout import family_angles

            angles = family_angles(task, "theta1_deg", params["theta1_deg"])
        else:
            angles = numbers(task, "theta1_deg", params["theta1_deg"], 30.0, 89.0)
        out: dict[str, Any] = {
            "grasp": grasp,
            "theta1_deg": angles,
            "set_force_n": numbers(task, "set_force_n", params["set_force_n"], 5.0, 300.0),
            "speed_rpm": number(task, "speed_rpm", params.get("speed_rpm", 60.0), 10.0, 600.0),
            "baseline_gap_m": numbers(task, "baseline_gap_m", params.get("baseline_gap_m", [0.04, 0.07]), 0.01, 0.08),
            "baseline_speed_m_s": number(
                task, "baseline_speed_m_s", params.get("baseline_speed_m_s", 0.02), 0.005, 0.15
            ),
            "enveloping_speed_rpm": number(
                task, "enveloping_speed_rpm", params.get("enveloping_speed_rpm", 300.0), 10.0, 1500.0
            ),
            "settle_s": number(task, "settle_s", params.get("settle_s", 3.0), 0.5, 10.0),
            "average_s": number(task, "average_s", params.get("average_s", 0.5), 0.05, 2.0),
        }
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
                point["theta1_deg"], params["enveloping_speed_rpm"], fidelity, seed, gripper=entry.gripper
            )
        else:
            bench = squeeze_bench(
                entry.gripper,
                theta1_deg=point.get("theta1_deg"),
                gap_m=point.get("gap_m"),
                speed=gripper_spec(entry.gripper).speed(params),
                fidelity=fidelity,
                seed=seed,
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
