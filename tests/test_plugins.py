"""Plugins (:mod:`glbench.plugins`): a module given to ``--plugin`` or a package's entry
points register estimators, controllers, kinds, arms and grippers that list and run like
built-ins — in the worker pool and on a resumed run too.
"""

import json
import textwrap

import pytest

from glbench.bench.entries import CONTROLLERS, ESTIMATORS
from glbench.bench.kinds import KINDS
from glbench.cli import main
from glbench.errors import ParameterError
from glbench.plugins import Registry, resolve
from glbench.robots.arms import ARMS

PLUGIN = '''
"""A third party's plugin: an estimator, a controller, a kind and an arm."""
import dataclasses

from glbench.bench.entries import ControllerSpec, EstimatorSpec, register_controller, register_estimator
from glbench.bench.kinds import TrialOutcome, register_kind
from glbench.bench.leaderboard import Metric
from glbench.control import ForceFeedbackClose
from glbench.robots.arms import ARMS, register_arm
from glbench.sensing.base import Estimate


class Proportional:
    """Grip force proportional to the current, at a fixed gain (no calibration)."""

    name = "proportional"
    GAIN_N_PER_A = 70.0

    def update(self, reading):
        return Estimate(reading.t, self.GAIN_N_PER_A * max(reading.current_a, 0.0))

    def current_for_force(self, force_n):
        return force_n / self.GAIN_N_PER_A


class Echo:
    """Echo: a kind whose trial returns its point's value (no physics)."""

    name = "echo"
    cost_s = 0.1
    headlines = (Metric("mean_x", "mean x [-]", lambda ts: sum(t["figures"]["x"] for t in ts) / len(ts), "x"),)

    def validate(self, task, params):
        return {"x": list(params["x"])}

    def points(self, params, entry):
        return [{"x": x} for x in params["x"]]

    def run(self, params, point, seed, fidelity, entry):
        return TrialOutcome("success", {"x": float(point["x"])})


register_estimator(EstimatorSpec("proportional", "force = 70 N/A x current", lambda ctx: Proportional()))
register_controller(
    ControllerSpec(
        "gentle-feedback", "force feedback at half speed", lambda e, f, v, c: ForceFeedbackClose(f, 0.5 * v, c)
    )
)
register_kind(Echo())
register_arm(dataclasses.replace(ARMS["ur5"], name="ur5-copy"))
'''


@pytest.fixture
def plugin(tmp_path, monkeypatch):
    """The plugin module on the path; what it registers is removed afterwards."""
    (tmp_path / "third_party_plugin.py").write_text(textwrap.dedent(PLUGIN))
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv("PYTHONPATH", str(tmp_path))  # the pool's spawned workers
    yield "third_party_plugin"
    import sys

    from glbench import plugins

    ESTIMATORS.unregister("proportional")
    CONTROLLERS.unregister("gentle-feedback")
    KINDS.unregister("echo")
    ARMS.unregister("ur5-copy")
    sys.modules.pop("third_party_plugin", None)
    plugins._PLUGINS.clear()


def test_plugin_names_appear_in_glbench_list(plugin, capsys):
    for what, name in (
        ("estimators", "proportional"),
        ("controllers", "gentle-feedback"),
        ("kinds", "echo"),
        ("arms", "ur5-copy"),
    ):
        assert main(["list", what, "--plugin", plugin]) == 0
        assert name in capsys.readouterr().out, what


def test_a_plugin_module_that_cannot_be_imported_is_exit_2(capsys):
    assert main(["list", "estimators", "--plugin", "no_such_plugin_module"]) == 2
    assert "plugin: cannot import plugin module 'no_such_plugin_module'" in capsys.readouterr().err


@pytest.mark.parametrize("name", ["", ".relative", "a..b", "1st"])
def test_a_plugin_name_that_is_no_module_name_is_exit_2(name, capsys):
    assert main(["list", "kinds", "--plugin", name]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "plugin: must be a module's dotted name" in err


def test_plugin_entries_run_in_the_pool_and_resume(plugin, tmp_path, capsys):
    task = tmp_path / "echo-task.toml"
    task.write_text(
        'name = "echo-task"\nversion = 1\nkind = "echo"\ndescription = "echo"\n[params]\nx = [1.0, 2.0, 4.0]\n'
    )
    out = tmp_path / "run"
    argv = ["run", str(task), "--out", str(out), "--workers", "2", "--plugin", plugin, "--entries"]
    argv.append("parallel-jaw/proportional/gentle-feedback")
    assert main(argv) == 0
    report = json.loads((out / "report.json").read_text())
    assert sorted(t["figures"]["x"] for t in report["trials"]) == [1.0, 2.0, 4.0]
    assert {t["outcome"] for t in report["trials"]} == {"success"}
    log = (out / "trials.jsonl").read_text()
    assert main(argv) == 0  # resumed: nothing to run again
    assert (out / "trials.jsonl").read_text() == log
    assert main(["leaderboard", str(out / "report.json"), "--plugin", plugin]) == 0
    board = json.loads((out / "leaderboard.json").read_text())
    (row,) = board["rows"]
    assert row["values"]["echo-task.mean_x"] == pytest.approx(7.0 / 3.0)


def test_a_plugin_estimator_and_controller_run_on_the_force_sensor(plugin):
    from glbench.bench.entries import parse_entry
    from glbench.plugins import load_plugins

    load_plugins([plugin])
    entry = parse_entry("parallel-jaw/proportional/gentle-feedback")
    kind = KINDS["squeeze"]
    params = kind.validate(
        "t", {"theta1_deg": [50.0], "set_force_n": [40.0], "baseline_gap_m": [0.05], "settle_s": 2.0}
    )
    result = kind.run(params, kind.points(params, entry)[0], 0, "transmission", entry)
    assert result.outcome == "success"
    # the plugin's estimate drove the close: its figure is its own formula on the current
    assert result.figures["estimated_force_n"] == pytest.approx(70.0 * result.figures["current_a"], rel=1e-3)
    assert result.figures["measured_force_n"] > 10.0


def test_entry_points_register_lazily(tmp_path, monkeypatch):
    dist = tmp_path / "glbench_extra-0.1.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: glbench-extra\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text("[glbench.estimators]\nhalf = glbench_extra_mod:SPEC\n")
    (tmp_path / "glbench_extra_mod.py").write_text("SPEC = 'the half estimator'\nimported = True\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    import sys

    registry: Registry[str] = Registry("estimators", "estimator")
    registry.register("built-in", "a built-in")
    assert "glbench_extra_mod" not in sys.modules
    assert registry.names() == ["built-in", "half"]
    assert "glbench_extra_mod" not in sys.modules  # listed by name, not imported
    assert registry.get("half") == "the half estimator"
    assert "glbench_extra_mod" in sys.modules
    sys.modules.pop("glbench_extra_mod")


def test_registry_errors_name_the_field():
    r: Registry[int] = Registry("kinds", "kind")
    r.register("a", 1)
    with pytest.raises(ParameterError, match="registered already"):
        r.register("a", 2)
    with pytest.raises(ParameterError, match="without '/'"):
        r.register("a/b", 2)
    with pytest.raises(ParameterError, match=r"unknown kind 'b' \(known: a"):
        r.get("b")
    with pytest.raises(ParameterError, match="must be 'module:attr'"):
        resolve("nocolon")
    with pytest.raises(ParameterError, match="has no 'nothing'"):
        resolve("glbench.plugins:nothing")
