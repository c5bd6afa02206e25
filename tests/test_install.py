"""glbench installed, not only checked out: the wheel carries ``tasks/``, ``objects/`` and
``assets/`` as package data, and a task runs from the installed package in another
folder (the install is pip's own, into a target folder, without dependencies: they are
this environment's)."""

import json
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_a_built_wheel_runs_a_task_from_another_folder(tmp_path):
    wheels, site, elsewhere = tmp_path / "wheels", tmp_path / "site", tmp_path / "elsewhere"
    elsewhere.mkdir()
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]
    subprocess.run([*pip, "wheel", str(ROOT), "--no-deps", "--no-build-isolation", "-w", str(wheels)], check=True)
    (wheel,) = wheels.glob("glbench-*.whl")
    subprocess.run([*pip, "install", "--no-deps", "--target", str(site), str(wheel)], check=True)
    assert (site / "glbench" / "_data" / "tasks" / "suites" / "quick.toml").is_file()
    assert (site / "glbench" / "_data" / "assets" / "sensing" / "ms_lstm.pt").is_file()
    env = {**os.environ, "PYTHONPATH": str(site)}

    def glbench(*args: str) -> str:
        run = subprocess.run(
            [sys.executable, "-m", "glbench", *args],
            check=False,
            cwd=elsewhere,
            env=env,
            capture_output=True,
            text=True,
        )
        assert run.returncode == 0, run.stderr
        return run.stdout

    where = subprocess.run(
        [sys.executable, "-c", "import glbench.data as d; print(d.__file__, d.in_checkout())"],
        cwd=elsewhere, env=env, capture_output=True, text=True, check=True,
    ).stdout.split()  # fmt: skip
    assert where == [str(site / "glbench" / "data.py"), "False"]  # the installed copy, not this checkout
    assert "squeeze-quick" in glbench("list", "tasks")
    glbench("run", "squeeze-quick", "--entries", "gl-robot/model/current-limit", "--workers", "1", "--out", "out")
    report = json.loads((elsewhere / "out" / "report.json").read_text())
    assert [t["outcome"] for t in report["trials"]] == ["success", "success"]
    assert report["git_commit"] is None  # no repository behind an installed glbench
