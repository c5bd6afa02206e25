"""The ``max-force`` kind."""

from __future__ import annotations

from typing import Any

from glbench.bench.entries import Entry
from glbench.bench.kinds.base import Param, TrialOutcome, check_params
from glbench.bench.kinds.pullout import PULL_PARAMS, pull_bench

__all__ = ["MaxForce"]


class MaxForce:
    """The largest grasp force per direction and pose (Fig. 15, Table V): the gripper
    closes at its drive's full current (GL-Robot: the motor's nominal 1.2 N·m, 10 A;
    the baselines: their full force setting) with the actuator powered throughout. The
    normal force is the force sensor's reading (GL-Robot's distal midpoints at
    ``theta1_deg``, a baseline's sensor block at ``baseline_gap_m``); the radial and
    axial ones are a parallel pinch's pull-out payloads (the block of ``pullout``), the
    pull capped at ``cap_n``. A gripper property, run once per gripper: on its reference
    entry (:func:`glbench.bench.entries.reference_entry`; no estimator plays a part at
    full current).

    Parameters: :attr:`PARAMS` (``glbench describe max-force``).
    """

    name = "max-force"
    line_figures = ("max_force_n", "current_a")
    """The figures a finished trial's terminal line shows."""

    PARAMS: tuple[Param, ...] = (
        Param("direction", "choices", "", "the directions measured", choices=("normal", "radial", "axial")),
        Param("theta1_deg", "numbers", "deg", "GL-Robot's poses", 30.0, 89.0),
        Param("baseline_gap_m", "numbers", "m", "a baseline's sensor or block widths", 0.01, 0.08, [0.05]),
        Param("cap_n", "number", "N", "where a radial or axial pull stops", 10.0, 3000.0, 1500.0),
        *PULL_PARAMS,
    )  # fmt: skip
    """The parameters, declared once."""

    def validate(self, task: str, params: dict[str, Any]) -> dict[str, Any]:
        """See :meth:`Kind.validate`."""
        return check_params(task, params, self.PARAMS)

    def points(self, params: dict[str, Any], entry: Entry) -> list[dict[str, Any]]:
        """Per pose and direction, for the gripper's reference entry."""
        from glbench.bench.entries import reference_entry

        if entry.name != reference_entry(entry.gripper):
            return []
        from glbench.grippers import gripper_spec

        dirs = params["direction"]
        if gripper_spec(entry.gripper).poses_by == "theta1":
            return [{"grasp": "parallel", "theta1_deg": t, "direction": d} for t in params["theta1_deg"] for d in dirs]
        return [{"grasp": "parallel", "size_m": w, "direction": d} for w in params["baseline_gap_m"] for d in dirs]

    def run(
        self, params: dict[str, Any], point: dict[str, Any], seed: int, fidelity: str, entry: Entry
    ) -> TrialOutcome:
        """One grasp at full current, then a reading or a pull."""
        from glbench.control import CurrentLimitClose
        from glbench.errors import InvalidSimulation
        from glbench.grippers import gripper_spec
        from glbench.sensing.base import Estimate
        from glbench.trials.pull import run_pull
        from glbench.trials.squeeze import run_squeeze, squeeze_bench

        spec = gripper_spec(entry.gripper)
        full = spec.full_current_a

        class _Full:  # the drive's full current, whatever the estimator would say
            name = "full-current"

            def update(self, reading: Any) -> Estimate:
                return Estimate(reading.t, 0.0)

            def current_for_force(self, force_n: float) -> float:
                return full

        try:
            if point["direction"] == "normal":
                bench = squeeze_bench(
                    entry.gripper,
                    theta1_deg=point.get("theta1_deg"),
                    gap_m=point.get("size_m"),
                    speed=spec.speed(params),
                    fidelity=fidelity,
                    seed=seed,
                )
                try:
                    controller = CurrentLimitClose(_Full(), 1.0, bench.speed_rpm, full)
                    r = run_squeeze(bench, _Full(), controller, params["grasp_s"], 0.3)
                finally:
                    bench.rig.world.close()
                return TrialOutcome("success", {"max_force_n": r.measured_force_n, "current_a": r.current_a})
            pull = pull_bench(entry, point, params, fidelity, seed)
            try:
                controller = CurrentLimitClose(_Full(), 1.0, pull.squeeze.speed_rpm, full)
                p = run_pull(pull, _Full(), controller, point["direction"], grasp_s=params["grasp_s"],
                             rate_m_s=params["rate_m_s"], cap_n=params["cap_n"])  # fmt: skip
            finally:
                pull.squeeze.rig.world.close()
        except InvalidSimulation as exc:
            return TrialOutcome("invalid_simulation", {"detail": str(exc)})
        figures: dict[str, float | str | None] = {"normal_force_n": p.normal_force_n, "mode": p.mode}
        if not p.touched:
            return TrialOutcome("no_contact", figures)
        if p.payload_n <= 0.0:
            return TrialOutcome("not_held", figures)
        figures.update({"max_force_n": p.payload_n, "capped": "no" if p.slipped else "yes"})
        return TrialOutcome("success", figures)
