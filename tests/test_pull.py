"""Pull-out and size range: GL-Robot's figures against the paper's claims, the
baselines', and the kinds' parameter checks."""

from __future__ import annotations

import pytest

from glbench.bench.entries import parse_entry, reference_entry
from glbench.bench.kinds import KINDS
from glbench.bench.spec import TaskSpecError
from glbench.driver.types import DriverReading
from glbench.trials.loop import REST_S, REST_SPEED_RAD_S, DriveAtRest
from glbench.trials.pull import BLOCK_FRICTION

GL = parse_entry("gl-robot/model/current-limit")


def _pull(grasp: str, theta1: float, force: float, direction: str, entry=GL, cap: float = 400.0) -> dict:
    kind = KINDS["pullout"]
    params = kind.validate(
        "t",
        {"grasp": grasp, "direction": [direction], "theta1_deg": [theta1], "set_force_n": [force], "cap_n": cap},
    )
    (point,) = [p for p in kind.points(params, entry) if p.get("size_m", 0.05) == 0.05]
    r = kind.run(params, point, 1, "transmission", entry)
    return {"outcome": r.outcome, **r.figures}


def test_enveloping_radial_payload_far_exceeds_parallel():
    # the paper: an enveloped object's radial load is held by form closure (> 250 N,
    # limited by the structure), a parallel pinch's by friction (up to 150 N)
    enveloping = _pull("enveloping", 40.0, 200.0, "radial")
    parallel = _pull("parallel", 50.0, 200.0, "radial")
    assert enveloping["outcome"] == "success" and enveloping["mode"] == "enveloping", enveloping
    assert parallel["outcome"] == "success" and parallel["mode"] == "parallel", parallel
    assert enveloping["payload_n"] >= 2.0 * parallel["payload_n"], (enveloping, parallel)
    assert enveloping["payload_n"] > 250.0


def test_the_grasp_ends_once_the_drive_has_rested():
    class Loop:  # what DriveAtRest reads of a control loop: the reading and the tick count
        def __init__(self):
            self.reading = DriverReading(0.0, 0.0, 0.0, 0.0)

        def steps(self, duration_s):
            return round(duration_s / 0.001)

        def at(self, speed_rad_s):
            self.reading = DriverReading(0.0, 0.0, 0.0, speed_rad_s)

    loop = Loop()
    rest = DriveAtRest(loop)
    needed = loop.steps(REST_S)
    assert not any(rest(i) for i in range(2 * needed))  # standing before it ever turned
    loop.at(6.0)
    assert not rest(0)  # turning
    loop.at(0.5 * REST_SPEED_RAD_S)
    assert [rest(i) for i in range(needed)] == [False] * (needed - 1) + [True]
    loop.at(-2.0 * REST_SPEED_RAD_S)  # it turned again (back): rest starts over
    assert not rest(0)
    loop.at(0.0)
    assert not any(rest(i) for i in range(needed - 1)) and rest(0)
    # a pinch at 50 deg: the current-limit close stalls within a second, and the fixture
    # lets go 0.25 s later rather than after the 10 s the task allows
    kind = KINDS["pullout"]
    params = kind.validate(
        "t",
        {"grasp": "parallel", "direction": ["axial"], "theta1_deg": [50.0], "set_force_n": [100.0], "grasp_s": 10.0},
    )
    (point,) = kind.points(params, GL)
    r = kind.run(params, point, 1, "transmission", GL)
    assert r.outcome == "success" and REST_S < r.figures["grasp_time_s"] < 2.0, r


def test_a_parallel_pinch_slips_at_a_friction_load():
    # along the joint axes the block leaves at the two pads' friction 2μN; along the
    # fingers the pull loads the linkage, which presses the pads harder
    two_mu = 2.0 * BLOCK_FRICTION
    axial = _pull("parallel", 50.0, 150.0, "axial")
    assert axial["outcome"] == "success" and axial["capped"] == "no", axial
    assert axial["payload_n"] == pytest.approx(two_mu * axial["normal_force_n"], rel=0.1), axial
    radial = _pull("parallel", 50.0, 150.0, "radial")
    assert radial["outcome"] == "success" and radial["capped"] == "no", radial
    assert two_mu * radial["normal_force_n"] < radial["payload_n"] <= 1.5 * two_mu * radial["normal_force_n"], radial


