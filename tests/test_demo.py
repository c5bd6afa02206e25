"""The pick-and-lift demo: the UR5 picks a cylinder with GL-Robot and holds it."""

import pytest

from glbench.cli import main
from glbench.demo import run_demo


@pytest.mark.parametrize("fidelity", ["linkage"])  # transmission: tests/test_film.py films the same pick
def test_pick_and_lift_holds_the_cylinder(fidelity):
    r = run_demo(hold_s=0.5, fidelity=fidelity)
    assert r.object_stayed and r.lifted_m == pytest.approx(0.15, abs=0.01)
    assert r.mode in ("parallel", "enveloping")
    assert r.total_normal_n > 0.0
    # the driver's current is small while closing freely and near its limit in contact
    assert r.current_free_mean_a < 1.0 < r.current_hold_mean_a


def test_demo_rejects_bad_input(capsys):
    assert main(["demo", "--speed-rpm", "-5"]) == 2
    assert "--speed-rpm" in capsys.readouterr().err
    assert main(["demo", "--arm", "scara"]) == 2
    assert "unknown arm" in capsys.readouterr().err


@pytest.mark.slow
@pytest.mark.parametrize("speed_rpm", [50.0, 60.0, 80.0])
def test_at_the_papers_speeds_the_close_runs_until_the_fingers_hold_and_lifts(speed_rpm, capsys):
    """The paper's 50–80 rpm close from the open hand for tens of seconds: the close runs
    until the driver stalls at its limit, not for a fixed time."""
    assert main(["demo", "--speed-rpm", str(speed_rpm), "--fidelity", "transmission", "--hold-s", "0.5"]) == 0
    out = capsys.readouterr().out
    assert "until the driver stalled at its 4.0 A limit" in out and "object stayed: yes" in out


def test_a_close_that_runs_out_of_time_says_so(capsys):
    argv = ["demo", "--speed-rpm", "60", "--fidelity", "transmission", "--close-limit-s", "1", "--hold-s", "0.2"]
    assert main(argv) == 1
    out = capsys.readouterr().out
    assert "until its 1.0 s limit passed before the driver stalled" in out and "object stayed: NO" in out
    assert main(["demo", "--close-limit-s", "0"]) == 2
    assert "--close-limit-s" in capsys.readouterr().err
