"""The command line: the mechanism report and its JSON, bad input → exit 2."""

import json
import math
import shlex
import subprocess
import sys
import time

import pytest

from glbench.cli import main


def test_mechanism_json(tmp_path, capsys):
    out = tmp_path / "m.json"
    assert main(["mechanism", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "envelope: all requirements met" in text
    data = json.loads(out.read_text())
    assert data["envelope_failures"] == []
    assert data["report"]["min_parallel_gap_m"] <= 1.85e-3
    assert data["params"]["l1_m"] == pytest.approx(0.075)


def test_assets_check_passes():
    assert main(["assets", "--check"]) == 0


def test_unknown_command_exits_2():
    proc = subprocess.run([sys.executable, "-m", "glbench", "frobnicate"], check=False, capture_output=True, text=True)
    assert proc.returncode == 2
    assert "invalid choice" in proc.stderr


def test_unwritable_json_path_is_one_line_and_exit_2(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    proc = subprocess.run(
        [sys.executable, "-m", "glbench", "mechanism", "--json", str(blocker / "m.json")],
        check=False,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "glbench: error:" in proc.stderr
    assert not (blocker / "m.json").exists()


@pytest.mark.long
def test_validate_quick_writes_its_figures(tmp_path, capsys):
    out = tmp_path / "v.json"
    assert main(["validate", "--quick", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "linkage against transmission" in text and "enveloping grasps" in text
    data = json.loads(out.read_text())
    assert data["frictionless_max_total_error"] <= 0.05
    assert data["enveloping_max_phalanx_error"] <= 0.10
    assert data["max_loop_drift_m"] < 1e-4
    assert all(v < 1e-6 for v in data["fk_pinocchio_vs_pybullet_max_m"].values())
    (comparison,) = data["linkage_vs_transmission"]
    assert abs(comparison["total_difference"]) <= 0.05 and comparison["max_joint_difference_deg"] < 1.0
    # the frictionless linkage pinch holds its contact from step to step; how much the
    # others chatter is reported (the CHANGELOG gives the figures)
    (pinch,) = data["frictionless_pinch"]
    assert max(pinch["sim_force_swing_n"].values()) < 0.02 * max(pinch["sim_force_n"].values())
    assert comparison["linkage_swing_n"] == max(pinch["sim_force_swing_n"].values())
    assert comparison["transmission_swing_n"] >= 0.0
    # with μ = 0.5 on the posts the linkage's contact holds too (at ×30 inertia it ran a
    # 5-step cycle), the pad having slid in along its arc: friction at its cone's edge,
    # and the normal force 1/(1 + μ cot θ1) of the frictionless model's
    (rubbing,) = data["with_friction_0_5"]
    assert data["with_friction_max_swing_n"] < 0.02 * min(rubbing["sim_force_n"].values())
    for f in ("r", "l"):
        assert rubbing["sim_friction_n"][f] == pytest.approx(0.5 * rubbing["sim_force_n"][f], rel=0.02)
        cone = 1.0 / (1.0 + 0.5 / math.tan(math.radians(rubbing["theta1_deg"])))
        assert rubbing["sim_force_n"][f] == pytest.approx(cone * rubbing["model_force_n"], rel=0.02)
    assert "swing" in text


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["run", "squeeze-quick", "--entries", ""], "--entries"),
        (["run", "squeeze-quick", "--entries", "gl-robot/model/current-limit,"], "--entries"),
        (["run", "squeeze-quick", "--workers", "0"], "--workers"),
        (["bench", "--workers", "0"], "--workers"),
        (["run", "squeeze-quick", "--seed", "-1"], "--seed"),
        (["demo", "--seed", "-1"], "--seed"),
        (["sensing", "dataset", "--per-object", "0", "--out", "d.parquet"], "--per-object"),
        (["sensing", "dataset", "--workers", "0", "--out", "d.parquet"], "--workers"),
        (["sensing", "dataset", "--speeds-rpm", "0", "--out", "d.parquet"], "--speeds-rpm"),
        (
            ["sensing", "train", "--lstm-set", "a.parquet", "--compensation-set", "b.parquet", "--epochs", "0"],
            "--epochs",
        ),
        (["run", "squeeze-quick", "--address", "127.0.0.1:6379"], "--address"),
    ],
)
def test_an_empty_or_zero_option_exits_2_naming_it(argv, option, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    try:
        code = main([*argv, "--out", "out"] if argv[0] in ("run", "bench") else argv)
    except SystemExit as exc:  # refused by the option's type, as argparse refuses
        code = exc.code
    assert code == 2
    last = capsys.readouterr().err.strip().splitlines()[-1]
    assert "error" in last and option in last
    assert not (tmp_path / "out").exists() and not (tmp_path / "d.parquet").exists()


@pytest.mark.parametrize(
    "argv",
    [
        ["mechanism", "--json", "{blocker}/m.json"],
        ["validate", "--quick", "--json", "{blocker}/v.json"],
        ["run", "squeeze-quick", "--out", "{blocker}"],
        ["run", "squeeze-quick", "--out", "{blocker}/run"],
        ["leaderboard", "r.json", "--out", "{blocker}"],
        ["sensing", "dataset", "--out", "{folder}"],
        ["sensing", "train", "--lstm-set", "a.parquet", "--compensation-set", "b.parquet", "--out", "{blocker}/m.pt"],
    ],
)
def test_an_output_path_that_cannot_be_written_is_refused_before_any_work(argv, tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    argv = [a.format(blocker=blocker, folder=tmp_path) for a in argv]
    t0 = time.perf_counter()
    assert main(argv) == 2
    assert time.perf_counter() - t0 < 5.0  # refused at once: no model report, no simulation printed first
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.count("\n") == 1 and ("--json" in captured.err or "--out" in captured.err)
    assert str(blocker) in captured.err or str(tmp_path) in captured.err
    assert blocker.read_text() == "x"


def test_a_closed_pipe_ends_the_output_quietly():
    # the reader is gone before glbench writes its first line (`head -n 0` exits at once)
    script = f'{shlex.quote(sys.executable)} -m glbench list objects | head -n 0; echo "status ${{PIPESTATUS[0]}}"'
    proc = subprocess.run(["/bin/bash", "-c", script], check=True, capture_output=True, text=True, timeout=120)
    assert proc.stdout == "status 141\n"  # 128 + SIGPIPE, as a Unix tool ends
    assert "error" not in proc.stderr and "Traceback" not in proc.stderr and "Exception" not in proc.stderr
