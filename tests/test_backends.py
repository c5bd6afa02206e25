"""Where trials run (:mod:`glbench.bench.backends`): Ray tasks on a cluster give the
local pool's report, resume from the same log, and bad backend options are refused."""

from __future__ import annotations

import json
import os
import secrets
import shutil
import socket
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from glbench.bench.report import VOLATILE_KEYS, load_report
from glbench.bench.runner import LOG_NAME, run_suite
from glbench.bench.spec import SuiteSpec, load_task
from glbench.errors import ParameterError

TASKS = ("max-force-quick", "mode-switch-quick")
"""Two quick tasks, 5 trials between them for the default entries."""


def _stable(report: dict) -> dict:
    out = {k: v for k, v in report.items() if k not in VOLATILE_KEYS}
    out["trials"] = [{k: v for k, v in t.items() if k != "wall_s"} for t in report["trials"]]
    return out


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture
def ray_head(monkeypatch):
    """A Ray head on 127.0.0.1 with two CPUs, started as a cluster's head is (`ray start`);
    its session folder short (Ray's sockets live there, and a socket's path is at most
    107 bytes), its object store small (a container's /dev/shm may be). Ray 2.61 and
    later refuse to start a cluster without an authentication token: the head and this
    process (the client that joins it) share one in ``RAY_AUTH_TOKEN``, as the README's
    cluster shares one (older Rays ignore it).
    """
    ray_cli = Path(sys.executable).with_name("ray")
    if not ray_cli.is_file():
        ray_cli = Path(shutil.which("ray") or "ray")
    monkeypatch.setenv("RAY_AUTH_TOKEN", secrets.token_hex(16))
    env = {**os.environ, "RAY_USAGE_STATS_ENABLED": "0"}
    port = _free_port()
    temp = tempfile.mkdtemp(prefix="ray", dir="/tmp")
    start = [
        str(ray_cli), "start", "--head", "--node-ip-address=127.0.0.1", f"--port={port}", "--num-cpus=2",
        "--include-dashboard=false", "--disable-usage-stats", f"--temp-dir={temp}",
        "--object-store-memory=200000000",
    ]  # fmt: skip
    subprocess.run(start, check=True, capture_output=True, timeout=120, env=env)
    try:
        yield f"127.0.0.1:{port}"
    finally:
        subprocess.run([str(ray_cli), "stop", "--force"], check=False, capture_output=True, timeout=120, env=env)
        shutil.rmtree(temp, ignore_errors=True)


@pytest.mark.long
def test_ray_tasks_on_a_cluster_give_the_pools_report_and_resume_from_its_log(tmp_path, ray_head):
    suite = SuiteSpec("two", tuple(load_task(t) for t in TASKS))
    pool = load_report(run_suite(suite, tmp_path / "pool", workers=2, progress=None))
    on_ray = tmp_path / "ray-run"
    cluster = load_report(run_suite(suite, on_ray, workers=2, progress=None, backend_name="ray", address=ray_head))
    assert len(cluster["trials"]) == len(pool["trials"]) == 5
    assert not [t for t in cluster["trials"] if t["outcome"] == "error"]
    assert _stable(cluster) == _stable(pool)
    # the same log resumes on the other backend: only the missing trials run
    log = on_ray / LOG_NAME
    lines = log.read_text().splitlines()
    log.write_text("\n".join(lines[:-2]) + "\n")
    (on_ray / "report.json").unlink()
    resumed = load_report(run_suite(suite, on_ray, workers=2, progress=None))
    assert _stable(resumed) == _stable(pool)
    assert len({json.loads(x)["trial_id"] for x in log.read_text().splitlines()}) == 5


def test_bad_backend_options_are_refused_before_any_work(tmp_path):
    suite = SuiteSpec("two", (load_task(TASKS[0]),))
    with pytest.raises(ParameterError, match="backend"):
        run_suite(suite, tmp_path / "a", progress=None, backend_name="slurm")
    cmd = [
        sys.executable,
        "-m",
        "glbench",
        "run",
        TASKS[0],
        "--address",
        "127.0.0.1:6379",
        "--out",
        str(tmp_path / "b"),
    ]
    done = subprocess.run(cmd, check=False, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    assert "--address" in done.stderr and "--backend ray" in done.stderr
    assert not (tmp_path / "b").exists()