def test_the_robotiq_like_pinch_pulls_out_at_its_friction_load():
    entry = parse_entry("robotiq-2f85-like/current-linear/current-limit")
    f = _pull("parallel", 50.0, 100.0, "radial", entry=entry)
    assert f["normal_force_n"] == pytest.approx(100.0, rel=0.05), f
    assert f["payload_n"] == pytest.approx(2.0 * BLOCK_FRICTION * f["normal_force_n"], rel=0.1), f  # 2μN


def test_the_parallel_jaw_pinch_pulls_out_at_its_friction_load_both_ways():
    """With the pads' torsional friction the block slides out at 2μN whichever way it is
    pulled; with point contacts alone it turned in the grip and left at 82–85 %."""
    entry = parse_entry("parallel-jaw/current-linear/current-limit")
    for direction in ("radial", "axial"):
        f = _pull("parallel", 50.0, 100.0, direction, entry=entry)
        assert f["payload_n"] == pytest.approx(2.0 * BLOCK_FRICTION * f["normal_force_n"], rel=0.05), (direction, f)


def test_baselines_cannot_envelop():
    kind = KINDS["pullout"]
    params = kind.validate(
        "t", {"grasp": "enveloping", "direction": ["radial"], "theta1_deg": [40.0], "set_force_n": [200.0]}
    )
    assert kind.points(params, parse_entry("parallel-jaw/current-linear/current-limit")) == []
    assert len(kind.points(params, GL)) == 1


def test_the_thinnest_grasp_is_parallel_and_the_largest_enveloping():
    kind = KINDS["size-range"]
    params = kind.validate("t", {"sizes_m": [0.00185], "cylinders_deg": [40.0]})
    results = {p["grasp"]: kind.run(params, p, 1, "transmission", GL) for p in kind.points(params, GL)}
    coin, cylinder = results["parallel"], results["enveloping"]
    assert coin.outcome == "success" and coin.figures["held_mode"] == "parallel", coin
    assert cylinder.outcome == "success" and cylinder.figures["held_mode"] == "enveloping", cylinder
    assert cylinder.figures["size_m"] > 0.1  # 101 mm, beyond both baselines' strokes


def test_size_range_skips_what_does_not_fit_the_stroke():
    kind = KINDS["size-range"]
    params = kind.validate("t", {"sizes_m": [0.05, 0.084, 0.13], "cylinders_deg": [40.0]})
    sizes = {p.get("size_m") for p in kind.points(params, parse_entry("parallel-jaw/current-linear/current-limit"))}
    assert sizes == {0.05}
    robotiq = kind.points(params, parse_entry("robotiq-2f85-like/current-linear/current-limit"))
    assert {p.get("size_m") for p in robotiq} == {0.05, 0.084}


@pytest.mark.parametrize(
    ("kind", "params", "message"),
    [
        ("pullout", {"grasp": "pinch", "direction": ["radial"], "theta1_deg": [50.0], "set_force_n": [5.0]}, "grasp"),
        ("pullout", {"grasp": "parallel", "direction": ["up"], "theta1_deg": [50.0], "set_force_n": [5.0]}, "directi"),
        (
            "pullout",
            {"grasp": "enveloping", "direction": ["radial"], "theta1_deg": [41.5], "set_force_n": [50.0]},
            "params.theta1_deg: must be angles of the graded cylinders",
        ),
        ("pullout", {"grasp": "parallel", "direction": ["radial"], "theta1_deg": [5.0]}, "params.set_force_n: missing"),
        (
            "pullout",
            {"grasp": "parallel", "direction": ["radial"], "theta1_deg": [50.0], "set_force_n": [50.0], "cap_n": 5},
            "params.cap_n: must be in [10, 1000]",
        ),
        ("size-range", {"sizes_m": [0.5]}, "params.sizes_m: must be in [0.001, 0.14]"),
        ("size-range", {"sizes_m": [0.01], "hold": 3}, "params.hold: unknown parameter"),
    ],
)
def test_bad_pull_params_name_the_field(kind, params, message):
    with pytest.raises(TaskSpecError, match=message.replace("[", r"\[").replace("]", r"\]")):
        KINDS[kind].validate("t", params)


