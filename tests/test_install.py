"""glbench installed, not only checked out: the wheel carries ``tasks/``, ``objects/`` and
``assets/`` as package data, and a task runs from the installed package in another
folder. The install is pip's own (``pip install``, not editable) into a fresh virtual
environment; its dependencies are this environment's, which the fresh one sees through
a ``.pth`` file, so that nothing is downloaded."""

import json
import os
import pathlib
import subprocess
import sys
from dataclasses import dataclass

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Installed:
    """glbench installed into a fresh virtual environment, and a folder outside the checkout."""

    venv: pathlib.Path
    site: pathlib.Path
    elsewhere: pathlib.Path

    def glbench(self, *args: str) -> str:
        """Run the installed ``glbench`` command in the other folder; its output."""
        env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
        run = subprocess.run(
            [str(self.venv / "bin" / "glbench"), *args],
            check=False, cwd=self.elsewhere, env=env, capture_output=True, text=True,
        )  # fmt: skip
        assert run.returncode == 0, run.stderr
        return run.stdout


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Installed:
    tmp = tmp_path_factory.mktemp("install")
    wheels, venv, elsewhere = tmp / "wheels", tmp / "venv", tmp / "elsewhere"
    elsewhere.mkdir()
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]
    subprocess.run([*pip, "wheel", str(ROOT), "--no-deps", "--no-build-isolation", "-w", str(wheels)], check=True)
    (wheel,) = wheels.glob("glbench-*.whl")
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    (site,) = (venv / "lib").glob("python*/site-packages")
    deps = [p for p in sys.path if p.endswith("site-packages")]  # this environment's, after the venv's own
    (site / "glbench-test-deps.pth").write_text("\n".join(deps) + "\n")
    subprocess.run([*pip, "--python", str(venv / "bin" / "python"), "install", "--no-deps", str(wheel)], check=True)
    return Installed(venv, site, elsewhere)


def test_a_built_wheel_runs_a_task_from_another_folder(installed):
    site = installed.site
    assert (site / "glbench" / "_data" / "tasks" / "suites" / "quick.toml").is_file()
    assert (site / "glbench" / "_data" / "assets" / "sensing" / "ms_lstm.pt").is_file()
    where = subprocess.run(
        [str(installed.venv / "bin" / "python"), "-c", "import glbench.data as d; print(d.__file__, d.in_checkout())"],
        cwd=installed.elsewhere, capture_output=True, text=True, check=True,
    ).stdout.split()  # fmt: skip
    assert where == [str(site / "glbench" / "data.py"), "False"]  # the installed copy, not this checkout
    assert "squeeze-quick" in installed.glbench("list", "tasks")
    installed.glbench(
        "run", "squeeze-quick", "--entries", "gl-robot/model/current-limit", "--workers", "1", "--out", "out"
    )
    report = json.loads((installed.elsewhere / "out" / "report.json").read_text())
    assert [t["outcome"] for t in report["trials"]] == ["success", "success"]
    assert report["git_commit"] is None  # no repository behind an installed glbench


@pytest.mark.slow
def test_the_installed_glbench_runs_the_quick_suite(installed):
    installed.glbench("run", "quick", "--out", "quick")
    report = json.loads((installed.elsewhere / "quick" / "report.json").read_text())
    assert len(report["trials"]) == 49
    assert not [t for t in report["trials"] if t["outcome"] == "error"]
