"""The ``ring`` kind."""

from __future__ import annotations

from typing import Any

from glbench.bench.entries import Entry
from glbench.bench.kinds.base import TrialOutcome, err, force_out_of_range, keys, number, numbers

__all__ = ["Ring"]


class Ring:
    """The elastic ring squeezed at a set force (Fig. 14, 16-B; section IV-A-2): the entry
    grasps the ring of the object set for ``settle_s``; the ring's deflection is compared
    with its calibrated band — the deflections the calibration curve gives for the set
    force ± ``band_rate`` (the paper checks that the squeezed ring's width lies in "the
    standard range obtained by the dynamometer test"). A deflection outside it is the
    named failure ``out_of_band``.

    Parameters: ``set_force_n`` (list, 5–100 N: the calibration's range), ``band_rate``
    (0.01–0.5, default 0.05), ``speed_rpm`` (10–600, default 60), ``baseline_speed_m_s``
    (0.005–0.15, default 0.02), ``settle_s`` (0.5–10 s, default 4), ``average_s``
    (0.05–2 s, default 0.5).
    """

    name = "ring"

    def validate(self, task: str, params: dict[str, Any]) -> dict[str, Any]:
        """See :meth:`Kind.validate`."""
        keys(task, params, {"set_force_n", "band_rate", "speed_rpm", "baseline_speed_m_s", "settle_s", "average_s"})
        if "set_force_n" not in params:
            raise err(task, "set_force_n", "missing")
        out: dict[str, Any] = {
            "set_force_n": numbers(task, "set_force_n", params["set_force_n"], 5.0, 100.0),
            "band_rate": number(task, "band_rate", params.get("band_rate", 0.05), 0.01, 0.5),
            "speed_rpm": number(task, "speed_rpm", params.get("speed_rpm", 60.0), 10.0, 600.0),
            "baseline_speed_m_s": number(
                task, "baseline_speed_m_s", params.get("baseline_speed_m_s", 0.02), 0.005, 0.15
            ),
            "settle_s": number(task, "settle_s", params.get("settle_s", 4.0), 0.5, 10.0),
            "average_s": number(task, "average_s", params.get("average_s", 0.5), 0.05, 2.0),
        }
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
            r = run_squeeze(sq, estimator, controller, params["settle_s"], params["average_s"])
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