# --- the ring and the largest forces -------------------------------------------------------


def _ring(entry: str, force: float) -> tuple[str, dict]:
    kind = KINDS["ring"]
    params = kind.validate("t", {"set_force_n": [force]})
    (point,) = kind.points(params, parse_entry(entry))
    r = kind.run(params, point, 1, "transmission", parse_entry(entry))
    return r.outcome, r.figures


def test_the_ring_lands_in_its_band_under_the_oracle_and_the_model():
    # the ring's deflection is a ruler: the force it shows is the force that was applied
    for entry in ("gl-robot/oracle/force-feedback", "gl-robot/model/current-limit"):
        outcome, f = _ring(entry, 50.0)
        assert outcome == "success", (entry, f)
        assert f["ring_force_n"] == pytest.approx(f["measured_force_n"], rel=0.03), f  # the ring balances the pads


def test_the_ring_squeeze_ends_once_the_drive_rests_and_the_oracle_lands_100_n_in_band():
    """Force feedback slows as the ring gives: the oracle reaches 100 N after 4 s of
    squeezing, past the fixed 4 s the squeeze once ran. The squeeze now ends half a second
    after the drive has come to rest, well within its 8 s."""
    outcome, f = _ring("gl-robot/oracle/force-feedback", 100.0)
    assert outcome == "success", f

    from glbench.bench.entries import make_controller, make_estimator
    from glbench.trials.ring import ring_bench
    from glbench.trials.squeeze import run_squeeze

    entry = parse_entry("gl-robot/oracle/force-feedback")
    bench = ring_bench("gl-robot", 60.0, "transmission", 1)
    try:
        sq = bench.squeeze
        estimator = make_estimator(entry, sq.setup, sq.sensor_force_n)
        r = run_squeeze(
            sq, estimator, make_controller(entry, estimator, 100.0, sq.speed_rpm), 8.0, 0.5, until_rest=True
        )
        ended_s = sq.rig.world.t
    finally:
        bench.squeeze.rig.world.close()
    assert 4.0 < ended_s < 6.0
    assert r.estimated_force_n == pytest.approx(100.0, abs=1.0)


def test_current_linear_squeezes_the_ring_off_its_band():
    # the ring's 60 mm width puts GL-Robot at θ1 ≈ 67°, far from the line's 50° calibration
    outcome, f = _ring("gl-robot/current-linear/current-limit", 75.0)
    assert outcome == "out_of_band" and f["ring_force_n"] < 0.8 * 75.0, f


def test_max_force_runs_once_per_gripper_and_ranks_them():
    kind = KINDS["max-force"]
    params = kind.validate("t", {"direction": ["normal"], "theta1_deg": [50.0], "grasp_s": 2.5})
    assert kind.points(params, parse_entry("gl-robot/current-linear/current-limit")) == []  # once per gripper
    forces = {}
    for name in ("gl-robot", "robotiq-2f85-like", "parallel-jaw"):
        entry = parse_entry(reference_entry(name))
        (point,) = kind.points(params, entry)
        r = kind.run(params, point, 1, "transmission", entry)
        assert r.outcome == "success", r
        forces[name] = r.figures["max_force_n"]
    assert forces["robotiq-2f85-like"] == pytest.approx(235.0, rel=0.02)  # its full setting
    assert forces["parallel-jaw"] == pytest.approx(140.0, rel=0.02)  # the Franka Hand's peak
    assert forces["gl-robot"] > 340.0  # the paper: over 340 N in some poses (Table V)


def test_the_simulated_switch_angle_is_the_models():
    kind = KINDS["mode-switch"]
    params = kind.validate("t", {"theta1_deg": [30.0, 60.0], "speed_rpm": [80.0]})
    for point in kind.points(params, GL):
        r = kind.run(params, point, 1, "transmission", GL)
        assert r.outcome == "success", r
        assert abs(r.figures["model_deviation_deg"]) < 0.1, r  # the finger in the sim is the model's
        assert "predicted_switch_theta1_deg" not in r.figures  # the model estimator does not detect modes


