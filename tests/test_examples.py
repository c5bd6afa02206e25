"""The examples run: the task scripts on the public API, and the third-party plugin
package installed by pip, whose URDF+TOML gripper and estimator run like built-ins."""

import json
import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def _run(args: list[str], cwd: pathlib.Path, env: dict[str, str] | None = None) -> str:
    run = subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stderr[-2000:]
    return run.stdout


def test_pick_and_print_shows_forces_current_and_estimate_each_tick(tmp_path):
    out = _run([sys.executable, str(EXAMPLES / "pick_and_print.py"), "tennis_ball", "--every", "500"], tmp_path)
    lines = out.strip().splitlines()
    ticks = [line for line in lines if line.startswith("t ")]
    assert len(ticks) > 10
    assert any("estimate " in t and "—" not in t.split("estimate")[1][:8] for t in ticks)  # force feedback ran
    assert lines[-1].startswith("tennis_ball: lifted")


def test_run_task_reads_its_report(tmp_path):
    out = _run(
        [sys.executable, str(EXAMPLES / "run_task.py"), "squeeze-quick", "--entries",
         "parallel-jaw/current-linear/current-limit", "--out", str(tmp_path / "out")],
        tmp_path,
    )  # fmt: skip
    assert out.count("squeeze-quick parallel-jaw/current-linear/current-limit") == 2
    assert "'success': 1" in out


@pytest.fixture(scope="module")
def plugin_site(tmp_path_factory):
    """The example plugin package, installed by pip (no dependencies: glbench is this one)."""
    site = tmp_path_factory.mktemp("site")
    subprocess.run(
        [sys.executable, "-m", "pip", "-q", "--disable-pip-version-check", "install", "--no-deps",
         "--no-build-isolation", "--target", str(site), str(EXAMPLES / "glbench-example-plugin")],
        check=True,
    )  # fmt: skip
    return site


def test_the_plugin_package_is_found_through_its_entry_points(plugin_site, tmp_path):
    env = {**os.environ, "PYTHONPATH": str(plugin_site)}
    glbench = [sys.executable, "-m", "glbench"]
    assert "box-jaw" in _run([*glbench, "list", "grippers"], tmp_path, env)
    assert "proportional" in _run([*glbench, "list", "estimators"], tmp_path, env)


def test_the_plugin_entries_run_on_the_squeeze_the_pullout_and_the_pick(plugin_site, tmp_path):
    # the squeeze in a two-worker pool: each spawned worker finds the entry points itself
    env = {**os.environ, "PYTHONPATH": str(plugin_site)}
    entries = "box-jaw/proportional/force-feedback,box-jaw/oracle/force-feedback"
    pick_task = tmp_path / "pick-cube.toml"
    pick_task.write_text(
        'name = "pick-cube"\nversion = 1\nkind = "pick-lift"\ndescription = "the plugin jaw on the UR5"\n'
        '[params]\nobjects = ["rubiks_cube"]\nlift_m = 0.05\nhold_s = 0.5\nshake_m = 0.0\n'
    )
    for task, workers in (("squeeze-quick", "2"), ("pullout-quick", "1"), (str(pick_task), "1")):
        _run(
            [sys.executable, "-m", "glbench", "run", task, "--entries", entries, "--workers", workers,
             "--out", pathlib.Path(task).stem],
            tmp_path, env,
        )  # fmt: skip
    squeeze = json.loads((tmp_path / "squeeze-quick" / "report.json").read_text())
    by = {(t["entry"], t["point"]["set_force_n"]): t for t in squeeze["trials"]}
    oracle = by[("box-jaw/oracle/force-feedback", 50.0)]
    assert oracle["outcome"] == "success" and abs(oracle["figures"]["measured_force_n"] - 50.0) < 2.0
    assert by[("box-jaw/proportional/force-feedback", 50.0)]["outcome"] == "success"
    assert by[("box-jaw/oracle/force-feedback", 150.0)]["outcome"] == "out_of_range"  # its spec: 0-100 N
    pull = json.loads((tmp_path / "pullout-quick" / "report.json").read_text())
    assert {t["outcome"] for t in pull["trials"]} == {"success"}
    assert all(t["figures"]["payload_n"] > 10.0 for t in pull["trials"])
    # the box jaw goes on the UR5 like a built-in baseline: bolted to the flange, it lifts
    # the cube on the oracle; its proportional estimator reads the closing's acceleration
    # current as force and stops before the pads touch (it read 41.8 N for 50 N on the
    # sensor above, and the cube needs 3 N)
    pick = json.loads((tmp_path / "pick-cube" / "report.json").read_text())
    by_entry = {t["entry"]: t for t in pick["trials"]}
    assert by_entry["box-jaw/oracle/force-feedback"]["outcome"] == "success"
    proportional = by_entry["box-jaw/proportional/force-feedback"]
    assert proportional["outcome"] == "no_contact" and proportional["figures"]["peak_squeeze_n"] == 0.0
