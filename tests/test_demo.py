"""The pick-and-lift demo: the UR5 picks a cylinder with GL-Robot and holds it."""

import pytest

from glbench.cli import main
from glbench.demo import run_demo
from glbench.errors import ParameterError


@pytest.mark.parametrize("fidelity", ["linkage"])  # transmission: tests/test_film.py films the same pick
def test_pick_and_lift_holds_the_cylinder(fidelity):
    r = run_demo(hold_s=0.5, fidelity=fidelity)
    assert r.object_stayed and r.lifted_m == pytest.approx(0.15, abs=0.01)
    assert r.mode in ("parallel", "enveloping")
    assert r.total_normal_n > 0.0
    # the driver's current is small while closing freely and near its limit in contact
    assert r.current_free_mean_a < 1.0 < r.current_hold_mean_a


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["--speed-rpm", "-5"], "--speed-rpm"),
        (["--speed-rpm", "1e9"], "--speed-rpm"),  # past the driver's 3000 rpm
        (["--speed-rpm", "nan"], "--speed-rpm"),
        (["--current-limit-a", "0"], "--current-limit-a"),
        (["--current-limit-a", "100"], "--current-limit-a"),  # past the driver's 30 A
        (["--hold-s", "inf"], "--hold-s"),
        (["--hold-s", "-1"], "--hold-s"),
        (["--close-limit-s", "1e6"], "--close-limit-s"),
        (["--arm", "scara"], "--arm"),
        (["--video", "pick.avi"], "--video"),
    ],
)
def test_demo_refuses_every_bad_option_before_it_builds_a_world(argv, option, capsys, monkeypatch):
    def no_world(*args, **kwargs):
        raise AssertionError("a world was built for a refused option")

    monkeypatch.setattr("glbench.sim.world.World.__init__", no_world)
    assert main(["demo", *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and option in err


def test_the_demo_api_refuses_what_the_cli_does():
    with pytest.raises(ParameterError, match="current_limit_a"):
        run_demo(current_limit_a=31.0)
    with pytest.raises(ParameterError, match="seed"):
        run_demo(seed=-1)
    with pytest.raises(ParameterError, match="radius_m"):
        run_demo(radius_m=0.0)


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