def test_a_mode_switch_closing_ends_once_decided(monkeypatch):
    """The closing stops once the switch and the estimator's prediction are in: a longer
    ``run_s`` changes nothing, and the closing ends well before either."""
    from glbench.sim.world import World

    steps: list[int] = []
    close = World.close

    def counted(self: World) -> None:
        steps.append(self.steps)
        close(self)

    monkeypatch.setattr(World, "close", counted)
    kind = KINDS["mode-switch"]
    entry = parse_entry("gl-robot/ms/current-limit")
    figures = []
    for run_s in (3.0, 6.0):
        params = kind.validate("t", {"theta1_deg": [40.0], "speed_rpm": [60.0], "run_s": run_s})
        (point,) = kind.points(params, entry)
        r = kind.run(params, point, 1, "transmission", entry)
        assert r.outcome == "success" and "predicted_switch_theta1_deg" in r.figures, r
        figures.append(r.figures)
    assert figures[0] == figures[1]
    # the world's steps (its set-up's among them) against the 3 s closing's 6000 at 0.5 ms
    assert steps[0] == steps[1] < 0.6 * round(3.0 / 5.0e-4), steps


def test_mode_switch_runs_on_gl_robot_only():
    kind = KINDS["mode-switch"]
    params = kind.validate("t", {"family": "held_out", "theta1_deg": [31.0]})
    assert len(kind.points(params, GL)) == 1
    assert kind.points(params, parse_entry("gl-robot/current-linear/current-limit")) == []
    assert kind.points(params, parse_entry("robotiq-2f85-like/current-linear/current-limit")) == []
    with pytest.raises(TaskSpecError, match="must be angles of the held_out cylinders"):
        kind.validate("t", {"family": "held_out", "theta1_deg": [30.0]})


PAPER_PAYLOAD_RATIO = {"radial": 0.497, "axial": 0.621}
"""Payload / set force of the paper's parallel pull-outs (Tables VI–VII)."""


@pytest.mark.slow
def test_parallel_pullout_ratios_against_the_paper():
    """The paper's protocol under ms-lstm force feedback, θ1 = 40°, 50°, 60° at 100 and
    200 N: the axial ratio (friction alone, from which the blocks' μ was set) within
    ±15 % of the paper's and the normal force within 5 % of the set force. The radial
    ratio is printed: here a radial pull presses the pads harder through the locked
    drive, and the two fidelities disagree on it (the CHANGELOG gives both). The
    linkage's locked drive is not the more compliant one: it is about 3e4 N·m/rad at the
    crank, against this fidelity's 5e3."""
    entry = parse_entry("gl-robot/ms-lstm/force-feedback")
    ratios: dict[str, list[float]] = {"radial": [], "axial": []}
    errors: list[float] = []
    for theta1 in (40.0, 50.0, 60.0):
        for force in (100.0, 200.0):
            for direction in ("radial", "axial"):
                f = _pull("parallel", theta1, force, direction, entry=entry)
                normal_error = f["normal_force_n"] / force - 1.0
                print(
                    f"{theta1:.0f}° {force:.0f} N {direction}: {f['outcome']}, normal {f['normal_force_n']:.1f} N "
                    f"({100 * normal_error:+.1f} %), payload/F_set {f.get('payload_ratio', 0.0):.3f}"
                )
                assert f["outcome"] == "success", f
                errors.append(abs(normal_error))
                ratios[direction].append(f["payload_ratio"])
    means = {d: sum(r) / len(r) for d, r in ratios.items()}
    print(f"mean payload ratio: radial {means['radial']:.3f} (paper 0.497), axial {means['axial']:.3f} (paper 0.621)")
    print(f"normal force from the set force: largest {100 * max(errors):.1f} %")
    assert means["axial"] == pytest.approx(PAPER_PAYLOAD_RATIO["axial"], rel=0.15)
    assert max(errors) <= 0.05
