"""The ``ring`` kind."""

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

__all__ = ["Ring"]


class Ring:
    """The elastic ring squeezed at a set force (Fig. 14, 16-B; section IV-A-2): the entry
    grasps the ring of the object set until the drive has come to rest (the grasp has
    closed: the motor holds or stalls) and for ``average_s`` after, ``settle_s`` at most;
    the ring's deflection there is compared
    with its calibrated band — the deflections the calibration curve gives for the set
    force ± ``band_rate`` (the paper checks that the squeezed ring's width lies in "the
    standard range obtained by the dynamometer test"). A deflection outside it is the
    named failure ``out_of_band``.

    Parameters: :attr:`PARAMS` (``glbench describe ring``).
    """

    name = "ring"
    line_figures = ("deflection_m", "ring_force_n", "estimated_force_n")
    """The figures a finished trial's terminal line shows."""

    PARAMS: tuple[Param, ...] = (
        Param("set_force_n", "numbers", "N", "the set forces (within the ring's calibration)", 5.0, 100.0),
        Param("band_rate", "number", "-", "the band's half-width, a fraction of the set force", 0.01, 0.5, 0.05),
        Param("speed_rpm", "number", "rpm", "GL-Robot's closing speed", 10.0, 600.0, 60.0),
        Param("baseline_speed_m_s", "number", "m/s", "a baseline's closing speed (the gap's rate)", 0.005, 0.15, 0.02),
        Param("settle_s", "number", "s", "the longest a squeeze runs (it ends average_s after the drive comes to rest)",
              0.5, 15.0, 8.0),
        Param("average_s", "number", "s", "the last stretch averaged (shorter than settle_s)", 0.05, 2.0, 0.5),
    )  # fmt: skip
    """The parameters, declared once."""

    def validate(self, task: str, params: dict[str, Any]) -> dict[str, Any]:
        """See :meth:`Kind.validate`."""
        out = check_params(task, params, self.PARAMS)
        if out["average_s"] >= out["settle_s"]:
            raise err(task, "average_s", f"must be shorter than settle_s ({out['settle_s']:g} s)")
        return out

    def points(self, params: dict[str, Any], entry: Entry) -> list[dict[str, Any]]:
        """One point per set force."""
        return [{"set_force_n": f} for f in params["set_force_n"]]

    def run(
        self, params: dict[str, Any], point: dict[str, Any], seed: int, fidelity: str, entry: Entry
    ) -> TrialOutcome:
        """One squeeze of the ring."""
        from glbench.bench.entries import make_controller, make_estimator
        from glbench.errors import InvalidSimulation
        from glbench.grippers import gripper
        from glbench.objects import object_set
        from glbench.trials.ring import RING
        from glbench.trials.squeeze import run_squeeze

        force = point["set_force_n"]
        refused = force_out_of_range(entry, force)
        if refused is not None:
            return refused
        law = object_set().spec(RING).compliant
        assert law is not None
        g = gripper(entry.gripper)
        bench = g.ring_bench(g.spec.speed(params), fidelity, seed)
        try:
            sq = bench.squeeze
            estimator = make_estimator(entry, sq.setup, sq.sensor_force_n)
            controller = make_controller(entry, estimator, force, sq.speed_rpm)
            r = run_squeeze(sq, estimator, controller, params["settle_s"], params["average_s"], until_rest=True)
            deflection = bench.deflection_m()
        except InvalidSimulation as exc:
            return TrialOutcome("invalid_simulation", {"set_force_n": force, "detail": str(exc)})
        finally:
            bench.squeeze.rig.world.close()
        rate = params["band_rate"]
        low, high = law.deflection_m(force * (1.0 - rate)), law.deflection_m(force * (1.0 + rate))
        figures: dict[str, float | str | None] = {
            "set_force_n": force,
            "deflection_m": deflection,
            "band_low_m": low,
            "band_high_m": high,
            "ring_force_n": law.force_n(deflection),
            "ring_force_deviation_n": law.force_n(deflection) - force,
            "measured_force_n": r.measured_force_n,
            "estimated_force_n": r.estimated_force_n,
        }
        if deflection <= 0.0:
            return TrialOutcome("no_contact", figures)
        return TrialOutcome("success" if low <= deflection <= high else "out_of_band", figures)
